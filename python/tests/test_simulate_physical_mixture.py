"""Tests of simulate with every inflow, the physical coordinates (Velocity, to_physical on
solutions and tracks, waves and fronts refined into curves), tracks at stations and the
mixture map: values against the Rust CLI's JSON and CSV, and checks independent of the code
under test (mass conservation at stations, the velocity profile's own integral, the
straight line a wave is in mapped coordinates)."""

import csv
import io
import json
import math
import os
import pathlib
import pickle
import shutil
import subprocess

import numpy as np
import pytest

import segflux

ROOT = pathlib.Path(__file__).resolve().parents[2]
BIN = os.environ.get("SEGFLUX_BIN") or shutil.which("segflux")
needs_cli = pytest.mark.skipif(not BIN, reason="SEGFLUX_BIN not set and segflux not on PATH")

# The CLI and Python run the same library code on the same inputs, and the CLI's JSON writes
# shortest round-trip digits: the values agree to the last bit. The tolerance allows for
# nothing but that (a difference would be a second set-up, the defect these tests exclude).
SAME_CODE = 1e-13
# A finite-volume march conserves the depth integral of phi up to rounding in the sums of a
# few hundred cells over a few hundred steps (the CLI reports drifts of ~1e-15).
FV_MASS_ROUNDING = 1e-12
# The front solution is exact for F_delta: its mass changes only by rounding.
TRACK_MASS_ROUNDING = 1e-13
# z(psi) inverts psi(z) by safeguarded Newton to a few ulps; psi(z(psi)) comes back to within
# a few 1e-16, and the line through two mapped end points is evaluated in doubles.
INVERSE_ROUNDING = 1e-12
# The trapezoid rule on 20 001 points integrates the smooth velocity profiles to ~1e-9
# (error h^2/12 max|u'| with h = 5e-5); Bagnold's u' is bounded by 5/2.
TRAPEZOID = 1e-8


def cli(*args, json_out=True):
    cmd = [BIN, *args] + (["--json"] if json_out else [])
    out = subprocess.run(cmd, check=True, capture_output=True, text=True)
    return json.loads(out.stdout) if json_out else out.stdout


def cli_csv(*args):
    return list(csv.DictReader(io.StringIO(cli(*args, json_out=False))))


@pytest.fixture(scope="module")
def cubic():
    return segflux.Flux.family("cubic", gamma=0.9)


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return str(p)


def mass(profile):
    """The depth integral of a profile of cells: sum of cell averages times widths."""
    return float(np.sum(profile.phi * (profile.psi_hi - profile.psi_lo)))


# ---------------------------------------------------------------- simulate


LAYERS = [(0.3, 1.0), (0.7, 0.2), (1.0, 0.0)]
LAYERS_RON = "Layers([(top: 0.3, phi: 1.0), (top: 0.7, phi: 0.2), (top: 1.0, phi: 0.0)])"
FORMULA = "0.5 + 0.4 * cos(pi * psi)"


def inflow_cases(tmp_path):
    """(name, Python keywords, CLI arguments, the inflow's mass in closed form)."""
    ron_layers = write(tmp_path, "layers.ron", LAYERS_RON)
    ron_formula = write(tmp_path, "formula.ron", f'Formula("{FORMULA}")')
    psi_csv = write(tmp_path, "psi.csv", "psi,phi\n0,0.9\n0.25,0.7\n0.6,0.3\n1,0.1\n")
    z_csv = write(tmp_path, "z.csv", "z,phi\n0,0.8\n0.5,0.5\n1,0.05\n")
    # Constant interpolation: each value holds to the next sample.
    psi_mass_constant = 0.9 * 0.25 + 0.7 * 0.35 + 0.3 * 0.4
    return [
        ("layers", {"layers": LAYERS}, ["--inflow", ron_layers], 0.3 + 0.4 * 0.2),
        ("formula", {"formula": FORMULA}, ["--inflow", ron_formula], 0.5),
        ("psi-table-constant",
         {"table": {"psi": [0, 0.25, 0.6, 1], "phi": [0.9, 0.7, 0.3, 0.1]},
          "interpolation": "constant"},
         ["--inflow", psi_csv, "--interpolation", "constant"], psi_mass_constant),
        ("psi-file-linear", {"inflow": psi_csv}, ["--inflow", psi_csv],
         0.5 * (0.9 + 0.7) * 0.25 + 0.5 * (0.7 + 0.3) * 0.35 + 0.5 * (0.3 + 0.1) * 0.4),
        ("z-table", {"table": {"z": [0, 0.5, 1], "phi": [0.8, 0.5, 0.05]},
                     "velocity": "exponential:3.3"},
         ["--inflow", z_csv, "--velocity", "exponential:3.3"], None),
        ("z-file-physical-grid",
         {"inflow": z_csv, "velocity": "bagnold", "grid": "physical"},
         ["--inflow", z_csv, "--velocity", "bagnold", "--grid", "physical"], None),
    ]


@needs_cli
@pytest.mark.parametrize("case", range(6))
def test_simulate_every_inflow_matches_the_cli(cubic, tmp_path, case):
    name, kw, args, exact_mass = inflow_cases(tmp_path)[case]
    common = dict(sr=0.5, cells=60, xi_end=0.8)
    r = segflux.simulate(cubic, **common, **kw)
    v = cli("simulate", "--flux", "cubic", "--set", "gamma=0.9", "--sr", "0.5", "--cells",
            "60", "--xi-end", "0.8", *args)
    assert r.steps == v["steps"], name
    for key in ("mass", "mass_inflow", "mass_drift", "step", "march_phi_min",
                "march_phi_max", "max_step_mass_change"):
        assert abs(getattr(r, key) - v[key]) <= SAME_CODE, (name, key)
    assert r.l1_error is None and v["l1_error"] is None
    np.testing.assert_allclose(r.psi, v["profile"]["psi"], rtol=0, atol=SAME_CODE)
    np.testing.assert_allclose(r.phi, v["profile"]["phi"], rtol=0, atol=SAME_CODE)
    # Independent: the march conserves the inflow's mass (closed form where it has one).
    assert abs(mass(r.profile) - r.mass_inflow) <= FV_MASS_ROUNDING
    if exact_mass is not None:
        assert abs(r.mass_inflow - exact_mass) <= FV_MASS_ROUNDING, name


@needs_cli
@pytest.mark.parametrize("kw,args", [
    ({"phi0": 0.4, "order": 1}, ["--phi0", "0.4", "--order", "1"]),
    ({"psi_a": 0.5, "limiter": "minmod", "cfl": 0.5}, ["--psi-a", "0.5", "--limiter", "minmod", "--cfl", "0.5"]),
    ({"psi_a": 0.3, "limiter": "mc"}, ["--psi-a", "0.3", "--limiter", "mc"]),
])
def test_simulate_exact_comparison_matches_the_cli(cubic, kw, args):
    r = segflux.simulate(cubic, sr=0.5, cells=80, xi_end=1.0, **kw)
    v = cli("simulate", "--flux", "cubic", "--set", "gamma=0.9", "--sr", "0.5", "--cells",
            "80", "--xi-end", "1.0", *args)
    assert abs(r.l1_error - v["l1_error"]) <= SAME_CODE
    assert r.limiter == v["limiter"] and r.exact_unavailable is None
    np.testing.assert_allclose(r.phi, v["profile"]["phi"], rtol=0, atol=SAME_CODE)


@needs_cli
@pytest.mark.parametrize("dr,text", [(0.05, "0.05"), ("0.02 + 0.1*phi*(1-phi)", "0.02 + 0.1*phi*(1-phi)")])
def test_simulate_with_diffusion_matches_the_cli(cubic, dr, text):
    r = segflux.simulate(cubic, sr=0.5, cells=50, xi_end=0.5, phi0=0.5, dr=dr)
    v = cli("simulate", "--flux", "cubic", "--set", "gamma=0.9", "--sr", "0.5", "--cells",
            "50", "--xi-end", "0.5", "--phi0", "0.5", "--dr", text)
    assert r.l1_error is None and v["l1_error"] is None
    assert abs(r.balance_l1_error - v["balance_l1_error"]) <= SAME_CODE
    np.testing.assert_allclose(r.phi, v["profile"]["phi"], rtol=0, atol=SAME_CODE)
    assert abs(mass(r.profile) - 0.5) <= FV_MASS_ROUNDING


@needs_cli
@pytest.mark.parametrize("velocity,grid", [(None, None), ("bagnold", None), ("linear:0.4", "physical")])
def test_simulate_stations_match_the_cli_csv(cubic, tmp_path, velocity, grid):
    stations = [0.2, 0.5]
    kw = {"velocity": velocity} if velocity else {}
    args = ["--velocity", velocity] if velocity else []
    if grid:
        kw["grid"], args = grid, args + ["--grid", grid]
    r = segflux.simulate(cubic, sr=0.5, cells=40, xi_end=0.8, layers=LAYERS,
                         stations=stations, **kw)
    out = tmp_path / "field.csv"
    cli("simulate", "--flux", "cubic", "--set", "gamma=0.9", "--sr", "0.5", "--cells", "40",
        "--xi-end", "0.8", "--inflow", write(tmp_path, "l.ron", LAYERS_RON), "--stations",
        "0.2,0.5", "--csv", str(out), *args)
    rows = list(csv.DictReader(out.open()))
    x = "x" if velocity else "xi"
    assert [p.xi for p in r.stations] == [0.2, 0.5, 0.8]
    for p in r.stations:
        mine = [row for row in rows if float(row[x]) == p.xi]
        assert len(mine) == 40
        np.testing.assert_allclose(p.phi, [float(m["phi"]) for m in mine], rtol=0, atol=SAME_CODE)
        np.testing.assert_allclose(p.psi, [float(m["psi"]) for m in mine], rtol=0, atol=SAME_CODE)
        if velocity:
            np.testing.assert_allclose(p.z, [float(m["z"]) for m in mine], rtol=0, atol=SAME_CODE)
        else:
            assert p.z is None
        # Independent: mass conservation at every station (0.3 + 0.4 * 0.2 of fines).
        assert abs(mass(p) - 0.38) <= FV_MASS_ROUNDING


def test_simulate_cells_sit_where_the_velocity_profile_puts_them(cubic):
    v = segflux.Velocity("bagnold")
    r = segflux.simulate(cubic, sr=0.5, cells=30, xi_end=0.2, psi_a=0.5, velocity=v)
    # Mapped grid: edges uniform in psi, their heights z(psi).
    np.testing.assert_allclose(r.z_edges, v.z(r.psi_edges), rtol=0, atol=INVERSE_ROUNDING)
    r = segflux.simulate(cubic, sr=0.5, cells=30, xi_end=0.2, psi_a=0.5, velocity=v,
                         grid="physical")
    np.testing.assert_allclose(r.z_edges, np.linspace(0, 1, 31), rtol=0, atol=1e-15)
    np.testing.assert_allclose(r.psi_edges, np.clip(v.psi(r.z_edges), 0, 1), rtol=0,
                               atol=INVERSE_ROUNDING)


def test_simulate_refuses_settings_that_do_nothing(cubic, tmp_path):
    base = dict(sr=0.5, cells=20, xi_end=0.5)
    cases = [
        (dict(psi_a=0.5, order=1, limiter="minmod"), "`limiter` has no effect"),
        (dict(psi_a=0.5, grid="physical"), "`grid` has no effect"),
        (dict(psi_a=0.5, stations=[0.7]), "cannot read stations `0.7`: the station lies beyond xi_end 0.5"),
        (dict(psi_a=0.5, interpolation="constant"), "`interpolation` has no effect"),
        (dict(psi_a=0.5, phi0=0.5), "give exactly one inflow"),
        (dict(psi_a=0.5, limiter="superbee"), 'limiter = "superbee"'),
        (dict(table={"z": [0, 1], "phi": [0.5, 0.5]}), "needs a velocity profile"),
        (dict(layers=[(0.5, 0.2), (0.9, 0.1)]), "layers"),
        (dict(psi_a=0.5, cells=10**15), "cells"),
    ]
    for extra, words in cases:
        with pytest.raises(segflux.ParameterError) as e:
            segflux.simulate(cubic, **{**base, **extra})
        assert words in str(e.value), (extra, str(e.value))


def test_simulation_pickles_bit_for_bit(cubic):
    r = segflux.simulate(cubic, sr=0.5, cells=30, xi_end=0.4, layers=LAYERS,
                         velocity="bagnold", stations=[0.1])
    b = pickle.loads(pickle.dumps(r))
    for k in ("psi", "phi", "psi_edges", "z", "z_edges"):
        assert np.array_equal(getattr(r, k), getattr(b, k)), k
    assert [p == q for p, q in zip(r.stations, b.stations)] == [True, True]
    assert (r.steps, r.mass, r.l1_error, r.limiter) == (b.steps, b.mass, b.l1_error, b.limiter)


# ---------------------------------------------------------------- velocity


@pytest.mark.parametrize("spec", ["bagnold", "plug", "exponential:3.3", "exponential:-2",
                                  "linear:0.4"])
def test_velocity_psi_is_the_integral_of_u(spec):
    v = segflux.Velocity(spec)
    z = np.linspace(0, 1, 20001)
    u = v.u(z)
    integral = np.concatenate([[0.0], np.cumsum(0.5 * (u[1:] + u[:-1]) * np.diff(z))])
    np.testing.assert_allclose(v.psi(z), integral, rtol=0, atol=TRAPEZOID)
    assert abs(integral[-1] - 1.0) <= TRAPEZOID  # u is normalised: psi(1) = 1
    np.testing.assert_allclose(v.psi(v.z(z)), z, rtol=0, atol=INVERSE_ROUNDING)


def test_velocity_closed_forms_and_conventions():
    b = segflux.Velocity("bagnold")
    z = 0.37
    # (6.35): psi = 5/3 z - 2/3 (1 - (1 - z)^(5/2)).
    assert abs(b.psi(z) - (5 / 3 * z - 2 / 3 * (1 - (1 - z) ** 2.5))) < 1e-15
    assert isinstance(b.u(0.5), float) and isinstance(b.z(0.5), float)
    assert math.isnan(b.psi(float("nan"))) and np.isnan(b.z([0.2, np.nan])[1])
    with pytest.raises(segflux.ParameterError):
        b.psi(1.5)
    with pytest.raises(segflux.ParameterError, match="exponential:0"):
        segflux.Velocity("exponential:0")
    with pytest.raises(segflux.ParameterError):
        segflux.Velocity("unknown-profile")
    user = segflux.Velocity.from_formula("1 + z", name="ramp")
    assert abs(user.psi(0.5) - (0.5 + 0.125) / 1.5) < 1e-14
    for v in (b, segflux.Velocity("exponential:3.3"), segflux.Velocity("linear:0.1"), user):
        w = pickle.loads(pickle.dumps(v))
        assert w.name == v.name
        zs = np.linspace(0, 1, 101)
        assert np.array_equal(w.psi(zs), v.psi(zs)) and np.array_equal(w.z(zs), v.z(zs))


# ---------------------------------------------------------------- to_physical


@needs_cli
@pytest.mark.parametrize("flux,problem,velocity", [
    ("quartic", ("--psi-a", "0.5"), "bagnold"),
    ("cubic", ("--psi-a", "0.3"), "exponential:3.3"),
    ("cubic", ("--phi0", "0.4"), "linear:0.5"),
])
def test_physical_profile_matches_the_cli(flux, problem, velocity):
    f = segflux.Flux.family(flux)
    sol = f.graded(psi_a=float(problem[1]), sr=0.5) if problem[0] == "--psi-a" else \
        f.homogeneous(phi0=float(problem[1]), sr=0.5)
    ph = sol.to_physical(velocity)
    p = ph.profile(2.0, n=21)
    v = cli("profile", "--flux", flux, *problem, "--sr", "0.5", "--xi", "2", "--velocity",
            velocity, "--points", "21")
    np.testing.assert_allclose(p.z, [s["z"] for s in v["samples"]], rtol=0, atol=SAME_CODE)
    np.testing.assert_allclose(p.psi, [s["psi"] for s in v["samples"]], rtol=0, atol=SAME_CODE)
    np.testing.assert_allclose(p.phi, [s["phi"] for s in v["samples"]], rtol=0, atol=SAME_CODE)


@needs_cli
@pytest.mark.parametrize("velocity", ["bagnold", "exponential:3.3"])
def test_physical_field_matches_the_cli(cubic, velocity):
    sol = cubic.graded(psi_a=0.5, sr=0.5)
    rows = cli_csv("field", "--flux", "cubic", "--set", "gamma=0.9", "--psi-a", "0.5", "--sr",
                   "0.5", "--nx", "6", "--nz", "9", "--velocity", velocity, "--out", "-")
    x = np.array([float(r["x"]) for r in rows])
    z = np.array([float(r["z"]) for r in rows])
    phi = np.array([float(r["phi"]) for r in rows])
    np.testing.assert_allclose(sol.to_physical(velocity).phi(x, z), phi, rtol=0, atol=SAME_CODE)
    # The field in (x, z) is the field in (xi, psi) at psi = psi(z), (4.2).
    psi = np.array([float(r["psi"]) for r in rows])
    np.testing.assert_allclose(sol.phi(x, psi), phi, rtol=0, atol=SAME_CODE)


@needs_cli
def test_physical_track_matches_the_cli_field(cubic):
    t = cubic.track(sr=0.5, delta=1 / 128, xi_end=3.0, psi_a=0.5)
    rows = cli_csv("field", "--flux", "cubic", "--set", "gamma=0.9", "--psi-a", "0.5", "--sr",
                   "0.5", "--engine", "track", "--delta", str(1 / 128), "--xi-max", "3",
                   "--nx", "7", "--nz", "11", "--velocity", "bagnold", "--out", "-")
    x = np.array([float(r["x"]) for r in rows])
    z = np.array([float(r["z"]) for r in rows])
    phi = np.array([float(r["phi"]) for r in rows])
    np.testing.assert_array_equal(t.to_physical("bagnold").phi(x, z), phi)


def test_points_map_through_the_profile(cubic):
    sol = cubic.graded(psi_a=0.5, sr=0.5)
    v = segflux.Velocity("bagnold")
    ph = sol.to_physical(v)
    for name, (x, z) in ph.points.items():
        xi, psi = sol.points[name]
        assert x == xi and abs(v.psi(z) - psi) <= INVERSE_ROUNDING, name
    assert abs(ph.points["A"][1] - 0.676) < 5e-4  # figure 13: z_A for psi_A = 0.5


@pytest.mark.parametrize("velocity", ["bagnold", "exponential:3.3", "linear:0.2"])
def test_straight_waves_become_the_curves_they_are(cubic, velocity):
    v = segflux.Velocity(velocity)
    sol = cubic.graded(psi_a=0.5, sr=0.5)
    straight = 0
    for w, m in zip(sol.waves(), sol.to_physical(v).waves(samples=33)):
        assert (w.name, w.kind) == (m.name, m.kind)
        finite = np.isfinite(m.x)
        psi = v.psi(m.z[finite])
        if len(w.xi) == 2 and np.all(np.isfinite(w.xi)):
            straight += 1
            assert len(m.x) == 33
            # Independent: every refined point lies on the straight wave of (xi, psi).
            t = (m.x - w.xi[0]) / (w.xi[1] - w.xi[0])
            np.testing.assert_allclose(psi, w.psi[0] + t * (w.psi[1] - w.psi[0]), rtol=0,
                                       atol=INVERSE_ROUNDING)
            # And the curve is not the chord of its mapped end points (what mapping the two
            # corners alone would draw), unless the wave is level in psi.
            mid = len(m.x) // 2
            chord = 0.5 * (m.z[0] + m.z[-1])
            if abs(w.psi[1] - w.psi[0]) > 0.05:
                assert abs(m.z[mid] - chord) > 1e-3, w.name
        else:
            # A sampled (curved) wave is mapped point by point.
            np.testing.assert_allclose(psi, np.clip(w.psi, 0, 1)[finite], rtol=0,
                                       atol=INVERSE_ROUNDING)
    assert straight >= 2


def test_track_fronts_become_curves(cubic):
    v = segflux.Velocity("bagnold")
    t = cubic.track(sr=0.5, delta=1 / 64, xi_end=3.0, psi_a=0.5)
    f = t.fronts
    curves = t.to_physical(v).fronts(samples=17)
    assert len(curves) == len(f)
    for k in range(0, len(f), 7):
        x, z = curves[k]
        assert len(x) == 17 and x[0] == f.xi0[k] and x[-1] == f.xi1[k]
        line = f.psi0[k] + (x - f.xi0[k]) * (f.psi1[k] - f.psi0[k]) / max(f.xi1[k] - f.xi0[k], 1e-300)
        if f.xi1[k] > f.xi0[k]:
            np.testing.assert_allclose(v.psi(z), np.clip(line, 0, 1), rtol=0, atol=INVERSE_ROUNDING)


def test_physical_objects_follow_the_conventions(cubic):
    sol = cubic.graded(psi_a=0.5, sr=0.5)
    ph = sol.to_physical("bagnold")
    assert isinstance(ph.phi(1.0, 0.5), float)
    out = ph.phi([1.0, np.nan], [0.5, 0.5])
    assert np.isnan(out[1]) and not np.isnan(out[0])
    with pytest.raises(segflux.ParameterError):
        ph.phi(1.0, 1.5)
    with pytest.raises(segflux.ParameterError, match="samples"):
        ph.waves(samples=1)
    b = pickle.loads(pickle.dumps(ph))
    zs = np.linspace(0, 1, 51)
    assert np.array_equal(b.phi(2.0, zs), ph.phi(2.0, zs)) and b.points == ph.points
    t = cubic.track(sr=0.5, delta=1 / 64, xi_end=2.0, psi_a=0.5).to_physical("bagnold")
    c = pickle.loads(pickle.dumps(t))
    assert np.array_equal(c.phi(1.0, zs), t.phi(1.0, zs))
    assert all(np.array_equal(a[1], b[1]) for a, b in zip(c.fronts(5), t.fronts(5)))
    assert c.profile(1.0) == t.profile(1.0)


# ---------------------------------------------------------------- track at stations, tables


@needs_cli
def test_track_at_stations_matches_the_cli(cubic, tmp_path):
    t = cubic.track(sr=0.5, delta=1 / 128, xi_end=3.0, layers=LAYERS)
    stations = [0.0, 0.7, 1.9, 3.0]
    psi = np.linspace(0, 1, 9)
    args = []
    for x in stations:
        for p in psi:
            args += ["--at", f"{x},{p}"]
    v = cli("track", "--flux", "cubic", "--set", "gamma=0.9", "--sr", "0.5", "--delta",
            str(1 / 128), "--xi-end", "3", "--inflow", write(tmp_path, "l.ron", LAYERS_RON), *args)
    got = t.phi(np.repeat(stations, len(psi)), np.tile(psi, len(stations)))
    np.testing.assert_array_equal(got, [a["phi"] for a in v["at"]])
    assert t.mass_drift == v["mass_drift"]
    # Independent: the profiles at the stations all hold the inflow's mass.
    for p in t.profiles(stations):
        assert abs(mass(p) - t.mass_inflow) <= TRACK_MASS_ROUNDING


@needs_cli
@pytest.mark.parametrize("how", ["linear", "constant"])
def test_track_tabulated_heights_match_the_cli(cubic, tmp_path, how):
    z_csv = write(tmp_path, "z.csv", "z,phi\n0,0.8\n0.5,0.5\n1,0.05\n")
    t = cubic.track(sr=0.5, delta=1 / 64, xi_end=2.0, velocity="exponential:3.3",
                    table={"z": [0, 0.5, 1], "phi": [0.8, 0.5, 0.05]}, interpolation=how)
    u = cubic.track(sr=0.5, delta=1 / 64, xi_end=2.0, velocity="exponential:3.3",
                    inflow=z_csv, interpolation=how)
    v = cli("track", "--flux", "cubic", "--set", "gamma=0.9", "--sr", "0.5", "--delta",
            str(1 / 64), "--xi-end", "2", "--inflow", z_csv, "--velocity", "exponential:3.3",
            "--interpolation", how)
    for tr in (t, u):
        assert (len(tr.fronts), tr.interactions) == (v["fronts"], v["interactions"])
        assert abs(tr.mass_inflow - v["mass_inflow"]) <= SAME_CODE
    with pytest.raises(segflux.ParameterError, match="velocity"):
        cubic.track(sr=0.5, delta=1 / 64, xi_end=1.0, psi_a=0.5, velocity="bagnold")
    back = pickle.loads(pickle.dumps(t))
    assert np.array_equal(back.fronts.psi1, t.fronts.psi1)


# ---------------------------------------------------------------- mixtures


MIXTURES = ["ternary-nonmonotone", "ternary-linear", "ternary-asymmetric"]


@needs_cli
@pytest.mark.parametrize("name", MIXTURES)
def test_mixture_analyse_matches_the_cli(name):
    path = str(ROOT / "mixtures" / f"{name}.ron")
    m = segflux.Mixture.load(path)
    h = m.analyse(divisions=40)
    v = cli("mixture", "analyse", "--mixture", path, "--divisions", "40")
    assert m.name == v["mixture"]["name"] and m.species == v["mixture"]["species"]
    assert h.hyperbolic == v["hyperbolic"] and h.counts == v["counts"]
    assert h.divisions == v["divisions"] == 40
    assert abs(h.elliptic_fraction - v["elliptic_fraction"]) <= SAME_CODE
    assert h.speed_range == tuple(v["speed_range"])
    assert (h.most_elliptic is None) == (v["most_elliptic"] is None)
    if h.most_elliptic is not None:
        assert list(h.most_elliptic) == v["most_elliptic"]
        assert h.most_elliptic_imaginary == v["most_elliptic_imaginary"]
    assert [(list(u.composition), u.speed, u.diagonalisable, u.found_on) for u in h.umbilic] == \
        [(u["composition"], u["speed"], u["diagonalisable"], u["found_on"]) for u in v["umbilic"]]
    assert [[list(a), list(b)] for a, b in h.coincident_segments] == v["coincident_segments"]
    # Independent: the lattice of three species and divisions M has (M+1)(M+2)/2 points,
    # each a composition summing to 1, classed as the counts say.
    assert len(h.classes) == h.compositions.shape[0] == 41 * 42 // 2
    np.testing.assert_allclose(h.compositions.sum(axis=1), 1.0, rtol=0, atol=1e-15)
    assert h.classes.count("elliptic") == h.counts["elliptic"]
    assert np.all((np.abs(h.speeds.imag) > 0) <= np.array([c == "elliptic" for c in h.classes])[:, None])


def test_mixture_conventions():
    path = str(ROOT / "mixtures" / "ternary-nonmonotone.ron")
    m = segflux.Mixture.load(path)
    assert abs(float(m.flux([0.2, 0.3, 0.5]).sum())) < 1e-15  # the fluxes balance
    b = pickle.loads(pickle.dumps(m))
    assert (b.name, b.species, b.parameters) == (m.name, m.species, m.parameters)
    assert np.array_equal(b.flux([0.1, 0.6, 0.3]), m.flux([0.1, 0.6, 0.3]))
    with pytest.raises(segflux.ParameterError, match="divisions"):
        m.analyse(divisions=0)
    with pytest.raises(segflux.ParameterError, match="species"):
        m.flux([0.5, 0.5])
    with pytest.raises(segflux.FamilyError):
        segflux.Mixture.load(str(ROOT / "mixtures" / "no-such-mixture.ron"))


# ---------------------------------------------------------------- verify


@needs_cli
def test_verify_matches_the_cli():
    r = segflux.verify("ci")
    v = cli("verify", "--grid", "ci")
    assert r.passed and v["passed"]
    assert len(r.checks) == len(v["checks"])
    for c, w in zip(r.checks, v["checks"]):
        for key in ("quantity", "equation", "cases", "worst_abs", "worst_rel", "worst_at",
                    "tolerance", "failures", "first_failure", "max_allowance"):
            assert getattr(c, key) == w[key], (c.quantity, key)
        # The verdict follows from the counts.
        assert c.passed == (c.failures == 0 and c.cases > 0)
    with pytest.raises(segflux.ParameterError, match="'full' or 'ci'"):
        segflux.verify("fast")


# -- Mixture.simulate: the march of `segflux mixture simulate` --------------------------------

MIXTURES = ROOT / "mixtures"


@needs_cli
@pytest.mark.parametrize("args,kw", [
    # Uniform inflow, the exact ternary comparison.
    ([], dict(uniform=[0.3, 0.3, 0.4])),
    # Layers from a file, first order, stations.
    (["--order", "1", "--stations", "0.05"], dict(order=1, stations=[0.05])),
    # Diffusion, a velocity profile with cells uniform in z, another limiter.
    (["--dr", "0.02", "--velocity", "bagnold", "--grid", "physical", "--limiter", "mc"],
     dict(dr=0.02, velocity="bagnold", grid="physical", limiter="mc")),
])
def test_mixture_simulate_matches_the_cli(args, kw, tmp_path):
    """The same set-up (segflux-mix's Setup) from both front ends: the same numbers."""
    m = segflux.Mixture.load(str(MIXTURES / "ternary-linear.ron"))
    inflow = "uniform-ternary.ron" if "uniform" in kw else "layers-ternary.ron"
    if "uniform" not in kw:
        kw = dict(kw, inflow=str(MIXTURES / inflow))
    csv_args = ["--csv", str(tmp_path / "p.csv")] if "--stations" in args else []
    v = cli("mixture", "simulate", "--mixture", str(MIXTURES / "ternary-linear.ron"),
            "--inflow", str(MIXTURES / inflow), "--sr", "1", "--cells", "40",
            "--xi-end", "0.2", *args, *csv_args)
    r = m.simulate(sr=1.0, cells=40, xi_end=0.2, **kw)
    assert r.species == v["species"]
    assert r.steps == v["steps"] and r.retries == v["retries"]
    np.testing.assert_allclose(r.phi, np.array(v["profile"]["phi"]), rtol=0, atol=SAME_CODE)
    np.testing.assert_allclose(r.psi, v["profile"]["psi"], rtol=0, atol=SAME_CODE)
    np.testing.assert_allclose(r.mass, v["mass"], rtol=0, atol=SAME_CODE)
    assert r.limiter == v["limiter"]
    assert r.observables["order"] == v["observables"]["order"]
    assert [list(layer) for layer in r.observables["layers"]] == [
        [x["species"], x["bottom"], x["top"]] for x in v["observables"]["layers"]]
    if v["exact"] is None:
        assert r.exact is None
    else:
        assert abs(r.exact["l1"] - v["exact"]["l1"]) <= SAME_CODE
    if "velocity" in kw:
        np.testing.assert_allclose(r.z, v["profile"]["z"], rtol=0, atol=SAME_CODE)
    if "stations" in kw:
        rows = list(csv.DictReader(open(tmp_path / "p.csv")))
        first = [row for row in rows if float(row["xi"]) == 0.05]
        kept = r.stations[0][1]
        assert r.stations[0][0] == 0.05 and len(first) == 40
        for k, name in enumerate(r.species):
            np.testing.assert_allclose([float(row[f"phi_{name}"]) for row in first], kept[k],
                                       rtol=0, atol=SAME_CODE)


def test_mixture_simulate_conserves_each_species_and_approaches_the_exact_solution():
    """Independent checks: each species' mass is the inflow's (a uniform inflow's mass is
    its composition), the concentrations sum to one in every cell, and the distance to the
    exact ternary solution falls when the cells are doubled."""
    m = segflux.Mixture.load(str(MIXTURES / "ternary-linear.ron"))
    u0 = [0.3, 0.3, 0.4]
    runs = [m.simulate(sr=1.0, cells=n, xi_end=0.3, uniform=u0) for n in (40, 80)]
    for r in runs:
        np.testing.assert_allclose(r.mass, u0, rtol=0, atol=FV_MASS_ROUNDING)
        np.testing.assert_allclose(r.phi.sum(axis=0), 1.0, rtol=0, atol=FV_MASS_ROUNDING)
        assert r.exact["l1"] == pytest.approx(sum(r.exact["l1_species"]), abs=1e-15)
    assert runs[1].exact["l1"] < runs[0].exact["l1"]
    layered = m.simulate(sr=1.0, cells=40, xi_end=0.1,
                         layers=[(0.5, [1.0, 0.0, 0.0]), (1.0, [0.0, 0.5, 0.5])])
    assert layered.exact is None and "uniform inflow" in layered.exact_unavailable
    np.testing.assert_allclose(layered.mass, [0.5, 0.25, 0.25], rtol=0, atol=FV_MASS_ROUNDING)


def test_mixture_simulate_errors():
    """Each refusal as the exception of its class, in Python's words."""
    m = segflux.Mixture.load(str(MIXTURES / "ternary-linear.ron"))
    base = dict(sr=1.0, cells=20, xi_end=0.2)
    u = [0.3, 0.3, 0.4]
    cases = [
        (dict(), "exactly one inflow"),
        (dict(uniform=u, layers=[(1.0, u)]), "exactly one inflow"),
        (dict(uniform=[0.5, 0.5, 0.5]), "sum to 1.5"),
        (dict(uniform=[0.5, 0.5]), "2 concentrations given for 3 species"),
        (dict(uniform=u, allow_elliptic=True), "needs dr > 0"),
        (dict(uniform=u, order=1, limiter="minmod"), "`limiter` has no effect"),
        (dict(uniform=u, grid="physical"), "`grid` has no effect"),
        (dict(uniform=u, stations=[0.5]), "beyond xi_end"),
        (dict(uniform=u, limiter="superbee"), "limiter"),
        (dict(uniform=u, order=3), "order must be 1 or 2"),
    ]
    for kw, text in cases:
        with pytest.raises(segflux.ParameterError, match=text):
            m.simulate(**base, **kw)
        assert issubclass(segflux.ParameterError, ValueError)
    with pytest.raises(segflux.ParameterError, match="S_r = -1"):
        m.simulate(sr=-1.0, cells=20, xi_end=0.2, uniform=u)
    elliptic = segflux.Mixture.load(str(MIXTURES / "ternary-nonmonotone.ron"))
    with pytest.raises(segflux.SimulationError, match="elliptic state"):
        elliptic.simulate(**base, uniform=u)
    r = elliptic.simulate(sr=1.0, cells=20, xi_end=0.05, uniform=u, dr=0.05,
                          allow_elliptic=True)
    assert r.elliptic is not None and r.elliptic["imaginary"] > 0 and r.elliptic_steps > 0
