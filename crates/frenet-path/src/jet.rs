//! Third-order jets: exact forward-mode automatic differentiation to the third derivative.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// A scalar function of t together with its first three derivatives at one point:
/// `d = [f, f′, f″, f‴]`. Arithmetic on jets is exact (Leibniz and Faà di Bruno rules), so
/// an expression evaluated on the jet of `t` yields its exact derivatives (up to rounding).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jet {
    /// [f, f′, f″, f‴].
    pub d: [f64; 4],
}

impl Jet {
    /// A constant: derivatives zero.
    pub const fn constant(c: f64) -> Jet {
        Jet {
            d: [c, 0.0, 0.0, 0.0],
        }
    }

    /// The independent variable t at value `t`: (t, 1, 0, 0).
    pub const fn variable(t: f64) -> Jet {
        Jet {
            d: [t, 1.0, 0.0, 0.0],
        }
    }

    /// Whether all four entries are finite.
    pub fn is_finite(&self) -> bool {
        self.d.iter().all(|x| x.is_finite())
    }

    /// Whether the derivatives are all zero (the jet is a constant).
    fn is_constant(&self) -> bool {
        self.d[1] == 0.0 && self.d[2] == 0.0 && self.d[3] == 0.0
    }

    /// φ(f) given φ(f₀), φ′(f₀), φ″(f₀), φ‴(f₀) (Faà di Bruno to third order):
    /// h′ = φ′f′, h″ = φ″f′² + φ′f″, h‴ = φ‴f′³ + 3φ″f′f″ + φ′f‴.
    #[inline]
    pub fn compose(&self, p0: f64, p1: f64, p2: f64, p3: f64) -> Jet {
        let [_, f1, f2, f3] = self.d;
        Jet {
            d: [
                p0,
                p1 * f1,
                p2 * f1 * f1 + p1 * f2,
                p3 * f1 * f1 * f1 + 3.0 * p2 * f1 * f2 + p1 * f3,
            ],
        }
    }

    /// 1/f.
    pub fn recip(&self) -> Jet {
        let x = self.d[0];
        let i = 1.0 / x;
        let i2 = i * i;
        self.compose(i, -i2, 2.0 * i2 * i, -6.0 * i2 * i2)
    }

    /// sin f.
    pub fn sin(&self) -> Jet {
        let (s, c) = self.d[0].sin_cos();
        self.compose(s, c, -s, -c)
    }

    /// cos f.
    pub fn cos(&self) -> Jet {
        let (s, c) = self.d[0].sin_cos();
        self.compose(c, -s, -c, s)
    }

    /// tan f: (tan)′ = 1 + tan², (tan)″ = 2 tan (1 + tan²), (tan)‴ = 2(1 + tan²)(1 + 3 tan²).
    pub fn tan(&self) -> Jet {
        let t = self.d[0].tan();
        let u = 1.0 + t * t;
        self.compose(t, u, 2.0 * t * u, 2.0 * u * (1.0 + 3.0 * t * t))
    }

    /// exp f.
    pub fn exp(&self) -> Jet {
        let e = self.d[0].exp();
        self.compose(e, e, e, e)
    }

    /// ln f (NaN for f ≤ 0, which validation reports).
    pub fn ln(&self) -> Jet {
        let x = self.d[0];
        let i = 1.0 / x;
        self.compose(x.ln(), i, -i * i, 2.0 * i * i * i)
    }

    /// √f: derivatives 1/(2√x), −1/(4x^{3/2}), 3/(8x^{5/2}).
    pub fn sqrt(&self) -> Jet {
        let r = self.d[0].sqrt();
        let i = 1.0 / r;
        let i3 = i * i * i;
        self.compose(r, 0.5 * i, -0.25 * i3, 0.375 * i3 * i * i)
    }

    /// f^p for a constant exponent p: derivatives p x^{p−1}, p(p−1) x^{p−2}, p(p−1)(p−2) x^{p−3}
    /// (a coefficient that is exactly zero gives a zero term, so x² at x = 0 is exact).
    pub fn powf(&self, p: f64) -> Jet {
        let x = self.d[0];
        let term = |coef: f64, e: f64| if coef == 0.0 { 0.0 } else { coef * x.powf(e) };
        self.compose(
            x.powf(p),
            term(p, p - 1.0),
            term(p * (p - 1.0), p - 2.0),
            term(p * (p - 1.0) * (p - 2.0), p - 3.0),
        )
    }

    /// f^g: f^p when g is a constant p, otherwise exp(g ln f).
    pub fn pow(&self, g: &Jet) -> Jet {
        if g.is_constant() {
            self.powf(g.d[0])
        } else {
            (*g * self.ln()).exp()
        }
    }
}

impl Add for Jet {
    type Output = Jet;
    #[inline]
    fn add(self, o: Jet) -> Jet {
        let (a, b) = (self.d, o.d);
        Jet {
            d: [a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3]],
        }
    }
}

impl Sub for Jet {
    type Output = Jet;
    #[inline]
    fn sub(self, o: Jet) -> Jet {
        let (a, b) = (self.d, o.d);
        Jet {
            d: [a[0] - b[0], a[1] - b[1], a[2] - b[2], a[3] - b[3]],
        }
    }
}

impl Neg for Jet {
    type Output = Jet;
    #[inline]
    fn neg(self) -> Jet {
        let a = self.d;
        Jet {
            d: [-a[0], -a[1], -a[2], -a[3]],
        }
    }
}

impl Mul for Jet {
    type Output = Jet;
    /// Leibniz: (fg)‴ = f‴g + 3f″g′ + 3f′g″ + fg‴.
    #[inline]
    fn mul(self, o: Jet) -> Jet {
        let (f, g) = (self.d, o.d);
        Jet {
            d: [
                f[0] * g[0],
                f[1] * g[0] + f[0] * g[1],
                f[2] * g[0] + 2.0 * f[1] * g[1] + f[0] * g[2],
                f[3] * g[0] + 3.0 * f[2] * g[1] + 3.0 * f[1] * g[2] + f[0] * g[3],
            ],
        }
    }
}

impl Div for Jet {
    type Output = Jet;
    #[inline]
    fn div(self, o: Jet) -> Jet {
        if o.is_constant() {
            let i = 1.0 / o.d[0];
            let a = self.d;
            Jet {
                d: [a[0] * i, a[1] * i, a[2] * i, a[3] * i],
            }
        } else {
            self * o.recip()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Derivatives of known closed forms, written out by hand (not via jets).
    #[test]
    fn jets_match_hand_derivatives() {
        let t = 0.7_f64;
        let x = Jet::variable(t);
        // f = sin(t²): f′ = 2t cos t², f″ = 2cos t² − 4t² sin t², f‴ = −12t sin t² − 8t³ cos t².
        let f = (x * x).sin();
        let (s, c) = (t * t).sin_cos();
        let want = [
            s,
            2.0 * t * c,
            2.0 * c - 4.0 * t * t * s,
            -12.0 * t * s - 8.0 * t.powi(3) * c,
        ];
        for k in 0..4 {
            assert!((f.d[k] - want[k]).abs() < 1e-13, "sin(t²) d{k}");
        }
        // g = exp(t)/t: g′ = e(t−1)/t², g″ = e(t²−2t+2)/t³, g‴ = e(t³−3t²+6t−6)/t⁴.
        let g = x.exp() / x;
        let e = t.exp();
        let want = [
            e / t,
            e * (t - 1.0) / (t * t),
            e * (t * t - 2.0 * t + 2.0) / t.powi(3),
            e * (t.powi(3) - 3.0 * t * t + 6.0 * t - 6.0) / t.powi(4),
        ];
        for k in 0..4 {
            assert!((g.d[k] - want[k]).abs() < 1e-12, "exp(t)/t d{k}");
        }
        // h = t^t = exp(t ln t): h′ = h(ln t + 1), h″ = h((ln t + 1)² + 1/t),
        // h‴ = h((ln t + 1)³ + 3(ln t + 1)/t − 1/t²).
        let h = x.pow(&x);
        let hv = t.powf(t);
        let l = t.ln() + 1.0;
        let want = [
            hv,
            hv * l,
            hv * (l * l + 1.0 / t),
            hv * (l.powi(3) + 3.0 * l / t - 1.0 / (t * t)),
        ];
        for k in 0..4 {
            assert!((h.d[k] - want[k]).abs() < 1e-12, "t^t d{k}");
        }
        // tan, sqrt, ln, cos at t: compare with the closed forms.
        let tn = x.tan();
        let tv = t.tan();
        let sec2 = 1.0 / t.cos().powi(2);
        assert!((tn.d[1] - sec2).abs() < 1e-13);
        assert!((tn.d[2] - 2.0 * sec2 * tv).abs() < 1e-12);
        assert!((tn.d[3] - (2.0 * sec2 * sec2 + 4.0 * sec2 * tv * tv)).abs() < 1e-12);
        let sq = x.sqrt();
        assert!((sq.d[3] - 3.0 / 8.0 * t.powf(-2.5)).abs() < 1e-12);
        let ln = x.ln();
        assert!((ln.d[3] - 2.0 / t.powi(3)).abs() < 1e-12);
        let cs = x.cos();
        assert!((cs.d[3] - t.sin()).abs() < 1e-15);
    }

    #[test]
    fn integer_power_at_zero_is_exact() {
        let x = Jet::variable(0.0);
        let sq = x.powf(2.0);
        assert_eq!(sq.d, [0.0, 0.0, 2.0, 0.0]);
        let cube = x.powf(3.0);
        assert_eq!(cube.d, [0.0, 0.0, 0.0, 6.0]);
    }
}
