"""Flux.graded / Flux.homogeneous with path="closed-form": the CLI's `--path closed-form`
(the closed forms of the cubic (3.4), segflux-cubic), against the CLI's JSON."""

import json
import os
import pickle
import shutil
import subprocess

import pytest

import segflux

BIN = os.environ.get("SEGFLUX_BIN") or shutil.which("segflux")
needs_cli = pytest.mark.skipif(not BIN, reason="SEGFLUX_BIN not set and segflux not on PATH")

# The generic engine against the closed forms at one interior point: the ODE-integrated
# quantities agree to segflux-verify's ODE_TOL (1e-10) relative; phi at (2, 0.3), an O(1)
# value read off characteristics through them, gets a factor 10 of margin.
GENERIC_PHI_TOL = 1e-9


def cli(*args):
    out = subprocess.run([BIN, *args, "--json"], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


@needs_cli
@pytest.mark.parametrize("problem,value,gamma", [
    ("graded", 0.5, 0.9), ("graded", 0.03, 0.9), ("graded", 0.4, 0.2),
    ("homogeneous", 0.5, 0.9), ("homogeneous", 0.3, 0.35)])
def test_closed_form_is_the_cli_closed_form(problem, value, gamma):
    flag = "--psi-a" if problem == "graded" else "--phi0"
    j = cli(problem, "--flux", "cubic", "--set", f"gamma={gamma}", flag, str(value),
            "--sr", "0.5", "--path", "closed-form", "--at", "2,0.3")
    flux = segflux.Flux.family("cubic", gamma=gamma)
    sol = getattr(flux, problem)(value, 0.5, path="closed-form")
    assert (sol.path, j["path"]) == ("closed-form", "closed-form")
    assert sol.regime == j["regime"]
    assert sol.points == {k: (p["xi"], p["psi"]) for k, p in j["points"].items()}
    assert float(sol.phi(2.0, 0.3)) == j["at"][0]["phi"]
    # The generic engine agrees to rounding (`segflux verify` checks it over a grid).
    generic = getattr(flux, problem)(value, 0.5)
    assert generic.path == "generic" and generic.regime == sol.regime
    assert abs(float(generic.phi(2.0, 0.3)) - j["at"][0]["phi"]) <= GENERIC_PHI_TOL


def test_closed_form_pickles_with_its_path():
    sol = segflux.Flux.family("cubic", gamma=0.9).graded(0.5, 0.5, path="closed-form")
    back = pickle.loads(pickle.dumps(sol))
    assert back.path == "closed-form" and back.points == sol.points


def test_closed_form_of_another_flux_and_an_unknown_path_are_errors():
    with pytest.raises(segflux.FluxError, match=r"closed forms exist for the cubic family"):
        segflux.Flux.family("quartic").graded(0.5, 0.5, path="closed-form")
    with pytest.raises(segflux.ParameterError, match=r"path `exact`: the paths are generic"):
        segflux.Flux.family("cubic").homogeneous(0.5, 0.5, path="exact")
