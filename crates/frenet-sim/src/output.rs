//! Writing a run: `timeseries.csv` (or `.parquet`) and `summary.json` (formats in
//! docs/outputs.md).

use std::io::Write;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::metrics::Metrics;
use crate::recorder::Recorder;
use crate::run::{RunResult, RunStats};
use crate::scenario::Scenario;
use crate::termination::Termination;

/// Writes the time series as CSV: a header of column names, then one row per sample. Numbers
/// are ryu's shortest round-trip form (an integral value without its `.0`: `0`, `30`, `-0`), so
/// a value read back is the recorded one bit for bit and the same run gives byte-identical
/// files. Rows are assembled as bytes, without `core::fmt` per value (issue 17).
pub fn write_timeseries_csv(w: &mut dyn Write, rec: &Recorder) -> std::io::Result<()> {
    let mut out = std::io::BufWriter::with_capacity(1 << 16, w);
    out.write_all(rec.names().join(",").as_bytes())?;
    out.write_all(b"\n")?;
    let mut text = ryu::Buffer::new();
    let mut line: Vec<u8> = Vec::with_capacity(rec.width * 24);
    for row in rec.data.chunks_exact(rec.width) {
        line.clear();
        for (j, &v) in row.iter().enumerate() {
            if j > 0 {
                line.push(b',');
            }
            line.extend_from_slice(shortest(&mut text, v));
        }
        line.push(b'\n');
        out.write_all(&line)?;
    }
    out.flush()
}

/// The shortest text that parses back to `v` (NaN and ±inf as Rust prints them: `NaN`, `inf`,
/// `-inf`).
fn shortest(text: &mut ryu::Buffer, v: f64) -> &[u8] {
    let s = text.format(v).as_bytes();
    s.strip_suffix(b".0").unwrap_or(s)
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
