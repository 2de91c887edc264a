"""examples/dask_sweep.py on a LocalCluster of two worker processes: the distributed sweep
and fits (fluxes, solutions, sweeps and fit results pickled between processes) equal the
same work done serially in this process."""

import importlib
import pathlib
import pickle
import sys

import numpy as np
import pytest

import segflux

distributed = pytest.importorskip("dask.distributed")

EXAMPLES = pathlib.Path(__file__).resolve().parents[1] / "examples"


@pytest.fixture(scope="module")
def example():
    sys.path.insert(0, str(EXAMPLES))
    try:
        yield importlib.import_module("dask_sweep")
    finally:
        sys.path.remove(str(EXAMPLES))


@pytest.fixture(scope="module")
def client(example):
    # Worker processes, so that every argument and result crosses a process boundary
    # pickled; they import the example by name, from PYTHONPATH.
    env = {"PYTHONPATH": str(EXAMPLES)}
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None, env=env) as cluster:
        with distributed.Client(cluster) as c:
            yield c


def test_the_distributed_sweep_is_the_serial_one(example, client):
    got = example.distributed_sweep(client)
    want = segflux.sweep(example.FAMILY, {"gamma": example.GAMMA, "psi_a": example.PSI_A}, sr=example.SR)
    assert got == want  # every case, bit for bit
    assert got.shape == want.shape == (11, 10)
    assert np.array_equal(got["xi_f"], want["xi_f"], equal_nan=True)
    assert set(want["regime"].ravel()) == {"convex", "non-convex", "non-convex-semi-shock",
                                           "non-convex-pinched"}


def test_the_distributed_fits_are_the_serial_ones_and_recover_gamma(example, client):
    got = example.distributed_fits(client)
    assert len(got) == len(example.EXPERIMENT_GAMMA)
    for (sol, fit), gamma in zip(got, example.EXPERIMENT_GAMMA):
        flux = segflux.Flux.family(example.FAMILY, gamma=gamma)
        obs, here = example.experiment(flux, example.EXPERIMENT_PSI_A, example.EXPERIMENT_SR)
        assert sol.regime == here.regime and sol.points == here.points
        assert pickle.dumps(sol) == pickle.dumps(here)
        serial = example.fit_experiment(obs, example.EXPERIMENT_PSI_A)
        assert fit.best == serial.best and fit.chi2 == serial.chi2
        assert np.array_equal(fit.fitted, serial.fitted)
        # Two data, two parameters: the fit returns the gamma and S_r the data were made with.
        assert abs(fit.best["gamma"] - gamma) < 1e-6
        assert abs(fit.best["sr"] - example.EXPERIMENT_SR) < 1e-6
