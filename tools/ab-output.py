#!/usr/bin/env python3
"""Interleaved wall-time A/B of whole `frenet run`s (issue 17, docs/bench.md "Output").

    tools/ab-output.py [-n RUNS] [--args=--no-plots] BINARY_A BINARY_B [BINARY_C ...]

Each iteration runs every binary once, in an order that rotates from iteration to iteration,
on the paper case (`run --out SCRATCH --force -q` plus --args), so a change of the host's speed
hits every binary alike; prints min, median, and the median of the per-iteration ratios to A.
Writes only into a mktemp -d directory. Not a test: no timing is asserted anywhere.
"""
import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
p.add_argument("-n", "--runs", type=int, default=40)
p.add_argument("--args", default="", help="extra arguments of `frenet run`, e.g. --no-plots")
p.add_argument("binaries", nargs="+")
a = p.parse_args()
for b in a.binaries:
    if not (os.path.isfile(b) and os.access(b, os.X_OK)):
        sys.exit(f"{sys.argv[0]}: {b} is not an executable")
scratch = tempfile.mkdtemp()
try:
    times = {b: [] for b in a.binaries}
    for i in range(a.runs + 1):
        k = i % len(a.binaries)
        order = a.binaries[k:] + a.binaries[:k]
        for b in order:
            cmd = [b, "run", "--out", os.path.join(scratch, "out"), "--force", "-q"]
            cmd += a.args.split()
            t0 = time.perf_counter()
            subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
            if i > 0:  # the first iteration warms the caches
                times[b].append(time.perf_counter() - t0)
finally:
    shutil.rmtree(scratch)
base = times[a.binaries[0]]
print(f"frenet run {a.args} ({a.runs} interleaved runs each)")
for b, t in times.items():
    ratio = statistics.median(x / y for x, y in zip(t, base))
    print(f"  {b:<40} min {min(t):.3f} s  median {statistics.median(t):.3f} s  "
          f"median ratio to A {ratio:.3f}")
