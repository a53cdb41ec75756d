//! Timing helpers of the plain (non-criterion) benchmark harnesses.

use std::time::Instant;

/// Median of the samples.
pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Median wall time [s] of `runs` calls of `f`.
pub fn time<F: FnMut()>(runs: usize, mut f: F) -> f64 {
    median(
        (0..runs)
            .map(|_| {
                let t = Instant::now();
                f();
                t.elapsed().as_secs_f64()
            })
            .collect(),
    )
}

/// CPU time of this process so far [s] (user + system, all threads), from /proc/self/stat on
/// Linux; `None` elsewhere. On a shared machine it is steadier than wall time.
#[allow(dead_code)]
pub fn process_cpu_s() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let fields: Vec<&str> = stat.rsplit(')').next()?.split_whitespace().collect();
    let ticks = fields.get(11)?.parse::<f64>().ok()? + fields.get(12)?.parse::<f64>().ok()?;
    // the kernel reports clock ticks of 1/100 s (USER_HZ) on every Linux platform
    Some(ticks / 100.0)
}

/// Medians of wall time and of process CPU time [s] of `runs` calls of `f` (CPU NaN when
/// unavailable).
#[allow(dead_code)]
pub fn time_wall_cpu<F: FnMut()>(runs: usize, mut f: F) -> (f64, f64) {
    let mut wall = Vec::new();
    let mut cpu = Vec::new();
    for _ in 0..runs {
        let c = process_cpu_s();
        let t = Instant::now();
        f();
        wall.push(t.elapsed().as_secs_f64());
        cpu.push(match (c, process_cpu_s()) {
            (Some(a), Some(b)) => b - a,
            _ => f64::NAN,
        });
    }
    (median(wall), median(cpu))
}
