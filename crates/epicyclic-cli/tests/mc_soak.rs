//! Monte Carlo soak: SIGKILL a running `epicyclic mc --out DIR` at random moments (in a chunk
//! write, the start-up, the final summary/report writing), resume it each time with the same
//! command, and compare with an uninterrupted run. Properties: every file of the directory
//! (manifest.json, every chunk, summary.json, report.md) is byte-identical to the uninterrupted
//! run's, no temporary file is left, and the chunks hold every sample index 0..n exactly once (no
//! record lost or duplicated); for Parquet and CSV records. An interrupted run extended to 2n
//! samples ends as an uninterrupted 2n run.
//!
//! The normal test run kills 10 times per record format; the soak of 100 kills per format is
//! `cargo test --release -p epicyclic-cli --test mc_soak -- --ignored --nocapture`
//! (also `bench/mc_soak.sh`).

mod common;
#[path = "../../epicyclic/tests/common/fuzz.rs"]
mod fuzz;
#[path = "common/soak.rs"]
mod soak;

use common::scratch_dir;
use soak::{assert_same_files, read, run_to_end, Target};
use std::path::{Path, PathBuf};

/// Samples per chunk: small, so that a run writes many chunks.
const CHUNK: usize = 512;

fn args(out: &Path, samples: usize, records: &str, threads: &str) -> Vec<String> {
    let tolerances = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/tolerances-class5.toml")
        .display()
        .to_string();
    let (samples, chunk, out) = (samples.to_string(), CHUNK.to_string(), out.display().to_string());
    let argv = ["mc", "--tolerances", &tolerances, "--samples", &samples, "--chunk-size", &chunk];
    let rest = ["--records", records, "--threads", threads, "--out", &out];
    argv.iter().chain(&rest).map(|s| s.to_string()).collect()
}

/// The complete chunk files in `dir` (a chunk is renamed into place only when complete), sorted.
fn chunk_files(dir: &Path) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir.join("chunks"))
        .map(|d| d.flatten().map(|e| e.path()).collect())
        .unwrap_or_default();
    out.retain(|p| p.extension().is_some_and(|e| e == "csv" || e == "parquet"));
    out.sort();
    out
}

fn chunk_count(dir: &Path) -> usize {
    chunk_files(dir).len()
}

/// The `sample` column (the first) of a chunk file.
fn sample_indices(path: &Path) -> Vec<i64> {
    if path.extension().is_some_and(|e| e == "csv") {
        let text = String::from_utf8(read(path)).expect("utf-8");
        return text
            .lines()
            .skip(1)
            .map(|l| l.split(',').next().unwrap_or_default().parse().expect("int"))
            .collect();
    }
    parquet_samples(path)
}

#[cfg(feature = "parquet")]
fn parquet_samples(path: &Path) -> Vec<i64> {
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use parquet::record::RowAccessor;
    let reader = SerializedFileReader::new(std::fs::File::open(path).expect("open")).expect("Parquet");
    let rows = reader.get_row_iter(None).expect("rows");
    rows.map(|r| r.expect("row").get_long(0).expect("sample")).collect()
}

#[cfg(not(feature = "parquet"))]
fn parquet_samples(path: &Path) -> Vec<i64> {
    panic!("{}: Parquet chunk in a build without Parquet", path.display())
}

/// Every sample 0..n exactly once, in order, across the chunks.
fn assert_every_sample_once(dir: &Path, samples: usize) {
    let all: Vec<i64> = chunk_files(dir).iter().flat_map(|p| sample_indices(p)).collect();
    assert_eq!(all.len(), samples, "records lost or duplicated");
    assert!(all.iter().enumerate().all(|(i, &s)| s == i as i64), "sample indices out of order or repeated");
}

/// Kills `kills` times at random moments (seeded), resuming each time; then finishes and checks.
fn soak(kills: usize, samples: usize, records: &str, seed: u64) {
    let dir = scratch_dir("epicyclic-mc-soak-");
    let (reference, killed) = (dir.path().join("reference"), dir.path().join("killed"));
    run_to_end(&args(&reference, samples, records, "2"));
    let start = std::time::Instant::now();
    let by_start =
        |out: &Path, start: usize| args(out, samples, records, if start % 2 == 0 { "1" } else { "2" });
    let total = samples.div_ceil(CHUNK);
    let target = Target {
        args: &by_start,
        progress: &chunk_count,
        total,
        after_unit_ms: 30,
        anytime_ms: 300,
        end_within: total,
    };
    let tally = soak::kill_repeatedly(&target, &killed, kills, &mut fuzz::Rng::new(seed));
    run_to_end(&args(&killed, samples, records, "2"));
    eprintln!("{records}: {tally:?}, {:.1} s", start.elapsed().as_secs_f64());
    // most kills must land while chunks are being written, or the soak tests little
    assert!(
        2 * tally.mid_run >= tally.landed,
        "only {} of {} kills landed mid-run",
        tally.mid_run,
        tally.landed
    );
    assert_same_files(&killed, &reference);
    assert_every_sample_once(&killed, samples);
}

#[cfg(feature = "parquet")]
#[test]
fn mc_parquet_killed_ten_times_resumes_to_identical_files() {
    soak(10, 24_000, "parquet", 11);
}

#[test]
fn mc_csv_killed_ten_times_resumes_to_identical_files() {
    soak(10, 24_000, "csv", 12);
}

#[cfg(feature = "parquet")]
#[test]
#[ignore = "100 kills: cargo test --release -p epicyclic-cli --test mc_soak -- --ignored --nocapture"]
fn mc_parquet_killed_a_hundred_times_resumes_to_identical_files() {
    soak(100, 100_000, "parquet", 21);
}

#[test]
#[ignore = "100 kills: cargo test --release -p epicyclic-cli --test mc_soak -- --ignored --nocapture"]
fn mc_csv_killed_a_hundred_times_resumes_to_identical_files() {
    soak(100, 100_000, "csv", 22);
}

/// A run of n samples killed (three times) and then extended to 2n, itself killed once, ends
/// with the files of an uninterrupted 2n run: the complete chunks of the n run are kept (prefix
/// property) and its partial last chunk is recomputed in full.
#[test]
fn interrupted_run_extended_to_twice_the_samples_matches_an_uninterrupted_one() {
    let n = 10_000; // not a multiple of the chunk size: the n run's last chunk is partial
    let dir = scratch_dir("epicyclic-mc-extend-");
    let (reference, killed) = (dir.path().join("reference"), dir.path().join("killed"));
    run_to_end(&args(&reference, 2 * n, "csv", "2"));
    let by_start = |out: &Path, _: usize| args(out, n, "csv", "2");
    let target = Target {
        args: &by_start,
        progress: &chunk_count,
        total: n.div_ceil(CHUNK),
        after_unit_ms: 10,
        anytime_ms: 100,
        end_within: n.div_ceil(CHUNK),
    };
    soak::kill_repeatedly(&target, &killed, 3, &mut fuzz::Rng::new(3));
    assert!(!killed.join("summary.json").exists(), "the n run was not left interrupted");
    let kept = chunk_count(&killed);
    let mut child = soak::spawn(&args(&killed, 2 * n, "csv", "1"));
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(120);
    while chunk_count(&killed) <= kept && child.try_wait().expect("wait").is_none() {
        assert!(std::time::Instant::now() < deadline, "no progress in 120 s");
        std::thread::sleep(std::time::Duration::from_millis(1));
    }
    let _ = child.kill();
    child.wait().expect("reap");
    run_to_end(&args(&killed, 2 * n, "csv", "2"));
    assert_same_files(&killed, &reference);
    assert_every_sample_once(&killed, 2 * n);
}

/// What a kill during the final writing leaves (each file is written to `NAME.tmp`, synced and
/// renamed): a partial `summary.json.tmp` and no summary or report; or the summary and a partial
/// `report.md.tmp`; or, with them, a missing last chunk beside a partial chunk `.tmp` (the state
/// of an extension killed early). The same command then ends with the uninterrupted run's files
/// and no temporary file.
#[test]
fn kill_states_of_the_final_writing_resume_to_identical_files() {
    let samples = 3000;
    let dir = scratch_dir("epicyclic-mc-final-");
    let (reference, killed) = (dir.path().join("reference"), dir.path().join("killed"));
    run_to_end(&args(&reference, samples, "csv", "2"));
    let copy = |name: &str| std::fs::copy(reference.join(name), killed.join(name)).map(|_| ()).expect("copy");
    let partial = |name: &str, of: &str| {
        let bytes = read(&reference.join(of));
        std::fs::write(killed.join(name), &bytes[..bytes.len() / 2]).expect("write");
    };
    let states: [&dyn Fn(); 3] = [
        &|| partial("summary.json.tmp", "summary.json"),
        &|| {
            copy("summary.json");
            partial("report.md.tmp", "report.md");
        },
        &|| {
            copy("summary.json");
            copy("report.md");
            let last = chunk_files(&reference).pop().expect("a chunk");
            let name = last.file_name().and_then(|n| n.to_str()).expect("name").to_string();
            std::fs::remove_file(killed.join("chunks").join(&name)).expect("remove");
            partial(&format!("chunks/{name}.tmp"), &format!("chunks/{name}"));
        },
    ];
    for (k, state) in states.iter().enumerate() {
        let _ = std::fs::remove_dir_all(&killed);
        run_to_end(&args(&killed, samples, "csv", "2"));
        for name in ["summary.json", "report.md"] {
            std::fs::remove_file(killed.join(name)).expect("remove");
        }
        state();
        run_to_end(&args(&killed, samples, "csv", "1"));
        assert_same_files(&killed, &reference);
        assert_every_sample_once(&killed, samples);
        eprintln!("state {k}: resumed to identical files");
    }
}
