"""Tests of the Python package: values against the Rust CLI and closed forms, exceptions for
bad input, numpy shapes, dtypes, strides and NaN."""

import json
import os
import shutil
import subprocess

import numpy as np
import pytest

import segflux

# The segflux binary of the same checkout, for values against the Rust CLI.
BIN = os.environ.get("SEGFLUX_BIN") or shutil.which("segflux")
needs_cli = pytest.mark.skipif(not BIN, reason="SEGFLUX_BIN not set and segflux not on PATH")


def cli(*args):
    out = subprocess.run([BIN, *args, "--json"], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


@pytest.fixture(scope="module")
def cubic():
    return segflux.Flux.family("cubic", gamma=0.9)


def test_analysis_is_a_dataclass_with_the_design_names(cubic):
    a = cubic.analyse()
    for name in ["scale", "phi_max", "convex", "inflections", "phi_c", "phi_d"]:
        assert hasattr(a, name)
    assert a.convex is False and len(a.inflections) == 1
    # (3.5): phi_inf = (1 + g) / (3 g) for the cubic.
    assert a.phi_inf == pytest.approx((1 + 0.9) / (3 * 0.9), rel=1e-13)
    assert a.f_max == pytest.approx(0.25, rel=1e-14)
    with pytest.raises(Exception):
        a.scale = 1.0  # frozen


def test_homogeneous_against_the_closed_form(cubic):
    # Three shocks (gamma = 0.35, convex): (5.14) xi_F = 1 / (S_r A_g (1 - g phi0)).
    convex = segflux.Flux.family("cubic", gamma=0.35)
    s = convex.homogeneous(phi0=0.5, sr=0.5)
    a = convex.analyse()
    assert s.regime == "three-shock"
    assert s.points["F"][0] == pytest.approx(1 / (0.5 * a.scale * (1 - 0.35 * 0.5)), rel=1e-12)
    assert s.quantities["xi_f"] == pytest.approx(s.points["F"][0])


def test_mass_is_conserved(cubic):
    s = cubic.graded(psi_a=0.3, sr=0.5)
    for xi in np.linspace(0, s.xi_extent(), 7):
        assert s.mass(xi) == pytest.approx(0.7, abs=1e-9)


@needs_cli
def test_values_match_the_cli(cubic):
    for cmd, key, val, flag in [("graded", "psi_a", 0.2, "--psi-a"), ("homogeneous", "phi0", 0.5, "--phi0")]:
        s = getattr(cubic, cmd)(val, 0.5)
        v = cli(cmd, "--flux", "cubic", "--set", "gamma=0.9", flag, str(val), "--sr", "0.5",
                "--at", "1,0.3", "--at", "3,0.6")
        assert s.regime == v["regime"]
        assert set(s.points) == set(v["points"])
        for n, (xi, psi) in s.points.items():
            assert xi == v["points"][n]["xi"] and psi == v["points"][n]["psi"]
        got = s.phi([1.0, 3.0], [0.3, 0.6])
        assert list(got) == [a["phi"] for a in v["at"]]
    a = cli("analyse", "--flux", "cubic", "--set", "gamma=0.9")
    mine = cubic.analyse()
    for k in ["scale", "phi_max", "phi_c", "phi_d"]:
        assert getattr(mine, k) == a[k]


def test_phi_broadcasts_and_keeps_shapes(cubic):
    s = cubic.graded(psi_a=0.5, sr=0.5)
    xi = np.linspace(0, s.xi_extent(), 30)[:, None]
    psi = np.linspace(0, 1, 20)[None, :]
    out = s.phi(xi, psi)
    assert out.shape == (30, 20) and out.dtype == np.float64
    assert np.all((out >= 0) & (out <= 1))
    # Scalars give a Python float; integer input is converted.
    assert type(s.phi(0, 1)) is float
    assert s.phi(0, 1) == 1.0 and s.phi(0, 0) == 0.0


def test_non_contiguous_and_large_arrays(cubic):
    s = cubic.graded(psi_a=0.5, sr=0.5)
    grid = np.random.default_rng(1).uniform(0, 1, size=(200, 200))
    xi = 5 * grid[::2, ::3].T  # strided, transposed
    psi = grid[1::2, ::3].T
    assert not xi.flags["C_CONTIGUOUS"]
    got = s.phi(xi, psi)
    want = np.array([[s.phi(a, b) for a, b in zip(r1, r2)] for r1, r2 in zip(xi, psi)])
    assert np.array_equal(got, want)
    # A large grid takes the parallel path; the values are the serial ones.
    big_xi = np.repeat(np.linspace(0, 8, 100), 100)
    big_psi = np.tile(np.linspace(0, 1, 100), 100)
    par = s.phi(big_xi, big_psi)
    ser = np.concatenate([s.phi(big_xi[i:i + 1000], big_psi[i:i + 1000]) for i in range(0, 10000, 1000)])
    assert np.array_equal(par, ser)


def test_profile_and_waves(cubic):
    s = cubic.graded(psi_a=0.2, sr=0.5)
    assert s.regime == "non-convex-semi-shock"
    psi, phi = s.profile(2.0, 11)
    assert psi.shape == phi.shape == (11,)
    assert np.array_equal(phi, s.phi(np.full(11, 2.0), psi))
    names = [w.name for w in s.waves()]
    assert "DE" in names and "EF" in names
    assert all(w.kind in ("shock", "semi-shock", "fan-edge") for w in s.waves())


def test_from_formula_and_load(tmp_path):
    f = segflux.Flux.from_formula("phi*(1-phi)*(1-g*phi)^2", g=0.6)
    assert f.parameters == {"g": 0.6}
    assert f.analyse().f_max == pytest.approx(0.25)
    ron = tmp_path / "mine.ron"
    ron.write_text('(name: "mine", formula: "phi*(1-phi)*(1-g*phi)", parameters: {"g": (default: 0.5)})')
    m = segflux.Flux.load(str(ron), g=0.9)
    c = segflux.Flux.family("cubic", gamma=0.9)
    assert m.analyse().phi_c == pytest.approx(c.analyse().phi_c, rel=1e-12)
    phi = np.linspace(0, 1, 11)
    assert np.allclose(m.f(phi), c.f(phi), rtol=1e-13, atol=1e-16)


def test_simulate_returns_arrays_and_conserves_mass(cubic):
    r = segflux.simulate(cubic, sr=0.5, cells=100, xi_end=1.0, psi_a=0.5)
    assert r.psi.shape == r.phi.shape == (100,) and r.phi.dtype == np.float64
    assert abs(r.mass_drift) < 1e-12
    assert r.mass == pytest.approx(0.5, abs=1e-12)
    # Against the exact solution: the L1 distance shrinks with the cells.
    s = cubic.graded(psi_a=0.5, sr=0.5)
    errs = []
    for n in (50, 200):
        r = segflux.simulate(cubic, sr=0.5, cells=n, xi_end=1.0, psi_a=0.5)
        errs.append(np.mean(np.abs(r.phi - s.phi(1.0, r.psi))))
    assert errs[1] < 0.5 * errs[0]


def test_errors_are_typed():
    cubic = segflux.Flux.family("cubic", gamma=0.95)
    with pytest.raises(segflux.ParameterError):
        cubic.graded(psi_a=1.5, sr=0.5)
    with pytest.raises(segflux.ParameterError):
        cubic.homogeneous(phi0=0.5, sr=-1)
    with pytest.raises(segflux.ParameterError):
        segflux.Flux.family("cubic", gamma=2.0)
    with pytest.raises(segflux.FamilyError):
        segflux.Flux.family("nope")
    with pytest.raises(segflux.FamilyError):
        segflux.Flux.from_formula("phi*(1-phi")
    with pytest.raises(segflux.FluxError):
        segflux.Flux.from_formula("phi*(1-phi) + 0.1")
    wavy = segflux.Flux.from_formula("phi*(1-phi)*(1+0.9*sin(6*phi))")
    with pytest.raises(segflux.FluxError):
        wavy.homogeneous(phi0=0.5, sr=1)
    s = cubic.graded(psi_a=0.5, sr=0.5)
    # NaN propagates (numpy's convention); out-of-range values still raise.
    got = s.phi([1.0, np.nan], [0.5, 0.5])
    assert np.isnan(got[1]) and got[0] == s.phi(1.0, 0.5)
    with pytest.raises(segflux.ParameterError):
        s.phi(1.0, 1.5)
    with pytest.raises(segflux.ParameterError):
        s.phi(-1.0, 0.5)
    with pytest.raises(segflux.ParameterError):
        s.phi(np.ones(3), np.ones(4))
    with pytest.raises(segflux.SegfluxError):
        segflux.simulate(cubic, sr=0.5, cells=0, xi_end=1.0, psi_a=0.5)
    with pytest.raises(segflux.ParameterError):
        segflux.simulate(cubic, sr=0.5, cells=10, xi_end=1.0)
    for cls in [segflux.FluxError, segflux.NotCoveredError, segflux.ParameterError,
                segflux.FamilyError, segflux.NumericalError, segflux.SimulationError]:
        assert issubclass(cls, segflux.SegfluxError)
