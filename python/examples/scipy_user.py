"""A researcher's session with segflux, written as a numpy/scipy user writes Python: pickled
solutions, ValueError for bad input, numpydoc help, a sweep spread over processes with
joblib, a measured inflow from CSV, and a fit drawn with matplotlib and saved as PNG.

    pip install joblib matplotlib && python examples/scipy_user.py [OUT_DIR]

Writes OUT_DIR/fit.png (the current directory by default) and prints what it found.
"""

import contextlib
import io
import pathlib
import pickle
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from joblib import Parallel, delayed

import segflux

out_dir = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")
data = pathlib.Path(__file__).resolve().parents[2] / "data"
print("segflux", segflux.__version__)

# A solution pickles: the copy evaluates bit for bit as the original.
flux = segflux.Flux.family("cubic", gamma=0.9)
sol = flux.graded(psi_a=0.2, sr=0.5)
copy = pickle.loads(pickle.dumps(sol))
xi, psi = np.meshgrid(np.linspace(0, sol.xi_extent(), 60), np.linspace(0, 1, 40))
assert np.array_equal(copy.phi(xi, psi), sol.phi(xi, psi))
assert copy.regime == sol.regime == "non-convex-semi-shock" and copy.points == sol.points
print("pickled and restored:", copy.regime, "xi_F =", copy.points["F"][0])

# Bad input is a ValueError with a message that says what is wrong.
try:
    flux.graded(psi_a=1.5, sr=0.5)
except ValueError as e:
    print("refused:", e)
else:
    raise AssertionError("psi_a = 1.5 was accepted")

# help() shows the numpydoc sections.
with contextlib.redirect_stdout(io.StringIO()) as text:
    help(segflux.Flux.graded)
assert "Parameters\n" in text.getvalue() and "Returns\n" in text.getvalue()
assert "psi_a : float" in text.getvalue()


# A regime map over gamma and psi_A (figure 11), one joblib task per gamma, in two
# processes: each task's Sweep comes back pickled.
def row(gamma):
    return segflux.sweep("cubic", {"psi_a": (0.05, 0.95, 10)}, sr=0.5, gamma=gamma, threads=1)


gammas = np.linspace(0, 1, 11)
rows = Parallel(n_jobs=2)(delayed(row)(g) for g in gammas)
assert rows == [row(g) for g in gammas]
regimes = np.array([r["regime"] for r in rows])
assert regimes.shape == (11, 10)
for g, r in zip(gammas, regimes):
    print(f"gamma = {g:.1f}: " + " ".join(x[:12].ljust(12) for x in r[::3]))
# Each case is a graded solve: the last row's last case, by hand.
by_hand = segflux.Flux.family("cubic", gamma=1.0).graded(psi_a=0.95, sr=0.5)
assert rows[-1].cases[-1]["regime"] == by_hand.regime
assert rows[-1]["xi_f"][-1] == by_hand.points["F"][0]

# A measured inflow, phi(psi) in a CSV file, tracked downstream.
table = out_dir / "measured.csv"
table.write_text("psi,phi\n0.0,0.9\n0.25,0.8\n0.5,0.6\n0.75,0.3\n1.0,0.1\n")
samples = np.loadtxt(table, delimiter=",", skiprows=1)
track = flux.track(sr=0.5, delta=0.01, xi_end=2.0, inflow=table)
# Read linearly between samples, its mass is the trapezoid rule over them (0.55), and the
# tracking conserves it.
mass = float(np.sum(np.diff(samples[:, 0]) * (samples[1:, 1] + samples[:-1, 1]) / 2))
assert abs(track.mass_inflow - mass) < 1e-12 and abs(track.mass_drift) < 1e-12
print(f"tracked the measured inflow: {track.interactions} interactions, mass {track.mass(2.0):.12f}")

# A fit of gamma and S_r to measured profiles, drawn with error bars, the fitted model and the
# residuals per station.
with open(data / "cubic_profiles.csv") as f:  # its first lines are "# " comments
    profiles = np.genfromtxt((line for line in f if not line.startswith("#")), delimiter=",",
                             names=True)
fit = segflux.fit("cubic", ["gamma", "sr"], profiles=data / "cubic_profiles.csv", psi_a=0.5, sr=1)
gamma, sr = fit.parameters["gamma"], fit.parameters["sr"]
lo, hi = gamma.interval
assert lo < gamma.value < hi and abs(gamma.value - 0.779766) < 1e-5
model = segflux.Flux.family("cubic", gamma=gamma.value).graded(psi_a=0.5, sr=sr.value)
stations = np.unique(profiles["xi"])
fig, axes = plt.subplots(2, len(stations), figsize=(3 * len(stations), 5), sharey="row",
                         gridspec_kw={"height_ratios": [3, 1]}, squeeze=False)
for k, station in enumerate(stations):
    at = profiles["xi"] == station
    top, bottom = axes[0, k], axes[1, k]
    top.errorbar(profiles["psi"][at], profiles["phi"][at], yerr=profiles["sigma"][at], fmt="o",
                 ms=3, color="k", label="data")
    p = model.profile(station, 201)
    top.plot(p.psi, p.phi, "r-", label=rf"fit: $\gamma$ = {gamma.value:.3f}, $S_r$ = {sr.value:.3f}")
    top.set_title(rf"$\xi$ = {station:g}")
    residual = (profiles["phi"][at] - fit.fitted[at]) / profiles["sigma"][at]
    bottom.axhline(0, color="0.6", lw=0.8)
    bottom.plot(profiles["psi"][at], residual, "k.", ms=4)
    bottom.set_xlabel(r"$\psi$")
axes[0, 0].set_ylabel(r"$\phi$")
axes[1, 0].set_ylabel(r"residual / $\sigma$")
axes[0, min(1, len(stations) - 1)].legend(loc="lower right", fontsize=8)
fig.tight_layout()
figure = out_dir / "fit.png"
fig.savefig(figure, dpi=150)
print(f"gamma = {gamma.value:.6f} in ({lo:.6f}, {hi:.6f}), S_r = {sr.value:.6f}, "
      f"chi2 = {fit.chi2:.3f} "
      f"for {fit.dof} degrees of freedom; figure {figure}")
