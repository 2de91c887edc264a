"""Tests of the riemann, track and fit entry points: values against the Rust CLI's JSON, checks
independent of the code under test (characteristic speeds in fans, mass conservation, the
exact solutions of section 6, recovery of known parameters), exceptions for bad input, numpy
shapes and dtypes."""

import json
import os
import pathlib
import shutil
import subprocess

import numpy as np
import pytest

import segflux

ROOT = pathlib.Path(__file__).resolve().parents[2]
BIN = os.environ.get("SEGFLUX_BIN") or shutil.which("segflux")
needs_cli = pytest.mark.skipif(not BIN, reason="SEGFLUX_BIN not set and segflux not on PATH")

CUBIC = ["--flux", "cubic", "--set", "gamma=0.9"]
# The front solution is exact for F_delta: its mass changes only by rounding over the sums
# of a few hundred piece lengths (the CLI's mass_drift is ~1e-15 for these runs).
MASS_ROUNDING = 1e-13


def cli(*args):
    out = subprocess.run([BIN, *args, "--json"], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


@pytest.fixture(scope="module")
def cubic():
    return segflux.Flux.family("cubic", gamma=0.9)


# ---------------------------------------------------------------- riemann


@needs_cli
@pytest.mark.parametrize(
    "flux,params,left,right",
    [
        ("cubic", {"gamma": 0.9}, 0.2, 0.8),
        ("cubic", {"gamma": 0.9}, 0.9, 0.1),
        ("two-inflection", {}, 0.0, 1.0),
        ("quadratic", {}, 1.0, 0.0),
    ],
)
def test_riemann_matches_the_cli(flux, params, left, right):
    f = segflux.Flux.family(flux, **params)
    r = f.riemann(left=left, right=right, sr=0.5)
    sets = [x for k, v in params.items() for x in ("--set", f"{k}={v}")]
    at = [(1.0, -0.2), (1.0, 0.0), (1.0, 0.05), (2.0, 0.3), (0.5, 0.4)]
    args = ["riemann", "--flux", flux, *sets, "--left", str(left), "--right", str(right), "--sr", "0.5"]
    for xi, psi in at:
        args += ["--at", f"{xi},{psi}"]
    v = cli(*args)
    assert (r.left, r.right, r.sr) == (v["left"], v["right"], v["sr"])
    assert len(r.waves) == len(v["waves"])
    for w, j in zip(r.waves, v["waves"]):
        assert w.kind == j["kind"]
        for k in ["below", "above", "speed_lo", "speed_hi"]:
            assert getattr(w, k) == j[k], k
        assert w.speed == j.get("speed") and w.tangent == j.get("tangent")
    got = r.phi([a for a, _ in at], [b for _, b in at])
    assert list(got) == [a["phi"] for a in v["at"]]


def test_riemann_fans_follow_their_characteristics(cubic):
    # Inside a fan, -S_r F'(phi) = psi / xi (4.7): checked with the flux's own derivative,
    # not with the solver's fan inversion.
    r = cubic.riemann(0.0, 1.0, 0.5)
    fans = [w for w in r.waves if w.kind == "fan"]
    assert fans, r
    for w in fans:
        s = np.linspace(w.speed_lo, w.speed_hi, 9)[1:-1]
        phi = r.phi(1.0, s)
        assert np.allclose(-0.5 * cubic.f(phi, derivative=1), s, rtol=0, atol=1e-10)
    # The waves are ordered by speed and chain the states from left to right.
    assert r.waves[0].below == 0.0 and r.waves[-1].above == 1.0
    for a, b in zip(r.waves, r.waves[1:]):
        assert a.above == b.below and a.speed_hi <= b.speed_lo


def test_riemann_shapes_and_equal_states(cubic):
    r = cubic.riemann(0.3, 0.3, 1.0)
    assert r.waves == []
    r = cubic.riemann(0.2, 0.8, 0.5)
    out = r.phi(np.linspace(0.1, 2, 6)[:, None], np.linspace(-1, 1, 4)[None, ::-1])
    assert out.shape == (6, 4) and out.dtype == np.float64
    assert np.all((out >= 0) & (out <= 1))
    assert float(r.phi(0.0, -1.0)) == 0.2 and float(r.phi(0.0, 1.0)) == 0.8


@pytest.mark.parametrize(
    "args", [(1.5, 0.2, 0.5), (-0.1, 0.2, 0.5), (0.2, 0.8, 0.0), (0.2, 0.8, float("nan"))]
)
def test_riemann_bad_input(cubic, args):
    with pytest.raises(segflux.ParameterError):
        cubic.riemann(*args)


def test_riemann_bad_points(cubic):
    r = cubic.riemann(0.2, 0.8, 0.5)
    with pytest.raises(segflux.ParameterError):
        r.phi(-1.0, 0.5)
    # NaN propagates (numpy's convention); out-of-range values still raise.
    got = r.phi([1.0, np.nan], 0.5)
    assert np.isnan(got[1]) and got[0] == r.phi(1.0, 0.5)


# ---------------------------------------------------------------- track


@needs_cli
def test_track_matches_the_cli(cubic, tmp_path):
    t = cubic.track(sr=0.5, delta=1 / 64, xi_end=3, psi_a=0.5)
    csv = tmp_path / "fronts.csv"
    at = [(0.0, 0.2), (1.0, 0.5), (2.0, 0.1), (3.0, 0.999), (2.5, 0.7)]
    args = ["track", *CUBIC, "--sr", "0.5", "--psi-a", "0.5", "--delta", "0.015625",
            "--xi-end", "3", "--fronts", str(csv)]
    for xi, psi in at:
        args += ["--at", f"{xi},{psi}"]
    v = cli(*args)
    assert len(t.fronts) == v["fronts"]
    for k in ["interactions", "mass_drift", "mass_inflow", "fronts_at_end", "nodes", "xi_end",
              "delta", "sr"]:
        assert getattr(t, k) == v[k], k
    assert t.groups.counts == v["groups"]
    got = t.phi([a for a, _ in at], [b for _, b in at])
    assert list(got) == [a["phi"] for a in v["at"]]
    assert t.fronts_csv() == csv.read_text()


def test_track_fronts_and_topology(cubic):
    t = cubic.track(sr=0.5, delta=1 / 64, xi_end=3, psi_a=0.5)
    f = t.fronts
    n = len(f)
    for name in ["xi0", "psi0", "xi1", "psi1", "speed", "below", "above"]:
        a = getattr(f, name)
        assert a.shape == (n,) and a.dtype == np.float64
    for name in ["group", "created_by", "ended_by"]:
        assert getattr(f, name).dtype == np.int64
    assert len(f.kind) == n and set(f.kind) <= {"step", "shock"}
    # Rankine-Hugoniot (4.9) for F_delta: speed = -S_r [F_delta] / [phi]; F_delta equals F at
    # the nodes, which every state is.
    jump = f.above - f.below
    rh = -0.5 * (cubic.f(f.above) - cubic.f(f.below)) / jump
    assert np.allclose(f.speed, rh, rtol=1e-12, atol=1e-12)
    # Every front stays in the layer, and ends where its event is.
    assert np.all((f.psi0 >= -1e-12) & (f.psi1 <= 1 + 1e-12))
    ev = t.events
    ended = f.ended_by >= 0
    assert np.allclose(ev["xi"][f.ended_by[ended]], f.xi1[ended])
    assert int(np.sum(ev["fronts_out"])) == n
    g = t.groups
    assert len(g) == max(f.group) + 1 and int(np.sum(g.fronts)) == n
    assert set(g.kind) <= {"centred-fan", "non-centred-fan", "shock"}
    assert g.counts["shock"] == g.kind.count("shock")
    assert t.fronts_at_end == int(np.sum(~ended))


def test_track_conserves_mass_for_every_inflow(cubic, tmp_path):
    ron = tmp_path / "layers.ron"
    ron.write_text("Layers([(top: 0.3, phi: 0.2), (top: 0.6, phi: 0.9), (top: 1.0, phi: 0.4)])")
    two = segflux.Flux.family("two-inflection")
    runs = [
        cubic.track(0.5, 1 / 128, 2.0, phi0=0.37),
        cubic.track(0.5, 1 / 128, 2.0, psi_a=0.3),
        two.track(0.5, 1 / 128, 2.0, layers=[(0.3, 0.2), (0.6, 0.9), (1.0, 0.4)]),
        two.track(0.5, 1 / 128, 2.0, inflow=ron),
        segflux.track(two, 0.5, 1 / 128, 2.0, formula="0.5 + 0.4*cos(3*psi)"),
    ]
    assert runs[0].mass_inflow == pytest.approx(0.37, abs=1e-15)
    assert runs[2].mass_inflow == pytest.approx(0.3 * 0.2 + 0.3 * 0.9 + 0.4 * 0.4, abs=1e-15)
    assert runs[2].interactions == runs[3].interactions
    for t in runs:
        for xi in np.linspace(0, 2, 9):
            assert abs(t.mass(xi) - t.mass_inflow) <= MASS_ROUNDING
        psi_lo, psi_hi, phi = t.profile(1.0)
        assert psi_lo[0] == 0.0 and psi_hi[-1] == 1.0 and np.all(psi_lo[1:] == psi_hi[:-1])
        edges = np.linspace(0, 1, 11)
        avg = t.cell_averages(1.0, edges)
        assert avg.shape == (10,)
        assert np.mean(avg) == pytest.approx(t.mass(1.0), abs=1e-14)


def test_track_converges_to_the_exact_graded_solution(cubic):
    # L1 distance from the exact construction of section 6 (a different code: ODEs for the
    # curved shocks and fans of the smooth F) falls at about first order in delta.
    exact = cubic.graded(psi_a=0.5, sr=0.5)
    xi = np.linspace(0.2, 3.0, 15)[:, None]
    psi = (np.arange(400) + 0.5)[None, :] / 400
    ref = exact.phi(xi, psi)
    errs = []
    for delta in [1 / 32, 1 / 128, 1 / 512]:
        t = cubic.track(0.5, delta, 3.0, psi_a=0.5)
        errs.append(float(np.mean(np.abs(t.phi(xi, psi) - ref))))
    assert errs[2] < 2e-3, errs
    assert errs[1] / errs[2] > 2.5 and errs[0] / errs[1] > 2.5, errs


@pytest.mark.parametrize(
    "kwargs",
    [
        dict(sr=0.5, delta=0.2, xi_end=1, psi_a=0.5),
        dict(sr=0.5, delta=0.0, xi_end=1, psi_a=0.5),
        dict(sr=-1, delta=0.05, xi_end=1, psi_a=0.5),
        dict(sr=0.5, delta=0.05, xi_end=-1, psi_a=0.5),
        dict(sr=0.5, delta=0.05, xi_end=1, psi_a=0.5, phi0=0.2),
        dict(sr=0.5, delta=0.05, xi_end=1),
        dict(sr=0.5, delta=0.05, xi_end=1, phi0=1.2),
        dict(sr=0.5, delta=0.05, xi_end=1, layers=[(0.6, 0.2), (0.3, 0.5), (1.0, 0.1)]),
        dict(sr=0.5, delta=0.05, xi_end=1, layers=[(0.5, 0.2), (1.0, 1.5)]),
        dict(sr=0.5, delta=0.05, xi_end=1, layers=[(0.5, 0.2)]),
        dict(sr=0.5, delta=0.05, xi_end=1, formula="2*psi"),
        dict(sr=0.5, delta=0.05, xi_end=1, inflow="/nonexistent/inflow.ron"),
        dict(sr=0.5, delta=0.05, xi_end=float("nan"), psi_a=0.5),
    ],
)
def test_track_bad_input(cubic, kwargs):
    with pytest.raises(segflux.ParameterError):
        cubic.track(**kwargs)


def test_track_cap_and_points(cubic):
    with pytest.raises(segflux.TrackingError) as e:
        cubic.track(0.5, 1 / 256, 3.0, psi_a=0.5, cap=50)
    assert e.value.limit == 50 and e.value.count > 50 and e.value.what in ("fronts", "interactions")
    t = cubic.track(0.5, 1 / 64, 2.0, psi_a=0.5)
    for xi, psi in [(2.5, 0.5), (1.0, 1.5), (-0.1, 0.5)]:
        with pytest.raises(segflux.ParameterError):
            t.phi(xi, psi)
    out = t.phi(np.linspace(0, 2, 5)[::2, None], np.linspace(0, 1, 7)[None, :])
    assert out.shape == (3, 7) and out.dtype == np.float64
    # Non-contiguous input gives the same values as contiguous input.
    grid = np.linspace(0, 1, 20)
    assert np.array_equal(t.phi(1.0, grid[::2]), t.phi(1.0, grid[::2].copy()))


# ---------------------------------------------------------------- fit


@needs_cli
def test_fit_matches_the_cli():
    obs = ROOT / "data" / "section63_observables_sigma.csv"
    r = segflux.fit("cubic", ["gamma", "sr"], observables=obs, z_a=0.7, velocity="exponential:3.3")
    v = cli("fit", "--flux", "cubic", "--free", "gamma,sr", "--observables", str(obs),
            "--z-a", "0.7", "--velocity", "exponential:3.3")
    assert list(r.parameters) == list(v["parameters"])
    for n, e in r.parameters.items():
        j = v["parameters"][n]
        assert e.value == j["value"] and e.stderr == j["stderr"]
        assert e.interval == (None if j["interval"] is None else tuple(j["interval"]))
    for k in ["chi2", "dof", "reduced_chi2", "regime", "aic", "bic", "n_data", "sigma", "model"]:
        assert getattr(r, k) == v[k], k
    assert r.values == v["values"]
    assert r.warnings == v["warnings"]
    assert r.flux == v["flux"]
    assert r.best["gamma"] == pytest.approx(0.397748, abs=1e-6)


@needs_cli
def test_fit_with_the_track_model_matches_the_cli():
    path = ROOT / "data" / "cubic_profiles.csv"
    r = segflux.fit("cubic", ["gamma", "sr"], profiles=path, psi_a=0.5, sr=1.0, model="track",
                    delta=1 / 256, intervals=False)
    v = cli("fit", "--flux", "cubic", "--free", "gamma,sr", "--profiles", str(path), "--psi-a",
            "0.5", "--sr", "1", "--model", "track", "--delta", "0.00390625")
    assert r.model == v["model"] == "track"
    for n, e in r.parameters.items():
        assert e.value == v["parameters"][n]["value"], n
    assert r.chi2 == v["chi2"] and r.flux == v["flux"]
    # The data are the exact solution at gamma = 0.8, S_r = 0.5 with noise sigma = 0.02.
    assert abs(r.best["gamma"] - 0.8) < 4 * r.parameters["gamma"].stderr


def test_fit_section_6_3_by_hand():
    # Section 6.3: xi_B = 0.17 and xi_C = 0.53 with psi_A = 0.374 fix gamma by (6.28) and
    # S_r; two data, two parameters: chi2 = 0, the model reproduces the data.
    r = segflux.fit("cubic", "gamma,sr", observables={"B.xi": 0.17, "C.xi": 0.53}, psi_a=0.374)
    assert r.best["gamma"] == pytest.approx(0.463122, abs=1e-6)
    assert r.dof == 0 and r.chi2 < 1e-20
    assert np.allclose(r.fitted, [0.17, 0.53], rtol=0, atol=1e-12)
    sol = segflux.Flux.family("cubic", gamma=r.best["gamma"]).graded(0.374, r.best["sr"])
    assert sol.points["B"][0] == pytest.approx(0.17, abs=1e-10)
    assert sol.points["C"][0] == pytest.approx(0.53, abs=1e-10)


def test_fit_recovers_known_parameters():
    # Noise-free observables from the exact solution at gamma = 0.8, S_r = 0.5, psi_A = 0.5
    # (computed here, through Flux.graded); the fit starts from gamma = 0.6 (a Flux
    # object's value) and S_r = 1.
    truth = segflux.Flux.family("cubic", gamma=0.8).graded(psi_a=0.5, sr=0.5)
    obs = {f"{n}.xi": truth.points[n][0] for n in ["B", "C", "E", "F"]}
    start = segflux.Flux.family("cubic", gamma=0.6)
    r = segflux.fit(start, ["gamma", "sr"], observables=obs, psi_a=0.5, sr=1.0)
    assert r.best["gamma"] == pytest.approx(0.8, abs=1e-8)
    assert r.best["sr"] == pytest.approx(0.5, abs=1e-8)
    assert r.dof == 2 and r.n_data == 4 and r.regime == truth.regime
    assert np.allclose(r.fitted, list(obs.values()), rtol=1e-9)


def test_fit_profiles_from_arrays():
    # Seeded noisy point profiles (sigma 0.02) of the same solution, given as numpy arrays:
    # the estimates lie within 4 standard errors of the truth and inside their intervals'
    # neighbourhood, with the shapes the dataclass promises.
    truth = segflux.Flux.family("cubic", gamma=0.8).graded(psi_a=0.5, sr=0.5)
    xi, psi = np.meshgrid([0.5, 1.0, 1.5, 2.0], (np.arange(20) + 0.5) / 20, indexing="ij")
    rng = np.random.default_rng(2014)
    phi = np.clip(truth.phi(xi, psi) + 0.02 * rng.standard_normal(xi.shape), 0, 1)
    data = {"xi": xi, "psi": psi, "phi": phi, "sigma": np.full(xi.shape, 0.02)}
    r = segflux.fit("cubic", ["gamma", "sr"], profiles=data, psi_a=0.5, sr=1.0)
    for name, true in [("gamma", 0.8), ("sr", 0.5)]:
        e = r.parameters[name]
        assert abs(e.value - true) < 4 * e.stderr, (name, e)
        assert e.interval[0] < e.value < e.interval[1]
    assert r.n_data == 80 and r.fitted.shape == (80,) and r.fitted.dtype == np.float64
    assert r.correlation.shape == (2, 2) and r.sigma == "given"


def _read_csv(path):
    lines = [l for l in pathlib.Path(path).read_text().splitlines() if l and not l.startswith("#")]
    names = lines[0].split(",")
    rows = np.array([[float(x) for x in l.split(",")] for l in lines[1:]])
    return {n: rows[:, k] for k, n in enumerate(names)}


@needs_cli
def test_fit_arrays_equal_the_file():
    path = ROOT / "data" / "cubic_profiles.csv"
    cols = _read_csv(path)
    a = segflux.fit("cubic", ["gamma", "sr"], profiles=cols, psi_a=0.5, sr=1.0, intervals=False)
    b = segflux.fit("cubic", ["gamma", "sr"], profiles=path, psi_a=0.5, sr=1.0, intervals=False)
    assert a.best == b.best and a.chi2 == b.chi2


def test_fit_bad_input(tmp_path):
    obs = {"B.xi": 0.17, "C.xi": 0.53}
    with pytest.raises(segflux.ParameterError):
        segflux.fit("cubic", ["gamma", "nonsense"], observables=obs, psi_a=0.374)
    with pytest.raises(segflux.ParameterError):
        segflux.fit("cubic", ["gamma"], observables=obs, psi_a=0.374)  # sr neither free nor given
    with pytest.raises(segflux.ParameterError):
        segflux.fit("cubic", ["gamma", "sr"], observables=obs, psi_a=0.374, phi0=0.5)
    with pytest.raises(segflux.ParameterError):
        segflux.fit("cubic", ["gamma", "sr"], observables=obs, psi_a=0.374, model="track", dr=0.1)
    with pytest.raises(segflux.ParameterError):
        segflux.fit("cubic", ["gamma", "sr"], observables=obs, psi_a=0.374, delta=0.01)
    with pytest.raises(segflux.ParameterError):
        segflux.fit("cubic", ["gamma", "sr"], observables=obs, psi_a=0.374, model="track", delta=0.5)
    with pytest.raises(segflux.ParameterError):
        segflux.fit("cubic", ["gamma", "sr"], observables=obs, psi_a=0.374, model="spline")
    with pytest.raises(segflux.FamilyError):
        segflux.fit("no-such-family", ["sr"], observables=obs, psi_a=0.374)
    with pytest.raises(segflux.DataError) as e:
        segflux.fit("cubic", ["gamma", "sr"], observables=tmp_path / "missing.csv", psi_a=0.374)
    bad = tmp_path / "bad.csv"
    bad.write_text("xi,psi,phi\n1,0.5,0.3\n1,0.6,abc\n")
    with pytest.raises(segflux.DataError) as e:
        segflux.fit("cubic", ["gamma", "sr"], profiles=bad, psi_a=0.5, sr=1.0)
    assert e.value.line == 3 and e.value.file == str(bad)
    # Arrays are checked as a file is, with rows for lines: a NaN is an empty cell.
    with pytest.raises(segflux.DataError) as e:
        segflux.fit("cubic", ["gamma", "sr"], profiles={"xi": [1.0], "psi": [np.nan], "phi": [0.2]},
                    psi_a=0.5, sr=1.0)
    assert (e.value.file, e.value.row, e.value.column) == ("profiles", 1, "psi")
    assert "no depth" in str(e.value)
    with pytest.raises(segflux.DataError) as e:
        segflux.fit("cubic", ["gamma", "sr"], profiles={"xi": [1.0, 2.0], "psi": [0.5], "phi": [0.2]},
                    psi_a=0.5, sr=1.0)
    assert "differ in length" in str(e.value) and e.value.column == "psi"
    with pytest.raises(segflux.DataError) as e:
        segflux.fit("cubic", ["gamma", "sr"], psi_a=0.5, sr=1.0,
                    profiles={"xi": [1.0, 1.0], "psi": [0.5, 0.6], "phi": [0.2, 1.7]})
    assert (e.value.row, e.value.column) == (2, "phi") and "far outside [0, 1]" in str(e.value)
    with pytest.raises(segflux.DataError) as e:
        segflux.fit("cubic", ["gamma", "sr"], psi_a=0.5, observables={"B.xi": 0.17, "K.xi": 0.5})
    assert (e.value.row, e.value.column) == (2, "name") and "K.xi" in str(e.value)


# ---------------------------------------------------------------- fit: a fixed inflow

MEASURED_INFLOW = {"psi": [0.0, 0.3, 0.6, 1.0], "phi": [0.9, 0.7, 0.3, 0.1]}


def _inflow_csv(tmp_path):
    path = tmp_path / "measured.csv"
    rows = zip(MEASURED_INFLOW["psi"], MEASURED_INFLOW["phi"])
    path.write_text("psi,phi\n" + "".join(f"{p},{v}\n" for p, v in rows))
    return path


@needs_cli
def test_fit_tabulated_inflow_cli_and_python_agree(tmp_path):
    # Profiles of a tabulated inflow marched by finite volumes (`simulate --csv`, 50 cells,
    # gamma = 0.7, S_r = 0.6) fitted by front tracking (the default with a fixed inflow and
    # no diffusion): S_r = 0.6 lies inside the 95 % interval, and the CLI with the file,
    # Python with the file and Python with the table as a mapping and the data as arrays
    # give the same fit, bit for bit.
    inflow = _inflow_csv(tmp_path)
    data = tmp_path / "simulated.csv"
    subprocess.run([BIN, "simulate", "--flux", "cubic", "--set", "gamma=0.7", "--sr", "0.6",
                    "--inflow", str(inflow), "--cells", "50", "--xi-end", "1", "--csv", str(data)],
                   check=True, capture_output=True)
    c = cli("fit", "--flux", "cubic", "--set", "gamma=0.7", "--free", "sr", "--sr", "1",
            "--profiles", str(data), "--inflow", str(inflow), "--delta", "0.00390625")
    a = segflux.fit("cubic", ["sr"], profiles=data, inflow=inflow, sr=1.0, gamma=0.7,
                    delta=1 / 256)
    cols = _read_csv(data)
    b = segflux.fit("cubic", ["sr"], profiles=cols, table=MEASURED_INFLOW, sr=1.0, gamma=0.7,
                    delta=1 / 256)
    assert c["model"] == a.model == b.model == "track"
    lo, hi = c["parameters"]["sr"]["interval"]
    assert lo < 0.6 < hi
    for r in (a, b):
        assert r.best["sr"] == c["parameters"]["sr"]["value"]
        assert r.chi2 == c["chi2"]
        assert r.parameters["sr"].interval == (lo, hi)
        assert "psi_a" not in r.values and "phi0" not in r.values
    # The table given in heights z through plug flow (psi = z, (4.2)) is the same inflow.
    z = segflux.fit("cubic", ["sr"], profiles=cols, sr=1.0, gamma=0.7, delta=1 / 256,
                    table={"z": MEASURED_INFLOW["psi"], "phi": MEASURED_INFLOW["phi"]},
                    velocity="plug", intervals=False)
    assert z.best == a.best and z.chi2 == a.chi2


def test_fit_tabulated_inflow_errors(tmp_path):
    data = {"xi": [0.5, 1.0], "psi": [0.2, 0.5], "phi": [0.1, 0.3]}
    base = dict(profiles=data, sr=0.5)
    with pytest.raises(segflux.ParameterError, match="the exact model solves the homogeneous"):
        segflux.fit("cubic", ["gamma"], table=MEASURED_INFLOW, model="exact", **base)
    with pytest.raises(segflux.ParameterError, match="`psi_a` cannot be free"):
        segflux.fit("cubic", ["psi_a"], table=MEASURED_INFLOW, **base)
    with pytest.raises(segflux.ParameterError, match="interpolation reads a tabulated inflow"):
        segflux.fit("cubic", ["gamma"], psi_a=0.5, interpolation="constant", **base)
    with pytest.raises(segflux.ParameterError, match="give exactly one inflow"):
        segflux.fit("cubic", ["gamma"], psi_a=0.5, table=MEASURED_INFLOW, **base)
    with pytest.raises(segflux.ParameterError, match="velocity"):
        segflux.fit("cubic", ["gamma"], table={"z": [0, 1], "phi": [1, 0]}, **base)
    with pytest.raises(segflux.ParameterError, match="psi must ascend"):
        segflux.fit("cubic", ["gamma"], table={"psi": [0, 0.6, 0.5, 1], "phi": [0.5] * 4}, **base)
    with pytest.raises(segflux.ParameterError, match="interpolation"):
        segflux.fit("cubic", ["gamma"], table=MEASURED_INFLOW, interpolation="cubic", **base)
