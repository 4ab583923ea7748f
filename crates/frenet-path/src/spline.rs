//! Quintic interpolating splines through waypoints.
//!
//! A C⁴ piecewise-quintic curve r(u) through waypoints P₀…Pₙ at knots u₀ = 0 < u₁ < … < uₙ
//! (chord-length: uᵢ₊₁ − uᵢ = ‖Pᵢ₊₁ − Pᵢ‖, or centripetal: its square root). Each piece is the
//! quintic Hermite interpolant of (r, r′, r″) at its two knots; the unknown r′, r″ at every
//! knot come from C³ and C⁴ continuity at interior knots plus two end conditions per end:
//! natural r‴ = r⁗ = 0, or clamped r′ = given tangent and r⁗ = 0. r‴ — and so τ — is continuous.

use serde::{Deserialize, Serialize};

use crate::banded::Banded;
use crate::error::PathError;
use crate::hermite;
use crate::math::Vec3;
use crate::param::ParamCurve;

/// Fewest waypoints a quintic spline takes.
pub const MIN_WAYPOINTS: usize = 3;

/// Spline end conditions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum EndCondition {
    /// r‴ = r⁗ = 0 at both ends.
    #[default]
    Natural,
    /// r′ along the given tangent at each end, r⁗ = 0.
    Clamped,
}

/// How knots are spaced.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Knots {
    /// Δu = ‖ΔP‖.
    #[default]
    Chord,
    /// Δu = ‖ΔP‖^½.
    Centripetal,
}

/// A quintic spline r(u).
#[derive(Clone, Debug)]
pub struct Spline {
    u: Vec<f64>,
    /// Per piece, per coordinate: quintic coefficients in x = u − uⱼ.
    coef: Vec<[[f64; 6]; 3]>,
}

/// Linear map from (y0, d0, e0, y1, d1, e1) to (p‴(0), p⁗(0), p‴(h), p⁗(h)) of the quintic
/// Hermite piece of length h.
fn high_derivs(h: f64) -> [[f64; 6]; 4] {
    let mut m = [[0.0; 6]; 4];
    for k in 0..6 {
        let mut e = [0.0; 6];
        e[k] = 1.0;
        let c = hermite::quintic(h, e[0], e[1], e[2], e[3], e[4], e[5]);
        m[0][k] = 6.0 * c[3];
        m[1][k] = 24.0 * c[4];
        m[2][k] = 6.0 * c[3] + 24.0 * c[4] * h + 60.0 * c[5] * h * h;
        m[3][k] = 24.0 * c[4] + 120.0 * c[5] * h;
    }
    m
}

impl Spline {
    /// The spline through `waypoints` [m]. `tangents` (start, end) are required for
    /// [`EndCondition::Clamped`]: only their directions are used.
    pub fn new(
        waypoints: &[Vec3],
        end: EndCondition,
        tangents: Option<(Vec3, Vec3)>,
        knots: Knots,
    ) -> Result<Spline, PathError> {
        let np = waypoints.len();
        if np < MIN_WAYPOINTS {
            return Err(PathError::invalid(
                "path.waypoints",
                format!("a quintic spline needs at least {MIN_WAYPOINTS} waypoints, got {np}"),
            ));
        }
        for (i, p) in waypoints.iter().enumerate() {
            if !p.iter().all(|x| x.is_finite()) {
                return Err(PathError::invalid(
                    format!("path.waypoints[{i}]"),
                    "coordinates must be finite numbers [m]",
                ));
            }
        }
        let mut u = vec![0.0];
        for i in 1..np {
            let d = (waypoints[i] - waypoints[i - 1]).norm();
            if d <= 1e-12 {
                return Err(PathError::invalid(
                    format!("path.waypoints[{i}]"),
                    format!(
                        "duplicates path.waypoints[{}] (consecutive waypoints {d:e} m apart)",
                        i - 1
                    ),
                ));
            }
            let du = match knots {
                Knots::Chord => d,
                Knots::Centripetal => d.sqrt(),
            };
            u.push(u[i - 1] + du);
        }
        let n = np - 1; // pieces
        let h: Vec<f64> = (0..n).map(|j| u[j + 1] - u[j]).collect();
        let maps: Vec<[[f64; 6]; 4]> = h.iter().map(|&hj| high_derivs(hj)).collect();
        // Unknowns: d_i (index 2i) and e_i (2i + 1) for every knot i, all three coordinates.
        let dim = 2 * np;
        let mut a = Banded::zeros(dim, 3, 3);
        let mut rhs = vec![[0.0; 3]; dim];
        // Adds `sign`·(row `which` of piece j's map) to equation `row`; y terms go to the rhs.
        let put = |a: &mut Banded,
                   rhs: &mut [[f64; 3]],
                   row: usize,
                   j: usize,
                   which: usize,
                   sign: f64| {
            let m = &maps[j][which];
            a.add(row, 2 * j, sign * m[1]);
            a.add(row, 2 * j + 1, sign * m[2]);
            a.add(row, 2 * j + 2, sign * m[4]);
            a.add(row, 2 * j + 3, sign * m[5]);
            for k in 0..3 {
                rhs[row][k] -= sign * (m[0] * waypoints[j][k] + m[3] * waypoints[j + 1][k]);
            }
        };
        for i in 1..n {
            // C³ and C⁴ at knot i: end of piece i−1 equals start of piece i.
            put(&mut a, &mut rhs, 2 * i, i - 1, 2, 1.0);
            put(&mut a, &mut rhs, 2 * i, i, 0, -1.0);
            put(&mut a, &mut rhs, 2 * i + 1, i - 1, 3, 1.0);
            put(&mut a, &mut rhs, 2 * i + 1, i, 1, -1.0);
        }
        match end {
            EndCondition::Natural => {
                if tangents.is_some() {
                    return Err(PathError::invalid(
                        "path.start_tangent",
                        "tangents are only used with end_condition = \"clamped\"",
                    ));
                }
                put(&mut a, &mut rhs, 0, 0, 0, 1.0);
                put(&mut a, &mut rhs, 1, 0, 1, 1.0);
                put(&mut a, &mut rhs, 2 * n, n - 1, 2, 1.0);
                put(&mut a, &mut rhs, 2 * n + 1, n - 1, 3, 1.0);
            }
            EndCondition::Clamped => {
                let Some((t0, t1)) = tangents else {
                    return Err(PathError::invalid(
                        "path.start_tangent",
                        "start_tangent and end_tangent are required with end_condition = \"clamped\"",
                    ));
                };
                for (field, t) in [("path.start_tangent", t0), ("path.end_tangent", t1)] {
                    if !t.iter().all(|x| x.is_finite()) || t.norm() <= 1e-12 {
                        return Err(PathError::invalid(
                            field,
                            "must be a finite, non-zero direction [x, y, z]",
                        ));
                    }
                }
                // The tangent's length is set to the piece's mean speed ‖ΔP‖/Δu.
                let speed0 = (waypoints[1] - waypoints[0]).norm() / h[0];
                let speed1 = (waypoints[n] - waypoints[n - 1]).norm() / h[n - 1];
                let d0 = t0.normalize() * speed0;
                let d1 = t1.normalize() * speed1;
                a.add(0, 0, 1.0);
                rhs[0] = [d0.x, d0.y, d0.z];
                put(&mut a, &mut rhs, 1, 0, 1, 1.0);
                a.add(2 * n, 2 * n, 1.0);
                rhs[2 * n] = [d1.x, d1.y, d1.z];
                put(&mut a, &mut rhs, 2 * n + 1, n - 1, 3, 1.0);
            }
        }
        if let Err(row) = a.solve(&mut rhs) {
            return Err(PathError::invalid(
                format!("path.waypoints[{}]", row / 2),
                "the spline system is singular there",
            ));
        }
        let coef = (0..n)
            .map(|j| {
                std::array::from_fn(|k| {
                    hermite::quintic(
                        h[j],
                        waypoints[j][k],
                        rhs[2 * j][k],
                        rhs[2 * j + 1][k],
                        waypoints[j + 1][k],
                        rhs[2 * j + 2][k],
                        rhs[2 * j + 3][k],
                    )
                })
            })
            .collect();
        Ok(Spline { u, coef })
    }

    /// Knots uᵢ, one per waypoint.
    pub fn knots(&self) -> &[f64] {
        &self.u
    }
}

impl ParamCurve for Spline {
    fn eval_t(&self, t: f64) -> [Vec3; 4] {
        let n = self.coef.len();
        let j = self.u.partition_point(|&uj| uj <= t).clamp(1, n) - 1;
        let x = t - self.u[j];
        let c = &self.coef[j];
        let [px, py, pz] = [
            hermite::eval4(&c[0], x),
            hermite::eval4(&c[1], x),
            hermite::eval4(&c[2], x),
        ];
        std::array::from_fn(|k| Vec3::new(px[k], py[k], pz[k]))
    }

    fn t_range(&self) -> (f64, f64) {
        (self.u[0], self.u[self.u.len() - 1])
    }

    fn breaks(&self) -> Vec<f64> {
        self.u.clone()
    }

    fn initial_pieces(&self) -> usize {
        2
    }
}
