//! Sweep soak: SIGKILL a running `sweep` at random moments, resume it each time with the same
//! command, and compare with an uninterrupted run. Property: the final sweep.csv (and
//! sweep.parquet) are byte-identical to the uninterrupted run's, with every grid point exactly
//! once (no row lost or duplicated), however many kills landed and wherever they landed (in a
//! row write, a snapshot, the start-up).
//!
//! The normal test run kills 10 times; the soak of 100 kills is
//! `cargo test --release -p epicyclic-cli --test sweep_soak -- --ignored --nocapture`
//! (also `bench/sweep_soak.sh`).

mod common;
#[path = "../../epicyclic/tests/common/fuzz.rs"]
mod fuzz;

use common::scratch_dir;
use std::collections::HashSet;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn args(out: &Path, points: usize, threads: &str) -> Vec<String> {
    let angle = format!("stage1.drive_pressure_angle_deg=20:34:{points}");
    let errors = "errors.small_star.eccentricity_um=[6,0,0],[12,3,0],[0,6,6],[3,3,9]";
    let out = out.to_str().expect("utf-8 path");
    ["sweep", "--param", &angle, "--param", errors, "--threads", threads, "--progress", "never", "--out", out]
        .iter()
        .map(|s| s.to_string())
        .collect()
}

fn spawn(args: &[String]) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_epicyclic"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("spawn")
}

/// Lines of the sweep's journal (sweep.csv), header included; 0 before it exists.
fn lines(dir: &Path) -> usize {
    std::fs::read(dir.join("sweep.csv")).map_or(0, |b| b.iter().filter(|&&c| c == b'\n').count())
}

fn read(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Kills `kills` times at random moments (seeded), resuming each time; then finishes and checks.
fn soak(kills: usize, points: usize, seed: u64) {
    let dir = scratch_dir("epicyclic-soak-");
    let (reference, killed) = (dir.path().join("reference"), dir.path().join("killed"));
    let o = Command::new(env!("CARGO_BIN_EXE_epicyclic"))
        .args(args(&reference, points, "2"))
        .output()
        .expect("run");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut rng = fuzz::Rng::new(seed);
    let (mut landed, mut attempts, mut mid_run) = (0, 0, 0);
    let start = Instant::now();
    while landed < kills {
        attempts += 1;
        assert!(attempts < 20 * kills + 20, "only {landed} of {kills} kills landed in {attempts} attempts");
        let threads = if attempts % 2 == 0 { "1" } else { "2" };
        let before = lines(&killed);
        let mut child = spawn(&args(&killed, points, threads));
        // four kills in five land while rows are written (after the next row appears, plus a
        // random 0–60 ms); the fifth at a random moment from the start, start-up included
        if attempts % 5 == 0 {
            std::thread::sleep(Duration::from_millis(rng.below(400) as u64));
        } else {
            let deadline = Instant::now() + Duration::from_secs(120);
            while lines(&killed) <= before.max(1) && child.try_wait().expect("wait").is_none() {
                assert!(Instant::now() < deadline, "no new row in 120 s");
                std::thread::sleep(Duration::from_millis(1));
            }
            std::thread::sleep(Duration::from_millis(rng.below(60) as u64));
        }
        match child.try_wait().expect("wait") {
            Some(status) => {
                assert!(status.success(), "a resumed sweep failed: {status:?}");
                // it finished before the kill: start again from an earlier stage of the run
                let _ = std::fs::remove_dir_all(&killed);
            }
            None => {
                child.kill().expect("SIGKILL");
                child.wait().expect("reap");
                landed += 1;
                let rows = lines(&killed);
                mid_run += usize::from(rows > 1 && rows <= points * 4);
            }
        }
    }
    let o =
        Command::new(env!("CARGO_BIN_EXE_epicyclic")).args(args(&killed, points, "2")).output().expect("run");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    eprintln!(
        "{landed} kills landed in {attempts} starts ({mid_run} with part of the rows written), {:.1} s",
        start.elapsed().as_secs_f64()
    );
    // most kills must land while rows are being written, or the soak tests little
    assert!(2 * mid_run >= landed, "only {mid_run} of {landed} kills landed mid-run");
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
    soak(10, 300, 1);
}

#[test]
#[ignore = "100 kills (about a minute): cargo test --release -p epicyclic-cli --test sweep_soak -- --ignored --nocapture"]
fn sweep_killed_a_hundred_times_resumes_to_identical_files() {
    soak(100, 2000, 2);
}
