//! Shared helpers of the unit tests.

/// gamma values covering the convex range, the convex/non-convex boundary from both sides,
/// the paper's examples (0.35, 0.65, 0.9) and the double zero at 1.
pub const GAMMAS: &[f64] = &[
    0.0, 1e-9, 0.1, 0.35, 0.46, 0.5, 0.500001, 0.51, 0.6, 0.65, 0.75, 0.9, 0.99, 1.0,
];

/// Step of the central differences: balances truncation h^2 against rounding eps/h.
pub const FD_STEP: f64 = 1e-5;

/// Central difference of `f` at `x`.
pub fn central_diff<F: Fn(f64) -> f64>(f: F, x: f64) -> f64 {
    (f(x + FD_STEP) - f(x - FD_STEP)) / (2.0 * FD_STEP)
}

/// Classical RK4 for dy/dx = rhs(x, y) from (x0, y0) to x1 in `n` steps.
pub fn rk4<F: FnMut(f64, f64) -> f64>(mut rhs: F, x0: f64, y0: f64, x1: f64, n: usize) -> f64 {
    let h = (x1 - x0) / n as f64;
    let mut y = y0;
    for i in 0..n {
        let x = x0 + h * i as f64;
        let k1 = rhs(x, y);
        let k2 = rhs(x + 0.5 * h, y + 0.5 * h * k1);
        let k3 = rhs(x + 0.5 * h, y + 0.5 * h * k2);
        let k4 = rhs(x + h, y + h * k3);
        y += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    y
}

/// RK4 for dy/dx = rhs(x, y) on a mesh clustered at x0: x = x0 + (x1 - x0) s^2 with s
/// uniform in [0, 1]. For paths that start where the slope has a square-root singularity in
/// x (a shock leaving a fan near the inflection point), y is smooth in s.
pub fn rk4_clustered<F: FnMut(f64, f64) -> f64>(
    mut rhs: F,
    x0: f64,
    y0: f64,
    x1: f64,
    n: usize,
) -> f64 {
    let l = x1 - x0;
    rk4(|s, y| rhs(x0 + l * s * s, y) * 2.0 * l * s, 0.0, y0, 1.0, n)
}

/// Bisection for the root of a monotone `f` on [lo, hi] (test-only, independent of the
/// crate's solvers). The orientation comes from comparing the end values, so a root at an
/// end (f ~ 0 with either sign by rounding) is still found.
pub fn bisect<F: Fn(f64) -> f64>(f: F, mut lo: f64, mut hi: f64) -> f64 {
    let increasing = f(hi) > f(lo);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if (f(mid) > 0.0) == increasing {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}
