"""Figure 10(c) of Gajjar & Gray (2014): the normally graded inflow problem for the cubic
flux (3.4) with gamma = 0.9, psi_A = 0.2, S_r = 0.5 (regime non-convex-semi-shock), as the
concentration field with its waves and key points. Needs matplotlib:

    pip install matplotlib && python examples/figure_10c.py [out.png]
"""

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import segflux

flux = segflux.Flux.family("cubic", gamma=0.9)
sol = flux.graded(psi_a=0.2, sr=0.5)
assert sol.regime == "non-convex-semi-shock"

xi = np.linspace(0, sol.xi_extent(), 400)
psi = np.linspace(0, 1, 300)
phi = sol.phi(xi[None, :], psi[:, None])  # broadcast: a 300 x 400 field

fig, ax = plt.subplots(figsize=(6, 3.2))
im = ax.pcolormesh(xi, psi, phi, cmap="Greys_r", vmin=0, vmax=1, shading="auto")
for w in sol.waves():
    ok = np.isfinite(w.xi)
    ax.plot(w.xi[ok], w.psi[ok], "r-" if w.kind != "fan-edge" else "r--", lw=1)
for name, (x, p) in sol.points.items():
    if np.isfinite(x):
        ax.plot(x, p, "o", color="tab:red", ms=3)
        ax.annotate(name, (x, p), textcoords="offset points", xytext=(4, 4), color="tab:red")
ax.set_xlabel(r"$\xi$")
ax.set_ylabel(r"$\psi$")
ax.set_title(r"figure 10(c). cubic $\gamma = 0.9$, $\psi_A = 0.2$, $S_r = 0.5$")
fig.colorbar(im, ax=ax, label=r"$\phi$")
fig.tight_layout()
fig.savefig(sys.argv[1] if len(sys.argv) > 1 else "figure_10c.png", dpi=150)
