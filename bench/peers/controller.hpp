// The paper's controller (eqs. 9-18) on the helix of eq. (19), written once in plain C++ for the
// Pinocchio and MuJoCo programs; it mirrors frenet-control (path_coords.rs, kinematic.rs,
// lambda_tracking.rs, cascade.rs) and frenet-path's helix frame, operation for operation:
//   frame S(s) = [T N B], kappa, tau of the helix; d = S^T (p - r); L = S^T J_v;
//   F = -sdot (1 - kappa d2, kappa d1 - tau d3, tau d2); sigma_min(L) (closed form, as frenet);
//   qdot_ref = L^T (L L^T)^-1 (-K_k e_d - F); e_qdot = qdot - qdot_ref;
//   E = K_d e_qdot + K_p e_q; u = -K E; Kdot = (|E| - lambda)|E| if |E| > lambda else 0.
// No allocation; n <= MAXN.
#pragma once
#include <cmath>

namespace paper {

constexpr int MAXN = 16;

struct Params {
  double a = 0.5, b = 0.05;  // helix, eq. (19)
  double sdot = 0.25;        // m/s
  double kk = 50.0, kp = 5.0, kd = 5.0, lambda = 0.1, k0 = 1.0;
  double c() const { return std::sqrt(a * a + b * b); }
};

struct Out {
  double qdot_ref[MAXN];
  double u[MAXN];
  double kdot;
  double e_d[3];
  double e_d_norm;
  double sigma_min;
};

// Smallest eigenvalue of a symmetric 3x3 matrix (the closed form of frenet-control/sym3.rs).
inline double min_eig3(const double A[3][3]) {
  double p1 = A[0][1] * A[0][1] + A[0][2] * A[0][2] + A[1][2] * A[1][2];
  double q = (A[0][0] + A[1][1] + A[2][2]) / 3.0;
  if (p1 == 0.0) return std::fmin(A[0][0], std::fmin(A[1][1], A[2][2]));
  double p2 = (A[0][0] - q) * (A[0][0] - q) + (A[1][1] - q) * (A[1][1] - q) +
              (A[2][2] - q) * (A[2][2] - q) + 2.0 * p1;
  double p = std::sqrt(p2 / 6.0);
  double B[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) B[i][j] = (A[i][j] - (i == j ? q : 0.0)) / p;
  double det = B[0][0] * (B[1][1] * B[2][2] - B[1][2] * B[2][1]) -
               B[0][1] * (B[1][0] * B[2][2] - B[1][2] * B[2][0]) +
               B[0][2] * (B[1][0] * B[2][1] - B[1][1] * B[2][0]);
  double r = std::fmax(-1.0, std::fmin(1.0, det / 2.0));
  double phi = std::acos(r) / 3.0;
  return q + 2.0 * p * std::cos(phi + 2.0 * M_PI / 3.0);
}

// One controller tick. jv(r, j) returns J_v[r][j] (3 x n). t is only used through s (s is a
// state); sdot is constant.
template <class JV>
inline void tick(const Params& P, int n, double s, const double p[3], JV jv, const double* q,
                 const double* qdot, const double* e_q, double K, Out& o) {
  (void)q;
  const double a = P.a, b = P.b, c = P.c();
  const double phi = s / c;
  const double sn = std::sin(phi), cs = std::cos(phi);
  const double r[3] = {a * cs, a * sn, b * phi};
  const double T[3] = {-a * sn / c, a * cs / c, b / c};
  const double N[3] = {-cs, -sn, 0.0};
  const double Bv[3] = {b * sn / c, -b * cs / c, a / c};
  const double kappa = a / (c * c), tau = b / (c * c);
  const double dl[3] = {p[0] - r[0], p[1] - r[1], p[2] - r[2]};
  double d[3];
  d[0] = T[0] * dl[0] + T[1] * dl[1] + T[2] * dl[2];
  d[1] = N[0] * dl[0] + N[1] * dl[1] + N[2] * dl[2];
  d[2] = Bv[0] * dl[0] + Bv[1] * dl[1] + Bv[2] * dl[2];
  double L[3][MAXN];
  for (int j = 0; j < n; ++j) {
    const double c0 = jv(0, j), c1 = jv(1, j), c2 = jv(2, j);
    L[0][j] = T[0] * c0 + T[1] * c1 + T[2] * c2;
    L[1][j] = N[0] * c0 + N[1] * c1 + N[2] * c2;
    L[2][j] = Bv[0] * c0 + Bv[1] * c1 + Bv[2] * c2;
  }
  const double sd = P.sdot;
  const double F[3] = {-sd * (1.0 - kappa * d[1]), -sd * (kappa * d[0] - tau * d[2]),
                       -sd * (tau * d[1])};
  // e_d = d (d_d = 0, d_dot_d = 0).
  double A[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  for (int j = 0; j < n; ++j)
    for (int r1 = 0; r1 < 3; ++r1)
      for (int r2 = 0; r2 < 3; ++r2) A[r1][r2] += L[r1][j] * L[r2][j];
  o.sigma_min = std::sqrt(std::fmax(min_eig3(A), 0.0));
  // (L L^T)^-1 by the adjugate.
  double C[3][3];
  C[0][0] = A[1][1] * A[2][2] - A[1][2] * A[2][1];
  C[0][1] = A[0][2] * A[2][1] - A[0][1] * A[2][2];
  C[0][2] = A[0][1] * A[1][2] - A[0][2] * A[1][1];
  C[1][0] = A[1][2] * A[2][0] - A[1][0] * A[2][2];
  C[1][1] = A[0][0] * A[2][2] - A[0][2] * A[2][0];
  C[1][2] = A[0][2] * A[1][0] - A[0][0] * A[1][2];
  C[2][0] = A[1][0] * A[2][1] - A[1][1] * A[2][0];
  C[2][1] = A[0][1] * A[2][0] - A[0][0] * A[2][1];
  C[2][2] = A[0][0] * A[1][1] - A[0][1] * A[1][0];
  const double det = A[0][0] * C[0][0] + A[0][1] * C[1][0] + A[0][2] * C[2][0];
  const double v[3] = {-P.kk * d[0] - F[0], -P.kk * d[1] - F[1], -P.kk * d[2] - F[2]};
  double w[3];
  for (int i = 0; i < 3; ++i) w[i] = (C[i][0] * v[0] + C[i][1] * v[1] + C[i][2] * v[2]) / det;
  double sq = 0.0;
  for (int j = 0; j < n; ++j) {
    const double qr = L[0][j] * w[0] + L[1][j] * w[1] + L[2][j] * w[2];
    o.qdot_ref[j] = qr;
    const double e = P.kd * (qdot[j] - qr) + P.kp * e_q[j];
    o.u[j] = -K * e;
    sq += e * e;
  }
  const double en = std::sqrt(sq);
  o.kdot = en <= P.lambda ? 0.0 : (en - P.lambda) * en;
  for (int i = 0; i < 3; ++i) o.e_d[i] = d[i];
  o.e_d_norm = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}

// q0 of eq. (20) [rad].
inline void q0(double* q) {
  const double deg[7] = {-1.34, 87.65, -3.02, 108.60, -1.54, -106.32, -87.16};
  for (int i = 0; i < 7; ++i) q[i] = deg[i] * M_PI / 180.0;
}

// Timing helpers: median of batch means, p99 and max of single calls.
}  // namespace paper
