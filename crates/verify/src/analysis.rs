//! Section 3: the flux analysis (scale, phi_max, convexity, phi_inf, phi_C, phi_D), the
//! image point (3.6)-(3.7), the segregation velocities (3.1) and the figure 11 boundary
//! (6.26), which is a function of phi_D alone.

use segflux_generic::{image_point, segregation_velocities, Flux, FluxAnalysis};

use crate::check::{Case, Checks, Quantity};
use crate::{ALGEBRAIC_TOL, CONDITIONED_TOL};

/// Image points within this distance of phi_inf are near-degenerate roots (the image of
/// phi_inf is phi_inf itself, a double root of (3.6)), held to [`CONDITIONED_TOL`].
const NEAR_INFLECTION: f64 = 2e-2;

pub(crate) fn compare_analysis(
    ck: &mut Checks,
    case: &Case,
    flux: &dyn Flux,
    ga: &FluxAnalysis,
    ca: &FluxAnalysis,
) {
    let (at, g) = (case.label.as_str(), case.gamma);
    ck.get(Quantity::ScaleAg)
        .num(at, ga.scale, segflux_cubic::scale(g));
    ck.get(Quantity::PhiMax)
        .num(at, ga.phi_max, segflux_cubic::phi_max(g));
    ck.get(Quantity::Convexity).same(at, ga.convex, ca.convex);
    ck.get(Quantity::PhiInf)
        .opt(at, ga.phi_inf(), segflux_cubic::phi_inf(g));
    ck.get(Quantity::PhiC)
        .opt(at, ga.phi_c, segflux_cubic::phi_c(g));
    ck.get(Quantity::PhiD)
        .opt(at, ga.phi_d, segflux_cubic::phi_d(g));
    for i in 0..=40 {
        let phi = i as f64 / 40.0;
        let gi = image_point(flux, ga, phi).ok().flatten();
        let c = segflux_cubic::image_point(g, phi).ok().flatten();
        let near = ga
            .phi_inf()
            .is_some_and(|x| (x - phi).abs() < NEAR_INFLECTION);
        let tol = if near { CONDITIONED_TOL } else { ALGEBRAIC_TOL };
        let chk = ck.get(Quantity::ImagePoint);
        let label = case.at(format_args!("phi={phi}"));
        match (gi, c) {
            (Some(a), Some(b)) => chk.num_tol(&label, a, b, tol),
            _ => chk.opt(&label, gi, c),
        }
        for sr in [0.5, 2.0] {
            let gv = segregation_velocities(flux, sr, phi);
            let cv = segflux_cubic::segregation_velocities(g, sr, phi);
            let chk = ck.get(Quantity::Velocities);
            chk.num(&format!("{label} large"), gv.large, cv.large);
            chk.num(&format!("{label} small"), gv.small, cv.small);
        }
    }
    // Figure 8's regime boundaries are phi_D and phi_inf (compared above); (6.26):
    if let (Some(pd), false) = (ga.phi_d, ga.convex) {
        let [f, d1] = flux.eval1(pd);
        let generic_boundary = (f + (1.0 - pd) * d1) / ((f - pd * d1) + (f + (1.0 - pd) * d1));
        ck.get(Quantity::GradedBoundary).num(
            at,
            generic_boundary,
            segflux_cubic::graded_boundary(g),
        );
    }
}
