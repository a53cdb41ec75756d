//! `epicyclic mc` beyond memory (MONTECARLO.md §5.2 rule 3): when the records of a study would
//! exceed `--memory-budget-mb`, they are not held; the summary is made by the library's two-pass
//! route (`summarise_in_passes`: a fine fixed-edge histogram locates every needed order
//! statistic, then only the values of those bins are collected and sorted), reading the chunks
//! back from `--out` or, without it, recomputing them (a sample is a pure function of its index).
//! The summary is bitwise the one of the in-memory route.

use crate::input::InputError;
use crate::mc_store::Store;
use anyhow::{anyhow, Result};
use epicyclic::study::monte_carlo::{summarise_in_passes, MonteCarlo, Records, Summary, FINE_BINS};
use rayon::prelude::*;
use std::collections::VecDeque;

/// Default `--memory-budget-mb`: 2 GiB of records (about 10⁷ samples of a three-star train).
pub const DEFAULT_BUDGET_MB: f64 = 2048.0;

/// `--memory-budget-mb` in bytes, or bad input.
pub fn budget_bytes(mb: f64) -> Result<u64> {
    if mb.is_finite() && mb >= 0.0 {
        Ok((mb * 1024.0 * 1024.0) as u64)
    } else {
        Err(InputError(format!("--memory-budget-mb {mb}: expected a size in MiB ≥ 0, e.g. 2048")).into())
    }
}

/// True when the records of `samples` samples (8 bytes per value) fit in `budget` bytes.
pub fn fits(mc: &MonteCarlo, samples: u64, budget: u64) -> bool {
    let bytes = (samples as f64) * (mc.layout.width() as f64) * 8.0;
    bytes <= budget as f64
}

/// The two-pass summary of a study of `samples` samples: chunks read from `store`, or
/// recomputed (in parallel batches, on the current rayon pool) without one.
pub fn summarise(mc: &MonteCarlo, samples: u64, store: Option<&Store>) -> Result<Summary> {
    let count = mc.chunk_count(samples);
    let b = mc.model.settings.chunk_size as u64;
    let rows = |c: usize| (((c as u64 + 1) * b).min(samples) - c as u64 * b) as usize;
    match store {
        Some(store) => {
            let mut read = |c: usize| -> Result<Records> {
                store
                    .read_chunk(c, rows(c), &mc.layout)?
                    .ok_or_else(|| anyhow!("chunk {c} of the study is missing or incomplete"))
            };
            summarise_in_passes(mc, count, FINE_BINS, &mut read)
        }
        None => {
            let batch = rayon::current_num_threads().max(1);
            let mut ready: VecDeque<(usize, Records)> = VecDeque::new();
            let mut read = |c: usize| -> Result<Records> {
                if ready.front().is_none_or(|(first, _)| *first != c) {
                    let ids: Vec<usize> = (c..(c + batch).min(count)).collect();
                    ready = ids.par_iter().map(|&i| (i, mc.chunk(i, samples))).collect::<Vec<_>>().into();
                }
                ready.pop_front().map(|(_, r)| r).ok_or_else(|| anyhow!("chunk {c} out of range"))
            };
            summarise_in_passes(mc, count, FINE_BINS, &mut read)
        }
    }
}
