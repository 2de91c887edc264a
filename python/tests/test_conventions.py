"""The conventions of numpy and scipy that the package follows: exception classes that
subclass the builtin they mean, ``__version__``, pickling, scalars in and Python floats out,
NaN propagation, one profile type, numpydoc docstrings."""

import pathlib
import pickle
import re

import numpy as np
import pytest

import segflux
from segflux import _native

ROOT = pathlib.Path(__file__).resolve().parents[2]

# ---------------------------------------------------------------- exceptions

VALUE = [
    segflux.FluxError,
    segflux.NotCoveredError,
    segflux.ParameterError,
    segflux.FamilyError,
    segflux.DataError,
]
RUNTIME = [
    segflux.NumericalError,
    segflux.SimulationError,
    segflux.TrackingError,
    segflux.FitError,
]


def test_every_exception_subclasses_segflux_error_and_its_builtin():
    assert issubclass(segflux.SegfluxError, Exception)
    assert segflux.SegfluxError.__module__ == "segflux"
    for cls in VALUE + RUNTIME:
        assert issubclass(cls, segflux.SegfluxError), cls
        assert cls.__module__ == "segflux", cls
        assert repr(cls) == f"<class 'segflux.{cls.__name__}'>"
        assert cls.__doc__ and len(cls.__doc__) > 40
    for cls in VALUE:
        assert issubclass(cls, ValueError) and not issubclass(cls, RuntimeError), cls
    for cls in RUNTIME:
        assert issubclass(cls, RuntimeError) and not issubclass(cls, ValueError), cls
    # Every class the package exports is one of these.
    exported = {n for n in segflux.__all__ if n.endswith("Error")}
    assert exported == {c.__name__ for c in VALUE + RUNTIME} | {"SegfluxError"}


def test_a_scipy_user_catches_value_error():
    cubic = segflux.Flux.family("cubic", gamma=0.9)
    with pytest.raises(ValueError):
        cubic.graded(psi_a=1.5, sr=0.5)
    with pytest.raises(ValueError):
        segflux.Flux.family("nope")
    with pytest.raises(ValueError):
        segflux.simulate(cubic, sr=0.5, cells=0, xi_end=1.0, psi_a=0.5)
    with pytest.raises(RuntimeError) as e:
        cubic.track(sr=0.5, delta=1 / 64, xi_end=3, psi_a=0.5, cap=5)
    assert isinstance(e.value, segflux.TrackingError) and e.value.limit == 5


def test_exceptions_pickle_with_their_attributes():
    cubic = segflux.Flux.family("cubic", gamma=0.9)
    with pytest.raises(segflux.TrackingError) as e:
        cubic.track(sr=0.5, delta=1 / 64, xi_end=3, psi_a=0.5, cap=5)
    back = pickle.loads(pickle.dumps(e.value))
    assert type(back) is segflux.TrackingError
    assert str(back) == str(e.value)
    assert (back.what, back.count, back.limit, back.xi) == (
        e.value.what, e.value.count, e.value.limit, e.value.xi)


# The class each variant of each Rust error enum becomes: the table a reviewer reads. A
# variant of the crates' sources missing from it fails test_the_mapping_covers_every_variant.
P, F, N, FAM, NUM, SIM, TR, D, FIT = (
    segflux.ParameterError, segflux.FluxError, segflux.NotCoveredError, segflux.FamilyError,
    segflux.NumericalError, segflux.SimulationError, segflux.TrackingError, segflux.DataError,
    segflux.FitError,
)
# The wrapped generic error of the cases is NoPhiD, a FluxError.
WRAPPED = F
EXPECTED = {
    ("segflux_generic::Error", "crates/generic/src/error.rs", "Error"): {
        "Ron": FAM, "Formula": FAM, "BadInflow": P, "InflowFormula": P, "Io": FAM,
        "UnknownFlux": FAM, "UnknownParameter": P, "BadSetting": P, "ParameterOutOfRange": P,
        "BadFamily": FAM, "NotZeroAtEnd": F, "NotPositive": F, "NonFinite": F,
        "OutOfUnitInterval": P, "NotInOpenUnit": P, "NotPositiveFinite": P,
        "NotFiniteNonNegative": P, "SingularAtEnd": F, "NoInteriorMaximum": F,
        "OutsideClass": F, "NoImagePoint": F, "NoPhiD": F, "NotCovered": N,
        "MirrorRoundsAway": P, "NoClosedForm": F, "NoBracket": NUM, "NonFiniteValue": NUM,
        "IterationCap": NUM, "Eigenvalues": NUM, "Ode": NUM, "MalformedSolution": P,
        "NotARegularFile": FAM, "FileTooLarge": FAM, "NotUtf8": FAM, "NotProven": F,
        "ProfileNotProven": P, "BadArgument": P, "IgnoredArgument": P, "ScaleOverflow": F,
        "TooLarge": P, "Unsolvable": P, "BadAxis": P, "BadStudy": P,
    },
    ("segflux_fv::Error", "crates/fv/src/error.rs", "Error"): {
        "Generic": WRAPPED, "InvalidParameter": P, "Formula": P, "BadDiffusivity": P,
        "TooManySteps": SIM, "PicardNotConverged": SIM, "NonFinite": SIM, "Balance": SIM,
        "Ode": NUM, "Io": D, "StationBeyondEnd": P,
    },
    ("segflux_mix::Error", "crates/mix/src/error.rs", "Error"): {
        "Generic": WRAPPED, "Fv": SIM, "Ron": FAM, "BadMixture": FAM, "Formula": FAM,
        "BadRate": P, "UnknownParameter": P, "ParameterOutOfRange": P, "BadSetting": P,
        "PairLawNotPositive": F, "PairLawNotProven": F, "PairLawDerivative": F,
        "BadInflow": P, "InvalidParameter": P, "Elliptic": SIM, "PositivityLost": SIM,
        "NonFinite": SIM, "TooManySteps": SIM, "ExactUnavailable": P, "Eigenvalues": NUM,
        "EllipticNeedsDiffusion": P,
    },
    ("segflux_track::Error", "crates/track/src/error.rs", "Error"): {
        "BadDelta": P, "BadXiEnd": P, "BadSr": P, "BadPoint": P, "TooMany": TR, "Inflow": P,
        "Flux": WRAPPED,
    },
    ("segflux_fit::Error", "crates/fit/src/error.rs", "Error"): {
        "Io": D, "Data": D, "Columns": D, "Generic": WRAPPED, "Fv": SIM, "Track": P, "Setup": P,
        "Failed": FIT, "Svd": NUM, "SrRequired": P, "InflowChoice": P, "NeedsVelocity": P,
        "OutOfRange": P, "DiffuseNeedsFv": P, "DrNotFree": P, "DeltaNeedsTrack": P,
        "ListedTwice": P, "InflowNotFree": P, "ProfilesOnly": P, "ExactGivenInflow": P,
        "GivenInflowNotFree": P, "InterpolationNeedsTable": P,
    },
    ("segflux_generic::riemann::RiemannError", "crates/generic/src/riemann.rs", "RiemannError"): {
        "BadState": P, "BadSr": P, "BadPoint": P, "Contact": NUM, "EnvelopeCrossing": NUM,
        "Flux": WRAPPED,
    },
}


def source_variants(path, enum):
    """The variant names of `pub enum <enum>` in a Rust source file (one per line at four
    spaces of indentation)."""
    text = (ROOT / path).read_text()
    m = re.search(rf"^pub enum {enum} \{{\n(.*?)^\}}", text, re.S | re.M)
    assert m, f"pub enum {enum} not found in {path}"
    return [v for v in re.findall(r"^    ([A-Z]\w*)\b", m.group(1), re.M)]


def test_the_mapping_covers_every_variant():
    cases = {}
    for enum, variant, exc in _native._error_cases():
        cases.setdefault(enum, {})[variant] = exc
    assert set(cases) == {k[0] for k in EXPECTED}
    for (enum, path, name), table in EXPECTED.items():
        in_source = source_variants(path, name)
        assert sorted(in_source) == sorted(table), (
            f"{enum}: the variants in {path} differ from the expected table: "
            f"{sorted(set(in_source) ^ set(table))}")
        assert sorted(cases[enum]) == sorted(table), (
            f"{enum}: _error_cases builds {sorted(cases[enum])}")
        for variant, cls in table.items():
            exc = cases[enum][variant]
            assert type(exc) is cls, f"{enum}::{variant} -> {type(exc).__name__}, not {cls.__name__}"
    notcov = cases["segflux_generic::Error"]["NotCovered"]
    assert notcov.psi_a_min == 0.02
    data = cases["segflux_fit::Error"]["Data"]
    assert (data.file, data.line, data.column) == ("x", 2, 3)
    columns = cases["segflux_fit::Error"]["Columns"]
    assert (columns.file, columns.row, columns.column) == ("x", 2, "phi")


# ---------------------------------------------------------------- version


def cargo_version(path):
    """The `version` of the [package] table of a Cargo.toml."""
    text = path.read_text()
    package = text[text.index("[package]"):]
    return re.search(r'^version = "([^"]+)"', package, re.M).group(1)


def test_version_is_the_cargo_package_version():
    assert segflux.__version__ == cargo_version(ROOT / "python" / "Cargo.toml")
    # The Python package and the CLI are released together.
    assert segflux.__version__ == cargo_version(ROOT / "Cargo.toml")
    from importlib.metadata import version
    assert version("segflux") == segflux.__version__
    assert re.fullmatch(r"\d+\.\d+\.\d+([-.+].*)?", segflux.__version__)


# ---------------------------------------------------------------- pickling


def bits(x):
    """A value as something whose equality is bit equality: floats by their bytes (NaN and
    -0.0 included), arrays by dtype, shape and bytes, containers and dataclasses by their
    parts."""
    import dataclasses
    import struct
    if isinstance(x, np.ndarray):
        return ("array", x.dtype.str, x.shape, x.tobytes())
    if isinstance(x, (float, np.floating)):
        return ("float", struct.pack("<d", float(x)))
    if isinstance(x, dict):
        return ("dict", tuple((k, bits(v)) for k, v in x.items()))
    if isinstance(x, (list, tuple)):
        return (type(x).__name__, tuple(bits(v) for v in x))
    if dataclasses.is_dataclass(x) and not isinstance(x, type):
        return (type(x).__name__, tuple((f.name, bits(getattr(x, f.name)))
                                         for f in dataclasses.fields(x)))
    return x


XI = np.linspace(0, 4, 9)[:, None]
PSI = np.linspace(0, 1, 11)[None, :]


def fingerprint(obj):
    """Every number an object answers with, as bits: two objects that agree here are the
    same solution."""
    if isinstance(obj, segflux.Flux):
        phi = np.linspace(0, 1, 33)
        return bits([obj.name, obj.family_name, obj.parameters, obj.analyse(),
                     [obj.f(phi, d) for d in (0, 1, 2)],
                     [obj.image_point(p) for p in (0.1, 0.5, 0.9)]])
    if isinstance(obj, segflux.Solution):
        return bits([obj.regime, obj.problem, obj.points, obj.quantities, obj.waves(),
                     obj.phi(XI, PSI), tuple(obj.profile(1.0, 17)), obj.xi_extent(),
                     obj.mass(1.5), fingerprint(obj.flux)])
    if isinstance(obj, segflux.Riemann):
        return bits([obj.left, obj.right, obj.sr, obj.waves, obj.phi(XI, 2 * PSI - 1)])
    if isinstance(obj, segflux.Track):
        return bits([obj.sr, obj.delta, obj.nodes, obj.xi_end, obj.interactions,
                     obj.mass_drift, obj.mass_inflow, obj.fronts_at_end, obj.groups,
                     obj.fronts, obj.events, obj.phi(XI * obj.xi_end / 4, PSI),
                     tuple(obj.profile(obj.xi_end)), obj.fronts_csv(), fingerprint(obj.flux)])
    return bits(obj)


def pickled_objects(tmp_path):
    cubic = segflux.Flux.family("cubic", gamma=0.9)
    formula = segflux.Flux.from_formula("phi*(1-phi)*(1-g*phi)^2", g=0.6)
    ron = tmp_path / "mine.ron"
    ron.write_text('(name: "mine", formula: "phi*(1-phi)*(1-g*phi)", '
                   'parameters: {"g": (default: 0.5, min: 0.0, max: 1.0)})')
    from_file = segflux.Flux.load(str(ron), g=0.7)
    table = tmp_path / "inflow.csv"
    table.write_text("psi,phi\n0,0.1\n0.3,0.2\n0.6,0.9\n1,0.7\n")
    out = {
        "flux": cubic,
        "formula flux": formula,
        "file flux": from_file,
        "graded": cubic.graded(psi_a=0.2, sr=0.5),
        "homogeneous": formula.homogeneous(phi0=0.4, sr=0.7),
        "pinched": cubic.graded(psi_a=0.03, sr=0.5),
        "riemann": cubic.riemann(0.9, 0.1, 0.5),
        "track graded": cubic.track(sr=0.5, delta=1 / 64, xi_end=3, psi_a=0.5),
        "track layers": cubic.track(sr=0.5, delta=1 / 32, xi_end=2,
                                    layers=[(0.3, 0.8), (0.7, 0.1), (1.0, 0.5)]),
        "track formula": cubic.track(sr=0.5, delta=1 / 32, xi_end=2, formula="0.5+0.4*cos(3*psi)"),
        "track table": from_file.track(sr=0.5, delta=1 / 32, xi_end=2, inflow=table),
        "simulation": segflux.simulate(cubic, sr=0.5, cells=50, xi_end=1.0, psi_a=0.5),
        "fit": segflux.fit("cubic", "gamma,sr", observables={"B.xi": 0.17, "C.xi": 0.53},
                           psi_a=0.374),
    }
    return out


def test_everything_pickles_bit_for_bit(tmp_path):
    objects = pickled_objects(tmp_path)
    for name, obj in objects.items():
        for protocol in (2, pickle.HIGHEST_PROTOCOL):
            back = pickle.loads(pickle.dumps(obj, protocol=protocol))
            assert type(back) is type(obj), name
            assert fingerprint(back) == fingerprint(obj), name
    # The file is not needed to unpickle a flux or a track read from one.
    blob = pickle.dumps([objects["file flux"], objects["track table"]])
    (tmp_path / "mine.ron").unlink()
    (tmp_path / "inflow.csv").unlink()
    flux, track = pickle.loads(blob)
    assert fingerprint(flux) == fingerprint(objects["file flux"])
    assert fingerprint(track) == fingerprint(objects["track table"])
    import copy
    assert fingerprint(copy.deepcopy(objects["graded"])) == fingerprint(objects["graded"])


def _solve_in_a_worker(flux, psi_a):
    """Runs in another process: a solution and its fingerprint there."""
    sol = flux.graded(psi_a=psi_a, sr=0.5)
    return sol, fingerprint(sol)


def test_solutions_cross_process_boundaries():
    # What multiprocessing, joblib and Dask do: the flux goes to a fresh interpreter, the
    # solution comes back; both sides see the same numbers.
    import concurrent.futures
    import multiprocessing
    cubic = segflux.Flux.family("cubic", gamma=0.9)
    ctx = multiprocessing.get_context("spawn")
    with concurrent.futures.ProcessPoolExecutor(max_workers=1, mp_context=ctx) as pool:
        sol, there = pool.submit(_solve_in_a_worker, cubic, 0.2).result(timeout=120)
    here = cubic.graded(psi_a=0.2, sr=0.5)
    assert fingerprint(sol) == there == fingerprint(here)


# ---------------------------------------------------------------- scalars, NaN, broadcasting


@pytest.fixture(scope="module")
def evaluators():
    cubic = segflux.Flux.family("cubic", gamma=0.9)
    sol = cubic.graded(psi_a=0.2, sr=0.5)
    rp = cubic.riemann(0.2, 0.8, 0.5)
    tr = cubic.track(sr=0.5, delta=1 / 64, xi_end=3, psi_a=0.5)
    # name -> (function, valid arguments, one argument list that must raise)
    return cubic, {
        "Flux.f": (cubic.f, (0.3,), (1.5,)),
        "Flux.f'": (lambda p: cubic.f(p, derivative=1), (0.3,), (-0.5,)),
        "Solution.phi": (sol.phi, (1.0, 0.3), (1.0, 1.5)),
        "Solution.mass": (sol.mass, (1.0,), (-1.0,)),
        "Riemann.phi": (rp.phi, (1.0, -0.1), (-1.0, 0.5)),
        "Track.phi": (tr.phi, (1.0, 0.3), (4.0, 0.5)),
        "Track.mass": (tr.mass, (1.0,), (4.0,)),
        "Flux.image_point": (cubic.image_point, (0.5,), (1.5,)),
    }


def test_scalars_give_python_floats(evaluators):
    _, table = evaluators
    for name, (fn, args, _) in table.items():
        for conv in (float, np.float64, np.asarray, int):
            a = [conv(x) if conv is not int else x for x in args]
            v = fn(*a)
            assert type(v) is float, (name, conv, type(v))
        # A 1-element array stays an array.
        v = fn(*[np.array([x]) for x in args])
        assert isinstance(v, np.ndarray) and v.shape == (1,), name
        assert v[0] == fn(*args)


def test_nan_propagates_and_other_bad_values_raise(evaluators):
    _, table = evaluators
    for name, (fn, args, bad) in table.items():
        # NaN in any argument: NaN there, the other values unchanged.
        for k in range(len(args)):
            a = [np.array([x, x]) for x in args]
            a[k] = np.array([args[k], np.nan])
            out = fn(*a)
            assert np.isnan(out[1]) and out[0] == fn(*args), (name, k)
            s = list(args)
            s[k] = float("nan")
            assert np.isnan(fn(*s)), name
        # All NaN: no evaluation at all.
        assert np.isnan(fn(*[np.full(3, np.nan) for _ in args])).all(), name
        # Infinite and out-of-range values raise, also next to a NaN.
        with pytest.raises(segflux.ParameterError):
            fn(*bad)
        with pytest.raises(segflux.ParameterError):
            fn(*[np.array([b, np.nan]) for b in bad])
        with pytest.raises(segflux.ParameterError):
            fn(*[np.inf] * len(args))
        with pytest.raises(segflux.ParameterError):
            fn(*[["not", "numbers"]] * len(args))


def test_pointwise_functions_broadcast(evaluators):
    _, table = evaluators
    for name, (fn, args, _) in table.items():
        if len(args) == 1:
            x = np.linspace(0.1, 0.9, 12).reshape(3, 4) * (1 if "mass" not in name else 3)
            out = fn(x)
            assert out.shape == (3, 4) and out.dtype == np.float64, name
            # (A scalar image point that does not exist is None, NaN in an array.)
            each = np.array([[np.nan if fn(v) is None else fn(v) for v in row] for row in x])
            assert np.array_equal(out, each, equal_nan=True), name
            assert np.array_equal(fn(x.T), out.T, equal_nan=True), name  # strided input
        else:
            a = np.linspace(0.1, 2.0, 3)[:, None]
            b = np.linspace(-0.2 if "Riemann" in name else 0.0, 1.0, 4)[None, :]
            out = fn(a, b)
            assert out.shape == (3, 4), name
            assert np.array_equal(out, np.array([[fn(x, y) for y in b[0]] for x in a[:, 0]]))
            with pytest.raises(segflux.ParameterError):
                fn(np.ones(3), np.ones(4))


def test_vectorised_image_points_are_the_closed_form(evaluators):
    # (3.7): the cubic's image point is ((1 + g)/g - phi)/2, in [0, 1] from phi_D = (1-g)/g
    # (3.9) up; below phi_D there is none (NaN in an array, None for a scalar).
    cubic, _ = evaluators
    g = 0.9
    phi = np.linspace(0, 1, 41)
    got = cubic.image_point(phi)
    want = ((1 + g) / g - phi) / 2
    above = phi > (1 - g) / g + 1e-9
    assert np.allclose(got[above], want[above], rtol=0, atol=1e-12)
    assert np.isnan(got[phi < (1 - g) / g - 1e-9]).all()
    for p, v in zip(phi, got):
        s = cubic.image_point(p)
        assert (s is None and np.isnan(v)) or s == v


# ---------------------------------------------------------------- one profile type


def test_one_profile_type_across_engines():
    cubic = segflux.Flux.family("cubic", gamma=0.9)
    sol = cubic.graded(psi_a=0.5, sr=0.5)
    tr = cubic.track(sr=0.5, delta=1 / 64, xi_end=2, psi_a=0.5)
    sim = segflux.simulate(cubic, sr=0.5, cells=80, xi_end=2.0, psi_a=0.5)
    exact, pieces, cells = sol.profile(2.0, 41), tr.profile(2.0), sim.profile
    for p, kind in [(exact, "samples"), (pieces, "pieces"), (cells, "cells")]:
        assert type(p) is segflux.Profile and p.kind == kind
        assert p.xi == 2.0
        n = len(p.phi)
        for name in ("psi", "phi", "psi_lo", "psi_hi"):
            a = getattr(p, name)
            assert a.shape == (n,) and a.dtype == np.float64, (kind, name)
        assert np.all(p.psi_lo <= p.psi) and np.all(p.psi <= p.psi_hi)
        assert np.all((p.phi >= 0) & (p.phi <= 1))
        assert pickle.loads(pickle.dumps(p)) == p
    # Samples are the exact values at their depths.
    assert np.array_equal(exact.phi, sol.phi(2.0, exact.psi))
    assert np.array_equal(exact.psi_lo, exact.psi) and np.array_equal(exact.psi_hi, exact.psi)
    # Pieces and cells tile [0, 1]; their integrals are the masses each engine reports.
    for p, mass in [(pieces, tr.mass(2.0)), (cells, sim.mass)]:
        assert p.psi_lo[0] == 0.0 and p.psi_hi[-1] == 1.0
        assert np.array_equal(p.psi_lo[1:], p.psi_hi[:-1])
        assert np.sum(p.phi * (p.psi_hi - p.psi_lo)) == pytest.approx(mass, abs=1e-13)
    assert np.allclose(cells.psi, 0.5 * (cells.psi_lo + cells.psi_hi), rtol=0, atol=1e-15)
    assert np.array_equal(tr.cell_averages(2.0, sim.psi_edges),
                          tr.cell_averages(2.0, np.append(cells.psi_lo, 1.0)))
    # The tuples of before still unpack.
    psi, phi = sol.profile(2.0, 41)
    assert np.array_equal(psi, exact.psi) and np.array_equal(phi, exact.phi)
    lo, hi, phi = tr.profile(2.0)
    assert np.array_equal(lo, pieces.psi_lo) and np.array_equal(phi, pieces.phi)
    psi, phi = sim.profile
    assert np.array_equal(psi, sim.psi) and np.array_equal(phi, sim.phi)


# ---------------------------------------------------------------- messages


def test_a_station_below_the_inflow_says_what_is_allowed():
    sol = segflux.Flux.family("cubic", gamma=0.9).graded(psi_a=0.5, sr=0.5)
    assert sol.phi(0.0, 0.25) == 0.0  # xi = 0, the inflow, is a station
    for call in (lambda: sol.phi(-1.0, 0.5), lambda: sol.mass(-1.0),
                 lambda: sol.profile(-1.0)):
        with pytest.raises(segflux.ParameterError, match=r"^xi = -1 must be finite and >= 0$"):
            call()
    with pytest.raises(segflux.ParameterError, match=r"^xi = inf must be finite and >= 0$"):
        sol.phi(np.inf, 0.5)


def test_a_misspelt_free_name_is_reported_before_a_missing_sr():
    obs = {"B.xi": 0.17, "C.xi": 0.53}
    with pytest.raises(segflux.ParameterError) as e:
        segflux.fit("cubic", ["gama"], observables=obs, psi_a=0.374)
    assert str(e.value).startswith("`gama` is not a parameter of family `cubic`")
    assert "gamma, sr, dr, psi_a" in str(e.value)
    with pytest.raises(segflux.ParameterError) as e:
        segflux.fit("cubic", ["gama"], observables={"E.xi": 1.0}, phi0=0.5)
    assert "gamma, sr, dr, phi0" in str(e.value)
    # With the names right, the missing sr is what is reported.
    with pytest.raises(segflux.ParameterError, match="sr is required"):
        segflux.fit("cubic", ["gamma"], observables=obs, psi_a=0.374)
