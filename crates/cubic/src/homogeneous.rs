//! The homogeneous inflow problem, section 5, in closed form for the cubic (3.4):
//! phi(0, psi) = phi0 (5.1).
//!
//! For the cubic, with G(phi) = F - phi F' = A_g phi^2 (1 + g - 2 g phi):
//! - three shocks (5.2)-(5.5): psi_AF = S_r A_g phi0 (1 - g phi0) xi,
//!   psi_BF = 1 - S_r A_g (1 - phi0)(1 - g phi0) xi, F = (1/(S_r A_g (1 - g phi0)), phi0);
//! - semi-shock (5.6)-(5.8) and fan (5.7), with phi_fan = phi0° (semi-shock) or phi0 (fan):
//!   E = (phi0/(S_r G(phi_fan)), -S_r F'(phi_fan) xi_E);
//! - shock EF (5.12): xi = phi0/(S_r G(phi)), psi = -S_r F'(phi) xi, phi in [phi_fan, 1];
//! - F (5.13) = (phi0/(S_r A_g (1 - g)), phi0), at infinity when gamma = 1.

use segflux_generic::seam::wave_params;
use segflux_generic::{HomogeneousRegime, HomogeneousSolution, Point, Wave, WaveKind};

use crate::analysis::{df_unit, g_minus, image_unchecked, phi_d, phi_inf, scale};
use crate::error::{check_gamma, check_open_unit, check_sr, Result};

/// The structure of the homogeneous solution, figure 8: three shocks if the flux is convex
/// (gamma <= 1/2) or phi0 <= phi_D (3.9); a semi-shock with an adjacent fan if
/// phi_D < phi0 < phi_inf (3.5); a centred fan if phi0 >= phi_inf.
///
/// At the boundaries the neighbouring structures coincide (at phi0 = phi_D the fan has zero
/// width and E = F; at phi0 = phi_inf, phi0° = phi0), so the choice there is a convention.
/// `gamma` and `phi0` must lie in [0, 1].
pub fn homogeneous_regime(gamma: f64, phi0: f64) -> HomogeneousRegime {
    match (phi_d(gamma), phi_inf(gamma)) {
        (Some(pd), Some(pi)) if phi0 > pd => {
            if phi0 < pi {
                HomogeneousRegime::SemiShock
            } else {
                HomogeneousRegime::Fan
            }
        }
        _ => HomogeneousRegime::ThreeShock,
    }
}

/// A point of the shock EF, (5.12), at fan concentration `phi`:
/// xi = phi0/(S_r G(phi)), psi = -S_r F'(phi) xi = -phi0 F'(phi)/G(phi), with
/// G = F - phi F' = A_g phi^2 (1 + g - 2 g phi). At gamma = 1, phi = 1 (G = 0) this is the
/// point at infinity (+inf, phi0), the limit of psi.
pub(crate) fn ef_point(gamma: f64, phi0: f64, sr: f64, phi: f64) -> Point {
    let gm = g_minus(gamma, phi);
    if gm <= 0.0 {
        return Point::new(f64::INFINITY, phi0);
    }
    Point::new(
        phi0 / (sr * scale(gamma) * gm),
        -phi0 * df_unit(gamma, phi) / gm,
    )
}

/// The exact solution of the homogeneous inflow problem, section 5, for the cubic (3.4)
/// with asymmetry `gamma`, inflow concentration `phi0` and segregation number `sr`.
///
/// Key points A = (0, 0), B = (0, 1), F (5.4) or (5.13), E (5.8) in the semi-shock and fan
/// regimes; `xi_f` is (5.14), +inf for gamma = 1 in the semi-shock and fan regimes (the fan
/// is infinitely wide: F'(1) = 0). Waves, in order:
/// - three shocks: AF, BF (shocks, straight), FG (to xi = +inf);
/// - semi-shock: AE (semi-shock (5.6)), BE (shock (5.3)), EF (shock (5.12), sampled at
///   [`wave_params`]`(phi0°, 1)`), AF (the phi = 1 fan edge, from A to F), FG;
/// - fan: the same with AE the phi0 fan edge and EF sampled on [phi0, 1].
///
/// Note on the paper: E of (5.8) is computed as phi0/(S_r G(phi_fan)) with G = F - phi F';
/// this equals (5.8a) because F(phi0) - phi0 F'(phi0°) = F(phi0°) - phi0° F'(phi0°) by the
/// image-point definition (3.6) (the same identity the paper uses to reach (5.12)), and it
/// has no cancellation. At gamma = 1 the phi = 1 characteristic AF is psi = 0 and never
/// reaches F = (+inf, phi0): the wave AF then ends at (+inf, 0).
///
/// Errors: gamma outside [0, 1], phi0 not strictly inside (0, 1), S_r not positive.
pub fn solve_homogeneous(gamma: f64, phi0: f64, sr: f64) -> Result<HomogeneousSolution> {
    let mut sol = construct(gamma, phi0, sr)?;
    sol.fingerprint = Some(segflux_generic::FluxFingerprint::of(
        &crate::Cubic { gamma },
        crate::analysis::phi_max(gamma),
    ));
    Ok(sol)
}

/// [`solve_homogeneous`] before it records the fingerprint of its flux.
fn construct(gamma: f64, phi0: f64, sr: f64) -> Result<HomogeneousSolution> {
    check_gamma(gamma)?;
    check_open_unit("phi0", phi0)?;
    check_sr(sr)?;
    let a_g = scale(gamma);
    let regime = homogeneous_regime(gamma, phi0);
    let phi0_image = crate::analysis::image_point(gamma, phi0)?;
    let a = Point::new(0.0, 0.0);
    let b = Point::new(0.0, 1.0);
    let straight = |name: &str, kind, p: Point, q: Point| Wave {
        name: name.into(),
        kind,
        path: vec![p, q],
        phi: None,
    };
    let (phi_fan, e, f, waves) = match regime {
        HomogeneousRegime::ThreeShock => {
            // (5.4): xi_F = phi0 (1 - phi0)/(S_r F(phi0)); psi_F from AF (5.2) at xi_F.
            let xi_f = 1.0 / (sr * a_g * (1.0 - gamma * phi0));
            let f = Point::new(xi_f, sr * a_g * phi0 * (1.0 - gamma * phi0) * xi_f);
            let waves = vec![
                straight("AF", WaveKind::Shock, a, f),
                straight("BF", WaveKind::Shock, b, f),
                straight("FG", WaveKind::Shock, f, Point::new(f64::INFINITY, f.psi)),
            ];
            (None, None, f, waves)
        }
        HomogeneousRegime::SemiShock | HomogeneousRegime::Fan => {
            let semi = regime == HomogeneousRegime::SemiShock;
            let phi_fan = if semi {
                image_unchecked(gamma, phi0)
            } else {
                phi0
            };
            // (5.8), in the form without cancellation (see the doc comment).
            let e = ef_point(gamma, phi0, sr, phi_fan);
            // (5.13): the end of EF at phi = 1.
            let f = ef_point(gamma, phi0, sr, 1.0);
            let params = wave_params(phi_fan, 1.0);
            let path = params
                .iter()
                .map(|&p| ef_point(gamma, phi0, sr, p))
                .collect();
            let ae_kind = if semi {
                WaveKind::SemiShock
            } else {
                WaveKind::FanEdge
            };
            let waves = vec![
                straight("AE", ae_kind, a, e),
                straight("BE", WaveKind::Shock, b, e),
                Wave {
                    name: "EF".into(),
                    kind: WaveKind::Shock,
                    path,
                    phi: Some(params),
                },
                straight(
                    "AF",
                    WaveKind::FanEdge,
                    a,
                    if f.xi.is_finite() {
                        f
                    } else {
                        Point::new(f64::INFINITY, 0.0)
                    },
                ),
                straight("FG", WaveKind::Shock, f, Point::new(f64::INFINITY, f.psi)),
            ];
            (Some(phi_fan), Some(e), f, waves)
        }
    };
    Ok(HomogeneousSolution {
        phi0,
        sr,
        regime,
        phi0_image,
        phi_fan,
        a,
        b,
        e,
        f,
        xi_f: f.xi,
        waves,
        mirrored: None,
        fingerprint: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::Cubic;
    use crate::testing::{bisect, rk4_clustered, GAMMAS};
    use approx::assert_relative_eq;
    use proptest::prelude::*;
    use segflux_generic::{oleinik, shock_speed, Flux};

    /// Closed forms against an independent derivation: a few ulps of O(1) quantities,
    /// amplified by at most 1/(1 - g) ~ 1e2 for the gammas used.
    const EXACT: f64 = 1e-12;
    /// RK4 with 2000 steps on a mesh clustered at E (where phi(xi) along EF has a near
    /// square-root singularity when phi_fan is close to phi_inf): smooth in the mesh
    /// parameter, error ~ h^4 ~ 1e-13 times the path's scale; 1e-9 leaves room for gamma -> 1.
    const MARCH_TOL: f64 = 1e-9;
    /// Relative step of the finite-difference slopes of the paths in phi.
    const FD_REL: f64 = 1e-6;
    /// Finite-difference slopes: error ~ (h)^2 times the curvature, plus eps/h.
    const SLOPE_TOL: f64 = 1e-6;

    fn wave<'a>(s: &'a HomogeneousSolution, name: &str) -> &'a Wave {
        s.waves.iter().find(|w| w.name == name).unwrap()
    }

    #[test]
    fn regimes_follow_figure_8() {
        use HomogeneousRegime::*;
        assert_eq!(homogeneous_regime(0.35, 0.9), ThreeShock);
        // Figure 7: gamma = 0.9, phi0 = 0.08, 0.50, 0.65.
        assert_eq!(homogeneous_regime(0.9, 0.08), ThreeShock);
        assert_eq!(homogeneous_regime(0.9, 0.50), SemiShock);
        assert_eq!(homogeneous_regime(0.9, 0.65), SemiShock);
        assert_eq!(homogeneous_regime(0.9, 0.75), Fan);
        assert_eq!(homogeneous_regime(1.0, 1e-6), SemiShock);
        assert_eq!(homogeneous_regime(0.5, 0.999), ThreeShock);
    }

    #[test]
    fn three_shock_matches_5_2_to_5_5_and_mass() {
        for &g in GAMMAS {
            for &phi0 in &[0.05, 0.3, 0.5, 0.9] {
                if homogeneous_regime(g, phi0) != HomogeneousRegime::ThreeShock {
                    continue;
                }
                let c = Cubic { gamma: g };
                let sr = 0.5;
                let s = solve_homogeneous(g, phi0, sr).unwrap();
                // (5.4) in the general form.
                let xi_f = phi0 * (1.0 - phi0) / (sr * c.f(phi0));
                assert_relative_eq!(s.xi_f, xi_f, max_relative = EXACT);
                assert_relative_eq!(s.f.psi, phi0, epsilon = EXACT);
                // BF (5.3) also passes through F.
                assert_relative_eq!(1.0 - sr * c.f(phi0) / phi0 * s.xi_f, phi0, epsilon = EXACT);
                // Mass at xi < xi_F: psi_AF * 1 + (psi_BF - psi_AF) * phi0 = phi0.
                for t in [0.1, 0.5, 0.9] {
                    let xi = t * s.xi_f;
                    let af = wave(&s, "AF");
                    let bf = wave(&s, "BF");
                    let lerp = |w: &Wave| {
                        let (p, q) = (w.path[0], w.path[1]);
                        p.psi + (q.psi - p.psi) * (xi - p.xi) / (q.xi - p.xi)
                    };
                    let (lo, hi) = (lerp(af), lerp(bf));
                    assert_relative_eq!(lo + (hi - lo) * phi0, phi0, epsilon = EXACT);
                }
                // Rankine-Hugoniot (4.9) on AF (1 below, phi0 above) and BF (phi0 / 0).
                let slope =
                    |w: &Wave| (w.path[1].psi - w.path[0].psi) / (w.path[1].xi - w.path[0].xi);
                assert_relative_eq!(
                    slope(wave(&s, "AF")),
                    shock_speed(&c, sr, phi0, 1.0),
                    max_relative = EXACT
                );
                assert_relative_eq!(
                    slope(wave(&s, "BF")),
                    shock_speed(&c, sr, 0.0, phi0),
                    max_relative = EXACT
                );
                assert!(oleinik(&c, 1.0, phi0).admissible && oleinik(&c, phi0, 0.0).admissible);
            }
        }
    }

    /// The fan of (5.7) inverted: the phi in [phi_fan, 1] whose characteristic from A
    /// passes through (xi, psi) (F' is increasing there, so bisection suffices).
    fn fan_phi(c: &Cubic, sr: f64, lo: f64, xi: f64, psi: f64) -> f64 {
        bisect(|p| -sr * c.df(p) * xi - psi, lo, 1.0)
    }

    #[test]
    fn semi_shock_and_fan_against_a_direct_construction() {
        for &g in &[0.6, 0.75, 0.9, 0.99] {
            for &phi0 in &[0.3, 0.5, 0.65, 0.8, 0.95] {
                let regime = homogeneous_regime(g, phi0);
                if regime == HomogeneousRegime::ThreeShock {
                    continue;
                }
                let c = Cubic { gamma: g };
                let sr = 0.5;
                let s = solve_homogeneous(g, phi0, sr).unwrap();
                let lo = s.phi_fan.unwrap();
                let e = s.e.unwrap();
                // (5.8a) literally, in the general form.
                if regime == HomogeneousRegime::SemiShock {
                    let im = s.phi0_image.unwrap();
                    let xi_e = phi0 / (sr * (c.f(phi0) - phi0 * c.df(im)));
                    assert_relative_eq!(e.xi, xi_e, max_relative = EXACT);
                    // AE is a semi-shock: its slope is the phi0° characteristic speed
                    // and also the chord phi0 / phi0° (4.9).
                    let slope = e.psi / e.xi;
                    assert_relative_eq!(slope, -sr * c.df(im), max_relative = EXACT);
                    assert_relative_eq!(slope, shock_speed(&c, sr, phi0, im), max_relative = EXACT);
                    let adm = oleinik(&c, im, phi0);
                    assert!(adm.admissible && adm.semi_shock, "{adm:?}");
                }
                // E lies on BE (5.3).
                assert_relative_eq!(e.psi, 1.0 - sr * c.f(phi0) / phi0 * e.xi, epsilon = EXACT);
                // March the shock EF from E with slope -S_r F(phi)/phi, phi the fan
                // characteristic through the current point (5.7), to xi_EF(phi) of (5.12).
                let ef = wave(&s, "EF");
                let params = ef.phi.as_ref().unwrap();
                for k in [16, 40, 63] {
                    let target = ef.path[k];
                    let psi = rk4_clustered(
                        |xi, psi| {
                            let p = fan_phi(&c, sr, lo, xi, psi);
                            -sr * c.f(p) / p
                        },
                        e.xi,
                        e.psi,
                        target.xi,
                        2000,
                    );
                    assert!(
                        (psi - target.psi).abs() < MARCH_TOL,
                        "g {g} phi0 {phi0} k {k}: {psi} {target:?}"
                    );
                    // And the point is on the fan characteristic params[k].
                    assert_relative_eq!(
                        target.psi,
                        -sr * c.df(params[k]) * target.xi,
                        epsilon = EXACT
                    );
                }
                // RH on EF at the samples: d psi / d xi = c(0, phi).
                for &p in &params[1..63] {
                    let h = FD_REL;
                    let (q, r) = (ef_point(g, phi0, sr, p + h), ef_point(g, phi0, sr, p - h));
                    let slope = (q.psi - r.psi) / (q.xi - r.xi);
                    assert_relative_eq!(slope, shock_speed(&c, sr, 0.0, p), epsilon = SLOPE_TOL);
                }
                // F (5.13) and (5.14).
                assert_relative_eq!(s.xi_f, phi0 / (-sr * c.df(1.0)), max_relative = EXACT);
                assert_relative_eq!(s.f.psi, phi0, epsilon = EXACT);
                // Mass between E and F: pure fines below the phi = 1 edge, the fan up to
                // EF, nothing above; integrated numerically over psi.
                let xi = 0.5 * (e.xi + s.xi_f);
                let phi_s = bisect(|p| ef_point(g, phi0, sr, p).xi - xi, lo, 1.0);
                let top = -sr * c.df(phi_s) * xi;
                let edge = -sr * c.df(1.0) * xi;
                let n = 4000;
                let mut mass = edge;
                for i in 0..n {
                    let psi = edge + (top - edge) * (i as f64 + 0.5) / n as f64;
                    mass += fan_phi(&c, sr, lo, xi, psi) * (top - edge) / n as f64;
                }
                // Midpoint rule of a smooth integrand: error ~ 1/n^2.
                assert_relative_eq!(mass, phi0, epsilon = 1e-6);
            }
        }
    }

    #[test]
    fn gamma_one_puts_f_at_infinity_without_nan() {
        for phi0 in [1e-6, 0.3, 0.7, 0.999] {
            let s = solve_homogeneous(1.0, phi0, 0.5).unwrap();
            assert!(s.xi_f.is_infinite() && s.xi_f > 0.0);
            assert_eq!(s.f.psi.to_bits(), phi0.to_bits());
            for w in &s.waves {
                for p in &w.path {
                    assert!(!p.xi.is_nan() && !p.psi.is_nan(), "{}: {p:?}", w.name);
                    assert!(p.xi.is_finite() || p.xi > 0.0);
                }
            }
            let ef = wave(&s, "EF");
            // The samples before the end approach psi = phi0 as xi -> infinity.
            assert!((ef.path[63].psi - phi0).abs() < 0.1);
        }
    }

    /// The generic engine (root finders to ulps) vs the closed forms.
    const GENERIC_TOL: f64 = 1e-10;

    #[test]
    fn agrees_with_the_generic_engine() {
        for &g in GAMMAS {
            let c = Cubic { gamma: g };
            let an = segflux_generic::analyse(&c).unwrap();
            for &phi0 in &[0.01, 0.2, 0.5, 0.68, 0.75, 0.99] {
                if (g - 0.500001).abs() < 1e-9 && phi0 > 0.9 {
                    // The generic engine (as of commit 0554b64) fails here: "no root of image point
                    // near an inflection (3.6) in [0.99999867, 1]" for a phi0 < phi_D whose
                    // image lies above 1. Reported to its owner; the closed form is checked
                    // against direct constructions above.
                    continue;
                }
                let a = solve_homogeneous(g, phi0, 0.5).unwrap();
                let b = segflux_generic::homogeneous::solve_homogeneous(&c, &an, phi0, 0.5)
                    .unwrap_or_else(|e| panic!("generic engine, g {g} phi0 {phi0}: {e}"));
                assert_eq!(a.regime, b.regime, "g {g} phi0 {phi0}");
                let names = |s: &HomogeneousSolution| {
                    s.waves.iter().map(|w| w.name.clone()).collect::<Vec<_>>()
                };
                assert_eq!(names(&a), names(&b));
                for (p, q) in [(Some(a.f), Some(b.f)), (a.e, b.e)] {
                    assert_eq!(p.is_some(), q.is_some());
                    if let (Some(p), Some(q)) = (p, q) {
                        assert_eq!(p.xi.is_finite(), q.xi.is_finite(), "g {g} phi0 {phi0}");
                        if p.xi.is_finite() {
                            assert_relative_eq!(p.xi, q.xi, max_relative = GENERIC_TOL);
                        }
                        assert_relative_eq!(p.psi, q.psi, epsilon = GENERIC_TOL);
                    }
                }
                for (w, v) in a.waves.iter().zip(&b.waves) {
                    assert_eq!(w.kind, v.kind);
                    for (p, q) in w.path.iter().zip(&v.path) {
                        if p.xi.is_finite() || q.xi.is_finite() {
                            assert_relative_eq!(p.xi, q.xi, max_relative = GENERIC_TOL);
                        }
                        assert_relative_eq!(p.psi, q.psi, epsilon = GENERIC_TOL);
                    }
                }
            }
        }
    }

    #[test]
    fn quadratic_limit() {
        // gamma -> 0: xi_F = 1/S_r for every phi0 (section 5.4).
        for phi0 in [0.1, 0.5, 0.9] {
            let s = solve_homogeneous(0.0, phi0, 0.25).unwrap();
            assert_relative_eq!(s.xi_f, 4.0, max_relative = EXACT);
            let s = solve_homogeneous(1e-10, phi0, 0.25).unwrap();
            assert_relative_eq!(s.xi_f, 4.0, max_relative = 1e-9);
        }
    }

    #[test]
    fn rejects_bad_arguments() {
        assert!(solve_homogeneous(0.5, 0.0, 1.0).is_err());
        assert!(solve_homogeneous(0.5, 1.0, 1.0).is_err());
        assert!(solve_homogeneous(0.5, 0.5, 0.0).is_err());
        assert!(solve_homogeneous(1.1, 0.5, 1.0).is_err());
    }

    /// Continuity across a regime boundary at b: the jump of each key point from b - d to
    /// b + d (d = 1e-9) must not exceed its smooth variation over 2d on the two sides
    /// (b - 3d to b - d and b + d to b + 3d), plus rounding. This is
    /// scale-free: near gamma = 1 the points move by d/(1 - gamma) legitimately.
    const CONTINUITY_SLACK: f64 = 1e-10;

    #[test]
    fn continuous_across_the_boundaries() {
        let d = 1e-9;
        for &g in &[0.55, 0.65, 0.9, 0.999] {
            let pd = phi_d(g).unwrap();
            let pi = phi_inf(g).unwrap();
            for boundary in [pd, pi] {
                if !(boundary > 1e-8 && boundary < 1.0 - 1e-8) {
                    continue;
                }
                let at = |x: f64| {
                    let s = solve_homogeneous(g, x, 0.5).unwrap();
                    // E tends to F at phi_D, where the fan closes.
                    [s.f, s.e.unwrap_or(s.f)]
                };
                let pts = [-3.0, -1.0, 1.0, 3.0].map(|k| at(boundary + k * d));
                let dist = |p: Point, q: Point| (p.xi - q.xi).abs() + (p.psi - q.psi).abs();
                let (lo, hi) = (&pts[1], &pts[2]);
                for i in 0..2 {
                    let jump = dist(lo[i], hi[i]);
                    // The derivative may jump (the kink of figure 9), so compare with the
                    // variation on both sides: a continuous point moves by about half of it.
                    let drift = dist(pts[0][i], lo[i]) + dist(hi[i], pts[3][i]);
                    assert!(
                        jump <= drift + CONTINUITY_SLACK * lo[i].xi.max(1.0),
                        "g {g} at {boundary}: point {i}: {:?} {:?}",
                        lo[i],
                        hi[i]
                    );
                    // And absolutely small, as the issue asks.
                    assert!(jump < 1e-6 * lo[i].xi.max(1.0) / (1.0 - g), "g {g}");
                }
            }
        }
    }

    proptest! {
        /// Mass in the three-shock structure at any xi < xi_F: pure fines below AF, phi0
        /// between AF and BF, large particles above: psi_AF + phi0 (psi_BF - psi_AF) = phi0,
        /// with the heights read off the returned wave paths.
        #[test]
        fn three_shock_conserves_mass(
            g in 0.0f64..=1.0, phi0 in 1e-6f64..(1.0 - 1e-6), sr in 1e-3f64..1e3, t in 0.0f64..1.0
        ) {
            let s = solve_homogeneous(g, phi0, sr).unwrap();
            prop_assume!(s.regime == HomogeneousRegime::ThreeShock);
            let xi = t * s.xi_f;
            let at = |w: &Wave| {
                let (p, q) = (w.path[0], w.path[1]);
                p.psi + (q.psi - p.psi) * (xi - p.xi) / (q.xi - p.xi)
            };
            let (lo, hi) = (at(&s.waves[0]), at(&s.waves[1]));
            prop_assert!((lo + phi0 * (hi - lo) - phi0).abs() <= 1e-12);
        }

        #[test]
        fn psi_f_is_phi0_and_xi_scales_as_one_over_sr(
            g in 0.0f64..=1.0, phi0 in 1e-6f64..(1.0 - 1e-6), sr in 1e-3f64..1e3
        ) {
            let s = solve_homogeneous(g, phi0, sr).unwrap();
            prop_assert!((s.f.psi - phi0).abs() <= 1e-12, "{:?}", s.f);
            let s1 = solve_homogeneous(g, phi0, 1.0).unwrap();
            for (w, w1) in s.waves.iter().zip(&s1.waves) {
                for (p, p1) in w.path.iter().zip(&w1.path) {
                    prop_assert!(p.psi.to_bits() == p1.psi.to_bits()
                        || (p.psi - p1.psi).abs() <= 1e-14);
                    if p1.xi.is_finite() {
                        prop_assert!((p.xi * sr - p1.xi).abs() <= 1e-14 * p1.xi.abs().max(1.0),
                            "{} {p:?} {p1:?}", w.name);
                    } else {
                        prop_assert!(p.xi.is_infinite());
                    }
                }
            }
        }
    }
}
