//! The pinched structure below psi_A* (see `segflux_generic::graded`): G and H, the shock
//! GH as a curve, and the continuity of the key points across psi_A* with regime (c).

use segflux_generic::{solve_graded, Flux, FluxAnalysis, GradedRegime, GradedSolution};

use crate::check::{Case, Checks, Quantity};
use crate::graded::CURVE_POINTS;

/// Distance of the two extrapolation points from psi_A*, relative to it (the second is at
/// twice this); see [`crate::CONTINUITY_TOL`].
const CONTINUITY_STEP: f64 = 1e-7;

/// G, H, phi_H and the curve GH, where either side is pinched.
pub(crate) fn compare_pinched(
    ck: &mut Checks,
    case: &Case,
    gs: &GradedSolution,
    cs: &GradedSolution,
) {
    if gs.regime != GradedRegime::NonConvexPinched && cs.regime != GradedRegime::NonConvexPinched {
        return;
    }
    let pin = ck.get(Quantity::GradedPinched);
    pin.point(&case.at("G"), gs.g(), cs.g());
    pin.point(&case.at("H"), gs.h(), cs.h());
    pin.opt(&case.at("phi_H"), gs.phi_h(), cs.phi_h());
    if let (Some(ga), Some(ca)) = (gs.gh(), cs.gh()) {
        let gh = ck.get(Quantity::GradedGh);
        for k in 0..=CURVE_POINTS {
            let p = ca.lo + (ca.hi - ca.lo) * k as f64 / CURVE_POINTS as f64;
            gh.num(&case.at(format_args!("phi={p}")), ga.eval(p), ca.eval(p));
        }
    } else {
        pin.fail(&case.label, "GH curve missing on one side".into());
    }
}

/// Across psi_A*: the pinched structure (below) joins regime (c) (above). Each side is
/// extrapolated linearly to psi_A* from 1e-7 and 2e-7 (relative) away, generic below
/// against closed form above and the other way round. G tends to E, and H, C and F are
/// continuous.
pub(crate) fn compare_continuity_across_lower_limit(
    ck: &mut Checks,
    case: &Case,
    sr: f64,
    flux: &dyn Flux,
    ga: &FluxAnalysis,
    lower: f64,
) {
    /// The compared values: xi of G (pinched) or E (regime c), xi_C, xi_F and psi_F.
    type Keys = [f64; 4];
    const NAMES: [&str; 4] = ["G/E xi", "C xi", "F xi", "F psi"];
    let keys = |s: &GradedSolution| -> Keys {
        let g_or_e = s.g().or(s.e).map_or(f64::NAN, |p| p.xi);
        [g_or_e, s.c.xi, s.f.xi, s.f.psi]
    };
    let g = case.gamma;
    let gen = |p: f64| solve_graded(flux, ga, p, sr).ok().map(|s| keys(&s));
    let clo = |p: f64| segflux_cubic::solve_graded(g, p, sr).ok().map(|s| keys(&s));
    let label = case.at(format_args!("psi_A*={lower} S_r={sr}"));
    let chk = ck.get(Quantity::GradedContinuity);
    let (dn1, dn2, up1, up2) = (
        lower * (1.0 - CONTINUITY_STEP),
        lower * (1.0 - 2.0 * CONTINUITY_STEP),
        lower * (1.0 + CONTINUITY_STEP),
        lower * (1.0 + 2.0 * CONTINUITY_STEP),
    );
    for (below, above, what) in [
        ((gen(dn1), gen(dn2)), (clo(up1), clo(up2)), "generic below"),
        (
            (clo(dn1), clo(dn2)),
            (gen(up1), gen(up2)),
            "closed form below",
        ),
    ] {
        match (below, above) {
            ((Some(l1), Some(l2)), (Some(r1), Some(r2))) => {
                let ex = |a: f64, b: f64| if a.is_finite() { 2.0 * a - b } else { a };
                for (i, name) in NAMES.iter().enumerate() {
                    chk.num(
                        &format!("{label} {what} {name}"),
                        ex(l1[i], l2[i]),
                        ex(r1[i], r2[i]),
                    );
                }
            }
            other => chk.fail(&label, format!("a side failed to solve: {other:?}")),
        }
    }
}
