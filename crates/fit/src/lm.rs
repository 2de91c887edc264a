//! A bounded Levenberg-Marquardt least-squares solver whose linear algebra is a singular
//! value decomposition of the Jacobian (faer), never the normal equations.
//!
//! It minimises |r(u)|^2 over a box lo <= u <= hi in the fit's internal coordinates (each
//! parameter scaled to order one, see [`crate::fit`]). Each step solves the damped problem
//! min |J d + r|^2 + lambda |d|^2 through the thin SVD J = U S V^T:
//! d = -sum_i v_i s_i / (s_i^2 + lambda) (u_i . r), which stays accurate when J is
//! ill-conditioned (forming J^T J would square the condition number). The damping follows
//! Nielsen (1999) (lambda scaled by max(1/3, 1 - (2 rho - 1)^3) after a success, doubled
//! factors after a failure). Bounds: a coordinate at a bound whose step points outward is
//! held and the step re-solved without it; the rest of the step is projected into the box.
//!
//! Jacobians: a model may give some columns in closed form ([`Evaluation::columns`]; the
//! exact model does for S_r, see [`crate::model::Problem::predict_widened`]), at the cost of
//! a few flux evaluations per datum instead of one more model evaluation per column. The
//! other columns are differences in the internal coordinates: forward differences with step
//! [`FORWARD_STEP`] inside the iteration, and central differences with step
//! [`JACOBIAN_STEP`] (second-order one-sided differences at a bound; the one-sided
//! difference of a residual whose two sides disagree, a point value stepping as a shock
//! passes its datum) for the statistics at the optimum ([`jacobian`]). Why differences and this step: the forward models are root finds, ODE integrations and finite-volume marches
//! whose outputs are accurate to ~1e-12 but have no derivative code; the central
//! difference's truncation error is ~h^2 |r'''| and its rounding error ~1e-12 / h, balanced
//! near h ~ 1e-4 at ~1e-8 relative error, far below the statistical errors the Jacobian is
//! used for. At the optimum of a zero-residual problem the iteration converges to the exact
//! minimiser whatever the Jacobian's error, because it stops only where r = 0 or the step
//! vanishes.

use faer::Mat;

use crate::error::{Error, Result};

/// Step of the difference Jacobian in internal (order-one) coordinates; see the module
/// documentation for the error balance that gives 1e-4.
pub const JACOBIAN_STEP: f64 = 1e-4;
/// Stop when a step changes the cost by less than this fraction: 1e-12 moves the
/// parameters by ~1e-6 of their standard errors near a minimum (the cost is quadratic
/// there), far below anything reported; zero-residual problems stop on the step size or on
/// a zero cost instead.
const COST_TOL: f64 = 1e-12;
/// Stop when the step is shorter than this in internal coordinates (1e-12 of order-one
/// parameters is far inside any reported uncertainty, and well above rounding).
const STEP_TOL: f64 = 1e-12;
/// Give up raising the damping beyond this multiple of the largest s^2: the step is then
/// ~1e-16 of the gradient step and no decrease is possible.
const LAMBDA_MAX_FACTOR: f64 = 1e16;

/// A residual function: `None` where the model cannot be evaluated (the optimiser treats
/// that as an infinite cost).
pub type Residuals<'a> = dyn FnMut(&[f64]) -> Option<Vec<f64>> + 'a;

/// One evaluation of a model: the residuals, and those columns of the Jacobian dr/du that
/// the model knows in closed form (one entry per coordinate; `None`: take a difference).
#[derive(Debug, Clone)]
pub struct Evaluation {
    /// The residuals.
    pub r: Vec<f64>,
    /// The known columns of the Jacobian (empty: none known).
    pub columns: Vec<Option<Vec<f64>>>,
}

impl Evaluation {
    fn column(&self, c: usize) -> Option<&Vec<f64>> {
        self.columns.get(c).and_then(|x| x.as_ref())
    }
}

/// A model with closed-form Jacobian columns where it has them.
pub type Model<'a> = dyn FnMut(&[f64]) -> Option<Evaluation> + 'a;

/// When to stop a minimisation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stop {
    /// At most this many iterations.
    pub max_iter: usize,
    /// Stop when an accepted step lowers the cost by less than this fraction.
    pub cost_tol: f64,
}

impl Stop {
    /// `max_iter` iterations and the default cost tolerance.
    pub fn iterations(max_iter: usize) -> Self {
        Stop {
            max_iter,
            cost_tol: COST_TOL,
        }
    }
}

/// The result of a minimisation.
#[derive(Debug, Clone)]
pub struct Minimum {
    /// The minimiser.
    pub u: Vec<f64>,
    /// The residuals there.
    pub r: Vec<f64>,
    /// |r|^2.
    pub cost: f64,
    /// The forward-difference Jacobian there (m rows, n columns), internal coordinates.
    pub jacobian: Mat<f64>,
    /// The closed-form Jacobian columns the model gave there ([`Evaluation::columns`]).
    pub columns: Vec<Option<Vec<f64>>>,
    /// Iterations taken.
    pub iterations: usize,
}

fn norm2(r: &[f64]) -> f64 {
    r.iter().map(|x| x * x).sum()
}

/// Step of the forward-difference Jacobian used inside the iteration: ~sqrt of the
/// models' ~1e-12 accuracy balances truncation (~h) against rounding (~1e-12 / h) at
/// ~1e-6 relative error, enough for the iteration (whose fixed point does not depend on
/// the Jacobian), at half the cost of central differences.
pub const FORWARD_STEP: f64 = 1e-6;

/// The forward-difference Jacobian at `u` (residuals `r` there), backward at an upper
/// bound.
pub fn jacobian_forward(
    f: &mut Residuals,
    u: &[f64],
    r: &[f64],
    lo: &[f64],
    hi: &[f64],
) -> Option<Mat<f64>> {
    as_model(f, r, |g, e| jacobian_forward_model(g, u, e, lo, hi))
}

/// The Jacobian at `u` (evaluation `e` there): the model's closed-form columns, forward
/// differences for the others (backward at an upper bound).
pub fn jacobian_forward_model(
    f: &mut Model,
    u: &[f64],
    e: &Evaluation,
    lo: &[f64],
    hi: &[f64],
) -> Option<Mat<f64>> {
    let r = &e.r;
    let (m, n) = (r.len(), u.len());
    let mut j = Mat::<f64>::zeros(m, n);
    let mut x = u.to_vec();
    let mut f = |x: &[f64]| f(x).map(|e| e.r);
    for c in 0..n {
        if let Some(col) = e.column(c) {
            for (i, v) in col.iter().enumerate() {
                j[(i, c)] = *v;
            }
            continue;
        }
        let mut h = FORWARD_STEP * u[c].abs().max(1.0);
        if u[c] + h > hi[c] {
            h = -h;
        }
        if u[c] + h < lo[c] {
            continue;
        }
        x[c] = u[c] + h;
        let out = f(&x);
        x[c] = u[c];
        let out = match out {
            Some(o) => o,
            None => {
                // The other side.
                x[c] = u[c] - h;
                let o = f(&x);
                x[c] = u[c];
                h = -h;
                o?
            }
        };
        for i in 0..m {
            j[(i, c)] = (out[i] - r[i]) / h;
        }
    }
    Some(j)
}

/// The central-difference Jacobian at `u` (residuals `r` there).
pub fn jacobian(
    f: &mut Residuals,
    u: &[f64],
    r: &[f64],
    lo: &[f64],
    hi: &[f64],
) -> Option<Mat<f64>> {
    as_model(f, r, |g, e| jacobian_model(g, u, e, lo, hi))
}

/// `jac` on plain residuals seen as a model with no closed-form columns (`r` at the point).
fn as_model<T>(f: &mut Residuals, r: &[f64], jac: impl FnOnce(&mut Model, &Evaluation) -> T) -> T {
    let mut g = |x: &[f64]| {
        f(x).map(|r| Evaluation {
            r,
            columns: Vec::new(),
        })
    };
    let e = Evaluation {
        r: r.to_vec(),
        columns: Vec::new(),
    };
    jac(&mut g, &e)
}

/// The Jacobian at `u` (evaluation `e` there) for the statistics: the model's closed-form
/// columns, central differences for the others.
pub fn jacobian_model(
    f: &mut Model,
    u: &[f64],
    e: &Evaluation,
    lo: &[f64],
    hi: &[f64],
) -> Option<Mat<f64>> {
    let r = &e.r;
    let (m, n) = (r.len(), u.len());
    let mut j = Mat::<f64>::zeros(m, n);
    let mut x = u.to_vec();
    let mut f = |x: &[f64]| f(x).map(|e| e.r);
    for c in 0..n {
        if let Some(col) = e.column(c) {
            for (i, v) in col.iter().enumerate() {
                j[(i, c)] = *v;
            }
            continue;
        }
        let h = JACOBIAN_STEP * u[c].abs().max(1.0);
        let up = u[c] + h <= hi[c];
        let down = u[c] - h >= lo[c];
        let mut at = |v: f64, x: &mut Vec<f64>| {
            x[c] = v;
            let out = f(x);
            x[c] = u[c];
            out
        };
        let col: Vec<f64> = if up && down {
            let a = at(u[c] + h, &mut x);
            let b = at(u[c] - h, &mut x);
            match (a, b) {
                (Some(a), Some(b)) => a
                    .iter()
                    .zip(&b)
                    .zip(r)
                    .map(|((p, q), r0)| step_aware(p - r0, r0 - q, h))
                    .collect(),
                (Some(a), None) => {
                    let a2 = at(u[c] + 2.0 * h, &mut x)?;
                    one_sided(r, &a, &a2, h)
                }
                (None, Some(b)) => {
                    let b2 = at(u[c] - 2.0 * h, &mut x)?;
                    one_sided(r, &b, &b2, -h)
                }
                (None, None) => return None,
            }
        } else if up {
            let a = at(u[c] + h, &mut x)?;
            let a2 = at(u[c] + 2.0 * h, &mut x)?;
            one_sided(r, &a, &a2, h)
        } else if down {
            let b = at(u[c] - h, &mut x)?;
            let b2 = at(u[c] - 2.0 * h, &mut x)?;
            one_sided(r, &b, &b2, -h)
        } else {
            vec![0.0; m]
        };
        for (i, v) in col.into_iter().enumerate() {
            j[(i, c)] = v;
        }
    }
    Some(j)
}

/// Where the two sides of a central difference disagree by more than this fraction of
/// their sum, one side holds a step of the residual (a point value with a shock passing
/// the datum within the difference step), not a slope: a smooth residual's sides differ
/// by h |r''|, a tiny fraction of the slope unless the slope itself vanishes (an
/// extremum, where either side is as good).
const STEP_SIDES: f64 = 0.5;

/// The derivative from the forward and backward changes `up` = r(u + h) - r(u) and
/// `down` = r(u) - r(u - h): the central difference, or, where the sides disagree
/// ([`STEP_SIDES`]), the side of smaller change (the slope beside a step; the step itself
/// is no derivative, and taking it would make the standard error of a parameter whose
/// optimum sits next to a datum arbitrarily small).
fn step_aware(up: f64, down: f64, h: f64) -> f64 {
    if (up - down).abs() <= STEP_SIDES * (up.abs() + down.abs()) {
        (up + down) / (2.0 * h)
    } else if up.abs() < down.abs() {
        up / h
    } else {
        down / h
    }
}

/// Second-order one-sided difference from f(0), f(h), f(2h): (-3 f0 + 4 f1 - f2) / (2h).
fn one_sided(f0: &[f64], f1: &[f64], f2: &[f64], h: f64) -> Vec<f64> {
    f0.iter()
        .zip(f1)
        .zip(f2)
        .map(|((a, b), c)| (-3.0 * a + 4.0 * b - c) / (2.0 * h))
        .collect()
}

/// Singular values and vectors of `j` (thin SVD, values descending).
pub struct Svd {
    /// Left singular vectors, m x k.
    pub u: Mat<f64>,
    /// Singular values, descending.
    pub s: Vec<f64>,
    /// Right singular vectors, n x k.
    pub v: Mat<f64>,
}

/// The thin SVD of `j`.
pub fn svd(j: &Mat<f64>) -> Result<Svd> {
    let d = j.thin_svd().map_err(|e| Error::Svd(format!("{e:?}")))?;
    Ok(Svd {
        u: d.U().to_owned(),
        s: d.S().column_vector().iter().copied().collect(),
        v: d.V().to_owned(),
    })
}

/// The damped step -sum_i v_i s_i/(s_i^2 + lambda) (u_i . r) on the columns `cols` of J.
fn damped_step(j: &Mat<f64>, r: &[f64], cols: &[usize], lambda: f64) -> Result<Vec<f64>> {
    let n = j.ncols();
    let mut d = vec![0.0; n];
    if cols.is_empty() {
        return Ok(d);
    }
    let sub = Mat::<f64>::from_fn(j.nrows(), cols.len(), |i, k| j[(i, cols[k])]);
    let s = svd(&sub)?;
    for (k, &sk) in s.s.iter().enumerate() {
        if sk <= 0.0 {
            continue;
        }
        let ur: f64 = (0..r.len()).map(|i| s.u[(i, k)] * r[i]).sum();
        let c = sk / (sk * sk + lambda) * ur;
        for (q, &col) in cols.iter().enumerate() {
            d[col] -= s.v[(q, k)] * c;
        }
    }
    Ok(d)
}

/// Minimise |f(u)|^2 over lo <= u <= hi from `u0` (which must evaluate).
pub fn minimise(
    f: &mut Residuals,
    u0: &[f64],
    lo: &[f64],
    hi: &[f64],
    max_iter: usize,
) -> Result<Minimum> {
    let mut g = |x: &[f64]| {
        f(x).map(|r| Evaluation {
            r,
            columns: Vec::new(),
        })
    };
    minimise_model(&mut g, u0, lo, hi, Stop::iterations(max_iter))
}

/// Minimise |r(u)|^2 of a model over lo <= u <= hi from `u0` (which must evaluate), with
/// the model's closed-form Jacobian columns where it has them.
pub fn minimise_model(
    f: &mut Model,
    u0: &[f64],
    lo: &[f64],
    hi: &[f64],
    stop: Stop,
) -> Result<Minimum> {
    let max_iter = stop.max_iter;
    let n = u0.len();
    let mut u: Vec<f64> = (0..n).map(|i| u0[i].clamp(lo[i], hi[i])).collect();
    let mut e = f(&u).ok_or_else(|| Error::Failed("the model fails at the start".into()))?;
    let mut r = e.r.clone();
    let mut cost = norm2(&r);
    let mut j = jacobian_forward_model(f, &u, &e, lo, hi)
        .ok_or_else(|| Error::Failed("the model fails next to the start".into()))?;
    let mut lambda = -1.0;
    let mut nu = 2.0;
    let mut iterations = 0;
    'outer: while iterations < max_iter && n > 0 {
        iterations += 1;
        if cost == 0.0 {
            break;
        }
        let smax = svd(&j)?.s.first().copied().unwrap_or(0.0);
        if smax == 0.0 {
            break;
        }
        if lambda < 0.0 {
            lambda = 1e-3 * smax * smax;
        }
        loop {
            let all: Vec<usize> = (0..n).collect();
            let mut d = damped_step(&j, &r, &all, lambda)?;
            // Hold coordinates at a bound whose step points out of the box.
            let free: Vec<usize> = (0..n)
                .filter(|&i| !((u[i] <= lo[i] && d[i] < 0.0) || (u[i] >= hi[i] && d[i] > 0.0)))
                .collect();
            if free.len() < n {
                d = damped_step(&j, &r, &free, lambda)?;
            }
            let un: Vec<f64> = (0..n).map(|i| (u[i] + d[i]).clamp(lo[i], hi[i])).collect();
            let dn: Vec<f64> = (0..n).map(|i| un[i] - u[i]).collect();
            let size = dn.iter().map(|x| x.abs()).fold(0.0, f64::max);
            if size < STEP_TOL {
                break 'outer;
            }
            // Predicted cost from the linear model.
            let lin: Vec<f64> = (0..r.len())
                .map(|i| r[i] + (0..n).map(|c| j[(i, c)] * dn[c]).sum::<f64>())
                .collect();
            let predicted = cost - norm2(&lin);
            let trial = f(&un);
            let better = trial.as_ref().map(|t| (norm2(&t.r), t));
            match better {
                Some((c_new, e_new)) if c_new < cost => {
                    let rho = if predicted > 0.0 {
                        (cost - c_new) / predicted
                    } else {
                        1.0
                    };
                    lambda *= f64::max(1.0 / 3.0, 1.0 - (2.0 * rho - 1.0).powi(3));
                    nu = 2.0;
                    let relative = (cost - c_new) / cost;
                    u = un;
                    e = e_new.clone();
                    r = e.r.clone();
                    cost = c_new;
                    j = match jacobian_forward_model(f, &u, &e, lo, hi) {
                        Some(j) => j,
                        None => break 'outer,
                    };
                    if relative < stop.cost_tol {
                        break 'outer;
                    }
                    break;
                }
                _ => {
                    lambda *= nu;
                    nu *= 2.0;
                    if lambda > LAMBDA_MAX_FACTOR * smax * smax {
                        break 'outer;
                    }
                }
            }
        }
    }
    Ok(Minimum {
        u,
        r,
        cost,
        jacobian: j,
        columns: e.columns,
        iterations,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rosenbrock as least squares, r = (10 (y - x^2), 1 - x): minimum (1, 1), cost 0.
    #[test]
    fn rosenbrock() {
        let mut f = |u: &[f64]| Some(vec![10.0 * (u[1] - u[0] * u[0]), 1.0 - u[0]]);
        let m = minimise(&mut f, &[-1.2, 1.0], &[-5.0, -5.0], &[5.0, 5.0], 200).unwrap();
        assert!(
            (m.u[0] - 1.0).abs() < 1e-10 && (m.u[1] - 1.0).abs() < 1e-10,
            "{:?}",
            m.u
        );
        // Pin the work: a regression in the damping shows up as more iterations.
        assert!(m.iterations < 40, "{} iterations", m.iterations);
    }

    /// A bound that cuts off the minimum: the minimiser sits on the bound, with the other
    /// coordinate optimal there.
    #[test]
    fn active_bound() {
        // r = (x - 2, y - x): unconstrained minimum (2, 2); with x <= 1 it is (1, 1).
        let mut f = |u: &[f64]| Some(vec![u[0] - 2.0, u[1] - u[0]]);
        let m = minimise(&mut f, &[0.0, 0.0], &[-3.0, -3.0], &[1.0, 3.0], 100).unwrap();
        assert!(
            (m.u[0] - 1.0).abs() < 1e-12 && (m.u[1] - 1.0).abs() < 1e-10,
            "{:?}",
            m.u
        );
    }

    /// A straight-line fit matches the closed-form least-squares solution.
    #[test]
    fn linear_fit_matches_closed_form() {
        let x = [0.0, 1.0, 2.0, 3.0, 4.0];
        let y = [1.1, 2.9, 5.2, 7.1, 8.8];
        let mut f = |u: &[f64]| Some(x.iter().zip(&y).map(|(x, y)| u[0] + u[1] * x - y).collect());
        let m = minimise(&mut f, &[0.0, 0.0], &[-1e3; 2], &[1e3; 2], 100).unwrap();
        let n = 5.0;
        let (sx, sy): (f64, f64) = (x.iter().sum(), y.iter().sum());
        let sxx: f64 = x.iter().map(|x| x * x).sum();
        let sxy: f64 = x.iter().zip(&y).map(|(x, y)| x * y).sum();
        let b = (n * sxy - sx * sy) / (n * sxx - sx * sx);
        let a = (sy - b * sx) / n;
        assert!(
            (m.u[0] - a).abs() < 1e-9 && (m.u[1] - b).abs() < 1e-9,
            "{:?} vs {a} {b}",
            m.u
        );
    }
}
