//! Quintic Hermite interpolation on one interval, shared by the spline and the arc-length table.

/// Coefficients c₀…c₅ of p(x) = Σ cₖ xᵏ on [0, h] with p(0) = y0, p′(0) = d0, p″(0) = e0,
/// p(h) = y1, p′(h) = d1, p″(h) = e1.
pub fn quintic(h: f64, y0: f64, d0: f64, e0: f64, y1: f64, d1: f64, e1: f64) -> [f64; 6] {
    let a = y1 - (y0 + d0 * h + 0.5 * e0 * h * h);
    let b = d1 - (d0 + e0 * h);
    let c = e1 - e0;
    let h2 = h * h;
    let h3 = h2 * h;
    [
        y0,
        d0,
        0.5 * e0,
        (10.0 * a - 4.0 * b * h + 0.5 * c * h2) / h3,
        (-15.0 * a + 7.0 * b * h - c * h2) / (h3 * h),
        (6.0 * a - 3.0 * b * h + 0.5 * c * h2) / (h3 * h2),
    ]
}

/// p(x), p′(x), p″(x), p‴(x) of a quintic with coefficients `c`.
#[inline]
pub fn eval4(c: &[f64; 6], x: f64) -> [f64; 4] {
    let p = c[0] + x * (c[1] + x * (c[2] + x * (c[3] + x * (c[4] + x * c[5]))));
    let p1 = c[1] + x * (2.0 * c[2] + x * (3.0 * c[3] + x * (4.0 * c[4] + x * 5.0 * c[5])));
    let p2 = 2.0 * c[2] + x * (6.0 * c[3] + x * (12.0 * c[4] + x * 20.0 * c[5]));
    let p3 = 6.0 * c[3] + x * (24.0 * c[4] + x * 60.0 * c[5]);
    [p, p1, p2, p3]
}

/// p(x) and p′(x).
#[inline]
pub fn eval2(c: &[f64; 6], x: f64) -> (f64, f64) {
    let p = c[0] + x * (c[1] + x * (c[2] + x * (c[3] + x * (c[4] + x * c[5]))));
    let p1 = c[1] + x * (2.0 * c[2] + x * (3.0 * c[3] + x * (4.0 * c[4] + x * 5.0 * c[5])));
    (p, p1)
}

#[cfg(test)]
mod tests {
    #[test]
    fn reproduces_end_conditions() {
        let h = 0.7;
        let c = super::quintic(h, 1.0, -2.0, 3.0, 0.5, 4.0, -1.0);
        let s0 = super::eval4(&c, 0.0);
        let s1 = super::eval4(&c, h);
        let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
        assert!(close(s0[0], 1.0) && close(s0[1], -2.0) && close(s0[2], 3.0));
        assert!(close(s1[0], 0.5) && close(s1[1], 4.0) && close(s1[2], -1.0));
    }
}
