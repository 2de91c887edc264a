//! The exact steady solutions as data: regimes, key points, waves, and the curves they
//! are made of. Both engines (generic here, closed forms in segflux-cubic) fill these
//! same types, so the verification compares like with like; the concentration anywhere
//! is evaluated from them by [`crate::Field`].

use serde::{Deserialize, Serialize};

/// Serde helpers for lengths that may be infinite: finite numbers as numbers, +inf as the
/// string "infinity" (the JSON contract of DESIGN.md). NaN is never produced.
pub mod maybe_infinite {
    use serde::{Deserialize, Deserializer, Serializer};

    /// Serialize.
    pub fn serialize<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
        if x.is_finite() {
            s.serialize_f64(*x)
        } else {
            s.serialize_str("infinity")
        }
    }

    /// Deserialize.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum NumOrStr {
            Num(f64),
            Str(String),
        }
        match NumOrStr::deserialize(d)? {
            NumOrStr::Num(x) => Ok(x),
            NumOrStr::Str(s) if s == "infinity" => Ok(f64::INFINITY),
            NumOrStr::Str(s) => Err(serde::de::Error::custom(format!(
                "expected a number or \"infinity\", got {s:?}"
            ))),
        }
    }
}

/// Points sampled along every curved wave, uniformly in its parameter phi from the wave's
/// start to its end (both engines use the same samples, so they compare point by point).
pub const WAVE_SAMPLES: usize = 65;
/// Degree of each Chebyshev piece of the curves DE and EF (see [`ChebCurve`]).
pub const CURVE_DEGREE: usize = 24;

/// The parameter values of [`WAVE_SAMPLES`] samples from `start` to `end`.
pub fn wave_params(start: f64, end: f64) -> Vec<f64> {
    let n = WAVE_SAMPLES - 1;
    (0..=n)
        .map(|i| start + (end - start) * i as f64 / n as f64)
        .collect()
}

/// A point in mapped coordinates (xi, psi), eq. (4.2). `xi` is +inf for a point at
/// infinity (F of the homogeneous problem when F'(1) = 0, e.g. the cubic with gamma = 1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// Downstream coordinate.
    #[serde(with = "maybe_infinite")]
    pub xi: f64,
    /// Streamfunction coordinate in [0, 1].
    pub psi: f64,
}

impl Point {
    /// A point.
    pub const fn new(xi: f64, psi: f64) -> Self {
        Point { xi, psi }
    }
}

/// The three structures of the homogeneous inflow problem, figure 8.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum HomogeneousRegime {
    /// (a) three shocks AF, BF, FG (section 5.1).
    ThreeShock,
    /// (b) semi-shock AE with an adjacent fan (section 5.2).
    SemiShock,
    /// (c) a centred rarefaction fan at A (section 5.3).
    Fan,
}

impl HomogeneousRegime {
    /// The name in the JSON contract.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::ThreeShock => "three-shock",
            Self::SemiShock => "semi-shock",
            Self::Fan => "fan",
        }
    }
}

/// The three structures of the normally graded inflow problem, figure 10.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GradedRegime {
    /// (a) convex flux: fan [0, 1] at A, shocks BF and CF (section 6.1).
    Convex,
    /// (b) non-convex, phi_F <= phi_D: semi-shock AC, shocks BF and CF (section 6.2).
    NonConvex,
    /// (c) non-convex, phi_F > phi_D: shocks BD and CE, semi-shock DE with a non-centred
    /// fan, shock EF (section 6.2).
    NonConvexSemiShock,
    /// Non-convex, psi_A below the lower limit psi_A* of (c) (not in the paper): the
    /// semi-shock DE meets the semi-shock AC at G below the surface and pinches the centred
    /// fan off; the non-centred fan (a lens of mixed material) rises through the small
    /// particles behind a shock GH, reaches the surface at H (= C) and is used up by the
    /// shock HF, with the large particles above, which meets the phi = 1 characteristic DF
    /// at F. See [`crate::graded`].
    NonConvexPinched,
}

impl GradedRegime {
    /// The name in the JSON contract.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Convex => "convex",
            Self::NonConvex => "non-convex",
            Self::NonConvexSemiShock => "non-convex-semi-shock",
            Self::NonConvexPinched => "non-convex-pinched",
        }
    }

    /// Whether the structure has the semi-shock DE and its non-centred fan (regime (c) and
    /// the pinched structure below it).
    pub fn has_non_centred_fan(self) -> bool {
        matches!(self, Self::NonConvexSemiShock | Self::NonConvexPinched)
    }
}

/// The name of a wave, typed: the engines and the field address waves by these instead of
/// by position or string search. [`Wave::name`] holds [`WaveName::as_str`] (the JSON name).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[allow(missing_docs)]
pub enum WaveName {
    AB,
    AC,
    AE,
    AF,
    BD,
    BE,
    BF,
    /// The shock from C to D of a mirrored graded solution (the reflection of BD).
    CD,
    CE,
    CF,
    DE,
    DF,
    EF,
    /// The final shock from F to the far field (its "G" is the point at infinity, not the
    /// key point G of the pinched structure).
    FG,
    GH,
    HF,
}

impl WaveName {
    /// The name in the JSON output and in the paper.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::AB => "AB",
            Self::AC => "AC",
            Self::AE => "AE",
            Self::AF => "AF",
            Self::BD => "BD",
            Self::BE => "BE",
            Self::BF => "BF",
            Self::CD => "CD",
            Self::CE => "CE",
            Self::CF => "CF",
            Self::DE => "DE",
            Self::DF => "DF",
            Self::EF => "EF",
            Self::FG => "FG",
            Self::GH => "GH",
            Self::HF => "HF",
        }
    }

    /// Whether the wave's samples are parametrised by the DE parameter (the point lies on
    /// the non-centred-fan characteristic leaving DE there) rather than by the centred-fan
    /// characteristic that meets it: EF, GH and HF.
    pub fn on_non_centred_fan(self) -> bool {
        matches!(self, Self::EF | Self::GH | Self::HF)
    }
}

/// How a wave is drawn and what it is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WaveKind {
    /// A shock: characteristics meet it from both sides (4.9).
    Shock,
    /// A semi-shock: characteristics meet it from one side only (section 4).
    SemiShock,
    /// The edge characteristic of a rarefaction fan.
    FanEdge,
}

/// A wave of the solution, with its geometry sampled for output and plotting.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Wave {
    /// Its name in the paper, e.g. "AF", "BF", "FG", "AE", "EF", "DE".
    pub name: String,
    /// Shock, semi-shock or fan edge.
    pub kind: WaveKind,
    /// Points along it, from its start to its end (two points for a straight wave; the
    /// last point of FG is at xi = +inf, written "infinity").
    pub path: Vec<Point>,
    /// For curved waves, the parameter phi of each point of `path` (the concentration of
    /// the fan characteristic that meets the wave there).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub phi: Option<Vec<f64>>,
}

impl Wave {
    /// Whether this is the wave `name`.
    pub fn is(&self, name: WaveName) -> bool {
        self.name == name.as_str()
    }
}

/// A smooth function of phi on [lo, hi], stored piecewise by its values at Chebyshev points
/// of the second kind and evaluated by barycentric interpolation. The pieces are chosen
/// adaptively: a piece is split until the interpolant matches the function at test points
/// between the nodes to [`CURVE_RTOL`], so curves with a pole just outside their range
/// (EF near D when F'(1) is small) are resolved too. Serialisable, and the same
/// representation for the generic (ODE) and closed-form engines.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChebCurve {
    /// Start of the parameter interval.
    pub lo: f64,
    /// End of the parameter interval.
    pub hi: f64,
    /// The pieces, ascending, covering [lo, hi] (or, with `sqrt_origin`, the range of t).
    pub pieces: Vec<ChebPiece>,
    /// If set, the pieces interpolate in t = sqrt(x - origin) rather than in x (see
    /// [`ChebCurve::from_fn_sqrt`]).
    /// (Boxed so that the curve, held twice by every graded solution, does not grow.)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sqrt_origin: Option<Box<f64>>,
}

/// One piece of a [`ChebCurve`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChebPiece {
    /// Start.
    pub lo: f64,
    /// End.
    pub hi: f64,
    /// Values at x_k = (lo + hi)/2 + (hi - lo)/2 cos(pi k / n), k = 0..=n (so `values[0]`
    /// is at `hi` and `values[n]` at `lo`).
    pub values: Vec<f64>,
}

/// Relative accuracy asked of a [`ChebCurve`] at its test points: 1e-13 keeps the
/// interpolation one decade below the 1e-12 wanted on key points.
pub const CURVE_RTOL: f64 = 1e-13;
/// Splitting stops at this depth (pieces 2^-12 of the range), where a function is taken
/// as resolved as well as it can be.
const CURVE_MAX_DEPTH: usize = 12;

/// cos(pi k / n) for the default degree n = [`CURVE_DEGREE`], computed once (interpolation
/// is on hot paths: field evaluation in the non-centred fan, curve fitting).
fn curve_nodes() -> &'static [f64; CURVE_DEGREE + 1] {
    static NODES: std::sync::OnceLock<[f64; CURVE_DEGREE + 1]> = std::sync::OnceLock::new();
    NODES.get_or_init(|| {
        let mut t = [0.0; CURVE_DEGREE + 1];
        for (k, v) in t.iter_mut().enumerate() {
            *v = (std::f64::consts::PI * k as f64 / CURVE_DEGREE as f64).cos();
        }
        t
    })
}

impl ChebPiece {
    fn eval(&self, x: f64) -> f64 {
        let n = self.values.len() - 1;
        if n == 0 || self.hi - self.lo == 0.0 {
            return self.values[0];
        }
        let t = (2.0 * x - (self.lo + self.hi)) / (self.hi - self.lo);
        let cached = (n == CURVE_DEGREE).then(curve_nodes);
        let mut num = 0.0;
        let mut den = 0.0;
        // An index loop: every field value of a curved wave comes through here, and in the
        // opt-level-1 test builds an iterator adapter is an out-of-line call per node.
        let mut k = 0;
        while k <= n {
            let v = &self.values[k];
            let tk = match cached {
                Some(nodes) => nodes[k],
                None => (std::f64::consts::PI * k as f64 / n as f64).cos(),
            };
            let d = t - tk;
            if d == 0.0 {
                return *v;
            }
            let mut w = if k % 2 == 0 { 1.0 } else { -1.0 };
            if k == 0 || k == n {
                w *= 0.5;
            }
            let q = w / d;
            num += q * v;
            den += q;
            k += 1;
        }
        num / den
    }
}

impl ChebCurve {
    /// The Chebyshev points of degree `n` on [lo, hi], in storage order.
    pub fn nodes(lo: f64, hi: f64, n: usize) -> Vec<f64> {
        let cached = (n == CURVE_DEGREE).then(curve_nodes);
        (0..=n)
            .map(|k| {
                let t = match cached {
                    Some(nodes) => nodes[k],
                    None => (std::f64::consts::PI * k as f64 / n as f64).cos(),
                };
                0.5 * (lo + hi) + 0.5 * (hi - lo) * t
            })
            .collect()
    }

    /// Build from a function, with pieces of degree `n` split adaptively.
    pub fn from_fn<E, G: FnMut(f64) -> Result<f64, E>>(
        lo: f64,
        hi: f64,
        n: usize,
        mut g: G,
    ) -> Result<Self, E> {
        let (a, b) = (lo.min(hi), lo.max(hi));
        let mut pieces = Vec::new();
        let mut stack = vec![(a, b, 0usize)];
        while let Some((p, q, depth)) = stack.pop() {
            let values = Self::nodes(p, q, n)
                .into_iter()
                .map(&mut g)
                .collect::<Result<Vec<_>, E>>()?;
            let piece = ChebPiece {
                lo: p,
                hi: q,
                values,
            };
            let mut ok = true;
            if depth < CURVE_MAX_DEPTH {
                // Test points between the nodes, away from any symmetry of the node set.
                for t in [0.137, 0.419, 0.731, 0.977] {
                    let x = p + (q - p) * t;
                    let exact = g(x)?;
                    let approx = piece.eval(x);
                    if (exact - approx).abs() > CURVE_RTOL * exact.abs().max(1e-300) {
                        ok = false;
                        break;
                    }
                }
            }
            if ok {
                pieces.push(piece);
            } else {
                let m = 0.5 * (p + q);
                // Push the upper half first so pieces come out ascending.
                stack.push((m, q, depth + 1));
                stack.push((p, m, depth + 1));
            }
        }
        Ok(ChebCurve {
            lo: a,
            hi: b,
            pieces,
            sqrt_origin: None,
        })
    }

    /// Build from a function on [lo, hi] (lo >= origin) that is smooth in
    /// t = sqrt(x - origin) but not in x, as the curves of the graded structure are next to
    /// phi_D for a triple zero of F at 1 (the image point leaves 1 like sqrt(phi - phi_D)):
    /// the pieces interpolate g(origin + t^2) in t.
    pub fn from_fn_sqrt<E, G: FnMut(f64) -> Result<f64, E>>(
        origin: f64,
        lo: f64,
        hi: f64,
        n: usize,
        mut g: G,
    ) -> Result<Self, E> {
        let (a, b) = (lo.min(hi), lo.max(hi));
        let t = |x: f64| (x - origin).max(0.0).sqrt();
        let mut c = Self::from_fn(t(a), t(b), n, |t| g(origin + t * t))?;
        c.lo = a;
        c.hi = b;
        c.sqrt_origin = Some(Box::new(origin));
        Ok(c)
    }

    /// Evaluate at `x` (clamped to [lo, hi]).
    pub fn eval(&self, x: f64) -> f64 {
        let x = x.clamp(self.lo, self.hi);
        let x = match self.sqrt_origin.as_deref() {
            Some(&o) => (x - o).max(0.0).sqrt(),
            None => x,
        };
        let i = self
            .pieces
            .partition_point(|p| p.hi < x)
            .min(self.pieces.len() - 1);
        self.pieces[i].eval(x)
    }
}

/// The exact solution of the homogeneous inflow problem, section 5: phi(0, psi) = phi0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HomogeneousSolution {
    /// Inflow concentration phi0 in (0, 1).
    pub phi0: f64,
    /// Segregation number S_r > 0.
    pub sr: f64,
    /// Which structure, figure 8.
    pub regime: HomogeneousRegime,
    /// phi0°, the image point of phi0 (3.6), where it exists in [0, 1].
    pub phi0_image: Option<f64>,
    /// The smallest concentration of the centred fan at A: phi0° in the semi-shock regime,
    /// phi0 in the fan regime; `None` for three shocks. The fan spans [phi_fan, 1], (5.7).
    pub phi_fan: Option<f64>,
    /// A = (0, 0).
    pub a: Point,
    /// B = (0, 1).
    pub b: Point,
    /// E, where AE meets BE, (5.8); semi-shock and fan regimes only.
    pub e: Option<Point>,
    /// F, where the flow is fully segregated, (5.4) or (5.13).
    pub f: Point,
    /// The segregation distance xi_F, (5.14); +inf if F'(1) = 0.
    #[serde(with = "maybe_infinite")]
    pub xi_f: f64,
    /// The waves, for output and plots.
    pub waves: Vec<Wave>,
    /// For a flux of the mirrored class (one inflection in (0, phi_max)): the solution of
    /// F~(phi) = F(1 - phi) with inflow 1 - phi0 that this one is the reflection of
    /// (phi = 1 - phi~(xi, 1 - psi)), which evaluates the field. See [`crate::mirror`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mirrored: Option<Box<HomogeneousSolution>>,
    /// The fingerprint of the flux the solution was computed for, checked by the
    /// [`crate::Field`] methods against the flux they are given. Not serialised: a
    /// solution read back from JSON (or built by hand with `None`) is not checked.
    #[serde(skip)]
    pub fingerprint: Option<crate::fingerprint::FluxFingerprint>,
}

/// The exact solution of the normally graded inflow problem, section 6: phi = 1 above
/// psi_A and 0 below at xi = 0, (6.1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GradedSolution {
    /// Height psi_A of the initial discontinuity, in (0, 1).
    pub psi_a: f64,
    /// Segregation number S_r > 0.
    pub sr: f64,
    /// Which structure, figure 10.
    pub regime: GradedRegime,
    /// The top of the centred fan at A: 1 for a convex flux, phi_C = 1° otherwise.
    pub phi_top: f64,
    /// phi_D (3.9), for non-convex fluxes.
    pub phi_d: Option<f64>,
    /// phi_F of (6.9): the fan characteristic through F (regimes a and b).
    pub phi_f: Option<f64>,
    /// phi_E: the fan characteristic through E (regime c).
    pub phi_e: Option<f64>,
    /// The single inflection point phi_inf, for non-convex fluxes.
    pub phi_inf: Option<f64>,
    /// The inflection points of the flux (to evaluate image points in the non-centred fan).
    pub inflections: Vec<f64>,
    /// A = (0, psi_A).
    pub a: Point,
    /// B = (xi_B, 0), (6.3).
    pub b: Point,
    /// C = (xi_C, 1), where the first large particle reaches the surface: (6.4) or (6.13);
    /// H in the pinched structure. (For the mirrored class B and C are the reflections of
    /// C~ and B~ of the reflected problem, with the same meanings; see [`crate::mirror`].)
    pub c: Point,
    /// D, the end of shock BD, (6.14) (regime c).
    pub d: Option<Point>,
    /// E, where DE meets CE (regime c).
    pub e: Option<Point>,
    /// F = (xi_F, 1 - psi_A), (6.10) or the end of EF (or HF).
    pub f: Point,
    /// The parts only the pinched structure has (G, H, phi_H, GH), boxed so the solution
    /// stays small for the other structures.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pinched: Option<Box<PinchedParts>>,
    /// xi_DE(phi) for phi in [phi_D, phi_E], the semi-shock DE, (6.15) or (6.18) (regime c).
    pub de: Option<ChebCurve>,
    /// 1/xi_EF as a function of the DE parameter phi in [phi_D, phi_E], (6.22) or (6.24)
    /// (regime c): the EF point lies on the non-centred-fan characteristic that leaves
    /// DE(phi). The reciprocal is smooth where xi_EF is not: it is 0 at phi_D when F is at
    /// infinity (F'(1) = 0, the cubic with gamma = 1). In the pinched structure the same
    /// curve for the shock HF, on [phi_D, phi_H].
    pub ef: Option<ChebCurve>,
    /// The waves, for output and plots.
    pub waves: Vec<Wave>,
    /// For a flux of the mirrored class (one inflection in (0, phi_max)): the solution of
    /// F~(phi) = F(1 - phi) with the discontinuity at 1 - psi_A that this one is the
    /// reflection of (phi = 1 - phi~(xi, 1 - psi)), which evaluates the field; the curves
    /// `de`, `ef` and the pinched GH are then its curves, in its parameters. See
    /// [`crate::mirror`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mirrored: Option<Box<GradedSolution>>,
    /// The fingerprint of the flux the solution was computed for, checked by the
    /// [`crate::Field`] methods against the flux they are given. Not serialised: a
    /// solution read back from JSON (or built by hand with `None`) is not checked.
    #[serde(skip)]
    pub fingerprint: Option<crate::fingerprint::FluxFingerprint>,
}

impl GradedSolution {
    /// The shared assembly of every graded structure: the parts all of them have, with the
    /// optional points and curves empty (each engine then sets those its structure has).
    #[allow(clippy::too_many_arguments)]
    pub fn assemble(
        psi_a: f64,
        sr: f64,
        regime: GradedRegime,
        phi_top: f64,
        phi_d: Option<f64>,
        phi_inf: Option<f64>,
        inflections: Vec<f64>,
        [a, b, c, f]: [Point; 4],
    ) -> Self {
        GradedSolution {
            psi_a,
            sr,
            regime,
            phi_top,
            phi_d,
            phi_f: None,
            phi_e: None,
            phi_inf,
            inflections,
            a,
            b,
            c,
            d: None,
            e: None,
            f,
            pinched: None,
            de: None,
            ef: None,
            waves: Vec::new(),
            mirrored: None,
            fingerprint: None,
        }
    }

    /// The wave `name`, if the structure has it.
    pub fn wave(&self, name: WaveName) -> Option<&Wave> {
        self.waves.iter().find(|w| w.is(name))
    }

    /// G (pinched structure only).
    pub fn g(&self) -> Option<Point> {
        self.pinched.as_ref().map(|p| p.g)
    }
    /// H (pinched structure only).
    pub fn h(&self) -> Option<Point> {
        self.pinched.as_ref().map(|p| p.h)
    }
    /// phi_H (pinched structure only).
    pub fn phi_h(&self) -> Option<f64> {
        self.pinched.as_ref().map(|p| p.phi_h)
    }
    /// The curve 1/xi_GH (pinched structure only).
    pub fn gh(&self) -> Option<&ChebCurve> {
        self.pinched.as_ref().map(|p| &p.gh)
    }
}

/// The parts of the pinched graded structure ([`GradedRegime::NonConvexPinched`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PinchedParts {
    /// G, where DE meets the semi-shock AC and pinches the centred fan off: DE at
    /// phi = phi_C.
    pub g: Point,
    /// H, where the shock GH reaches the surface; C = H.
    pub h: Point,
    /// The DE parameter of the non-centred-fan characteristic through H.
    pub phi_h: f64,
    /// 1/xi_GH as a function of the DE parameter phi in [phi_H, phi_C]: the shock GH between
    /// the non-centred fan below and phi = 1 above.
    pub gh: ChebCurve,
}

impl HomogeneousSolution {
    /// The wave `name`, if the structure has it.
    pub fn wave(&self, name: WaveName) -> Option<&Wave> {
        self.waves.iter().find(|w| w.is(name))
    }
}
