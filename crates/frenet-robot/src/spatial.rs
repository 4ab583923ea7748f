//! Spatial algebra on pairs of 3-vectors (Featherstone's notation), the building blocks of
//! the recursive algorithms. A motion is `(ω, v)` with `v` the velocity of the point at the
//! frame origin; a force is `(n, f)` with `n` the moment about the frame origin.
//!
//! A placement `parent_from_child = (R, p)` has `R` rotating child coordinates into parent
//! coordinates and `p` the child origin in parent coordinates.

use crate::math::{Mat3, Vec3, mul3, mul3_tr, rotate_symmetric, skew};

/// A spatial motion vector (velocity or acceleration) `(ω, v)`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Motion {
    pub w: Vec3,
    pub v: Vec3,
}

/// A spatial force vector `(n, f)`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Force {
    pub n: Vec3,
    pub f: Vec3,
}

/// A rigid-body spatial inertia about a frame origin: mass `m` [kg], first moment `h = m c`
/// [kg·m] (c the centre of mass) and rotational inertia `i` about the origin [kg·m²].
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Inertia {
    pub m: f64,
    pub h: Vec3,
    pub i: Mat3,
}

impl Default for Inertia {
    fn default() -> Self {
        Inertia {
            m: 0.0,
            h: Vec3::zeros(),
            i: Mat3::zeros(),
        }
    }
}

impl Motion {
    /// Child coordinates of a motion given in the parent frame: `X m`.
    #[inline(always)]
    pub fn in_child(&self, r: &Mat3, p: &Vec3) -> Motion {
        Motion {
            w: r.tr_mul(&self.w),
            v: r.tr_mul(&(self.v - p.cross(&self.w))),
        }
    }

    /// Force cross product `self ×* f`.
    #[inline(always)]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force {
            n: self.w.cross(&f.n) + self.v.cross(&f.f),
            f: self.w.cross(&f.f),
        }
    }

    /// The power pairing `mᵀ f`.
    #[inline(always)]
    pub fn dot(&self, f: &Force) -> f64 {
        self.w.dot(&f.n) + self.v.dot(&f.f)
    }
}

impl Force {
    /// Parent coordinates of a force given in the child frame: `Xᵀ f`.
    #[inline(always)]
    pub fn in_parent(&self, r: &Mat3, p: &Vec3) -> Force {
        let f = r * self.f;
        Force {
            n: r * self.n + p.cross(&f),
            f,
        }
    }
}

impl core::ops::AddAssign for Force {
    #[inline(always)]
    fn add_assign(&mut self, o: Force) {
        self.n += o.n;
        self.f += o.f;
    }
}

impl core::ops::Add for Force {
    type Output = Force;
    #[inline(always)]
    fn add(self, o: Force) -> Force {
        Force {
            n: self.n + o.n,
            f: self.f + o.f,
        }
    }
}

impl Inertia {
    /// The inertia of a body of mass `m` with centre of mass `c` and rotational inertia
    /// `i_c` about the centre of mass, about the frame origin (parallel-axis theorem).
    pub fn from_com(m: f64, c: &Vec3, i_c: &Mat3) -> Inertia {
        let cx = skew(c);
        Inertia {
            m,
            h: c * m,
            i: i_c - cx * cx * m,
        }
    }

    /// `I m`: the momentum of a motion.
    #[inline(always)]
    pub fn mul_motion(&self, m: &Motion) -> Force {
        Force {
            n: self.i * m.w + self.h.cross(&m.v),
            f: m.v * self.m - self.h.cross(&m.w),
        }
    }

    /// `Xᵀ I X`: the inertia expressed about the parent origin in parent coordinates.
    #[inline(always)]
    pub fn in_parent(&self, r: &Mat3, p: &Vec3) -> Inertia {
        // Ī' = R Ī Rᵀ − m [p]×² − [p]×[h']× − [h']×[p]×, with [a]×[b]× = b aᵀ − (a·b) 1.
        // The correction h' pᵀ + p hᵀ = h pᵀ + p hᵀ + m p pᵀ is symmetric: six entries.
        let mut i = rotate_symmetric(r, &self.i);
        let h = r * self.h;
        let m = self.m;
        let mp = p * m;
        let hn = h + mp;
        let d = 2.0 * p.dot(&h) + mp.dot(p);
        for a in 0..3 {
            for b in 0..a {
                let x = i[(a, b)] - hn[a] * p[b] - p[a] * h[b];
                i[(a, b)] = x;
                i[(b, a)] = x;
            }
            i[(a, a)] += d - (hn[a] + h[a]) * p[a];
        }
        Inertia { m, h: hn, i }
    }

    /// The inertia of the union of two bodies given in the same frame.
    #[inline(always)]
    pub fn add(&self, o: &Inertia) -> Inertia {
        Inertia {
            m: self.m + o.m,
            h: self.h + o.h,
            i: self.i + o.i,
        }
    }

    /// Kinetic energy `½ mᵀ I m` [J] of a velocity.
    pub fn kinetic_energy(&self, v: &Motion) -> f64 {
        0.5 * v.dot(&self.mul_motion(v))
    }
}

/// An articulated-body inertia `[[a, b], [bᵀ, c]]` acting on `(ω, v)` as
/// `(a ω + b v, bᵀ ω + c v)`; `a` and `c` symmetric.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ArticulatedInertia {
    pub a: Mat3,
    pub b: Mat3,
    pub c: Mat3,
}

impl Default for ArticulatedInertia {
    fn default() -> Self {
        ArticulatedInertia {
            a: Mat3::zeros(),
            b: Mat3::zeros(),
            c: Mat3::zeros(),
        }
    }
}

impl ArticulatedInertia {
    /// A rigid-body inertia as an articulated one.
    #[inline(always)]
    pub fn from_rigid(i: &Inertia) -> Self {
        ArticulatedInertia {
            a: i.i,
            b: skew(&i.h),
            c: Mat3::from_diagonal_element(i.m),
        }
    }

    /// `I m`.
    #[inline(always)]
    pub fn mul_motion(&self, m: &Motion) -> Force {
        Force {
            n: self.a * m.w + self.b * m.v,
            f: self.b.tr_mul(&m.w) + self.c * m.v,
        }
    }

    /// `Xᵀ I X`: the inertia about the parent origin in parent coordinates.
    #[inline(always)]
    pub fn in_parent(&self, r: &Mat3, p: &Vec3) -> Self {
        let a = rotate_symmetric(r, &self.a);
        let b = mul3_tr(&mul3(r, &self.b), r);
        let c = rotate_symmetric(r, &self.c);
        let px = skew(p);
        let b2 = b + mul3(&px, &c);
        ArticulatedInertia {
            a: a + mul3_tr(&px, &b) - mul3(&b2, &px),
            b: b2,
            c,
        }
    }
}
