//! Flux analysis (section 3): validation against (2.13), the maximum and normalisation,
//! convexity, inflection points, image points (3.6), phi_crit = 1° (3.3), phi_D (3.9), and
//! the Oleinik admissibility of a jump (section 4).

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::flux::Flux;
use crate::numerics::{newton_bracketed, sign_changes};

/// |F(0)| and |F(1)| up to this fraction of max |F| count as zero: formulas such as
/// sin(pi phi) give F(1) ~ 1e-16 by rounding, which (2.13) must not reject.
pub const END_ZERO_RTOL: f64 = 1e-12;
/// Interior points where validation checks F > 0 and finite derivatives.
pub(crate) const VALIDATION_POINTS: usize = 256;

/// Check a flux against (2.13): F(0) = F(1) = 0, F > 0 and F, F', F'' finite inside, and
/// F' finite at the ends (the characteristic speeds at the walls, (4.7)).
pub fn validate<F: Flux + ?Sized>(flux: &F) -> Result<()> {
    let name = flux.name();
    let mut fmax = 0.0f64;
    for i in 1..VALIDATION_POINTS {
        let phi = i as f64 / VALIDATION_POINTS as f64;
        let [f, d1, d2] = flux.eval2(phi);
        for (what, v) in [("F", f), ("F'", d1), ("F''", d2)] {
            if !v.is_finite() {
                return Err(Error::NonFinite {
                    flux: name,
                    what: what.to_string(),
                    phi,
                    value: v,
                });
            }
        }
        if f <= 0.0 {
            return Err(Error::NotPositive {
                flux: name,
                phi,
                value: f,
            });
        }
        fmax = fmax.max(f);
    }
    for end in [0.0, 1.0] {
        let f = flux.f(end);
        if !f.is_finite() {
            return Err(Error::SingularAtEnd {
                flux: name,
                what: "F".into(),
                end,
                value: f,
            });
        }
        if f.abs() > END_ZERO_RTOL * fmax {
            return Err(Error::NotZeroAtEnd {
                flux: name,
                end,
                value: f,
            });
        }
        let d = flux.df(end);
        if !d.is_finite() {
            return Err(Error::SingularAtEnd {
                flux: name,
                what: "F'".into(),
                end,
                value: d,
            });
        }
    }
    Ok(())
}

/// The largest |F| at the validation points (the size of F for relative tolerances).
pub(crate) fn sampled_size<F: Flux + ?Sized>(flux: &F) -> f64 {
    (1..VALIDATION_POINTS)
        .map(|i| flux.f(i as f64 / VALIDATION_POINTS as f64).abs())
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max)
}

/// The global maximum of F on [0, 1]: `(phi_max, F(phi_max))`. For a flux with interval
/// enclosures, the proven maximum (branch and bound, [`crate::rigorous::maximum`]);
/// otherwise the best of the sign changes of F' found by the sampled search.
pub fn maximum<F: Flux + ?Sized>(flux: &F) -> Result<(f64, f64)> {
    if let Some(c) = flux.certificate() {
        return Ok((c.phi_max, flux.f(c.phi_max)));
    }
    if let Some((x, _)) = crate::rigorous::maximum(flux) {
        return Ok((x, flux.f(x)));
    }
    let crit = sign_changes("F'", 0.0, 1.0, &|x| flux.df(x))?;
    crit.into_iter()
        .map(|x| (x, flux.f(x)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .ok_or_else(|| Error::NoInteriorMaximum { flux: flux.name() })
}

/// The analysis of a flux: the key concentrations of section 3.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FluxAnalysis {
    /// The factor A that makes max F = 1/4 for the underlying formula (the applied
    /// normalisation times 1/(4 max F)); A_gamma for the cubic (3.4).
    pub scale: f64,
    /// Where F is largest.
    pub phi_max: f64,
    /// max F.
    pub f_max: f64,
    /// Convex in the paper's sense: -S_r F'' > 0 on (0, 1), i.e. no inflection point.
    pub convex: bool,
    /// Every point in (0, 1) where F'' changes sign, ascending.
    pub inflections: Vec<f64>,
    /// phi_crit = phi_C = 1°, the image point of 1 (3.3), (3.8); `None` if it does not exist.
    pub phi_c: Option<f64>,
    /// phi_D, the concentration whose image point is 1 (3.9); `None` if it does not exist.
    pub phi_d: Option<f64>,
    /// The fingerprint of the flux analysed, checked by the functions that take a flux
    /// beside its analysis. Not serialised: an analysis read back from JSON carries none
    /// and is not checked.
    #[serde(skip)]
    pub fingerprint: Option<crate::fingerprint::FluxFingerprint>,
}

/// Where the single inflection point of a singly non-convex flux lies against its maximum.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum InflectionSide {
    /// In (phi_max, 1): the paper's class (3.5).
    AboveMax,
    /// In (0, phi_max): the mirrored class, solved through phi -> 1 - phi, psi -> 1 - psi
    /// ([`crate::mirror`]).
    BelowMax,
}

impl InflectionSide {
    /// The name in the JSON (`inflection_side` of `segflux analyse`).
    pub fn as_str(self) -> &'static str {
        match self {
            Self::AboveMax => "above-max",
            Self::BelowMax => "below-max",
        }
    }
}

impl FluxAnalysis {
    /// `Ok` if `flux` is the flux this analysis was computed for (its [`Self::fingerprint`]
    /// matches; an analysis without one is not checked), otherwise
    /// [`Error::MalformedSolution`] with [`crate::error::Defect::OtherFlux`].
    pub fn check_flux<F: Flux + ?Sized>(&self, flux: &F) -> Result<()> {
        crate::fingerprint::check_flux(
            &self.fingerprint,
            flux,
            crate::fingerprint::Recorded::Analysis,
        )
    }

    /// Which side of phi_max the single inflection point lies on; `None` for a convex flux
    /// or one with several inflection points.
    pub fn inflection_side(&self) -> Option<InflectionSide> {
        match self.inflections.as_slice() {
            [x] if *x > self.phi_max => Some(InflectionSide::AboveMax),
            [x] if *x < self.phi_max => Some(InflectionSide::BelowMax),
            _ => None,
        }
    }

    /// The single inflection point phi_inf in (phi_max, 1) of the paper's class of singly
    /// non-convex fluxes, (3.5); `None` for a convex flux or one outside that class.
    pub fn phi_inf(&self) -> Option<f64> {
        match self.inflections.as_slice() {
            [x] if *x > self.phi_max => Some(*x),
            _ => None,
        }
    }
}

/// Analyse a flux: validate it, then find phi_max, the inflection points, phi_C and phi_D.
pub fn analyse<F: Flux + ?Sized>(flux: &F) -> Result<FluxAnalysis> {
    let inflections = match flux.certificate() {
        // Proven at construction: validation, maximum and inflections.
        Some(c) => c.inflections.clone(),
        None => {
            validate(flux)?;
            if flux
                .enclose(crate::interval::Interval::point(0.5))
                .is_some()
            {
                crate::rigorous::prove_valid(flux, sampled_size(flux))?;
            }
            crate::rigorous::inflections(flux).map(|(v, _)| v)
        }
    };
    let (phi_max, f_max) = maximum(flux)?;
    let inflections = match inflections {
        Some(v) => v,
        None => sign_changes("F''", 0.0, 1.0, &|x| flux.d2f(x))?,
    };
    let convex = inflections.is_empty();
    let mut a = FluxAnalysis {
        scale: flux.applied_scale() * 0.25 / f_max,
        phi_max,
        f_max,
        convex,
        inflections,
        phi_c: None,
        phi_d: None,
        fingerprint: Some(crate::fingerprint::FluxFingerprint::of(flux, phi_max)),
    };
    if !convex {
        a.phi_c = image_point(flux, &a, 1.0)?;
        a.phi_d = image_preimage_of_one(flux, &a)?;
    }
    Ok(a)
}

/// The tangent-chord function of (3.6): G(y) = F'(y)(phi - y) - (F(phi) - F(y)), zero when
/// y is an image point of phi; returned with dG/dy = F''(y)(phi - y).
#[inline]
fn tangent_chord<F: Flux + ?Sized>(flux: &F, phi: f64, f_phi: f64, y: f64) -> (f64, f64) {
    let [f, d1, d2] = flux.eval2(y);
    (d1 * (phi - y) - (f_phi - f), d2 * (phi - y))
}

/// The image point phi° of `phi`, eq. (3.6): F'(phi°) = (F(phi) - F(phi°)) / (phi - phi°),
/// phi° != phi, in [0, 1]; `None` if there is none (every phi of a convex flux, and
/// phi < phi_D of a non-convex one). At an inflection point the image is the point itself.
///
/// Method: between consecutive inflection points F'' has one sign, so G (see
/// `tangent_chord`) is strictly monotone on each piece of [0, 1] cut at the inflection
/// points and at phi; the pieces not touching phi hold at most one root each, found by
/// safeguarded Newton. With several candidates (fluxes with several inflections) the one
/// nearest to phi is returned.
pub fn image_point<F: Flux + ?Sized>(flux: &F, a: &FluxAnalysis, phi: f64) -> Result<Option<f64>> {
    a.check_flux(flux)?;
    image_point_with(flux, &a.inflections, phi)
}

/// [`image_point`] given only the inflection points of the flux.
pub(crate) fn image_point_with<F: Flux + ?Sized>(
    flux: &F,
    inflections: &[f64],
    phi: f64,
) -> Result<Option<f64>> {
    crate::error::check_unit("phi", phi)?;
    if inflections.is_empty() {
        return Ok(None);
    }
    #[allow(clippy::float_cmp)] // exactly at an inflection point, the tangent is the chord
    if let Some(&x) = inflections.iter().find(|&&x| x == phi) {
        return Ok(Some(x));
    }
    // Next to an inflection point x the image is close to phi and G is O(|phi - x|^3):
    // its value there is lost to rounding. Solve instead K(y) = 0, where
    // G(y) = -(phi - y)^2 K(y) and K(y) = integral_0^1 (1 - u) F''(y + (phi - y) u) du
    // has a simple root at the image point and no cancellation.
    if let Some(&x) = inflections
        .iter()
        .find(|&&x| (x - phi).abs() < NEAR_INFLECTION)
    {
        return image_near_inflection(flux, inflections, x, phi);
    }
    let f_phi = flux.f(phi);
    let n = inflections.len() + 1;
    let cut = |k: usize| {
        if k == 0 {
            0.0
        } else if k == n {
            1.0
        } else {
            inflections[k - 1]
        }
    };
    let mut best: Option<f64> = None;
    for k in 0..n {
        let (lo, hi) = (cut(k), cut(k + 1));
        if phi >= lo && phi <= hi {
            continue; // the pieces next to phi hold no other root: G is monotone from G(phi) = 0
        }
        let (glo, _) = tangent_chord(flux, phi, f_phi, lo);
        let (ghi, _) = tangent_chord(flux, phi, f_phi, hi);
        // An image at a wall (phi = phi_D has image 1) makes G vanish at the piece's end,
        // where rounding may give it either sign: accept the end within IMAGE_END_RTOL.
        let tol = IMAGE_END_RTOL * (f_phi.abs() + flux.df(lo).abs() + flux.df(hi).abs());
        let end_root = if (k == 0 && glo.abs() <= tol) || (k + 1 == n && ghi.abs() <= tol) {
            Some(if k + 1 == n && ghi.abs() <= tol {
                hi
            } else {
                lo
            })
        } else {
            None
        };
        if glo == 0.0 || ghi == 0.0 || glo.signum() != ghi.signum() || end_root.is_some() {
            let y = match end_root {
                Some(y) if glo.signum() == ghi.signum() => y,
                _ => newton_bracketed("image point (3.6)", lo, hi, |y| {
                    tangent_chord(flux, phi, f_phi, y)
                })?,
            };
            if best.is_none_or(|b| (y - phi).abs() < (b - phi).abs()) {
                best = Some(y);
            }
        }
    }
    Ok(best)
}

/// |G| at a wall below this fraction of the flux's scale counts as zero: G's rounding there
/// is a few ulps of F(phi) and F'.
pub(crate) const IMAGE_END_RTOL: f64 = 1e-13;

/// Within this distance of an inflection point the image point is found from the
/// integral form K of (3.6) (see [`image_point`]): G is O(d^3) there and its rounding
/// of ~1e-16 would bound the image's accuracy by ~(1e-16)^(1/3) relative.
pub(crate) const NEAR_INFLECTION: f64 = 1e-2;

/// 8-point Gauss-Legendre on [0, 1]: exact for polynomial F'' up to degree 14, and to
/// rounding for an analytic F'' over the short intervals (< 2 NEAR_INFLECTION) it is used on.
pub(crate) const GAUSS_8_UNIT: [(f64, f64); 8] = [
    (0.019_855_071_751_231_856, 0.050_614_268_145_188_13),
    (0.101_666_761_293_186_63, 0.111_190_517_226_687_24),
    (0.237_233_795_041_835_5, 0.156_853_322_938_943_64),
    (0.408_282_678_752_175_1, 0.181_341_891_689_181),
    (0.591_717_321_247_825, 0.181_341_891_689_181),
    (0.762_766_204_958_164_5, 0.156_853_322_938_943_64),
    (0.898_333_238_706_813_4, 0.111_190_517_226_687_24),
    (0.980_144_928_248_768_1, 0.050_614_268_145_188_13),
];

fn image_near_inflection<F: Flux + ?Sized>(
    flux: &F,
    inflections: &[f64],
    x: f64,
    phi: f64,
) -> Result<Option<f64>> {
    let k = |y: f64| -> f64 {
        GAUSS_8_UNIT
            .iter()
            .map(|(u, w)| w * (1.0 - u) * flux.d2f(y + (phi - y) * u))
            .sum()
    };
    // The image lies on the other side of x, within the piece up to the next inflection.
    let (lo, hi) = if phi < x {
        (
            x,
            inflections.iter().copied().find(|&v| v > x).unwrap_or(1.0),
        )
    } else {
        (
            inflections
                .iter()
                .copied()
                .rev()
                .find(|&v| v < x)
                .unwrap_or(0.0),
            x,
        )
    };
    // Start with a bracket a few times the distance to x wide, then widen to the piece.
    let d = 4.0 * (x - phi).abs();
    let (a, b) = if phi < x {
        (lo, (x + d).min(hi))
    } else {
        ((x - d).max(lo), hi)
    };
    let (a, b) = if k(a).signum() != k(b).signum() {
        (a, b)
    } else {
        (lo, hi)
    };
    if k(a).signum() == k(b).signum() {
        return Ok(None); // the tangent meets F again only outside [0, 1]
    }
    crate::numerics::brent("image point near an inflection (3.6)", a, b, k).map(Some)
}

/// phi_D of (3.9): the phi whose image point is 1, i.e. where the tangent at 1 meets F
/// again: F(phi) = F'(1)(phi - 1). Searched below the first inflection point, where
/// k(phi) = F(phi) - F'(1)(phi - 1) is concave with k(0) = F'(1) <= 0; if F'(1) = 0 (a double
/// zero at 1, as for the cubic with gamma = 1) phi_D = 0.
pub(crate) fn image_preimage_of_one<F: Flux + ?Sized>(
    flux: &F,
    a: &FluxAnalysis,
) -> Result<Option<f64>> {
    let d1 = flux.df(1.0);
    if d1 >= 0.0 {
        return Ok(Some(0.0));
    }
    // A wall slope F'(1) tiny against F'(0) (phi (1 - phi) e^(-300 phi): 1e-130 of it) puts
    // phi_D next to 0, where k(phi) = F'(0) phi + F'(1) + O(phi^2): take that root, exact to
    // relative O(phi_D) ~ 1e-12 at most, rather than bisect through 400 binades to it.
    let d0 = flux.df(0.0);
    if d0 > 0.0 && -d1 <= PHI_D_LINEAR * d0 {
        return Ok(Some(-d1 / d0));
    }
    let hi = a.inflections[0];
    if 1.0 - hi < NEAR_INFLECTION {
        // phi_D, phi_inf and 1 nearly coincide (the cubic near gamma = 1/2): k is then
        // O((1 - phi)^3) and lost to rounding. As for image points, solve the integral form
        // k(phi) = (1 - phi)^2 K(phi), K(phi) = integral_0^1 (1 - u) F''(1 + (phi - 1) u) du.
        let kk = |x: f64| -> f64 {
            GAUSS_8_UNIT
                .iter()
                .map(|(u, w)| w * (1.0 - u) * flux.d2f(1.0 + (x - 1.0) * u))
                .sum()
        };
        let lo = (1.0 - 8.0 * (1.0 - hi)).max(0.0);
        let lo = if kk(lo).signum() == kk(hi).signum() {
            0.0
        } else {
            lo
        };
        if kk(lo).signum() == kk(hi).signum() {
            return Ok(None);
        }
        return crate::numerics::brent("phi_D (3.9) near phi_inf", lo, hi, kk).map(Some);
    }
    let k = |x: f64| {
        let [f, d] = flux.eval1(x);
        (f - d1 * (x - 1.0), d - d1)
    };
    if k(hi).0 <= 0.0 {
        return Ok(None);
    }
    newton_bracketed("phi_D (3.9)", 0.0, hi, k).map(Some)
}

/// phi_D below this is taken from the linearisation of (3.9) at phi = 0 (see
/// `image_preimage_of_one`): its relative error is O(phi_D), below 1e-12.
const PHI_D_LINEAR: f64 = 1e-12;

/// Outcome of the Oleinik admissibility test of a jump.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Admissibility {
    /// The jump satisfies the Oleinik entropy condition (within [`OLEINIK_TOL`]).
    pub admissible: bool,
    /// min over phi between the states of [chord slope - secant slope from phi_-], in F
    /// units; >= 0 for an admissible jump, ~0 where the chord is tangent (a semi-shock).
    pub margin: f64,
    /// The chord is tangent to F at phi_- or phi_+ (a semi-shock, section 4).
    pub semi_shock: bool,
}

/// Slack of the Oleinik test, in units of F' (the flux is O(1)): the margin of an exact
/// semi-shock is zero analytically and ~1e-15 numerically.
pub const OLEINIK_TOL: f64 = 1e-9;
/// Sample points of the Oleinik test between the two states.
const OLEINIK_POINTS: usize = 2000;

/// Oleinik's entropy condition for a jump from `phi_minus` (rearward, lower psi) to
/// `phi_plus` (forward), section 4: the area between F and the chord lies to the left when
/// traversed from phi_- to phi_+. For the law (4.3) with flux -S_r F this is
/// (F(phi) - F(phi_-)) / (phi - phi_-) <= `[[F]] / [[phi]]` for every phi between the states.
pub fn oleinik<F: Flux + ?Sized>(flux: &F, phi_minus: f64, phi_plus: f64) -> Admissibility {
    let fm = flux.f(phi_minus);
    let d = phi_plus - phi_minus;
    let chord = (flux.f(phi_plus) - fm) / d;
    let mut margin = f64::INFINITY;
    for i in 1..OLEINIK_POINTS {
        let phi = phi_minus + d * i as f64 / OLEINIK_POINTS as f64;
        let secant = (flux.f(phi) - fm) / (phi - phi_minus);
        margin = margin.min(chord - secant);
    }
    let tangent_minus = (flux.df(phi_minus) - chord).abs() <= OLEINIK_TOL.sqrt();
    let tangent_plus = (flux.df(phi_plus) - chord).abs() <= OLEINIK_TOL.sqrt();
    Admissibility {
        admissible: margin >= -OLEINIK_TOL,
        margin,
        semi_shock: margin >= -OLEINIK_TOL && (tangent_minus || tangent_plus),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flux::{FnFlux, Quadratic};
    use approx::assert_relative_eq;

    fn cubic(g: f64) -> impl Flux {
        FnFlux {
            f: move |p: f64| p * (1.0 - p) * (1.0 - g * p),
            df: move |p: f64| 1.0 - 2.0 * (1.0 + g) * p + 3.0 * g * p * p,
            d2f: move |p: f64| -2.0 * (1.0 + g) + 6.0 * g * p,
            name: "cubic".into(),
        }
    }

    #[test]
    fn quadratic_is_convex_with_max_at_half() {
        let a = analyse(&Quadratic).unwrap();
        assert!(a.convex);
        assert_relative_eq!(a.phi_max, 0.5, max_relative = 1e-14);
        assert_relative_eq!(a.scale, 1.0, max_relative = 1e-14);
        assert!(a.phi_c.is_none() && a.phi_d.is_none());
        assert!(image_point(&Quadratic, &a, 0.3).unwrap().is_none());
    }

    #[test]
    fn cubic_key_points_match_3_5_3_7_3_8_3_9() {
        let g = 0.9;
        let f = cubic(g);
        let a = analyse(&f).unwrap();
        assert!(!a.convex);
        assert_relative_eq!(
            a.phi_inf().unwrap(),
            (1.0 + g) / (3.0 * g),
            max_relative = 1e-13
        );
        assert_relative_eq!(a.phi_c.unwrap(), 1.0 / (2.0 * g), max_relative = 1e-13);
        assert_relative_eq!(a.phi_d.unwrap(), (1.0 - g) / g, max_relative = 1e-13);
        for phi in [0.2, 0.5, 0.6, 0.9, 1.0] {
            let exact = 0.5 * ((1.0 + g) / g - phi);
            let got = image_point(&f, &a, phi).unwrap();
            if (0.0..=1.0).contains(&exact) {
                assert_relative_eq!(got.unwrap(), exact, max_relative = 1e-12);
            } else {
                assert!(got.is_none(), "phi {phi}: {got:?}");
            }
        }
    }

    #[test]
    fn oleinik_examples_of_figure_6() {
        let f = cubic(0.9);
        assert!(oleinik(&f, 0.65, 0.0).admissible);
        assert!(!oleinik(&f, 0.0, 1.0).admissible);
        assert!(!oleinik(&f, 1.0, 0.75).admissible);
        let semi = oleinik(&f, 1.0 / 1.8, 1.0);
        assert!(semi.admissible && semi.semi_shock, "{semi:?}");
    }

    #[test]
    fn validation_rejects_bad_fluxes() {
        let not_zero = FnFlux {
            f: |p: f64| p * (1.0 - p) + 0.1,
            df: |p| 1.0 - 2.0 * p,
            d2f: |_| -2.0,
            name: "n".into(),
        };
        assert!(matches!(validate(&not_zero), Err(Error::NotZeroAtEnd { end, .. }) if end == 0.0));
        let negative = FnFlux {
            f: |p: f64| p * (1.0 - p) * (0.5 - p),
            df: |p| p,
            d2f: |p| p,
            name: "m".into(),
        };
        assert!(matches!(
            validate(&negative),
            Err(Error::NotPositive { .. })
        ));
    }
}
