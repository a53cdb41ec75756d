//! `sweep --plot`: stage LSC (and, with `--per-star`, each star's maximum LSC) against the first
//! swept parameter, one curve per stage and per combination of the other parameters' values.

use crate::plot::{Axis, LineChart, Series};
use anyhow::Result;
use epicyclic::study::Column;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// At most this many curve groups (combinations of the other axes) in one chart.
const MAX_GROUPS: usize = 8;

/// Writes `DIR/sweep_lsc.{png,svg}` (and `DIR/sweep_star_lsc.{png,svg}` with `per_star`).
/// Rows are the text cells of `sweep.csv`; `paths` the swept fields in axis order. Returns the
/// files written, or nothing when the first parameter is not numeric.
pub fn write(
    dir: &Path,
    columns: &[Column],
    rows: &[&[String]],
    paths: &[String],
    per_star: bool,
) -> Result<Vec<PathBuf>> {
    let col = |name: &str| columns.iter().position(|c| c.name == name);
    let Some(x_col) = paths.first().and_then(|p| col(p)) else { return Ok(Vec::new()) };
    let others: Vec<usize> = paths[1..].iter().filter_map(|p| col(p)).collect();
    let x_of = |r: &[String]| r[x_col].parse::<f64>().ok();
    if rows.iter().any(|r| x_of(r).is_none()) {
        return Ok(Vec::new());
    }
    let mut groups: BTreeMap<String, Vec<&[String]>> = BTreeMap::new();
    for r in rows {
        let key =
            others.iter().map(|&c| format!("{}={}", columns[c].name, r[c])).collect::<Vec<_>>().join(", ");
        groups.entry(key).or_default().push(r);
    }
    let x_axis = Axis::new(&paths[0], "model-file units");
    let mut written = Vec::new();
    let lsc_cols: Vec<(String, usize)> =
        (1..=2).filter_map(|k| col(&format!("stage{k}_lsc")).map(|c| (format!("stage {k}"), c))).collect();
    let mut chart =
        LineChart::new("Stage load-sharing coefficient", x_axis.clone(), Axis::new("stage LSC", "–"));
    add_curves(&mut chart, &groups, &lsc_cols, x_of);
    written.extend(chart.write(&dir.join("sweep_lsc"))?);
    if per_star {
        let star_cols: Vec<(String, usize)> = columns
            .iter()
            .enumerate()
            .filter_map(|(i, c)| {
                let rest = c.name.strip_suffix("_max_lsc")?;
                Some((rest.replace('_', " "), i))
            })
            .collect();
        let mut chart = LineChart::new(
            "Largest LSC of each star",
            x_axis,
            Axis::new("maximum load-sharing coefficient", "–"),
        );
        add_curves(&mut chart, &groups, &star_cols, x_of);
        written.extend(chart.write(&dir.join("sweep_star_lsc"))?);
    }
    Ok(written)
}

fn add_curves(
    chart: &mut LineChart,
    groups: &BTreeMap<String, Vec<&[String]>>,
    value_cols: &[(String, usize)],
    x_of: impl Fn(&[String]) -> Option<f64>,
) {
    for (key, rows) in groups.iter().take(MAX_GROUPS) {
        for (name, c) in value_cols {
            let mut pts: Vec<(f64, f64)> =
                rows.iter().filter_map(|r| Some((x_of(r)?, r[*c].parse::<f64>().ok()?))).collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            let label = if key.is_empty() { name.clone() } else { format!("{name}, {key}") };
            chart.push(Series::line(&label, pts.clone()));
            chart.push(Series::markers("", pts));
        }
    }
}
