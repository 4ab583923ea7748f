#!/usr/bin/env bash
# The orientation tick against the paper tick (issue 11: "a tick with orientation control stays
# <= 2x today's tick", docs/orientation.md "Speed"). ROUNDS alternating rounds (default 12) of
# `frenet bench --json` on scenarios/paper-helix.toml and scenarios/paper-helix-orientation.toml
# with the same binary; per round the ratio of the tick medians, then the median of those ratios
# (the load of a shared machine drifts between rounds, less within one). Then, unless
# CALLGRIND=0, the instructions per `ClosedLoop::control_with` of a 1 s run of each under callgrind.
# Usage: tools/bench-orientation.sh [FRENET ...]   (default target/release/frenet; several
# binaries are measured round by round, side by side). Writes only into a mktemp -d dir.
set -euo pipefail
cd "$(dirname "$0")/.."
BINS=("$@")
[ ${#BINS[@]} -eq 0 ] && BINS=(target/release/frenet)
SCRATCH=$(mktemp -d)
trap 'rm -rf "$SCRATCH"' EXIT
echo "load: $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) cores"
tick() {
  "$1" bench "$2" --json --runs 1 --duration 9 |
    python3 -c 'import json, sys; print(json.load(sys.stdin)["tick"]["median_ns"])'
}
for r in $(seq "${ROUNDS:-12}"); do
  for b in "${BINS[@]}"; do
    echo "$b $(tick "$b" scenarios/paper-helix.toml) $(tick "$b" scenarios/paper-helix-orientation.toml)"
  done
done >"$SCRATCH/rounds"
python3 - "$SCRATCH/rounds" <<'EOF'
import statistics, sys
rows = {}
for line in open(sys.argv[1]):
    b, p, o = line.split()
    rows.setdefault(b, []).append((float(p), float(o)))
for b, r in rows.items():
    ratios = [o / p for p, o in r]
    print(f"{b}: {len(r)} rounds, tick median of rounds: paper {statistics.median(p for p, _ in r):.0f} ns, "
          f"orientation {statistics.median(o for _, o in r):.0f} ns; ratio median {statistics.median(ratios):.3f} "
          f"(min {min(ratios):.3f}, max {max(ratios):.3f})")
EOF
[ "${CALLGRIND:-1}" = 0 ] && exit 0
for b in "${BINS[@]}"; do
  for s in paper-helix paper-helix-orientation; do
    valgrind --tool=callgrind --callgrind-out-file="$SCRATCH/cg.out" --compress-strings=no \
      --toggle-collect='*ClosedLoop::control_with*' \
      "$b" run "scenarios/$s.toml" --duration 1 --no-plots -q --out "$SCRATCH/o" --force >/dev/null 2>&1
    total=$(callgrind_annotate "$SCRATCH/cg.out" 2>/dev/null | awk '/PROGRAM TOTALS/ {gsub(",", "", $1); print $1; exit}')
    calls=$(awk '/^cfn=.*control_with/ {getline; if ($0 ~ /^calls=/) {split($0, a, "[= ]"); s += a[2]}} END {print s}' "$SCRATCH/cg.out")
    echo "$b $s: $(python3 -c "print(round($total / $calls))") instructions per control_with ($calls calls)"
  done
done
