#!/usr/bin/env python3
"""Checks a view.html as headless Chromium left it (--dump-dom, docs/view.md): the page parsed
its data and reported no error, and at every probed time the tip the page computed from q with
its own forward kinematics equals the run's recorded p (timeseries.csv) to 1e-6 m.

usage: check-view.py DOM.html TOL_M RUN_DIR [RUN_DIR ...]   (one run directory per run of the page)
"""
import csv
import html
import json
import re
import sys


def element(dom, ident):
    m = re.search(r'<pre id="%s"[^>]*>(.*?)</pre>' % ident, dom, re.S)
    if not m:
        sys.exit("check-view: no element #%s in the page" % ident)
    return json.loads(html.unescape(m.group(1)))


def main():
    dom_file, tol, run_dirs = sys.argv[1], float(sys.argv[2]), sys.argv[3:]
    dom = open(dom_file, encoding="utf-8").read()
    status = element(dom, "status")
    if not status["ok"] or status["errors"]:
        sys.exit("check-view: the page reports %s" % status)
    if len(status["runs"]) != len(run_dirs):
        sys.exit("check-view: %d runs in the page, %d given" % (len(status["runs"]), len(run_dirs)))
    tables = []
    for d in run_dirs:
        with open(d + "/timeseries.csv", newline="") as f:
            rows = list(csv.reader(f))
        head = rows[0]
        cols = [head.index(c) for c in ("t", "p_x", "p_y", "p_z")]
        tables.append([[float(r[j]) for j in cols] for r in rows[1:]])
    probes = element(dom, "probe")
    if not probes:
        sys.exit("check-view: no probe results (the page was not opened with #probe=…)")
    worst = 0.0
    for p in probes:
        t, px, py, pz = tables[p["run"]][p["row"]]
        # The page holds t to 1e-9 s (docs/view.md).
        if abs(t - p["t"]) > 1e-9:
            sys.exit("check-view: run %d row %d: t = %r in the CSV, %r in the page" % (p["run"], p["row"], t, p["t"]))
        if not (p["t"] <= p["time"] + 1e-9 and p["time"] - p["t"] <= 0.05 or p["time"] >= tables[p["run"]][-1][0]):
            sys.exit("check-view: probe at %r s showed the frame at %r s" % (p["time"], p["t"]))
        err = max(abs(a - b) for a, b in zip(p["tip"], (px, py, pz)))
        worst = max(worst, err)
        if not err <= tol:
            sys.exit("check-view: run %d at t = %r s: tip %r from the page's FK, p = %r in the CSV (%.3g m apart)"
                     % (p["run"], p["t"], p["tip"], [px, py, pz], err))
    print("check-view: %d probes on %d run(s), %s frames: page FK tip vs CSV p within %.2e m (tolerance %g m), no errors; ready %s ms after navigation"
          % (len(probes), len(run_dirs), "+".join(str(r["frames"]) for r in status["runs"]), worst, tol, status["ready_ms"]))


main()
