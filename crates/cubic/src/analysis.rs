//! The cubic flux (3.4) and its analysis, section 3: A_g, phi_max, convexity, phi_inf (3.5),
//! the image point (3.7), phi_C (3.8), phi_D (3.9) and the velocities (3.1).
//!
//! Derivations used here (independently checked in the tests):
//! - F'(phi) = A_g (3 g phi^2 - 2 (1 + g) phi + 1). Its roots have product 1/(3 g), so the
//!   smaller one is phi_max = 1 / q with q = (1 + g) + sqrt(1 - g + g^2): no 0/0 as g -> 0
//!   (q -> 2, phi_max -> 1/2, the quadratic).
//! - A_g = 1/(4 phi_max (1 - phi_max)(1 - g phi_max)) = q^3 / (4 (q - 1)(q - g)).
//! - For a cubic, the line through (phi, F(phi)) tangent at phi° meets F in the roots
//!   {phi, phi°, phi°}; their sum is (1 + g)/g (Vieta), which is (3.7).

use segflux_generic::{Flux, FluxAnalysis, FluxFingerprint, SegregationVelocities};

use crate::error::{check_gamma, Result};

/// The cubic flux family (3.4), F(phi) = A_g phi (1 - phi)(1 - g phi), normalised so that
/// max F = 1/4, with exact F, F', F'' and F'''.
///
/// Convex (in the paper's sense, -S_r F'' > 0) for gamma <= 1/2; one inflection point
/// phi_inf (3.5) in (2/3, 1) for gamma in (1/2, 1]; gamma = 1 gives a double zero at
/// phi = 1 (F'(1) = 0). gamma = 0 is the quadratic (2.14).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Cubic {
    /// The asymmetry gamma in [0, 1].
    pub gamma: f64,
}

impl Cubic {
    /// The cubic (3.4) with asymmetry `gamma`; an error unless gamma is in [0, 1].
    pub fn new(gamma: f64) -> Result<Cubic> {
        Ok(Cubic {
            gamma: check_gamma(gamma)?,
        })
    }
}

/// q = 1/phi_max = (1 + g) + sqrt(1 - g + g^2), in [2, 3] for g in [0, 1].
#[inline]
fn inv_phi_max(g: f64) -> f64 {
    (1.0 + g) + (1.0 - g + g * g).sqrt()
}

/// F'(phi)/A_g = 3 g phi^2 - 2 (1 + g) phi + 1, written about phi = 1 as
/// 3 g (phi - 1)^2 + (4 g - 2)(phi - 1) + (g - 1), so that F'(1) = A_g (g - 1) exactly and
/// F' keeps its relative accuracy near phi = 1 when g -> 1 (the double zero of F).
#[inline]
pub(crate) fn df_unit(g: f64, phi: f64) -> f64 {
    let d = phi - 1.0;
    (3.0 * g * d + (4.0 * g - 2.0)) * d + (g - 1.0)
}

/// (F - phi F')/A_g = phi^2 (1 + g - 2 g phi), written as phi^2 ((1 - g) + 2 g (1 - phi)) so
/// that it is accurate near phi = 1 when g -> 1. This is the denominator of (5.12), (6.6).
#[inline]
pub(crate) fn g_minus(g: f64, phi: f64) -> f64 {
    phi * phi * ((1.0 - g) + 2.0 * g * (1.0 - phi))
}

/// (F + (1 - phi) F')/A_g = (1 - phi)^2 (1 - 2 g phi): the denominator of (6.8).
#[inline]
pub(crate) fn g_plus(g: f64, phi: f64) -> f64 {
    let m = 1.0 - phi;
    m * m * (1.0 - 2.0 * g * phi)
}

impl Flux for Cubic {
    fn f(&self, phi: f64) -> f64 {
        let g = self.gamma;
        scale(g) * phi * (1.0 - phi) * (1.0 - g * phi)
    }
    fn df(&self, phi: f64) -> f64 {
        scale(self.gamma) * df_unit(self.gamma, phi)
    }
    fn d2f(&self, phi: f64) -> f64 {
        let g = self.gamma;
        scale(g) * (6.0 * g * phi - 2.0 * (1.0 + g))
    }
    fn d3f(&self, _phi: f64) -> Option<f64> {
        Some(6.0 * scale(self.gamma) * self.gamma)
    }
    fn eval2(&self, phi: f64) -> [f64; 3] {
        let g = self.gamma;
        let a = scale(g);
        [
            a * phi * (1.0 - phi) * (1.0 - g * phi),
            a * df_unit(g, phi),
            a * (6.0 * g * phi - 2.0 * (1.0 + g)),
        ]
    }
    fn eval1(&self, phi: f64) -> [f64; 2] {
        let g = self.gamma;
        let a = scale(g);
        [a * phi * (1.0 - phi) * (1.0 - g * phi), a * df_unit(g, phi)]
    }
    fn name(&self) -> String {
        format!("cubic(gamma={})", self.gamma)
    }
    fn applied_scale(&self) -> f64 {
        scale(self.gamma)
    }
}

/// phi_max, where F of (3.4) is largest: the smaller root of F', in closed form
/// phi_max = 1 / ((1 + g) + sqrt(1 - g + g^2)) (the rationalised form of
/// ((1 + g) - sqrt(1 - g + g^2))/(3 g), which is 0/0 at g = 0). phi_max = 1/2 at g = 0,
/// 1/3 at g = 1. `gamma` must lie in [0, 1].
pub fn phi_max(gamma: f64) -> f64 {
    1.0 / inv_phi_max(gamma)
}

/// A_g, the factor that makes max F = 1/4 in (3.4):
/// A_g = 1/(4 phi_max (1 - phi_max)(1 - g phi_max)) = q^3/(4 (q - 1)(q - g)) with
/// q = 1/phi_max = (1 + g) + sqrt(1 - g + g^2). A_0 = 1 (the quadratic), A_1 = 27/16.
/// `gamma` must lie in [0, 1].
pub fn scale(gamma: f64) -> f64 {
    let q = inv_phi_max(gamma);
    q * q * q / (4.0 * (q - 1.0) * (q - gamma))
}

/// The inflection point (3.5), phi_inf = (1 + g)/(3 g), where F'' = 0; `Some` only for
/// gamma > 1/2, where it lies in [2/3, 1). At gamma = 1/2 it reaches phi = 1 and F is still
/// convex on [0, 1], so the result is `None` (as for the generic analysis).
pub fn phi_inf(gamma: f64) -> Option<f64> {
    (gamma > 0.5).then(|| (1.0 + gamma) / (3.0 * gamma))
}

/// phi_C = phi_crit = 1° = 1/(2 g), (3.8): the image point of 1, where the large-particle
/// rise velocity (3.1a) is largest (3.3); `None` for a convex flux (gamma <= 1/2).
pub fn phi_c(gamma: f64) -> Option<f64> {
    (gamma > 0.5).then(|| 1.0 / (2.0 * gamma))
}

/// phi_D = (1 - g)/g, (3.9): the concentration whose image point is 1; `None` for a convex
/// flux (gamma <= 1/2). phi_D = 0 at gamma = 1, where the tangent at phi = 1 is horizontal.
pub fn phi_d(gamma: f64) -> Option<f64> {
    (gamma > 0.5).then(|| (1.0 - gamma) / gamma)
}

/// The image point phi° of `phi`, (3.7): phi° = ((1 + g)/g - phi)/2, the point where the
/// tangent to F equals the chord from phi (3.6).
///
/// `None` for a convex flux (gamma <= 1/2, where no tangent-chord point exists) and where
/// phi° leaves [0, 1] (phi < phi_D). At phi = phi_inf, phi° = phi. Errors unless gamma and
/// phi lie in [0, 1].
pub fn image_point(gamma: f64, phi: f64) -> Result<Option<f64>> {
    check_gamma(gamma)?;
    segflux_generic::seam::check_unit("phi", phi)?;
    if gamma <= 0.5 {
        return Ok(None);
    }
    let image = 0.5 * ((1.0 + gamma) / gamma - phi);
    Ok((image <= 1.0).then_some(image))
}

/// The image point (3.7) without checks, for gamma > 1/2.
#[inline]
pub(crate) fn image_unchecked(gamma: f64, phi: f64) -> f64 {
    0.5 * ((1.0 + gamma) / gamma - phi)
}

/// The analysis of the cubic (3.4) in closed form: the same fields as
/// [`segflux_generic::analyse`] of [`Cubic`]. `scale` = A_g, `f_max` = 1/4 (exactly, by the
/// definition of A_g), `convex` = gamma <= 1/2, `inflections` = [phi_inf (3.5)] for
/// gamma > 1/2, `phi_c` (3.8) and `phi_d` (3.9) for gamma > 1/2, `None` when convex.
pub fn analyse(gamma: f64) -> Result<FluxAnalysis> {
    check_gamma(gamma)?;
    Ok(FluxAnalysis {
        scale: scale(gamma),
        phi_max: phi_max(gamma),
        f_max: 0.25,
        convex: gamma <= 0.5,
        inflections: phi_inf(gamma).into_iter().collect(),
        phi_c: phi_c(gamma),
        phi_d: phi_d(gamma),
        fingerprint: Some(FluxFingerprint::of(&Cubic { gamma }, phi_max(gamma))),
    })
}

/// The normal segregation velocities relative to the bulk, (3.1), for the cubic:
/// w_l - w = S_r F/(1 - phi) = S_r A_g phi (1 - g phi) and
/// w_s - w = -S_r F/phi = -S_r A_g (1 - phi)(1 - g phi), with the quotients cancelled
/// exactly, so they hold at the pure phases too (the limits the generic version takes).
pub fn segregation_velocities(gamma: f64, sr: f64, phi: f64) -> SegregationVelocities {
    let a = sr * scale(gamma);
    let s = 1.0 - gamma * phi;
    SegregationVelocities {
        large: a * phi * s,
        small: -a * (1.0 - phi) * s,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{central_diff, GAMMAS};
    use approx::assert_relative_eq;
    use segflux_generic as generic;

    /// Closed form vs an independent derivation: ulps of a handful of operations.
    const EXACT: f64 = 1e-13;
    /// Central differences of smooth O(1) functions with h = 1e-5: error ~ h^2 f''' ~ 1e-10.
    const FD_TOL: f64 = 1e-8;
    /// The generic analysis polishes its roots to a few ulps; allow for the conditioning of
    /// the maximum (a double root of F - F_max).
    const GENERIC_TOL: f64 = 1e-10;

    #[test]
    fn derivatives_match_central_differences() {
        for &g in GAMMAS {
            let c = Cubic::new(g).unwrap();
            for i in 0..=20 {
                let p = i as f64 / 20.0;
                assert_relative_eq!(c.df(p), central_diff(|x| c.f(x), p), epsilon = FD_TOL);
                assert_relative_eq!(c.d2f(p), central_diff(|x| c.df(x), p), epsilon = FD_TOL);
                assert_relative_eq!(
                    c.d3f(p).unwrap(),
                    central_diff(|x| c.d2f(x), p),
                    epsilon = FD_TOL
                );
                let [f, d1, d2] = c.eval2(p);
                assert_eq!(
                    [f, d1, d2].map(f64::to_bits),
                    [c.f(p), c.df(p), c.d2f(p)].map(f64::to_bits)
                );
            }
        }
    }

    #[test]
    fn maximum_is_one_quarter_at_phi_max() {
        for &g in GAMMAS {
            let c = Cubic { gamma: g };
            let pm = phi_max(g);
            assert!(c.df(pm).abs() < EXACT, "g {g}");
            assert_relative_eq!(c.f(pm), 0.25, max_relative = EXACT);
            // The unrationalised root, where it is not 0/0.
            if g > 1e-3 {
                let direct = ((1.0 + g) - (1.0 - g + g * g).sqrt()) / (3.0 * g);
                assert_relative_eq!(pm, direct, max_relative = 1e-12);
            }
        }
        assert_relative_eq!(scale(0.0), 1.0, max_relative = EXACT);
        assert_relative_eq!(phi_max(0.0), 0.5, max_relative = EXACT);
        assert_relative_eq!(scale(1.0), 27.0 / 16.0, max_relative = EXACT);
        assert_relative_eq!(phi_max(1.0), 1.0 / 3.0, max_relative = EXACT);
        // g -> 0: A_g = 1 + g/2 + O(g^2) (F = phi(1-phi)(1 - g phi) has max at 1/2 - g/8 + ...,
        // value 1/4 (1 - g/2) + O(g^2)); no 0/0 at tiny g.
        for g in [1e-300, 1e-12, 1e-8] {
            assert_relative_eq!(scale(g), 1.0 + g / 2.0, max_relative = 1e-14);
        }
    }

    #[test]
    fn key_points_are_what_they_are_defined_to_be() {
        for &g in GAMMAS.iter().filter(|&&g| g > 0.5) {
            let c = Cubic { gamma: g };
            let pi = phi_inf(g).unwrap();
            assert!(c.d2f(pi).abs() < EXACT);
            // phi_C: (3.3) (1 - phi) F' + F = 0.
            let pc = phi_c(g).unwrap();
            assert!(((1.0 - pc) * c.df(pc) + c.f(pc)).abs() < EXACT, "g {g}");
            // phi_D: the tangent at 1 passes through (phi_D, F(phi_D)).
            let pd = phi_d(g).unwrap();
            assert!((c.f(pd) - c.df(1.0) * (pd - 1.0)).abs() < EXACT, "g {g}");
            // Image points satisfy (3.6).
            for i in 0..=20 {
                let p = i as f64 / 20.0;
                if let Some(im) = image_point(g, p).unwrap() {
                    if (im - p).abs() > 1e-9 {
                        let chord = (c.f(p) - c.f(im)) / (p - im);
                        assert_relative_eq!(c.df(im), chord, epsilon = EXACT);
                    }
                    assert!(p >= pd - EXACT);
                } else {
                    assert!(p < pd);
                }
            }
        }
        assert!(image_point(0.5, 0.9).unwrap().is_none());
        assert!(image_point(0.9, 2.0).is_err());
    }

    #[test]
    fn the_papers_phi_inf_for_gamma_0_9() {
        // Section 4, figure 6: "phi_inf = 0.704".
        assert_relative_eq!(phi_inf(0.9).unwrap(), 0.704, epsilon = 5e-4);
    }

    #[test]
    fn degenerate_gammas() {
        // gamma = 1/2: phi_inf = phi_C = phi_D = 1 in the limit, convex at the point itself.
        let g = 0.5 + 1e-12;
        for x in [phi_inf(g), phi_c(g), phi_d(g)] {
            assert_relative_eq!(x.unwrap(), 1.0, epsilon = 1e-11);
        }
        assert!(analyse(0.5).unwrap().convex);
        // gamma = 1: F'(1) = 0 exactly, phi_D = 0.
        assert_eq!(Cubic { gamma: 1.0 }.df(1.0).to_bits(), 0.0f64.to_bits());
        assert_eq!(phi_d(1.0), Some(0.0));
        assert!(analyse(1.5).is_err() && analyse(-0.1).is_err());
    }

    /// The fingerprints of the two engines accept each other's flux (the closed form and
    /// the compiled formula of the built-in family differ only by rounding), and refuse
    /// the cubic with gamma moved by 1e-8.
    #[test]
    fn fingerprints_accept_the_same_flux_from_either_engine() {
        let family = generic::FluxFamily::load("cubic").unwrap();
        for &g in GAMMAS {
            let expr = family.instantiate(&[("gamma".into(), g)]).unwrap();
            let closed = analyse(g).unwrap();
            let gen = generic::analyse(&expr).unwrap();
            assert!(closed.check_flux(&expr).is_ok(), "g {g}");
            assert!(gen.check_flux(&Cubic { gamma: g }).is_ok(), "g {g}");
            let sol = crate::solve_graded(g, 0.2, 0.5).unwrap();
            assert!(
                generic::Field::phi_at(&sol, &expr, 1.0, 0.5).is_ok(),
                "g {g}"
            );
            let moved = Cubic {
                gamma: if g < 0.5 { g + 1e-8 } else { g - 1e-8 },
            };
            assert!(closed.check_flux(&moved).is_err(), "g {g}");
            assert!(
                generic::Field::phi_at(&sol, &moved, 1.0, 0.5).is_err(),
                "g {g}"
            );
        }
    }

    #[test]
    fn analysis_agrees_with_the_generic_engine() {
        for &g in GAMMAS {
            let closed = analyse(g).unwrap();
            let gen = generic::analyse(&Cubic { gamma: g }).unwrap();
            assert_eq!(closed.convex, gen.convex, "g {g}");
            assert_relative_eq!(closed.scale, gen.scale, max_relative = GENERIC_TOL);
            assert_relative_eq!(closed.phi_max, gen.phi_max, max_relative = 1e-7);
            assert_relative_eq!(closed.f_max, gen.f_max, max_relative = GENERIC_TOL);
            assert_eq!(closed.inflections.len(), gen.inflections.len(), "g {g}");
            for (a, b) in closed.inflections.iter().zip(&gen.inflections) {
                assert_relative_eq!(a, b, max_relative = GENERIC_TOL);
            }
            for (a, b) in [(closed.phi_c, gen.phi_c), (closed.phi_d, gen.phi_d)] {
                assert_eq!(a.is_some(), b.is_some(), "g {g}");
                if let (Some(a), Some(b)) = (a, b) {
                    assert_relative_eq!(a, b, epsilon = GENERIC_TOL);
                }
            }
            for i in 0..=10 {
                let p = i as f64 / 10.0;
                let a = image_point(g, p).unwrap();
                let b = generic::image_point(&Cubic { gamma: g }, &gen, p).unwrap();
                assert_eq!(a.is_some(), b.is_some(), "g {g} phi {p}: {a:?} {b:?}");
                if let (Some(a), Some(b)) = (a, b) {
                    assert_relative_eq!(a, b, epsilon = GENERIC_TOL);
                }
            }
        }
    }

    #[test]
    fn velocities_match_3_1_and_the_generic_limits() {
        for &g in GAMMAS {
            let c = Cubic { gamma: g };
            for i in 0..=10 {
                let p = i as f64 / 10.0;
                let v = segregation_velocities(g, 0.7, p);
                let w = generic::segregation_velocities(&c, 0.7, p);
                assert_relative_eq!(v.large, w.large, epsilon = EXACT);
                assert_relative_eq!(v.small, w.small, epsilon = EXACT);
            }
            // Mass balance of the two species: phi w_s + (1 - phi) w_l = 0 relative to w.
            let v = segregation_velocities(g, 0.7, 0.3);
            assert!((0.3 * v.small + 0.7 * v.large).abs() < EXACT);
        }
    }
}
