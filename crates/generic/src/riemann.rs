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
//! The envelope's structure (which pieces are chords) is found on a grid of
//! [`HULL_GRID_POINTS`] points with the inflection points of F inserted, by the monotone
//! chain. The grid only says *which* chords there are: every contact point is then solved
//! for by root finding on the smooth F itself, to the ulp-level tolerances of
//! [`crate::numerics`] (far below 1e-12), and the tangency residuals are checked against
//! [`CONTACT_RESIDUAL_TOL`]. The final envelope is checked to lie on the right side of g at
//! every grid point, so a structure the grid missed fails loudly instead of silently.

use crate::error::Error;
use crate::flux::Flux;
use crate::numerics::{brent, newton_bracketed, sign_changes};

/// Grid points (plus the inflection points) on which the envelope's structure is found. A
/// chord shorter than about two grid spacings, (B - A)/1000, may be missed (seen as part of
/// an arc); such a chord's jump and its speed differ from the arc's by O(spacing^2).
pub const HULL_GRID_POINTS: usize = 2049;

/// Largest residual accepted in the tangency conditions after root finding, relative to
/// S_r max|F'|: the solvers stop at a few ulps of phi, and the residuals are then a few
/// ulps of g' as well; 1e-12 is the contract of the solver.
pub const CONTACT_RESIDUAL_TOL: f64 = 1e-12;

/// Slack for the final "envelope on the right side of g" check, relative to the range of g
/// over the interval: the chord and g agree to rounding at the contact points, so values of
/// order 1e-15 on the wrong side are rounding, while a missed structure gives a violation of
/// order the grid spacing squared times |g''| (at least ~1e-8 here).
const ENVELOPE_SIDE_TOL: f64 = 1e-11;

/// Iterations of the two-dimensional Newton method for a chord tangent at both ends; it
/// converges quadratically from the grid's estimate, within 5-10 steps in practice.
const BITANGENT_MAX_ITER: usize = 60;

/// Widenings of the bracket of a tangency, one grid interval each side at a time (the
/// tangency lies within one interval of the grid's vertex; 8 is a safeguard).
const TANGENT_WIDENINGS: usize = 8;

/// What can go wrong in a Riemann problem.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RiemannError {
    /// A state is not a concentration in [0, 1].
    #[error("{flag} = {value} is not a concentration in [0, 1]")]
    BadState {
        /// Which state (`--left`, `--right`).
        flag: String,
        /// The value given.
        value: f64,
    },
    /// S_r is not positive and finite.
    #[error("--sr = {value} must be positive and finite")]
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
        /// The grid's estimate of the contact point.
        near: f64,
        /// What failed.
        reason: String,
    },
    /// The envelope found crosses g: a structure finer than the grid.
    #[error("the envelope on [{lo}, {hi}] crosses -S_r F at phi = {phi} by {by:e}: structure finer than the grid")]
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
    for (flag, value) in [("--left", left), ("--right", right)] {
        if !(0.0..=1.0).contains(&value) {
            return Err(RiemannError::BadState {
                flag: flag.into(),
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
        });
    }
    // h = sigma g with g = -S_r F: sigma = +1 (lower convex envelope of g) for A < B,
    // sigma = -1 (upper concave envelope of g = -(lower convex envelope of -g)) for A > B.
    let sigma = if left < right { 1.0 } else { -1.0 };
    let h = Oriented {
        flux,
        k: -sigma * sr,
    };
    let (lo, hi) = (left.min(right), left.max(right));
    let pieces = lower_envelope(&h, lo, hi)?;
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
                let s = sigma * (h.h(b) - h.h(a)) / (b - a);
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
    })
}

impl RiemannSolution {
    /// phi at (xi, psi): the self-similar solution phi(psi / xi), with the fan states the
    /// roots of -S_r F'(phi) = psi / xi, (4.7). At xi = 0 the initial jump (A for psi < 0,
    /// B for psi >= 0). On a jump either side's value may be returned.
    pub fn phi_at<F: Flux + ?Sized>(
        &self,
        flux: &F,
        xi: f64,
        psi: f64,
    ) -> Result<f64, RiemannError> {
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

/// The lower convex envelope of h on [lo, hi] as chords and arcs, ascending; contact points
/// solved for exactly.
fn lower_envelope<F: Flux + ?Sized>(
    h: &Oriented<'_, F>,
    lo: f64,
    hi: f64,
) -> Result<Vec<Piece>, RiemannError> {
    // The grid, with the inflection points of F inside (lo, hi) inserted: every convex or
    // concave stretch of h then has grid points at both of its ends.
    let n = HULL_GRID_POINTS;
    let mut xs: Vec<f64> = (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect();
    xs[n - 1] = hi;
    let infl = if hi - lo > 0.0 {
        sign_changes("F''", lo, hi, &|x| h.flux.d2f(x))?
    } else {
        Vec::new()
    };
    xs.extend(infl.iter().copied().filter(|&x| x > lo && x < hi));
    xs.sort_by(f64::total_cmp);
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
    // Monotone chain, lower hull: keep i only while the turn is strictly counter-clockwise.
    let mut hull: Vec<usize> = Vec::with_capacity(64);
    for i in 0..xs.len() {
        while hull.len() >= 2 {
            let (a, b) = (hull[hull.len() - 2], hull[hull.len() - 1]);
            let cross = (xs[b] - xs[a]) * (ys[i] - ys[a]) - (ys[b] - ys[a]) * (xs[i] - xs[a]);
            if cross <= 0.0 {
                hull.pop();
            } else {
                break;
            }
        }
        hull.push(i);
    }
    // Classify hull edges: an edge over one grid interval where h is convex is part of an
    // arc; anything else is a chord. Consecutive arc edges merge into one arc.
    let mut coarse: Vec<(bool, usize, usize)> = Vec::new(); // (is_chord, i, j)
    for w in hull.windows(2) {
        let (i, j) = (w[0], w[1]);
        let mid = 0.5 * (xs[i] + xs[j]);
        let chord = j - i > 1 || h.d2h(mid) < 0.0;
        match coarse.last_mut() {
            Some((false, _, end)) if !chord => *end = j,
            _ => coarse.push((chord, i, j)),
        }
    }
    // Solve each chord's contact points on the smooth h.
    let last = xs.len() - 1;
    let mut chords: Vec<(f64, f64)> = Vec::new();
    for &(is_chord, i, j) in &coarse {
        if !is_chord {
            continue;
        }
        let ctx = Ctx { h, xs: &xs, lo, hi };
        let (a, b) = match (i == 0, j == last) {
            (true, true) => (lo, hi),
            (true, false) => (lo, ctx.tangent_from(lo, j)?),
            (false, true) => (ctx.tangent_from(hi, i)?, hi),
            (false, false) => ctx.bitangent(i, j)?,
        };
        chords.push((a, b));
    }
    // Chords that the refinement made overlap (an arc thinner than the grid) are one chord:
    // merge and solve again from the outer ends.
    let mut k = 0;
    while k + 1 < chords.len() {
        if chords[k].1 >= chords[k + 1].0 {
            let (a, _) = chords[k];
            let (_, b) = chords[k + 1];
            let ctx = Ctx { h, xs: &xs, lo, hi };
            let ia = nearest(&xs, a);
            let ib = nearest(&xs, b);
            #[allow(clippy::float_cmp)] // the interval's own ends are exact copies
            let merged = match (a == lo, b == hi) {
                (true, true) => (lo, hi),
                (true, false) => (lo, ctx.tangent_from(lo, ib)?),
                (false, true) => (ctx.tangent_from(hi, ia)?, hi),
                (false, false) => ctx.bitangent(ia, ib)?,
            };
            chords[k] = merged;
            chords.remove(k + 1);
            k = k.saturating_sub(1);
        } else {
            k += 1;
        }
    }
    // Assemble: arcs fill the gaps between chords.
    let mut pieces = Vec::with_capacity(2 * chords.len() + 1);
    let mut at = lo;
    for &(a, b) in &chords {
        if a > at {
            pieces.push(Piece::Arc(at, a));
        }
        pieces.push(Piece::Chord(a, b));
        at = b;
    }
    if at < hi {
        pieces.push(Piece::Arc(at, hi));
    }
    check_envelope(h, &pieces, &xs, lo, hi)?;
    Ok(pieces)
}

/// The grid index nearest to x.
fn nearest(xs: &[f64], x: f64) -> usize {
    let i = xs.partition_point(|&v| v < x);
    if i == 0 {
        0
    } else if i >= xs.len() {
        xs.len() - 1
    } else if (xs[i] - x).abs() < (x - xs[i - 1]).abs() {
        i
    } else {
        i - 1
    }
}

/// Shared data of the contact-point solvers.
struct Ctx<'a, 'f, F: ?Sized> {
    h: &'a Oriented<'f, F>,
    xs: &'a [f64],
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

    /// The point q near grid point `j` where the chord from the fixed end `p` is tangent to
    /// h: G(q) = h'(q)(q - p) - (h(q) - h(p)) = 0, G'(q) = h''(q)(q - p).
    fn tangent_from(&self, p: f64, j: usize) -> Result<f64, RiemannError> {
        let h = self.h;
        let hp = h.h(p);
        let g = |q: f64| h.dh(q) * (q - p) - (h.h(q) - hp);
        let n = self.xs.len();
        // Bracket around the grid vertex, widened until G changes sign (the tangency lies
        // within one grid interval of the grid's vertex; the widening is a safeguard), never
        // reaching the fixed end.
        for w in 1..=TANGENT_WIDENINGS {
            let (a, b) = if p < self.xs[j] {
                let a = self.xs[j.saturating_sub(w).max(1)].max(p + (self.xs[j] - p) * 0.5);
                (a, self.xs[(j + w).min(n - 1)])
            } else {
                let b = self.xs[(j + w).min(n - 2)].min(p - (p - self.xs[j]) * 0.5);
                (self.xs[j.saturating_sub(w)], b)
            };
            let (ga, gb) = (g(a), g(b));
            if ga == 0.0 {
                return Ok(a);
            }
            if gb == 0.0 {
                return Ok(b);
            }
            if ga.signum() != gb.signum() {
                let q = newton_bracketed("tangent point of a chord (3.6)", a, b, |q| {
                    (g(q), h.d2h(q) * (q - p))
                })
                .or_else(|_| brent("tangent point of a chord (3.6)", a, b, g))?;
                self.check_tangent(p, q)?;
                return Ok(q);
            }
        }
        Err(self.err(
            self.xs[j],
            format!(
                "no sign change of the tangency condition within {TANGENT_WIDENINGS} grid intervals of the grid's vertex"
            ),
        ))
    }

    /// |h'(q) - slope(p, q)| small relative to the scale of h'.
    fn check_tangent(&self, p: f64, q: f64) -> Result<(), RiemannError> {
        let h = self.h;
        let scale = self.slope_scale();
        let slope = (h.h(q) - h.h(p)) / (q - p);
        let r = (h.dh(q) - slope).abs();
        if r > CONTACT_RESIDUAL_TOL * scale {
            return Err(self.err(q, format!("tangency residual {r:e}")));
        }
        Ok(())
    }

    fn slope_scale(&self) -> f64 {
        let h = self.h;
        [self.lo, self.hi, 0.5 * (self.lo + self.hi)]
            .iter()
            .map(|&x| h.dh(x).abs())
            .fold(h.k.abs(), f64::max)
    }

    /// A chord tangent to h at both ends, near grid points i < j: Newton's method on
    /// E1 = h'(p) - h'(q) = 0, E2 = (h(q) - h(p))/(q - p) - h'(p) = 0.
    fn bitangent(&self, i: usize, j: usize) -> Result<(f64, f64), RiemannError> {
        let h = self.h;
        let (mut p, mut q) = (self.xs[i], self.xs[j]);
        let scale = self.slope_scale();
        for _ in 0..BITANGENT_MAX_ITER {
            let d = q - p;
            let (hp, hq) = (h.h(p), h.h(q));
            let (dp, dq) = (h.dh(p), h.dh(q));
            let (cp, cq) = (h.d2h(p), h.d2h(q));
            let m = (hq - hp) / d;
            let e1 = dp - dq;
            let e2 = m - dp;
            if e1.abs() <= 0.25 * CONTACT_RESIDUAL_TOL * scale
                && e2.abs() <= 0.25 * CONTACT_RESIDUAL_TOL * scale
            {
                break;
            }
            // dm/dp = (m - h'(p))/d, dm/dq = (h'(q) - m)/d.
            let (a11, a12) = (cp, -cq);
            let (a21, a22) = ((m - dp) / d - cp, (dq - m) / d);
            let det = a11 * a22 - a12 * a21;
            if !(det.is_finite() && det != 0.0) {
                return Err(self.err(p, "singular Jacobian of the bitangent conditions".into()));
            }
            let dpn = (e1 * a22 - e2 * a12) / det;
            let dqn = (a11 * e2 - a21 * e1) / det;
            // Damped: stay inside [lo, hi] with p < q.
            let mut t = 1.0;
            let mut halvings = 0;
            loop {
                let (pn, qn) = (p - t * dpn, q - t * dqn);
                if pn >= self.lo && qn <= self.hi && qn - pn > 0.0 {
                    p = pn;
                    q = qn;
                    break;
                }
                t *= 0.5;
                halvings += 1;
                if t < 1e-6 {
                    return Err(self.err(
                        p,
                        format!("Newton step leaves the interval after {halvings} halvings"),
                    ));
                }
            }
        }
        let m = (h.h(q) - h.h(p)) / (q - p);
        let r = (h.dh(p) - m).abs().max((h.dh(q) - m).abs());
        if r > CONTACT_RESIDUAL_TOL * scale {
            return Err(self.err(
                p,
                format!("bitangent residual {r:e} after {BITANGENT_MAX_ITER} Newton iterations"),
            ));
        }
        Ok((p, q))
    }
}

/// The envelope must lie on or below h everywhere, and on the chords' contact points meet
/// it: checked at every grid point.
fn check_envelope<F: Flux + ?Sized>(
    h: &Oriented<'_, F>,
    pieces: &[Piece],
    xs: &[f64],
    lo: f64,
    hi: f64,
) -> Result<(), RiemannError> {
    let (mut ymin, mut ymax) = (f64::INFINITY, f64::NEG_INFINITY);
    for &x in xs {
        let y = h.h(x);
        ymin = ymin.min(y);
        ymax = ymax.max(y);
    }
    let tol = ENVELOPE_SIDE_TOL * (ymax - ymin).max(h.k.abs() * (hi - lo));
    for p in pieces {
        if let Piece::Chord(a, b) = *p {
            let (ha, hb) = (h.h(a), h.h(b));
            for &x in xs.iter().filter(|&&x| x > a && x < b) {
                let line = ha + (hb - ha) * (x - a) / (b - a);
                let by = line - h.h(x);
                if by > tol {
                    return Err(RiemannError::EnvelopeCrossing { lo, hi, phi: x, by });
                }
            }
            // Convexity of the envelope: the chord must also lie below h just outside it
            // (else a longer chord was needed).
            for &x in xs.iter().filter(|&&x| x < a || x > b) {
                let line = ha + (hb - ha) * (x - a) / (b - a);
                let by = line - h.h(x);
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

    #[test]
    fn bad_states_are_typed_errors() {
        let e = solve_riemann(&Quadratic, -0.1, 0.5, 1.0).unwrap_err();
        assert_eq!(
            e.to_string(),
            "--left = -0.1 is not a concentration in [0, 1]"
        );
        let e = solve_riemann(&Quadratic, 0.1, f64::NAN, 1.0).unwrap_err();
        assert!(matches!(e, RiemannError::BadState { ref flag, .. } if flag == "--right"));
        let e = solve_riemann(&Quadratic, 0.1, 0.5, 0.0).unwrap_err();
        assert!(matches!(e, RiemannError::BadSr { .. }));
        let s = solve_riemann(&Quadratic, 0.1, 0.5, 1.0).unwrap();
        assert!(s.phi_at(&Quadratic, -1.0, 0.0).is_err());
    }
}
