#!/usr/bin/env python3
"""Golden data for frenet-robot from Pinocchio (an independent rigid-body dynamics library).

Loads the project's own models with Pinocchio and writes, for seeded random (q, v, a, tau):
p (frame origin in the base frame), rot (its rotation base_from_frame, 3 x 3 rows), J (6 x n frame Jacobian, LOCAL_WORLD_ALIGNED), M (CRBA,
both triangles), C (computeCoriolisMatrix), g (computeGeneralizedGravity), rnea(q, v, a) and
aba(q, v, tau). The Rust tests read only the JSON files this script writes.

Continuous joints are converted to revolute joints with +-1e3 rad limits before loading, so
that Pinocchio uses one angle per joint (nq = nv) as frenet-robot does; otherwise it would
represent them as (cos, sin) pairs.

Usage (from the repository root):
    python3 -m venv /tmp/pinvenv && /tmp/pinvenv/bin/pip install -r tools/pinocchio/requirements.txt
    /tmp/pinvenv/bin/python tools/pinocchio/generate_golden.py
"""

import json
import re
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin

ROOT = Path(__file__).resolve().parents[2]
OUT = ROOT / "crates" / "frenet-robot" / "tests" / "data"

# (model file, tip frame, output file, number of cases, seed)
JOBS = [
    ("models/kinova_gen3.urdf", "end_effector_link", "pinocchio_gen3.json", 25, 20240),
    ("crates/frenet-robot/tests/data/random_chain_7_42.urdf", "tip", "pinocchio_random_chain.json", 25, 7),
]


def continuous_to_revolute(xml: str) -> str:
    """Rewrites every continuous joint as a revolute joint with wide limits."""

    def joint(m: re.Match) -> str:
        text = m.group(0).replace('type="continuous"', 'type="revolute"')
        text = re.sub(r'\s(lower|upper)="[^"]*"', "", text)
        return re.sub(r"<limit\s", '<limit lower="-1000" upper="1000" ', text, count=1)

    return re.sub(r'<joint[^>]*type="continuous".*?</joint>', joint, xml, flags=re.S)


def rows(m: np.ndarray) -> list:
    return [[float(x) for x in r] for r in np.atleast_2d(m)]


def vec(v: np.ndarray) -> list:
    return [float(x) for x in np.asarray(v).ravel()]


def random_cases(model: pin.Model, fid: int, count: int, seed: int) -> list:
    """p, J, M, C, g, rnea, aba of frame `fid` at `count` seeded random (q, v, a, tau)."""
    data = model.createData()
    n = model.nv
    rng = np.random.default_rng(seed)
    cases = []
    for _ in range(count):
        q = rng.uniform(-2.0, 2.0, n)
        v = rng.uniform(-2.0, 2.0, n)
        a = rng.uniform(-5.0, 5.0, n)
        tau = rng.uniform(-10.0, 10.0, n)
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        p = data.oMf[fid].translation.copy()
        rot = data.oMf[fid].rotation.copy()
        jac = pin.computeFrameJacobian(model, data, q, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED).copy()
        m = pin.crba(model, data, q).copy()
        m = np.triu(m) + np.triu(m, 1).T
        c = pin.computeCoriolisMatrix(model, data, q, v).copy()
        g = pin.computeGeneralizedGravity(model, data, q).copy()
        tau_rnea = pin.rnea(model, data, q, v, a).copy()
        qdd = pin.aba(model, data, q, v, tau).copy()
        cases.append(
            {
                "q": vec(q),
                "v": vec(v),
                "a": vec(a),
                "tau": vec(tau),
                "p": vec(p),
                "rot": rows(rot),
                "jac": rows(jac),
                "m": rows(m),
                "c": rows(c),
                "g": vec(g),
                "rnea": vec(tau_rnea),
                "aba": vec(qdd),
            }
        )
    return cases


def main() -> int:
    for path, tip, out_name, count, seed in JOBS:
        xml = continuous_to_revolute((ROOT / path).read_text())
        model = pin.buildModelFromXML(xml)
        assert model.nq == model.nv, "continuous joints were not converted"
        fid = model.getFrameId(tip)
        n = model.nv
        cases = random_cases(model, fid, count, seed)
        doc = {
            "generator": "tools/pinocchio/generate_golden.py",
            "pinocchio_version": pin.__version__,
            "model": path,
            "frame": tip,
            "gravity": vec(model.gravity.linear),
            "nq": n,
            "joint_types": "continuous converted to revolute",
            "cases": cases,
        }
        (OUT / out_name).write_text(json.dumps(doc, indent=1) + "\n")
        print(f"wrote {OUT / out_name}: {count} cases, nq = {n}, pinocchio {pin.__version__}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
