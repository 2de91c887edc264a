"""to_xarray(): fields and profiles as xarray objects (an optional dependency, skipped when
xarray is absent), the same numbers as the CLI's ``segflux field``."""

import os
import shutil
import subprocess
import sys

import numpy as np
import pytest

import segflux

BIN = os.environ.get("SEGFLUX_BIN") or shutil.which("segflux")
needs_cli = pytest.mark.skipif(not BIN, reason="SEGFLUX_BIN not set and segflux not on PATH")


@pytest.fixture(scope="module")
def cubic():
    return segflux.Flux.family("cubic", gamma=0.9)


def field_csv(*args):
    """`segflux field ... --out -` as (xi, psi, phi) columns."""
    out = subprocess.run([BIN, "field", *args, "--out", "-"], check=True, capture_output=True,
                         text=True).stdout.splitlines()
    assert out[0] == "xi,psi,phi"
    return np.array([[float(v) for v in line.split(",")] for line in out[1:]]).T


def test_without_xarray_the_error_says_how_to_get_it(cubic, monkeypatch):
    monkeypatch.setitem(sys.modules, "xarray", None)  # makes `import xarray` fail
    with pytest.raises(ImportError, match="pip install xarray"):
        cubic.graded(psi_a=0.2, sr=0.5).to_xarray()


@needs_cli
def test_solution_field_is_the_cli_field(cubic):
    pytest.importorskip("xarray")
    sol = cubic.graded(psi_a=0.2, sr=0.5)
    da = sol.to_xarray(nx=7, npsi=5)
    assert da.dims == ("xi", "psi") and da.shape == (7, 5) and da.name == "phi"
    xi, psi, phi = field_csv("--flux", "cubic", "--set", "gamma=0.9", "--psi-a", "0.2",
                             "--sr", "0.5", "--nx", "7", "--nz", "5")
    # The grid and the values are the CLI's to the bit (station-major rows).
    assert np.array_equal(np.repeat(da.xi.values, 5), xi)
    assert np.array_equal(np.tile(da.psi.values, 7), psi)
    assert np.array_equal(da.values.ravel(), phi)
    assert da.attrs["regime"] == sol.regime and da.attrs["psi_a"] == 0.2
    assert da.attrs["parameter_gamma"] == 0.9 and da.attrs["flux"] == "cubic(gamma=0.9)"
    assert da.attrs["B_xi"] == sol.points["B"][0]


@needs_cli
def test_track_field_is_the_cli_field(cubic):
    pytest.importorskip("xarray")
    tr = cubic.track(sr=0.5, delta=1 / 64, xi_end=2, psi_a=0.2)
    da = tr.to_xarray(nx=6, npsi=9)
    xi, psi, phi = field_csv("--flux", "cubic", "--set", "gamma=0.9", "--psi-a", "0.2",
                             "--sr", "0.5", "--nx", "6", "--nz", "9", "--engine", "track",
                             "--delta", "0.015625", "--xi-max", "2")
    assert np.array_equal(np.repeat(da.xi.values, 9), xi)
    assert np.array_equal(da.values.ravel(), phi)
    assert da.attrs["delta"] == 1 / 64 and da.attrs["interactions"] == tr.interactions


def test_fields_at_given_coordinates_and_profiles(cubic):
    xr = pytest.importorskip("xarray")
    sol = cubic.homogeneous(phi0=0.5, sr=0.5)
    xi, psi = np.array([0.0, 0.7, 1.9]), np.linspace(0, 1, 4)
    da = sol.to_xarray(xi, psi)
    assert np.array_equal(da.values, sol.phi(xi[:, None], psi[None, :]))
    assert float(da.sel(xi=0.7, psi=psi[2])) == sol.phi(0.7, psi[2])
    with pytest.raises(segflux.ParameterError):
        sol.to_xarray(xi=[[0.0, 1.0]])
    with pytest.raises(segflux.ParameterError):
        sol.to_xarray(nx=1)
    sim = segflux.simulate(cubic, sr=0.5, cells=20, xi_end=1.0, psi_a=0.5)
    for p, da in [(sim.profile, sim.to_xarray()), (sol.profile(1.0, 9), sol.profile(1.0, 9).to_xarray())]:
        assert isinstance(da, xr.DataArray) and da.dims == ("psi",)
        assert np.array_equal(da.values, p.phi) and np.array_equal(da.psi.values, p.psi)
        assert np.array_equal(da.psi_lo.values, p.psi_lo) and np.array_equal(da.psi_hi.values, p.psi_hi)
        assert da.attrs["xi"] == p.xi and da.attrs["kind"] == p.kind
    assert sim.to_xarray().attrs["mass_drift"] == sim.mass_drift
    # A cell profile integrates to the run's mass through xarray too.
    da = sim.to_xarray()
    assert float((da * (da.psi_hi - da.psi_lo)).sum()) == pytest.approx(sim.mass, abs=1e-13)
