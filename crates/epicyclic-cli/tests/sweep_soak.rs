//! Sweep soak: SIGKILL a running `sweep` at random moments, resume it each time with the same
//! command, and compare with an uninterrupted run. Property: the final sweep.csv (and
//! sweep.parquet) are byte-identical to the uninterrupted run's, with every grid point exactly
//! once (no row lost or duplicated), however many kills landed and wherever they landed (in a
//! row write, a snapshot, the start-up, the final sorted rewrite).
//!
//! The normal test run kills 10 times; the soak of 100 kills is
//! `cargo test --release -p epicyclic-cli --test sweep_soak -- --ignored --nocapture`
//! (also `bench/sweep_soak.sh`).

mod common;
#[path = "../../epicyclic/tests/common/fuzz.rs"]
mod fuzz;
#[path = "common/soak.rs"]
mod soak;

use common::scratch_dir;
use soak::{read, run_to_end, Target};
use std::collections::HashSet;
use std::path::Path;

fn args(out: &Path, points: usize, threads: &str) -> Vec<String> {
    let angle = format!("stage1.drive_pressure_angle_deg=20:34:{points}");
    let errors = "errors.small_star.eccentricity_um=[6,0,0],[12,3,0],[0,6,6],[3,3,9]";
    let out = out.to_str().expect("utf-8 path");
    ["sweep", "--param", &angle, "--param", errors, "--threads", threads, "--progress", "never", "--out", out]
        .iter()
        .map(|s| s.to_string())
        .collect()
}

/// Rows in the sweep's journal (sweep.csv), header excluded; 0 before it exists.
fn rows(dir: &Path) -> usize {
    let lines = std::fs::read(dir.join("sweep.csv")).map_or(0, |b| b.iter().filter(|&&c| c == b'\n').count());
    lines.saturating_sub(1)
}

/// Kills `kills` times at random moments (seeded), resuming each time; then finishes and checks.
/// A start aimed at the end of the sweep (one in five) waits for it when at most `end_within`
/// rows are left.
fn soak(kills: usize, points: usize, end_within: usize, seed: u64) {
    let dir = scratch_dir("epicyclic-soak-");
    let (reference, killed) = (dir.path().join("reference"), dir.path().join("killed"));
    run_to_end(&args(&reference, points, "2"));
    let start = std::time::Instant::now();
    let by_start = |out: &Path, start: usize| args(out, points, if start % 2 == 0 { "1" } else { "2" });
    let total = points * 4;
    let (after_unit_ms, anytime_ms) = (60, 400);
    let target = Target { args: &by_start, progress: &rows, total, after_unit_ms, anytime_ms, end_within };
    let tally = soak::kill_repeatedly(&target, &killed, kills, &mut fuzz::Rng::new(seed));
    run_to_end(&args(&killed, points, "2"));
    eprintln!("{tally:?}, {:.1} s", start.elapsed().as_secs_f64());
    // most kills must land while rows are being written, or the soak tests little
    assert!(
        2 * tally.mid_run >= tally.landed,
        "only {} of {} kills landed mid-run",
        tally.mid_run,
        tally.landed
    );
    let csv = read(&killed.join("sweep.csv"));
    assert!(csv == read(&reference.join("sweep.csv")), "sweep.csv differs from the uninterrupted run");
    if cfg!(feature = "parquet") {
        let same = read(&killed.join("sweep.parquet")) == read(&reference.join("sweep.parquet"));
        assert!(same, "sweep.parquet differs from the uninterrupted run");
    }
    let text = String::from_utf8_lossy(&csv);
    let indices: Vec<&str> = text.lines().skip(1).map(|l| l.split(',').next().unwrap_or_default()).collect();
    let unique: HashSet<&str> = indices.iter().copied().collect();
    assert_eq!((indices.len(), unique.len()), (points * 4, points * 4), "rows lost or duplicated");
}

#[test]
fn sweep_killed_ten_times_at_random_moments_resumes_to_identical_files() {
    // short enough to run to its end: kills also land in the final sorted rewrite
    soak(10, 150, 600, 1);
}

#[test]
#[ignore = "100 kills (about a minute): cargo test --release -p epicyclic-cli --test sweep_soak -- --ignored --nocapture"]
fn sweep_killed_a_hundred_times_resumes_to_identical_files() {
    soak(100, 2000, 2000, 2);
}
