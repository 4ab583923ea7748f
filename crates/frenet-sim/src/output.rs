//! Writing a run: `timeseries.csv` (or `.parquet`) and `summary.json` (formats in
//! docs/outputs.md).

use std::io::Write;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::csv_rows::{CsvText, RowFormat};
use crate::metrics::Metrics;
use crate::recorder::Recorder;
use crate::run::{RunResult, RunStats};
use crate::scenario::Scenario;
use crate::termination::Termination;

/// Writes the time series as CSV: a header of column names, then one row per sample. Numbers
/// are their shortest round-trip form (zmij; an integral value without its `.0`: `0`, `30`,
/// `-0`; exponents as ryu wrote them, `1e16` not `1e+16`), so
/// a value read back is the recorded one bit for bit and the same run gives byte-identical
/// files. Rows are assembled as bytes, without `core::fmt` per value (issue 17).
///
/// Called from outside rayon's pool (nothing else running in parallel, `frenet run
/// --no-plots`), the rows are cut into one part per worker: the first streamed to `w` while
/// the others are formatted into memory on the other workers, then written in order; the
/// bytes are the same. Within the pool (beside the figures, in a sweep's worker) it streams
/// on the calling thread: the other workers have their own work, and one synchronization
/// per part rather than per block keeps a loaded machine from serializing the handoffs.
pub fn write_timeseries_csv(w: &mut (dyn Write + Send), rec: &Recorder) -> std::io::Result<()> {
    // Parts of fewer rows than this are not worth a thread.
    const MIN_PART_ROWS: usize = 2048;
    let parts = if rayon::current_thread_index().is_none() {
        rayon::current_num_threads().clamp(1, (rec.rows() / MIN_PART_ROWS).max(1))
    } else {
        1
    };
    write_timeseries_csv_in_parts(w, rec, parts)
}

/// [`write_timeseries_csv`] with the rows cut into `parts` (at least one): the first streamed,
/// the others formatted in parallel into memory. The bytes do not depend on `parts`.
pub fn write_timeseries_csv_in_parts(
    w: &mut (dyn Write + Send),
    rec: &Recorder,
    parts: usize,
) -> std::io::Result<()> {
    use rayon::prelude::*;
    let mut header = rec.names().join(",").into_bytes();
    header.push(b'\n');
    let width = rec.width.max(1);
    let rows = rec.data.len() / width;
    let parts = parts.max(1);
    let part_rows = rows.div_ceil(parts).max(1);
    let mut chunks = rec.data[..rows * width].chunks(part_rows * width);
    let first = chunks.next().unwrap_or(&[]);
    let rest: Vec<&[f64]> = chunks.collect();
    let format = RowFormat::new(rec.names());
    let mut stream = || -> std::io::Result<()> {
        w.write_all(&header)?;
        // Blocks of rows formatted into one reused buffer, each written whole.
        const BLOCK_ROWS: usize = 512;
        let mut text = CsvText::for_rows(BLOCK_ROWS, width);
        for block in first.chunks(BLOCK_ROWS * width) {
            text.clear();
            format.format_rows(&mut text, block);
            w.write_all(text.as_bytes())?;
        }
        Ok(())
    };
    if rest.is_empty() {
        return stream();
    }
    let (streamed, texts) = rayon::join(&mut stream, || {
        rest.par_iter()
            .map(|part| {
                let mut text = CsvText::for_rows(part.len() / width, width);
                format.format_rows(&mut text, part);
                text
            })
            .collect::<Vec<CsvText>>()
    });
    streamed?;
    texts
        .iter()
        .try_for_each(|text| w.write_all(text.as_bytes()))?;
    w.flush()
}

/// Writes the time series as `timeseries.parquet` ([`crate::parquet_columns`]): the columns
/// of the CSV, each a DOUBLE column, the same values bit for bit.
pub fn write_timeseries_parquet(
    path: &Path,
    rec: &Recorder,
) -> Result<(), crate::parquet_columns::ParquetError> {
    crate::parquet_columns::write_columns(path, rec.names(), rec.rows(), |j, out| {
        out.extend(rec.column(j))
    })
}

/// The file format of the time series (`[output] format`, docs/outputs.md).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum TimeseriesFormat {
    #[default]
    Csv,
    Parquet,
}

impl TimeseriesFormat {
    pub fn parse(name: &str) -> Option<Self> {
        match name {
            "csv" => Some(TimeseriesFormat::Csv),
            "parquet" => Some(TimeseriesFormat::Parquet),
            _ => None,
        }
    }

    /// `timeseries.csv` or `timeseries.parquet`.
    pub fn file_name(self) -> &'static str {
        match self {
            TimeseriesFormat::Csv => "timeseries.csv",
            TimeseriesFormat::Parquet => "timeseries.parquet",
        }
    }
}

/// A file of the results could not be written.
#[derive(Debug, thiserror::Error)]
#[error("cannot write {file}: {message}")]
pub struct WriteError {
    pub file: String,
    pub message: String,
}

/// Writes the time series into `dir` in `format`; returns the file written.
pub fn write_timeseries(
    dir: &Path,
    rec: &Recorder,
    format: TimeseriesFormat,
) -> Result<PathBuf, WriteError> {
    let path = dir.join(format.file_name());
    let err = |message: String| WriteError {
        file: path.display().to_string(),
        message,
    };
    match format {
        TimeseriesFormat::Csv => {
            let mut f = std::fs::File::create(&path).map_err(|e| err(e.to_string()))?;
            write_timeseries_csv(&mut f, rec).map_err(|e| err(e.to_string()))?;
        }
        TimeseriesFormat::Parquet => {
            write_timeseries_parquet(&path, rec).map_err(|e| err(e.message))?;
        }
    }
    Ok(path)
}

/// The contents of `summary.json`.
#[derive(Clone, Debug, Serialize)]
pub struct Summary<'a> {
    /// The frenet version that produced it.
    pub frenet_version: &'static str,
    /// The scenario as resolved (every default filled in).
    pub scenario: &'a Scenario,
    pub termination: &'a Termination,
    pub metrics: &'a Metrics,
    pub stats: &'a RunStats,
}

impl<'a> Summary<'a> {
    pub fn new(scenario: &'a Scenario, result: &'a RunResult) -> Self {
        Summary {
            frenet_version: env!("CARGO_PKG_VERSION"),
            scenario,
            termination: &result.termination,
            metrics: &result.metrics,
            stats: &result.stats,
        }
    }
}
