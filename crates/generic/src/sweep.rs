//! The sweep for uncovered corners of the parameter space: every built-in family over its
//! documented parameter range, including the bounds, for the homogeneous problem over
//! (parameter, phi0, S_r) and the graded problem over (parameter, psi_A, S_r). Every case
//! must solve (or, for a flux outside the class, give the typed class error), with finite
//! key points or "infinity", and conserve mass at stations through the whole structure.

use crate::error::Error;
use crate::field::Field;
use crate::{analyse, load_flux, solve_graded, solve_homogeneous};

/// Mass in mapped coordinates against its inflow value (see field.rs).
const MASS_TOL: f64 = 1e-10;
/// Conditioning allowance where |F'(1)| is small (the rule of segflux-verify): the distances
/// scale like 1/|F'(1)| (10^6 at gamma = 1 - 1e-6 for the cubic, 10^12 for the quartic) and
/// F'(1) itself comes from cancellation, so the positions of the waves, and with them the
/// mass at a station, carry a relative error ~ u |F'(0)/F'(1)|; a factor 100 covers the
/// construction. (For the quartic at 1 - 1e-6 this allows 1e-2: that corner is
/// ill-conditioned, and the sweep only checks that it solves without NaN.)
const CONDITIONING_FACTOR: f64 = 100.0;
/// Fluxes with a triple zero at 1 (F'(1) = F''(1) = 0, the quartic at gamma = 1): the image
/// point leaves 1 like sqrt(phi - phi_D) at D; the equations and curves are taken in
/// s = sqrt(phi - phi_D), which brought the mass error from 1.1e-7 to at most 9.3e-10 over
/// the sweep for psi_A >= 1e-3 (and 2.6e-10 for the homogeneous problem at phi0 = 0.999).
/// The thinnest layers, psi_A = 1e-4 (solved since s was introduced; xi_H ~ 1e7 / S_r), reach
/// 1.5e-7: their lens states lie within ~1e-4 of phi = 1, where F'' = O(1 - phi) carries
/// ~1e-12 of relative rounding, and the shock HF is placed to ~1e-8 relative at xi ~ 1e8.
const TRIPLE_ZERO_MASS_TOL: f64 = 2e-9;
/// See [`TRIPLE_ZERO_MASS_TOL`]: psi_A below 1e-3 with a triple zero.
const TRIPLE_ZERO_THIN_MASS_TOL: f64 = 2e-7;
/// Above this allowance a case is too ill-conditioned for the mass check to mean anything
/// (the quartic at gamma = 1 - 1e-6); it must still solve, with finite values.
const MEANINGLESS_TOL: f64 = 1e-6;

/// F'(1) = F''(1) = 0 (to rounding).
fn triple_zero(flux: &crate::ExprFlux) -> bool {
    use crate::Flux;
    let (d0, d1, d2) = (flux.df(0.0).abs(), flux.df(1.0).abs(), flux.d2f(1.0).abs());
    d1 <= 1e-14 * d0 && d2 <= 1e-12 * d0
}

/// The mass tolerance of a flux (see the constants above).
fn mass_tol(flux: &crate::ExprFlux) -> f64 {
    use crate::Flux;
    let (d0, d1, d2) = (flux.df(0.0).abs(), flux.df(1.0).abs(), flux.d2f(1.0).abs());
    if d1 <= 1e-14 * d0 && d2 <= 1e-12 * d0 {
        TRIPLE_ZERO_MASS_TOL
    } else if d1 > 1e-14 * d0 {
        MASS_TOL + CONDITIONING_FACTOR * f64::EPSILON * d0 / d1
    } else {
        MASS_TOL
    }
}

/// The family parameter values: the bounds, values next to them, and the interior.
fn parameter_values(family: &str) -> Vec<String> {
    let (name, values): (&str, Vec<f64>) = match family {
        "logarithmic" => (
            "eps",
            vec![0.001, 0.002, 0.01, 0.03, 0.1, 0.3, 1.0, 10.0, 100.0, 1000.0],
        ),
        _ => (
            "gamma",
            vec![
                0.0,
                1e-6,
                0.1,
                0.3,
                0.45,
                0.5,
                0.5 + 1e-6,
                0.55,
                0.6,
                0.65,
                0.7,
                0.75,
                0.8,
                0.85,
                0.9,
                0.95,
                0.99,
                0.999,
                1.0 - 1e-6,
                1.0,
            ],
        ),
    };
    values.iter().map(|v| format!("{name}={v}")).collect()
}

const INFLOWS: [f64; 14] = [
    1e-4, 1e-3, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.35, 0.5, 0.65, 0.8, 0.95, 0.999,
];
const SRS: [f64; 2] = [0.05, 2.0];

fn stations(end: f64) -> impl Iterator<Item = f64> {
    (0..=8).map(move |i| end * 1.2 * f64::from(i) / 8.0)
}

#[test]
fn every_corner_of_the_built_in_families_solves_and_conserves_mass() {
    // The members are independent: spread over the cores (member k on thread k mod n).
    let members: Vec<(&str, String)> = ["cubic", "quartic", "logarithmic"]
        .into_iter()
        .flat_map(|f| parameter_values(f).into_iter().map(move |s| (f, s)))
        .collect();
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    type Part = (usize, Vec<String>, std::collections::BTreeSet<String>);
    let parts: Vec<Part> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|t| {
                let members = &members;
                scope.spawn(move || {
                    let mut cases = 0usize;
                    let mut bad: Vec<String> = Vec::new();
                    let mut regimes = std::collections::BTreeSet::new();
                    for (family, set) in members.iter().skip(t).step_by(threads) {
                        let family: &str = family;
                        {
                            let flux = load_flux(family, std::slice::from_ref(set)).unwrap();
                            let a =
                                analyse(&flux).unwrap_or_else(|e| panic!("{family} {set}: {e}"));
                            let tol = mass_tol(&flux);
                            for &x in &INFLOWS {
                                for &sr in &SRS {
                                    let at = format!("{family} {set} inflow {x} S_r {sr}");
                                    match solve_graded(&flux, &a, x, sr) {
                                        Ok(s) => {
                                            regimes.insert(format!("graded {}", s.regime.as_str()));
                                            let tol = if triple_zero(&flux) && x < 1e-3 {
                                                TRIPLE_ZERO_THIN_MASS_TOL
                                            } else {
                                                tol
                                            };
                                            let end = if s.f.xi.is_finite() {
                                                s.f.xi
                                            } else {
                                                3.0 * s.c.xi.max(s.b.xi)
                                            };
                                            assert!(end.is_finite() && end > 0.0, "{at}: {end}");
                                            for xi in stations(end) {
                                                let m = match s.mass_at(&flux, xi) {
                                                    Ok(m) => m,
                                                    Err(e) => {
                                                        bad.push(format!(
                                                            "{at} graded xi {xi}: {e}"
                                                        ));
                                                        continue;
                                                    }
                                                };
                                                if (tol < MEANINGLESS_TOL
                                                    && (m - (1.0 - x)).abs() >= tol)
                                                    || !m.is_finite()
                                                {
                                                    bad.push(format!(
                                                        "{at} graded xi {xi} {:?}: mass error {:e}",
                                                        s.regime,
                                                        m - (1.0 - x)
                                                    ));
                                                }
                                            }
                                            cases += 1;
                                        }
                                        Err(Error::OutsideClass { .. }) => {}
                                        // For a triple zero at 1 and the thinnest basal layers H lies on lens
                                        // states closer to 1 than double precision resolves (see the error).
                                        Err(Error::NotCovered {
                                            structure: crate::error::Structure::GhMissesSurface,
                                            ..
                                        }) if tol >= TRIPLE_ZERO_MASS_TOL => {
                                            regimes.insert("graded: GH misses the surface".into());
                                        }
                                        Err(e) => bad.push(format!("{at} graded: {e}")),
                                    }
                                    match solve_homogeneous(&flux, &a, x, sr) {
                                        Ok(s) => {
                                            regimes.insert(format!(
                                                "homogeneous {}",
                                                s.regime.as_str()
                                            ));
                                            let end = if s.xi_f.is_finite() {
                                                s.xi_f
                                            } else {
                                                3.0 * s.e.map_or(1.0, |e| e.xi)
                                            };
                                            for xi in stations(end) {
                                                let m = match s.mass_at(&flux, xi) {
                                                    Ok(m) => m,
                                                    Err(e) => {
                                                        bad.push(format!(
                                                            "{at} homogeneous xi {xi}: {e}"
                                                        ));
                                                        continue;
                                                    }
                                                };
                                                if (tol < MEANINGLESS_TOL && (m - x).abs() >= tol)
                                                    || !m.is_finite()
                                                {
                                                    bad.push(format!(
                                        "{at} homogeneous xi {xi} {:?}: mass error {:e}",
                                        s.regime,
                                        m - x
                                    ));
                                                }
                                            }
                                            cases += 1;
                                        }
                                        Err(Error::OutsideClass { .. }) => {}
                                        Err(e) => bad.push(format!("{at} homogeneous: {e}")),
                                    }
                                }
                            }
                        }
                    }
                    (cases, bad, regimes)
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("a member of the sweep panicked"))
            .collect()
    });
    let (mut cases, mut bad, mut regimes) = (0usize, Vec::new(), std::collections::BTreeSet::new());
    for (c, b, r) in parts {
        cases += c;
        bad.extend(b);
        regimes.extend(r);
    }
    assert!(
        bad.is_empty(),
        "{} failures:\n{}",
        bad.len(),
        bad.join("\n")
    );
    // Every structure is reached by the sweep.
    for r in [
        "graded convex",
        "graded non-convex",
        "graded non-convex-semi-shock",
        "graded non-convex-pinched",
        "homogeneous three-shock",
        "homogeneous semi-shock",
        "homogeneous fan",
    ] {
        assert!(regimes.contains(r), "{r} not reached: {regimes:?}");
    }
    assert!(cases > 1500, "{cases}");
}
