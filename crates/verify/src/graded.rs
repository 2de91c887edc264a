//! Section 6, the normally graded inflow problem: regime (figure 11), key points, E and F
//! through the ODEs, the curves DE and EF, waves, phi(xi, psi), phi_F (6.9), the ratio
//! (6.28)-(6.29) and its inverse (6.32). The pinched structure below psi_A* is in
//! [`crate::pinched`].

use segflux_generic::{
    analyse, load_flux, solve_graded, Field, Flux, FluxAnalysis, GradedSolution,
};

use crate::check::{Case, Checks, Quantity};
use crate::fields::{compare_field, compare_waves, Problem};
use crate::pinched::{compare_continuity_across_lower_limit, compare_pinched};
use crate::{Grid, ALGEBRAIC_TOL, CONDITIONING_FACTOR, ODE_TOL};

/// Distance of the boundary neighbours from the figure 11 boundary (6.26).
const BOUNDARY_STEP: f64 = 1e-7;
/// The neighbours of the lower limit psi_A*, relative to it: 1 % above and below, far
/// enough that rounding never puts them on the other side.
const LOWER_LIMIT_NEIGHBOURS: [f64; 2] = [1.01, 0.99];
/// Boundaries and limits are only probed where psi_A is physically meaningful.
const SMALLEST_PSI_A: f64 = 1e-6;
/// Points per curve at which DE, EF and GH are compared (plus one).
pub(crate) const CURVE_POINTS: usize = 32;

#[allow(clippy::too_many_arguments)]
pub(crate) fn compare_graded_case(
    ck: &mut Checks,
    grid: &Grid,
    case: &Case,
    sr: f64,
    flux: &dyn Flux,
    ga: &FluxAnalysis,
    with_field: bool,
) {
    let g = case.gamma;
    let mut psi_as = grid.psi_as.clone();
    let b = segflux_cubic::graded_boundary(g);
    let lower = segflux_cubic::graded_lower_limit(g);
    if b > SMALLEST_PSI_A && b < 1.0 - 2.0 * BOUNDARY_STEP {
        psi_as.extend([b - BOUNDARY_STEP, b + BOUNDARY_STEP]);
    }
    if lower > SMALLEST_PSI_A {
        psi_as.extend(LOWER_LIMIT_NEIGHBOURS.map(|r| lower * r));
    }
    for &psi_a in &psi_as {
        let case = case.with(format_args!("psi_A={psi_a} S_r={sr}"));
        let at = case.label.as_str();
        let gs = solve_graded(flux, ga, psi_a, sr);
        let cs = segflux_cubic::solve_graded(g, psi_a, sr);
        let (gs, cs) = match (gs, cs) {
            (Ok(a), Ok(b)) => (a, b),
            (a, b) => {
                ck.get(Quantity::GradedKeyPoints).fail(
                    at,
                    format!("generic {:?}, closed form {:?}", a.err(), b.err()),
                );
                continue;
            }
        };
        // The neighbours of psi_A*: both engines gave a solution there (the pinched
        // structure below, regime (c) above).
        if (psi_a > lower * 1.005 && psi_a < lower * 1.02)
            || (psi_a < lower * 0.995 && psi_a > lower * 0.98)
        {
            ck.get(Quantity::GradedLowerLimit).agree();
        }
        ck.get(Quantity::GradedRegime)
            .same(at, gs.regime, segflux_cubic::graded_regime(g, psi_a));
        if gs.regime != cs.regime {
            continue;
        }
        compare_graded(
            ck,
            &case,
            flux,
            &gs,
            &cs,
            with_field && grid.psi_as.contains(&psi_a),
            grid.field_points,
        );
        if let (Some(a), Ok(b)) = (gs.phi_f, segflux_cubic::phi_f(g, psi_a)) {
            ck.get(Quantity::PhiF).num(at, a, b);
        }
    }
    if lower > SMALLEST_PSI_A {
        compare_continuity_across_lower_limit(ck, case, sr, flux, ga, lower);
    }
}

fn compare_graded(
    ck: &mut Checks,
    case: &Case,
    flux: &dyn Flux,
    gs: &GradedSolution,
    cs: &GradedSolution,
    field: bool,
    n: usize,
) {
    let at = case.label.as_str();
    let base = ck.allowance;
    if gs.regime.has_non_centred_fan() {
        // F + (1 - phi) F' at phi_D ~ (2 gamma - 1)^3 (see CONDITIONING_FACTOR).
        let m = (2.0 * case.gamma - 1.0).abs();
        ck.allowance = base + CONDITIONING_FACTOR * f64::EPSILON / (m * m * m);
    }
    let c_tol = if gs.regime.has_non_centred_fan() {
        ODE_TOL
    } else {
        ALGEBRAIC_TOL
    };
    let chk = ck.get(Quantity::GradedKeyPoints);
    chk.point(&case.at("A"), Some(gs.a), Some(cs.a));
    chk.point(&case.at("B"), Some(gs.b), Some(cs.b));
    chk.point(&case.at("C"), Some(gs.c), Some(cs.c));
    chk.point(&case.at("D"), gs.d, cs.d);
    chk.opt(&case.at("phi_top"), Some(gs.phi_top), Some(cs.phi_top));
    chk.opt(&case.at("phi_f"), gs.phi_f, cs.phi_f);
    let ode = ck.get(Quantity::GradedOde);
    ode.point(&case.at("E"), gs.e, cs.e);
    ode.num_tol(&case.at("F xi"), gs.f.xi, cs.f.xi, c_tol);
    ode.num_tol(&case.at("F psi"), gs.f.psi, cs.f.psi, c_tol);
    ck.get(Quantity::GradedPhiE).opt(at, gs.phi_e, cs.phi_e);
    compare_pinched(ck, case, gs, cs);
    if let (Some(gd), Some(cd), Some(ge), Some(ce)) = (&gs.de, &cs.de, &gs.ef, &cs.ef) {
        for k in 0..=CURVE_POINTS {
            let p = cd.lo + (cd.hi - cd.lo) * k as f64 / CURVE_POINTS as f64;
            ck.get(Quantity::GradedDe).num(
                &case.at(format_args!("phi={p}")),
                gd.eval(p),
                cd.eval(p),
            );
        }
        for k in 0..=CURVE_POINTS {
            let p = ce.lo + (ce.hi - ce.lo) * k as f64 / CURVE_POINTS as f64;
            ck.get(Quantity::GradedEf).num(
                &case.at(format_args!("phi={p}")),
                ge.eval(p),
                ce.eval(p),
            );
        }
    }
    compare_waves(
        ck,
        Quantity::GradedWaves,
        Problem::Graded,
        at,
        &gs.waves,
        &cs.waves,
    );
    if field {
        let cubic = segflux_cubic::Cubic::new(case.gamma).expect("gamma");
        // In regime (c) the non-centred fan's values come through the integrated DE.
        let tol = if gs.regime.has_non_centred_fan() {
            ODE_TOL
        } else {
            ALGEBRAIC_TOL
        };
        compare_field(
            ck,
            Quantity::GradedPhiAt,
            at,
            n,
            1.3 * gs.f.xi,
            tol,
            |xi, psi| {
                (
                    gs.phi_at(flux, xi, psi).ok(),
                    cs.phi_at(&cubic, xi, psi).ok(),
                )
            },
        );
    }
    ck.allowance = base;
}

pub(crate) fn compare_ratio(ck: &mut Checks, case: &Case, flux: &dyn Flux, ga: &FluxAnalysis) {
    for psi_a in [0.3, 0.5, 0.7, 0.95] {
        if let Ok(s) = solve_graded(flux, ga, psi_a, 1.0) {
            ck.get(Quantity::Ratio).num(
                &case.at(format_args!("psi_A={psi_a}")),
                s.c.xi / s.b.xi,
                segflux_cubic::ratio_xi_c_xi_b(case.gamma, psi_a),
            );
        }
    }
}

/// The inverse of (6.28)-(6.29), section 6.3: gamma from a measured normalised ratio, by
/// bisection of the generic ratio over gamma (the ratio increases with gamma).
pub(crate) fn compare_gamma_from_ratio(ck: &mut Checks) {
    let psi_a = 0.5;
    let generic_ratio = |g: f64| -> Option<f64> {
        let f = load_flux("cubic", &[format!("gamma={g}")]).ok()?;
        let a = analyse(&f).ok()?;
        let s = solve_graded(&f, &a, psi_a, 1.0).ok()?;
        Some(s.c.xi / s.b.xi / ((1.0 - psi_a) / psi_a))
    };
    for target in [1.2, 1.5, 1.86, 2.5, 3.3, 3.9] {
        let chk = ck.get(Quantity::GammaFromRatio);
        let (mut lo, mut hi) = (1e-9, 1.0);
        let mut failed = None;
        for _ in 0..60 {
            let m = 0.5 * (lo + hi);
            match generic_ratio(m) {
                Some(r) if r < target => lo = m,
                Some(_) => hi = m,
                None => {
                    failed = Some(m);
                    break;
                }
            }
        }
        if let Some(m) = failed {
            chk.fail(
                &format!("ratio={target}"),
                format!("generic graded solve failed at gamma={m}"),
            );
            continue;
        }
        match segflux_cubic::gamma_from_ratio(target) {
            Ok(c) => chk.num(&format!("ratio={target}"), 0.5 * (lo + hi), c),
            Err(e) => chk.fail(&format!("ratio={target}"), e.to_string()),
        }
    }
}
