#!/usr/bin/env bash
# The C ABI from C (crates/frenet-capi, docs/realtime.md): builds the static and the shared
# library, compiles examples/torque_cycle.c against each with `cc` and include/frenet.h, checks
# that bad input is refused with exit code 2 and a message naming the file and the field, then
# runs the static build's 1 kHz torque cycle for 3 s against `frenet arm-sim --udp` on a free
# loopback port: exit code 0 (completed, bounded stop, the arm's hold), the arm-sim's report,
# and a sane path error: peak ‖e_d‖ 10–25 mm (the live runs' 16.2 mm, the initial transient) and
# max for t ≥ 1 s below 10 mm (0.72–1.3 mm here; 5.9 mm once, after a stall of the shared machine;
# a law fed wrong values, q in degrees say, starts decimetres off the path).
#   usage: tools/test-capi.sh [FRENET_BINARY]      (default: target/debug/frenet)
set -euo pipefail
cd "$(dirname "$0")/.."
frenet=$(realpath "${1:-target/debug/frenet}")
[ -x "$frenet" ] || { echo "test-capi: no frenet binary at $frenet (build it first)" >&2; exit 1; }
cargo build --locked --profile test -q -p frenet-capi
lib=target/debug
scratch=$(mktemp -d)
arm_pid=
cleanup() {
  if [ -n "$arm_pid" ]; then kill "$arm_pid" 2>/dev/null || true; fi
  rm -rf "$scratch"
}
trap cleanup EXIT

src=crates/frenet-capi/examples/torque_cycle.c
flags=(-std=c11 -Wall -Wextra -Wpedantic -Werror -O2 -I crates/frenet-capi/include)
command -v cc >/dev/null || { echo "test-capi: no C compiler (cc)" >&2; exit 1; }
cc "${flags[@]}" "$src" "$lib/libfrenet_capi.a" -lm -lpthread -ldl -o "$scratch/torque_cycle"
cc "${flags[@]}" "$src" -L"$lib" -lfrenet_capi -Wl,-rpath,"$(realpath "$lib")" -lm \
  -o "$scratch/torque_cycle_shared"
# C++ sees the same header (extern "C", enums with int32_t underlying type).
command -v c++ >/dev/null || { echo "test-capi: no C++ compiler (c++)" >&2; exit 1; }
{
  printf '#include "frenet.h"\nint main() { return frenet_stop_reason_name(FRENET_STOP_REASON_PATH_ERROR) ? 0 : 1; }\n' \
    > "$scratch/header.cpp"
  c++ -std=c++17 -Wall -Werror -I crates/frenet-capi/include "$scratch/header.cpp" \
    "$lib/libfrenet_capi.a" -lm -lpthread -ldl -o "$scratch/header_cpp"
  "$scratch/header_cpp"
}

expect_refusal() { # expect_refusal BINARY SCENARIO PATTERN
  local rc=0
  "$1" "$2" 127.0.0.1:9 1 2> "$scratch/err.txt" || rc=$?
  if [ "$rc" -ne 2 ] || ! grep -q -- "$3" "$scratch/err.txt"; then
    echo "test-capi: expected exit 2 and '$3' from $(basename "$1") $2, got $rc:" >&2
    cat "$scratch/err.txt" >&2
    exit 1
  fi
}
expect_refusal "$scratch/torque_cycle" "$scratch/none.toml" "none.toml"
sed 's/^k_p = 5.0/k_p = -5.0/' scenarios/paper-experiment-like.toml > "$scratch/bad.toml"
expect_refusal "$scratch/torque_cycle_shared" "$scratch/bad.toml" "bad.toml.*controller.dynamic.k_p"
echo "test-capi: bad scenarios refused (static and shared builds)"

free_port() {
  python3 -c 'import socket; s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

# Starts arm-sim on a free port (another process may take the port between the probe and the
# bind: then arm-sim exits, and the next port is tried). Sets $port and $arm_pid.
start_arm() {
  for _ in 1 2 3 4 5; do
    port=$(free_port)
    "$frenet" arm-sim --udp "127.0.0.1:$port" --scenario scenarios/paper-experiment-like.toml \
      > "$scratch/arm.log" 2>&1 &
    arm_pid=$!
    # The client's hello must not arrive before the bind: wait for arm-sim's first line.
    for _ in $(seq 100); do
      grep -q " on 127.0.0.1:$port" "$scratch/arm.log" && return 0
      kill -0 "$arm_pid" 2>/dev/null || break
      sleep 0.05
    done
    kill "$arm_pid" 2>/dev/null || true
    wait "$arm_pid" 2>/dev/null || true
    arm_pid=
  done
  echo "test-capi: arm-sim did not start:" >&2
  cat "$scratch/arm.log" >&2
  exit 1
}

# A run on a loaded 2-core machine may end in a timing trip (the process stalled for more than
# 10 periods: sequence-gap or stale-state). That is the guards working, not the ABI failing: tried
# again, up to 3 times. Any other outcome fails at once. The torque-rate limit is raised to
# 10⁶ N·m/s, as in the measurements of docs/realtime.md (after a stall of several ms the law's
# first command may change by more than 10 N·m).
for attempt in 1 2 3; do
  start_arm
  rc=0
  "$scratch/torque_cycle" scenarios/paper-experiment-like.toml "127.0.0.1:$port" 3 1e6 \
    > "$scratch/run.txt" 2> "$scratch/run.err" || rc=$?
  wait "$arm_pid" || { echo "test-capi: arm-sim failed" >&2; cat "$scratch/arm.log" >&2; exit 1; }
  arm_pid=
  cat "$scratch/run.txt" "$scratch/run.err"
  if [ "$rc" -eq 3 ] && grep -Eq "^torque_cycle: (sequence-gap|stale-state) at" "$scratch/run.err"; then
    echo "test-capi: attempt $attempt ended in a timing trip (a stalled machine); again"
    continue
  fi
  break
done
if [ "$rc" -ne 0 ]; then
  echo "test-capi: torque_cycle exited $rc" >&2
  exit 1
fi
grep -q "ended in its hold" "$scratch/arm.log" || { echo "test-capi: the arm never held" >&2; cat "$scratch/arm.log" >&2; exit 1; }
python3 - "$scratch/run.txt" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
m = re.search(r"peak ([0-9.]+), max for t >= 1 s ([0-9.]+)", text)
assert m, "no path error line"
peak, tail = float(m.group(1)), float(m.group(2))
assert 10.0 <= peak <= 25.0, f"peak |e_d| {peak} mm, expected 10-25 (the live runs: 16.2)"
assert tail < 10.0, f"max |e_d| for t >= 1 s {tail} mm, expected below 10"
assert "completed after" in text and "came to rest" in text, text
print(f"test-capi: the C torque cycle completed; |e_d| peak {peak} mm, max for t >= 1 s {tail} mm")
PY
