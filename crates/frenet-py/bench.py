#!/usr/bin/env python3
"""Per-call costs of the Python package, side by side with Pinocchio (PyPI `pin`) in one run.

    python crates/frenet-py/bench.py [--cli target/release/frenet]

Prints (best of several repeats; nothing here is asserted):
- frenet.run on the paper case (NumPy conversion and summary included) against the integration
  time `stats.wall_time` of `frenet run --no-plots` (the CLI at --cli) and of the run itself;
- Controller.tick and Model.rnea per call from Python with out=, pin.rnea beside them;
- batched Model.rnea on 10^4 states (per state) against a Python loop over pin.rnea;
- a law written in Python (frenet.run(..., law=)) against the same built-in law, per step.
The Rust kernel's own cost per RNEA is `cargo bench -p frenet-robot --bench dynamics -- rnea`.
"""

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import frenet

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools" / "pinocchio"))


def best(f, repeats=7):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def per_call(f, calls, repeats=7):
    def loop():
        for _ in range(calls):
            f()

    return best(loop, repeats) / calls


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--cli", default=str(ROOT / "target" / "release" / "frenet"))
    args = ap.parse_args()

    # frenet.run vs the CLI's integration time.
    sc = frenet.Scenario.paper()
    frenet.run(sc)
    walls, integrations = [], []
    for _ in range(7):
        t0 = time.perf_counter()
        r = frenet.run(sc)
        walls.append(time.perf_counter() - t0)
        integrations.append(r.summary["stats"]["wall_time"])
    cli_times = []
    if Path(args.cli).is_file():
        with tempfile.TemporaryDirectory() as d:
            for i in range(7):
                out = Path(d) / f"run{i}"
                subprocess.run([args.cli, "run", "--quiet", "--no-plots", "--out", str(out)], check=True)
                cli_times.append(json.loads((out / "summary.json").read_text())["stats"]["wall_time"])
    print("paper case, 30 s simulated (best of 7):")
    print(f"  frenet.run (whole call, NumPy + summary)   {min(walls) * 1e3:8.2f} ms")
    print(f"  of which the integration (stats.wall_time) {min(integrations) * 1e3:8.2f} ms")
    if cli_times:
        print(f"  CLI frenet run --no-plots stats.wall_time  {min(cli_times) * 1e3:8.2f} ms  ({args.cli})")
        print(f"  ratio frenet.run / CLI integration         {min(walls) / min(cli_times):8.3f}")
    else:
        print(f"  (no CLI at {args.cli}: build it with cargo build --release -p frenet-cli)")

    # A law written in Python in the simulator: the pd-gravity shoot-out law as a callback
    # (u = -K_d e_q_dot - K_p e_q + g, e_q integrated in Python) against the built-in law.
    law_sc = frenet.Scenario.load(ROOT / "scenarios" / "shootout" / "pd-gravity.toml")
    k_p, k_d = 100.0, 20.0

    class PdGravity:
        def __init__(self):
            self.e_q = np.zeros(7)

        def tick(self, tick):
            self.e_q += tick.dt * tick.e_q_dot
            return -k_d * tick.e_q_dot - k_p * self.e_q + tick.gravity, np.full(7, k_d)

    t_builtin = best(lambda: frenet.run(law_sc), 3)
    t_python = best(lambda: frenet.run(law_sc, law=PdGravity(), needs=["gravity"]), 3)
    steps = int(round(law_sc.duration / 0.001))
    print(f"pd-gravity shoot-out run, 30 s at 1 ms steps (best of 3):")
    print(f"  built-in law                               {t_builtin * 1e3:8.2f} ms")
    print(f"  the same law in Python (law=, needs=)      {t_python * 1e3:8.2f} ms  "
          f"= +{(t_python - t_builtin) / steps * 1e6:.2f} us per step")

    # Per-call costs from Python.
    import pinocchio as pin
    from generate_golden import continuous_to_revolute

    model = frenet.Model.builtin("kinova-gen3")
    pm = pin.buildModelFromXML(continuous_to_revolute((ROOT / "models" / "kinova_gen3.urdf").read_text()))
    pd = pm.createData()
    rng = np.random.default_rng(1)
    q, v, a = (rng.uniform(-2, 2, 7) for _ in range(3))
    out = np.empty(7)
    ctrl = frenet.Controller(frenet.Scenario.paper())
    q0 = np.array(json.loads(frenet.Scenario.paper().to_json())["q0"])
    qd0 = np.zeros(7)
    u = np.empty(7)
    calls = 100_000
    t_tick = per_call(lambda: ctrl.tick(0.0, q0, qd0, out=u), calls)
    t_rnea = per_call(lambda: model.rnea(q, v, a, out=out), calls)
    t_rnea_alloc = per_call(lambda: model.rnea(q, v, a), calls)
    t_pin = per_call(lambda: pin.rnea(pm, pd, q, v, a), calls)
    t_empty = per_call(lambda: None, calls)
    print(f"per call from Python (best of 7 x {calls} calls; an empty lambda costs {t_empty * 1e9:.0f} ns):")
    print(f"  Controller.tick(t, q, q_dot, out=u)        {t_tick * 1e6:8.3f} us")
    print(f"  Model.rnea(q, v, a, out=tau)               {t_rnea * 1e6:8.3f} us")
    print(f"  Model.rnea(q, v, a) (new array)            {t_rnea_alloc * 1e6:8.3f} us")
    print(f"  pin.rnea(model, data, q, v, a)             {t_pin * 1e6:8.3f} us")

    # Batches.
    m = 10_000
    Q, V, A = (rng.uniform(-2, 2, (m, 7)) for _ in range(3))
    OUT = np.empty((m, 7))
    t_batch = best(lambda: model.rnea(Q, V, A, out=OUT))

    def pin_loop():
        for i in range(m):
            pin.rnea(pm, pd, Q[i], V[i], A[i])

    t_loop = best(pin_loop)
    assert np.allclose(OUT[-1], pin.rnea(pm, pd, Q[-1], V[-1], A[-1]), rtol=1e-9, atol=1e-9)
    print(f"10^4 states (best of 7):")
    print(f"  Model.rnea batch (m, 7), out=              {t_batch * 1e3:8.3f} ms  = {t_batch / m * 1e9:6.0f} ns/state")
    print(f"  Python loop over pin.rnea                  {t_loop * 1e3:8.3f} ms  = {t_loop / m * 1e9:6.0f} ns/state")
    print(f"  speed-up of the batch                      {t_loop / t_batch:8.1f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
