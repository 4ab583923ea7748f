// MuJoCo on the Kinova Gen3 of models/kinova_gen3.urdf: FK + body Jacobian, RNE, CRB, mj_forward,
// the controller tick and the paper's closed loop at 1 kHz with the implicitfast integrator, 30 s.
// Usage: mujoco_bench URDF BUILD_DIR [CALLS] [RUNS]. Prints "key value" lines (run.sh parses them).
//
// The model: MuJoCo's own URDF importer on the same file (mj_loadXML), with a <mujoco> compiler
// element (discardvisual, fusestatic="false" so end_effector_link stays a body), saved as MJCF,
// plus one velocity actuator per joint; constraints disabled (frenet's plant has no joint limits,
// contacts or friction), timestep 1 ms, integrator implicitfast.
//
// The controller (controller.hpp, the same law as frenet) runs in mjcb_control, i.e. inside
// mj_step after the position and velocity stages at the current state: p = xpos(tip),
// J_v = mj_jacBody. Its torque u = -K(K_d (qdot - qdot_ref) + K_p e_q) is applied through the
// velocity actuators as kv (ctrl - qdot) with kv = K K_d and ctrl = qdot_ref - (K_p/K_d) e_q, so
// that implicitfast takes the stiff velocity feedback implicitly:
// (M + h kv) (qdot' - qdot) = h f(q, qdot), which is frenet's semi-implicit step rearranged.
// After mj_step: e_q += h (qdot' - qdot_ref), K += h Kdot, s += h sdot, as frenet.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "controller.hpp"
#include "timing.hpp"

static std::string slurp(const std::string& path) {
  std::ifstream f(path);
  if (!f) {
    std::cerr << "cannot read " << path << "\n";
    std::exit(1);
  }
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

static void spit(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
}

static mjModel* load(const std::string& path) {
  char err[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, err, sizeof err);
  if (!m) {
    std::cerr << "mj_loadXML(" << path << "): " << err << "\n";
    std::exit(1);
  }
  return m;
}

static mjModel* M;
static mjData* D;
static int TIP, N;
static paper::Params P;
static paper::Out OUT;
static double EQ[paper::MAXN], KK, S;
static std::vector<double> JACP;

static void law(const mjModel* m, mjData* d) {
  mj_jacBody(m, d, JACP.data(), nullptr, TIP);
  const double* p = d->xpos + 3 * TIP;
  const int nv = m->nv;
  paper::tick(P, N, S, p, [&](int r, int c) { return JACP[r * nv + c]; }, d->qpos, d->qvel, EQ,
              KK, OUT);
}

static void control_cb(const mjModel* m, mjData* d) {
  law(m, d);
  const double kv = KK * P.kd;
  for (int i = 0; i < N; ++i) {
    M->actuator_gainprm[i * mjNGAIN] = kv;
    M->actuator_biasprm[i * mjNBIAS + 2] = -kv;
    d->ctrl[i] = OUT.qdot_ref[i] - (P.kp / P.kd) * EQ[i];
  }
}

static void reset() {
  mj_resetData(M, D);
  paper::q0(D->qpos);
  for (int i = 0; i < N; ++i) EQ[i] = 0;
  KK = P.k0;
  S = 0;
}

static void full_step(double h) {
  mj_step(M, D);
  for (int i = 0; i < N; ++i) EQ[i] += h * (D->qvel[i] - OUT.qdot_ref[i]);
  KK += h * OUT.kdot;
  S += h * P.sdot;
}

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: mujoco_bench URDF BUILD_DIR [CALLS] [RUNS]\n";
    return 2;
  }
  const std::string build = argv[2];
  const int calls = argc > 3 ? std::atoi(argv[3]) : 20000;
  const int runs = argc > 4 ? std::atoi(argv[4]) : 5;

  std::string urdf = slurp(argv[1]);
  const size_t robot = urdf.find('>', urdf.find("<robot"));
  urdf.insert(robot + 1,
              "\n<mujoco><compiler discardvisual=\"true\" fusestatic=\"false\" "
              "balanceinertia=\"false\" angle=\"radian\"/></mujoco>\n");
  spit(build + "/gen3_mujoco.urdf", urdf);
  mjModel* m0 = load(build + "/gen3_mujoco.urdf");
  char err[1000] = "";
  if (!mj_saveLastXML((build + "/gen3_mujoco.xml").c_str(), m0, err, sizeof err)) {
    std::cerr << "mj_saveLastXML: " << err << "\n";
    return 1;
  }
  std::string xml = slurp(build + "/gen3_mujoco.xml");
  std::string act = "  <actuator>\n";
  for (int i = 1; i <= m0->njnt; ++i)
    act += "    <velocity joint=\"joint_" + std::to_string(i) + "\" kv=\"1\"/>\n";
  act += "  </actuator>\n";
  xml.insert(xml.rfind("</mujoco>"), act);
  spit(build + "/gen3_mujoco_actuated.xml", xml);
  mj_deleteModel(m0);
  M = load(build + "/gen3_mujoco_actuated.xml");
  M->opt.timestep = 1e-3;
  M->opt.integrator = mjINT_IMPLICITFAST;
  M->opt.disableflags |= mjDSBL_CONSTRAINT;
  D = mj_makeData(M);
  N = M->nv;
  TIP = mj_name2id(M, mjOBJ_BODY, "end_effector_link");
  if (TIP < 0 || N != 7 || M->nu != 7) {
    std::cerr << "unexpected model: nv = " << N << ", nu = " << M->nu << ", tip = " << TIP << "\n";
    return 1;
  }
  JACP.assign(3 * N, 0.0);
  std::printf("mujoco.version %s\n", mj_versionString());

  timing::Rng rng(7);
  const int NI = 64;
  std::vector<double> Q(NI * N), V(NI * N), A(NI * N), T(NI * N);
  for (int k = 0; k < NI; ++k)
    for (int i = 0; i < N; ++i) {
      Q[k * N + i] = rng.uniform(-2, 2);
      V[k * N + i] = rng.uniform(-1, 1);
      A[k * N + i] = rng.uniform(-1, 1);
      T[k * N + i] = rng.uniform(-5, 5);
    }
  auto set = [&](std::vector<double>& src, double* dst, int k) {
    std::memcpy(dst, &src[(k % NI) * N], sizeof(double) * N);
  };
  std::vector<double> res(N);
  volatile double sink = 0;
  std::printf("fk_jacobian_ns %.1f\n", timing::median_ns(calls, [&](int k) {
                set(Q, D->qpos, k);
                mj_kinematics(M, D);
                mj_comPos(M, D);
                mj_jacBody(M, D, JACP.data(), nullptr, TIP);
                sink = sink + JACP[0] + D->xpos[3 * TIP];
              }));
  std::printf("rnea_ns %.1f\n", timing::median_ns(calls, [&](int k) {
                set(Q, D->qpos, k);
                set(V, D->qvel, k);
                set(A, D->qacc, k);
                mj_kinematics(M, D);
                mj_comPos(M, D);
                mj_comVel(M, D);
                mj_rne(M, D, 1, res.data());
                sink = sink + res[0];
              }));
  std::printf("crba_ns %.1f\n", timing::median_ns(calls, [&](int k) {
                set(Q, D->qpos, k);
                mj_kinematics(M, D);
                mj_comPos(M, D);
                mj_crb(M, D);
                sink = sink + D->M[0];
              }));
  mj_resetData(M, D);
  std::printf("aba_ns %.1f\n", timing::median_ns(calls, [&](int k) {
                set(Q, D->qpos, k);
                set(V, D->qvel, k);
                set(T, D->qfrc_applied, k);
                mj_forward(M, D);
                sink = sink + D->qacc[0];
              }));
  mj_resetData(M, D);

  // Model check at q0: p and qddot(0) = M^-1 (u(0) - g) with the controller's u(0).
  reset();
  mj_forward(M, D);
  law(M, D);
  std::printf("check.p0 %.9f %.9f %.9f\n", D->xpos[3 * TIP], D->xpos[3 * TIP + 1],
              D->xpos[3 * TIP + 2]);
  for (int i = 0; i < N; ++i) D->qfrc_applied[i] = OUT.u[i];
  mj_forward(M, D);
  std::printf("check.qddot0");
  for (int i = 0; i < N; ++i) std::printf(" %.6f", D->qacc[i]);
  std::printf("\n");
  for (int i = 0; i < N; ++i) D->qfrc_applied[i] = 0;

  // The tick on the states of the closed loop's own trajectory: FK + Jacobian + the law.
  const double h = 1e-3;
  const int steps = 30000;
  const int nstates = std::min(calls, 8192);
  std::vector<double> X(nstates * (3 * N + 2));
  mjcb_control = control_cb;
  reset();
  for (int k = 0; k < nstates; ++k) {
    double* x = &X[k * (3 * N + 2)];
    for (int i = 0; i < N; ++i) x[i] = D->qpos[i], x[N + i] = D->qvel[i], x[2 * N + i] = EQ[i];
    x[3 * N] = KK, x[3 * N + 1] = S;
    full_step(h);
  }
  mjcb_control = nullptr;
  mjData* d2 = mj_makeData(M);
  std::printf("tick_ns %.1f\n", timing::median_ns(calls, [&](int k) {
                const double* x = &X[(k % nstates) * (3 * N + 2)];
                std::memcpy(d2->qpos, x, sizeof(double) * N);
                std::memcpy(d2->qvel, x + N, sizeof(double) * N);
                std::memcpy(EQ, x + 2 * N, sizeof(double) * N);
                KK = x[3 * N], S = x[3 * N + 1];
                mj_kinematics(M, d2);
                mj_comPos(M, d2);
                law(M, d2);
                sink = sink + OUT.u[0];
              }));
  mj_deleteData(d2);

  // One full closed-loop step: mj_step (implicitfast) with the controller in mjcb_control.
  mjcb_control = control_cb;
  reset();
  int since = 0;
  std::printf("step_ns %.1f\n", timing::median_ns(calls, [&](int k) {
                if (k == 0 || since == steps) reset(), since = 0;
                full_step(h);
                ++since;
                sink = sink + D->qpos[0];
              }));

  // Whole 30 s runs. The controller of step k is evaluated inside mj_step at t_k; the max |e_d|
  // is taken over t_0 .. t_30000 (the last evaluation by one more forward pass), as frenet.
  std::vector<double> walls;
  double max_all = 0, max_after1 = 0;
  for (int r = 0; r < runs; ++r) {
    reset();
    max_all = max_after1 = 0;
    auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < steps; ++k) {
      full_step(h);
      max_all = std::max(max_all, OUT.e_d_norm);
      if (k * h >= 1.0 - 1e-12) max_after1 = std::max(max_after1, OUT.e_d_norm);
    }
    auto t1 = std::chrono::steady_clock::now();
    walls.push_back(std::chrono::duration<double>(t1 - t0).count());
    mjcb_control = nullptr;
    mj_forward(M, D);
    law(M, D);
    max_all = std::max(max_all, OUT.e_d_norm);
    max_after1 = std::max(max_after1, OUT.e_d_norm);
    mjcb_control = control_cb;
  }
  std::printf("run_wall_s %.6f\n", timing::median(walls));
  std::printf("check.max_e_d %.9e\n", max_all);
  std::printf("check.max_e_d_after1 %.9e\n", max_after1);
  std::printf("check.k_end %.9f\n", KK);
  std::printf("check.q_end");
  for (int i = 0; i < N; ++i) std::printf(" %.9f", D->qpos[i]);
  std::printf("\n");
  if (sink == 12345.678) std::printf("-\n");
  mj_deleteData(D);
  mj_deleteModel(M);
  return 0;
}
