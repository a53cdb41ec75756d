//! The library path of `epicyclic mc` per sample: the records of N samples of the default train
//! computed in memory on one thread (draws, coefficients, grid, certified extrema; no summary,
//! no I/O). `bench/run_mc_baseline.sh` runs it beside the whole command and the numpy pipeline.
//!
//! ```text
//! cargo run --release -p epicyclic --example mc_throughput -- examples/tolerances-fixed-6um.toml 200000
//! ```

use epicyclic::study::monte_carlo::{MonteCarlo, ToleranceSpec};
use std::time::Instant;

/// User + system CPU time of this process [s] from /proc/self/stat (clock ticks of 10 ms).
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // fields after the command name in parentheses; utime and stime are fields 14 and 15
    let rest = stat.rsplit_once(')')?.1;
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let ticks: f64 = fields.get(11)?.parse::<f64>().ok()? + fields.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let path = args.get(1).map_or("examples/tolerances-fixed-6um.toml", String::as_str);
    let samples: u64 = match args.get(2) {
        Some(n) => n.replace('_', "").parse()?,
        None => 200_000,
    };
    let train = epicyclic::model::preset("paper")?.validate()?;
    let spec = ToleranceSpec::from_toml_str(&std::fs::read_to_string(path)?)?;
    let mc = MonteCarlo::new(&train, spec.validate(&train)?)?;
    let (cpu0, t0) = (cpu_seconds(), Instant::now());
    let records = mc.records(0..samples, 0);
    let wall = t0.elapsed().as_secs_f64();
    let cpu = cpu_seconds().zip(cpu0).map(|(b, a)| b - a);
    let col = mc.layout.lsc_column(0);
    let mean = records.column(col).iter().sum::<f64>() / samples.max(1) as f64;
    let per = |s: f64| 1e6 * s / samples.max(1) as f64;
    print!(
        "library path, {samples} samples in memory, one thread: {wall:.3} s wall = {:.2} us/sample",
        per(wall)
    );
    if let Some(cpu) = cpu {
        print!(" ({cpu:.2} s CPU = {:.2} us/sample)", per(cpu));
    }
    println!("; stage-1 LSC mean {mean:.6}");
    Ok(())
}
