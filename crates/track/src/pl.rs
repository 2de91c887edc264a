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
    /// `next_vertex[0][k]`: the first node >= k that can be a vertex of a lower convex hull
    /// (second difference g_(j-1) - 2 g_j + g_(j+1) >= 0, or an end node); `[1]` the same
    /// for upper concave hulls (<= 0). A node with the wrong sign lies strictly on the far
    /// side of the chord of its neighbours, so no hull over an interval containing both
    /// neighbours has it as a vertex: the hull scan skips it.
    next_vertex: [Vec<u32>; 2],
    /// `run_end[side][k]` for a node k eligible on that side: the last node of the run of
    /// consecutive eligible nodes from k. Inside a run every interior second difference has
    /// the hull's sign, so the run's nodes are in convex position (a convex chain).
    run_end: [Vec<u32>; 2],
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
        let m = n as usize;
        let mut next_vertex = [vec![n; m + 1], vec![n; m + 1]];
        let mut run_end = [vec![n; m + 1], vec![n; m + 1]];
        for (side, sign) in [(0usize, 1.0), (1usize, -1.0)] {
            let nv = &mut next_vertex[side];
            let re = &mut run_end[side];
            for k in (0..=m).rev() {
                let eligible = k == 0 || k == m || sign * (g[k - 1] - 2.0 * g[k] + g[k + 1]) >= 0.0;
                nv[k] = if eligible {
                    k as u32
                } else if k < m {
                    nv[k + 1]
                } else {
                    n
                };
                re[k] = if eligible && k < m && nv[k + 1] == k as u32 + 1 {
                    re[k + 1]
                } else {
                    k as u32
                };
            }
        }
        FluxDelta {
            n,
            g,
            next_vertex,
            run_end,
        }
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
        let side = if sigma > 0.0 { 0 } else { 1 };
        let (next, run_end) = (&self.next_vertex[side], &self.run_end[side]);
        let y = |k: u32| sigma * self.g(k);
        // > 0 for a strict counter-clockwise turn a -> b -> c (a < b < c).
        let cross = |a: u32, b: u32, c: u32| {
            let ya = y(a);
            (b - a) as f64 * (y(c) - ya) - (y(b) - ya) * (c - a) as f64
        };
        // The monotone chain's step: keep the top only for a strict turn.
        let push = |hull: &mut Vec<u32>, k: u32| {
            while hull.len() >= 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], k) <= 0.0 {
                hull.pop();
            }
            hull.push(k);
        };
        // The vertex of the chain `hull` (the strict lower hull so far) where the lower
        // tangent from r, right of all of it, touches: the last vertex the chain step would
        // keep, found by bisection (the chain is convex, so the turns p_(i-1) -> p_i -> r are
        // counter-clockwise for a prefix of i).
        let tangent = |hull: &[u32], r: u32| -> u32 {
            let (mut a, mut b) = (0, hull.len() - 1);
            while a < b {
                let m = (a + b).div_ceil(2);
                if cross(hull[m - 1], hull[m], r) > 0.0 {
                    a = m;
                } else {
                    b = m - 1;
                }
            }
            hull[a]
        };
        // The candidates (the ends and the eligible nodes) come in runs of consecutive
        // eligible nodes, each a convex chain. Of a run merged into the hull so far, the
        // nodes on the new hull are a suffix (if r_j is on it, the edge r_j r_(j+1)
        // supports both the run and the earlier nodes, so r_(j+1) is too): its first node
        // is found by bisection, r_j being on the hull iff the tangent from the earlier
        // nodes to r_j turns counter-clockwise (or straight) into r_j r_(j+1). The nodes
        // before it would be pushed and popped by the plain scan; here they are never
        // touched, so a Riemann problem costs O(log^2 N) per run plus its output.
        let mut k = lo;
        loop {
            let e = if next[k as usize] == k {
                run_end[k as usize].min(hi)
            } else {
                k // an end of the interval that is not eligible itself
            };
            let mut first = k;
            if !hull.is_empty() {
                let mut last = e; // the run's last node is on the hull
                while first < last {
                    let j = first + (last - first) / 2;
                    if cross(tangent(hull, j), j, j + 1) >= 0.0 {
                        last = j;
                    } else {
                        first = j + 1;
                    }
                }
            }
            for j in first..=e {
                push(hull, j);
            }
            if e >= hi {
                break;
            }
            // The next candidate: interior nodes of the wrong convexity are skipped.
            k = next[(e + 1) as usize].min(hi);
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The plain monotone chain over every node (no skipping), as the reference.
    fn plain(fd: &FluxDelta, left: u32, right: u32) -> Vec<(u32, u32)> {
        let sigma = if left < right { 1.0 } else { -1.0 };
        let (lo, hi) = (left.min(right), left.max(right));
        let mut hull: Vec<u32> = Vec::new();
        for k in lo..=hi {
            let yk = sigma * fd.g(k);
            while hull.len() >= 2 {
                let (a, b) = (hull[hull.len() - 2], hull[hull.len() - 1]);
                let (ya, yb) = (sigma * fd.g(a), sigma * fd.g(b));
                if (b - a) as f64 * (yk - ya) - (yb - ya) * (k - a) as f64 <= 0.0 {
                    hull.pop();
                } else {
                    break;
                }
            }
            hull.push(k);
        }
        let mut e: Vec<(u32, u32)> = hull.windows(2).map(|w| (w[0], w[1])).collect();
        if sigma < 0.0 {
            e = e.into_iter().rev().map(|(a, b)| (b, a)).collect();
        }
        e
    }

    #[test]
    fn skipping_nodes_gives_the_plain_hull() {
        let flux = segflux_generic::load_flux("two-inflection", &[]).unwrap();
        let wavy = segflux_generic::FnFlux {
            f: |p: f64| p * (1.0 - p) * (1.0 + 0.3 * (2.0 * std::f64::consts::PI * p).sin()),
            df: |_| 0.0,
            d2f: |_| 0.0,
            name: "wavy".into(),
        };
        // Node values with no smoothness at all (a hash of phi): runs of every length and
        // convexity, so the run bisection meets every case of the plain scan.
        let rough = segflux_generic::FnFlux {
            f: |p: f64| {
                let h = ((p * 12345.678).sin() * 43758.5453).rem_euclid(1.0);
                p * (1.0 - p) * (0.2 + h)
            },
            df: |_| 0.0,
            d2f: |_| 0.0,
            name: "rough".into(),
        };
        let cubic = segflux_generic::load_flux("cubic", &["gamma=0.9".to_string()]).unwrap();
        for fd in [
            FluxDelta::new(&flux, 1.0, 60),
            FluxDelta::new(&wavy, 0.7, 60),
            FluxDelta::new(&rough, 1.0, 90),
            FluxDelta::new(&cubic, 0.5, 300),
        ] {
            let (mut out, mut hull) = (Vec::new(), Vec::new());
            let n = fd.intervals();
            for l in 0..=n {
                for r in 0..=n {
                    out.clear();
                    fd.riemann(l, r, &mut out, &mut hull);
                    let got: Vec<(u32, u32)> = out.iter().map(|f| (f.below, f.above)).collect();
                    let want = if l == r { vec![] } else { plain(&fd, l, r) };
                    assert_eq!(got, want, "{l} -> {r}");
                }
            }
        }
    }
}
