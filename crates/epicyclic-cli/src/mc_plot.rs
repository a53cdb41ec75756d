//! `mc --plot`: the stage-1 LSC histogram with the K_γ lines, and the ranking of the error
//! groups by their exact linear variance share.

use crate::mc_report::Report;
use crate::plot::{Axis, LineChart, Series};
use anyhow::Result;
use std::path::{Path, PathBuf};

/// Writes `DIR/mc_histogram.{png,svg}` and `DIR/mc_ranking.{png,svg}`.
pub fn write(dir: &Path, report: &Report) -> Result<Vec<PathBuf>> {
    let mut written = Vec::new();
    let st = &report.summary.stages[0];
    let h = &st.histogram;
    let width = (h.high - h.low) / h.counts.len() as f64;
    let n = report.summary.samples as f64;
    let mut steps = Vec::with_capacity(2 * h.counts.len());
    for (i, &c) in h.counts.iter().enumerate() {
        let density = c as f64 / (n * width);
        steps.push((h.low + i as f64 * width, density));
        steps.push((h.low + (i + 1) as f64 * width, density));
    }
    let top = h.counts.iter().rposition(|&c| c > 0).map_or(h.high, |i| h.low + (i + 2) as f64 * width);
    let mut chart = LineChart::new(
        &format!("Stage-1 load-sharing coefficient, {} samples", report.summary.samples),
        Axis::new("LSC", "–").with_range(1.0, top.max(1.0 + width)),
        Axis::new("probability density", "1/LSC"),
    );
    chart.push(Series::line("histogram", steps));
    for t in &report.summary.k_gamma_tables {
        let short = t.source.split(" (").next().unwrap_or(t.source);
        chart.vline(t.k_gamma, &format!("K_γ {short} = {:.2}", t.k_gamma));
    }
    chart.vline(st.p95, &format!("P95 = {:.4}", st.p95));
    chart.vline(st.p99, &format!("P99 = {:.4}", st.p99));
    written.extend(chart.write(&dir.join("mc_histogram"))?);
    let shares = report.linear_shares;
    let mut chart = LineChart::new(
        "Error sources ranked by linear variance share, mesh (1,1)",
        Axis::new("variance share", "–")
            .with_range(0.0, shares.first().map_or(1.0, |g| g.share * 1.1).max(0.01)),
        Axis::new("rank (1 = largest)", "–").with_range(-(shares.len() as f64) - 0.5, -0.5),
    );
    for (r, g) in shares.iter().enumerate() {
        let y = -(r as f64) - 1.0;
        let bar: Vec<(f64, f64)> = [-0.3, -0.15, 0.0, 0.15, 0.3]
            .iter()
            .flat_map(|dy| [(0.0, y + dy), (g.share, y + dy), (0.0, y + dy)])
            .collect();
        chart.push(Series::line(&format!("{}. {} ({:.3})", r + 1, g.group, g.share), bar));
    }
    written.extend(chart.write(&dir.join("mc_ranking"))?);
    Ok(written)
}
