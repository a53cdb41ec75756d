//! The kill-and-resume loop of the soak tests (`sweep_soak.rs`, `mc_soak.rs`): start a resumable
//! command on a directory, SIGKILL it at a random (seeded) moment, start the same command again,
//! and so on until the wanted number of kills has landed on a running process.
//!
//! Included by `#[path]` next to `crate::fuzz` (its seeded generator), not through `common`, so
//! the other test binaries do not compile it.
#![allow(dead_code)]

use crate::fuzz::Rng;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// A resumable command under soak.
pub struct Target<'a> {
    /// The command line that writes into a directory; `start` (1, 2, ...) lets it vary between
    /// starts, e.g. its thread count, where the results must not depend on it.
    pub args: &'a dyn Fn(&Path, usize) -> Vec<String>,
    /// Units of work on disk in a directory (journal rows, chunk files); grows while it runs.
    pub progress: &'a dyn Fn(&Path) -> usize,
    /// `progress` of a finished directory.
    pub total: usize,
    /// Longest random wait after the next unit appears before the kill [ms].
    pub after_unit_ms: usize,
    /// Longest random wait from the start for a kill at any moment, start-up included [ms].
    pub anytime_ms: usize,
    /// A start aimed at the end waits for it only when at most this many units are left (else it
    /// is killed after its next unit): a long study then is not run to its end over and over.
    pub end_within: usize,
}

/// Where the kills landed.
#[derive(Debug, Default, Clone, Copy)]
pub struct Tally {
    /// Kills that hit a running process.
    pub landed: usize,
    /// Starts of the command (a start that finished before its kill is not a landed kill).
    pub starts: usize,
    /// Kills with part of the work on disk (0 < progress < total).
    pub mid_run: usize,
    /// Kills with all the work on disk, while the final files were being written.
    pub at_end: usize,
}

/// Starts the binary with `args`, its output discarded.
pub fn spawn(args: &[String]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_epicyclic"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("spawn")
}

/// Runs the binary with `args` to the end; it must succeed.
pub fn run_to_end(args: &[String]) {
    let o = Command::new(env!("CARGO_BIN_EXE_epicyclic")).args(args).output().expect("run");
    assert!(o.status.success(), "{:?} failed: {}", args, String::from_utf8_lossy(&o.stderr));
}

/// Reads a file, naming it on failure.
pub fn read(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Every file under `dir` (path relative to it, bytes), sorted by path.
pub fn files(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap_or_else(|e| panic!("{}: {e}", d.display())).flatten() {
            let p = entry.path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p.strip_prefix(dir).expect("inside").to_path_buf();
                out.push((rel, read(&p)));
            }
        }
    }
    out.sort();
    out
}

/// Asserts that `dir` holds exactly the files of `reference`, byte for byte.
pub fn assert_same_files(dir: &Path, reference: &Path) {
    let (got, want) = (files(dir), files(reference));
    let names = |f: &[(PathBuf, Vec<u8>)]| f.iter().map(|(p, _)| p.display().to_string()).collect::<Vec<_>>();
    assert_eq!(names(&got), names(&want), "other files than the uninterrupted run's");
    for ((name, a), (_, b)) in got.iter().zip(&want) {
        assert!(a == b, "{} differs from the uninterrupted run's", name.display());
    }
}

/// Kills `target` running on `dir` until `kills` kills have landed, starting it again after each
/// one (the directory is left as the last kill left it). Of five starts, one is killed at a
/// random moment from its start (start-up included), one right after all its work is on disk
/// (while the final files are written; when at most `end_within` units are left), and the others
/// a random moment after their next unit of work appears. A start that finishes before its kill is not counted, and its directory is removed so
/// that the next start begins again from nothing.
pub fn kill_repeatedly(target: &Target, dir: &Path, kills: usize, rng: &mut Rng) -> Tally {
    let mut tally = Tally::default();
    while tally.landed < kills {
        tally.starts += 1;
        let starts = tally.starts;
        assert!(starts < 20 * kills + 20, "only {} of {kills} kills landed in {starts} starts", tally.landed);
        let before = (target.progress)(dir);
        let mut child = spawn(&(target.args)(dir, starts));
        match starts % 5 {
            0 => std::thread::sleep(Duration::from_millis(rng.below(target.anytime_ms.max(1)) as u64)),
            3 if target.total - before.min(target.total) <= target.end_within => {
                wait_while(&mut child, || (target.progress)(dir) < target.total)
            }
            _ => {
                wait_while(&mut child, || (target.progress)(dir) <= before);
                std::thread::sleep(Duration::from_millis(rng.below(target.after_unit_ms.max(1)) as u64));
            }
        }
        match child.try_wait().expect("wait") {
            Some(status) => {
                assert!(status.success(), "a resumed run failed: {status:?}");
                let _ = std::fs::remove_dir_all(dir);
            }
            None => {
                child.kill().expect("SIGKILL");
                child.wait().expect("reap");
                tally.landed += 1;
                let done = (target.progress)(dir);
                tally.mid_run += usize::from(done > 0 && done < target.total);
                tally.at_end += usize::from(done == target.total);
            }
        }
    }
    tally
}

/// Polls every millisecond while `busy()` and the child runs (at most two minutes).
fn wait_while(child: &mut Child, mut busy: impl FnMut() -> bool) {
    let deadline = Instant::now() + Duration::from_secs(120);
    while busy() && child.try_wait().expect("wait").is_none() {
        assert!(Instant::now() < deadline, "no progress in 120 s");
        std::thread::sleep(Duration::from_millis(1));
    }
}
