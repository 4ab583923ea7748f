"""frenet.Path: frames against the helix's closed form (docs/path.md, eq. 19) and against finite
differences of r(s) on a spline (eqs. 1-4); the ways to build one agree; bad input is refused."""

import numpy as np
import pytest
from conftest import ROOT

import frenet


def helix_closed_form(a, b, s):
    c = np.hypot(a, b)
    phi = s / c
    r = np.column_stack([a * np.cos(phi), a * np.sin(phi), b * phi])
    t = np.column_stack([-a * np.sin(phi), a * np.cos(phi), np.full_like(phi, b)]) / c
    n = np.column_stack([-np.cos(phi), -np.sin(phi), np.zeros_like(phi)])
    return r, t, n, np.cross(t, n), a / c**2, b / c**2


def test_helix_frames_equal_the_closed_form():
    p = frenet.Path(type="helix", a=0.5, b=0.05)
    s = np.linspace(0.0, 20.0, 401)
    f = p.frames(s)
    r, t, n, b, kappa, tau = helix_closed_form(0.5, 0.05, s)
    for key, want in (("r", r), ("T", t), ("N", n), ("B", b)):
        assert f[key].shape == (401, 3)
        np.testing.assert_allclose(f[key], want, atol=1e-12, err_msg=key)
    np.testing.assert_allclose(f["kappa"], kappa, rtol=1e-12)
    np.testing.assert_allclose(f["tau"], tau, rtol=1e-12)
    assert p.domain == (0.0, float("inf"))
    # One number in, one frame out.
    one = p.frames(1.5)
    assert one["r"].shape == (3,) and isinstance(one["kappa"], float)
    np.testing.assert_array_equal(one["T"], p.frames(np.array([1.5]))["T"][0])


def test_spline_frames_against_finite_differences():
    p = frenet.Path.load(ROOT / "scenarios" / "paths" / "spline-helix.toml")
    s0, s1 = p.domain
    assert np.isfinite(s1) and s1 > s0
    h = 1e-4
    s = np.linspace(s0 + 0.1, s1 - 0.1, 50)
    f, fp, fm = p.frames(s), p.frames(s + h), p.frames(s - h)
    # T = dr/ds (eq. 1a), T' = κN (eq. 2), B' = -τN (eq. 2), orthonormal, B = T × N.
    np.testing.assert_allclose((fp["r"] - fm["r"]) / (2 * h), f["T"], atol=1e-7)
    np.testing.assert_allclose((fp["T"] - fm["T"]) / (2 * h), f["kappa"][:, None] * f["N"], atol=1e-5)
    np.testing.assert_allclose((fp["B"] - fm["B"]) / (2 * h), -f["tau"][:, None] * f["N"], atol=1e-4)
    for a in ("T", "N", "B"):
        np.testing.assert_allclose(np.linalg.norm(f[a], axis=1), 1.0, atol=1e-12)
    np.testing.assert_allclose(np.einsum("ij,ij->i", f["T"], f["N"]), 0.0, atol=1e-12)
    np.testing.assert_allclose(np.cross(f["T"], f["N"]), f["B"], atol=1e-12)
    # Through points of the paper's helix: its curvature to the spline's accuracy (docs/path.md).
    np.testing.assert_allclose(f["kappa"], 0.5 / (0.5**2 + 0.05**2), rtol=1e-4)


def test_the_ways_to_build_the_paper_helix_agree():
    s = np.linspace(0.0, 7.5, 31)
    ref = frenet.Path.paper().frames(s)
    for p in (
        frenet.Path.load(ROOT / "scenarios" / "paths" / "helix.toml"),
        frenet.Path.load(ROOT / "scenarios" / "paper-helix.toml"),  # a scenario's [path]
        frenet.Path(type="helix", a=0.5, b=0.05, profile={"type": "constant", "s_dot": 0.25}),
        frenet.Scenario.paper().built_path(),
    ):
        for key in ("r", "T", "N", "B", "kappa", "tau"):
            np.testing.assert_array_equal(p.frames(s)[key], ref[key], err_msg=f"{p.source} {key}")
    assert frenet.Path.paper().s_dot(10.0) == 0.25


@pytest.mark.parametrize(
    "build, message",
    [
        (lambda: frenet.Path(type="helix", a=-1.0, b=0.05), "path.a: expected a positive number"),
        (lambda: frenet.Path(type="helix", a=0.5), "missing field `b`"),
        (lambda: frenet.Path(type="spiral"), "path.type"),
        (lambda: frenet.Path(), "expected the [path] table as keyword arguments"),
        (lambda: frenet.Path.load(ROOT / "no-such-file.toml"), "no-such-file.toml"),
        (lambda: frenet.Path.paper().frames(float("nan")), "s: expected a finite arc length"),
        (lambda: frenet.Path.paper().frames([0.0, -1.0]), "s[1]: expected an arc length in the path's domain [0, inf] m"),
        (lambda: frenet.Path.paper().frames(np.zeros((2, 2))), "s: expected a number or a 1-D array"),
        (lambda: frenet.Path.paper().s_dot(float("inf")), "t: expected a finite time"),
    ],
)
def test_bad_input_is_refused_with_the_field(build, message):
    with pytest.raises(ValueError) as e:
        build()
    assert message in str(e.value)
