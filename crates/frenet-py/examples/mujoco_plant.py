#!/usr/bin/env python3
"""MuJoCo as an independent plant for frenet's controller.

The paper's law (`frenet.Controller` on the built-in kinova-gen3 model) is ticked once per
control period (1 kHz) on a plant that MuJoCo (PyPI `mujoco`) integrates, the torque held for
the period (`qfrc_applied`, RK4 at the scenario's substep, contacts and joint limits off, as in
frenet's plant). Two plants:

  same   MuJoCo compiles models/kinova_gen3.urdf — the file frenet's built-in model was written
         from — with the scenario's armature. Compared with frenet's own sampled run of the same
         scenario (`frenet.run`): the two simulators integrate the same equations, so the
         difference measures how far two independent implementations agree.
  vision MuJoCo compiles models/kinova_gen3_vision.urdf (the bracelet with the vision module: other
         mass, centre of mass and inertia) with the armature and a joint damping (assumptions,
         below) while the controller keeps the nominal model. Does the law still follow the path?
         Compared with frenet's run of the same plant (`[plant] model = "kinova-gen3-vision"`,
         the damping as `friction_viscous`), which it should equal as closely as `same` does.

Usage:  python mujoco_plant.py [--duration 30] [--out DIR]
Prints one table; with --out writes each run as a robot log (t, q, q_dot, u, s: the format
`frenet compare` reads, docs/compare.md) so that `frenet compare` draws the figures.
"""

import argparse
import csv
import math
import pathlib
import sys

import numpy as np

import frenet

ROOT = pathlib.Path(__file__).resolve().parents[3]
SCENARIO = ROOT / "scenarios" / "mujoco" / "paper-sampled.toml"
# Assumptions of the `vision` plant (Kinova publishes neither): the scenario's armature, and a
# joint damping of 0.1 N·m·s/rad on every joint (the viscous friction assumed in
# scenarios/paper-experiment-like.toml for the large actuators).
VISION_DAMPING = 0.1


def mujoco_plant(urdf, armature, damping, timestep):
    """A MuJoCo model of `urdf` with frenet's plant conventions."""
    import mujoco

    m = mujoco.MjModel.from_xml_path(str(urdf))
    m.opt.timestep = timestep
    m.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    # frenet's plant has neither contacts nor joint-limit forces (a run stops at a joint limit).
    m.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONSTRAINT)
    m.dof_armature[:] = armature
    m.dof_damping[:] = damping
    m.opt.gravity[:] = (0.0, 0.0, -9.81)
    return m


def run_mujoco(scenario, urdf, armature, damping, duration):
    """Ticks frenet.Controller(scenario) on MuJoCo; returns the log as arrays."""
    import mujoco

    ctrl = frenet.Controller(scenario)
    rate_substeps = int(round(json_field(scenario, "substeps")))
    m = mujoco_plant(urdf, armature, damping, ctrl.period / rate_substeps)
    d = mujoco.MjData(m)
    q0 = np.array(json_field(scenario, "q0"))
    d.qpos[:] = q0
    d.qvel[:] = 0.0
    mujoco.mj_forward(m, d)
    steps = int(round(duration / ctrl.period))
    n = ctrl.n
    log = {k: np.empty((steps + 1, n)) for k in ("q", "q_dot", "u")}
    log["t"] = np.arange(steps + 1) * ctrl.period
    log["s"] = np.empty(steps + 1)
    log["e_d_norm"] = np.empty(steps + 1)
    u = np.empty(n)
    for k in range(steps + 1):
        t = log["t"][k]
        q, qd = d.qpos.copy(), d.qvel.copy()
        s = ctrl.s
        ctrl.tick(t, q, qd, out=u)
        log["q"][k], log["q_dot"][k], log["u"][k], log["s"][k] = q, qd, u, s
        log["e_d_norm"][k] = math.sqrt(sum(x * x for x in ctrl.e_d))
        if ctrl.singular or ctrl.projection_failure or not np.isfinite(u).all():
            raise RuntimeError(f"the controller stopped at t = {t} s")
        d.qfrc_applied[:] = u
        mujoco.mj_step(m, d, nstep=rate_substeps)
    return log


def json_field(scenario, name):
    """A field of the validated scenario (summary.json's `scenario`), wherever it is nested."""
    import json

    def find(x):
        if isinstance(x, dict):
            if name in x:
                return x[name]
            for v in x.values():
                found = find(v)
                if found is not None:
                    return found
        return None

    value = find(json.loads(scenario.to_json()))
    if value is None:
        raise KeyError(f"the scenario has no field {name!r}")
    return value


def frenet_log(result, n):
    ts = result.timeseries
    log = {
        "t": ts["t"],
        "q": np.column_stack([ts[f"q{i}"] for i in range(1, n + 1)]),
        "u": np.column_stack([ts[f"u{i}"] for i in range(1, n + 1)]),
        "e_d_norm": ts["e_d_norm"],
    }
    return log


def metrics(log):
    """Peak ‖e_d‖, and its max and RMS after 1 s [m]."""
    e, t = log["e_d_norm"], log["t"]
    after = e[t >= 1.0]
    return e.max(), after.max(), math.sqrt((after**2).mean())


def difference(a, b):
    """max |Δq| [rad], max |Δ‖e_d‖| [m] over the common samples."""
    k = min(len(a["t"]), len(b["t"]))
    assert np.allclose(a["t"][:k], b["t"][:k], atol=1e-9)
    return (
        np.abs(a["q"][:k] - b["q"][:k]).max(),
        np.abs(a["e_d_norm"][:k] - b["e_d_norm"][:k]).max(),
    )


def scenarios(duration):
    """The nominal-plant scenario and its `vision`-plant variant, both for `duration` s."""
    same = frenet.Scenario.load(SCENARIO)
    same.set("simulation.duration", duration)
    vision = same.copy()
    vision.set("plant.model", "kinova-gen3-vision")
    vision.set("plant.friction_viscous", VISION_DAMPING)
    return same, vision


def compare(duration):
    """Runs both plants in both simulators; returns {plant: (mujoco log, frenet log)}."""
    same, vision = scenarios(duration)
    armature = json_field(same, "armature")
    out = {}
    for name, sc, urdf, damping in (
        ("same", same, ROOT / "models" / "kinova_gen3.urdf", 0.0),
        ("vision", vision, ROOT / "models" / "kinova_gen3_vision.urdf", VISION_DAMPING),
    ):
        result = frenet.run(sc)
        if not result.termination.completed:
            raise RuntimeError(f"frenet's {name} run ended early: {result.termination}")
        out[name] = (run_mujoco(sc, urdf, armature, damping, duration), frenet_log(result, sc.n))
    return out


def write_log(path, log):
    n = log["q"].shape[1]
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(
            ["t"]
            + [f"q{i}" for i in range(1, n + 1)]
            + [f"q_dot{i}" for i in range(1, n + 1)]
            + [f"u{i}" for i in range(1, n + 1)]
            + ["s"]
        )
        for k in range(len(log["t"])):
            w.writerow(
                [repr(float(log["t"][k]))]
                + [repr(float(x)) for x in log["q"][k]]
                + [repr(float(x)) for x in log["q_dot"][k]]
                + [repr(float(x)) for x in log["u"][k]]
                + [repr(float(log["s"][k]))]
            )


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--duration", type=float, default=30.0, help="simulated time [s] (30)")
    ap.add_argument("--out", type=pathlib.Path, help="write the MuJoCo runs as robot logs here")
    args = ap.parse_args()
    runs = compare(args.duration)
    print(f"{args.duration:g} s, law at 1 kHz, torque held; ‖e_d‖ in mm")
    print("| plant | simulator | peak ‖e_d‖ | max after 1 s | RMS after 1 s | max abs Δq vs frenet [rad] | max abs Δ‖e_d‖ vs frenet [m] |")
    print("|---|---|---|---|---|---|---|")
    for name, (mj, fr) in runs.items():
        dq, de = difference(mj, fr)
        for sim, log in (("frenet", fr), ("MuJoCo", mj)):
            peak, mx, rms = metrics(log)
            diff = f"{dq:.2e} | {de:.2e}" if sim == "MuJoCo" else "– | –"
            print(f"| {name} | {sim} | {peak * 1e3:.4f} | {mx * 1e3:.4f} | {rms * 1e3:.4f} | {diff} |")
    if args.out:
        args.out.mkdir(parents=True, exist_ok=True)
        for name, (mj, _) in runs.items():
            write_log(args.out / f"mujoco-{name}.csv", mj)
        print(f"logs: {args.out}/mujoco-same.csv, mujoco-vision.csv")
    return 0


if __name__ == "__main__":
    sys.exit(main())
