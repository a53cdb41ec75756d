//! The parallel runner: points on a rayon pool, rows handed to a sink on the caller's thread.

use super::{Sweep, SweepRow};
use rayon::prelude::*;
use std::collections::BTreeSet;
use std::ops::ControlFlow;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;

/// What a [`Sweep::run`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RunReport {
    /// Points skipped because their index was in the skip set.
    pub skipped: usize,
    /// Rows handed to the sink.
    pub delivered: usize,
    /// Rows handed to the sink that carry an error.
    pub failed: usize,
    /// True when the sink returned [`ControlFlow::Break`].
    pub stopped: bool,
}

impl Sweep {
    /// Solves every point whose index is not in `skip`, in parallel on `pool`, and hands each row
    /// to `sink` on the calling thread as soon as it is finished (so in completion order; every
    /// row carries its grid index). When `sink` returns [`ControlFlow::Break`], no new point is
    /// started and no further row is handed over (rows still being solved are dropped).
    ///
    /// A point that fails, even by a panic inside the solver, gives a row with its error; it never
    /// stops the run. Each row depends only on its own spec, so the rows are bitwise the same on
    /// pools of any size. Called from a thread of `pool` itself, the points are solved
    /// sequentially on that thread.
    pub fn run<F>(&self, pool: &rayon::ThreadPool, skip: &BTreeSet<usize>, mut sink: F) -> RunReport
    where
        F: FnMut(SweepRow) -> ControlFlow<()>,
    {
        let todo: Vec<usize> = (0..self.len()).filter(|i| !skip.contains(i)).collect();
        let mut report =
            RunReport { skipped: self.len() - todo.len(), delivered: 0, failed: 0, stopped: false };
        let mut deliver = |row: SweepRow, report: &mut RunReport| {
            report.delivered += 1;
            report.failed += usize::from(!row.is_ok());
            sink(row).is_break()
        };
        if pool.current_thread_index().is_some() {
            // a worker of `pool` blocking on the channel below could starve the pool: go sequential
            for &i in &todo {
                if deliver(self.solve_guarded(i), &mut report) {
                    report.stopped = true;
                    break;
                }
            }
            return report;
        }
        let stop = AtomicBool::new(false);
        let (tx, rx) = mpsc::channel::<SweepRow>();
        pool.in_place_scope(|scope| {
            let (todo, stop) = (&todo, &stop);
            scope.spawn(move |_| {
                todo.par_iter().for_each_with(tx, |tx, &i| {
                    if !stop.load(Ordering::Relaxed) {
                        // the receiver outlives the senders; a failed send means nothing to do
                        let _ = tx.send(self.solve_guarded(i));
                    }
                });
            });
            // ends when the parallel loop is done and every sender is dropped
            for row in rx.iter() {
                if !report.stopped && deliver(row, &mut report) {
                    report.stopped = true;
                    stop.store(true, Ordering::Relaxed);
                }
            }
        });
        report
    }

    /// Solves point `index` (in range), turning a panic into a failed row.
    fn solve_guarded(&self, index: usize) -> SweepRow {
        let failed = |message: String| SweepRow {
            index,
            values: self.grid().point(index).unwrap_or_default().iter().map(|(_, v)| v.to_string()).collect(),
            method: self.method(),
            result: Err(message),
            warnings: Vec::new(),
        };
        match catch_unwind(AssertUnwindSafe(|| self.run_point(index))) {
            Ok(Ok(row)) => row,
            Ok(Err(e)) => failed(e.to_string()),
            Err(payload) => {
                let what = payload
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| payload.downcast_ref::<String>().cloned())
                    .unwrap_or_else(|| "unknown cause".to_string());
                failed(format!("internal error: the solver panicked: {what}"))
            }
        }
    }
}
