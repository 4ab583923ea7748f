//! The time series of a run, one row per output sample, in memory (preallocated), written as
//! CSV by the caller. Columns are documented in docs/outputs.md.

/// Column names for an n-joint arm.
pub fn columns(n: usize) -> Vec<String> {
    let mut c: Vec<String> = ["t", "s", "s_dot", "e_d1", "e_d2", "e_d3", "e_d_norm"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    for prefix in ["q", "q_dot", "q_dot_ref", "e_q_dot", "e_q"] {
        c.extend((1..=n).map(|i| format!("{prefix}{i}")));
    }
    c.push("E_norm".into());
    c.push("K".into());
    c.extend((1..=n).map(|i| format!("u{i}")));
    c.extend(
        ["p_x", "p_y", "p_z", "r_x", "r_y", "r_z", "sigma_min"]
            .iter()
            .map(|s| s.to_string()),
    );
    c.extend((1..=n).map(|i| format!("u_applied{i}")));
    c
}

/// Rows of f64 in one flat buffer.
#[derive(Clone, Debug)]
pub struct Recorder {
    pub n: usize,
    pub width: usize,
    pub data: Vec<f64>,
    enabled: bool,
}

impl Recorder {
    /// A recorder for `rows` expected rows (reserved up front so recording does not allocate).
    pub fn new(n: usize, rows: usize, enabled: bool) -> Self {
        let width = 16 + 7 * n;
        let data = if enabled {
            Vec::with_capacity(width * (rows + 2))
        } else {
            Vec::new()
        };
        Recorder {
            n,
            width,
            data,
            enabled,
        }
    }

    pub fn enabled(&self) -> bool {
        self.enabled
    }

    /// Number of rows recorded.
    pub fn rows(&self) -> usize {
        self.data.len() / self.width
    }

    /// Row i.
    pub fn row(&self, i: usize) -> &[f64] {
        &self.data[i * self.width..(i + 1) * self.width]
    }

    /// A whole column by index.
    pub fn column(&self, j: usize) -> impl Iterator<Item = f64> + '_ {
        self.data.chunks_exact(self.width).map(move |r| r[j])
    }

    /// Index of a named column.
    pub fn index(&self, name: &str) -> Option<usize> {
        columns(self.n).iter().position(|c| c == name)
    }

    pub(crate) fn push(&mut self, values: impl Iterator<Item = f64>) {
        if self.enabled {
            self.data.extend(values);
        }
    }
}
