"""The tour of README.md, line by line, from Python: each command's Python equivalent gives
what the tour says to expect, and the same numbers as the CLI's JSON for the same
arguments."""

import json
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

import segflux

BIN = os.environ.get("SEGFLUX_BIN") or shutil.which("segflux")
needs_cli = pytest.mark.skipif(not BIN, reason="SEGFLUX_BIN not set and segflux not on PATH")
ROOT = Path(__file__).resolve().parents[2]
# The finite volumes conserve the cell sum up to rounding: each of a few thousand steps
# adds and removes fluxes of O(1) at 1.1e-16 relative, far below 1e-12.
MASS_TOL = 1e-12


def cli(*args):
    out = subprocess.run([BIN, *args, "--json"], check=True, capture_output=True, text=True,
                         cwd=ROOT)
    return json.loads(out.stdout)


@pytest.fixture(scope="module")
def cubic():
    return segflux.Flux.family("cubic", gamma=0.9)


def test_the_tour_lists_the_commands_tested_here():
    readme = (ROOT / "README.md").read_text()
    tour = readme[readme.index("## A short tour"):readme.index("## Where to go next")]
    commands = [line.split()[1] for line in tour.splitlines() if line.startswith("segflux ")]
    # A command added to the tour needs its Python line here (and in docs/python.md).
    assert commands == ["analyse", "image", "homogeneous", "graded", "graded", "profile",
                        "field", "riemann", "track", "simulate", "fit", "sweep", "mixture",
                        "plot", "figure", "verify"]


@needs_cli
def test_analyse_and_image(cubic):
    a = cubic.analyse()
    assert a.phi_c == 0.5555555555555557 == cli("analyse", "--flux", "cubic", "--set",
                                                "gamma=0.9")["phi_c"]
    j = cli("image", "--flux", "cubic", "--set", "gamma=0.9", "--phi", "0.3")
    assert cubic.image_point(0.3) == j["image"]


@needs_cli
def test_homogeneous_graded_closed_form_and_pinched(cubic):
    h = cubic.homogeneous(phi0=0.5, sr=0.5)
    j = cli("homogeneous", "--flux", "cubic", "--set", "gamma=0.9", "--phi0", "0.5", "--sr",
            "0.5", "--at", "2,0.3")
    assert h.regime == j["regime"] == "semi-shock"
    assert float(h.phi(2, 0.3)) == j["at"][0]["phi"]
    closed = cubic.graded(psi_a=0.5, sr=0.5, path="closed-form")
    assert closed.regime == "non-convex-semi-shock"
    assert cubic.graded(psi_a=0.03, sr=0.5).regime == "non-convex-pinched"


@needs_cli
def test_profile_in_physical_coordinates():
    ph = segflux.Flux.family("quartic").graded(psi_a=0.5, sr=0.5).to_physical("bagnold")
    p = ph.profile(2.0, n=5)
    j = cli("profile", "--flux", "quartic", "--psi-a", "0.5", "--sr", "0.5", "--xi", "2",
            "--velocity", "bagnold")
    first = j["pieces"][0]
    assert p.phi[0] == first["law"]["constant"]["phi"] == 1.0
    assert p.z[0] == first["z_lo"] == 0.0


@needs_cli
def test_field_on_the_cli_grid(tmp_path):
    # `segflux field ... --nx 400 --nz 200` on a coarser grid (the same rule of points).
    out = tmp_path / "field.csv"
    subprocess.run([BIN, "field", "--flux", "logarithmic", "--phi0", "0.4", "--sr", "1",
                    "--nx", "40", "--nz", "20", "--out", str(out)], check=True,
                   capture_output=True)
    rows = np.loadtxt(out, delimiter=",", skiprows=1, usecols=(0, 1, 2))
    sol = segflux.Flux.family("logarithmic").homogeneous(phi0=0.4, sr=1)
    assert len(rows) == 40 * 20
    assert np.array_equal(sol.phi(rows[:, 0], rows[:, 1]), rows[:, 2])


@needs_cli
def test_riemann_and_track(cubic):
    rp = segflux.Flux.family("two-inflection").riemann(left=0.02, right=0.98, sr=1)
    j = cli("riemann", "--flux", "two-inflection", "--left", "0.02", "--right", "0.98",
            "--sr", "1")
    assert [(w.kind, w.below, w.above) for w in rp.waves] == [
        (w["kind"], w["below"], w["above"]) for w in j["waves"]]
    t = cubic.track(sr=0.5, delta=0.001, xi_end=5, psi_a=0.5)
    j = cli("track", "--flux", "cubic", "--set", "gamma=0.9", "--sr", "0.5", "--psi-a",
            "0.5", "--delta", "0.001", "--xi-end", "5")
    assert (len(t.fronts), t.interactions, t.fronts_at_end) == (
        j["fronts"], j["interactions"], j["fronts_at_end"])


def test_simulate_fit_sweep_mixture_plot_figure_verify(cubic, tmp_path):
    sim = segflux.simulate(segflux.Flux.family("cubic"), sr=0.5, cells=200, xi_end=4,
                           psi_a=0.5, dr=0.05)
    # Mass conservation: psi_A = 0.5 of fines across the depth at the end.
    assert abs(sim.mass - 0.5) <= MASS_TOL
    r = segflux.fit("cubic", ["gamma", "sr"],
                    observables=ROOT / "data" / "section63_observables.csv", psi_a=0.374)
    assert f"{r.parameters['gamma'].value:.6f}" == "0.463122"
    s = segflux.sweep("cubic", {"gamma": (0, 1, 11), "psi_a": (0.05, 0.95, 10)}, sr=0.5)
    assert s.shape == (11, 10)
    mix = segflux.Mixture.load(ROOT / "mixtures/ternary-nonmonotone.ron")
    assert mix.analyse().hyperbolic is False
    q = segflux.Flux.family("quartic").graded(psi_a=0.5, sr=0.5)
    assert q.plot(tmp_path / "q.svg", velocity="bagnold", format="svg") == [tmp_path / "q.svg"]
    paths = segflux.figure(10, tmp_path / "figs", formats="svg,pdf")
    assert [p.name for p in paths] == ["figure_10.svg", "figure_10.pdf"]
    assert segflux.verify("ci").passed
