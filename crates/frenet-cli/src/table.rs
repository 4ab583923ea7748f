//! Named columns of f64: a robot log read from CSV, a run's Parquet time series, or their
//! resampling (a run's recorder is read through [`crate::columns::RecordedColumns`]).

use std::path::Path;
use std::sync::Arc;

use anyhow::{Context, bail};

/// Columns of equal length, by name.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Table {
    pub names: Vec<String>,
    /// Shared with the figures' series (no copy per series drawn).
    pub cols: Vec<Arc<[f64]>>,
}

impl Table {
    /// Reads a CSV file with a header of column names and numeric rows. Errors name the file,
    /// the line and the column.
    pub fn read_csv(file: &Path) -> anyhow::Result<Table> {
        let shown = file.display();
        let input = std::fs::File::open(file).with_context(|| format!("{shown}: cannot open"))?;
        Table::parse_csv(input, &shown.to_string())
    }

    /// Parses CSV text as [`Table::read_csv`] does; `shown` names the source in messages.
    pub fn parse_csv(input: impl std::io::Read, shown: &str) -> anyhow::Result<Table> {
        let mut reader = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .comment(Some(b'#'))
            .from_reader(input);
        let names: Vec<String> = reader
            .headers()
            .with_context(|| format!("{shown}: cannot read the header"))?
            .iter()
            .map(str::to_string)
            .collect();
        if names.is_empty() || names.iter().all(|n| n.is_empty()) {
            bail!("{shown}: the header is empty: expected column names such as t,q1,q2,…");
        }
        for (j, n) in names.iter().enumerate() {
            if names[..j].contains(n) {
                bail!("{shown}: column '{n}' appears twice in the header");
            }
        }
        let mut cols = vec![Vec::new(); names.len()];
        for (i, record) in reader.records().enumerate() {
            let line = i + 2;
            let record =
                record.with_context(|| format!("{shown}: line {line}: not a valid CSV row"))?;
            if record.len() != names.len() {
                bail!(
                    "{shown}: line {line}: {} fields, the header has {}",
                    record.len(),
                    names.len()
                );
            }
            for (j, field) in record.iter().enumerate() {
                let v: f64 = field.parse().map_err(|_| {
                    anyhow::anyhow!(
                        "{shown}: line {line}, column '{}': expected a number, found '{field}'",
                        names[j]
                    )
                })?;
                if !v.is_finite() {
                    bail!(
                        "{shown}: line {line}, column '{}': expected a finite number, found {field}",
                        names[j]
                    );
                }
                cols[j].push(v);
            }
        }
        Ok(Table {
            names,
            cols: cols.into_iter().map(Arc::from).collect(),
        })
    }

    /// Reads a time series written as Parquet (`[output] format = "parquet"`): flat DOUBLE
    /// columns, finite values. Errors name the file and the column.
    pub fn read_parquet(file: &Path) -> anyhow::Result<Table> {
        let (names, cols) = frenet_sim::parquet_columns::read_columns(file)?;
        let shown = file.display();
        for (j, n) in names.iter().enumerate() {
            if names[..j].contains(n) {
                bail!("{shown}: column '{n}' appears twice");
            }
            if let Some(i) = cols[j].iter().position(|v| !v.is_finite()) {
                bail!(
                    "{shown}: row {}, column '{n}': expected a finite number, found {}",
                    i + 1,
                    cols[j][i]
                );
            }
        }
        Ok(Table {
            names,
            cols: cols.into_iter().map(Arc::from).collect(),
        })
    }

    pub fn get(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|j| &*self.cols[j])
    }

    /// The column `name`, shared (not copied).
    pub fn shared(&self, name: &str) -> Option<Arc<[f64]>> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|j| Arc::clone(&self.cols[j]))
    }

    pub fn rows(&self) -> usize {
        self.cols.first().map_or(0, |c| c.len())
    }

    pub fn push(&mut self, name: impl Into<String>, values: Vec<f64>) {
        self.names.push(name.into());
        self.cols.push(values.into());
    }

    /// The number of joints: the longest run of columns q1, q2, … present.
    pub fn joints(&self) -> usize {
        (1..)
            .take_while(|i| self.get(&format!("q{i}")).is_some())
            .count()
    }

    /// A column by name, or an empty vector.
    pub fn col(&self, name: &str) -> Vec<f64> {
        self.get(name).map(<[f64]>::to_vec).unwrap_or_default()
    }
}
