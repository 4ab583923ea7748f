//! Named columns a figure reads: a [`Table`] (a log, a resampled run), or a run's recorder
//! gathered a column at a time as the figures ask for them ([`RecordedColumns`]).

use std::sync::{Arc, OnceLock};

use frenet_sim::recorder::Recorder;

use crate::table::Table;

/// Columns of equal length, by name.
pub trait Columns: Sync {
    /// The column `name`, if there is one.
    fn get(&self, name: &str) -> Option<&[f64]>;

    /// The column `name`, shared (not copied).
    fn shared(&self, name: &str) -> Option<Arc<[f64]>>;

    /// A copy of the column `name` (empty if there is none).
    fn col(&self, name: &str) -> Vec<f64> {
        self.get(name).map(<[f64]>::to_vec).unwrap_or_default()
    }
}

impl Columns for Table {
    fn get(&self, name: &str) -> Option<&[f64]> {
        Table::get(self, name)
    }

    fn shared(&self, name: &str) -> Option<Arc<[f64]>> {
        Table::shared(self, name)
    }
}

/// The recorded time series of a run, each column gathered from the recorder's rows the first
/// time it is asked for: the paper's figures read 48 of the paper case's 69 columns, and
/// gathering all of them (16.5 MB of fresh memory) took ~20 ms of a `frenet run`. A column
/// equal bit for bit to the one it usually repeats (`u_appliedN` and `uN` when no effect of
/// the plant changed the torque) shares its values.
pub struct RecordedColumns<'a> {
    rec: &'a Recorder,
    cols: Vec<OnceLock<Arc<[f64]>>>,
    /// The column each one usually repeats, if any.
    repeats: Vec<Option<usize>>,
}

impl<'a> RecordedColumns<'a> {
    pub fn new(rec: &'a Recorder) -> Self {
        let names = rec.names();
        let repeats = names
            .iter()
            .map(|name| {
                let joint = name.strip_prefix("u_applied")?;
                rec.index(&format!("u{joint}"))
            })
            .collect();
        RecordedColumns {
            rec,
            cols: names.iter().map(|_| OnceLock::new()).collect(),
            repeats,
        }
    }

    fn column(&self, j: usize) -> &Arc<[f64]> {
        self.cols[j].get_or_init(|| {
            if let Some(k) = self.repeats[j] {
                let same = (self.rec.data.chunks_exact(self.rec.width))
                    .all(|row| row[k].to_bits() == row[j].to_bits());
                if same {
                    return Arc::clone(self.column(k));
                }
            }
            // Straight into its shared allocation.
            self.rec.column(j).collect()
        })
    }
}

impl Columns for RecordedColumns<'_> {
    fn get(&self, name: &str) -> Option<&[f64]> {
        self.rec.index(name).map(|j| &**self.column(j))
    }

    fn shared(&self, name: &str) -> Option<Arc<[f64]>> {
        self.rec.index(name).map(|j| Arc::clone(self.column(j)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn recorder(rows: &[[f64; 2]]) -> Recorder {
        // One joint: its u1 and u_applied1 columns get the two values of each row.
        let mut rec = Recorder::new(1, &[], false, rows.len(), true);
        let (u, ua) = (rec.index("u1").unwrap(), rec.index("u_applied1").unwrap());
        for (i, &[a, b]) in rows.iter().enumerate() {
            let mut row: Vec<f64> = (0..rec.width).map(|j| (i * rec.width + j) as f64).collect();
            (row[u], row[ua]) = (a, b);
            rec.data.extend(row);
        }
        rec
    }

    #[test]
    fn columns_are_those_of_the_rows_and_a_repeat_shares_only_when_equal() {
        let rec = recorder(&[[1.0, 1.0], [-0.0, -0.0], [2.5, 2.5]]);
        let c = RecordedColumns::new(&rec);
        for (j, name) in rec.names().iter().enumerate() {
            let expected: Vec<f64> = rec.column(j).collect();
            assert_eq!(c.get(name).unwrap(), &expected[..], "{name}");
        }
        let (u, ua) = (c.shared("u1").unwrap(), c.shared("u_applied1").unwrap());
        assert!(Arc::ptr_eq(&u, &ua), "equal columns are one");
        // 0 and -0 compare equal but are not the same value: not shared.
        let rec = recorder(&[[1.0, 1.0], [0.0, -0.0]]);
        let c = RecordedColumns::new(&rec);
        let (u, ua) = (c.shared("u1").unwrap(), c.shared("u_applied1").unwrap());
        assert!(!Arc::ptr_eq(&u, &ua));
        assert_eq!(ua[1].to_bits(), (-0.0_f64).to_bits());
        assert!(c.get("no_such_column").is_none());
        assert!(c.col("no_such_column").is_empty());
    }
}
