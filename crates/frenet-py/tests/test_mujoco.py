"""MuJoCo (PyPI `mujoco`) as an independent plant: frenet.Controller ticked at 1 kHz on MuJoCo
compiling frenet's own Gen3 URDFs gives frenet's own sampled runs (examples/mujoco_plant.py; the
full 30 s in the README). 1 s here."""

import sys

import numpy as np
import pytest
from conftest import ROOT

pytest.importorskip("mujoco")
sys.path.insert(0, str(ROOT / "crates" / "frenet-py" / "examples"))
import mujoco_plant as mp  # noqa: E402

DURATION = 1.0


def test_mujoco_and_frenet_integrate_the_same_closed_loop():
    runs = mp.compare(DURATION)
    for name, (mj, fr) in runs.items():
        assert len(mj["t"]) == len(fr["t"]) == int(DURATION * 1000) + 1
        dq, de = mp.difference(mj, fr)
        print(f"{name}: max |Δq| {dq:.2e} rad, max |Δ‖e_d‖| {de:.2e} m")
        # Two implementations of the same dynamics and RK4 at the same step: rounding only.
        assert dq < 1e-12 and de < 1e-12, (name, dq, de)
    # The plants differ (bracelet with the vision module, joint damping), and it shows.
    same, vision = runs["same"][1], runs["vision"][1]
    assert np.abs(same["q"] - vision["q"]).max() > 1e-4


def test_the_comparison_sees_a_small_change_of_the_plant():
    # 5 % less armature in MuJoCo only: the agreement above is not an accident of insensitivity.
    same, _ = mp.scenarios(DURATION)
    fr = mp.frenet_log(mp.frenet.run(same), 7)
    mj = mp.run_mujoco(same, ROOT / "models" / "kinova_gen3.urdf", 0.19, 0.0, DURATION)
    dq, de = mp.difference(mj, fr)
    assert dq > 1e-5 and de > 1e-6, (dq, de)
