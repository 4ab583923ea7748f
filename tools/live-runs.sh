#!/usr/bin/env bash
# The four timing runs of docs/realtime.md ("Measurements"): `frenet live` of
# scenarios/paper-experiment-like.toml (30 s at 1 kHz) against `--robot sim` and against
# `frenet arm-sim --udp` in another process, each once idle and once with the other core loaded
# (a `yes > /dev/null` pinned to CPU 0, the loop being on the last CPU; killed by its PID after
# the run). Then, for comparison with the machine itself, the bare clock_nanosleep loop of
# tools/sleep-jitter.c (SCHED_FIFO 80 on the loop's CPU, as `frenet live` asks), idle and loaded.
# Prints one markdown table row per run from the live.json each run writes.
#
# Not part of tools/test.sh: timing on a shared machine is not a test. Run it on a quiet one, as
# root (or with CAP_SYS_NICE and a memlock limit) so that `--realtime try` gets SCHED_FIFO:
#   tools/live-runs.sh [FRENET_BINARY]       (default: target/release/frenet, built if missing)
# Environment: DURATION (s, default 30), BASELINE (s of sleep-jitter per condition, default 10,
# 0: none), LIVE_ARGS (extra `frenet live` flags, default "--torque-rate 1e6", as the table's
# earlier runs).
set -euo pipefail
cd "$(dirname "$0")/.."
duration=${DURATION:-30}
baseline=${BASELINE:-10}
live_args=${LIVE_ARGS:---torque-rate 1e6}
sc=scenarios/paper-experiment-like.toml
if [ -n "${1:-}" ]; then
  frenet=$(realpath "$1")
else
  frenet=$PWD/target/release/frenet
  [ -x "$frenet" ] || cargo build --locked --release -q -p frenet-cli
fi
[ -x "$frenet" ] || { echo "live-runs: no frenet binary at $frenet" >&2; exit 1; }
command -v python3 >/dev/null || { echo "live-runs: python3 is needed to read live.json" >&2; exit 1; }
ncpu=$(nproc)
[ "$ncpu" -ge 2 ] || { echo "live-runs: needs 2 CPUs (the loop on one, the load on another)" >&2; exit 1; }
loop_cpu=$((ncpu - 1))

scratch=$(mktemp -d)
load_pid=
arm_pid=
cleanup() {
  if [ -n "$load_pid" ]; then kill "$load_pid" 2>/dev/null || true; fi
  if [ -n "$arm_pid" ]; then kill "$arm_pid" 2>/dev/null || true; fi
  rm -rf "$scratch"
}
trap cleanup EXIT

load_on() {
  taskset -c 0 yes > /dev/null &
  load_pid=$!
}
load_off() {
  if [ -n "$load_pid" ]; then kill "$load_pid"; wait "$load_pid" 2>/dev/null || true; fi
  load_pid=
}

# A free loopback UDP port (bound and released by the kernel's choice).
free_port() {
  python3 -c 'import socket; s=socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

row() { # NAME DIR
  python3 - "$1" "$2/live.json" <<'PY'
import json, sys
name, path = sys.argv[1], sys.argv[2]
j = json.load(open(path))
tm = j["timing"]
us = lambda p: " / ".join(f"{p[k] * 1e6:.1f}" for k in ("p50", "p99", "max"))
st = j["stop"]
print(f"| {name} | {st['reason']} at {st['t']:.2f} s | {us(tm['period_jitter'])} | "
      f"{us(tm['tick_latency'])} | {tm['missed_deadlines']} | {j['realtime']} |")
PY
}

run_one() { # NAME ROBOT(sim|udp)
  local name=$1 robot=$2 out=$scratch/$1
  local url=sim
  if [ "$robot" = udp ]; then
    local port
    port=$(free_port)
    "$frenet" arm-sim --udp "127.0.0.1:$port" --scenario "$sc" --idle 5 > "$scratch/$name-arm.txt" &
    arm_pid=$!
    sleep 0.5
    url=udp://127.0.0.1:$port
  fi
  # Exit code 3 is a guard stop: a result, reported in the row.
  # shellcheck disable=SC2086
  "$frenet" live "$sc" --robot "$url" --duration "$duration" --cpu "$loop_cpu" --out "$out" \
    $live_args > "$scratch/$name.txt" || [ $? -eq 3 ] ||
    { cat "$scratch/$name.txt" >&2; exit 1; }
  if [ -n "$arm_pid" ]; then wait "$arm_pid" || true; arm_pid=; fi
  row "$name" "$out"
}

echo "| run | stop | period jitter p50 / p99 / max [µs] | tick latency p50 / p99 / max [µs] | missed deadlines | realtime |"
echo "|---|---|---|---|---|---|"
run_one "sim, idle" sim
run_one "udp, idle" udp
load_on
run_one "sim, loaded" sim
run_one "udp, loaded" udp
load_off

if [ "$baseline" != 0 ]; then
  command -v cc >/dev/null || { echo "live-runs: no C compiler for the baseline" >&2; exit 0; }
  cc -O2 -o "$scratch/sleep-jitter" tools/sleep-jitter.c
  echo
  echo "The machine without frenet (tools/sleep-jitter.c, ${baseline} s each, SCHED_FIFO 80 on CPU $loop_cpu):"
  echo
  echo "- idle: $("$scratch/sleep-jitter" "$baseline" 80 "$loop_cpu")"
  load_on
  echo "- loaded: $("$scratch/sleep-jitter" "$baseline" 80 "$loop_cpu")"
  load_off
fi
