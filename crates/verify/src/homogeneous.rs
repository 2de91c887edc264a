//! Section 5, the homogeneous inflow problem: regime (figure 8), key points, xi_F (5.14),
//! waves, phi(xi, psi), and continuity across the figure 8 boundaries.

use segflux_generic::{solve_homogeneous, Field, Flux, FluxAnalysis, HomogeneousSolution};

use crate::check::{Case, Checks, Quantity};
use crate::fields::{compare_field, compare_waves, Problem};
use crate::{Grid, ALGEBRAIC_TOL, BOUNDARY_EPS};

/// Distance of the boundary neighbours from a figure 8 boundary (and twice it for the
/// linear extrapolation); see [`crate::CONTINUITY_TOL`].
const BOUNDARY_STEP: f64 = 1e-7;

pub(crate) fn compare_homogeneous_case(
    ck: &mut Checks,
    grid: &Grid,
    case: &Case,
    sr: f64,
    flux: &dyn Flux,
    ga: &FluxAnalysis,
    with_field: bool,
) {
    let g = case.gamma;
    let mut phi0s = grid.phi0s.clone();
    // Both sides of the figure 8 boundaries.
    let mut boundaries = Vec::new();
    if let (Some(pd), Some(pi)) = (segflux_cubic::phi_d(g), segflux_cubic::phi_inf(g)) {
        for b in [pd, pi] {
            if b > 2.0 * BOUNDARY_STEP && b < 1.0 - 2.0 * BOUNDARY_STEP {
                phi0s.extend([b - BOUNDARY_STEP, b + BOUNDARY_STEP]);
                boundaries.push(b);
            }
        }
    }
    for &phi0 in &phi0s {
        let case = case.with(format_args!("phi0={phi0} S_r={sr}"));
        let at = case.label.as_str();
        let gs = solve_homogeneous(flux, ga, phi0, sr);
        let cs = segflux_cubic::solve_homogeneous(g, phi0, sr);
        let (gs, cs) = match (gs, cs) {
            (Ok(a), Ok(b)) => (a, b),
            (a, b) => {
                ck.get(Quantity::HomogeneousKeyPoints).fail(
                    at,
                    format!("generic {:?}, closed form {:?}", a.err(), b.err()),
                );
                continue;
            }
        };
        // Exactly on a figure 8 boundary (phi0 = phi_D or phi_inf to rounding, e.g.
        // gamma = 0.625, phi0 = 0.6 = phi_D) the two structures coincide and rounding picks
        // the label: there the same solution is required, not the same name.
        let on_boundary = [segflux_cubic::phi_d(g), segflux_cubic::phi_inf(g)]
            .iter()
            .flatten()
            .any(|b| (b - phi0).abs() <= BOUNDARY_EPS);
        if gs.regime != cs.regime && on_boundary {
            ck.get(Quantity::HomogeneousRegime).agree();
            ck.get(Quantity::HomogeneousContinuity).num(
                &format!("{at} on the boundary, xi_F"),
                gs.xi_f,
                cs.xi_f,
            );
            continue;
        }
        ck.get(Quantity::HomogeneousRegime).same(
            at,
            gs.regime,
            segflux_cubic::homogeneous_regime(g, phi0),
        );
        if gs.regime != cs.regime {
            continue;
        }
        compare_homogeneous(
            ck,
            &case,
            flux,
            &gs,
            &cs,
            with_field && grid.phi0s.contains(&phi0),
            grid.field_points,
        );
    }
    for b in boundaries {
        // Linear extrapolation to the boundary from each side: generic from below, closed
        // form from above.
        let g_at = |p: f64| solve_homogeneous(flux, ga, p, sr).ok().map(|s| s.xi_f);
        let c_at = |p: f64| {
            segflux_cubic::solve_homogeneous(g, p, sr)
                .ok()
                .map(|s| s.xi_f)
        };
        let chk = ck.get(Quantity::HomogeneousContinuity);
        let label = case.at(format_args!("boundary phi0={b} S_r={sr} xi_F"));
        match (
            g_at(b - BOUNDARY_STEP),
            g_at(b - 2.0 * BOUNDARY_STEP),
            c_at(b + BOUNDARY_STEP),
            c_at(b + 2.0 * BOUNDARY_STEP),
        ) {
            (Some(l1), Some(l2), Some(r1), Some(r2)) => {
                // Infinite on a side (gamma = 1): compared as such.
                let extrapolate = |a: f64, b: f64| if a.is_finite() { 2.0 * a - b } else { a };
                chk.num(&label, extrapolate(l1, l2), extrapolate(r1, r2))
            }
            other => chk.fail(&label, format!("a side failed to solve: {other:?}")),
        }
    }
}

fn compare_homogeneous(
    ck: &mut Checks,
    case: &Case,
    flux: &dyn Flux,
    gs: &HomogeneousSolution,
    cs: &HomogeneousSolution,
    field: bool,
    n: usize,
) {
    let at = case.label.as_str();
    let chk = ck.get(Quantity::HomogeneousKeyPoints);
    chk.point(&case.at("A"), Some(gs.a), Some(cs.a));
    chk.point(&case.at("B"), Some(gs.b), Some(cs.b));
    chk.point(&case.at("E"), gs.e, cs.e);
    chk.point(&case.at("F"), Some(gs.f), Some(cs.f));
    chk.opt(&case.at("phi_fan"), gs.phi_fan, cs.phi_fan);
    chk.opt(&case.at("phi0°"), gs.phi0_image, cs.phi0_image);
    ck.get(Quantity::HomogeneousXiF).num(at, gs.xi_f, cs.xi_f);
    compare_waves(
        ck,
        Quantity::HomogeneousWaves,
        Problem::Homogeneous,
        at,
        &gs.waves,
        &cs.waves,
    );
    if field {
        let cubic = segflux_cubic::Cubic::new(case.gamma).expect("gamma");
        let xi_end = if gs.xi_f.is_finite() {
            1.3 * gs.xi_f
        } else {
            4.0 * gs.e.map_or(1.0, |e| e.xi)
        };
        compare_field(
            ck,
            Quantity::HomogeneousPhiAt,
            at,
            n,
            xi_end,
            ALGEBRAIC_TOL,
            |xi, psi| {
                (
                    gs.phi_at(flux, xi, psi).ok(),
                    cs.phi_at(&cubic, xi, psi).ok(),
                )
            },
        );
    }
}
