//! Downslope velocity profiles u(z) and the map (4.2) between physical (x, z) and mapped
//! (xi, psi) coordinates: psi(z) = integral of u from 0 to z, scaled so that psi(1) = 1
//! (section 6.4), and its inverse z(psi).

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::expr::{self, Tape};
use crate::numerics::newton_bracketed;
use crate::solution::{Point, Wave};

/// A velocity profile through the depth z in [0, 1].
#[derive(Debug, Clone)]
#[non_exhaustive]
pub enum VelocityProfile {
    /// Bagnold, (6.34): u = 5/3 (1 - (1 - z)^(3/2)); psi = 5/3 z - 2/3 (1 - (1 - z)^(5/2)), (6.35).
    Bagnold,
    /// Exponential, (6.30): u = beta e^(beta z) / (e^beta - 1); psi = (e^(beta z) - 1)/(e^beta - 1).
    Exponential {
        /// Growth rate beta != 0 (3.3 fits run 22 of Wiederseiner et al. 2011, section 6.3).
        beta: f64,
    },
    /// Linear shear with basal slip: u = s + 2 (1 - s) z, s in [0, 1] (s = 1 is a plug).
    LinearShear {
        /// Basal velocity u(0) = s, as a fraction of the depth-averaged velocity.
        slip: f64,
    },
    /// Plug flow: u = 1, psi = z.
    Plug,
    /// A formula u(z) given by the user (RON, same expression engine as the fluxes), scaled
    /// so that psi(1) = 1.
    User(UserProfile),
}

/// A user-given profile: u(z) compiled, with its normalising integral.
#[derive(Debug, Clone)]
pub struct UserProfile {
    name: String,
    formula: String,
    tape: Tape,
    /// The integral of the raw u over [0, 1].
    norm: f64,
}

/// A user profile as written in RON: `(name: "power", formula: "z^0.25")`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProfileSpec {
    /// Name for messages.
    pub name: String,
    /// u(z), a formula in `z`.
    pub formula: String,
}

/// Panels of the composite 20-point Gauss-Legendre rule for user profiles, applied after
/// the substitution z = Z (3t^2 - 2t^3) that clusters points at both ends: it turns
/// endpoint behaviours such as Bagnold's (1 - z)^(3/2) or sqrt(z) into smooth integrands,
/// and 64 panels then integrate them to ~1e-15.
const USER_PANELS: usize = 64;
/// Above this growth rate the exponential profile is evaluated in the shifted forms
/// (factors e^(beta (z - 1)) and 1 - e^-beta), which cannot overflow; below it e^beta < 1e13
/// and the direct forms are as accurate.
const EXP_SHIFT_BETA: f64 = 30.0;
/// Points at which a user profile is checked for u >= 0 and finiteness.
const USER_CHECK_POINTS: usize = 256;

impl UserProfile {
    /// Parse and check a profile formula in `z`.
    pub fn new(name: &str, formula: &str) -> Result<Self> {
        let e = expr::parse(formula, &["z"]).map_err(|e| Error::formula(name, formula, &e))?;
        let tape = Tape::compile(&[e.clone().simplify()], "z").map_err(|e| Error::BadFamily {
            family: name.to_string(),
            message: format!("cannot compile: {e}"),
        })?;
        let mut p = UserProfile {
            name: name.into(),
            formula: formula.into(),
            tape,
            norm: 1.0,
        };
        for i in 0..=USER_CHECK_POINTS {
            let z = i as f64 / USER_CHECK_POINTS as f64;
            let u = p.raw(z);
            if !u.is_finite() || u < 0.0 {
                return Err(Error::BadFamily {
                    family: name.into(),
                    message: format!(
                        "u({z}) = {u}: a velocity profile must be finite and >= 0 on [0, 1]"
                    ),
                });
            }
        }
        // The samples above catch most bad profiles at once; the interval proof catches a
        // pole or a negative dip between them.
        let e = e.simplify();
        let taylor = crate::expr::TaylorTape::compile(&e, "z").map_err(|e| Error::BadFamily {
            family: name.to_string(),
            message: format!("cannot compile: {e}"),
        })?;
        let u_size = (0..=USER_CHECK_POINTS)
            .map(|i| p.raw(i as f64 / USER_CHECK_POINTS as f64))
            .fold(0.0, f64::max);
        crate::rigorous::prove_profile(name, &taylor, u_size)?;
        let norm = p.raw_integral(1.0);
        if !(norm > 0.0 && norm.is_finite()) {
            return Err(Error::BadFamily {
                family: name.into(),
                message: format!("the integral of u over [0, 1] is {norm}; it must be positive"),
            });
        }
        p.norm = norm;
        Ok(p)
    }

    /// Load from RON text.
    pub fn from_ron(text: &str, source_name: &str) -> Result<Self> {
        let spec: ProfileSpec =
            ron::from_str(crate::input::strip_bom(text)).map_err(|e| Error::Ron {
                source_name: source_name.to_string(),
                line: e.span.start.line,
                column: e.span.start.col,
                message: e.code.to_string(),
            })?;
        Self::new(&spec.name, &spec.formula)
    }

    fn raw(&self, z: f64) -> f64 {
        let mut o = [0.0];
        self.tape.eval(z, &mut o);
        o[0]
    }

    fn raw_integral(&self, z: f64) -> f64 {
        let h = 1.0 / USER_PANELS as f64;
        let mut s = 0.0;
        for k in 0..USER_PANELS {
            let lo = h * k as f64;
            for (x, w) in crate::field::GAUSS_20 {
                let t = lo + 0.5 * h * (1.0 + x);
                let zz = z * t * t * (3.0 - 2.0 * t);
                let jac = z * 6.0 * t * (1.0 - t);
                s += 0.5 * h * w * jac * self.raw(zz);
            }
        }
        s
    }

    /// The formula as given.
    pub fn formula(&self) -> &str {
        &self.formula
    }
}

impl VelocityProfile {
    /// Parse a profile name: `bagnold`, `plug`, `exponential:BETA`, `linear:SLIP`, or a RON file
    /// with a user profile.
    pub fn parse(text: &str) -> Result<Self> {
        let bad = |m: String| Error::BadArgument {
            field: "velocity".to_string(),
            text: text.to_string(),
            reason: m,
        };
        let (name, arg) = match text.split_once(':') {
            Some((n, a)) => (n, Some(a)),
            None => (text, None),
        };
        let num = |a: Option<&str>| -> Result<f64> {
            let a = a.ok_or_else(|| bad(format!("`{name}` needs a value: `{name}:VALUE`")))?;
            a.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| bad(format!("`{a}` is not a finite number")))
        };
        let none = |a: Option<&str>, p: VelocityProfile| match a {
            Some(a) => Err(bad(format!("`{name}` takes no value (got `:{a}`)"))),
            None => Ok(p),
        };
        let p = match name {
            "bagnold" => none(arg, VelocityProfile::Bagnold)?,
            "plug" => none(arg, VelocityProfile::Plug)?,
            "exponential" => VelocityProfile::Exponential { beta: num(arg)? },
            "linear" => VelocityProfile::LinearShear { slip: num(arg)? },
            _ if std::path::Path::new(text).exists() => {
                let t = crate::input::read_text_file(text)?;
                VelocityProfile::User(UserProfile::from_ron(&t, text)?)
            }
            _ => {
                return Err(bad(
                    "expected bagnold, plug, exponential:BETA, linear:SLIP or a RON file".into(),
                ))
            }
        };
        p.validate()?;
        Ok(p)
    }

    /// A user profile from a formula in `z`.
    pub fn parse_user(name: &str, formula: &str) -> Result<Self> {
        Ok(VelocityProfile::User(UserProfile::new(name, formula)?))
    }

    /// Check the parameters.
    pub fn validate(&self) -> Result<()> {
        match *self {
            VelocityProfile::Exponential { beta } if beta == 0.0 || !beta.is_finite() => {
                Err(Error::BadArgument {
                    field: "velocity".to_string(),
                    text: format!("exponential:{beta}"),
                    reason: "beta must be finite and non-zero (beta -> 0 is the plug profile)"
                        .into(),
                })
            }
            VelocityProfile::LinearShear { slip } if !(0.0..=1.0).contains(&slip) => {
                Err(Error::BadArgument {
                    field: "velocity".to_string(),
                    text: format!("linear:{slip}"),
                    reason: "the basal slip s must lie in [0, 1] so that u >= 0".into(),
                })
            }
            _ => Ok(()),
        }
    }

    /// A short name.
    pub fn name(&self) -> String {
        match self {
            VelocityProfile::Bagnold => "bagnold".into(),
            VelocityProfile::Exponential { beta } => format!("exponential(beta={beta})"),
            VelocityProfile::LinearShear { slip } => format!("linear(slip={slip})"),
            VelocityProfile::Plug => "plug".into(),
            VelocityProfile::User(u) => u.name.clone(),
        }
    }

    /// u(z), normalised so that its integral over [0, 1] is 1.
    pub fn u(&self, z: f64) -> f64 {
        match self {
            VelocityProfile::Bagnold => 5.0 / 3.0 * (1.0 - (1.0 - z).powf(1.5)),
            &VelocityProfile::Exponential { beta } if beta > EXP_SHIFT_BETA => {
                // e^(beta z) / (e^beta - 1) = e^(beta (z - 1)) / (1 - e^-beta): no overflow.
                beta * (beta * (z - 1.0)).exp() / -(-beta).exp_m1()
            }
            VelocityProfile::Exponential { beta } => beta * (beta * z).exp() / beta.exp_m1(),
            VelocityProfile::LinearShear { slip } => slip + 2.0 * (1.0 - slip) * z,
            VelocityProfile::Plug => 1.0,
            VelocityProfile::User(p) => p.raw(z) / p.norm,
        }
    }

    /// psi(z), (4.2), with psi(1) = 1.
    pub fn psi(&self, z: f64) -> f64 {
        match self {
            VelocityProfile::Bagnold => 5.0 / 3.0 * z - 2.0 / 3.0 * (1.0 - (1.0 - z).powf(2.5)),
            &VelocityProfile::Exponential { beta } if beta > EXP_SHIFT_BETA => {
                (beta * (z - 1.0)).exp() * -(-beta * z).exp_m1() / -(-beta).exp_m1()
            }
            VelocityProfile::Exponential { beta } => (beta * z).exp_m1() / beta.exp_m1(),
            VelocityProfile::LinearShear { slip } => slip * z + (1.0 - slip) * z * z,
            VelocityProfile::Plug => z,
            VelocityProfile::User(p) => p.raw_integral(z) / p.norm,
        }
    }

    /// z(psi), the inverse of (4.2), by safeguarded Newton on [0, 1] (exactly for the
    /// exponential and plug profiles).
    pub fn z(&self, psi: f64) -> Result<f64> {
        crate::error::check_unit("psi", psi)?;
        match self {
            VelocityProfile::Plug => Ok(psi),
            &VelocityProfile::Exponential { beta } if beta > EXP_SHIFT_BETA => {
                // ln(1 + psi (e^beta - 1)) = beta + ln(psi (1 - e^-beta) + e^-beta).
                let z = 1.0 + (psi * -(-beta).exp_m1() + (-beta).exp()).ln() / beta;
                Ok(z.clamp(0.0, 1.0))
            }
            // Clamped: for beta << 0, psi = 1 gives ln(0) / beta = +inf, i.e. z = 1.
            VelocityProfile::Exponential { beta } => {
                Ok(((psi * beta.exp_m1()).ln_1p() / beta).clamp(0.0, 1.0))
            }
            _ if psi <= 0.0 => Ok(0.0),
            _ if psi >= 1.0 => Ok(1.0),
            _ => newton_bracketed("z(psi), inverse of (4.2)", 0.0, 1.0, |z| {
                (self.psi(z) - psi, self.u(z))
            }),
        }
    }

    /// A point of mapped coordinates in physical ones: (x, z) = (xi, z(psi)).
    pub fn to_physical(&self, p: Point) -> Result<Point> {
        Ok(Point::new(p.xi, self.z(p.psi.clamp(0.0, 1.0))?))
    }

    /// The straight segment from `p` to `q` of mapped coordinates in physical ones:
    /// `samples` points (at least 2) uniform along it in (xi, psi), each mapped, so that
    /// the segment becomes the curve it is in (x, z). A segment with an end at infinity
    /// (xi = +inf) is its two ends.
    ///
    /// # Errors
    /// [`Error::OutOfUnitInterval`] for a NaN psi ([`VelocityProfile::to_physical`] clamps
    /// psi to [0, 1] first).
    pub fn segment_to_physical(&self, p: Point, q: Point, samples: usize) -> Result<Vec<Point>> {
        if !(p.xi.is_finite() && q.xi.is_finite()) {
            return Ok(vec![self.to_physical(p)?, self.to_physical(q)?]);
        }
        let n = samples.max(2);
        (0..n)
            .map(|i| {
                // The ends exactly; the points between on the line.
                let m = match i {
                    0 => p,
                    _ if i == n - 1 => q,
                    _ => {
                        let t = i as f64 / (n - 1) as f64;
                        Point::new(p.xi + t * (q.xi - p.xi), p.psi + t * (q.psi - p.psi))
                    }
                };
                self.to_physical(m)
            })
            .collect()
    }

    /// A wave in physical coordinates. A straight wave (a shock or fan edge given by its
    /// corners, `phi` absent) is refined first: each segment into `samples` points
    /// ([`VelocityProfile::segment_to_physical`]; two end points mapped alone would draw
    /// the chord, not the curve); a curved wave, sampled already, is mapped point by point.
    ///
    /// # Errors
    /// As [`VelocityProfile::segment_to_physical`].
    pub fn wave_to_physical(&self, w: &Wave, samples: usize) -> Result<Wave> {
        let mut path: Vec<Point> = Vec::new();
        if w.phi.is_none() {
            for seg in w.path.windows(2) {
                let pts = self.segment_to_physical(seg[0], seg[1], samples)?;
                // Each corner once: a segment starts where the one before ended.
                let skip = usize::from(!path.is_empty());
                path.extend(pts.into_iter().skip(skip));
            }
            if w.path.len() == 1 {
                path.push(self.to_physical(w.path[0])?);
            }
        } else {
            for p in &w.path {
                path.push(self.to_physical(*p)?);
            }
        }
        Ok(Wave {
            name: w.name.clone(),
            kind: w.kind,
            path,
            phi: w.phi.clone(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn a_straight_segment_maps_to_points_on_it() {
        let v = VelocityProfile::Exponential { beta: 3.3 };
        let (p, q) = (Point::new(0.5, 0.1), Point::new(2.5, 0.9));
        let pts = v.segment_to_physical(p, q, 9).unwrap();
        assert_eq!(pts.len(), 9);
        assert_eq!(pts[0], v.to_physical(p).unwrap());
        assert_eq!(pts[8], v.to_physical(q).unwrap());
        for m in &pts {
            // Back in mapped coordinates, each point lies on the line from p to q.
            let t = (m.xi - p.xi) / (q.xi - p.xi);
            assert!((v.psi(m.psi) - (p.psi + t * (q.psi - p.psi))).abs() < 1e-13);
        }
        // The curve is not the chord of its mapped ends.
        assert!((pts[4].psi - 0.5 * (pts[0].psi + pts[8].psi)).abs() > 1e-2);
        let far = v
            .segment_to_physical(p, Point::new(f64::INFINITY, 0.5), 9)
            .unwrap();
        assert_eq!(far.len(), 2);
        // A wave of two segments: the shared corner once.
        let w = Wave {
            name: "XY".into(),
            kind: crate::solution::WaveKind::Shock,
            path: vec![p, q, Point::new(3.0, 0.95)],
            phi: None,
        };
        assert_eq!(v.wave_to_physical(&w, 5).unwrap().path.len(), 9);
    }

    #[test]
    fn bagnold_maps_psi_half_to_the_papers_z_a() {
        // Figure 13: psi_A = 0.5 maps to z_A = 0.676.
        let z = VelocityProfile::Bagnold.z(0.5).unwrap();
        assert!((z - 0.676).abs() < 5e-4, "{z}");
        assert_relative_eq!(VelocityProfile::Bagnold.psi(z), 0.5, max_relative = 1e-14);
    }

    #[test]
    fn exponential_profile_of_section_6_3() {
        // Section 6.3 quotes psi_A = 0.374 for z_A = 0.7 and beta = 3.3, but (4.2) with (6.30)
        // gives (e^(2.31) - 1)/(e^(3.3) - 1) = 0.3475; 0.374 needs beta ~ 3.02 or z_A ~ 0.720
        // (README, "Notes on the paper").
        let p = VelocityProfile::Exponential { beta: 3.3 };
        let exact = ((3.3f64 * 0.7).exp() - 1.0) / (3.3f64.exp() - 1.0);
        assert_relative_eq!(p.psi(0.7), exact, max_relative = 1e-14);
        assert!((p.psi(0.7) - 0.3475).abs() < 1e-4);
        assert!((p.z(0.374).unwrap() - 0.720).abs() < 1e-3);
        assert_relative_eq!(p.z(p.psi(0.7)).unwrap(), 0.7, max_relative = 1e-14);
    }

    #[test]
    fn every_profile_is_normalised_and_inverts() {
        let user = VelocityProfile::User(UserProfile::new("sqrt", "sqrt(z) + 0.1").unwrap());
        for p in [
            VelocityProfile::Bagnold,
            VelocityProfile::Plug,
            VelocityProfile::LinearShear { slip: 0.3 },
            VelocityProfile::Exponential { beta: -1.5 },
            user,
        ] {
            assert_relative_eq!(p.psi(1.0), 1.0, max_relative = 1e-13);
            for i in 0..=20 {
                let z = i as f64 / 20.0;
                let back = p.z(p.psi(z)).unwrap();
                assert!((back - z).abs() < 1e-12, "{}: z {z} back {back}", p.name());
            }
        }
    }

    #[test]
    fn user_profile_matches_closed_form_bagnold() {
        let u = VelocityProfile::User(UserProfile::new("b", "1 - (1 - z)^1.5").unwrap());
        for i in 0..=10 {
            let z = i as f64 / 10.0;
            assert!((u.psi(z) - VelocityProfile::Bagnold.psi(z)).abs() < 1e-12);
        }
    }

    #[test]
    fn bad_profiles_are_rejected() {
        assert!(UserProfile::new("neg", "z - 0.5").is_err());
        assert!(VelocityProfile::parse("linear:2").is_err());
        assert!(VelocityProfile::parse("exponential").is_err());
        assert!(VelocityProfile::parse("warp").is_err());
    }
}
