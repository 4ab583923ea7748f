//! A banded linear solver (Gaussian elimination with partial pivoting) for the spline system.

/// An n×n matrix with `kl` sub- and `ku` super-diagonals, with room for pivoting fill-in.
#[derive(Clone, Debug)]
pub struct Banded {
    n: usize,
    kl: usize,
    ku: usize,
    w: usize,
    a: Vec<f64>,
}

impl Banded {
    /// A zero matrix.
    pub fn zeros(n: usize, kl: usize, ku: usize) -> Banded {
        let w = 2 * kl + ku + 1;
        Banded {
            n,
            kl,
            ku,
            w,
            a: vec![0.0; n * w],
        }
    }

    fn idx(&self, r: usize, c: usize) -> usize {
        debug_assert!(c + self.kl >= r && c <= r + self.ku + self.kl);
        r * self.w + (c + self.kl - r)
    }

    /// A(r, c) += v; (r, c) must lie in the band |c − r| within (kl, ku).
    pub fn add(&mut self, r: usize, c: usize, v: f64) {
        let i = self.idx(r, c);
        self.a[i] += v;
    }

    fn get(&self, r: usize, c: usize) -> f64 {
        self.a[self.idx(r, c)]
    }

    fn set(&mut self, r: usize, c: usize, v: f64) {
        let i = self.idx(r, c);
        self.a[i] = v;
    }

    /// Solves A·X = B in place for K right-hand sides (B has n rows). Returns the row whose
    /// pivot vanished when A is singular.
    pub fn solve<const K: usize>(mut self, b: &mut [[f64; K]]) -> Result<(), usize> {
        let n = self.n;
        let span = self.ku + self.kl;
        let scale = self.a.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        for k in 0..n {
            let last_row = (k + self.kl).min(n - 1);
            let last_col = (k + span).min(n - 1);
            let mut p = k;
            for r in k + 1..=last_row {
                if self.get(r, k).abs() > self.get(p, k).abs() {
                    p = r;
                }
            }
            let piv = self.get(p, k);
            if piv.is_nan() || piv.abs() <= 1e-14 * scale {
                return Err(k);
            }
            if p != k {
                for c in k..=last_col {
                    let (x, y) = (self.get(k, c), self.get(p, c));
                    self.set(k, c, y);
                    self.set(p, c, x);
                }
                b.swap(k, p);
            }
            for r in k + 1..=last_row {
                let f = self.get(r, k) / piv;
                if f == 0.0 {
                    continue;
                }
                for c in k..=last_col {
                    let v = self.get(r, c) - f * self.get(k, c);
                    self.set(r, c, v);
                }
                let bk = b[k];
                for j in 0..K {
                    b[r][j] -= f * bk[j];
                }
            }
        }
        for k in (0..n).rev() {
            let last_col = (k + span).min(n - 1);
            let mut acc = b[k];
            for c in k + 1..=last_col {
                let a = self.get(k, c);
                for j in 0..K {
                    acc[j] -= a * b[c][j];
                }
            }
            let d = self.get(k, k);
            for j in 0..K {
                b[k][j] = acc[j] / d;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::Banded;

    #[test]
    fn solves_a_tridiagonal_system_needing_pivoting() {
        // [[0, 1, 0], [2, 1, 1], [0, 3, 4]] x = b with x = (1, 2, 3).
        let mut m = Banded::zeros(3, 1, 1);
        m.add(0, 1, 1.0);
        m.add(1, 0, 2.0);
        m.add(1, 1, 1.0);
        m.add(1, 2, 1.0);
        m.add(2, 1, 3.0);
        m.add(2, 2, 4.0);
        let mut b = [[2.0], [7.0], [18.0]];
        m.solve(&mut b).unwrap();
        for (i, want) in [1.0, 2.0, 3.0].iter().enumerate() {
            assert!((b[i][0] - want).abs() < 1e-14);
        }
        let mut s = Banded::zeros(2, 1, 1);
        s.add(0, 0, 1.0);
        s.add(0, 1, 1.0);
        s.add(1, 0, 1.0);
        s.add(1, 1, 1.0);
        assert!(s.solve(&mut [[1.0], [1.0]]).is_err());
    }
}
