"""A parameter study and a batch of fits on a Dask cluster (``dask.distributed``).

The regime map of the graded problem over gamma and psi_A (figure 11 of Gajjar & Gray
2014) is split by gamma into one task per row, each a `segflux.sweep` on one core of a
worker; the rows come back pickled and are joined into the sweep one machine would have
made, case for case. A batch of "experiments" (the key points xi_B and xi_C of section 6.3
at several gamma) is fitted one task per experiment; the fluxes go to the workers and the
fit results and solutions come back pickled. Needs ``pip install "dask[distributed]"``:

    python examples/dask_sweep.py                           # a LocalCluster on this machine
    python examples/dask_sweep.py tcp://scheduler:8786      # an existing cluster
"""

import sys

import numpy as np

import segflux

# The study: the graded problem of section 6 for the cubic flux (3.4).
FAMILY = "cubic"
GAMMA = (0.0, 1.0, 11)
PSI_A = (0.05, 0.95, 10)
SR = 0.5
# The experiments: section 6.3's psi_A, and the gamma and S_r they were made with.
EXPERIMENT_PSI_A = 0.374
EXPERIMENT_SR = 0.5
EXPERIMENT_GAMMA = (0.3, 0.5, 0.7, 0.9)


def sweep_row(family, gamma, psi_a_axis, sr):
    """One row of the regime map: every psi_A at one gamma, on one core."""
    return segflux.sweep(family, {"psi_a": psi_a_axis}, sr=sr, gamma=gamma, threads=1)


def distributed_sweep(client, family=FAMILY, gamma_axis=GAMMA, psi_a_axis=PSI_A, sr=SR):
    """The sweep over gamma x psi_A with one task per gamma: the same cases as
    ``segflux.sweep(family, {"gamma": gamma_axis, "psi_a": psi_a_axis}, sr=sr)``."""
    # The gammas the whole grid is solved at are the library's axis values (the ends
    # exact): the coordinates of a one-axis sweep over gamma, at one solve per gamma.
    gammas = segflux.sweep(family, {"gamma": gamma_axis}, psi_a=psi_a_axis[0], sr=sr).coords["gamma"]
    futures = client.map(sweep_row, [family] * len(gammas), gammas.tolist(),
                         [psi_a_axis] * len(gammas), [sr] * len(gammas))
    rows = client.gather(futures)
    # Row k holds the cases at the k-th gamma, in psi_A order: stacked, they are the cases
    # of the whole grid in its order (gamma slowest).
    first = rows[0]
    names = {n for row in rows for n in row.columns()}
    columns = {n: np.concatenate([row.array(n).ravel() for row in rows]) for n in names}
    columns["gamma"] = np.repeat(gammas, len(first))
    lo, hi, n = gamma_axis
    return segflux.Sweep(
        flux={"family": first.flux["family"], "parameters": {}},
        problem=first.problem,
        axes=[{"name": "gamma", "lo": float(lo), "hi": float(hi), "n": int(n)}, *first.axes],
        coords={"gamma": gammas, **first.coords},
        columns=columns,
    )


def experiment(flux, psi_a, sr):
    """The key points an experiment measured: xi_B and xi_C of the graded solution, and the
    solution itself (it travels back pickled)."""
    sol = flux.graded(psi_a=psi_a, sr=sr)
    return {"B.xi": sol.points["B"][0], "C.xi": sol.points["C"][0]}, sol


def fit_experiment(observables, psi_a):
    """gamma and S_r from xi_B and xi_C, as section 6.3 does."""
    return segflux.fit(FAMILY, ["gamma", "sr"], observables=observables, psi_a=psi_a,
                       intervals=False)


def distributed_fits(client, gammas=EXPERIMENT_GAMMA, psi_a=EXPERIMENT_PSI_A, sr=EXPERIMENT_SR):
    """Make the experiments and fit them, one task each: [(solution, fit result)]."""
    fluxes = [segflux.Flux.family(FAMILY, gamma=g) for g in gammas]
    made = client.gather(client.map(experiment, fluxes, [psi_a] * len(fluxes), [sr] * len(fluxes)))
    fits = client.gather(client.map(fit_experiment, [obs for obs, _ in made], [psi_a] * len(made)))
    return [(sol, fit) for (_, sol), fit in zip(made, fits)]


def main(address=None):
    from dask.distributed import Client, LocalCluster

    if address is None:
        cluster = LocalCluster(n_workers=2, threads_per_worker=1)
        client = Client(cluster)
    else:
        cluster, client = None, Client(address)
    try:
        study = distributed_sweep(client)
        fits = distributed_fits(client)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    regimes, counts = np.unique(study["regime"].astype(str), return_counts=True)
    print(f"{study}: " + ", ".join(f"{r} {c}" for r, c in zip(regimes, counts)))
    for (sol, fit), g in zip(fits, EXPERIMENT_GAMMA):
        print(f"gamma = {g}: {sol.regime}, fitted gamma = {fit.best['gamma']:.9f}, "
              f"S_r = {fit.best['sr']:.9f}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else None)
