#!/usr/bin/env bash
# Side by side with Pinocchio and MuJoCo, measured in one run on this machine (bench/peers/README.md).
# Run by hand, not in CI:   bench/peers/run.sh [CALLS] [RUNS]
# Needs python3 (venv), g++ (C++17), cargo. Downloads pin, mujoco and the header-only cmeel-eigen
# package from PyPI into bench/peers/.venv on the first run.
set -euo pipefail

HERE="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
CALLS="${1:-20000}"
RUNS="${2:-5}"
VENV="$HERE/.venv"
BUILD="$HERE/build"
URDF="$ROOT/models/kinova_gen3.urdf"
PIN_VERSION=4.1.0
MUJOCO_VERSION=4.0.1
mkdir -p "$BUILD"

if [ ! -x "$VENV/bin/python" ]; then
  python3 -m venv "$VENV"
fi
# pin ships Pinocchio's headers and libraries (cmeel.prefix); Eigen and urdfdom's headers come as
# the header-only cmeel-eigen. mujoco ships libmujoco and its headers.
"$VENV/bin/pip" install -q "pin==$PIN_VERSION" "mujoco==$MUJOCO_VERSION" \
  "cmeel-eigen==3.4.1"
SITE="$("$VENV/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')"
PIN="$SITE/cmeel.prefix"
MJ="$SITE/mujoco"
MJLIB="$(ls "$MJ"/libmujoco.so* | head -n1)"

CXXFLAGS=(-O3 -march=native -DNDEBUG -std=c++17)
# Pinocchio: header-only build of every algorithm (no PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION,
# no library linked: the model comes from Pinocchio's URDF parser via dump_model.py).
PINFLAGS=(-I"$PIN/include" -I"$PIN/include/eigen3"
  -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30
  -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12)

build() { # out src cmd...
  local out="$1" src="$2"; shift 2
  if [ ! -x "$out" ] || [ "$src" -nt "$out" ] || [ "$HERE/controller.hpp" -nt "$out" ] ||
     [ "$HERE/timing.hpp" -nt "$out" ]; then
    echo "building $(basename "$out") ..." >&2
    "$@"
  fi
}
build "$BUILD/pinocchio_bench" "$HERE/pinocchio_bench.cpp" \
  g++ "${CXXFLAGS[@]}" "${PINFLAGS[@]}" "$HERE/pinocchio_bench.cpp" -o "$BUILD/pinocchio_bench"
"$VENV/bin/python" "$HERE/dump_model.py" "$URDF" "$BUILD/gen3_pinocchio.txt"
build "$BUILD/mujoco_bench" "$HERE/mujoco_bench.cpp" \
  g++ "${CXXFLAGS[@]}" -I"$MJ/include" "$HERE/mujoco_bench.cpp" -o "$BUILD/mujoco_bench" \
  "$MJLIB" -Wl,-rpath,"$MJ"

# FRENET=/path/to/frenet uses a given binary (e.g. one built from a clean checkout) instead.
if [ -z "${FRENET:-}" ]; then
  echo "building frenet (release) ..." >&2
  (cd "$ROOT" && cargo build --release -q -p frenet-cli)
  FRENET="${CARGO_TARGET_DIR:-$ROOT/target}/release/frenet"
fi

LOAD_BEFORE="$(cut -d' ' -f1-3 /proc/loadavg)"
echo "running (calls $CALLS, runs $RUNS, load $LOAD_BEFORE) ..." >&2
"$FRENET" bench --json --runs "$RUNS" --calls "$CALLS" > "$BUILD/frenet_bench.json"
"$BUILD/pinocchio_bench" "$BUILD/gen3_pinocchio.txt" "$CALLS" "$RUNS" > "$BUILD/pinocchio.txt"
"$BUILD/mujoco_bench" "$URDF" "$BUILD" "$CALLS" "$RUNS" > "$BUILD/mujoco.txt"
rm -rf "$BUILD/frenet-run"
"$FRENET" run --quiet --no-plots --out "$BUILD/frenet-run"
LOAD_AFTER="$(cut -d' ' -f1-3 /proc/loadavg)"

"$VENV/bin/python" - "$BUILD" "$LOAD_BEFORE" "$LOAD_AFTER" <<'EOF'
import csv, datetime, json, sys
build, load_before, load_after = sys.argv[1:4]
fb = json.load(open(f"{build}/frenet_bench.json"))
def peer(name):
    out = {}
    for line in open(f"{build}/{name}.txt"):
        k, *v = line.split()
        out[k] = v
    return out
pin, mj = peer("pinocchio"), peer("mujoco")
k = fb["kernels"]
rows = [
    ("FK + tip Jacobian", k["fk_jacobian_ns"], "fk_jacobian_ns", "fk_jacobian_ns"),
    ("RNEA", k["rnea_ns"], "rnea_ns", "rnea_ns"),
    ("CRBA", k["crba_ns"], "crba_ns", "crba_ns"),
    ("ABA (frenet and Pinocchio: the O(n) articulated-body algorithm; MuJoCo, which has none: mj_forward)", k["aba_ns"], "aba_ns", "aba_ns"),
    ("controller tick", fb["tick"]["median_ns"], "tick_ns", "tick_ns"),
    ("closed-loop step, 1 kHz (semi-implicit / implicitfast)", fb["step"]["median_ns"], "step_ns", "step_ns"),
    ("paper run, 30 s, no output [ms]", fb["run"]["wall_time_s"]["median"] * 1e3, "run_wall_s", "run_wall_s"),
]
m = fb["machine"]
print(f"Date: {datetime.date.today().isoformat()}. Machine: {m['cpu']}, {m['logical_cores']} logical cores, "
      f"{m['os']} {m['arch']}. Load average before/after: {load_before} / {load_after}.")
print(f"Versions: frenet {fb['frenet_version']} ({fb['build']}), Pinocchio {pin['pinocchio.version'][0]}, "
      f"MuJoCo {mj['mujoco.version'][0]}. Medians of batches of 64 calls over {fb['method']['calls']} calls; "
      f"whole runs: median of {fb['run']['runs']}.")
print()
print("| operation (Kinova Gen3, 7 joints) | frenet [ns] | Pinocchio [ns] | MuJoCo [ns] | frenet / Pinocchio | frenet / MuJoCo |")
print("|---|---:|---:|---:|---:|---:|")
for key in ("crba", "aba"):  # Pinocchio: the faster of the LOCAL and WORLD conventions
    pin[f"{key}_ns"] = [min(float(pin[f"{key}_ns"][0]), float(pin[f"{key}_local_ns"][0]))]
for label, ours, pk, mk in rows:
    scale = 1e3 if pk == "run_wall_s" else 1.0
    p = float(pin[pk][0]) * scale
    q = float(mj[mk][0]) * scale
    fmt = (lambda x: f"{x:.1f}") if scale != 1.0 else (lambda x: f"{x:.0f}")
    print(f"| {label} | {fmt(ours)} | {fmt(p)} | {fmt(q)} | {ours / p:.2f} | {ours / q:.2f} |")
print()
print(f"frenet: allocations per tick {fb['tick']['allocations_per_call']}, per step {fb['step']['allocations_per_call']}; "
      f"tick p99 {fb['tick']['p99_ns']:.0f} ns, step p99 {fb['step']['p99_ns']:.0f} ns.")
print()
# Agreement of the closed loops (same controller, same model, 30 s at 1 kHz).
s = json.load(open(f"{build}/frenet-run/summary.json"))["metrics"]
after1 = next(w["max"] for w in s["e_d_norm"]["after"] if w["from"] == 1.0)
with open(f"{build}/frenet-run/timeseries.csv") as f:
    rows_csv = list(csv.DictReader(f))
last = rows_csv[-1]
qcols = [c for c in rows_csv[0].keys() if c.startswith("q") and c[1:].isdigit()]
q_end = [float(last[c]) for c in qcols]
print("| closed loop, 30 s | frenet | Pinocchio | MuJoCo |")
print("|---|---:|---:|---:|")
print(f"| max ‖e_d‖ [m] | {s['e_d_norm']['whole']['max']:.6e} | {float(pin['check.max_e_d'][0]):.6e} | {float(mj['check.max_e_d'][0]):.6e} |")
print(f"| max ‖e_d‖ after 1 s [m] | {after1:.6e} | {float(pin['check.max_e_d_after1'][0]):.6e} | {float(mj['check.max_e_d_after1'][0]):.6e} |")
k_end = next(x["end"] for x in s["signals"] if x["column"] == "K")
print(f"| K(30 s) | {k_end:.6f} | {float(pin['check.k_end'][0]):.6f} | {float(mj['check.k_end'][0]):.6f} |")
for i, qv in enumerate(q_end):
    print(f"| q{i+1}(30 s) [rad] | {qv:.6f} | {float(pin['check.q_end'][i]):.6f} | {float(mj['check.q_end'][i]):.6f} |")
print()
print("q̈(0) [rad/s²] (docs/reference.md#initial-values: -0.496456, 26.421018, 5.721065, -22.010667, 90.756979, -26.838763, 20.679097):")
print("  Pinocchio " + " ".join(pin["check.qddot0"]))
print("  MuJoCo    " + " ".join(mj["check.qddot0"]))
EOF
