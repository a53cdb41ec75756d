//! The flat table of a study: column names, their kinds, and every row as text cells.
//!
//! Columns, in order:
//!
//! | column | meaning |
//! |---|---|
//! | `index` | grid index |
//! | one per axis, named by its path | the axis value (TOML text) |
//! | `method` | `exact`, `hht` or `dopri5` |
//! | `status` | `ok` or `failed` |
//! | `stage{k}_lsc` | stage LSC Ω_k |
//! | `stage{k}_peak_lsc` | N max F / Σ⟨F⟩ |
//! | `mean_output_torque_nm` | mean torque delivered to the output [N·m] |
//! | `stage{k}_star{i}_max_lsc`, `_min_lsc` | extremes of star i's instantaneous LSC |
//! | `stage{k}_star{i}_mean_force_n` | window mean of star i's mesh force [N] |
//! | `error` | why a point failed (empty when `ok`) |
//! | `warnings` | the point's warnings ([`SweepRow::warnings`]: those `epicyclic run` or `simulate` gives for its model, e.g. tension in a linear mesh, a resonance), joined by [`WARNING_SEPARATOR`]; empty when none |
//!
//! `warnings` is one text cell so that the table stays one row per point: in pandas,
//! `df[df.warnings.notna()]` are the points with a warning and
//! `df.warnings.str.split(" | ")` gives each point's list (an empty CSV cell, or a Parquet
//! null, reads as a missing value). No warning text contains the separator.
//!
//! For a model in the topology form (PLANETARY.md) a stage is a mesh group (`stage1` the first
//! group, as `sharing.stages[]` of `epicyclic run`) and a star a planet of the set.
//!
//! Numbers are written as the shortest text that reads back to the same `f64` bits, so a table
//! is a lossless and byte-for-byte deterministic record of the rows. Cells of a failed point, and
//! of stars beyond a point's star count, are empty. No cell contains a line break.

use super::{Grid, SweepRow, ValueKind};

/// Separator of the messages in a `warnings` cell.
pub const WARNING_SEPARATOR: &str = " | ";

/// Number of stages of the two-stage star train ([`crate::model::GearTrain::stages`]).
const STAGES: usize = 2;

/// `status` of a solved point.
pub const STATUS_OK: &str = "ok";
/// `status` of a failed point.
pub const STATUS_FAILED: &str = "failed";

/// The type of a column, for typed writers (Parquet).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColumnKind {
    /// The grid index (unsigned integer, never empty).
    Index,
    /// Integers (axis of integers).
    Integer,
    /// Floats; an empty cell is a missing value.
    Float,
    /// Text; an empty cell is a missing value.
    Text,
}

/// One column of the table.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Column {
    /// Header name.
    pub name: String,
    /// Type of the cells.
    pub kind: ColumnKind,
}

/// The shape of a study's table: its axes and how many stars get columns.
#[derive(Debug, Clone, PartialEq)]
pub struct RowLayout {
    params: Vec<(String, ValueKind)>,
    stars: usize,
    stages: usize,
}

/// A float as the shortest text that reads back to the same bits (`1.2649243`, `1e-7`, `NaN`).
pub fn format_float(v: f64) -> String {
    format!("{v:?}")
}

impl RowLayout {
    /// The layout for `grid`'s axes with `stars` star columns per stage and quantity.
    pub fn new(grid: &Grid, stars: usize) -> Self {
        Self::with_stages(grid, STAGES, stars)
    }

    /// The layout for `grid`'s axes with `stages` stages (mesh groups) and `stars` star (planet)
    /// columns per stage and quantity.
    pub fn with_stages(grid: &Grid, stages: usize, stars: usize) -> Self {
        let params = grid.axes().iter().map(|a| (a.path.clone(), a.value_kind())).collect();
        Self { params, stars, stages }
    }

    /// Number of stages (mesh groups).
    pub fn stages(&self) -> usize {
        self.stages
    }

    /// Number of star columns per stage and quantity.
    pub fn stars(&self) -> usize {
        self.stars
    }

    /// Every column, in order.
    pub fn columns(&self) -> Vec<Column> {
        let col = |name: String, kind| Column { name, kind };
        let mut out = vec![col("index".into(), ColumnKind::Index)];
        for (path, kind) in &self.params {
            let kind = match kind {
                ValueKind::Integer => ColumnKind::Integer,
                ValueKind::Float => ColumnKind::Float,
                ValueKind::Text => ColumnKind::Text,
            };
            out.push(col(path.clone(), kind));
        }
        out.push(col("method".into(), ColumnKind::Text));
        out.push(col("status".into(), ColumnKind::Text));
        for k in 1..=self.stages {
            out.push(col(format!("stage{k}_lsc"), ColumnKind::Float));
        }
        for k in 1..=self.stages {
            out.push(col(format!("stage{k}_peak_lsc"), ColumnKind::Float));
        }
        out.push(col("mean_output_torque_nm".into(), ColumnKind::Float));
        for k in 1..=self.stages {
            for quantity in ["max_lsc", "min_lsc", "mean_force_n"] {
                for i in 1..=self.stars {
                    out.push(col(format!("stage{k}_star{i}_{quantity}"), ColumnKind::Float));
                }
            }
        }
        out.push(col("error".into(), ColumnKind::Text));
        out.push(col("warnings".into(), ColumnKind::Text));
        out
    }

    /// The header names.
    pub fn header(&self) -> Vec<String> {
        self.columns().into_iter().map(|c| c.name).collect()
    }

    /// The cells of `row`, one per column.
    pub fn record(&self, row: &SweepRow) -> Vec<String> {
        let mut out = vec![row.index.to_string()];
        out.extend(row.values.iter().map(|v| one_line(v)));
        out.push(row.method.name().to_string());
        let status = if row.is_ok() { STATUS_OK } else { STATUS_FAILED };
        out.push(status.to_string());
        let blank = 2 * self.stages + 1 + self.stages * 3 * self.stars;
        match &row.result {
            Ok(sharing) => {
                let stage = |k: usize| sharing.stages.get(k);
                for k in 0..self.stages {
                    out.push(stage(k).map_or_else(String::new, |s| format_float(s.lsc)));
                }
                for k in 0..self.stages {
                    out.push(stage(k).map_or_else(String::new, |s| format_float(s.peak_lsc)));
                }
                out.push(format_float(sharing.mean_output_torque_nm));
                for k in 0..self.stages {
                    let empty = Vec::new();
                    let (max, min, mean) = stage(k)
                        .map_or((&empty, &empty, &empty), |s| (&s.star_max, &s.star_min, &s.mean_force_n));
                    for values in [max, min, mean] {
                        out.extend(
                            (0..self.stars)
                                .map(|i| values.get(i).map_or_else(String::new, |&v| format_float(v))),
                        );
                    }
                }
                out.push(String::new());
            }
            Err(message) => {
                out.extend(std::iter::repeat_n(String::new(), blank));
                out.push(one_line(message));
            }
        }
        out.push(one_line(&row.warnings.join(WARNING_SEPARATOR)));
        out
    }
}

/// `text` with line breaks replaced by spaces (one record per line in line-oriented files).
fn one_line(text: &str) -> String {
    text.replace(['\r', '\n'], " ")
}
