//! `sweep.parquet`: the sweep table as one Parquet row group, written with the parquet crate's
//! column writer (no arrow, no compression), from the same text cells as `sweep.csv`.
//!
//! Column types: `index` required INT64; integer axes optional INT64; float axes and every result
//! column optional DOUBLE (an empty CSV cell is a null); text columns optional BYTE_ARRAY with
//! the STRING logical type. The sweep definition (`sweep.json`) is stored in the file's key-value
//! metadata under `epicyclic.sweep`.

use anyhow::{Context, Result};
use epicyclic::study::{Column, ColumnKind};
use parquet::basic::{LogicalType, Repetition, Type as PhysicalType};
use parquet::data_type::{ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;
use std::path::Path;
use std::sync::Arc;

/// Writes `rows` (cells in the order of `columns`) to `path` atomically (temporary file + rename).
pub fn write(path: &Path, columns: &[Column], rows: &[&[String]], definition_json: &str) -> Result<()> {
    let tmp = super::store::temporary_path(path);
    write_file(&tmp, columns, rows, definition_json).with_context(|| format!("writing {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("renaming {} to {}", tmp.display(), path.display()))
}

fn schema(columns: &[Column]) -> Result<Type> {
    let fields = columns
        .iter()
        .map(|c| {
            let (physical, logical, repetition) = match c.kind {
                ColumnKind::Index => (PhysicalType::INT64, None, Repetition::REQUIRED),
                ColumnKind::Integer => (PhysicalType::INT64, None, Repetition::OPTIONAL),
                ColumnKind::Float => (PhysicalType::DOUBLE, None, Repetition::OPTIONAL),
                ColumnKind::Text => {
                    (PhysicalType::BYTE_ARRAY, Some(LogicalType::String), Repetition::OPTIONAL)
                }
            };
            Type::primitive_type_builder(&c.name, physical)
                .with_repetition(repetition)
                .with_logical_type(logical)
                .build()
                .map(Arc::new)
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Type::group_type_builder("sweep").with_fields(fields).build()?)
}

/// Values of the non-empty cells that parse, and the definition levels (1 = present, 0 = null).
fn present<T>(cells: impl Iterator<Item = Option<T>>) -> (Vec<T>, Vec<i16>) {
    let mut values = Vec::new();
    let mut levels = Vec::new();
    for cell in cells {
        levels.push(i16::from(cell.is_some()));
        values.extend(cell);
    }
    (values, levels)
}

fn write_file(path: &Path, columns: &[Column], rows: &[&[String]], definition_json: &str) -> Result<()> {
    let file = std::fs::File::create(path)?;
    let metadata = KeyValue::new("epicyclic.sweep".to_string(), definition_json.to_string());
    let props = WriterProperties::builder().set_key_value_metadata(Some(vec![metadata])).build();
    let mut writer = SerializedFileWriter::new(file, Arc::new(schema(columns)?), Arc::new(props))?;
    let mut group = writer.next_row_group()?;
    let mut k = 0;
    while let Some(mut column) = group.next_column()? {
        let kind = columns.get(k).map_or(ColumnKind::Text, |c| c.kind);
        let cells = rows.iter().map(|r| r.get(k).map(String::as_str).unwrap_or_default());
        match kind {
            ColumnKind::Index => {
                let values: Vec<i64> = cells.map(|s| s.parse().unwrap_or(-1)).collect();
                column.typed::<Int64Type>().write_batch(&values, None, None)?;
            }
            ColumnKind::Integer => {
                let (values, levels) = present(cells.map(|s| s.parse::<i64>().ok()));
                column.typed::<Int64Type>().write_batch(&values, Some(&levels), None)?;
            }
            ColumnKind::Float => {
                let (values, levels) = present(cells.map(|s| s.parse::<f64>().ok()));
                column.typed::<DoubleType>().write_batch(&values, Some(&levels), None)?;
            }
            ColumnKind::Text => {
                let (values, levels) =
                    present(cells.map(|s| (!s.is_empty()).then(|| ByteArray::from(s.as_bytes().to_vec()))));
                column.typed::<ByteArrayType>().write_batch(&values, Some(&levels), None)?;
            }
        }
        column.close()?;
        k += 1;
    }
    group.close()?;
    let file = writer.into_inner()?;
    file.sync_all()?;
    Ok(())
}
