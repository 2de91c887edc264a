//! The cubic as the model API's closed-form engine: recognising a RON family member as the
//! cubic (3.4) by its structure, and answering the model's questions from the closed forms.

use segflux_generic::{Flux, FluxAnalysis};

use crate::analysis::{analyse, image_point, scale, Cubic};
use crate::error::Result;

/// Relative tolerance of [`Cubic`]'s `TryFrom<&ExprFlux>` on the coefficients: the expanded
/// coefficients are exact up to a few roundings, and the family's normalisation comes from a
/// numerically located maximum (flat there, so F_max is exact to ~1 ulp); 1e-12 admits that
/// and rejects every genuinely different flux.
pub const CUBIC_MATCH_RTOL: f64 = 1e-12;

/// A RON family member is the cubic (3.4) when its formula is, by structure: a polynomial
/// c1 phi + c2 phi^2 + c3 phi^3 (exact symbolic expansion) with c2 = -(c1 + c3), so that
/// F = c1 phi (1 - phi)(1 - g phi) with g = c3 / c1 in [0, 1], normalised to max F = 1/4.
/// Any way of writing it qualifies (`phi - (1 + g) phi^2 + g phi^3` too), the quadratic
/// (2.14) as g = 0; a formula string is never compared.
impl TryFrom<&segflux_generic::ExprFlux> for Cubic {
    type Error = crate::Error;
    fn try_from(flux: &segflux_generic::ExprFlux) -> Result<Cubic> {
        let not = || crate::Error::NotCubic { flux: flux.name() };
        let c = flux.polynomial().ok_or_else(not)?;
        let cmax = c.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let tiny = |x: f64| x.abs() <= CUBIC_MATCH_RTOL * cmax;
        let coef = |k: usize| c.get(k).copied().unwrap_or(0.0);
        if cmax == 0.0 || !tiny(coef(0)) || c.iter().skip(4).any(|&x| !tiny(x)) || coef(1) <= 0.0 {
            return Err(not());
        }
        let (c1, c2, c3) = (coef(1), coef(2), coef(3));
        if !tiny(c2 + c1 + c3) {
            return Err(not());
        }
        let gamma = c3 / c1;
        if !(0.0..=1.0).contains(&gamma) {
            return Err(not());
        }
        // Normalised as (3.4) is: the member's leading factor is A_g.
        let a = flux.scale() * c1;
        if (a - scale(gamma)).abs() > CUBIC_MATCH_RTOL * scale(gamma) {
            return Err(not());
        }
        Cubic::new(gamma)
    }
}

/// The closed forms of sections 3, 5 and 6 as the model's engine: `Model::new(Cubic)`
/// answers from them, with the generic crate's types.
impl segflux_generic::Engine for Cubic {
    fn analyse(&self) -> segflux_generic::Result<FluxAnalysis> {
        Ok(analyse(self.gamma)?)
    }
    fn image_point(&self, _a: &FluxAnalysis, phi: f64) -> segflux_generic::Result<Option<f64>> {
        Ok(image_point(self.gamma, phi)?)
    }
    fn solve_homogeneous(
        &self,
        _a: &FluxAnalysis,
        phi0: f64,
        sr: f64,
    ) -> segflux_generic::Result<segflux_generic::HomogeneousSolution> {
        Ok(crate::homogeneous::solve_homogeneous(self.gamma, phi0, sr)?)
    }
    fn solve_graded(
        &self,
        _a: &FluxAnalysis,
        psi_a: f64,
        sr: f64,
    ) -> segflux_generic::Result<segflux_generic::GradedSolution> {
        Ok(crate::graded::solve_graded(self.gamma, psi_a, sr)?)
    }
    fn engine_name(&self) -> &'static str {
        "closed-form"
    }
}
