"""segflux.sweep is the study of `segflux sweep`: the same cases, numbers and messages as the
CLI's --json and --csv, on every core, with a progress callback, and a result that pickles."""

import _thread
import signal
import csv
import io
import json
import math
import os
import pickle
import shutil
import subprocess

import numpy as np
import pytest

import segflux

BIN = os.environ.get("SEGFLUX_BIN") or shutil.which("segflux")
needs_cli = pytest.mark.skipif(not BIN, reason="SEGFLUX_BIN not set and segflux not on PATH")

# (CLI arguments, the same sweep in Python): graded and homogeneous problems, axes over
# family parameters, sr and the inflow, a gamma = 1 case (F at infinity) and failing cases.
GRIDS = [
    (["--flux", "cubic", "--grid", "gamma=0:1:11", "--grid", "psi_a=0.05:0.95:10", "--sr", "0.5"],
     dict(flux="cubic", grid={"gamma": (0, 1, 11), "psi_a": (0.05, 0.95, 10)}, sr=0.5)),
    (["--flux", "cubic", "--set", "gamma=0.9", "--grid", "phi0=0.1:0.9:3", "--grid", "sr=0.5:1:2"],
     dict(flux="cubic", grid=["phi0=0.1:0.9:3", "sr=0.5:1:2"], gamma=0.9)),
    (["--flux", "cubic", "--grid", "sr=0:1:3", "--grid", "gamma=0.5:1:3", "--phi0", "0.9"],
     dict(flux=segflux.Flux.family("cubic", gamma=0.2), grid={"sr": (0, 1, 3), "gamma": (0.5, 1, 3)},
          phi0=0.9)),
    (["--flux", "quartic", "--grid", "psi_a=0.1:0.9:5", "--sr", "0.5", "--set", "gamma=0.8"],
     dict(flux="quartic", grid={"psi_a": (0.1, 0.9, 5)}, sr=0.5, gamma=0.8, threads=1)),
    (["--flux", "two-inflection", "--grid", "c=0:0.4:2", "--psi-a", "0.5", "--sr", "0.5"],
     dict(flux="two-inflection", grid={"c": (0, 0.4, 2)}, psi_a=0.5, sr=0.5)),
]


def cli(args, fmt):
    out = subprocess.run([BIN, "sweep", *args, fmt], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return out.stdout


def infinite(x):
    """The JSON's numbers as Python's: "infinity" is math.inf."""
    if x == "infinity":
        return math.inf
    if isinstance(x, dict):
        return {k: infinite(v) for k, v in x.items()}
    if isinstance(x, list):
        return [infinite(v) for v in x]
    return x


@needs_cli
@pytest.mark.parametrize("args,kwargs", GRIDS, ids=[" ".join(a[:4]) for a, _ in GRIDS])
def test_the_records_are_the_clis_json(args, kwargs):
    want = infinite(json.loads(cli(args, "--json")))
    s = segflux.sweep(**kwargs)
    got = {"flux": s.flux, "problem": s.problem, "axes": s.axes, "cases": s.cases}
    assert got == want  # bit for bit: the same library solved the same cases
    assert len(s) == len(want["cases"]) == int(np.prod(s.shape))


@needs_cli
@pytest.mark.parametrize("args,kwargs", GRIDS, ids=[" ".join(a[:4]) for a, _ in GRIDS])
def test_the_columns_are_the_clis_csv(args, kwargs):
    rows = list(csv.reader(io.StringIO(cli(args, "--csv"))))
    s = segflux.sweep(**kwargs)
    cols = s.columns()
    assert list(cols) == rows[0]
    for j, name in enumerate(rows[0]):
        text = [r[j] for r in rows[1:]]
        col = cols[name]
        if name in ("regime", "error"):
            assert [v or "" for v in col] == text, name
        else:
            want = np.array([float(t) if t else np.nan for t in text])
            assert np.array_equal(col, want, equal_nan=True), name


def test_arrays_have_the_grids_shape_and_the_library_values():
    s = segflux.sweep("cubic", {"gamma": (0.2, 0.9, 3), "psi_a": (0.3, 0.7, 2)}, sr=0.5)
    assert s.shape == (3, 2)
    assert s["gamma"][:, 0].tolist() == [0.2, 0.55, 0.9]
    assert s["psi_a"][0].tolist() == [0.3, 0.7]
    assert s.coords["gamma"].tolist() == [0.2, 0.55, 0.9]
    # Every case is the single solve of Flux.graded at its values.
    for i, gamma in enumerate(s.coords["gamma"]):
        for j, psi_a in enumerate(s.coords["psi_a"]):
            sol = segflux.Flux.family("cubic", gamma=gamma).graded(psi_a=psi_a, sr=0.5)
            assert s["regime"][i, j] == sol.regime
            assert s["B.xi"][i, j] == sol.points["B"][0]
            assert s["xi_f"][i, j] == sol.points["F"][0]
            phi_e = sol.quantities["phi_e"]
            assert s.cases[2 * i + j]["phi_e"] == phi_e
            assert np.isnan(s["phi_e"][i, j]) if phi_e is None else s["phi_e"][i, j] == phi_e
    assert np.isnan(s["G.xi"]).all()  # no case is pinched
    with pytest.raises(KeyError, match="not a column"):
        s["gama"]


def test_threads_do_not_change_the_numbers_and_progress_is_reported():
    grid = {"gamma": (0, 1, 21), "psi_a": (0.05, 0.95, 20)}
    calls = []
    many = segflux.sweep("cubic", grid, sr=0.5, progress=lambda d, t: calls.append((d, t)))
    one = segflux.sweep("cubic", grid, sr=0.5, threads=1)
    assert many == one
    assert calls and calls[-1] == (420, 420)
    assert all(0 <= d <= t == 420 for d, t in calls)
    assert [d for d, _ in calls] == sorted(d for d, _ in calls)


def test_a_raising_callback_stops_the_sweep():
    class Stop(Exception):
        pass

    def stop(done, total):
        raise Stop(done)

    with pytest.raises(Stop):
        segflux.sweep("cubic", {"gamma": (0, 1, 50), "psi_a": (0.05, 0.95, 50)}, sr=0.5, progress=stop)


def test_ctrl_c_stops_the_sweep():
    # SIGINT while the sweep runs (here from its own progress report): the sweep looks for
    # it between reports and raises KeyboardInterrupt. Python's own SIGINT handler is put
    # in place for the call, so that the signal means KeyboardInterrupt whatever an earlier
    # test's library (dask, joblib) installed: interrupt_main does nothing while SIGINT is
    # ignored or left to the system, and another handler need not raise.
    old = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        with pytest.raises(KeyboardInterrupt):
            segflux.sweep("cubic", {"gamma": (0, 1, 50), "psi_a": (0.05, 0.95, 50)}, sr=0.5,
                          progress=lambda done, total: _thread.interrupt_main())
    finally:
        signal.signal(signal.SIGINT, old)


def test_failing_cases_keep_their_error():
    s = segflux.sweep("cubic", {"sr": (0, 1, 3)}, phi0=0.5)
    bad = s.cases[0]
    assert bad["error"] and "sr" in bad["error"]
    assert bad["regime"] is None and bad["xi_f"] is None and bad["points"] == {}
    assert s["regime"][0] is None and np.isnan(s["xi_f"][0])
    assert all(c["error"] is None for c in s.cases[1:])


def test_sweeps_pickle():
    s = segflux.sweep("cubic", {"gamma": (0.5, 1, 3)}, phi0=0.9, sr=0.5)
    assert s.cases[-1]["xi_f"] == math.inf  # gamma = 1: F at infinity
    back = pickle.loads(pickle.dumps(s))
    assert back == s and back.coords["gamma"].tolist() == s.coords["gamma"].tolist()


@pytest.mark.parametrize("kwargs,match", [
    (dict(grid={"gama": (0, 1, 3)}, phi0=0.5, sr=0.5), "`gama` is not a parameter of `cubic`"),
    (dict(grid={"gamma": (0, 1, 3)}, sr=0.5), "no problem"),
    (dict(grid={"gamma": (0, 1, 3)}, phi0=0.5), "S_r is needed"),
    (dict(grid={"gamma": (0, 1, 3)}, phi0=0.5, psi_a=0.5, sr=1), "both phi0 and psi_a"),
    (dict(grid={"gamma": (0, 1, 3)}, phi0=0.5, sr=1, gamma=0.5), "both set and an axis"),
    (dict(grid={"gamma": (0, 1, 0)}, phi0=0.5, sr=1), "the count must lie in 1..=1000000"),
    (dict(grid={"gamma": (0, float("nan"), 3)}, phi0=0.5, sr=1), "`nan` is not a finite number"),
    (dict(grid={"gamma": (0, 1, 2.5)}, phi0=0.5, sr=1), "n = 2.5 is not a count"),
    (dict(grid={"gamma": (0, 1)}, phi0=0.5, sr=1), "expected \\(lo, hi, n\\)"),
    (dict(grid=["gamma=0:1"], phi0=0.5, sr=1), "expected NAME=LO:HI:N"),
    (dict(grid={"gamma": (0, 1, 1000), "sr": (1, 2, 1001)}, phi0=0.5), "more than 1000000 cases"),
    (dict(grid={"gamma": (0, 1, 3)}, phi0=0.5, sr=1, threads=0), "at least 1 thread"),
    (dict(grid={}, phi0=0.5, sr=1), "grid has no axis"),
])
def test_bad_sweeps_are_value_errors_that_say_why(kwargs, match):
    with pytest.raises(segflux.ParameterError, match=match) as e:
        segflux.sweep("cubic", **kwargs)
    assert isinstance(e.value, ValueError)


def test_a_progress_that_is_not_callable_is_a_type_error():
    with pytest.raises(TypeError, match="callable"):
        segflux.sweep("cubic", {"gamma": (0, 1, 3)}, phi0=0.5, sr=1, progress=3)


def test_to_xarray_is_the_grid():
    xr = pytest.importorskip("xarray")
    s = segflux.sweep("cubic", {"gamma": (0.2, 0.9, 3), "psi_a": (0.3, 0.7, 2)}, sr=0.5)
    ds = s.to_xarray()
    assert isinstance(ds, xr.Dataset) and ds["xi_f"].dims == ("gamma", "psi_a")
    assert float(ds["xi_f"].sel(gamma=0.9, psi_a=0.7)) == s["xi_f"][2, 1]
