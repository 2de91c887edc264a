//! Property tests of the exact solutions over random fluxes from the built-in families:
//! Rankine-Hugoniot (4.9) and Oleinik on every shock, tangency of every semi-shock,
//! mass conservation, psi_F, and continuity across the regime boundaries.

use proptest::prelude::*;

use crate::analysis::{image_point, oleinik};
use crate::family::{load_flux, ExprFlux};
use crate::field::Field;
use crate::graded::{phi_f_residual, xi_bf, xi_cf};
use crate::homogeneous::ef_point;
use crate::solution::{GradedRegime, HomogeneousRegime};
use crate::{analyse, solve_graded, solve_homogeneous, Error, Flux, FluxAnalysis};

/// Path slopes are checked by central differences in the curve parameter with this step;
/// the O(h^2) truncation of ~1e-10 and the rounding of ~1e-16/h ~ 1e-11 both stay far
/// below [`SLOPE_TOL`].
const FD_STEP: f64 = 1e-5;
/// DE/EF ranges in phi below which their slopes are not checked by differences.
const MIN_CURVE_RANGE: f64 = 1e-2;
/// Tolerance on shock slopes (relative to max(1, |slope|)).
const SLOPE_TOL: f64 = 1e-7;
/// psi_F from the integrated EF against 1 - psi_A: the integrations run at rtol 1e-13.
const PSI_F_TOL: f64 = 1e-11;
/// Mass in mapped coordinates against its inflow value (see field.rs).
const MASS_TOL: f64 = 1e-10;
/// Key points on either side of a regime boundary, parameters 1e-8 apart: a continuous
/// solution moves them by O(1e-8) times its derivative (O(1)-O(100) here).
const CONTINUITY_TOL: f64 = 1e-5;

fn family_flux(kind: u8, p: f64) -> ExprFlux {
    match kind % 3 {
        0 => load_flux("cubic", &[format!("gamma={}", 0.05 + 0.95 * p)]),
        1 => load_flux("quartic", &[format!("gamma={}", 0.05 + 0.9 * p)]),
        _ => load_flux("logarithmic", &[format!("eps={}", 0.02 * 5000f64.powf(p))]),
    }
    .expect("built-in families instantiate in range")
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs()).max(1.0)
}

/// The construction applies, or says why not.
fn analysed(flux: &ExprFlux) -> Option<FluxAnalysis> {
    let a = analyse(flux).expect("built-in fluxes are valid");
    match crate::homogeneous::construction_class(flux, &a) {
        Ok(_) => Some(a),
        Err(Error::OutsideClass { .. }) => None,
        Err(e) => panic!("{e}"),
    }
}

fn check_homogeneous(flux: &ExprFlux, a: &FluxAnalysis, phi0: f64, sr: f64) {
    let sol = solve_homogeneous(flux, a, phi0, sr).unwrap();
    let chord = |p: f64, q: f64| crate::shock_speed(flux, sr, p, q);
    assert!(close(sol.f.psi, phi0, 1e-14), "psi_F = phi0");
    match sol.regime {
        HomogeneousRegime::ThreeShock => {
            let (af, bf) = (&sol.waves[0].path, &sol.waves[1].path);
            assert!(close(
                (af[1].psi - af[0].psi) / (af[1].xi - af[0].xi),
                chord(phi0, 1.0),
                1e-12
            ));
            assert!(close(
                (bf[1].psi - bf[0].psi) / (bf[1].xi - bf[0].xi),
                chord(0.0, phi0),
                1e-12
            ));
            assert!(oleinik(flux, 1.0, phi0).admissible, "AF admissible");
            assert!(oleinik(flux, phi0, 0.0).admissible, "BF admissible");
        }
        _ => {
            let pf = sol.phi_fan.unwrap();
            if sol.regime == HomogeneousRegime::SemiShock {
                // AE is tangent to the phi0° characteristic and is the chord (3.6).
                assert!(
                    close(chord(phi0, pf), -sr * flux.df(pf), 1e-10),
                    "AE tangency"
                );
                let adm = oleinik(flux, pf, phi0);
                assert!(
                    adm.admissible && adm.semi_shock,
                    "AE is an admissible semi-shock: {adm:?}"
                );
            }
            // EF: Rankine-Hugoniot between the fan value phi and 0 along (5.12).
            for &p in sol.waves[2]
                .phi
                .as_ref()
                .unwrap()
                .iter()
                .filter(|&&p| p > pf + 2.0 * FD_STEP && p < 1.0 - 2.0 * FD_STEP)
            {
                let (lo, hi) = (
                    ef_point(flux, phi0, sr, p - FD_STEP),
                    ef_point(flux, phi0, sr, p + FD_STEP),
                );
                let slope = (hi.psi - lo.psi) / (hi.xi - lo.xi);
                assert!(
                    close(slope, chord(p, 0.0), SLOPE_TOL),
                    "EF RH at {p}: {slope} vs {}",
                    chord(p, 0.0)
                );
                assert!(oleinik(flux, p, 0.0).admissible, "EF admissible at {p}");
            }
        }
    }
    let xi_end = if sol.xi_f.is_finite() {
        1.2 * sol.xi_f
    } else {
        4.0 * sol.e.unwrap().xi
    };
    for i in 0..=12 {
        let xi = xi_end * i as f64 / 12.0;
        let m = sol.mass_at(flux, xi).unwrap();
        assert!((m - phi0).abs() < MASS_TOL, "mass {m} at xi {xi}");
    }
}

/// Checks every invariant of the graded solution (true when it ran).
fn check_graded(flux: &ExprFlux, a: &FluxAnalysis, psi_a: f64, sr: f64) -> bool {
    // Every psi_A is covered (the pinched structure below psi_A*).
    let sol = solve_graded(flux, a, psi_a, sr)
        .unwrap_or_else(|e| panic!("{} psi_A {psi_a} S_r {sr}: {e}", flux.name()));
    let chord = |p: f64, q: f64| crate::shock_speed(flux, sr, p, q);
    let psi_on = |p: f64, xi: f64| psi_a - sr * flux.df(p) * xi;
    assert!(
        (sol.f.psi - (1.0 - psi_a)).abs() < PSI_F_TOL,
        "psi_F = {} vs {}",
        sol.f.psi,
        1.0 - psi_a
    );
    // BF/BD (6.8) and CF/CE (6.6): RH against the small- and large-particle layers.
    let pinched = sol.regime == GradedRegime::NonConvexPinched;
    let (lo_end, hi_end) = match sol.regime {
        GradedRegime::NonConvexSemiShock => (sol.phi_d.unwrap(), sol.phi_e.unwrap()),
        // No CF/CE: the q samples below all sit at phi_top, where CF would start.
        GradedRegime::NonConvexPinched => (sol.phi_d.unwrap(), sol.phi_top),
        _ => (sol.phi_f.unwrap(), sol.phi_f.unwrap()),
    };
    for i in 1..20 {
        let p = lo_end * i as f64 / 20.0;
        let (x0, x1) = (
            xi_bf(flux, psi_a, sr, p - FD_STEP),
            xi_bf(flux, psi_a, sr, p + FD_STEP),
        );
        let slope = (psi_on(p + FD_STEP, x1) - psi_on(p - FD_STEP, x0)) / (x1 - x0);
        assert!(close(slope, chord(p, 1.0), SLOPE_TOL), "BF RH at {p}");
        assert!(oleinik(flux, 1.0, p).admissible, "BF admissible at {p}");
        if pinched {
            continue;
        }
        let q = hi_end + (sol.phi_top - hi_end) * i as f64 / 20.0;
        let (x0, x1) = (
            xi_cf(flux, psi_a, sr, q - FD_STEP),
            xi_cf(flux, psi_a, sr, q + FD_STEP),
        );
        let slope = (psi_on(q + FD_STEP, x1) - psi_on(q - FD_STEP, x0)) / (x1 - x0);
        assert!(close(slope, chord(q, 0.0), SLOPE_TOL), "CF RH at {q}");
        assert!(oleinik(flux, q, 0.0).admissible, "CF admissible at {q}");
    }
    if sol.regime != GradedRegime::Convex {
        let pc = sol.phi_top;
        let adm = oleinik(flux, pc, 1.0);
        assert!(adm.admissible && adm.semi_shock, "AC semi-shock {adm:?}");
    }
    // Slopes of DE and EF by differences of their interpolants: on a curve shorter than
    // MIN_CURVE_RANGE in phi (next to the (b)/(c) boundary, where D, E and F merge) the
    // interpolation error over the step dominates, so only mass and psi_F check those.
    let long_curve = sol
        .de
        .as_ref()
        .is_some_and(|de| de.hi - de.lo > MIN_CURVE_RANGE);
    if let (Some(de), Some(ef), true) = (&sol.de, &sol.ef, long_curve) {
        for i in 1..16 {
            let p = de.lo + (de.hi - de.lo) * i as f64 / 16.0;
            if p - FD_STEP <= de.lo || p + FD_STEP >= de.hi {
                continue;
            }
            let q = image_point(flux, a, p).unwrap().unwrap();
            // DE: slope of the semi-shock = the phi° characteristic = the chord (3.6).
            let (x0, x1) = (de.eval(p - FD_STEP), de.eval(p + FD_STEP));
            let slope = (psi_on(p + FD_STEP, x1) - psi_on(p - FD_STEP, x0)) / (x1 - x0);
            assert!(
                close(slope, -sr * flux.df(q), SLOPE_TOL),
                "DE tangency at {p}: {slope}"
            );
            assert!(close(slope, chord(p, q), SLOPE_TOL), "DE RH at {p}");
            let adm = oleinik(flux, q, p);
            assert!(
                adm.admissible && adm.semi_shock,
                "DE semi-shock at {p}: {adm:?}"
            );
            // EF (or HF): RH between the non-centred fan value q and 0, (6.20); in the
            // pinched structure GH above phi_H: RH between q and 1.
            let (curve, above) = match (sol.gh(), sol.phi_h()) {
                (Some(gh), Some(ph)) if p > ph => (gh, 1.0),
                _ => (ef, 0.0),
            };
            if p - FD_STEP <= curve.lo || p + FD_STEP >= curve.hi {
                continue;
            }
            let ef_pt = |p: f64| {
                let q = image_point(flux, a, p).unwrap().unwrap();
                let x_de = de.eval(p);
                let x = 1.0 / curve.eval(p);
                (x, psi_on(p, x_de) - sr * flux.df(q) * (x - x_de))
            };
            let ((xa, ya), (xb, yb)) = (ef_pt(p - FD_STEP), ef_pt(p + FD_STEP));
            assert!(
                close((yb - ya) / (xb - xa), chord(q, above), SLOPE_TOL),
                "lens shock (above {above}) RH at {p}: {} vs {} (de {:?} curve {} {})",
                (yb - ya) / (xb - xa),
                chord(q, above),
                (de.lo, de.hi),
                curve.eval(p),
                curve.eval(curve.lo)
            );
            let adm = if above > 0.5 {
                oleinik(flux, q, above)
            } else {
                oleinik(flux, q, 0.0)
            };
            assert!(adm.admissible, "lens shock admissible at {p}: {adm:?}");
        }
    }
    if let (Some(g), Some(h)) = (sol.g(), sol.h()) {
        // G on AC (the phi_C characteristic), H on the surface, C = H.
        assert!(
            close(g.psi, psi_on(sol.phi_top, g.xi), SLOPE_TOL),
            "G on AC"
        );
        assert!(close(h.psi, 1.0, 1e-12) && close(sol.c.xi, h.xi, 1e-15));
        assert!(sol.d.unwrap().xi < g.xi && g.xi < h.xi && h.xi < sol.f.xi);
    }
    let xi_end = if sol.f.xi.is_finite() {
        1.2 * sol.f.xi
    } else {
        3.0 * sol.c.xi
    };
    for i in 0..=12 {
        let xi = xi_end * i as f64 / 12.0;
        let m = sol.mass_at(flux, xi).unwrap();
        assert!(
            (m - (1.0 - psi_a)).abs() < MASS_TOL,
            "mass {m} at xi {xi}, regime {:?}",
            sol.regime
        );
    }
    true
}

proptest! {
    // A fixed seed: CI runs the same cases every time (new seeds are explored by changing it).
    #![proptest_config(ProptestConfig {
        cases: 48,
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(1),
        ..ProptestConfig::default()
    })]

    #[test]
    fn homogeneous_invariants(kind in 0u8..3, p in 0.0f64..1.0, phi0 in 0.02f64..0.98, sr in 0.1f64..5.0) {
        let flux = family_flux(kind, p);
        if let Some(a) = analysed(&flux) {
            check_homogeneous(&flux, &a, phi0, sr);
        }
    }

    #[test]
    fn graded_invariants(kind in 0u8..3, p in 0.0f64..1.0, psi_a in 0.05f64..0.95, sr in 0.1f64..5.0) {
        let flux = family_flux(kind, p);
        if let Some(a) = analysed(&flux) {
            check_graded(&flux, &a, psi_a, sr);
        }
        // The cubic is always covered.
        if kind % 3 == 0 {
            let a = analyse(&flux).unwrap();
            prop_assert!(check_graded(&flux, &a, psi_a, sr));
        }
    }

    /// Thin basal layers, where the non-convex members of every family are pinched.
    #[test]
    fn graded_invariants_below_psi_a_star(kind in 0u8..3, p in 0.0f64..1.0, psi_a in 0.001f64..0.1, sr in 0.1f64..5.0) {
        let flux = family_flux(kind, p);
        if let Some(a) = analysed(&flux) {
            prop_assert!(check_graded(&flux, &a, psi_a, sr));
        }
    }

    #[test]
    fn xi_scales_as_one_over_sr(p in 0.0f64..1.0, phi0 in 0.05f64..0.95, sr in 0.1f64..5.0) {
        let flux = family_flux(0, p);
        let a = analyse(&flux).unwrap();
        let s1 = solve_homogeneous(&flux, &a, phi0, 1.0).unwrap();
        let s2 = solve_homogeneous(&flux, &a, phi0, sr).unwrap();
        if s1.xi_f.is_finite() {
            prop_assert!(close(s1.xi_f, s2.xi_f * sr, 1e-14));
        }
        let g1 = solve_graded(&flux, &a, phi0, 1.0).unwrap();
        let g2 = solve_graded(&flux, &a, phi0, sr).unwrap();
        prop_assert!(close(g1.f.xi, g2.f.xi * sr, 1e-11), "{} vs {}", g1.f.xi, g2.f.xi * sr);
    }
}

#[test]
fn every_regime_is_reached_by_the_property_tests_parameters() {
    let f = family_flux(0, (0.9 - 0.05) / 0.95);
    let a = analyse(&f).unwrap();
    let regimes: Vec<_> = [0.05, 0.5, 0.8]
        .iter()
        .map(|&p| solve_homogeneous(&f, &a, p, 1.0).unwrap().regime)
        .collect();
    assert_eq!(
        regimes,
        [
            HomogeneousRegime::ThreeShock,
            HomogeneousRegime::SemiShock,
            HomogeneousRegime::Fan
        ]
    );
    let g: Vec<_> = [0.98, 0.2, 0.01]
        .iter()
        .map(|&p| solve_graded(&f, &a, p, 1.0).unwrap().regime)
        .collect();
    assert_eq!(
        g,
        [
            GradedRegime::NonConvex,
            GradedRegime::NonConvexSemiShock,
            GradedRegime::NonConvexPinched
        ]
    );
}

#[test]
fn homogeneous_solution_is_continuous_across_regime_boundaries() {
    for kind in [0u8, 1] {
        let flux = family_flux(kind, 0.85);
        let a = analyse(&flux).unwrap();
        let phi_inf = a.phi_inf().unwrap();
        for boundary in [a.phi_d.unwrap(), phi_inf] {
            let lo = solve_homogeneous(&flux, &a, boundary - 1e-8, 0.5).unwrap();
            let hi = solve_homogeneous(&flux, &a, boundary + 1e-8, 0.5).unwrap();
            assert_ne!(lo.regime, hi.regime, "{} at {boundary}", flux.name());
            assert!(
                close(lo.xi_f, hi.xi_f, CONTINUITY_TOL),
                "xi_F {} vs {}",
                lo.xi_f,
                hi.xi_f
            );
            if let (Some(e1), Some(e2)) = (lo.e, hi.e) {
                assert!(
                    close(e1.xi, e2.xi, CONTINUITY_TOL) && close(e1.psi, e2.psi, CONTINUITY_TOL)
                );
            }
        }
    }
}

#[test]
fn graded_solution_is_continuous_across_the_b_c_boundary() {
    for kind in [0u8, 1] {
        let flux = family_flux(kind, 0.85);
        let a = analyse(&flux).unwrap();
        // phi_F = phi_D: (6.9) at phi_D is linear in psi_A.
        let pd = a.phi_d.unwrap();
        let [f, d1] = flux.eval1(pd);
        let psi_star = (f + (1.0 - pd) * d1) / ((f - pd * d1) + (f + (1.0 - pd) * d1));
        assert!(phi_f_residual(&flux, psi_star, pd).0.abs() < 1e-15);
        let b = solve_graded(&flux, &a, psi_star + 1e-8, 0.5).unwrap();
        let c = solve_graded(&flux, &a, psi_star - 1e-8, 0.5).unwrap();
        assert_eq!(
            (b.regime, c.regime),
            (GradedRegime::NonConvex, GradedRegime::NonConvexSemiShock)
        );
        assert!(
            close(b.f.xi, c.f.xi, CONTINUITY_TOL),
            "xi_F {} vs {}",
            b.f.xi,
            c.f.xi
        );
        let (d, e) = (c.d.unwrap(), c.e.unwrap());
        assert!(
            close(d.xi, b.f.xi, 1e-4) && close(e.xi, b.f.xi, 1e-4),
            "D, E -> F: {d:?} {e:?} {:?}",
            b.f
        );
    }
}
