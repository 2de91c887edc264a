//! The piecewise-linear flux F_delta and its exact Riemann problems.
//!
//! # The node set
//! Uniform nodes phi_k = k / N, k = 0..N, with N = ceil(1 / delta), so the spacing is at most
//! delta. F_delta interpolates F linearly between nodes. Uniform nodes keep every state an
//! exact small integer (no state drifts off the node set by rounding), and F_delta - F is
//! O(delta^2 max|F''|), below the O(delta) error of the projected inflow that dominates the
//! L1 error of front tracking (Holden & Risebro, ch. 2). Refining where |F''| is large
//! would shrink the flux error only, which does not dominate; it is left out.
//!
//! # The Riemann problem of F_delta
//! With g = -S_r F_delta, states A (left, lower psi) and B (node indices): for A < B the
//! lower convex envelope of the nodes (phi_k, g_k), A <= k <= B; for A > B the upper
//! concave envelope. Each envelope edge is one front, moving at its chord slope, the
//! Rankine-Hugoniot speed (4.9) of F_delta; fronts come out in increasing order of speed. An
//! edge over one node interval is a rarefaction step (a fan of F_delta is a staircase of such
//! fronts); an edge over several is a shock of F_delta.

/// F_delta on uniform nodes: g_k = -S_r F(k / N).
#[derive(Debug, Clone)]
pub struct FluxDelta {
    n: u32,
    g: Vec<f64>,
}

/// One front of a Riemann solution: state indices and speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RiemannFront {
    /// Node index of the state below (lower psi).
    pub below: u32,
    /// Node index of the state above.
    pub above: u32,
    /// d(psi)/d(xi).
    pub speed: f64,
}

impl FluxDelta {
    /// Nodes k / n for k = 0..=n, values g_k = -S_r F(k / n). F(0) = F(1) = 0 by (2.13)
    /// (the flux is validated before): the end values are set to exactly 0 so that the
    /// walls' standing shock 1 | 0 has speed exactly 0.
    pub fn new<F: segflux_generic::Flux + ?Sized>(flux: &F, sr: f64, n: u32) -> Self {
        let mut g: Vec<f64> = (0..=n).map(|k| -sr * flux.f(k as f64 / n as f64)).collect();
        g[0] = 0.0;
        g[n as usize] = 0.0;
        FluxDelta { n, g }
    }

    /// Number of node intervals N.
    pub fn intervals(&self) -> u32 {
        self.n
    }

    /// phi of node k.
    pub fn phi(&self, k: u32) -> f64 {
        k as f64 / self.n as f64
    }

    /// g = -S_r F_delta at node k.
    pub fn g(&self, k: u32) -> f64 {
        self.g[k as usize]
    }

    /// Speed of the front joining nodes i and j, (4.9) for F_delta.
    pub fn speed(&self, i: u32, j: u32) -> f64 {
        (self.g(j) - self.g(i)) * self.n as f64 / (j as f64 - i as f64)
    }

    /// The exact entropy solution of the Riemann problem (left below, right above) of
    /// F_delta, appended to `out` in increasing order of speed; `hull` is scratch space.
    pub fn riemann(&self, left: u32, right: u32, out: &mut Vec<RiemannFront>, hull: &mut Vec<u32>) {
        if left == right {
            return;
        }
        if left.abs_diff(right) == 1 {
            out.push(RiemannFront {
                below: left,
                above: right,
                speed: self.speed(left, right),
            });
            return;
        }
        // sigma = +1: lower convex hull of (k, g_k); sigma = -1: lower hull of (k, -g_k)
        // (the upper concave hull of g). Node spacing is uniform, so k can stand for phi.
        let sigma = if left < right { 1.0 } else { -1.0 };
        let (lo, hi) = (left.min(right), left.max(right));
        hull.clear();
        for k in lo..=hi {
            let yk = sigma * self.g(k);
            while hull.len() >= 2 {
                let a = hull[hull.len() - 2];
                let b = hull[hull.len() - 1];
                let (ya, yb) = (sigma * self.g(a), sigma * self.g(b));
                // Keep b only for a strict counter-clockwise turn a -> b -> k.
                let cross = (b - a) as f64 * (yk - ya) - (yb - ya) * (k - a) as f64;
                if cross <= 0.0 {
                    hull.pop();
                } else {
                    break;
                }
            }
            hull.push(k);
        }
        if sigma > 0.0 {
            for w in hull.windows(2) {
                out.push(RiemannFront {
                    below: w[0],
                    above: w[1],
                    speed: self.speed(w[0], w[1]),
                });
            }
        } else {
            for w in hull.windows(2).rev() {
                out.push(RiemannFront {
                    below: w[1],
                    above: w[0],
                    speed: self.speed(w[0], w[1]),
                });
            }
        }
    }
}
