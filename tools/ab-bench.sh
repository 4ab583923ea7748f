#!/usr/bin/env bash
# A/B wall-time comparison of two `frenet` binaries, as docs/bench.md prescribes: the binaries
# alternate round by round (so a change of load hits both), each round runs
# `frenet bench [SCENARIO] --runs 3 --json`, and the verdict is the median over rounds of the
# per-round ratio B/A for the tick, the step and the 30 s run (min of its runs), each with a
# 90 % bootstrap interval of that median.
#
#   tools/ab-bench.sh [-n ROUNDS] [-s SCENARIO] BINARY_A BINARY_B
#
# Prints one line per round and the medians. Not part of tools/test.sh: timings are of this
# machine under its current load, and no test asserts a timing.
set -euo pipefail
rounds=12
scenario=()
while getopts "n:s:" opt; do
  case "$opt" in
    n) rounds="$OPTARG" ;;
    s) scenario=("$OPTARG") ;;
    *) echo "usage: $0 [-n ROUNDS] [-s SCENARIO] BINARY_A BINARY_B" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
if [ $# -ne 2 ]; then
  echo "usage: $0 [-n ROUNDS] [-s SCENARIO] BINARY_A BINARY_B" >&2
  exit 2
fi
a="$1"; b="$2"
for bin in "$a" "$b"; do
  [ -x "$bin" ] || { echo "$0: $bin is not an executable" >&2; exit 2; }
done
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
for ((r = 1; r <= rounds; r++)); do
  # Alternate which binary goes first, so neither always runs on a warmer or colder machine.
  if ((r % 2)); then order=("$a:A" "$b:B"); else order=("$b:B" "$a:A"); fi
  for entry in "${order[@]}"; do
    bin="${entry%:*}"; tag="${entry##*:}"
    "$bin" bench "${scenario[@]}" --runs 3 --json > "$out/$tag.$r.json"
  done
done
python3 - "$out" "$rounds" "$a" "$b" <<'PY'
import json, random, statistics, sys
out, rounds, a, b = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4]

def kernels(path):
    d = json.load(open(path))
    run = d["run"]["wall_time_s"]
    run = min(run.values()) if isinstance(run, dict) else run
    return {"tick": d["tick"]["median_ns"], "step": d["step"]["median_ns"], "run": run * 1e9}

ratios = {"tick": [], "step": [], "run": []}
print(f"A = {a}\nB = {b}")
print("round   tick A/B [ns]       step A/B [ns]        run A/B [ms]")
for r in range(1, rounds + 1):
    ka, kb = kernels(f"{out}/A.{r}.json"), kernels(f"{out}/B.{r}.json")
    for k in ratios:
        ratios[k].append(kb[k] / ka[k])
    print(f"{r:5d}   {ka['tick']:6.0f} / {kb['tick']:6.0f}   {ka['step']:7.0f} / {kb['step']:7.0f}"
          f"   {ka['run'] / 1e6:7.2f} / {kb['run'] / 1e6:7.2f}")
# A 90 % bootstrap interval of each median (fixed seed: the same rounds print the same
# interval), so that a reading near a target says whether it is within the noise.
rng = random.Random(20261221)
for k, v in ratios.items():
    med = statistics.median(v)
    boot = sorted(statistics.median(rng.choices(v, k=len(v))) for _ in range(2000))
    lo, hi = boot[100], boot[1899]
    print(f"{k:5s} B/A median of {len(v)} per-round ratios: {med:.4f} ({(med - 1) * 100:+.1f} %),"
          f" 90 % interval {(lo - 1) * 100:+.1f} … {(hi - 1) * 100:+.1f} %")
PY
