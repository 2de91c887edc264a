//! Adaptive Runge–Kutta integration with dense output.
//!
//! [`integrate`] implements Dormand & Prince's explicit 8(5,3) pair in the form of
//! E. Hairer's reference code DOP853 (Hairer, Nørsett & Wanner, *Solving Ordinary
//! Differential Equations I*, 2nd ed., Springer 1993, §II.5 and §II.10):
//!
//! * 12 stages per step (plus the FSAL stage `f(t + h, y_new)` that starts the next
//!   step), order 8;
//! * the combined error estimate of DOP853, built from an embedded 5th-order and an
//!   embedded 3rd-order solution;
//! * step-size control with safety factor 0.9 and step ratio limited to `[0.333, 6]`,
//!   exponent 1/8, no Lund stabilisation (Hairer's default `beta = 0` for DOP853);
//! * Hairer's initial step-size heuristic (`hinit`) when no initial step is given;
//! * a continuous extension of order 7 (three extra stages per accepted step), stored for
//!   every accepted step so the solution can be evaluated anywhere with
//!   [`OdeSolution::eval`].
//!
//! The integration may run forward or backward (`t1 < t0`); the last step is shortened so
//! that the integration ends exactly at `t1`.
//!
//! The systems this crate integrates are small (`N` = 1 or 2), so states are fixed-size
//! arrays `[f64; N]` held on the stack; the only heap use is the dense-output store (one
//! `[[f64; N]; 8]` and one `f64` per accepted step).

mod tableau;
#[cfg(test)]
mod tests;

use tableau::{A, B, BHH, C, D, ER5, FSAL, STAGES, STEP_STAGES};

/// Safety factor applied to the optimal step-size prediction (Hairer's `safe`).
const SAFETY: f64 = 0.9;
/// Smallest allowed ratio `h_new / h` (Hairer's `fac1`).
const FAC_MIN: f64 = 0.333;
/// Largest allowed ratio `h_new / h` (Hairer's `fac2`).
const FAC_MAX: f64 = 6.0;
/// Exponent of the step-size controller: `1/(q + 1)` with `q = 7` the order of the
/// error estimate as used by Hairer's DOP853.
const CONTROLLER_EXPONENT: f64 = 1.0 / 8.0;
/// Order used by the initial step-size heuristic (Hairer's `iord`).
const HINIT_ORDER: i32 = 8;
/// Accepted steps the dense-output store has room for before it grows: the DE, EF and GH
/// curves take 15-45 steps at rtol 1e-13.
const STORE_CAPACITY: usize = 48;

/// Options of [`integrate`].
#[derive(Debug, Clone, Copy)]
pub struct OdeOptions {
    /// Relative tolerance (per component, scaled by `max(|y_old|, |y_new|)`); must be
    /// finite and `>= 0`.
    pub rtol: f64,
    /// Absolute tolerance; must be finite and `> 0` (it keeps the error weights positive
    /// when a component passes through zero).
    pub atol: f64,
    /// Initial step size (its sign is ignored: the direction is that of `t1 - t0`).
    /// `None` selects Hairer's heuristic.
    pub h_initial: Option<f64>,
    /// Maximum number of attempted steps (accepted plus rejected) before
    /// [`OdeError::MaxSteps`] is returned; must be `> 0`.
    pub max_steps: usize,
    /// Largest step magnitude; `None` means `|t1 - t0|`. Must be `> 0` if given.
    pub h_max: Option<f64>,
}

impl Default for OdeOptions {
    /// `rtol = 1e-12`, `atol = 1e-14`, `max_steps = 100_000`, no initial step, no `h_max`.
    ///
    /// * `rtol = 1e-12` is the accuracy the segregation solutions need for end values of
    ///   shock paths; an 8th-order method reaches it in a few dozen steps on smooth
    ///   problems, and it stays two orders of magnitude above the round-off floor
    ///   (`10 ε ≈ 2e-15`), below which the controller would only chase noise.
    /// * `atol = 1e-14`: states are concentrations of order one, so the absolute
    ///   tolerance matters only for components close to zero; `1e-14` (≈ 50 ε) keeps the
    ///   weights positive there without loosening the relative control elsewhere.
    /// * `max_steps = 100_000` (Hairer's default `nmax`): smooth problems need hundreds
    ///   of steps at most, so this only stops runaway integrations (e.g. near a
    ///   singularity) while keeping the dense-output store bounded (~8 N f64 per step).
    fn default() -> Self {
        Self {
            rtol: 1e-12,
            atol: 1e-14,
            h_initial: None,
            max_steps: 100_000,
            h_max: None,
        }
    }
}

/// Failure of [`integrate`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum OdeError {
    /// The step size needed to meet the tolerance fell below round-off relative to `t`
    /// (`0.1 |h| <= ε |t|`), typically near a singularity of the solution.
    #[error("step size {h:e} too small at t = {t}")]
    StepSizeTooSmall {
        /// Time reached.
        t: f64,
        /// Step size that was about to be tried.
        h: f64,
    },
    /// The right-hand side returned a non-finite value (NaN or ±∞).
    #[error("right-hand side returned a non-finite value at t = {t}")]
    NonFinite {
        /// Time at which the right-hand side was evaluated.
        t: f64,
    },
    /// More than `max_steps` steps were attempted.
    #[error("maximum number of steps ({steps}) exceeded at t = {t}")]
    MaxSteps {
        /// Time reached.
        t: f64,
        /// Number of attempted steps (accepted plus rejected).
        steps: usize,
    },
    /// `t0`, `t1` or a component of `y0` is not finite.
    #[error("non-finite integration interval or initial value (t0 = {t0}, t1 = {t1})")]
    InvalidInterval {
        /// Start of the interval as given.
        t0: f64,
        /// End of the interval as given.
        t1: f64,
    },
    /// An [`OdeOptions`] field is out of range.
    #[error("invalid ODE options: {reason}")]
    InvalidOptions {
        /// Which constraint was violated.
        reason: &'static str,
    },
}

/// Work counters of an integration.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct OdeStats {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected step attempts.
    pub rejected: usize,
    /// Evaluations of the right-hand side (including the initial-step heuristic and the
    /// three dense-output stages per accepted step).
    pub evaluations: usize,
}

/// Result of [`integrate`]: end state, work counters and a dense output of order 7.
#[derive(Debug, Clone)]
pub struct OdeSolution<const N: usize> {
    /// Accepted step points `t_0, t_1, ..., t_n` (monotone in the direction of
    /// integration; `t_n = t1` exactly).
    times: Vec<f64>,
    /// Hairer's `rcont1..rcont8` for each accepted step (`times.len() - 1` entries).
    coeffs: Vec<[[f64; N]; 8]>,
    /// State at `t1`.
    y_end: [f64; N],
    stats: OdeStats,
}

impl<const N: usize> OdeSolution<N> {
    /// Start of the integration, `t0`.
    pub fn t_start(&self) -> f64 {
        self.times[0]
    }

    /// End of the integration: exactly the `t1` given to [`integrate`], or the step point
    /// where [`integrate_until`] stopped.
    pub fn t_end(&self) -> f64 {
        self.times[self.times.len() - 1]
    }

    /// State at [`t_end`](Self::t_end).
    pub fn y_end(&self) -> [f64; N] {
        self.y_end
    }

    /// Work counters.
    pub fn stats(&self) -> OdeStats {
        self.stats
    }

    /// Dense output at `t`, anywhere between `t0` and `t1` (either orientation).
    ///
    /// Uses the 7th-order continuous extension of the step containing `t`, found by binary
    /// search. At accepted step points the value is exactly the stored step value, and
    /// `eval(t_end())` is exactly [`y_end`](Self::y_end).
    ///
    /// `t` outside the interval is clamped to the nearest end (no extrapolation), so that
    /// arguments that miss the interval by round-off (e.g. a computed `t1`) are harmless.
    /// Use [`try_eval`](Self::try_eval) to reject arguments that are really outside.
    /// A NaN `t` gives a NaN result.
    pub fn eval(&self, t: f64) -> [f64; N] {
        if t.is_nan() {
            return [f64::NAN; N];
        }
        let n = self.coeffs.len();
        if n == 0 {
            return self.y_end;
        }
        let (t0, t1) = (self.t_start(), self.t_end());
        let dir = (t1 - t0).signum();
        // Clamp into the interval, measured along the direction of integration.
        if dir * (t - t1) >= 0.0 {
            return self.y_end;
        }
        if dir * (t - t0) <= 0.0 {
            return self.coeffs[0][0];
        }
        // Step k starts at times[k] and is the last one with dir * (times[k] - t) <= 0.
        let k = self.times[1..n].partition_point(|&tb| dir * (tb - t) <= 0.0);
        let t_old = self.times[k];
        let h = self.times[k + 1] - t_old;
        let s = (t - t_old) / h;
        let s1 = 1.0 - s;
        let r = &self.coeffs[k];
        let mut y = [0.0; N];
        for (i, yi) in y.iter_mut().enumerate() {
            let conpar = r[4][i] + s * (r[5][i] + s1 * (r[6][i] + s * r[7][i]));
            *yi = r[0][i] + s * (r[1][i] + s1 * (r[2][i] + s * (r[3][i] + s1 * conpar)));
        }
        y
    }

    /// Like [`eval`](Self::eval), but `None` if `t` is NaN or lies outside `[t0, t1]` by
    /// more than a round-off slack of `64 ε max(|t0|, |t1|)`.
    pub fn try_eval(&self, t: f64) -> Option<[f64; N]> {
        let (t0, t1) = (self.t_start(), self.t_end());
        let (lo, hi) = (t0.min(t1), t0.max(t1));
        let slack = 64.0 * f64::EPSILON * t0.abs().max(t1.abs());
        (t >= lo - slack && t <= hi + slack).then(|| self.eval(t))
    }

    /// Accepted step points `(t_k, y_k)`, from `(t0, y0)` to `(t1, y_end)` inclusive.
    pub fn steps(&self) -> impl Iterator<Item = (f64, [f64; N])> + '_ {
        let n = self.coeffs.len();
        (0..=n).map(move |k| {
            if k < n {
                (self.times[k], self.coeffs[k][0])
            } else {
                (self.times[n], self.y_end)
            }
        })
    }
}

/// Right-hand side wrapper: counts evaluations and turns non-finite values into errors.
struct Rhs<F> {
    f: F,
    evaluations: usize,
}

impl<F> Rhs<F> {
    fn call<const N: usize>(&mut self, t: f64, y: &[f64; N]) -> Result<[f64; N], OdeError>
    where
        F: FnMut(f64, &[f64; N]) -> [f64; N],
    {
        self.evaluations += 1;
        let v = (self.f)(t, y);
        if v.iter().all(|x| x.is_finite()) {
            Ok(v)
        } else {
            Err(OdeError::NonFinite { t })
        }
    }
}

/// `y + h Σ_{j < i} A[i][j] k_j`: the argument of stage `i`.
///
/// A quarter of the entries of `A` below the diagonal are zero (Hairer's `a_{i2}` for
/// `i >= 3`, and others): their terms are skipped, which leaves every sum bit for bit as
/// it was (the same nonzero terms in the same order) and takes a third of the work out of
/// the integrator's inner loop.
#[inline]
fn stage_state<const N: usize>(y: &[f64; N], h: f64, i: usize, k: &[[f64; N]; STAGES]) -> [f64; N] {
    let mut acc = [0.0; N];
    for (&a, kj) in A[i][..i].iter().zip(&k[..i]) {
        if a == 0.0 {
            continue;
        }
        for (s, &v) in acc.iter_mut().zip(kj) {
            *s += a * v;
        }
    }
    let mut out = *y;
    for (o, s) in out.iter_mut().zip(acc) {
        *o += h * s;
    }
    out
}

/// Error weights `atol + rtol max(|y|, |y_new|)`.
fn weight(opts: &OdeOptions, y: f64, y_new: f64) -> f64 {
    opts.atol + opts.rtol * y.abs().max(y_new.abs())
}

fn validate(opts: &OdeOptions) -> Result<(), OdeError> {
    let bad = |reason| Err(OdeError::InvalidOptions { reason });
    if !(opts.rtol.is_finite() && opts.rtol >= 0.0) {
        return bad("rtol must be finite and >= 0");
    }
    if !(opts.atol.is_finite() && opts.atol > 0.0) {
        return bad("atol must be finite and > 0");
    }
    if opts.max_steps == 0 {
        return bad("max_steps must be > 0");
    }
    if let Some(h) = opts.h_initial {
        if !(h.is_finite() && h.abs() > 0.0) {
            return bad("h_initial must be finite and non-zero");
        }
    }
    if let Some(h) = opts.h_max {
        if h.is_nan() || h <= 0.0 {
            return bad("h_max must be > 0");
        }
    }
    Ok(())
}

/// Hairer's initial step-size heuristic (`hinit` in DOP853): a step for which an explicit
/// Euler step would have local error about `0.01` in the weighted norm, refined by an
/// estimate of the second derivative from one trial Euler step.
fn initial_step<const N: usize, F>(
    rhs: &mut Rhs<F>,
    t0: f64,
    y0: &[f64; N],
    f0: &[f64; N],
    dir: f64,
    h_max: f64,
    opts: &OdeOptions,
) -> Result<f64, OdeError>
where
    F: FnMut(f64, &[f64; N]) -> [f64; N],
{
    let sk: [f64; N] = std::array::from_fn(|i| weight(opts, y0[i], y0[i]));
    let dnf: f64 = (0..N).map(|i| (f0[i] / sk[i]).powi(2)).sum();
    let dny: f64 = (0..N).map(|i| (y0[i] / sk[i]).powi(2)).sum();
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    h = h.min(h_max) * dir;
    // One explicit Euler step to estimate the second derivative.
    let y1: [f64; N] = std::array::from_fn(|i| y0[i] + h * f0[i]);
    let f1 = rhs.call(t0 + h, &y1)?;
    let der2 = (0..N)
        .map(|i| ((f1[i] - f0[i]) / sk[i]).powi(2))
        .sum::<f64>()
        .sqrt()
        / h.abs();
    let der12 = der2.max(dnf.sqrt());
    let h1 = if der12 <= 1e-15 {
        1e-6_f64.max(h.abs() * 1e-3)
    } else {
        (0.01 / der12).powf(1.0 / f64::from(HINIT_ORDER))
    };
    Ok((100.0 * h.abs()).min(h1).min(h_max) * dir)
}

/// Integrate y' = f(t, y) from (t0, y0) to t1.
///
/// Dormand–Prince 8(5,3) (Hairer's DOP853) with adaptive steps and a dense output of
/// order 7; see the [module documentation](self). `t1 < t0` integrates backward; `t1 == t0`
/// returns a solution consisting of the single point `(t0, y0)`.
///
/// # Errors
///
/// * [`OdeError::InvalidInterval`] if `t0`, `t1` or a component of `y0` is not finite;
/// * [`OdeError::InvalidOptions`] if `opts` is out of range (see [`OdeOptions`]);
/// * [`OdeError::NonFinite`] as soon as `f` returns a non-finite component (the solver does
///   not retry with a smaller step: a NaN from the right-hand side means the state has
///   left its domain, and it never ends up in the returned solution);
/// * [`OdeError::StepSizeTooSmall`] if the step size falls below round-off relative to
///   `t` (a singularity, or tolerances unreachable in double precision);
/// * [`OdeError::MaxSteps`] if `opts.max_steps` steps were attempted before reaching `t1`.
pub fn integrate<const N: usize, F>(
    f: F,
    t0: f64,
    y0: [f64; N],
    t1: f64,
    opts: &OdeOptions,
) -> Result<OdeSolution<N>, OdeError>
where
    F: FnMut(f64, &[f64; N]) -> [f64; N],
{
    integrate_until(f, t0, y0, t1, opts, |_, _| false)
}

/// Like [`integrate`], but the integration ends after the first accepted step whose end
/// state satisfies `stop(t, y)` (an event, e.g. a sign change of a gap function, then lies
/// inside the last step and is found on the dense output). If `stop` never holds the
/// integration ends at `t1` as with [`integrate`]; [`OdeSolution::t_end`] says where it ended.
pub fn integrate_until<const N: usize, F, S>(
    f: F,
    t0: f64,
    y0: [f64; N],
    t1: f64,
    opts: &OdeOptions,
    mut stop: S,
) -> Result<OdeSolution<N>, OdeError>
where
    F: FnMut(f64, &[f64; N]) -> [f64; N],
    S: FnMut(f64, &[f64; N]) -> bool,
{
    if !(t0.is_finite() && t1.is_finite() && y0.iter().all(|y| y.is_finite())) {
        return Err(OdeError::InvalidInterval { t0, t1 });
    }
    validate(opts)?;

    // Room for the few dozen steps the curves of this crate take, so the store is not
    // reallocated while it grows (longer integrations grow it as usual).
    let mut times = Vec::with_capacity(STORE_CAPACITY + 1);
    times.push(t0);
    let mut sol = OdeSolution {
        times,
        coeffs: Vec::with_capacity(STORE_CAPACITY),
        y_end: y0,
        stats: OdeStats::default(),
    };
    let span = (t1 - t0).abs();
    if span <= 0.0 {
        return Ok(sol);
    }
    let dir = (t1 - t0).signum();
    let h_max = opts.h_max.map_or(span, |h| h.min(span));

    let mut rhs = Rhs { f, evaluations: 0 };
    let mut k = [[0.0; N]; STAGES];
    k[0] = rhs.call(t0, &y0)?;
    let mut h = match opts.h_initial {
        Some(h) => h.abs().min(h_max) * dir,
        None => initial_step(&mut rhs, t0, &y0, &k[0], dir, h_max, opts)?,
    };

    let mut t = t0;
    let mut y = y0;
    let mut attempts = 0usize;
    let mut rejected = 0usize;
    let mut reject = false;
    loop {
        if attempts >= opts.max_steps {
            return Err(OdeError::MaxSteps { t, steps: attempts });
        }
        if 0.1 * h.abs() <= f64::EPSILON * t.abs().max(f64::MIN_POSITIVE) {
            return Err(OdeError::StepSizeTooSmall { t, h });
        }
        // Stretch the step to t1 if it would end within 1% of a step from it.
        let last = dir * (t + 1.01 * h - t1) >= 0.0;
        let t_new = if last { t1 } else { t + h };
        // Use the step actually representable in floating point.
        h = t_new - t;
        attempts += 1;

        // Stages 2..12 of the 8th-order step (stage 1 is the FSAL value in k[0]).
        for i in 1..STEP_STAGES {
            let yi = stage_state(&y, h, i, &k);
            k[i] = rhs.call(t + C[i] * h, &yi)?;
        }
        let y_new = stage_state(&y, h, FSAL, &k);

        // DOP853 error estimate: the 5th-order difference `err` corrected by the
        // 3rd-order difference `err2`, err_total = |h| err² / sqrt(N (err² + 0.01 err2²)).
        let mut err = 0.0;
        let mut err2 = 0.0;
        for n in 0..N {
            let sk = weight(opts, y[n], y_new[n]);
            let mut incr = 0.0; // Σ b_j k_j
            let mut e5 = 0.0;
            for j in 0..STEP_STAGES {
                // b_j and er_j are both zero for Hairer's stages 2-5.
                if B[j] == 0.0 && ER5[j] == 0.0 {
                    continue;
                }
                incr += B[j] * k[j][n];
                e5 += ER5[j] * k[j][n];
            }
            let e3 = BHH.iter().fold(incr, |acc, &(j, b)| acc - b * k[j][n]);
            err += (e5 / sk).powi(2);
            err2 += (e3 / sk).powi(2);
        }
        let mut deno = err + 0.01 * err2;
        if deno <= 0.0 {
            deno = 1.0;
        }
        let mut err = h.abs() * err * (1.0 / (N as f64 * deno)).sqrt();
        if !(err.is_finite() && y_new.iter().all(|v| v.is_finite())) {
            // Overflow in the error norm or the state: reject with the largest decrease.
            err = f64::INFINITY;
        }

        let fac11 = err.powf(CONTROLLER_EXPONENT);
        if err <= 1.0 {
            // Accepted: FSAL stage, then the three dense-output stages.
            k[FSAL] = rhs.call(t_new, &y_new)?;
            for i in FSAL + 1..STAGES {
                let yi = stage_state(&y, h, i, &k);
                k[i] = rhs.call(t + C[i] * h, &yi)?;
            }
            let mut r = [[0.0; N]; 8];
            for n in 0..N {
                let ydiff = y_new[n] - y[n];
                let bspl = h * k[0][n] - ydiff;
                r[0][n] = y[n];
                r[1][n] = ydiff;
                r[2][n] = bspl;
                r[3][n] = ydiff - h * k[FSAL][n] - bspl;
                for (m, dm) in D.iter().enumerate() {
                    let mut acc = 0.0;
                    // Stages 1..=4 have no weight in the dense output (zeros skipped as
                    // in `stage_state`).
                    for (&d, kj) in dm.iter().zip(&k) {
                        if d != 0.0 {
                            acc += d * kj[n];
                        }
                    }
                    r[4 + m][n] = h * acc;
                }
            }
            sol.coeffs.push(r);
            sol.times.push(t_new);

            t = t_new;
            y = y_new;
            k[0] = k[FSAL];
            if last || stop(t, &y) {
                break;
            }
            let fac = (fac11 / SAFETY).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
            let mut h_new = (h / fac).abs().min(h_max);
            if reject {
                // No increase right after a rejection.
                h_new = h_new.min(h.abs());
            }
            h = h_new * dir;
            reject = false;
        } else {
            h /= (1.0 / FAC_MIN).min(fac11 / SAFETY);
            reject = true;
            rejected += 1;
        }
    }

    sol.y_end = y;
    sol.stats = OdeStats {
        steps: sol.coeffs.len(),
        rejected,
        evaluations: rhs.evaluations,
    };
    Ok(sol)
}
