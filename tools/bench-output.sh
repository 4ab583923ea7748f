#!/usr/bin/env bash
# What `frenet run` spends on output (issue 17, docs/bench.md "Output"): hyperfine of the paper
# case with all figures and with --no-plots, then callgrind of `frenet run --duration 2` split
# into the simulation (`Simulation::run`) and `write_results`, inclusive instruction counts.
# Usage: tools/bench-output.sh [FRENET ...]   (default target/release/frenet; several binaries,
# e.g. a copy built from the commit before, are measured in the same session, side by side).
# Needs hyperfine (apt-get install hyperfine) and valgrind. Writes only into a mktemp -d dir.
set -euo pipefail
cd "$(dirname "$0")/.."
BINS=("$@")
[ ${#BINS[@]} -eq 0 ] && BINS=(target/release/frenet)
SCRATCH=$(mktemp -d)
trap 'rm -rf "$SCRATCH"' EXIT
echo "load: $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) cores"
ARGS=()
for b in "${BINS[@]}"; do
  ARGS+=("$b run --out $SCRATCH/all --force -q" "$b run --out $SCRATCH/np --force -q --no-plots")
done
hyperfine -N -w 3 -r "${RUNS:-20}" --export-json "$SCRATCH/h.json" "${ARGS[@]}" >/dev/null
python3 - "$SCRATCH/h.json" <<'EOF'
import json, sys, statistics
for r in json.load(open(sys.argv[1]))["results"]:
    t = r["times"]
    print(f"{r['command']:<90} min {min(t):.3f} s  median {statistics.median(t):.3f} s  "
          f"user {r['user']:.3f} s  system {r['system']:.3f} s")
EOF
for b in "${BINS[@]}"; do
  valgrind --tool=callgrind --callgrind-out-file="$SCRATCH/cg.out" \
    "$b" run --duration 2 --out "$SCRATCH/cg" --force -q >/dev/null 2>&1
  callgrind_annotate --inclusive=yes "$SCRATCH/cg.out" 2>/dev/null | python3 -c '
import re, sys
cost = {}
TOTAL = 0
for line in sys.stdin:
    t = re.match(r"\s*([\d,]+) \([^)]*\)\s+PROGRAM TOTALS", line)
    if t:
        TOTAL = int(t.group(1).replace(",", ""))
    m = re.match(r"\s*([\d,]+) \([^)]*\)\s+[^:]*:(.*) \[", line)
    if m:
        cost.setdefault(m.group(2), int(m.group(1).replace(",", "")))
run = cost.get("frenet_cli::cmd::run::run", 0)
sim = cost.get("frenet_sim::run::<impl frenet_sim::simulation::Simulation>::run", 0)
write = cost.get("frenet_cli::cmd::run::write_results", 0)
# Figures drawn on rayon workers are not below write_results: output is every instruction
# but those of the run before write_results (scenario, path, simulation) and the start-up.
total = TOTAL
out = total - (run - write)
print(f"callgrind --duration 2: total {total/1e6:.1f} M Ir, simulation (Simulation::run) {sim/1e6:.1f} M, "
      f"before write_results {(run - write)/1e6:.1f} M, output {out/1e6:.1f} M = {out/max(sim, 1):.2f}x the simulation")
'
done
