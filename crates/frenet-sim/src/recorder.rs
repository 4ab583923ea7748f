//! The time series of a run, one row per output sample, in memory (preallocated), written as
//! CSV by the caller. The column layout is defined here once ([`columns`] and [`row_into`]
//! follow the same order); columns are documented in docs/outputs.md.
//!
//! Layout: t, s, s_dot, e_d1..3, e_d_norm, q1..n, q_dot1..n, then the controller's named
//! signals (for λ-tracking q_dot_ref1..n, e_q_dot1..n, e_q1..n, E_norm, K), then u1..n, p_x,
//! p_y, p_z, r_x, r_y, r_z, sigma_min, u_applied1..n, then the tool's orientation relative to
//! the path frame (docs/orientation.md): orient_drift, e_o1..3, and axis_angle when the
//! controller has an axis goal.

use frenet_control::Signal;

use crate::closed_loop::ClosedLoop;

/// The columns before the controller's signals.
const HEAD: [&str; 7] = ["t", "s", "s_dot", "e_d1", "e_d2", "e_d3", "e_d_norm"];
/// The columns between u and u_applied.
const TAIL: [&str; 7] = ["p_x", "p_y", "p_z", "r_x", "r_y", "r_z", "sigma_min"];

/// The orientation columns after u_applied (axis_angle only with an axis goal).
const ORIENTATION: [&str; 4] = ["orient_drift", "e_o1", "e_o2", "e_o3"];

/// The index of the first signal column in [`columns`] for an n-joint arm (after t … e_d_norm,
/// q and q̇).
pub fn signals_start(n: usize) -> usize {
    HEAD.len() + 2 * n
}

/// Column names for an n-joint arm whose controller has `signals` (and `axis` an axis goal).
pub fn columns(n: usize, signals: &[Signal], axis: bool) -> Vec<String> {
    let mut c: Vec<String> = HEAD.iter().map(|s| s.to_string()).collect();
    for prefix in ["q", "q_dot"] {
        c.extend((1..=n).map(|i| format!("{prefix}{i}")));
    }
    for s in signals {
        c.extend(s.columns(n));
    }
    c.extend((1..=n).map(|i| format!("u{i}")));
    c.extend(TAIL.iter().map(|s| s.to_string()));
    c.extend((1..=n).map(|i| format!("u_applied{i}")));
    c.extend(ORIENTATION.iter().map(|s| s.to_string()));
    if axis {
        c.push("axis_angle".into());
    }
    c
}

/// The values of one row, in the order of [`columns`], from the controller evaluation `cl.out`
/// at (t, x). Allocation-free.
pub fn row_into(t: f64, x: &[f64], cl: &ClosedLoop, mut put: impl FnMut(f64)) {
    let l = cl.layout;
    let o = &cl.out;
    let e_d = o.e_d;
    for v in [t, cl.s, cl.s_dot, e_d[0], e_d[1], e_d[2], e_d.norm()] {
        put(v);
    }
    x[l.q()].iter().for_each(|&v| put(v));
    x[l.q_dot()].iter().for_each(|&v| put(v));
    o.signals.iter().for_each(|&v| put(v));
    o.u.iter().for_each(|&v| put(v));
    let (p, r) = (cl.p, cl.frame.r);
    for v in [p[0], p[1], p[2], r[0], r[1], r[2], o.sigma_min] {
        put(v);
    }
    cl.u_applied.iter().for_each(|&v| put(v));
    // R̃ against R̃(0) (the drift) and against the reference R_0 (the error, log map, SF axes).
    let r_rel = cl.r_rel();
    let r_ref = cl.orientation_reference();
    let e_o = frenet_control::orientation::log_vee(&(r_rel * r_ref.transpose()));
    // Without a given R_0 the reference is R̃(0): the drift is the error's angle (one log map
    // per row, not two).
    let drift = if r_ref == cl.r_rel0 {
        e_o.norm()
    } else {
        frenet_control::orientation::log_vee(&(r_rel * cl.r_rel0.transpose())).norm()
    };
    for v in [drift, e_o[0], e_o[1], e_o[2]] {
        put(v);
    }
    if let Some((t, b)) = cl.axis_goal() {
        let a = r_rel * t;
        put(a.cross(&b).norm().atan2(a.dot(&b)));
    }
}

/// Rows of f64 in one flat buffer.
#[derive(Clone, Debug)]
pub struct Recorder {
    pub n: usize,
    pub width: usize,
    pub data: Vec<f64>,
    names: Vec<String>,
    enabled: bool,
}

impl Recorder {
    /// A recorder for `rows` expected rows (reserved up front so recording does not allocate).
    /// `axis`: the controller has an axis goal (the axis_angle column).
    pub fn new(n: usize, signals: &[Signal], axis: bool, rows: usize, enabled: bool) -> Self {
        let names = columns(n, signals, axis);
        let width = names.len();
        let data = if enabled {
            Vec::with_capacity(width * (rows + 2))
        } else {
            Vec::new()
        };
        Recorder {
            n,
            width,
            data,
            names,
            enabled,
        }
    }

    pub fn enabled(&self) -> bool {
        self.enabled
    }

    /// The column names.
    pub fn names(&self) -> &[String] {
        &self.names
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
        self.names.iter().position(|c| c == name)
    }

    /// Records the controller evaluation `cl.out` at (t, x).
    pub(crate) fn record(&mut self, t: f64, x: &[f64], cl: &ClosedLoop) {
        if self.enabled {
            let data = &mut self.data;
            row_into(t, x, cl, |v| data.push(v));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_signals_start_where_columns_puts_them() {
        let signals = [
            Signal::new("q_dot_ref", true, "rad/s", ""),
            Signal::new("K", false, "", ""),
        ];
        for n in [1, 3, 7] {
            let names = columns(n, &signals, false);
            let k = signals_start(n);
            assert_eq!(names[k - 1], format!("q_dot{n}"));
            assert_eq!(names[k], "q_dot_ref1");
            assert_eq!(names[k + n], "K");
            assert_eq!(names[k + n + 1], "u1");
        }
    }
}
