//! Root finding: bracketed scalar solvers and all roots of a smooth function on an interval
//! (Chebyshev interpolation with colleague-matrix eigenvalues, polished by bracketing).

use crate::error::{Error, Result};

/// Relative x tolerance of the scalar solvers: four ulps, the resolution at which f64
/// arguments stop being distinguishable for well-conditioned roots.
pub const ROOT_X_RTOL: f64 = 4.0 * f64::EPSILON;
/// Absolute x tolerance, for roots at or next to zero.
pub const ROOT_X_ATOL: f64 = 1e-300;
/// Iteration cap of the bracketed solvers: bisection halves [0, 1] down to ROOT_X_ATOL =
/// 1e-300 in 997 steps (a root at exactly 0 approached from one side, as phi_D -> 0 for a
/// double zero of F at 1), and Brent's and the safeguarded Newton's fallbacks bisect, so
/// 1100 is reached only when the iteration stalls; it is then an error.
pub const ROOT_MAX_ITER: usize = 1100;

/// A root and the work it took.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Root {
    /// The root.
    pub x: f64,
    /// Iterations of the solver's main loop (0 when an end of the bracket was an exact
    /// zero); each costs one function evaluation, besides the two at the bracket ends.
    pub iterations: usize,
}

/// Brent's method (zeroin) on a bracket [a, b] with f(a) f(b) <= 0: the root only. See
/// [`brent_root`] for the iteration count.
pub fn brent<F: FnMut(f64) -> f64>(what: &str, a: f64, b: f64, f: F) -> Result<f64> {
    brent_root(what, a, b, f).map(|r| r.x)
}

/// Brent's method (zeroin) on a bracket [a, b] with f(a) f(b) <= 0, with its iteration
/// count; [`Error::IterationCap`] after [`ROOT_MAX_ITER`] iterations without convergence.
///
/// One evaluation per iteration. (The `roots` crate's `find_root_brent` evaluates f at the
/// bracket ends again in every iteration, doubling the cost in our hot paths; it is used
/// where that does not matter, by `polish_root`.)
pub fn brent_root<F: FnMut(f64) -> f64>(what: &str, a: f64, b: f64, f: F) -> Result<Root> {
    brent_capped(what, a, b, f, ROOT_MAX_ITER)
}

fn brent_capped<F: FnMut(f64) -> f64>(
    what: &str,
    mut a: f64,
    mut b: f64,
    mut f: F,
    max_iter: usize,
) -> Result<Root> {
    let mut fa = f(a);
    let mut fb = f(b);
    let done = |x: f64, iterations: usize| Ok(Root { x, iterations });
    if fa == 0.0 {
        return done(a, 0);
    }
    if fb == 0.0 {
        return done(b, 0);
    }
    if !(fa.is_finite() && fb.is_finite()) || fa.signum() == fb.signum() {
        return Err(Error::NoBracket {
            what: what.to_string(),
            lo: a,
            hi: b,
            f_lo: fa,
            f_hi: fb,
        });
    }
    let mut c = a;
    let mut fc = fa;
    let mut d = b - a;
    let mut e = d;
    for it in 0..max_iter {
        if fb.signum() == fc.signum() {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * ROOT_X_RTOL * b.abs() + ROOT_X_ATOL;
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return done(b, it);
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            // Brent's test for a secant step: c is a itself (a copy, not a close value).
            #[allow(clippy::float_cmp)]
            let secant = a == c;
            if secant {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qa = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qa * (qa - r) - (b - a) * (r - 1.0));
                q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b);
        if !fb.is_finite() {
            return Err(Error::NonFiniteValue {
                what: what.to_string(),
                x: b,
                value: fb,
            });
        }
    }
    Err(Error::IterationCap {
        what: what.to_string(),
        iterations: max_iter,
        lo: b.min(c),
        hi: b.max(c),
    })
}

/// Safeguarded Newton on a bracket [lo, hi] with g(lo) g(hi) <= 0: the root only. See
/// [`newton_root`] for the iteration count.
pub fn newton_bracketed<G: FnMut(f64) -> (f64, f64)>(
    what: &str,
    lo: f64,
    hi: f64,
    g: G,
) -> Result<f64> {
    newton_root(what, lo, hi, g).map(|r| r.x)
}

/// Safeguarded Newton on a bracket [lo, hi] with g(lo) g(hi) <= 0, with its iteration
/// count; `g` returns the value and the derivative. Falls back to bisection whenever the
/// Newton step leaves the bracket or does not halve the bracket fast enough.
/// [`Error::IterationCap`] after [`ROOT_MAX_ITER`] iterations without convergence.
pub fn newton_root<G: FnMut(f64) -> (f64, f64)>(
    what: &str,
    lo: f64,
    hi: f64,
    g: G,
) -> Result<Root> {
    newton_capped(what, lo, hi, g, ROOT_MAX_ITER)
}

fn newton_capped<G: FnMut(f64) -> (f64, f64)>(
    what: &str,
    lo: f64,
    hi: f64,
    mut g: G,
    max_iter: usize,
) -> Result<Root> {
    let (glo, _) = g(lo);
    let (ghi, _) = g(hi);
    let done = |x: f64, iterations: usize| Ok(Root { x, iterations });
    if glo == 0.0 {
        return done(lo, 0);
    }
    if ghi == 0.0 {
        return done(hi, 0);
    }
    if !(glo.is_finite() && ghi.is_finite()) || glo.signum() == ghi.signum() {
        return Err(Error::NoBracket {
            what: what.to_string(),
            lo,
            hi,
            f_lo: glo,
            f_hi: ghi,
        });
    }
    // Orient so that g(neg) < 0 < g(pos).
    let (mut neg, mut pos) = if glo < 0.0 { (lo, hi) } else { (hi, lo) };
    let mut x = 0.5 * (lo + hi);
    let mut dx_old = (hi - lo).abs();
    let mut dx = dx_old;
    let (mut gx, mut dgx) = g(x);
    for it in 0..max_iter {
        if gx == 0.0 {
            return done(x, it);
        }
        if gx < 0.0 {
            neg = x;
        } else {
            pos = x;
        }
        // Converged when the Newton step itself is below the tolerance. Without this test
        // a residual at the rounding level fails the step-size safeguard and the far end of
        // the bracket is bisected down to x: 11 wasted steps on x^3 - 2x - 5 in [2, 3].
        if dgx != 0.0 && (gx / dgx).abs() <= ROOT_X_RTOL * x.abs() + ROOT_X_ATOL {
            return done(x, it + 1);
        }
        let newton_ok = dgx != 0.0 && {
            let xn = x - gx / dgx;
            (xn - neg) * (xn - pos) < 0.0 && (2.0 * gx).abs() <= (dx_old * dgx).abs()
        };
        dx_old = dx;
        let x_new = if newton_ok {
            dx = gx / dgx;
            x - dx
        } else {
            dx = 0.5 * (pos - neg);
            float_midpoint(neg, pos)
        };
        let tol = ROOT_X_RTOL * x_new.abs() + ROOT_X_ATOL;
        if (x_new - x).abs() <= tol {
            return done(x_new, it + 1);
        }
        x = x_new;
        (gx, dgx) = g(x);
        if !gx.is_finite() {
            return Err(Error::NonFiniteValue {
                what: what.to_string(),
                x,
                value: gx,
            });
        }
    }
    Err(Error::IterationCap {
        what: what.to_string(),
        iterations: max_iter,
        lo: neg.min(pos),
        hi: neg.max(pos),
    })
}

/// The bisection point of a bracket: the midpoint of the two ends' bit patterns when they
/// have the same sign (zero included), else the arithmetic midpoint. For same-sign ends the
/// f64 bit patterns are ordered like the values, so halving the bit distance reaches any
/// root in at most 64 steps, however many orders of magnitude the bracket spans: a root of
/// 1e-131 in [0, 0.007] (phi_D of phi (1 - phi) e^(-300 phi)) takes 60 steps, where
/// arithmetic halving needs about 430. Within one binade it is the arithmetic midpoint.
fn float_midpoint(a: f64, b: f64) -> f64 {
    // Adding +0.0 turns -0.0 into +0.0, whose bit pattern is the smallest.
    let (lo, hi) = if a <= b {
        (a + 0.0, b + 0.0)
    } else {
        (b + 0.0, a + 0.0)
    };
    if lo >= 0.0 {
        f64::from_bits(lo.to_bits() + (hi.to_bits() - lo.to_bits()) / 2)
    } else if hi <= 0.0 {
        -float_midpoint(-hi, -lo)
    } else {
        0.5 * (lo + hi)
    }
}

/// Convergence test for the `roots` crate: found only at an exact zero, converged when the
/// bracket is a few ulps wide. (Its `SimpleConvergency` uses one absolute eps for both and
/// stops early; see DEPENDENCIES.md.)
struct UlpConvergency;

impl roots::Convergency<f64> for UlpConvergency {
    fn is_root_found(&mut self, y: f64) -> bool {
        y == 0.0
    }
    fn is_converged(&mut self, x1: f64, x2: f64) -> bool {
        (x1 - x2).abs() <= ROOT_X_RTOL * x1.abs().max(x2.abs()) + ROOT_X_ATOL
    }
    fn is_iteration_limit_reached(&mut self, iter: usize) -> bool {
        iter >= ROOT_MAX_ITER
    }
}

/// Polish a bracketed root with the `roots` crate's Brent solver (not on hot paths).
fn polish_root<F: FnMut(f64) -> f64>(what: &str, lo: f64, hi: f64, mut f: F) -> Result<f64> {
    roots::find_root_brent(lo, hi, &mut f, &mut UlpConvergency).map_err(|e| match e {
        roots::SearchError::NoConvergency => Error::IterationCap {
            what: what.to_string(),
            iterations: ROOT_MAX_ITER,
            lo,
            hi,
        },
        roots::SearchError::NoBracketing => Error::NoBracket {
            what: what.to_string(),
            lo,
            hi,
            f_lo: f(lo),
            f_hi: f(hi),
        },
        roots::SearchError::ZeroDerivative => Error::NonFiniteValue {
            what: what.to_string(),
            x: lo,
            value: f(lo),
        },
    })
}

/// Degree of the first Chebyshev interpolant tried on each piece.
const CHEB_DEGREE: usize = 32;
/// Trailing Chebyshev coefficients below this fraction of the largest are rounding noise:
/// about 100 ulps, since the coefficients of an n-point interpolant carry ~n ulps of error.
const CHEB_TAIL_RTOL: f64 = 2e-14;
/// Pieces narrower than this are not split further (a function that needs finer pieces
/// than 2^-12 of [0, 1] is not resolved by a degree-32 interpolant: see the scan fallback).
const CHEB_MIN_WIDTH: f64 = 1.0 / 4096.0;
/// Imaginary parts of colleague eigenvalues below this are treated as real roots; the
/// eigenvalues of a double root split by ~sqrt(eps) ~ 1e-8 into a complex pair.
const CHEB_IMAG_TOL: f64 = 1e-6;
/// Points of the sign scan that runs alongside the interpolant, as a second opinion for
/// sign changes the interpolant might not resolve (the interpolant is what finds close
/// pairs of roots; 128 points cost ~1 us).
const SCAN_POINTS: usize = 128;

/// cos(pi j (k + 1/2) / (n + 1)) for the Chebyshev transform of degree [`CHEB_DEGREE`]:
/// row 0 holds the node positions t_k (j = 1), rows j the transform's cosines.
fn cheb_table() -> &'static [[f64; CHEB_DEGREE + 1]; CHEB_DEGREE + 1] {
    static TABLE: std::sync::OnceLock<[[f64; CHEB_DEGREE + 1]; CHEB_DEGREE + 1]> =
        std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        let n = CHEB_DEGREE;
        let mut t = [[0.0; CHEB_DEGREE + 1]; CHEB_DEGREE + 1];
        for (j, row) in t.iter_mut().enumerate() {
            for (k, v) in row.iter_mut().enumerate() {
                *v = (std::f64::consts::PI * j as f64 * (k as f64 + 0.5) / (n + 1) as f64).cos();
            }
        }
        t
    })
}

/// All points in the open interval (a, b) where `g` changes sign, ascending.
///
/// Two independent searches are combined: (i) Chebyshev interpolants of g on adaptively
/// split pieces, whose real roots come from the eigenvalues of the colleague matrix (faer),
/// so that a pair of close roots that a coarse scan steps over is still seen; (ii) a sign
/// scan on a fine grid. Every candidate is then confirmed by a sign change of g on a small
/// bracket around it and polished to full precision. Roots where g touches zero without
/// changing sign are not returned: for F'' those are not inflection points.
pub fn sign_changes<G: Fn(f64) -> f64>(what: &str, a: f64, b: f64, g: &G) -> Result<Vec<f64>> {
    let mut candidates: Vec<f64> = Vec::new();
    chebyshev_candidates(what, g, a, b, 0, &mut candidates)?;
    // The scan: every sign change between neighbours is a bracket.
    let mut brackets: Vec<(f64, f64)> = Vec::new();
    let n = SCAN_POINTS;
    let x_at = |i: usize| a + (b - a) * (i as f64 + 0.5) / n as f64;
    let mut x_prev = x_at(0);
    let mut g_prev = g(x_prev);
    for i in 1..n {
        let x = x_at(i);
        let gx = g(x);
        if !gx.is_finite() {
            return Err(Error::NonFiniteValue {
                what: what.to_string(),
                x,
                value: gx,
            });
        }
        if gx == 0.0 || gx.signum() != g_prev.signum() && g_prev != 0.0 {
            brackets.push((x_prev, x));
        }
        x_prev = x;
        g_prev = gx;
    }
    // Confirm the Chebyshev candidates with a small bracket around each, and polish them.
    let mut roots_found: Vec<f64> = Vec::new();
    for &c in &candidates {
        let w = 1e-7 * (b - a);
        let lo = (c - w).max(a + 1e-15);
        let hi = (c + w).min(b - 1e-15);
        if lo < hi {
            let (gl, gh) = (g(lo), g(hi));
            if gl.signum() != gh.signum() && gl != 0.0 && gh != 0.0 {
                roots_found.push(polish_root(what, lo, hi, g)?);
            }
        }
    }
    // A scan bracket holds an odd number of sign changes: if the interpolant's roots in it
    // are an even number, one was missed there and is polished from the bracket.
    for (lo, hi) in brackets {
        let inside = roots_found.iter().filter(|&&r| r >= lo && r <= hi).count();
        if inside % 2 == 0 {
            roots_found.push(polish_root(what, lo, hi, g)?);
        }
    }
    roots_found.sort_by(f64::total_cmp);
    // The same root found by both searches: merge.
    let mut merged: Vec<f64> = Vec::new();
    for r in roots_found {
        match merged.last() {
            Some(&last) if (r - last).abs() <= 1e-9 * (b - a) => {}
            _ => merged.push(r),
        }
    }
    Ok(merged)
}

fn chebyshev_candidates<G: Fn(f64) -> f64>(
    what: &str,
    g: &G,
    a: f64,
    b: f64,
    depth: usize,
    out: &mut Vec<f64>,
) -> Result<()> {
    let n = CHEB_DEGREE;
    let table = cheb_table();
    // Values at Chebyshev points of the first kind (interior: endpoint singularities of
    // g, such as F'' of phi ln(phi), are not sampled).
    let mut vals = [0.0; CHEB_DEGREE + 1];
    for (k, v) in vals.iter_mut().enumerate() {
        let x = 0.5 * (a + b) + 0.5 * (b - a) * table[1][k];
        *v = g(x);
        if !v.is_finite() {
            return Err(Error::NonFiniteValue {
                what: what.to_string(),
                x,
                value: *v,
            });
        }
    }
    let mut c = [0.0; CHEB_DEGREE + 1];
    for (cj, row) in c.iter_mut().zip(table.iter()) {
        let s: f64 = vals.iter().zip(row).map(|(v, cs)| v * cs).sum();
        *cj = s * 2.0 / (n + 1) as f64;
    }
    c[0] *= 0.5;
    let cmax = c.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if cmax == 0.0 {
        return Ok(()); // identically zero: no sign change
    }
    let resolved = c[n - 2..]
        .iter()
        .all(|x| x.abs() <= 10.0 * CHEB_TAIL_RTOL * cmax);
    if !resolved && (b - a) > CHEB_MIN_WIDTH && depth < 12 {
        let m = 0.5 * (a + b);
        chebyshev_candidates(what, g, a, m, depth + 1, out)?;
        return chebyshev_candidates(what, g, m, b, depth + 1, out);
    }
    let mut deg = n;
    while deg > 0 && c[deg].abs() <= CHEB_TAIL_RTOL * cmax {
        deg -= 1;
    }
    let map = |t: f64| 0.5 * (a + b) + 0.5 * (b - a) * t;
    match deg {
        0 => {}
        1 => out.push(map(-c[0] / c[1])),
        2 => {
            // c0 + c1 t + c2 (2 t^2 - 1): the quadratic formula, in its stable form.
            let (qa, qb, qc) = (2.0 * c[2], c[1], c[0] - c[2]);
            let disc = qb * qb - 4.0 * qa * qc;
            if disc >= 0.0 {
                let q = -0.5 * (qb + disc.sqrt().copysign(qb));
                for t in [q / qa, if q == 0.0 { 0.0 } else { qc / q }] {
                    if t.abs() <= 1.0 + 1e-9 {
                        out.push(map(t.clamp(-1.0, 1.0)));
                    }
                }
            }
        }
        _ => {
            for t in colleague_roots(what, &c[..=deg])? {
                if t.im.abs() <= CHEB_IMAG_TOL && t.re.abs() <= 1.0 + 1e-9 {
                    out.push(map(t.re.clamp(-1.0, 1.0)));
                }
            }
        }
    }
    Ok(())
}

/// Eigenvalues of the colleague matrix of the Chebyshev series sum c_k T_k(t) (Good 1961).
fn colleague_roots(what: &str, c: &[f64]) -> Result<Vec<faer::c64>> {
    let n = c.len() - 1;
    let lead = c[n];
    let m = faer::Mat::<f64>::from_fn(n, n, |i, j| {
        let mut v = 0.0;
        if i == 0 && j == 1 {
            v = 1.0;
        } else if i > 0 && (j + 1 == i || j == i + 1) {
            v = 0.5;
        }
        if i == n - 1 {
            v -= c[j] / (2.0 * lead);
        }
        v
    });
    if n == 1 {
        return Ok(vec![faer::c64::new(-c[0] / c[1], 0.0)]);
    }
    m.eigenvalues().map_err(|_| Error::Eigenvalues {
        what: what.to_string(),
        degree: n,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn brent_and_newton_find_cubic_root() {
        let f = |x: f64| x * x * x - 2.0 * x - 5.0;
        let r = brent("t", 2.0, 3.0, f).unwrap();
        assert_relative_eq!(r, 2.094_551_481_542_326_5, max_relative = 1e-15);
        let r2 = newton_bracketed("t", 2.0, 3.0, |x| (f(x), 3.0 * x * x - 2.0)).unwrap();
        assert_relative_eq!(r2, r, max_relative = 1e-15);
        assert!(matches!(
            brent("t", 3.0, 4.0, f),
            Err(Error::NoBracket { .. })
        ));
    }

    /// The work, not only the answer: iteration counts on reference cases, so that a change
    /// that silently degrades convergence fails. (Counts as measured when written.)
    #[test]
    fn iteration_counts_are_pinned() {
        let f = |x: f64| x * x * x - 2.0 * x - 5.0;
        let r = brent_root("t", 2.0, 3.0, f).unwrap();
        assert_eq!(r.iterations, BRENT_CUBIC_ITERATIONS, "{r:?}");
        let r = newton_root("t", 2.0, 3.0, |x| (f(x), 3.0 * x * x - 2.0)).unwrap();
        assert_eq!(r.iterations, NEWTON_CUBIC_ITERATIONS, "{r:?}");
        // An exact zero at an end costs no iteration.
        assert_eq!(brent_root("t", 0.0, 1.0, |x| x).unwrap().iterations, 0);
    }
    const BRENT_CUBIC_ITERATIONS: usize = 6;
    const NEWTON_CUBIC_ITERATIONS: usize = 6;

    /// A sign change that is not a root (a step at 0): the bracket shrinks towards 0 by
    /// bisection, and reaching the absolute tolerance 1e-300 takes ~1000 halvings. Under a
    /// cap of 50 that must be an error, not a silent `Ok`; under the real cap it converges.
    #[test]
    fn iteration_cap_is_an_error() {
        let step = |x: f64| if x < 0.0 { -1.0 } else { 1.0 };
        match brent_capped("step", -1.0, 3.0, step, 50) {
            Err(Error::IterationCap {
                iterations, lo, hi, ..
            }) => {
                assert_eq!(iterations, 50);
                assert!(lo <= 0.0 && hi >= 0.0 && hi - lo < 1e-10, "[{lo}, {hi}]");
            }
            other => panic!("{other:?}"),
        }
        let r = brent_root("step", -1.0, 3.0, step).unwrap();
        assert!(r.x.abs() <= 1e-299 && r.iterations < ROOT_MAX_ITER, "{r:?}");
        // Safeguarded Newton bisects on the bit patterns, so it pins the jump at 0 to the
        // absolute tolerance in about 64 steps instead of running into the cap.
        let r = newton_root("step", -1.0, 3.0, |x| (step(x), 0.0)).unwrap();
        assert!(r.x.abs() <= ROOT_X_ATOL && r.iterations <= 70, "{r:?}");
        // NaN inside the bracket is reported with where it was met.
        match brent_root("nan", 0.0, 1.0, |x| {
            if x > 0.2 && x < 0.8 {
                f64::NAN
            } else {
                x - 0.5
            }
        }) {
            Err(Error::NonFiniteValue { x, .. }) => assert!(x > 0.2 && x < 0.8),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn close_pair_of_roots_missed_by_scan_is_found() {
        // Roots at 0.3 and 0.3 + 1e-5: closer than the scan spacing (~2e-3).
        let g = |x: f64| (x - 0.3) * (x - 0.30001) * (x - 0.8);
        let r = sign_changes("g", 0.0, 1.0, &g).unwrap();
        assert_eq!(r.len(), 3, "{r:?}");
        assert_relative_eq!(r[0], 0.3, max_relative = 1e-12);
        assert_relative_eq!(r[1], 0.30001, max_relative = 1e-12);
        assert_relative_eq!(r[2], 0.8, max_relative = 1e-12);
    }

    #[test]
    fn touching_zero_is_not_a_sign_change() {
        let g = |x: f64| (x - 0.5) * (x - 0.5) + 0.0;
        assert!(sign_changes("g", 0.0, 1.0, &g).unwrap().is_empty());
    }

    #[test]
    fn non_polynomial_function_with_endpoint_singularity() {
        // g = ln(x) + 1 changes sign at 1/e; infinite at 0.
        let g = |x: f64| x.ln() + 1.0;
        let r = sign_changes("g", 0.0, 1.0, &g).unwrap();
        assert_eq!(r.len(), 1);
        assert_relative_eq!(r[0], (-1.0f64).exp(), max_relative = 1e-14);
    }
}
