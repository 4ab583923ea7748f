"""A joint-torque law written in Python, run by the simulator (frenet.run(scenario, law=...)):
the same formula as a built-in law gives the built-in's run; it is called once per step with the
step as dt; its exceptions and bad return values come back as Python exceptions."""

import numpy as np
import pytest
from conftest import ROOT

import frenet

K_P, K_D = 100.0, 20.0
DURATION = 1.0


def pd_gravity_scenario(duration=DURATION):
    sc = frenet.Scenario.load(ROOT / "scenarios" / "shootout" / "pd-gravity.toml")
    sc.set("simulation.duration", duration)
    sc.set("controller.dynamic.k_p", K_P)
    sc.set("controller.dynamic.k_d", K_D)
    return sc


class PdGravity:
    """pd-gravity in Python: u = -K_d ė_q - K_p e_q + g(q) with e_q = ∫ė_q dt integrated as the
    semi-implicit step does (with the step's end velocity, which is the next tick's q_dot)."""

    def __init__(self):
        self.e_q = np.zeros(7)
        self.q_dot_ref = None
        self.calls = []

    def tick(self, tick):
        self.calls.append((tick.t, tick.dt))
        if self.q_dot_ref is not None:
            self.e_q += tick.dt * (tick.q_dot - self.q_dot_ref)
        self.q_dot_ref = tick.q_dot_ref
        u = -K_D * tick.e_q_dot - K_P * self.e_q + tick.gravity
        # d = -du/dq_dot = K_d: the semi-implicit step takes the stiff term implicitly, as the
        # built-in law declares it.
        return u, np.full(7, K_D)


def test_a_python_pd_gravity_law_gives_the_built_in_run():
    sc = pd_gravity_scenario()
    ref = frenet.run(sc)
    assert ref.termination.completed
    law = PdGravity()
    got = frenet.run(sc, law=law, needs=["gravity"])
    assert got.termination.completed, got.termination
    assert got.summary["scenario"]["dynamic"]["type"] == "python"
    steps = int(round(DURATION / 0.001))
    assert len(law.calls) in (steps, steps + 1)
    assert law.calls[0] == (0.0, 0.0)
    assert all(abs(dt - 0.001) < 1e-12 for _, dt in law.calls[1:])
    for col in ["e_d_norm"] + [f"q{i}" for i in range(1, 8)] + [f"u{i}" for i in range(1, 8)]:
        a, b = ref.timeseries[col], got.timeseries[col]
        np.testing.assert_allclose(b, a, rtol=0, atol=1e-9 * max(1.0, np.abs(a).max()), err_msg=col)


def test_without_d_the_step_is_explicit_and_the_stiff_loop_diverges():
    # The same law returning u alone: ∂u/∂q̇ is left explicit, and K_d = 20 on the wrist's
    # 2.4e-4 kg m² is far beyond the explicit step's limit at 1 ms (docs/reference.md).
    law = PdGravity()
    got = frenet.run(pd_gravity_scenario(), law=lambda tick: law.tick(tick)[0], needs="gravity")
    assert not got.termination.completed
    assert got.termination.time < 0.1


class Raises:
    def __init__(self, at):
        self.at = at

    def tick(self, tick):
        if tick.t >= self.at:
            raise ZeroDivisionError(f"my law failed at {tick.t}")
        return np.zeros(7)


@pytest.mark.parametrize(
    "law, needs, error, message",
    [
        (Raises(0.01), (), ZeroDivisionError, "my law failed at 0.01"),
        (lambda tick: np.zeros(6), (), ValueError, "law: expected u of length 7 (one per joint) at t = 0 s, found 6"),
        (lambda tick: [0, 0, 0, float("nan"), 0, 0, 0], (), ValueError, "law: u[3] at t = 0 s: expected a finite number"),
        (lambda tick: "torque", (), TypeError, "law: expected u as a sequence of 7 numbers"),
        (lambda tick: (np.zeros(7), np.zeros(3)), (), ValueError, "law: expected d of length 7"),
        (lambda tick: np.zeros(7), ("inertia",), ValueError, 'needs: expected "mass_matrix", "bias" or "gravity", found "inertia"'),
        (42, (), TypeError, "law must be callable"),
    ],
)
def test_errors_in_a_law_are_raised_after_the_run(law, needs, error, message):
    with pytest.raises(error) as e:
        frenet.run(pd_gravity_scenario(), law=law, needs=needs)
    assert message in str(e.value)


def test_a_law_is_refused_with_an_integrator_that_evaluates_at_trial_states():
    sc = pd_gravity_scenario()
    sc.set("simulation", {"duration": 0.1, "integrator": "radau5"})
    with pytest.raises(ValueError, match="semi-implicit"):
        frenet.run(sc, law=lambda tick: np.zeros(7))


def test_a_sampled_law_sees_the_control_period():
    sc = frenet.Scenario.load(ROOT / "scenarios" / "mujoco" / "paper-sampled.toml")
    sc.set("simulation.duration", 0.05)
    dts, masses = [], []

    def law(tick):
        dts.append(tick.dt)
        masses.append(tick.mass_matrix)
        assert tick.J_v.shape == (3, 7) and tick.bias is not None and tick.gravity is None
        return tick.bias - 5.0 * tick.e_q_dot

    r = frenet.run(sc, law=law, needs=("mass_matrix", "bias"))
    assert r.termination.completed
    assert len(dts) == 51 and all(abs(dt - 0.001) < 1e-12 for dt in dts[1:])
    m = masses[0]
    np.testing.assert_allclose(m, m.T, rtol=0, atol=1e-12)
    # The armature is on the diagonal of the model the law sees (0.2 kg m² per joint).
    model = sc.model()
    np.testing.assert_allclose(m, model.crba(np.array([r.timeseries[f"q{i}"][0] for i in range(1, 8)])), atol=1e-12)
