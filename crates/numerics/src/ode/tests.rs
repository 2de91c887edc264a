//! Tests of the DOP853 tableau and integrator.

use super::tableau::{A, B, BHH, C, D, ER5, FSAL, STAGES, STEP_STAGES};
use super::*;
use approx::assert_abs_diff_eq;
use proptest::prelude::*;

/// Round-off slack for identities of the tableau: the coefficients are 30-digit decimals
/// rounded to f64 and summed in up to 16 terms of magnitude up to ~530, so sums are exact
/// to a few hundred ulps of the largest term, far below any real typo (>= 1e-10).
const TABLEAU_TOL: f64 = 1e-12;

/// Accuracy demanded of end values at the default rtol 1e-12: the brief's target is
/// 1e-12 relative; global error accumulates over ~30-100 steps, so allow 5e-12.
const END_REL_TOL: f64 = 5e-12;

/// Tolerance used for the dense-output checks.
const DENSE_RTOL: f64 = 1e-13;
/// Accuracy demanded of the 7th-order dense output at rtol = 1e-13: the brief's target
/// is ~1e-11 relative (one order below the 8th-order step values).
const DENSE_REL_TOL: f64 = 1e-11;
/// Number of interior points at which the dense output is checked.
const DENSE_POINTS: usize = 1000;

fn opts(rtol: f64) -> OdeOptions {
    OdeOptions {
        rtol,
        ..OdeOptions::default()
    }
}

/// Mixed error |a - b| / max(|b|, 1): relative for large values, absolute near zero
/// (sin and cos cross zero, where a purely relative error is meaningless).
fn mixed_err(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1.0)
}

/// Max mixed error of the dense output at `DENSE_POINTS` interior points, against `exact`.
fn dense_err<const N: usize>(
    sol: &OdeSolution<N>,
    exact: impl Fn(f64) -> [f64; N],
    rel: bool,
) -> f64 {
    let (t0, t1) = (sol.t_start(), sol.t_end());
    let mut worst = 0.0_f64;
    for i in 1..=DENSE_POINTS {
        let t = t0 + (t1 - t0) * i as f64 / (DENSE_POINTS + 1) as f64;
        let (y, e) = (sol.eval(t), exact(t));
        for n in 0..N {
            let err = if rel {
                ((y[n] - e[n]) / e[n]).abs()
            } else {
                mixed_err(y[n], e[n])
            };
            worst = worst.max(err);
        }
    }
    worst
}

fn end_err<const N: usize>(sol: &OdeSolution<N>, exact: [f64; N], rel: bool) -> f64 {
    let y = sol.y_end();
    (0..N)
        .map(|n| {
            if rel {
                ((y[n] - exact[n]) / exact[n]).abs()
            } else {
                mixed_err(y[n], exact[n])
            }
        })
        .fold(0.0, f64::max)
}

// ---------------------------------------------------------------------------------------
// Tableau

#[test]
fn row_sums_of_a_equal_c_for_all_sixteen_stages() {
    for i in 0..STAGES {
        let s: f64 = A[i].iter().sum();
        assert_abs_diff_eq!(s, C[i], epsilon = TABLEAU_TOL);
        // Explicit method: strictly lower triangular.
        assert!(
            A[i][i..].iter().all(|a| a.abs() < f64::MIN_POSITIVE),
            "row {i}"
        );
    }
    // The nodes that ode_solvers 0.6.2 gets wrong.
    assert_abs_diff_eq!(C[11], 1.0, epsilon = 0.0);
    assert_abs_diff_eq!(C[FSAL], 1.0, epsilon = 0.0);
}

#[test]
fn weights_satisfy_quadrature_conditions_to_order_8() {
    // Σ b_j = 1 and, more strongly, Σ b_j c_j^q = 1/(q+1) for q < 8.
    for q in 0..8 {
        let s: f64 = (0..STEP_STAGES).map(|j| B[j] * C[j].powi(q)).sum();
        assert_abs_diff_eq!(s, 1.0 / f64::from(q + 1), epsilon = TABLEAU_TOL);
    }
    // Σ b_j a_jk c_k = 1/6 (third-order tree), exercising the interior of A.
    let s: f64 = (0..STEP_STAGES)
        .map(|j| B[j] * (0..j).map(|m| A[j][m] * C[m]).sum::<f64>())
        .sum();
    assert_abs_diff_eq!(s, 1.0 / 6.0, epsilon = TABLEAU_TOL);
}

#[test]
fn embedded_estimators_are_consistent() {
    // er = b - b̂5 and b̂3 are both weights of consistent methods: Σ er = 0, Σ bhh = 1.
    let s5: f64 = ER5.iter().sum();
    assert_abs_diff_eq!(s5, 0.0, epsilon = TABLEAU_TOL);
    let s3: f64 = BHH.iter().map(|&(_, b)| b).sum();
    assert_abs_diff_eq!(s3, 1.0, epsilon = TABLEAU_TOL);
    // Dense output rows: rcont5..8 are combinations of stage differences → Σ d = 0.
    for (m, row) in D.iter().enumerate() {
        let s: f64 = row.iter().sum();
        assert!(s.abs() < 1e-9, "D row {m} sums to {s}");
    }
}

// ---------------------------------------------------------------------------------------
// Exact solutions

fn power_law(t: f64) -> [f64; 1] {
    [t.powf(-8.0 / 3.0)]
}

fn power_law_rhs(t: f64, y: &[f64; 1]) -> [f64; 1] {
    [-8.0 * y[0] / (3.0 * t)]
}

#[test]
fn power_law_forward() {
    let sol = integrate(power_law_rhs, 1.0, [1.0], 10.0, &OdeOptions::default()).unwrap();
    let e = end_err(&sol, power_law(10.0), true);
    println!("power law fwd: end rel err {e:.2e}, {:?}", sol.stats());
    assert!(e < END_REL_TOL, "end error {e:e}");
    assert!(sol.t_end().to_bits() == 10.0_f64.to_bits());

    let sol = integrate(power_law_rhs, 1.0, [1.0], 10.0, &opts(DENSE_RTOL)).unwrap();
    let d = dense_err(&sol, power_law, true);
    println!("power law fwd: dense rel err {d:.2e}, {:?}", sol.stats());
    assert!(d < DENSE_REL_TOL, "dense error {d:e}");
}

#[test]
fn cosine_non_autonomous() {
    let f = |t: f64, _y: &[f64; 1]| [t.cos()];
    let exact = |t: f64| [t.sin()];
    let sol = integrate(f, 0.0, [0.0], 10.0, &OdeOptions::default()).unwrap();
    let e = end_err(&sol, exact(10.0), false);
    println!("cos: end err {e:.2e}, {:?}", sol.stats());
    assert!(e < END_REL_TOL, "end error {e:e}");

    let sol = integrate(f, 0.0, [0.0], 10.0, &opts(DENSE_RTOL)).unwrap();
    let d = dense_err(&sol, exact, false);
    println!("cos: dense err {d:.2e}, {:?}", sol.stats());
    assert!(d < DENSE_REL_TOL, "dense error {d:e}");
}

#[test]
fn rotation_system() {
    let f = |_t: f64, y: &[f64; 2]| [-y[1], y[0]];
    let exact = |t: f64| [t.cos(), t.sin()];
    let sol = integrate(f, 0.0, [1.0, 0.0], 20.0, &OdeOptions::default()).unwrap();
    let e = end_err(&sol, exact(20.0), false);
    println!("rotation: end err {e:.2e}, {:?}", sol.stats());
    assert!(e < END_REL_TOL, "end error {e:e}");

    let sol = integrate(f, 0.0, [1.0, 0.0], 20.0, &opts(DENSE_RTOL)).unwrap();
    let d = dense_err(&sol, exact, false);
    println!("rotation: dense err {d:.2e}, {:?}", sol.stats());
    assert!(d < DENSE_REL_TOL, "dense error {d:e}");
}

#[test]
fn backward_integration() {
    // Power law from t = 10 back to t = 1: the solution grows by a factor 464.
    let sol = integrate(
        power_law_rhs,
        10.0,
        power_law(10.0),
        1.0,
        &OdeOptions::default(),
    )
    .unwrap();
    let e = end_err(&sol, [1.0], true);
    println!("power law bwd: end rel err {e:.2e}, {:?}", sol.stats());
    assert!(e < END_REL_TOL, "end error {e:e}");
    assert!(sol.t_end().to_bits() == 1.0_f64.to_bits());
    assert!(sol.t_start().to_bits() == 10.0_f64.to_bits());

    let sol = integrate(power_law_rhs, 10.0, power_law(10.0), 1.0, &opts(DENSE_RTOL)).unwrap();
    let d = dense_err(&sol, power_law, true);
    println!("power law bwd: dense rel err {d:.2e}, {:?}", sol.stats());
    assert!(d < DENSE_REL_TOL, "dense error {d:e}");

    // Non-autonomous backward: y' = cos t from t = 10 to t = -2.
    let f = |t: f64, _y: &[f64; 1]| [t.cos()];
    let sol = integrate(f, 10.0, [10.0_f64.sin()], -2.0, &opts(DENSE_RTOL)).unwrap();
    let e = end_err(&sol, [(-2.0_f64).sin()], false);
    let d = dense_err(&sol, |t| [t.sin()], false);
    println!(
        "cos bwd: end err {e:.2e}, dense err {d:.2e}, {:?}",
        sol.stats()
    );
    assert!(e < END_REL_TOL, "end error {e:e}");
    assert!(d < DENSE_REL_TOL, "dense error {d:e}");
    // Step points decrease monotonically.
    let ts: Vec<f64> = sol.steps().map(|(t, _)| t).collect();
    assert!(ts.windows(2).all(|w| w[1] < w[0]));
}

// ---------------------------------------------------------------------------------------
// Order and work

/// Tightening rtol by 100 must reduce the global error by at least this factor. For a
/// method of order p with the error-per-step controller, the global error scales about
/// like rtol^(p/(p+1)) ≈ rtol^0.89, i.e. ~60x per 100x; 20 leaves margin while still
/// failing for any controller or tableau defect that degrades the order below ~4.
const ORDER_MIN_GAIN: f64 = 20.0;

#[test]
fn error_scales_with_tolerance() {
    let f = |t: f64, y: &[f64; 2]| [y[1], -y[0] + 0.1 * t.sin()];
    // Reference at tight tolerance against which the looser runs are measured; its own
    // error (~1e-13) is far below the looser errors compared here (>= 1e-10).
    let reference = integrate(f, 0.0, [1.0, 0.0], 15.0, &opts(1e-14))
        .unwrap()
        .y_end();
    let mut prev: Option<(f64, usize)> = None;
    for rtol in [1e-6, 1e-8, 1e-10] {
        let sol = integrate(f, 0.0, [1.0, 0.0], 15.0, &opts(rtol)).unwrap();
        let e = end_err(&sol, reference, false);
        let steps = sol.stats().steps;
        println!("rtol {rtol:e}: err {e:.2e}, steps {steps}");
        if let Some((pe, ps)) = prev {
            assert!(pe / e > ORDER_MIN_GAIN, "gain {} at rtol {rtol:e}", pe / e);
            // Order 8: 100x tighter costs ~100^(1/8) ≈ 1.8x more steps, not 10x.
            assert!(steps > ps && (steps as f64) < 3.0 * ps as f64);
        }
        prev = Some((e, steps));
    }
}

/// Accepted-step band for y' = cos t on [0, 10] at the default tolerances (measured: 45 steps,
/// 0 rejections; band ±20%). A controller regression (e.g. wrong exponent or safety factor) moves
/// the count outside it.
const COS_STEPS_BAND: (usize, usize) = (36, 54);

#[test]
fn work_is_pinned_on_reference_case() {
    let f = |t: f64, _y: &[f64; 1]| [t.cos()];
    let sol = integrate(f, 0.0, [0.0], 10.0, &OdeOptions::default()).unwrap();
    let s = sol.stats();
    println!("work: {s:?}");
    assert!(
        (COS_STEPS_BAND.0..=COS_STEPS_BAND.1).contains(&s.steps),
        "steps {} outside {COS_STEPS_BAND:?}",
        s.steps
    );
    assert!(s.rejected <= 3, "rejected {}", s.rejected);
    // 1 initial + 1 hinit + 15 per accepted step + 11 per rejected attempt.
    assert_eq!(s.evaluations, 2 + 15 * s.steps + 11 * s.rejected);
    assert_eq!(sol.steps().count(), s.steps + 1);
}

// ---------------------------------------------------------------------------------------
// Failures

#[test]
fn blow_up_is_an_error_not_nan() {
    // y' = y², y(0) = 1: y = 1/(1 - t) blows up at t = 1.
    let r = integrate(
        |_t, y: &[f64; 1]| [y[0] * y[0]],
        0.0,
        [1.0],
        2.0,
        &OdeOptions::default(),
    );
    println!("blow-up: {r:?}");
    match r {
        Err(OdeError::NonFinite { t }) | Err(OdeError::StepSizeTooSmall { t, .. }) => {
            // The last accepted step may land a hair past the pole (the discrete solution does
            // not see it), but the failure must be reported at the singularity.
            assert!((t - 1.0).abs() < 1e-6, "stopped at {t}");
        }
        other => panic!("expected an error, got {other:?}"),
    }
}

#[test]
fn nan_from_rhs_is_reported() {
    let r = integrate(
        |t, _y: &[f64; 1]| [if t > 0.5 { f64::NAN } else { 1.0 }],
        0.0,
        [0.0],
        1.0,
        &OdeOptions::default(),
    );
    assert!(matches!(r, Err(OdeError::NonFinite { t }) if t > 0.5));
}

#[test]
fn invalid_inputs_are_rejected() {
    let f = |_t: f64, y: &[f64; 1]| [y[0]];
    let o = OdeOptions::default();
    assert!(matches!(
        integrate(f, f64::NAN, [1.0], 1.0, &o),
        Err(OdeError::InvalidInterval { .. })
    ));
    assert!(matches!(
        integrate(f, 0.0, [1.0], f64::INFINITY, &o),
        Err(OdeError::InvalidInterval { .. })
    ));
    assert!(matches!(
        integrate(f, 0.0, [f64::NAN], 1.0, &o),
        Err(OdeError::InvalidInterval { .. })
    ));
    let bad = OdeOptions { atol: 0.0, ..o };
    assert!(matches!(
        integrate(f, 0.0, [1.0], 1.0, &bad),
        Err(OdeError::InvalidOptions { .. })
    ));
    let bad = OdeOptions { rtol: -1.0, ..o };
    assert!(matches!(
        integrate(f, 0.0, [1.0], 1.0, &bad),
        Err(OdeError::InvalidOptions { .. })
    ));
    let bad = OdeOptions {
        h_max: Some(0.0),
        ..o
    };
    assert!(matches!(
        integrate(f, 0.0, [1.0], 1.0, &bad),
        Err(OdeError::InvalidOptions { .. })
    ));
}

#[test]
fn max_steps_is_enforced() {
    let o = OdeOptions {
        max_steps: 5,
        ..OdeOptions::default()
    };
    let r = integrate(|t, _y: &[f64; 1]| [t.cos()], 0.0, [0.0], 100.0, &o);
    assert!(
        matches!(r, Err(OdeError::MaxSteps { steps: 5, .. })),
        "{r:?}"
    );
}

// ---------------------------------------------------------------------------------------
// Options and solution access

#[test]
fn empty_interval_gives_single_point() {
    let sol = integrate(
        |_t, y: &[f64; 1]| [y[0]],
        2.0,
        [3.0],
        2.0,
        &OdeOptions::default(),
    )
    .unwrap();
    assert_eq!(sol.stats(), OdeStats::default());
    assert_eq!(sol.steps().count(), 1);
    assert_abs_diff_eq!(sol.eval(2.0)[0], 3.0, epsilon = 0.0);
    assert_abs_diff_eq!(sol.y_end()[0], 3.0, epsilon = 0.0);
}

#[test]
fn h_max_and_h_initial_are_respected() {
    let h_max = 0.05;
    let o = OdeOptions {
        h_max: Some(h_max),
        h_initial: Some(-1e-3), // sign is ignored
        ..OdeOptions::default()
    };
    let sol = integrate(|t, _y: &[f64; 1]| [t.cos()], 0.0, [0.0], 1.0, &o).unwrap();
    let ts: Vec<f64> = sol.steps().map(|(t, _)| t).collect();
    assert_abs_diff_eq!(ts[1] - ts[0], 1e-3, epsilon = 1e-15);
    assert!(ts.windows(2).all(|w| w[1] - w[0] <= h_max * (1.0 + 1e-12)));
    assert!(sol.stats().steps >= 20);
    assert_abs_diff_eq!(sol.y_end()[0], 1.0_f64.sin(), epsilon = 1e-12);
}

#[test]
fn eval_matches_step_points_and_clamps() {
    let f = |_t: f64, y: &[f64; 2]| [-y[1], y[0]];
    let sol = integrate(f, 0.0, [1.0, 0.0], 3.0, &OdeOptions::default()).unwrap();
    for (t, y) in sol.steps() {
        let e = sol.eval(t);
        assert_abs_diff_eq!(e[0], y[0], epsilon = 0.0);
        assert_abs_diff_eq!(e[1], y[1], epsilon = 0.0);
    }
    // Clamping: slightly (and far) outside returns the end values, no extrapolation.
    assert_abs_diff_eq!(sol.eval(3.0 + 1e-14)[0], sol.y_end()[0], epsilon = 0.0);
    assert_abs_diff_eq!(sol.eval(-1.0)[0], 1.0, epsilon = 0.0);
    assert!(sol.try_eval(3.0 + 1e-15).is_some());
    assert!(sol.try_eval(3.1).is_none());
    assert!(sol.try_eval(-0.1).is_none());
    assert!(sol.try_eval(f64::NAN).is_none());
    assert!(sol.eval(f64::NAN)[0].is_nan());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// y' = λ y on random intervals in either direction matches exp(λ (t - t0)) at the
    /// end and at a random interior point. The tolerance 1e-10 (relative, on values up to
    /// e^9) covers the accumulated global error at rtol 1e-12 with margin.
    #[test]
    fn linear_growth_and_decay(lambda in -3.0f64..3.0, t0 in -2.0f64..2.0, dt in -3.0f64..3.0, frac in 0.0f64..1.0) {
        prop_assume!(dt.abs() > 1e-3);
        let t1 = t0 + dt;
        let sol = integrate(|_t, y: &[f64; 1]| [lambda * y[0]], t0, [1.0], t1, &OdeOptions::default()).unwrap();
        let exact = (lambda * (t1 - t0)).exp();
        prop_assert!(((sol.y_end()[0] - exact) / exact).abs() < 1e-10);
        let tm = t0 + frac * dt;
        let em = (lambda * (tm - t0)).exp();
        prop_assert!(((sol.eval(tm)[0] - em) / em).abs() < 1e-10);
    }
}
