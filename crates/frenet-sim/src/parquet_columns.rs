//! Named f64 columns as Parquet (`timeseries.parquet`, docs/outputs.md): one REQUIRED DOUBLE
//! column per name, PLAIN encoded, one row group, no compression (the parquet crate without
//! codecs or Arrow, as the sweep table). Values are stored as their IEEE bits, so what is read
//! back equals what was written bit for bit.

use std::fs::File;
use std::path::Path;
use std::sync::Arc;

use parquet::basic::{Encoding, Repetition, Type as PhysicalType};
use parquet::column::reader::ColumnReader;
use parquet::data_type::DoubleType;
use parquet::file::properties::WriterProperties;
use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;

/// A failure reading or writing a Parquet file: the file and what went wrong.
#[derive(Debug, thiserror::Error)]
#[error("{file}: {message}")]
pub struct ParquetError {
    pub file: String,
    pub message: String,
}

fn error(path: &Path, message: impl ToString) -> ParquetError {
    ParquetError {
        file: path.display().to_string(),
        message: message.to_string(),
    }
}

/// Writes `rows` rows of `names.len()` columns to `path`; `column(j, out)` fills `out` with
/// column j (cleared before each call).
pub fn write_columns(
    path: &Path,
    names: &[String],
    rows: usize,
    mut column: impl FnMut(usize, &mut Vec<f64>),
) -> Result<(), ParquetError> {
    let pq = |e: parquet::errors::ParquetError| error(path, e);
    let fields = names
        .iter()
        .map(|n| {
            Type::primitive_type_builder(n, PhysicalType::DOUBLE)
                .with_repetition(Repetition::REQUIRED)
                .build()
                .map(Arc::new)
        })
        .collect::<Result<Vec<_>, _>>()
        .map_err(pq)?;
    let schema = Arc::new(
        Type::group_type_builder("timeseries")
            .with_fields(fields)
            .build()
            .map_err(pq)?,
    );
    // Doubles of a trajectory rarely repeat: a dictionary would only cost time.
    let props = WriterProperties::builder()
        .set_dictionary_enabled(false)
        .set_encoding(Encoding::PLAIN)
        .set_max_row_group_row_count(Some(rows.max(1)))
        .build();
    let file = File::create(path).map_err(|e| error(path, e))?;
    let mut writer = SerializedFileWriter::new(file, schema, Arc::new(props)).map_err(pq)?;
    let mut group = writer.next_row_group().map_err(pq)?;
    let mut values = Vec::with_capacity(rows);
    let mut j = 0;
    while let Some(mut col) = group.next_column().map_err(pq)? {
        values.clear();
        column(j, &mut values);
        if values.len() != rows {
            return Err(error(
                path,
                format!(
                    "column {} has {} rows, expected {rows}",
                    names[j],
                    values.len()
                ),
            ));
        }
        col.typed::<DoubleType>()
            .write_batch(&values, None, None)
            .map_err(pq)?;
        col.close().map_err(pq)?;
        j += 1;
    }
    group.close().map_err(pq)?;
    writer.close().map_err(pq)?;
    Ok(())
}

/// Reads a file written by [`write_columns`] (or any Parquet file of flat DOUBLE columns
/// without nulls): the column names and the columns. Anything else is refused with the file
/// and the column.
pub fn read_columns(path: &Path) -> Result<(Vec<String>, Vec<Vec<f64>>), ParquetError> {
    let pq = |e: parquet::errors::ParquetError| error(path, e);
    let file = File::open(path).map_err(|e| error(path, format!("cannot open: {e}")))?;
    let reader = SerializedFileReader::new(file).map_err(pq)?;
    let meta = reader.metadata();
    let schema = meta.file_metadata().schema_descr();
    let mut names = Vec::with_capacity(schema.num_columns());
    for c in schema.columns() {
        let name = c.path().string();
        if c.physical_type() != PhysicalType::DOUBLE
            || c.max_def_level() != 0
            || c.max_rep_level() != 0
        {
            return Err(error(
                path,
                format!(
                    "column '{name}': expected a required DOUBLE column, found {} (definition level {}, repetition level {})",
                    c.physical_type(),
                    c.max_def_level(),
                    c.max_rep_level()
                ),
            ));
        }
        names.push(name);
    }
    let rows = meta.file_metadata().num_rows().max(0) as usize;
    let mut cols: Vec<Vec<f64>> = (0..names.len()).map(|_| Vec::with_capacity(rows)).collect();
    for g in 0..reader.num_row_groups() {
        let group = reader.get_row_group(g).map_err(pq)?;
        let in_group = group.metadata().num_rows().max(0) as usize;
        for (j, col) in cols.iter_mut().enumerate() {
            let ColumnReader::DoubleColumnReader(mut r) = group.get_column_reader(j).map_err(pq)?
            else {
                return Err(error(path, format!("column '{}': not DOUBLE", names[j])));
            };
            let start = col.len();
            while col.len() - start < in_group {
                let (records, _, _) = r
                    .read_records(in_group - (col.len() - start), None, None, col)
                    .map_err(pq)?;
                if records == 0 {
                    break;
                }
            }
            if col.len() - start != in_group {
                return Err(error(
                    path,
                    format!(
                        "column '{}': row group {g} holds {} values, expected {in_group}",
                        names[j],
                        col.len() - start
                    ),
                ));
            }
        }
    }
    Ok((names, cols))
}
