//! Monte Carlo record chunks as Parquet with the `parquet` crate's column writer (no arrow, no
//! compression), like `sweep.parquet`: `sample` INT64, floats DOUBLE, star numbers INT64, flags
//! BOOLEAN, all required; the chunk's range and checksum in the key-value metadata under
//! `epicyclic.chunk`.

use anyhow::{anyhow, Result};
use epicyclic::study::monte_carlo::{ColumnType, RecordLayout, Records};
use parquet::basic::{Repetition, Type as PhysicalType};
use parquet::data_type::{BoolType, DoubleType, Int64Type};
use parquet::file::metadata::KeyValue;
use parquet::file::properties::{EnabledStatistics, WriterProperties};
use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::file::writer::SerializedFileWriter;
use parquet::record::RowAccessor;
use parquet::schema::types::Type;
use std::path::Path;
use std::sync::Arc;

fn physical(t: ColumnType) -> PhysicalType {
    match t {
        ColumnType::Float => PhysicalType::DOUBLE,
        ColumnType::Flag => PhysicalType::BOOLEAN,
        ColumnType::Index | ColumnType::Integer => PhysicalType::INT64,
    }
}

fn schema(layout: &RecordLayout) -> Result<Type> {
    let fields = layout
        .names
        .iter()
        .zip(&layout.types)
        .map(|(n, &t)| {
            Type::primitive_type_builder(n, physical(t))
                .with_repetition(Repetition::REQUIRED)
                .build()
                .map(Arc::new)
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Type::group_type_builder("mc_records").with_fields(fields).build()?)
}

/// Writes `records` to `path` (the caller renames it into place).
pub fn write(path: &Path, records: &Records, layout: &RecordLayout, checksum: u64) -> Result<()> {
    let file = std::fs::File::create(path)?;
    let meta = format!(
        "{{\"start\":{},\"rows\":{},\"checksum\":\"{checksum:016x}\"}}",
        records.start,
        records.rows()
    );
    // plain encoding without dictionaries or page statistics: the float columns are all distinct
    // values (a dictionary only costs hashing before the writer falls back), and the readers
    // (ours, pandas, polars, DuckDB) need neither
    let props = WriterProperties::builder()
        .set_key_value_metadata(Some(vec![KeyValue::new("epicyclic.chunk".to_string(), meta)]))
        .set_dictionary_enabled(false)
        .set_statistics_enabled(EnabledStatistics::None)
        .build();
    let mut writer = SerializedFileWriter::new(file, Arc::new(schema(layout)?), Arc::new(props))?;
    let mut group = writer.next_row_group()?;
    let mut k = 0;
    while let Some(mut column) = group.next_column()? {
        let values = records.column(k);
        match layout.types[k] {
            ColumnType::Float => {
                column.typed::<DoubleType>().write_batch(&values, None, None)?;
            }
            ColumnType::Flag => {
                let v: Vec<bool> = values.iter().map(|&x| x != 0.0).collect();
                column.typed::<BoolType>().write_batch(&v, None, None)?;
            }
            ColumnType::Index | ColumnType::Integer => {
                let v: Vec<i64> = values.iter().map(|&x| x as i64).collect();
                column.typed::<Int64Type>().write_batch(&v, None, None)?;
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

/// Reads a chunk written by [`write`] back into records.
pub fn read(path: &Path, layout: &RecordLayout) -> Result<Records> {
    let reader = SerializedFileReader::new(std::fs::File::open(path)?)?;
    let mut values = Vec::new();
    for row in reader.get_row_iter(None)? {
        let row = row?;
        for (c, t) in layout.types.iter().enumerate() {
            let v = match t {
                ColumnType::Float => row.get_double(c)?,
                ColumnType::Flag => f64::from(u8::from(row.get_bool(c)?)),
                ColumnType::Index | ColumnType::Integer => row.get_long(c)? as f64,
            };
            values.push(v);
        }
        if row.len() != layout.width() {
            return Err(anyhow!("{} columns, expected {}", row.len(), layout.width()));
        }
    }
    Ok(Records { start: 0, width: layout.width(), values })
}
