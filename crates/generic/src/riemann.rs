//! The exact Riemann problem of (4.3) for any flux of class (2.13), with any number of
//! inflection points.
//!
//! Equation (4.3), d(phi)/d(xi) + d(-S_r F(phi))/d(psi) = 0, is a scalar conservation law
//! with "time" xi and "space" psi and the flux function g(phi) = -S_r F(phi). The Riemann
//! problem is the jump phi = A for psi < 0 and phi = B for psi > 0 at xi = 0 on the whole
//! psi-line. Its entropy solution (Oleinik 1959; section 4 of the paper, the admissibility
//! of a chord of -S_r F) is self-similar, phi = phi(psi / xi), and is read off an envelope
//! of g between the two states:
//!
//! * A < B: the lower convex envelope of g on [A, B];
//! * A > B: the upper concave envelope of g on [B, A].
//!
//! Where the envelope is a chord of g, the solution jumps across it with the chord's slope as
//! speed, the Rankine-Hugoniot speed (4.9); where it follows g, there is a centred fan whose
//! characteristics have speed c(phi) = -S_r F'(phi), (4.7). A chord that touches g
//! tangentially at one end is a semi-shock (section 4, the image point (3.6) is the tangency
//! state); tangent at both ends it is a semi-shock with fans on both sides.
//!
//! # Method
//! The inflection points of F split [0, 1] into stretches where F'' has one sign; the sign
//! of each stretch is read where |F''| is largest on it, so it does not depend on the jump.
//! On [A, B] (or [B, A]) the oriented flux h (g or -g) is then convex or concave on each
//! sub-stretch, and its lower convex envelope can touch h only on the convex ones and at the
//! two ends. The envelope is built from these pieces by a monotone chain (a stack of convex
//! arcs and end points joined by common tangents), with no grid:
//!
//! * no inflection inside the interval: the envelope is h itself (convex: a fan) or the
//!   chord (concave: a shock), decided from the sign alone, with no root finding, for jumps
//!   down to one ulp;
//! * each common tangent ("bridge") of a convex arc and a point, or of two convex arcs, is a
//!   root of a tangency condition that changes sign at most once on the arc (the chord's
//!   slope is unimodal along a convex arc), so its bracket is the arc itself, and an arc
//!   that the tangent misses is recognised from the sign at its ends.
//!
//! Chord slopes and tangency conditions over spans up to [`QUADRATURE_SPAN`] are integrals
//! of h' and h'' (Gauss-Legendre), not differences of h, so that they keep their relative
//! accuracy however close the two states are; the speed of a jump of one ulp is the mean
//! of g' over it, to rounding. The tangency residuals are checked against
//! [`CONTACT_RESIDUAL_TOL`], and the envelope is checked on [`ENVELOPE_CHECK_POINTS`] grid
//! points to lie on the right side of g, so a structure that the inflection search missed
//! fails loudly instead of silently.

use crate::error::{Error, Naming, OwnNames};
use crate::flux::Flux;
use crate::numerics::{brent, newton_bracketed, sign_changes};

/// Grid points on which the finished envelope is checked against g (every chord must lie
/// below h on the whole interval, extended as a line). Inflection points missed by the
/// search would show here as a crossing, except for structure finer than (B - A)/2048.
pub const ENVELOPE_CHECK_POINTS: usize = 2049;

/// Largest residual accepted in the tangency conditions after root finding, relative to
/// S_r max|F'|: the solvers stop at a few ulps of phi, and the residuals are then a few
/// ulps of g' as well; 1e-12 is the contract of the solver.
pub const CONTACT_RESIDUAL_TOL: f64 = 1e-12;

/// Spans q - p at or below which a chord slope (h(q) - h(p))/(q - p) and the tangency gaps
/// slope - h'(p), h'(q) - slope are computed as integrals of h' and h'' by
/// [`GAUSS_LEGENDRE_8`] instead of from differences of h. The difference loses about
/// eps |h| / (q - p) to cancellation, i.e. a relative 1e-11 of a tangency gap
/// (~ |h''| (q - p)) at a span of 1e-3 for the families here (|h| / |h''| ~ 1/8), and all
/// of it below a span of ~1e-8; the 8-point rule is exact for h'' of degree 15 and its error
/// on a span of 1e-3 is below rounding for any h'' analytic on a disc of radius 0.01.
pub const QUADRATURE_SPAN: f64 = 1e-3;

/// Gauss-Legendre rule of 8 points on [0, 1], (node, weight): the standard nodes and
/// weights on [-1, 1] (Abramowitz & Stegun, table 25.4), mapped by u = (1 + t)/2, w/2.
/// Exact for polynomials of degree 15.
pub const GAUSS_LEGENDRE_8: [(f64, f64); 8] = [
    (
        0.5 * (1.0 - 0.960_289_856_497_536_3),
        0.5 * 0.101_228_536_290_376_3,
    ),
    (
        0.5 * (1.0 - 0.796_666_477_413_626_7),
        0.5 * 0.222_381_034_453_374_5,
    ),
    (
        0.5 * (1.0 - 0.525_532_409_916_329),
        0.5 * 0.313_706_645_877_887_3,
    ),
    (
        0.5 * (1.0 - 0.183_434_642_495_649_8),
        0.5 * 0.362_683_783_378_362,
    ),
    (
        0.5 * (1.0 + 0.183_434_642_495_649_8),
        0.5 * 0.362_683_783_378_362,
    ),
    (
        0.5 * (1.0 + 0.525_532_409_916_329),
        0.5 * 0.313_706_645_877_887_3,
    ),
    (
        0.5 * (1.0 + 0.796_666_477_413_626_7),
        0.5 * 0.222_381_034_453_374_5,
    ),
    (
        0.5 * (1.0 + 0.960_289_856_497_536_3),
        0.5 * 0.101_228_536_290_376_3,
    ),
];

/// Samples of F'' on each stretch between inflection points; the stretch's sign is that of
/// the sample of largest magnitude, which stays clear of the rounding noise of F'' next to
/// its zeros (the ends of the stretch are not sampled).
const STRETCH_SAMPLES: usize = 7;

/// Slack for the final "envelope on the right side of g" check, relative to the range of g
/// over the interval: the chord and g agree to rounding at the contact points, so values of
/// order 1e-15 on the wrong side are rounding, while a missed structure gives a violation of
/// order the grid spacing squared times |g''| (at least ~1e-8 on the check grid of an
/// interval of length 0.1).
const ENVELOPE_SIDE_TOL: f64 = 1e-11;

/// Absolute slack of the same check in units of eps (|h| + S_r): a flux written as an
/// expanded polynomial loses up to the size of its terms (order 1 here) to cancellation in
/// each evaluation, which dominates the check on an interval shorter than ~1e-4.
const ENVELOPE_ROUNDING_ULPS: f64 = 64.0;

/// What can go wrong in a Riemann problem.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RiemannError {
    /// A state is not a concentration in [0, 1].
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    BadState {
        /// Which state: `left` (A, psi < 0) or `right` (B, psi > 0), written through
        /// [`RiemannError::message_with`].
        field: String,
        /// The value given.
        value: f64,
    },
    /// S_r (the field `sr`) is not positive and finite.
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    BadSr {
        /// The value given.
        value: f64,
    },
    /// xi < 0 or not finite at an evaluation point.
    #[error("xi = {xi} must be finite and >= 0 (the Riemann problem starts at xi = 0)")]
    BadPoint {
        /// The value given.
        xi: f64,
    },
    /// A tangency (contact point) of the envelope could not be solved for.
    #[error("contact point of the envelope on [{lo}, {hi}] near phi = {near}: {reason}")]
    Contact {
        /// Lower end of the envelope's interval.
        lo: f64,
        /// Upper end.
        hi: f64,
        /// Where the contact was sought.
        near: f64,
        /// What failed.
        reason: String,
    },
    /// The envelope found crosses g: a structure the inflection search missed.
    #[error("the envelope on [{lo}, {hi}] crosses -S_r F at phi = {phi} by {by:e}: structure the inflection search missed")]
    EnvelopeCrossing {
        /// Lower end of the interval.
        lo: f64,
        /// Upper end.
        hi: f64,
        /// Where.
        phi: f64,
        /// By how much.
        by: f64,
    },
    /// An error of the flux (evaluation, inflection search).
    #[error(transparent)]
    Flux(#[from] Error),
}

impl RiemannError {
    /// The message with every field it names (`left`, `right`, `sr`) written by `names`
    /// ([`Naming`]); `message_with(&OwnNames)` is the [`std::fmt::Display`] form.
    pub fn message_with(&self, names: &dyn Naming) -> String {
        match self {
            RiemannError::Flux(e) => e.message_with(names),
            other => other.named(names).unwrap_or_else(|| other.to_string()),
        }
    }

    /// The message of a variant that names a field; `None` for the others.
    fn named(&self, names: &dyn Naming) -> Option<String> {
        Some(match self {
            RiemannError::BadState { field, value } => {
                format!(
                    "{} = {value} is not a concentration in [0, 1]",
                    names.field(field)
                )
            }
            RiemannError::BadSr { value } => {
                format!(
                    "{} = {value} must be positive and finite",
                    names.field("sr")
                )
            }
            _ => return None,
        })
    }
}

/// The kind of a wave of a Riemann solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RiemannWaveKind {
    /// A jump whose chord touches g at neither end in a tangent: characteristics enter it
    /// from both sides (a Lax shock, or an Oleinik shock of a non-convex flux).
    Shock,
    /// A jump tangent to g at one or both ends, with a fan adjacent on the tangent side(s):
    /// characteristics enter from one side only (section 4).
    SemiShock,
    /// A centred rarefaction fan.
    Fan,
}

impl RiemannWaveKind {
    /// The name in the JSON output.
    pub fn as_str(&self) -> &'static str {
        match self {
            RiemannWaveKind::Shock => "shock",
            RiemannWaveKind::SemiShock => "semi-shock",
            RiemannWaveKind::Fan => "fan",
        }
    }
}

/// One wave of a Riemann solution: `below` is the state on its lower-psi side (the rear,
/// phi_- of the paper), `above` the state on its upper side (phi_+).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RiemannWave {
    /// Shock, semi-shock or fan.
    pub kind: RiemannWaveKind,
    /// The state below (lower psi).
    pub below: f64,
    /// The state above (higher psi).
    pub above: f64,
    /// Slowest speed d(psi)/d(xi) of the wave (the jump's speed for a shock).
    pub speed_lo: f64,
    /// Fastest speed (equal to `speed_lo` for a jump).
    pub speed_hi: f64,
    /// For a semi-shock: the chord is tangent to g on its lower side.
    pub tangent_below: bool,
    /// For a semi-shock: the chord is tangent to g on its upper side.
    pub tangent_above: bool,
}

/// The entropy solution of one Riemann problem of (4.3).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RiemannSolution {
    /// State for psi < 0 (A).
    pub left: f64,
    /// State for psi > 0 (B).
    pub right: f64,
    /// Segregation number.
    pub sr: f64,
    /// The waves in increasing order of speed; empty when `left == right`.
    pub waves: Vec<RiemannWave>,
    /// The fingerprint of the flux solved for, checked by [`RiemannSolution::phi_at`]
    /// against the flux it is given. Not serialised: a solution read back from JSON
    /// carries none and is not checked.
    #[serde(skip)]
    pub fingerprint: Option<crate::fingerprint::FluxFingerprint>,
}

/// A piece of the envelope of h = sigma g on [lo, hi], ascending in phi.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Piece {
    /// The envelope is the chord from a to b.
    Chord(f64, f64),
    /// The envelope follows h on [a, b].
    Arc(f64, f64),
}

/// The oriented flux h = sigma (-S_r F) whose lower convex envelope is wanted.
struct Oriented<'a, F: ?Sized> {
    flux: &'a F,
    k: f64,
}

impl<F: Flux + ?Sized> Oriented<'_, F> {
    fn h(&self, x: f64) -> f64 {
        self.k * self.flux.f(x)
    }
    fn dh(&self, x: f64) -> f64 {
        self.k * self.flux.df(x)
    }
    fn d2h(&self, x: f64) -> f64 {
        self.k * self.flux.d2f(x)
    }

    /// The chord slope (h(q) - h(p))/(q - p), p < q: for spans up to [`QUADRATURE_SPAN`]
    /// the mean of h' over [p, q], which has the relative accuracy of h' at any span.
    fn slope(&self, p: f64, q: f64) -> f64 {
        let l = q - p;
        if l > QUADRATURE_SPAN {
            (self.h(q) - self.h(p)) / l
        } else {
            GAUSS_LEGENDRE_8
                .iter()
                .map(|&(u, w)| w * self.dh(p + l * u))
                .sum()
        }
    }

    /// slope(p, q) - h'(p) = (q - p) * int_0^1 (1 - u) h''(p + (q - p) u) du, p < q.
    fn gap_left(&self, p: f64, q: f64) -> f64 {
        let l = q - p;
        if l > QUADRATURE_SPAN {
            (self.h(q) - self.h(p)) / l - self.dh(p)
        } else {
            l * GAUSS_LEGENDRE_8
                .iter()
                .map(|&(u, w)| w * (1.0 - u) * self.d2h(p + l * u))
                .sum::<f64>()
        }
    }

    /// h'(q) - slope(p, q) = (q - p) * int_0^1 u h''(p + (q - p) u) du, p < q.
    fn gap_right(&self, p: f64, q: f64) -> f64 {
        let l = q - p;
        if l > QUADRATURE_SPAN {
            self.dh(q) - (self.h(q) - self.h(p)) / l
        } else {
            l * GAUSS_LEGENDRE_8
                .iter()
                .map(|&(u, w)| w * u * self.d2h(p + l * u))
                .sum::<f64>()
        }
    }
}

/// The stretches of [0, 1] on which F'' has one sign: `inflections` (ascending, in (0, 1))
/// bound them, and `sign[k]` (+1, -1, or 0 where F'' vanishes identically) is the sign of
/// F'' between `inflections[k - 1]` and `inflections[k]` (0 and 1 at the ends).
#[derive(Debug, Clone, PartialEq)]
struct Stretches {
    inflections: Vec<f64>,
    sign: Vec<f64>,
}

impl Stretches {
    /// From the flux's certified inflection points where it has them, else from the sign
    /// changes of F'' (the search of [`crate::analyse`]).
    fn of<F: Flux + ?Sized>(flux: &F) -> Result<Self, RiemannError> {
        let found = match flux.certificate().and_then(|c| c.inflections.clone()) {
            Some(v) => v,
            None => sign_changes("F''", 0.0, 1.0, &|x| flux.d2f(x))?,
        };
        let mut ends = vec![0.0];
        ends.extend(found.iter().copied().filter(|&c| c > 0.0 && c < 1.0));
        ends.push(1.0);
        let mut inflections = Vec::with_capacity(ends.len());
        let mut sign: Vec<f64> = Vec::with_capacity(ends.len());
        for w in ends.windows(2) {
            let (a, b) = (w[0], w[1]);
            let mut best = 0.0f64;
            for i in 1..=STRETCH_SAMPLES {
                let x = a + (b - a) * i as f64 / (STRETCH_SAMPLES + 1) as f64;
                let v = flux.d2f(x);
                if !v.is_finite() {
                    return Err(Error::NonFinite {
                        flux: flux.name(),
                        what: "F''".into(),
                        phi: x,
                        value: v,
                    }
                    .into());
                }
                if v.abs() > best.abs() {
                    best = v;
                }
            }
            let s = if best == 0.0 { 0.0 } else { best.signum() };
            // A zero of F'' without a change of sign between two stretches is no boundary.
            #[allow(clippy::float_cmp)] // signs are exactly -1, 0 or 1
            if sign.last() == Some(&s) {
                continue;
            }
            if !sign.is_empty() {
                inflections.push(a);
            }
            sign.push(s);
        }
        Ok(Stretches { inflections, sign })
    }
}

/// Solve the Riemann problem phi = `left` (psi < 0), `right` (psi > 0) of (4.3).
///
/// ```
/// use segflux_generic::{riemann::solve_riemann, Quadratic};
/// // Quadratic flux: -S_r F is convex, and fines above coarse (0 below, 1 above) fan out.
/// let sol = solve_riemann(&Quadratic, 0.0, 1.0, 1.0).unwrap();
/// assert_eq!(sol.waves.len(), 1);
/// assert_eq!(sol.waves[0].kind.as_str(), "fan");
/// assert!((sol.phi_at(&Quadratic, 1.0, 0.0).unwrap() - 0.5).abs() < 1e-14);
/// ```
pub fn solve_riemann<F: Flux + ?Sized>(
    flux: &F,
    left: f64,
    right: f64,
    sr: f64,
) -> Result<RiemannSolution, RiemannError> {
    for (field, value) in [("left", left), ("right", right)] {
        if !(0.0..=1.0).contains(&value) {
            return Err(RiemannError::BadState {
                field: field.into(),
                value,
            });
        }
    }
    if !(sr.is_finite() && sr > 0.0) {
        return Err(RiemannError::BadSr { value: sr });
    }
    #[allow(clippy::float_cmp)] // equal states: no wave at all
    if left == right {
        return Ok(RiemannSolution {
            left,
            right,
            sr,
            waves: Vec::new(),
            fingerprint: Some(crate::fingerprint::FluxFingerprint::sampled(flux)),
        });
    }
    let stretches = Stretches::of(flux)?;
    // h = sigma g with g = -S_r F: sigma = +1 (lower convex envelope of g) for A < B,
    // sigma = -1 (upper concave envelope of g = -(lower convex envelope of -g)) for A > B.
    let sigma = if left < right { 1.0 } else { -1.0 };
    let h = Oriented {
        flux,
        k: -sigma * sr,
    };
    let (lo, hi) = (left.min(right), left.max(right));
    let pieces = lower_envelope(&h, &stretches, lo, hi)?;
    // Waves in order of speed: ascending phi for sigma = +1, descending for sigma = -1;
    // speed = g' = sigma h' on arcs, sigma times the chord slope of h on chords.
    let ordered: Vec<Piece> = if sigma > 0.0 {
        pieces
    } else {
        pieces.into_iter().rev().collect()
    };
    let last = ordered.len();
    let mut waves = Vec::with_capacity(last);
    for (i, p) in ordered.iter().enumerate() {
        let wave = match *p {
            Piece::Arc(a, b) => {
                let (below, above) = if sigma > 0.0 { (a, b) } else { (b, a) };
                RiemannWave {
                    kind: RiemannWaveKind::Fan,
                    below,
                    above,
                    speed_lo: sigma * h.dh(below),
                    speed_hi: sigma * h.dh(above),
                    tangent_below: false,
                    tangent_above: false,
                }
            }
            Piece::Chord(a, b) => {
                let (below, above) = if sigma > 0.0 { (a, b) } else { (b, a) };
                let s = sigma * h.slope(a, b);
                let arc = |j: Option<&Piece>| matches!(j, Some(Piece::Arc(..)));
                let tangent_below = i > 0 && arc(ordered.get(i - 1));
                let tangent_above = i + 1 < last && arc(ordered.get(i + 1));
                RiemannWave {
                    kind: if tangent_below || tangent_above {
                        RiemannWaveKind::SemiShock
                    } else {
                        RiemannWaveKind::Shock
                    },
                    below,
                    above,
                    speed_lo: s,
                    speed_hi: s,
                    tangent_below,
                    tangent_above,
                }
            }
        };
        waves.push(wave);
    }
    Ok(RiemannSolution {
        left,
        right,
        sr,
        waves,
        fingerprint: Some(crate::fingerprint::FluxFingerprint::sampled(flux)),
    })
}

impl RiemannSolution {
    /// phi at (xi, psi): the self-similar solution phi(psi / xi), with the fan states the
    /// roots of -S_r F'(phi) = psi / xi, (4.7). At xi = 0 the initial jump (A for psi < 0,
    /// B for psi >= 0). On a jump either side's value may be returned. `flux` must be the
    /// flux solved for: another is refused ([`RiemannError::Flux`] with
    /// [`crate::error::Defect::OtherFlux`]).
    pub fn phi_at<F: Flux + ?Sized>(
        &self,
        flux: &F,
        xi: f64,
        psi: f64,
    ) -> Result<f64, RiemannError> {
        crate::fingerprint::check_flux(
            &self.fingerprint,
            flux,
            crate::fingerprint::Recorded::Riemann,
        )?;
        if !(xi.is_finite() && xi >= 0.0) {
            return Err(RiemannError::BadPoint { xi });
        }
        if xi == 0.0 || self.waves.is_empty() {
            return Ok(if psi < 0.0 { self.left } else { self.right });
        }
        let s = psi / xi;
        let mut state = self.left;
        for w in &self.waves {
            if s < w.speed_lo {
                return Ok(state);
            }
            if w.kind == RiemannWaveKind::Fan && s <= w.speed_hi {
                return fan_phi(flux, self.sr, w, s);
            }
            state = w.above;
        }
        Ok(state)
    }
}

/// The state phi in fan `w` whose characteristic speed -S_r F'(phi) is s, (4.7).
fn fan_phi<F: Flux + ?Sized>(
    flux: &F,
    sr: f64,
    w: &RiemannWave,
    s: f64,
) -> Result<f64, RiemannError> {
    if s <= w.speed_lo {
        return Ok(w.below);
    }
    if s >= w.speed_hi {
        return Ok(w.above);
    }
    let (lo, hi) = (w.below.min(w.above), w.below.max(w.above));
    newton_bracketed("fan state -S_r F'(phi) = psi/xi (4.7)", lo, hi, |x| {
        (-sr * flux.df(x) - s, -sr * flux.d2f(x))
    })
    .map_err(RiemannError::from)
}

/// The lower convex envelope of h on [lo, hi] as chords and arcs, ascending.
///
/// The candidates for contact with the envelope are the convex stretches of h in [lo, hi]
/// and the two ends; they are joined left to right by a monotone chain whose elements are
/// convex arcs (an end point is an arc of length zero): each new arc is bridged to the
/// top of the stack by their common lower tangent, and the top is dropped when the bridge
/// would make the envelope turn the wrong way there (the bridge meets the top only at its
/// first visible point, at a slope below the one that arrives there).
fn lower_envelope<F: Flux + ?Sized>(
    h: &Oriented<'_, F>,
    stretches: &Stretches,
    lo: f64,
    hi: f64,
) -> Result<Vec<Piece>, RiemannError> {
    let ctx = Ctx { h, lo, hi };
    // Sub-stretches of [lo, hi]: the inflections strictly inside split it; the one
    // starting at lo lies in the global stretch after every inflection <= lo.
    let first = stretches.inflections.partition_point(|&c| c <= lo);
    let mut ends = vec![lo];
    ends.extend(
        stretches.inflections[first..]
            .iter()
            .copied()
            .take_while(|&c| c < hi),
    );
    ends.push(hi);
    let mut arcs: Vec<(f64, f64)> = Vec::with_capacity(ends.len() + 1);
    for (j, w) in ends.windows(2).enumerate() {
        // h'' = k F'': convex where k F'' > 0 (an identically linear stretch is no arc:
        // its chord and its graph coincide, and a jump across it moves as one wave).
        if h.k * stretches.sign[first + j] > 0.0 {
            arcs.push((w[0], w[1]));
        }
    }
    #[allow(clippy::float_cmp)] // the ends are exact copies of lo and hi
    if arcs.first().is_none_or(|a| a.0 != lo) {
        arcs.insert(0, (lo, lo));
    }
    #[allow(clippy::float_cmp)]
    if arcs.last().is_none_or(|a| a.1 != hi) {
        arcs.push((hi, hi));
    }
    // The chain: (arc start, arc end, first visible point, last visible point, slope of
    // the bridge arriving at the first visible point).
    let mut stack: Vec<Entry> = Vec::with_capacity(arcs.len());
    for &(a, b) in &arcs {
        loop {
            let Some(top) = stack.last_mut() else {
                stack.push(Entry {
                    end: b,
                    u: a,
                    v: b,
                    slope_in: f64::NEG_INFINITY,
                });
                break;
            };
            let (p, q) = ctx.bridge((top.u, top.end), (a, b))?;
            let m = h.slope(p, q);
            let depth = stack.len();
            let top = &mut stack[depth - 1];
            if depth >= 2 && p <= top.u && m < top.slope_in {
                stack.pop();
                continue;
            }
            top.v = p;
            stack.push(Entry {
                end: b,
                u: q,
                v: b,
                slope_in: m,
            });
            break;
        }
    }
    // Assemble: each entry's visible part is an arc, each bridge a chord; a bridge into an
    // entry seen at one point only continues as the next bridge (one chord).
    let mut pieces: Vec<Piece> = Vec::with_capacity(2 * stack.len());
    for (i, e) in stack.iter().enumerate() {
        if i > 0 {
            let a = stack[i - 1].v;
            match pieces.last_mut() {
                Some(Piece::Chord(_, end)) if stack[i - 1].u >= a => *end = e.u,
                _ => pieces.push(Piece::Chord(a, e.u)),
            }
        }
        if e.v > e.u {
            pieces.push(Piece::Arc(e.u, e.v));
        }
    }
    check_envelope(h, &pieces, lo, hi)?;
    Ok(pieces)
}

/// An element of the monotone chain of [`lower_envelope`].
#[derive(Debug, Clone, Copy)]
struct Entry {
    /// The arc's end (its start is `u` or before).
    end: f64,
    /// First point of the arc on the envelope.
    u: f64,
    /// Last point of the arc on the envelope.
    v: f64,
    /// Slope of the bridge arriving at `u` (-infinity for the first entry).
    slope_in: f64,
}

/// Shared data of the contact-point solvers.
struct Ctx<'a, 'f, F: ?Sized> {
    h: &'a Oriented<'f, F>,
    lo: f64,
    hi: f64,
}

impl<F: Flux + ?Sized> Ctx<'_, '_, F> {
    fn err(&self, near: f64, reason: String) -> RiemannError {
        RiemannError::Contact {
            lo: self.lo,
            hi: self.hi,
            near,
            reason,
        }
    }

    fn slope_scale(&self) -> f64 {
        let h = self.h;
        [self.lo, self.hi, 0.5 * (self.lo + self.hi)]
            .iter()
            .map(|&x| h.dh(x).abs())
            .fold(h.k.abs(), f64::max)
    }

    /// The point of the convex arc [x0, x1] where the chord to q > x1 has the largest
    /// slope: the lower tangent from (q, h(q)) to the arc. slope(p, q) changes with p as
    /// gap_left(p, q) / (q - p), and gap_left can only cross zero downwards on a convex
    /// arc (its derivative there is -h''), so the maximum is an end or the one root.
    fn tangent_left(&self, (x0, x1): (f64, f64), q: f64) -> Result<f64, RiemannError> {
        if x1 <= x0 {
            return Ok(x0);
        }
        let g = |p: f64| self.h.gap_left(p, q);
        let (g0, g1) = (g(x0), g(x1));
        if !(g0.is_finite() && g1.is_finite()) {
            return Err(self.err(x0, format!("tangency condition not finite: {g0}, {g1}")));
        }
        if g0 <= 0.0 {
            return Ok(x0);
        }
        if g1 >= 0.0 {
            return Ok(x1);
        }
        let p = brent("tangent point of a chord (3.6)", x0, x1, g)?;
        self.check_residual(p, g(p))?;
        Ok(p)
    }

    /// The point of the convex arc [y0, y1] where the chord from p < y0 has the smallest
    /// slope: the lower tangent from (p, h(p)). slope(p, q) changes with q as
    /// gap_right(p, q) / (q - p), and gap_right crosses zero only upwards on the arc.
    fn tangent_right(&self, p: f64, (y0, y1): (f64, f64)) -> Result<f64, RiemannError> {
        if y1 <= y0 {
            return Ok(y0);
        }
        let g = |q: f64| self.h.gap_right(p, q);
        let (g0, g1) = (g(y0), g(y1));
        if !(g0.is_finite() && g1.is_finite()) {
            return Err(self.err(y0, format!("tangency condition not finite: {g0}, {g1}")));
        }
        if g0 >= 0.0 {
            return Ok(y0);
        }
        if g1 <= 0.0 {
            return Ok(y1);
        }
        let q = brent("tangent point of a chord (3.6)", y0, y1, g)?;
        self.check_residual(q, g(q))?;
        Ok(q)
    }

    /// The common lower tangent of the convex arcs X = [x0, x1] and Y = [y0, y1], x1 < y0,
    /// as its contact points (p, q); an arc of length zero is a point. With p*(q) the
    /// tangent point on X seen from q ([`Self::tangent_left`]), M(q) = slope(p*(q), q) has
    /// dM/dq = gap_right(p*(q), q) / (q - p*(q)) (the envelope theorem), and that gap can
    /// only cross zero upwards on Y; the bridge is at the minimum of M over Y.
    fn bridge(&self, x: (f64, f64), y: (f64, f64)) -> Result<(f64, f64), RiemannError> {
        if y.1 <= y.0 {
            return Ok((self.tangent_left(x, y.0)?, y.0));
        }
        if x.1 <= x.0 {
            return Ok((x.0, self.tangent_right(x.0, y)?));
        }
        let mut failed: Option<RiemannError> = None;
        let mut outer = |q: f64| match self.tangent_left(x, q) {
            Ok(p) => self.h.gap_right(p, q),
            Err(e) => {
                failed.get_or_insert(e);
                f64::NAN
            }
        };
        let (g0, g1) = (outer(y.0), outer(y.1));
        let q = if g0 >= 0.0 {
            y.0
        } else if g1 <= 0.0 {
            y.1
        } else if g0.is_nan() || g1.is_nan() {
            f64::NAN
        } else {
            brent("bitangent of two convex arcs", y.0, y.1, &mut outer).unwrap_or(f64::NAN)
        };
        if let Some(e) = failed {
            return Err(e);
        }
        if q.is_nan() {
            return Err(self.err(
                y.0,
                format!(
                    "no bitangent of the arcs [{}, {}] and [{}, {}]",
                    x.0, x.1, y.0, y.1
                ),
            ));
        }
        let p = self.tangent_left(x, q)?;
        if q > y.0 && q < y.1 {
            self.check_residual(q, self.h.gap_right(p, q))?;
        }
        Ok((p, q))
    }

    /// A tangency residual small against the scale of h'.
    fn check_residual(&self, at: f64, r: f64) -> Result<(), RiemannError> {
        if r.abs() > CONTACT_RESIDUAL_TOL * self.slope_scale() {
            return Err(self.err(at, format!("tangency residual {r:e}")));
        }
        Ok(())
    }
}

/// Every chord of the envelope, extended as a line, must lie on or below h on the whole
/// interval (it is a supporting line of a convex minorant): checked at
/// [`ENVELOPE_CHECK_POINTS`] grid points.
fn check_envelope<F: Flux + ?Sized>(
    h: &Oriented<'_, F>,
    pieces: &[Piece],
    lo: f64,
    hi: f64,
) -> Result<(), RiemannError> {
    if !pieces.iter().any(|p| matches!(p, Piece::Chord(..))) {
        return Ok(());
    }
    let n = ENVELOPE_CHECK_POINTS;
    let mut xs: Vec<f64> = (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect();
    xs[n - 1] = hi;
    xs.dedup();
    let ys: Vec<f64> = xs.iter().map(|&x| h.h(x)).collect();
    if let Some(i) = ys.iter().position(|y| !y.is_finite()) {
        return Err(Error::NonFinite {
            flux: h.flux.name(),
            what: "F".into(),
            phi: xs[i],
            value: ys[i],
        }
        .into());
    }
    let (mut ymin, mut ymax) = (f64::INFINITY, f64::NEG_INFINITY);
    for &y in &ys {
        ymin = ymin.min(y);
        ymax = ymax.max(y);
    }
    let tol = ENVELOPE_SIDE_TOL * (ymax - ymin).max(h.k.abs() * (hi - lo))
        + ENVELOPE_ROUNDING_ULPS * f64::EPSILON * (ymax.abs().max(ymin.abs()) + h.k.abs());
    for p in pieces {
        if let Piece::Chord(a, b) = *p {
            let (ha, m) = (h.h(a), h.slope(a, b));
            for (&x, &y) in xs.iter().zip(&ys) {
                let by = ha + m * (x - a) - y;
                if by > tol {
                    return Err(RiemannError::EnvelopeCrossing { lo, hi, phi: x, by });
                }
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flux::Quadratic;
    use crate::FnFlux;
    use std::collections::BTreeMap;

    fn cubic(gamma: f64) -> impl Flux {
        FnFlux {
            f: move |p: f64| p * (1.0 - p) * (1.0 - gamma * p),
            df: move |p: f64| 1.0 - 2.0 * (1.0 + gamma) * p + 3.0 * gamma * p * p,
            d2f: move |p: f64| -2.0 * (1.0 + gamma) + 6.0 * gamma * p,
            name: "cubic".into(),
        }
    }

    #[test]
    fn quadratic_fan_and_shock() {
        // g = -(phi - phi^2): g' = 2 phi - 1, convex. 0 below 1 above: fan from -1 to 1.
        let s = solve_riemann(&Quadratic, 0.0, 1.0, 1.0).unwrap();
        assert_eq!(s.waves.len(), 1);
        assert_eq!(s.waves[0].kind, RiemannWaveKind::Fan);
        assert!((s.waves[0].speed_lo + 1.0).abs() < 1e-15);
        assert!((s.waves[0].speed_hi - 1.0).abs() < 1e-15);
        let phi = s.phi_at(&Quadratic, 2.0, 0.5).unwrap();
        assert!((phi - 0.625).abs() < 1e-14, "{phi}"); // 2 phi - 1 = 1/4
                                                       // 1 below, 0 above: one shock of speed -S_r (F(0) - F(1))/(0 - 1) = 0.
        let s = solve_riemann(&Quadratic, 1.0, 0.0, 2.0).unwrap();
        assert_eq!(s.waves.len(), 1);
        assert_eq!(s.waves[0].kind, RiemannWaveKind::Shock);
        assert!(s.waves[0].speed_lo.abs() < 1e-15);
    }

    #[test]
    fn cubic_semi_shock_is_the_image_point() {
        // Section 4, figure 6(c,d): gamma = 0.9, phi_- = 0 below, phi_+ = 1 above: a fan
        // over [0, 1°] and a semi-shock from 1° to 1, with 1° = 1/(2 gamma), (3.8).
        let g = 0.9;
        let s = solve_riemann(&cubic(g), 0.0, 1.0, 1.0).unwrap();
        assert_eq!(s.waves.len(), 2, "{s:?}");
        assert_eq!(s.waves[0].kind, RiemannWaveKind::Fan);
        assert_eq!(s.waves[1].kind, RiemannWaveKind::SemiShock);
        assert!(s.waves[1].tangent_below && !s.waves[1].tangent_above);
        assert!((s.waves[1].below - 1.0 / (2.0 * g)).abs() < 1e-12);
        // 0.65 below, 0 above (figure 6a,b): a shock.
        let s = solve_riemann(&cubic(g), 0.65, 0.0, 1.0).unwrap();
        assert_eq!(s.waves.len(), 1);
        assert_eq!(s.waves[0].kind, RiemannWaveKind::Shock);
        // 1 below, 0.75 above (figure 6e,f): a fan.
        let s = solve_riemann(&cubic(g), 1.0, 0.75, 1.0).unwrap();
        assert_eq!(s.waves.len(), 1);
        assert_eq!(s.waves[0].kind, RiemannWaveKind::Fan);
    }

    /// F = phi (1 - phi)(1 - 0.9 phi)(phi + 0.2): the two-inflection test family's default
    /// (fluxes/two-inflection.ron), inflections near 0.141 and 0.815.
    fn two_inflection() -> impl Flux {
        // Expanded: phi (1 - phi)(1 - g phi)(phi + c) = c phi + (1 - c(1+g)) phi^2
        //   + (c g - (1+g)) phi^3 + g phi^4.
        let (g, c) = (0.9, 0.2);
        let (a1, a2, a3, a4) = (c, 1.0 - c * (1.0 + g), c * g - (1.0 + g), g);
        FnFlux {
            f: move |p: f64| p * (a1 + p * (a2 + p * (a3 + p * a4))),
            df: move |p: f64| a1 + p * (2.0 * a2 + p * (3.0 * a3 + p * 4.0 * a4)),
            d2f: move |p: f64| 2.0 * a2 + p * (6.0 * a3 + p * 12.0 * a4),
            name: "two-inflection".into(),
        }
    }

    /// F = phi (1 - phi)(1 + 0.3 sin(2 pi phi)): inflections near 0.082, 0.571, 0.788.
    fn three_inflection() -> impl Flux {
        let (a, k) = (0.3, 2.0 * std::f64::consts::PI);
        FnFlux {
            f: move |p: f64| p * (1.0 - p) * (1.0 + a * (k * p).sin()),
            df: move |p: f64| {
                (1.0 - 2.0 * p) * (1.0 + a * (k * p).sin()) + p * (1.0 - p) * a * k * (k * p).cos()
            },
            d2f: move |p: f64| {
                -2.0 * (1.0 + a * (k * p).sin()) + 2.0 * (1.0 - 2.0 * p) * a * k * (k * p).cos()
                    - p * (1.0 - p) * a * k * k * (k * p).sin()
            },
            name: "three-inflection".into(),
        }
    }

    /// Samples of the independent construction below.
    const DENSE_POINTS: usize = 20_001;

    /// The independent construction: the entropy solution at speed s = psi/xi is the
    /// minimiser over [A, B] of g(u) - s u for A < B (the maximiser over [B, A] for A > B),
    /// g = -S_r F: the Legendre-transform form of the envelope, by brute force on a dense
    /// grid. It shares nothing with the solver (no hull, no root finding).
    fn dense_phi(flux: &impl Flux, sr: f64, left: f64, right: f64, s: f64) -> f64 {
        let (lo, hi) = (left.min(right), left.max(right));
        let sign = if left < right { 1.0 } else { -1.0 };
        let mut best = (f64::INFINITY, lo);
        for i in 0..DENSE_POINTS {
            let u = lo + (hi - lo) * i as f64 / (DENSE_POINTS - 1) as f64;
            let v = sign * (-sr * flux.f(u) - s * u);
            if v < best.0 {
                best = (v, u);
            }
        }
        best.1
    }

    fn check_against_dense(flux: &impl Flux, expect_inflections: usize) {
        let a = crate::numerics::sign_changes("F''", 0.0, 1.0, &|x| flux.d2f(x)).unwrap();
        assert_eq!(a.len(), expect_inflections, "{}: {a:?}", flux.name());
        let states: [f64; 9] = [0.0, 0.05, 0.2, 0.37, 0.5, 0.63, 0.8, 0.95, 1.0];
        let sr = 0.7;
        let mut kinds = std::collections::BTreeSet::new();
        for &l in &states {
            for &r in &states {
                if (l - r).abs() < 1e-9 {
                    continue;
                }
                let sol = solve_riemann(flux, l, r, sr).unwrap();
                let spacing = (l - r).abs() / (DENSE_POINTS - 1) as f64;
                // Speeds increase; consecutive waves share states; the states run from A to B.
                let mut state = l;
                let mut speed = f64::NEG_INFINITY;
                for w in &sol.waves {
                    kinds.insert(w.kind.as_str());
                    assert!((w.below - state).abs() < 1e-15, "{l}->{r}: {sol:?}");
                    assert!(w.speed_lo >= speed - 1e-13 && w.speed_hi >= w.speed_lo - 1e-13);
                    // Rankine-Hugoniot (4.9) and tangency (3.6) at every jump.
                    if w.kind != RiemannWaveKind::Fan {
                        let rh = crate::flux::shock_speed(flux, sr, w.above, w.below);
                        assert!((rh - w.speed_lo).abs() < 1e-13);
                        for (t, x) in [(w.tangent_below, w.below), (w.tangent_above, w.above)] {
                            if t {
                                let c = -sr * flux.df(x);
                                assert!((c - rh).abs() < CONTACT_RESIDUAL_TOL, "{c} {rh}");
                            }
                        }
                        // Either side of the jump: the dense minimiser jumps there too.
                        let eps = 1e-7;
                        let below = dense_phi(flux, sr, l, r, w.speed_lo - eps);
                        let above = dense_phi(flux, sr, l, r, w.speed_lo + eps);
                        assert!((below - w.below).abs() < 1e-3, "{l}->{r}: {below} {w:?}");
                        assert!((above - w.above).abs() < 1e-3, "{l}->{r}: {above} {w:?}");
                    }
                    state = w.above;
                    speed = w.speed_hi;
                }
                assert!((state - r).abs() < 1e-15);
                // The field phi(s) everywhere across the wave pattern, away from jumps.
                let jumps: Vec<f64> = sol
                    .waves
                    .iter()
                    .filter(|w| w.kind != RiemannWaveKind::Fan)
                    .map(|w| w.speed_lo)
                    .collect();
                let (s0, s1) = match (sol.waves.first(), sol.waves.last()) {
                    (Some(a), Some(b)) => (a.speed_lo - 0.1, b.speed_hi + 0.1),
                    _ => (-1.0, 1.0),
                };
                for k in 0..=40 {
                    let s = s0 + (s1 - s0) * k as f64 / 40.0;
                    if jumps.iter().any(|&j| (j - s).abs() < 1e-3) {
                        continue;
                    }
                    let got = sol.phi_at(flux, 1.0, s).unwrap();
                    let want = dense_phi(flux, sr, l, r, s);
                    assert!(
                        (got - want).abs() <= 2.0 * spacing,
                        "{}: {l}->{r} at s = {s}: {got} vs dense {want}",
                        flux.name()
                    );
                }
            }
        }
        // Every flux with an inflection produces all three kinds somewhere in the set.
        if expect_inflections > 0 {
            assert_eq!(kinds.len(), 3, "{kinds:?}");
        }
    }

    #[test]
    fn against_the_dense_legendre_construction_zero_inflections() {
        check_against_dense(&Quadratic, 0);
        check_against_dense(&cubic(0.35), 0);
    }

    #[test]
    fn against_the_dense_legendre_construction_one_inflection() {
        check_against_dense(&cubic(0.9), 1);
    }

    #[test]
    fn against_the_dense_legendre_construction_two_inflections() {
        check_against_dense(&two_inflection(), 2);
    }

    #[test]
    fn against_the_dense_legendre_construction_three_inflections() {
        check_against_dense(&three_inflection(), 3);
    }

    #[test]
    fn two_convex_stretches_give_a_chord_tangent_at_both_ends() {
        // A chord tangent at both ends needs two convex stretches of g = -S_r F (for A < B)
        // or two concave ones (A > B) whose slope ranges overlap. The three-inflection flux
        // has g'' -, +, -, + and gives one; the two-inflection family (g'' -, +, -) does not:
        // its concave stretches at the ends have slopes of opposite signs.
        for flux in [&three_inflection() as &dyn Flux] {
            let mut found = 0;
            for i in 0..=20 {
                for j in 0..=20 {
                    let (l, r) = (i as f64 / 20.0, j as f64 / 20.0);
                    let s = solve_riemann(flux, l, r, 1.0).unwrap();
                    found += s
                        .waves
                        .iter()
                        .filter(|w| w.tangent_below && w.tangent_above)
                        .count();
                }
            }
            assert!(found > 0, "{}", flux.name());
        }
    }

    /// The jump sizes of the sweep: 10^-1 ... 10^-15; `None` stands for one ulp.
    fn sweep_sizes() -> Vec<Option<f64>> {
        let mut v: Vec<Option<f64>> = (1..=15).map(|k| Some(10f64.powi(-k))).collect();
        v.push(None);
        v
    }

    /// Samples of the local dense reference [`dense_phi_local`].
    const LOCAL_DENSE_POINTS: usize = 2001;

    /// Ulps of g' - s that the trapezoid sums of [`dense_phi_local`] may be off by: one for
    /// each evaluation and subtraction, a few for the sum's own rounding (the objective is
    /// compared with its neighbours, so only local rounding matters).
    const LOCAL_DENSE_ROUNDING_ULPS: f64 = 16.0;

    /// Smallest jump compared with [`dense_phi_local`]: below it, g' - s is resolved to less
    /// than 1e-3 of its variation over the jump (rounding eps |g'| against |g''| (B - A)) and
    /// the dense grid has fewer distinct f64 values than samples.
    const LOCAL_DENSE_MIN_JUMP: f64 = 1e-12;

    /// The Legendre form of [`dense_phi`] with the objective integrated from g' instead of
    /// differenced from g: the minimiser over u in [A, B] of sigma int_lo^u (g'(t) - s) dt
    /// by the trapezoid rule, which keeps its relative accuracy on tiny jumps, where
    /// g(u) - g(lo) is lost to rounding. Independent of the solver (no envelope, no root
    /// finding, no F'').
    fn dense_phi_local(flux: &impl Flux, sr: f64, left: f64, right: f64, s: f64) -> f64 {
        let (lo, hi) = (left.min(right), left.max(right));
        let sign = if left < right { 1.0 } else { -1.0 };
        let n = LOCAL_DENSE_POINTS;
        let x = |i: usize| lo + (hi - lo) * i as f64 / (n - 1) as f64;
        let slope = |u: f64| -sr * flux.df(u) - s;
        let (mut acc, mut prev_x, mut prev_d) = (0.0, lo, slope(lo));
        let mut best = (0.0, lo);
        for i in 1..n {
            let u = x(i);
            let d = slope(u);
            acc += 0.5 * (u - prev_x) * (d + prev_d);
            (prev_x, prev_d) = (u, d);
            if sign * acc < best.0 {
                best = (sign * acc, u);
            }
        }
        best.1
    }

    /// The chord slope (F(b) - F(a))/(b - a) of a polynomial F = sum c_k phi^k as the exact
    /// divided difference sum_k c_k sum_j a^j b^(k-1-j): no cancellation between F(b) and
    /// F(a), so it is exact to rounding for a jump of one ulp as for a large one.
    fn divided_difference(c: &[f64], a: f64, b: f64) -> f64 {
        c.iter()
            .enumerate()
            .skip(1)
            .map(|(k, &ck)| {
                ck * (0..k)
                    .map(|j| a.powi(j as i32) * b.powi((k - 1 - j) as i32))
                    .sum::<f64>()
            })
            .sum()
    }

    /// The chord slope of any flux: the difference quotient where it is accurate (spans
    /// over 1e-3), else the mean of F' by composite Simpson on 32 panels (error far below
    /// rounding on such spans).
    fn chord_slope(flux: &impl Flux, a: f64, b: f64) -> f64 {
        let (lo, hi) = (a.min(b), a.max(b));
        if hi - lo > 1e-3 {
            return (flux.f(hi) - flux.f(lo)) / (hi - lo);
        }
        let n = 32;
        let x = |i: usize| lo + (hi - lo) * i as f64 / n as f64;
        let mut acc = flux.df(lo) + flux.df(hi);
        for i in 1..n {
            acc += if i % 2 == 1 { 4.0 } else { 2.0 } * flux.df(x(i));
        }
        acc / (3.0 * n as f64)
    }

    /// Speeds may decrease between consecutive waves by rounding only: a few ulps of S_r F'.
    const SWEEP_SPEED_SLACK: f64 = 1e-14;
    /// The Rankine-Hugoniot speed against the chord slope, relative to S_r: the solver's
    /// difference quotient loses eps |F| / 1e-3 ~ 3e-14 at its largest, the mean of F' a
    /// few ulps.
    const SWEEP_RH_TOL: f64 = 1e-13;

    /// One flux of the sweep: the flux, F as a polynomial where it is one, and its
    /// inflection points (for the base states next to them).
    fn check_tiny_jumps(
        flux: &impl Flux,
        poly: Option<&[f64]>,
    ) -> (usize, BTreeMap<&'static str, usize>) {
        let sr = 0.8;
        let infl = crate::numerics::sign_changes("F''", 0.0, 1.0, &|x| flux.d2f(x)).unwrap();
        let mut solved = 0;
        let mut kinds: BTreeMap<&'static str, usize> = BTreeMap::new();
        for size in sweep_sizes() {
            let mut bases: Vec<f64> = (0..25).map(|i| (i as f64 + 0.37) / 25.0).collect();
            bases.push(0.0);
            let d0 = size.unwrap_or(f64::EPSILON);
            bases.push(1.0 - d0);
            for &c in &infl {
                // A jump starting at the inflection, and one straddling it.
                bases.push(c);
                bases.push(c - 0.5 * d0);
            }
            for &x in &bases {
                let (a, b) = match size {
                    Some(d) => (x, x + d),
                    None => (x, x.next_up()),
                };
                if !(a >= 0.0 && b <= 1.0) {
                    continue;
                }
                for (l, r) in [(a, b), (b, a)] {
                    let sol = solve_riemann(flux, l, r, sr)
                        .unwrap_or_else(|e| panic!("{}: {l:e} -> {r:e}: {e}", flux.name()));
                    solved += 1;
                    let ctx = format!("{}: {l:?} -> {r:?}: {sol:?}", flux.name());
                    // The waves run from A to B in order of speed.
                    let mut state = l;
                    let mut speed = f64::NEG_INFINITY;
                    for w in &sol.waves {
                        *kinds.entry(w.kind.as_str()).or_default() += 1;
                        assert_eq!(w.below.to_bits(), state.to_bits(), "{ctx}");
                        assert!(w.speed_lo >= speed - SWEEP_SPEED_SLACK * sr, "{ctx}");
                        assert!(w.speed_hi >= w.speed_lo - SWEEP_SPEED_SLACK * sr, "{ctx}");
                        if w.kind != RiemannWaveKind::Fan {
                            // Rankine-Hugoniot (4.9): the speed is the chord slope.
                            let want = -sr
                                * match poly {
                                    Some(c) => divided_difference(c, w.below, w.above),
                                    None => chord_slope(flux, w.below, w.above),
                                };
                            assert!(
                                (w.speed_lo - want).abs() <= SWEEP_RH_TOL * sr,
                                "{want:e} {ctx}"
                            );
                            for (t, x) in [(w.tangent_below, w.below), (w.tangent_above, w.above)] {
                                if t {
                                    let c = -sr * flux.df(x);
                                    assert!(
                                        (c - w.speed_lo).abs() <= SWEEP_RH_TOL * sr,
                                        "{c:e} {ctx}"
                                    );
                                }
                            }
                        }
                        state = w.above;
                        speed = w.speed_hi;
                    }
                    assert_eq!(state.to_bits(), r.to_bits(), "{ctx}");
                    // Inside one stretch of F'' the kind is known: g = -S_r F is convex
                    // where F'' < 0; A < B takes the lower convex envelope (g itself if g is
                    // convex: a fan; the chord if concave: a shock), A > B the upper concave one.
                    let d2 = [a, 0.5 * (a + b), b].map(|x| flux.d2f(x));
                    if d2.iter().all(|&v| v < -1e-6) || d2.iter().all(|&v| v > 1e-6) {
                        let g_convex = d2[0] < 0.0;
                        let want = if g_convex == (l < r) {
                            RiemannWaveKind::Fan
                        } else {
                            RiemannWaveKind::Shock
                        };
                        assert_eq!(sol.waves.len(), 1, "{ctx}");
                        assert_eq!(sol.waves[0].kind, want, "{ctx}");
                    }
                    // The entropy solution: phi(s) against the dense Legendre construction.
                    if b - a >= LOCAL_DENSE_MIN_JUMP {
                        let cs = [a, b].map(|x| -sr * flux.df(x));
                        let first = sol.waves.first().unwrap().speed_lo;
                        let last = sol.waves.last().unwrap().speed_hi;
                        let s0 = cs[0].min(cs[1]).min(first);
                        let s1 = cs[0].max(cs[1]).max(last);
                        let w = s1 - s0;
                        let jumps: Vec<f64> = sol
                            .waves
                            .iter()
                            .filter(|w| w.kind != RiemannWaveKind::Fan)
                            .map(|w| w.speed_lo)
                            .collect();
                        let spacing = (b - a) / (LOCAL_DENSE_POINTS - 1) as f64;
                        for k in 0..=12 {
                            let s = s0 - 0.1 * w + 1.2 * w * k as f64 / 12.0;
                            if jumps.iter().any(|&j| (j - s).abs() < 0.02 * w) {
                                continue;
                            }
                            let got = sol.phi_at(flux, 1.0, s).unwrap();
                            let want = dense_phi_local(flux, sr, l, r, s);
                            // The reference's g' - s carries rounding eps (|s| + |g'|),
                            // which moves its minimiser by that over |g''| (near an
                            // inflection, where g'' -> 0, the comparison is weak by nature).
                            let rounding = LOCAL_DENSE_ROUNDING_ULPS
                                * f64::EPSILON
                                * (s.abs() + sr * flux.df(want).abs())
                                / (sr * flux.d2f(want).abs());
                            assert!(
                                (got - want).abs() <= 2.0 * spacing + 4.0 * f64::EPSILON + rounding,
                                "at s = {s:e}: {got:?} vs dense {want:?}; {ctx}"
                            );
                        }
                    }
                }
            }
        }
        (solved, kinds)
    }

    #[test]
    fn every_jump_down_to_one_ulp() {
        // F as polynomials, ascending powers: quadratic, cubic (3.4) at gamma = 0.9, and the
        // two-inflection quartic phi (1 - phi)(1 - 0.9 phi)(phi + 0.2).
        let g = 0.9;
        let (gt, c) = (0.9, 0.2);
        let two = [0.0, c, 1.0 - c * (1.0 + gt), c * gt - (1.0 + gt), gt];
        let mut total = 0;
        let mut all_kinds = BTreeMap::new();
        let runs = [
            check_tiny_jumps(&Quadratic, Some(&[0.0, 1.0, -1.0])),
            check_tiny_jumps(&cubic(g), Some(&[0.0, 1.0, -(1.0 + g), g])),
            check_tiny_jumps(&two_inflection(), Some(&two)),
            check_tiny_jumps(&three_inflection(), None),
        ];
        for (n, kinds) in runs {
            total += n;
            for (k, v) in kinds {
                *all_kinds.entry(k).or_insert(0) += v;
            }
        }
        // Every base state, size and orientation was solved; each kind occurs.
        assert!(total > 3000, "{total}");
        assert_eq!(all_kinds.len(), 3, "{all_kinds:?}");
    }

    #[test]
    fn tiny_jumps_across_the_inflection_of_the_cubic() {
        // For the cubic (3.4), h = -S_r F is a cubic polynomial with its inflection at
        // c = (1 + gamma)/(3 gamma): a tangent from c + e2 (concave side) touches the convex
        // side at c - e2/2 exactly. So on [c - e1, c + e2], A < B, the lower convex envelope
        // is a fan [c - e1, c - e2/2] and a semi-shock tangent below where e2/2 < e1, and one
        // shock where e2/2 > e1; the mirror image holds for A > B (upper concave envelope,
        // the fan on the concave side). The ratios keep e2/2 - e1 away from 0 by 0.1 d.
        let g = 0.9;
        let flux = cubic(g);
        let c = (1.0 + g) / (3.0 * g);
        let sr = 1.0;
        // F'' = -2 (1 + gamma) + 6 gamma phi is evaluated with a rounding of a few ulps of
        // its terms, and is resolved near its zero to that over F''' = 6 gamma: the width
        // within which no construction can place anything relative to the inflection.
        let resolution = STRADDLE_ROUNDING_ULPS * f64::EPSILON * 2.0 * (1.0 + g) / (6.0 * g);
        for k in 2..=13 {
            let d = 10f64.powi(-k);
            for t in [0.1, 0.25, 0.45, 0.6, 0.9] {
                let (e1, e2) = (t * d, (1.0 - t) * d);
                let (a, b) = (c - e1, c + e2);
                // A < B: h = g, convex below c.
                let s = solve_riemann(&flux, a, b, sr).unwrap();
                // A > B: h = -g is convex above c; the mirror image: the tangent from
                // c - e1 touches at c + e1/2.
                let m = solve_riemann(&flux, b, a, sr).unwrap();
                for (sol, far, near, tangent, ctx) in [
                    (&s, e1, e2, c - 0.5 * e2, "A < B"),
                    (&m, e2, e1, c + 0.5 * e1, "A > B"),
                ] {
                    let ctx = format!("{ctx}, d = {d:e}, t = {t}: {sol:?}");
                    if 0.5 * near < far {
                        assert_eq!(sol.waves.len(), 2, "{ctx}");
                        assert_eq!(sol.waves[0].kind, RiemannWaveKind::Fan, "{ctx}");
                        assert_eq!(sol.waves[1].kind, RiemannWaveKind::SemiShock, "{ctx}");
                        assert!(sol.waves[1].tangent_below && !sol.waves[1].tangent_above);
                        let err = (sol.waves[1].below - tangent).abs();
                        assert!(err <= STRADDLE_TOL * d + resolution, "{err:e} {ctx}");
                    } else {
                        assert_eq!(sol.waves.len(), 1, "{ctx}");
                        assert_eq!(sol.waves[0].kind, RiemannWaveKind::Shock, "{ctx}");
                    }
                }
            }
        }
    }

    /// Error of the tangent state of a jump across the cubic's inflection, relative to the
    /// jump: the tangency condition there is a smooth function of relative size O(1) on the
    /// jump (its zero is simple), so its root is found to a few ulps of the jump and the
    /// rest is the rounding of the states c +- e themselves.
    const STRADDLE_TOL: f64 = 1e-9;
    /// Ulps of the terms of F'' in its rounding near its zero: a few per operation.
    const STRADDLE_ROUNDING_ULPS: f64 = 16.0;

    /// F = phi (1 - phi)(1 + a sin(k phi + c)): the many-inflection family of the FV tests.
    fn wiggle(a: f64, k: f64, c: f64) -> impl Flux {
        FnFlux {
            f: move |p: f64| p * (1.0 - p) * (1.0 + a * (k * p + c).sin()),
            df: move |p: f64| {
                (1.0 - 2.0 * p) * (1.0 + a * (k * p + c).sin())
                    + p * (1.0 - p) * a * k * (k * p + c).cos()
            },
            d2f: move |p: f64| {
                -2.0 * (1.0 + a * (k * p + c).sin())
                    + 2.0 * (1.0 - 2.0 * p) * a * k * (k * p + c).cos()
                    - p * (1.0 - p) * a * k * k * (k * p + c).sin()
            },
            name: format!("wiggle(a={a}, k={k}, c={c})"),
        }
    }

    #[test]
    fn many_inflections_against_the_dense_legendre_construction() {
        for (a, k, c) in [(0.9, 12.0, 0.0), (0.5, 16.0, 1.0)] {
            let f = wiggle(a, k, c);
            let n = crate::numerics::sign_changes("F''", 0.0, 1.0, &|x| f.d2f(x))
                .unwrap()
                .len();
            assert!(n >= 3, "{}: {n}", f.name());
            check_against_dense(&f, n);
        }
    }

    #[test]
    fn gauss_legendre_rule_is_exact_to_degree_15() {
        for k in 0..=15 {
            let q: f64 = GAUSS_LEGENDRE_8.iter().map(|&(u, w)| w * u.powi(k)).sum();
            let want = 1.0 / (k + 1) as f64;
            assert!(
                (q - want).abs() < 4.0 * f64::EPSILON,
                "u^{k}: {q} vs {want}"
            );
        }
        // Degree 16 is not exact: the rule has 8 points and no more.
        let q: f64 = GAUSS_LEGENDRE_8.iter().map(|&(u, w)| w * u.powi(16)).sum();
        assert!((q - 1.0 / 17.0).abs() > 1e-12);
    }

    #[test]
    fn bad_states_are_typed_errors() {
        let e = solve_riemann(&Quadratic, -0.1, 0.5, 1.0).unwrap_err();
        assert_eq!(
            e.to_string(),
            "left = -0.1 is not a concentration in [0, 1]"
        );
        let e = solve_riemann(&Quadratic, 0.1, f64::NAN, 1.0).unwrap_err();
        assert!(matches!(e, RiemannError::BadState { ref field, .. } if field == "right"));
        let e = solve_riemann(&Quadratic, 0.1, 0.5, 0.0).unwrap_err();
        assert!(matches!(e, RiemannError::BadSr { .. }));
        assert_eq!(e.to_string(), "sr = 0 must be positive and finite");
        // A front end names the fields its own way.
        let flags = |f: &str| format!("<{f}>");
        assert_eq!(
            e.message_with(&flags),
            "<sr> = 0 must be positive and finite"
        );
        let e = solve_riemann(&Quadratic, 1.5, 0.5, 1.0).unwrap_err();
        assert_eq!(
            e.message_with(&flags),
            "<left> = 1.5 is not a concentration in [0, 1]"
        );
        let s = solve_riemann(&Quadratic, 0.1, 0.5, 1.0).unwrap();
        assert!(s.phi_at(&Quadratic, -1.0, 0.0).is_err());
    }
}
