#!/usr/bin/env bash
# What `frenet run` spends on output (issue 17, docs/bench.md "Output"): hyperfine of the paper
# case with all figures and with --no-plots, then callgrind of `frenet run --duration 2` split
# into the simulation (`Simulation::run`) and `write_results`, inclusive instruction counts.
# Usage: tools/bench-output.sh [FRENET ...]   (default target/release/frenet; several binaries,
# e.g. a copy built from the commit before, are measured in the same session, side by side).
# ROUNDS (default 4) rounds of RUNS (default 6) runs of each, the binaries' order alternating.
# Needs hyperfine (apt-get install hyperfine) and valgrind. Writes only into a mktemp -d dir.
set -euo pipefail
cd "$(dirname "$0")/.."
BINS=("$@")
[ ${#BINS[@]} -eq 0 ] && BINS=(target/release/frenet)
SCRATCH=$(mktemp -d)
trap 'rm -rf "$SCRATCH"' EXIT
echo "load: $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) cores"
# Rounds of a few runs each, the binaries' order alternating from round to round, so that a
# change of load (2 cores shared with other builders) hits every binary alike.
for ((r = 1; r <= ${ROUNDS:-4}; r++)); do
  ORDER=("${BINS[@]}")
  if ((r % 2 == 0)); then
    ORDER=()
    for ((i = ${#BINS[@]} - 1; i >= 0; i--)); do ORDER+=("${BINS[$i]}"); done
  fi
  for k in "${!ORDER[@]}"; do
    b=${ORDER[$k]}
    hyperfine -N -w 1 -r "${RUNS:-6}" --export-json "$SCRATCH/h.$r.$k.json" \
      "$b run --out $SCRATCH/all --force -q" "$b run --out $SCRATCH/np --force -q --no-plots" >/dev/null
  done
done
python3 - "$SCRATCH" "${BINS[@]}" <<'EOF'
import glob, json, os, statistics, sys
scratch, bins = sys.argv[1], sys.argv[2:]
runs = {}
for f in sorted(glob.glob(os.path.join(scratch, "h.*.json"))):
    for r in json.load(open(f))["results"]:
        e = runs.setdefault(r["command"], {"t": [], "user": [], "system": []})
        e["t"] += r["times"]
        e["user"].append(r["user"])
        e["system"].append(r["system"])
for b in bins:
    for c, e in runs.items():
        if c.startswith(b + " "):
            t = e["t"]
            print(f"{c:<90} min {min(t):.3f} s  median {statistics.median(t):.3f} s  "
                  f"user {statistics.mean(e['user']):.3f} s  system {statistics.mean(e['system']):.3f} s"
                  f"  ({len(t)} runs)")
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
# Simulation::run, or run_streaming (the CSV written by its own thread as the run goes on),
# whichever holds the run loop once inlined.
sim = max((v for k, v in cost.items()
           if re.fullmatch(r"frenet_sim::run::<impl frenet_sim::simulation::Simulation>::run(_into|_streaming)?", k)),
          default=0)
write = cost.get("frenet_cli::cmd::run::write_results", 0)
# Figures drawn on rayon workers are not below write_results: output is every instruction
# but those of the run before write_results (scenario, path, simulation) and the start-up.
total = TOTAL
out = total - (run - write)
print(f"callgrind --duration 2: total {total/1e6:.1f} M Ir, simulation (Simulation::run) {sim/1e6:.1f} M, "
      f"before write_results {(run - write)/1e6:.1f} M, output {out/1e6:.1f} M = {out/max(sim, 1):.2f}x the simulation")
'
done
