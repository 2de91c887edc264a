//! The mirrored class: fluxes whose single inflection point lies in (0, phi_max) (the
//! maximum skewed towards high concentrations of fines, e.g. the mirrored cubic
//! F(phi) = A (1 - phi) phi (1 - k (1 - phi))), solved exactly through the reflection
//! phi -> 1 - phi, psi -> 1 - psi.
//!
//! # The symmetry
//!
//! Let F be any flux of (2.13) and F~(phi) = F(1 - phi). F~ satisfies (2.13) too, has the
//! same maximum 1/4 at phi~_max = 1 - phi_max (so the same normalisation A), and
//! F~'(phi) = -F'(1 - phi), F~''(phi) = F''(1 - phi): an inflection x of F is an inflection
//! 1 - x of F~, with the sign change of F'' reversed in direction. A single inflection of F
//! in (0, phi_max) is therefore a single inflection of F~ in (phi~_max, 1), the paper's
//! class (3.5), and F'' > 0 below x means F~'' > 0 above 1 - x, as (3.5) requires.
//!
//! **Claim.** If phi(xi, psi) is the entropy solution of (4.3),
//! d(phi)/d(xi) + d(-S_r F(phi))/d(psi) = 0 on psi in [0, 1] with the no-flux walls (2.21)
//! and the inflow phi(0, psi) = phi_in(psi), then
//!
//! phi~(xi, psi) = 1 - phi(xi, 1 - psi)
//!
//! is the entropy solution of the same law with F~ in place of F, the same S_r > 0, and the
//! inflow phi~_in(psi) = 1 - phi_in(1 - psi).
//!
//! *Smooth parts (4.4)-(4.7).* With u = phi(xi, 1 - psi):
//! d(phi~)/d(xi) = -phi_xi, and d(-S_r F~(phi~))/d(psi) = d(-S_r F(u))/d(psi)
//! = -S_r F'(u) u_psi = -S_r F'(u) (-phi_psi) = S_r F'(phi) phi_psi, so
//! d(phi~)/d(xi) + d(-S_r F~(phi~))/d(psi) = -(phi_xi - S_r F'(phi) phi_psi) = -(4.4) = 0.
//! The sign of the flux term is unchanged (no -S_r becomes +S_r): the reflection of psi and
//! the reflection of phi each reverse it once. A characteristic of slope c(phi) = -S_r F'(phi)
//! (4.7) maps to one of slope -c(phi) = -S_r F~'(1 - phi) = c~(phi~), as it must.
//!
//! *Jumps (4.8)-(4.9).* Reflection exchanges the sides: the state above a mapped jump
//! (at 1 - psi) is phi~_+ = 1 - phi_-, the state below phi~_- = 1 - phi_+. So
//! `[[phi~]]` = phi~_+ - phi~_- = phi_+ - phi_- = `[[phi]]`, and
//! `[[F~(phi~)]]` = F(phi_-) - F(phi_+) = -`[[F]]`; the mapped path psi~ = 1 - psi has
//! dpsi~/dxi = -dpsi/dxi = S_r `[[F]]/[[phi]]` = -S_r `[[F~]]/[[phi~]]`: the jump condition
//! (4.9) for F~. A semi-shock (chord tangent at one state) maps to a semi-shock, since the
//! chord's tangency is a property of the graph of F, which the reflection maps onto the
//! graph of F~; image points (3.6) map as phi° -> 1 - phi°, i.e. (1 - phi)°~ = 1 - phi°.
//!
//! *Admissibility.* Oleinik's condition is equivalent to Kruzkov's entropy inequalities
//! d|phi - k|/d(xi) + d(sgn(phi - k)(-S_r)(F(phi) - F(k)))/d(psi) <= 0 for every k. With
//! k~ = 1 - k, |phi~ - k~| = |phi - k| at the reflected point, and the entropy flux of F~,
//! sgn(phi~ - k~)(F~(phi~) - F~(k~)) = -sgn(phi - k)(F(phi) - F(k)), changes sign while
//! d/d(psi) changes sign under psi -> 1 - psi: the inequality for (phi~, k~) at (xi, psi) is
//! the inequality for (phi, k) at (xi, 1 - psi). So the entropy solution maps to the entropy
//! solution, and by uniqueness of that solution, every wave type is preserved: shocks to
//! shocks, semi-shocks to semi-shocks, centred fans to centred fans (a fan centred at
//! (xi_c, psi_c) maps to one centred at (xi_c, 1 - psi_c)), non-centred fans to
//! non-centred fans.
//!
//! *Walls (2.21).* The no-flux condition at psi = 0 is F(phi(xi, 0)) = 0; at the reflected
//! point psi = 1, F~(phi~(xi, 1)) = F(phi(xi, 0)) = 0, and likewise at the other wall: the
//! two conditions map to each other (F and F~ vanish at both 0 and 1).
//!
//! *Mass.* integral_0^1 phi~ dpsi = 1 - integral_0^1 phi dpsi.
//!
//! # The two inflow problems
//!
//! - **Homogeneous (5.1)**, phi_in = phi0: phi~_in = 1 - phi0, homogeneous again. The
//!   homogeneous problem of F with phi0 is the reflection of the homogeneous problem of F~
//!   with 1 - phi0.
//! - **Normally graded (6.1)**, phi_in = 1 (small particles) for psi >= psi_A and 0 (large
//!   particles) below: phi~_in(psi) = 1 - phi_in(1 - psi) = 0 for 1 - psi >= psi_A, i.e.
//!   psi <= 1 - psi_A, and 1 above. That is (6.1) again, small particles above large, with
//!   the discontinuity at 1 - psi_A (the value at the discontinuity itself, a single line,
//!   does not change the entropy solution). Reflecting the depth puts the small particles
//!   at the bottom, and exchanging the species puts them back on top: the normally graded
//!   problem maps to itself, not to an inversely graded one. The graded problem of F with
//!   psi_A is the reflection of the graded problem of F~ with 1 - psi_A, for every psi_A in
//!   (0, 1), in every regime of F~ (convex, (b), (c) and the pinched structure below
//!   psi_A*). Nothing of the mirrored graded problem is left to another construction.
//!
//! (An inversely graded inflow, large above small, would map to an inversely graded inflow:
//! neither section 6 nor this crate constructs it; `segflux simulate` and `segflux track`
//! solve any inflow.)
//!
//! # Names of the points and waves
//!
//! The letters keep their physical meaning in every class, so that a quantity measured in
//! the flow (the ratio xi_C / xi_B of (6.27)-(6.29), say) has the same name whichever side
//! of phi_max the inflection lies on, and the names join continuously across the convex
//! fluxes (the mirrored cubic is convex for k <= 1/2 and solved without reflection there):
//!
//! - graded: B is on the base, where the first small particle reaches it; C is on the
//!   surface, where the first large particle reaches it (the paper's meanings, section 6).
//!   The reflection of the point C~ of F~ (on the surface) lies on the base and is the
//!   point B of F; the reflection of B~ is C. **B and C are exchanged**, in the points and
//!   in the wave names (AB <-> AC, BD -> CD, BF <-> CF, CE -> BE).
//! - homogeneous: A = (0, 0) on the base and B = (0, 1) on the surface (section 5): the
//!   reflection of A~ is B and that of B~ is A. **A and B are exchanged** (AF <-> BF,
//!   AE <-> BE). The centred fan of the semi-shock and fan regimes is then centred at B.
//! - every other point (D, E, F, G, H) is the reflection of the point of the same name:
//!   P = (xi_P~, 1 - psi_P~), defined by the same equation of sections 5-6 applied to F~.
//!   F lies where the final interface starts in both classes: (xi_F, phi0) in the
//!   homogeneous problem, (xi_F, 1 - psi_A) in the graded one. In the pinched structure H,
//!   where the lens reaches the wall first, is the reflection of H~ = C~, so H = B (the lens
//!   reaches the base, and the first small particle with it).
//!
//! | point | standard class | mirrored class (reflection of) |
//! |---|---|---|
//! | homogeneous A | (0, 0), base | (0, 0): B~ = (0, 1) reflected |
//! | homogeneous B | (0, 1), surface, fan centre in regimes (b), (c) | (0, 1): A~ reflected, fan centre |
//! | graded A | (0, psi_A) | (0, psi_A): A~ = (0, 1 - psi_A) reflected |
//! | graded B | (xi_B, 0), (6.3) | (xi_C~, 0): C~ reflected, (6.4) or (6.13) for F~ |
//! | graded C | (xi_C, 1), (6.4) or (6.13) | (xi_B~, 1): B~ reflected, (6.3) for F~ |
//! | D, E, F, G, H | as in sections 5-6 | P~ reflected |
//!
//! The regime names are those of the reflected problem (the structures are the same, upside
//! down), and the JSON says `"mirrored": true`. Concentrations reported with a solution
//! (phi_F, phi_E, phi_D, phi_inf, image points, wave parameters) are the concentrations of
//! the reflected characteristics, 1 - those of the problem of F~; `phi_top` and `phi_fan`
//! become the other end of their fan (the graded fan at A spans [phi_top, 1], the
//! homogeneous fan [0, phi_fan]). The solution keeps the problem of F~ it reflects in its
//! field `mirrored` and evaluates the field from it: phi(xi, psi) = 1 - phi~(xi, 1 - psi).

use crate::analysis::{image_point, FluxAnalysis, InflectionSide};
use crate::error::{Error, Result};
use crate::field::{Field, Law, Piece, Profile};
use crate::flux::Flux;
use crate::interval::Interval;
use crate::solution::{GradedSolution, HomogeneousSolution, PinchedParts, Point, Wave};

/// The reflected flux F~(phi) = F(1 - phi), with F~' = -F'(1 - phi), F~'' = F''(1 - phi),
/// F~''' = -F'''(1 - phi).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Mirror<F>(pub F);

impl<F: Flux> Flux for Mirror<F> {
    fn f(&self, phi: f64) -> f64 {
        self.0.f(1.0 - phi)
    }
    fn df(&self, phi: f64) -> f64 {
        -self.0.df(1.0 - phi)
    }
    fn d2f(&self, phi: f64) -> f64 {
        self.0.d2f(1.0 - phi)
    }
    fn d3f(&self, phi: f64) -> Option<f64> {
        self.0.d3f(1.0 - phi).map(|v| -v)
    }
    fn eval2(&self, phi: f64) -> [f64; 3] {
        let [f, d1, d2] = self.0.eval2(1.0 - phi);
        [f, -d1, d2]
    }
    fn eval1(&self, phi: f64) -> [f64; 2] {
        let [f, d1] = self.0.eval1(1.0 - phi);
        [f, -d1]
    }
    fn enclose(&self, x: Interval) -> Option<[Interval; 4]> {
        // 1 - x with outward rounding: the interval subtraction rounds outward.
        let y = Interval::point(1.0) - x;
        let [f, d1, d2, d3] = self.0.enclose(y)?;
        Some([f, -d1, d2, -d3])
    }
    fn name(&self) -> String {
        format!("{} mirrored, F(1 - phi)", self.0.name())
    }
    fn applied_scale(&self) -> f64 {
        self.0.applied_scale()
    }
}

/// A sized handle on any flux, so that `&F` for an unsized `F` becomes a `&dyn Flux`: the
/// solvers reach this module from inside their own generic code, and reflecting `F` as
/// `Mirror<&F>` there would ask the compiler for Mirror<&Mirror<&..>> without end (each
/// solve of F~ is, to the type system, a solve that may be mirrored again). Through
/// `&dyn Flux` the reflected type is always `Mirror<&dyn Flux>`.
struct ByRef<'a, F: ?Sized>(&'a F);

impl<F: Flux + ?Sized> Flux for ByRef<'_, F> {
    fn f(&self, phi: f64) -> f64 {
        self.0.f(phi)
    }
    fn df(&self, phi: f64) -> f64 {
        self.0.df(phi)
    }
    fn d2f(&self, phi: f64) -> f64 {
        self.0.d2f(phi)
    }
    fn d3f(&self, phi: f64) -> Option<f64> {
        self.0.d3f(phi)
    }
    fn eval2(&self, phi: f64) -> [f64; 3] {
        self.0.eval2(phi)
    }
    fn eval1(&self, phi: f64) -> [f64; 2] {
        self.0.eval1(phi)
    }
    fn enclose(&self, x: Interval) -> Option<[Interval; 4]> {
        self.0.enclose(x)
    }
    fn certificate(&self) -> Option<&crate::rigorous::Certificate> {
        self.0.certificate()
    }
    fn name(&self) -> String {
        self.0.name()
    }
    fn applied_scale(&self) -> f64 {
        self.0.applied_scale()
    }
}

/// Whether the flux of this analysis is in the mirrored class: a single inflection point
/// in (0, phi_max).
pub(crate) fn is_mirrored(a: &FluxAnalysis) -> bool {
    a.inflection_side() == Some(InflectionSide::BelowMax)
}

/// The regime of the graded problem of a mirrored flux (that of the reflected problem) and
/// phi_F reflected; see [`crate::graded::graded_regime`].
pub(crate) fn graded_regime<F: Flux + ?Sized>(
    flux: &F,
    a: &FluxAnalysis,
    psi_a: f64,
) -> Result<(crate::solution::GradedRegime, Option<f64>)> {
    let b = mirror_analysis(flux, a)?;
    let by = ByRef(flux);
    let m = Mirror(&by as &dyn Flux);
    let (r, phi_f) = crate::graded::graded_regime(&m, &b, reflect_parameter("psi_A", psi_a)?)?;
    Ok((r, phi_f.map(|p| 1.0 - p)))
}

/// The analysis of F~ from the analysis of F, without analysing F~ again: validation and
/// positivity carry over exactly under the reflection, phi_max~ = 1 - phi_max, the same
/// maximum and normalisation, inflections 1 - x (ascending); phi_C~ and phi_D~ (3.3), (3.9)
/// are then found on F~ by the same routines as for any flux.
pub(crate) fn mirror_analysis<F: Flux + ?Sized>(
    flux: &F,
    a: &FluxAnalysis,
) -> Result<FluxAnalysis> {
    let by = ByRef(flux);
    let m = Mirror(&by as &dyn Flux);
    let mut b = FluxAnalysis {
        scale: a.scale,
        phi_max: 1.0 - a.phi_max,
        f_max: a.f_max,
        convex: a.convex,
        inflections: a.inflections.iter().rev().map(|x| 1.0 - x).collect(),
        phi_c: None,
        phi_d: None,
        fingerprint: Some(crate::fingerprint::FluxFingerprint::of(&m, 1.0 - a.phi_max)),
    };
    if !b.convex {
        b.phi_c = image_point(&m, &b, 1.0)?;
        b.phi_d = crate::analysis::image_preimage_of_one(&m, &b)?;
    }
    Ok(b)
}

/// 1 - x for the problem of F~, refused where it rounds to 0 or 1 (x within 1.1e-16 of 0
/// or 1: the reflected problem would be a pure phase) with the parameter named.
fn reflect_parameter(name: &str, x: f64) -> Result<f64> {
    let y = 1.0 - x;
    if y > 0.0 && y < 1.0 {
        Ok(y)
    } else {
        Err(Error::MirrorRoundsAway {
            name: name.to_string(),
            value: x,
        })
    }
}

/// The homogeneous problem (section 5) of a flux of the mirrored class: the reflection of
/// the problem of F~ with inflow 1 - phi0.
pub(crate) fn solve_homogeneous<F: Flux + ?Sized>(
    flux: &F,
    a: &FluxAnalysis,
    phi0: f64,
    sr: f64,
) -> Result<HomogeneousSolution> {
    crate::homogeneous::check_open_unit("phi0", phi0)?;
    let b = mirror_analysis(flux, a)?;
    let by = ByRef(flux);
    let m = Mirror(&by as &dyn Flux);
    let inner =
        crate::homogeneous::solve_homogeneous(&m, &b, reflect_parameter("phi0", phi0)?, sr)?;
    Ok(reflect_homogeneous(inner, phi0))
}

/// The normally graded problem (section 6) of a flux of the mirrored class: the reflection
/// of the graded problem of F~ with the discontinuity at 1 - psi_A.
pub(crate) fn solve_graded<F: Flux + ?Sized>(
    flux: &F,
    a: &FluxAnalysis,
    psi_a: f64,
    sr: f64,
) -> Result<GradedSolution> {
    crate::homogeneous::check_open_unit("psi_A", psi_a)?;
    let b = mirror_analysis(flux, a)?;
    let by = ByRef(flux);
    let m = Mirror(&by as &dyn Flux);
    let inner = crate::graded::solve_graded(&m, &b, reflect_parameter("psi_A", psi_a)?, sr)
        .map_err(|e| match e {
            // The error speaks of the problem asked, not of its reflection.
            Error::NotCovered {
                flux: _,
                structure,
                psi_a: _,
                psi_a_min: _,
            } => Error::NotCovered {
                flux: flux.name(),
                structure,
                psi_a,
                psi_a_min: None,
            },
            e => e,
        })?;
    Ok(reflect_graded(inner, psi_a))
}

/// (xi, psi) -> (xi, 1 - psi).
pub(crate) fn reflect_point(p: Point) -> Point {
    Point::new(p.xi, 1.0 - p.psi)
}

/// A wave name with the letters `x` and `y` exchanged (see the module docs), letters in
/// alphabetical order as every name of [`crate::solution::WaveName`] has them.
fn swap_letters(name: &str, x: char, y: char) -> String {
    let mut c: Vec<char> = name
        .chars()
        .map(|ch| match ch {
            _ if ch == x => y,
            _ if ch == y => x,
            _ => ch,
        })
        .collect();
    c.sort_unstable();
    c.into_iter().collect()
}

fn reflect_wave(w: &Wave, swap: (char, char)) -> Wave {
    Wave {
        name: swap_letters(&w.name, swap.0, swap.1),
        kind: w.kind,
        path: w.path.iter().map(|&p| reflect_point(p)).collect(),
        phi: w.phi.as_ref().map(|v| v.iter().map(|p| 1.0 - p).collect()),
    }
}

fn reflect_opt(x: Option<f64>) -> Option<f64> {
    x.map(|v| 1.0 - v)
}

/// The homogeneous solution of F with inflow `phi0` from that of F~ with 1 - phi0.
fn reflect_homogeneous(inner: HomogeneousSolution, phi0: f64) -> HomogeneousSolution {
    HomogeneousSolution {
        phi0,
        sr: inner.sr,
        regime: inner.regime,
        phi0_image: reflect_opt(inner.phi0_image),
        phi_fan: reflect_opt(inner.phi_fan),
        // A and B exchanged: A on the base, B on the surface, as in section 5.
        a: reflect_point(inner.b),
        b: reflect_point(inner.a),
        e: inner.e.map(reflect_point),
        f: reflect_point(inner.f),
        xi_f: inner.xi_f,
        waves: inner
            .waves
            .iter()
            .map(|w| reflect_wave(w, ('A', 'B')))
            .collect(),
        mirrored: Some(Box::new(inner)),
        fingerprint: None,
    }
}

/// The graded solution of F with discontinuity `psi_a` from that of F~ with 1 - psi_A.
fn reflect_graded(inner: GradedSolution, psi_a: f64) -> GradedSolution {
    let mut s = GradedSolution::assemble(
        psi_a,
        inner.sr,
        inner.regime,
        1.0 - inner.phi_top,
        reflect_opt(inner.phi_d),
        reflect_opt(inner.phi_inf),
        inner.inflections.iter().rev().map(|x| 1.0 - x).collect(),
        // B and C exchanged: B on the base, C on the surface, as in section 6.
        [inner.a, inner.c, inner.b, inner.f].map(reflect_point),
    );
    s.phi_f = reflect_opt(inner.phi_f);
    s.phi_e = reflect_opt(inner.phi_e);
    s.d = inner.d.map(reflect_point);
    s.e = inner.e.map(reflect_point);
    s.pinched = inner.pinched.as_ref().map(|p| {
        Box::new(PinchedParts {
            g: reflect_point(p.g),
            h: reflect_point(p.h),
            phi_h: 1.0 - p.phi_h,
            gh: p.gh.clone(),
        })
    });
    // The curves are those of the problem of F~, in its parameters (see the module docs).
    s.de = inner.de.clone();
    s.ef = inner.ef.clone();
    s.waves = inner
        .waves
        .iter()
        .map(|w| reflect_wave(w, ('B', 'C')))
        .collect();
    s.mirrored = Some(Box::new(inner));
    s
}

/// The profile of a mirrored solution at `xi` from the profile of the problem of F~ it
/// reflects (`inner`): the pieces in reverse order with psi -> 1 - psi; a constant phi~
/// becomes 1 - phi~; a centred fan of F~ with centre (xi_c, psi_c) and phi~ in
/// [lo, hi] becomes the centred fan of F with centre (xi_c, 1 - psi_c) and phi in
/// [1 - hi, 1 - lo] (psi = 1 - psi~ = (1 - psi_c) - S_r F'(phi)(xi - xi_c), by
/// F~'(phi~) = -F'(phi)); a non-centred fan keeps its DE parameters of F~ and is evaluated
/// through `inner` ([`eval_law`]).
pub(crate) fn profile_at<S: Field, F: Flux + ?Sized>(
    inner: &S,
    flux: &F,
    xi: f64,
) -> Result<Profile> {
    let p = inner.profile_at(&Mirror(flux), xi)?;
    let pieces = p
        .pieces
        .iter()
        .rev()
        .map(|q| Piece {
            psi_lo: 1.0 - q.psi_hi,
            psi_hi: 1.0 - q.psi_lo,
            law: match q.law {
                Law::Constant { phi } => Law::Constant { phi: 1.0 - phi },
                Law::CentredFan {
                    centre,
                    phi_lo,
                    phi_hi,
                } => Law::CentredFan {
                    centre: reflect_point(centre),
                    phi_lo: 1.0 - phi_hi,
                    phi_hi: 1.0 - phi_lo,
                },
                Law::NonCentredFan { p_lo, p_hi } => Law::NonCentredFan { p_lo, p_hi },
            },
        })
        .collect();
    Ok(Profile { xi: p.xi, pieces })
}

/// A law of a mirrored profile at (xi, psi): constants and centred fans are laws of F
/// (see [`profile_at`]); a non-centred fan is 1 - phi~(xi, 1 - psi) of the problem of F~.
pub(crate) fn eval_law<S: Field, F: Flux + ?Sized>(
    inner: &S,
    flux: &F,
    law: &Law,
    xi: f64,
    psi: f64,
) -> Result<f64> {
    match law {
        Law::NonCentredFan { .. } => Ok(1.0 - inner.eval_law(&Mirror(flux), law, xi, 1.0 - psi)?),
        _ => inner.eval_law(flux, law, xi, psi),
    }
}

/// The mass of a mirrored solution at `xi`: 1 minus that of the problem of F~.
pub(crate) fn mass_at<S: Field, F: Flux + ?Sized>(inner: &S, flux: &F, xi: f64) -> Result<f64> {
    Ok(1.0 - inner.mass_at(&Mirror(flux), xi)?)
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // exact values: wall positions, pure phases, the inflow
mod tests {
    use super::*;
    use crate::model::{Graded, Homogeneous, Model, Regime};
    use crate::solution::{GradedRegime, HomogeneousRegime};
    use crate::FluxFamily;

    /// Pointwise agreement of the reflected solution of F with the solution of F~ built from
    /// its own formula: both come from root finding and ODE solves to ~1e-13 on curves whose
    /// conditioning near fan edges and semi-shocks amplifies that by up to ~1e3; 1e-9 is far
    /// below any misplaced wave (which moves phi by O(1) over a band of width O(1e-3)).
    const IDENTITY_TOL: f64 = 1e-9;
    /// Key points of the two solutions: the same construction on fluxes that differ by the
    /// rounding of 1 - phi (one ulp), so they agree to the constructions' 1e-12.
    const POINT_TOL: f64 = 1e-10;
    /// Mass of the reflected solution (1 - the mass of the reflected problem, integrated to
    /// the 1e-10 of [`crate::field`]'s tests).
    const MASS_TOL: f64 = 1e-10;
    /// The mass integrated independently of [`Field::mass_at`], by the midpoint rule on
    /// `MIDPOINTS` points of phi_at: O(jumps / MIDPOINTS) = O(1e-4) at the worst, with
    /// a few jumps of size 1 in each profile.
    const MIDPOINT_MASS_TOL: f64 = 2e-4;
    const MIDPOINTS: usize = 10_000;

    fn member(formula: &str, k: f64) -> crate::ExprFlux {
        FluxFamily::from_ron(
            &format!(
                r#"(name: "m", formula: "{formula}",
                    parameters: {{ "k": (default: 0.5, min: 0.0, max: 1.0) }}, normalise: true)"#
            ),
            "test",
        )
        .unwrap()
        .instantiate(&[("k".into(), k)])
        .unwrap()
    }

    /// The mirrored cubic, F(phi) = A (1 - phi) phi (1 - k (1 - phi)), and the cubic (3.4)
    /// with gamma = k it is the reflection of, each from its own formula.
    fn pair(k: f64) -> (Model, Model) {
        (
            Model::new(member("phi * (1 - phi) * (1 - k * (1 - phi))", k)).unwrap(),
            Model::new(member("phi * (1 - phi) * (1 - k * phi)", k)).unwrap(),
        )
    }

    #[test]
    fn the_side_of_the_inflection_is_reported() {
        let (m, c) = pair(0.9);
        assert_eq!(
            m.analysis().inflection_side(),
            Some(InflectionSide::BelowMax)
        );
        assert_eq!(
            c.analysis().inflection_side(),
            Some(InflectionSide::AboveMax)
        );
        assert_eq!(pair(0.3).0.analysis().inflection_side(), None); // convex
                                                                    // The analysis of F~ derived from that of F is the analysis of F~ itself.
        let b = mirror_analysis(m.flux(), m.analysis()).unwrap();
        let d = c.analysis();
        for (x, y) in [
            (b.phi_max, d.phi_max),
            (b.inflections[0], d.inflections[0]),
            (b.phi_c.unwrap(), d.phi_c.unwrap()),
            (b.phi_d.unwrap(), d.phi_d.unwrap()),
            (b.scale, d.scale),
        ] {
            assert!((x - y).abs() < POINT_TOL, "{x} {y}");
        }
    }

    /// The points of `a` against the reflections of those of `b`, with the letters `swap`
    /// exchanged in `b`'s names.
    fn close_points(a: &[(&'static str, Point)], b: &[(&'static str, Point)], swap: (char, char)) {
        let mut b: Vec<(String, Point)> = b
            .iter()
            .map(|(n, p)| (swap_letters(n, swap.0, swap.1), *p))
            .collect();
        b.sort_by(|x, y| x.0.cmp(&y.0));
        assert_eq!(
            a.iter().map(|p| p.0.to_string()).collect::<Vec<_>>(),
            b.iter().map(|p| p.0.clone()).collect::<Vec<_>>()
        );
        for ((n, p), (_, q)) in a.iter().zip(&b) {
            let dxi = if p.xi.is_infinite() || q.xi.is_infinite() {
                assert_eq!(p.xi, q.xi, "{n}");
                0.0
            } else {
                (p.xi - q.xi).abs() / q.xi.abs().max(1.0)
            };
            assert!(
                dxi < POINT_TOL && (p.psi - (1.0 - q.psi)).abs() < POINT_TOL,
                "{n}: {p:?} against the reflection of {q:?}"
            );
        }
    }

    /// phi(xi, psi) of F against 1 - phi~(xi, 1 - psi) of F~ on a grid over the structure,
    /// and the mass, by `mass_at` and by an independent midpoint sum of phi_at.
    fn identity_and_mass<FF: crate::Engine>(
        s: &crate::Solution<'_, FF>,
        t: &crate::Solution<'_, FF>,
        mass: f64,
    ) {
        let xe = s.xi_extent();
        for i in 0..=24 {
            let xi = xe * i as f64 / 20.0;
            for j in 0..=40 {
                let psi = j as f64 / 40.0;
                let a = s.phi_at(xi, psi).unwrap();
                let b = 1.0 - t.phi_at(xi, 1.0 - psi).unwrap();
                // On a wave either side may be returned: skip points on a jump of the
                // reference (its values just above and below differ).
                let up = 1.0 - t.phi_at(xi, (1.0 - psi + 1e-7).min(1.0)).unwrap();
                let dn = 1.0 - t.phi_at(xi, (1.0 - psi - 1e-7).max(0.0)).unwrap();
                if (up - dn).abs() > 1e-3 {
                    continue;
                }
                assert!(
                    (a - b).abs() < IDENTITY_TOL,
                    "phi({xi}, {psi}) = {a}, reflection {b}"
                );
            }
            let m = s.mass_at(xi).unwrap();
            assert!((m - mass).abs() < MASS_TOL, "mass at {xi}: {m}");
            let p = s.profile_at(xi).unwrap();
            let mid: f64 = (0..MIDPOINTS)
                .map(|j| {
                    s.phi_in_profile(&p, (j as f64 + 0.5) / MIDPOINTS as f64)
                        .unwrap()
                })
                .sum::<f64>()
                / MIDPOINTS as f64;
            assert!(
                (mid - mass).abs() < MIDPOINT_MASS_TOL,
                "midpoint mass at {xi}: {mid}"
            );
            // The profile is ascending, contiguous and spans [0, 1].
            assert_eq!(p.pieces.first().unwrap().psi_lo, 0.0);
            assert_eq!(p.pieces.last().unwrap().psi_hi, 1.0);
            for w in p.pieces.windows(2) {
                assert_eq!(w[0].psi_hi, w[1].psi_lo);
            }
        }
    }

    #[test]
    fn homogeneous_mirrored_cubic_is_the_reflection_in_every_regime() {
        let (m, c) = pair(0.9);
        // 1 - phi0 in the three regimes of F~: three shocks (1 - phi0 <= phi_D~ = 1/9),
        // semi-shock, fan (1 - phi0 >= phi_inf~ = 0.7037).
        for (phi0, regime) in [
            (0.95, HomogeneousRegime::ThreeShock),
            (0.5, HomogeneousRegime::SemiShock),
            (0.2, HomogeneousRegime::Fan),
        ] {
            let s = m.solve(Homogeneous::new(phi0, 0.7).unwrap()).unwrap();
            let t = c.solve(Homogeneous::new(1.0 - phi0, 0.7).unwrap()).unwrap();
            assert_eq!(s.regime(), Regime::Homogeneous(regime), "phi0 {phi0}");
            close_points(&s.points(), &t.points(), ('A', 'B'));
            identity_and_mass(&s, &t, phi0);
            let crate::model::Exact::Homogeneous(h) = s.exact() else {
                unreachable!()
            };
            assert!(h.mirrored.is_some() && h.phi0 == phi0);
        }
    }

    #[test]
    fn graded_mirrored_cubic_is_the_reflection_in_every_regime() {
        // psi_A maps to 1 - psi_A: regimes (b), (c) and the pinched structure of F~, and
        // the convex case; k = 1 puts F at infinity.
        for (k, psi_a, regime) in [
            (0.3, 0.4, GradedRegime::Convex),
            (0.65, 0.4, GradedRegime::NonConvex),
            (0.9, 0.8, GradedRegime::NonConvexSemiShock),
            (0.9, 0.97, GradedRegime::NonConvexPinched),
            (1.0, 0.5, GradedRegime::NonConvexSemiShock),
        ] {
            let (m, c) = pair(k);
            let s = m.solve(Graded::new(psi_a, 0.5).unwrap()).unwrap();
            let t = c.solve(Graded::new(1.0 - psi_a, 0.5).unwrap()).unwrap();
            assert_eq!(s.regime(), Regime::Graded(regime), "k {k} psi_A {psi_a}");
            close_points(&s.points(), &t.points(), ('B', 'C'));
            identity_and_mass(&s, &t, 1.0 - psi_a);
            // The wave names are those of the reflected problem with B and C exchanged.
            let names = |x: &crate::Solution<'_, _>| {
                let mut v: Vec<String> = x.waves().iter().map(|w| w.name.clone()).collect();
                v.sort();
                v
            };
            if k > 0.5 {
                let mut tn: Vec<String> = names(&t)
                    .iter()
                    .map(|n| swap_letters(n, 'B', 'C'))
                    .collect();
                tn.sort();
                assert_eq!(names(&s), tn);
            }
            // The inflow (6.1): small particles above psi_A, large below.
            assert_eq!(s.phi_at(0.0, 0.5 * psi_a).unwrap(), 0.0);
            assert_eq!(s.phi_at(0.0, 0.5 * (1.0 + psi_a)).unwrap(), 1.0);
        }
    }

    /// The far field of both problems is the fully segregated state, small particles at the
    /// bottom: F of (6.10) lies on psi = 1 - psi_A for the mirrored class too.
    #[test]
    fn mirrored_graded_ends_inversely_graded() {
        let (m, _) = pair(0.9);
        let s = m.solve(Graded::new(0.8, 0.5).unwrap()).unwrap();
        let f = s.points().iter().find(|p| p.0 == "F").unwrap().1;
        assert!((f.psi - 0.2).abs() < 1e-12);
        let far = 2.0 * f.xi;
        assert_eq!(s.phi_at(far, 0.1).unwrap(), 1.0);
        assert_eq!(s.phi_at(far, 0.3).unwrap(), 0.0);
    }

    #[test]
    fn two_inflections_name_the_commands_that_solve_them() {
        let two = FluxFamily::from_ron(
            r#"(name: "wavy", formula: "phi * (1 - phi) * (1 + 0.9 * sin(6 * phi))")"#,
            "wavy",
        )
        .unwrap()
        .instantiate(&[])
        .unwrap();
        let m = Model::new(two).unwrap();
        assert_eq!(m.analysis().inflection_side(), None);
        for e in [
            m.solve(Homogeneous::new(0.5, 1.0).unwrap()).err().unwrap(),
            m.solve(Graded::new(0.5, 1.0).unwrap()).err().unwrap(),
        ] {
            let text = e.to_string();
            assert!(matches!(e, Error::OutsideClass { .. }), "{text}");
            assert!(
                text.contains("segflux simulate") && text.contains("segflux track"),
                "{text}"
            );
        }
    }

    #[test]
    fn a_reflection_that_rounds_to_a_pure_phase_is_refused() {
        let (m, _) = pair(0.9);
        let e = m
            .solve(Homogeneous::new(1e-17, 1.0).unwrap())
            .err()
            .unwrap();
        assert!(
            matches!(e, Error::MirrorRoundsAway { ref name, .. } if name == "phi0"),
            "{e}"
        );
        let e = m.solve(Graded::new(1e-17, 1.0).unwrap()).err().unwrap();
        assert!(
            matches!(e, Error::MirrorRoundsAway { ref name, .. } if name == "psi_A"),
            "{e}"
        );
    }
}
