//! The concentration field of an exact solution: the piecewise profile across the depth at
//! one downstream station, and phi(xi, psi) anywhere in [0, inf) x [0, 1].

use serde::{Deserialize, Serialize};

use crate::analysis::image_point_with;
use crate::error::{Defect, Error, Result};
use crate::fingerprint::{check_flux, Recorded};
use crate::flux::Flux;
use crate::graded::{xi_bf, xi_cf};
use crate::homogeneous::slope_at_one;
use crate::numerics::{brent, newton_bracketed};

use crate::solution::{GradedSolution, HomogeneousRegime, HomogeneousSolution, Point};

/// How phi varies within one piece of a profile.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Law {
    /// A constant concentration.
    Constant {
        /// The value.
        phi: f64,
    },
    /// A centred rarefaction fan: phi solves psi = psi_c - S_r F'(phi)(xi - xi_c), (5.7),
    /// (6.2), with phi in [phi_lo, phi_hi].
    CentredFan {
        /// The centre.
        centre: Point,
        /// Smallest concentration of the fan.
        phi_lo: f64,
        /// Largest concentration of the fan.
        phi_hi: f64,
    },
    /// The non-centred fan of section 6.2, (6.19): the point lies on the characteristic
    /// tangent to DE at DE(p) with p in [p_lo, p_hi], and phi = p°.
    NonCentredFan {
        /// Smallest DE parameter of the characteristics present here.
        p_lo: f64,
        /// Largest DE parameter of the characteristics present here.
        p_hi: f64,
    },
}

/// One piece [psi_lo, psi_hi] of a profile.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Piece {
    /// Lower end.
    pub psi_lo: f64,
    /// Upper end.
    pub psi_hi: f64,
    /// The concentration law on the piece.
    pub law: Law,
}

/// The exact profile phi(psi) across the depth at one station xi: breakpoints and the
/// law in each piece, from the base psi = 0 to the surface psi = 1.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Profile {
    /// The station.
    pub xi: f64,
    /// The pieces, ascending and contiguous.
    pub pieces: Vec<Piece>,
}

/// Evaluation of an exact solution anywhere.
///
/// Each method takes the flux the solution was computed for; the solutions of the solvers
/// record its fingerprint ([`crate::FluxFingerprint`]) and refuse another flux with
/// [`Error::MalformedSolution`] ([`Defect::OtherFlux`]).
pub trait Field {
    /// The segregation number S_r of the solution.
    fn sr(&self) -> f64;
    /// The profile at station `xi >= 0`.
    fn profile_at<F: Flux + ?Sized>(&self, flux: &F, xi: f64) -> Result<Profile>;
    /// The concentration at a point of a piece of a profile at `xi`.
    fn eval_law<F: Flux + ?Sized>(&self, flux: &F, law: &Law, xi: f64, psi: f64) -> Result<f64>;
    /// The concentration phi(xi, psi). On a wave either side's value may be returned.
    fn phi_at<F: Flux + ?Sized>(&self, flux: &F, xi: f64, psi: f64) -> Result<f64> {
        let p = self.profile_at(flux, xi)?;
        self.phi_in_profile(flux, &p, psi)
    }
    /// The concentration at `psi` in a profile already computed.
    fn phi_in_profile<F: Flux + ?Sized>(&self, flux: &F, p: &Profile, psi: f64) -> Result<f64> {
        crate::error::check_unit("psi", psi)?;
        let piece = p
            .pieces
            .iter()
            .find(|q| psi <= q.psi_hi)
            .or(p.pieces.last())
            .ok_or(Error::MalformedSolution {
                defect: Defect::EmptyProfile,
            })?;
        self.eval_law(flux, &piece.law, p.xi, psi)
    }
    /// The integral of phi over psi in [0, 1] at `xi` (Gauss-Legendre on each piece): the
    /// mass in mapped coordinates, equal to its inflow value at every xi.
    fn mass_at<F: Flux + ?Sized>(&self, flux: &F, xi: f64) -> Result<f64> {
        profile_mass(self, flux, xi)
    }
}

/// [`Field::mass_at`] from the profile: each piece integrated by its law.
pub(crate) fn profile_mass<S: Field + ?Sized, F: Flux + ?Sized>(
    s: &S,
    flux: &F,
    xi: f64,
) -> Result<f64> {
    let p = s.profile_at(flux, xi)?;
    let mut m = 0.0;
    for q in &p.pieces {
        let w = q.psi_hi - q.psi_lo;
        if w <= 0.0 {
            continue;
        }
        match q.law {
            Law::Constant { phi } => {
                m += phi * w;
                continue;
            }
            Law::CentredFan { centre, .. } => {
                // Exactly: psi = psi_c - S_r F'(phi)(xi - xi_c) on the fan, so
                // integral phi dpsi = -S_r (xi - xi_c) [phi F' - F] between the end values.
                let dx = p.xi - centre.xi;
                let ends = [q.psi_lo, q.psi_hi].map(|y| s.eval_law(flux, &q.law, p.xi, y));
                let [a, b] = [ends[0].clone()?, ends[1].clone()?];
                let g = |v: f64| {
                    let [f, d1] = flux.eval1(v);
                    v * d1 - f
                };
                m += -s.sr() * dx * (g(b) - g(a));
                continue;
            }
            Law::NonCentredFan { .. } => {}
        }
        // Composite rule: the fan laws are analytic on the piece but can have a branch
        // point (F'' = 0 at phi_inf) close to it, which slows a single Gauss rule.
        // The non-centred fan meets DE, the envelope of its characteristics, where
        // phi ~ sqrt(psi_DE - psi); for a triple zero of F at 1 it also meets DF like
        // 1 - phi ~ sqrt(psi - psi_DF) (c(phi°) - c(1) = O((1 - phi°)^2)). The map
        // psi = psi_lo + w t^2 (3 - 2 t), with psi - psi_lo and psi_hi - psi quadratic in t
        // at the ends, removes both square roots.
        let h = 1.0 / MASS_PANELS as f64;
        for k in 0..MASS_PANELS {
            let lo = h * k as f64;
            for (x, wt) in GAUSS_20 {
                let t = lo + 0.5 * h * (1.0 + x);
                let (psi, jac) = (
                    q.psi_lo + w * t * t * (3.0 - 2.0 * t),
                    6.0 * w * t * (1.0 - t),
                );
                m += 0.5 * h * wt * jac * s.eval_law(flux, &q.law, p.xi, psi)?;
            }
        }
    }
    Ok(m)
}

/// The constructions of sections 5-6 themselves, without the dispatch to [`crate::mirror`]
/// (which calls them with the reflected flux; a separate trait keeps that call from
/// instantiating the dispatch again for Mirror<Mirror<..>>).
pub(crate) trait Direct {
    fn sr(&self) -> f64;
    fn profile_direct<F: Flux + ?Sized>(&self, flux: &F, xi: f64) -> Result<Profile>;
    fn eval_law_direct<F: Flux + ?Sized>(
        &self,
        flux: &F,
        law: &Law,
        xi: f64,
        psi: f64,
    ) -> Result<f64>;
}

/// A solution of the standard class seen through [`Direct`] only.
pub(crate) struct Unmirrored<'a, S>(pub &'a S);

impl<S: Direct> Field for Unmirrored<'_, S> {
    fn sr(&self) -> f64 {
        self.0.sr()
    }
    fn profile_at<F: Flux + ?Sized>(&self, flux: &F, xi: f64) -> Result<Profile> {
        self.0.profile_direct(flux, xi)
    }
    fn eval_law<F: Flux + ?Sized>(&self, flux: &F, law: &Law, xi: f64, psi: f64) -> Result<f64> {
        self.0.eval_law_direct(flux, law, xi, psi)
    }
}

fn check_xi(xi: f64) -> Result<f64> {
    crate::error::check_non_negative("xi", xi)
}

fn constant(lo: f64, hi: f64, phi: f64) -> Piece {
    Piece {
        psi_lo: lo,
        psi_hi: hi,
        law: Law::Constant { phi },
    }
}

/// Append pieces bottom-up, dropping empty ones and clamping to [0, 1].
fn assemble(xi: f64, mut pieces: Vec<Piece>) -> Profile {
    for p in &mut pieces {
        p.psi_lo = p.psi_lo.clamp(0.0, 1.0);
        p.psi_hi = p.psi_hi.clamp(0.0, 1.0);
    }
    pieces.retain(|p| p.psi_hi > p.psi_lo);
    Profile { xi, pieces }
}

/// The concentration of the centred fan at (xi, psi): F'(phi) = -(psi - psi_c)/(S_r (xi - xi_c)),
/// solved on [lo, hi] where F' is monotone.
fn centred_fan<F: Flux + ?Sized>(
    flux: &F,
    sr: f64,
    c: Point,
    lo: f64,
    hi: f64,
    xi: f64,
    psi: f64,
) -> Result<f64> {
    let dx = xi - c.xi;
    if dx <= 0.0 {
        return Ok(lo);
    }
    let target = -(psi - c.psi) / (sr * dx);
    let g = |p: f64| {
        let [_, d1, d2] = flux.eval2(p);
        (d1 - target, d2)
    };
    let (glo, _) = g(lo);
    let (ghi, _) = g(hi);
    // Outside the fan's range (a point on its edge, up to rounding): the nearer edge.
    if glo.signum() == ghi.signum() {
        return Ok(if glo.abs() < ghi.abs() { lo } else { hi });
    }
    newton_bracketed("centred fan (6.2)", lo, hi, g)
}

/// The laws both problems share: constants and centred fans.
fn eval_centred<F: Flux + ?Sized>(flux: &F, sr: f64, law: &Law, xi: f64, psi: f64) -> Result<f64> {
    match *law {
        Law::Constant { phi } => Ok(phi),
        Law::CentredFan {
            centre,
            phi_lo,
            phi_hi,
        } => centred_fan(flux, sr, centre, phi_lo, phi_hi, xi, psi),
        Law::NonCentredFan { .. } => Err(Error::MalformedSolution {
            defect: Defect::UnexpectedNonCentredFan,
        }),
    }
}

/// Invert a monotone curve xi(p) on [lo, hi] at `xi`. Where the curve reaches infinity at
/// an end (F at infinity: F'(1) = 0), the finite reciprocal 1/xi(p) - 1/xi is inverted.
fn invert<G: Fn(f64) -> f64>(what: &str, lo: f64, hi: f64, xi: f64, g: G) -> Result<f64> {
    if (g(lo).is_infinite() || g(hi).is_infinite()) && xi > 0.0 {
        return invert_finite(what, lo, hi, 1.0 / xi, &|p| 1.0 / g(p));
    }
    invert_finite(what, lo, hi, xi, &g)
}

fn invert_finite(what: &str, lo: f64, hi: f64, xi: f64, g: &dyn Fn(f64) -> f64) -> Result<f64> {
    let (a, b) = (g(lo) - xi, g(hi) - xi);
    if a == 0.0 {
        return Ok(lo);
    }
    if b == 0.0 || a.signum() == b.signum() {
        return Ok(if a.abs() < b.abs() { lo } else { hi });
    }
    brent(what, lo, hi, |p| g(p) - xi)
}

impl Field for HomogeneousSolution {
    fn sr(&self) -> f64 {
        self.sr
    }
    fn mass_at<F: Flux + ?Sized>(&self, flux: &F, xi: f64) -> Result<f64> {
        check_flux(&self.fingerprint, flux, Recorded::Solution)?;
        match &self.mirrored {
            Some(m) => crate::mirror::mass_at(&Unmirrored(m.as_ref()), flux, xi),
            None => profile_mass(&Unmirrored(self), flux, xi),
        }
    }
    fn profile_at<F: Flux + ?Sized>(&self, flux: &F, xi: f64) -> Result<Profile> {
        check_flux(&self.fingerprint, flux, Recorded::Solution)?;
        match &self.mirrored {
            Some(m) => crate::mirror::profile_at(&Unmirrored(m.as_ref()), flux, xi),
            None => self.profile_direct(flux, xi),
        }
    }
    fn eval_law<F: Flux + ?Sized>(&self, flux: &F, law: &Law, xi: f64, psi: f64) -> Result<f64> {
        check_flux(&self.fingerprint, flux, Recorded::Solution)?;
        match &self.mirrored {
            Some(m) => crate::mirror::eval_law(&Unmirrored(m.as_ref()), flux, law, xi, psi),
            None => self.eval_law_direct(flux, law, xi, psi),
        }
    }
}

impl Direct for HomogeneousSolution {
    fn sr(&self) -> f64 {
        self.sr
    }
    fn profile_direct<F: Flux + ?Sized>(&self, flux: &F, xi: f64) -> Result<Profile> {
        let xi = check_xi(xi)?;
        let (phi0, sr) = (self.phi0, self.sr);
        if xi >= self.xi_f {
            return Ok(assemble(
                xi,
                vec![constant(0.0, phi0, 1.0), constant(phi0, 1.0, 0.0)],
            ));
        }
        let f0 = flux.f(phi0);
        let psi_bf = 1.0 - sr * f0 / phi0 * xi; // (5.3)
        match (self.regime, self.phi_fan, self.e) {
            (HomogeneousRegime::ThreeShock, _, _) => {
                let psi_af = sr * f0 / (1.0 - phi0) * xi; // (5.2)
                Ok(assemble(
                    xi,
                    vec![
                        constant(0.0, psi_af, 1.0),
                        constant(psi_af, psi_bf, phi0),
                        constant(psi_bf, 1.0, 0.0),
                    ],
                ))
            }
            (_, Some(phi_fan), Some(e)) => {
                let psi_one = -sr * slope_at_one(flux) * xi; // the phi = 1 characteristic
                let fan = Law::CentredFan {
                    centre: Point::new(0.0, 0.0),
                    phi_lo: phi_fan,
                    phi_hi: 1.0,
                };
                if xi < e.xi {
                    let psi_ae = -sr * flux.df(phi_fan) * xi; // (5.6)
                    Ok(assemble(
                        xi,
                        vec![
                            constant(0.0, psi_one, 1.0),
                            Piece {
                                psi_lo: psi_one,
                                psi_hi: psi_ae,
                                law: fan,
                            },
                            constant(psi_ae, psi_bf, phi0),
                            constant(psi_bf, 1.0, 0.0),
                        ],
                    ))
                } else {
                    // EF (5.12): xi_EF increases with phi above phi_inf.
                    let p = invert("shock EF (5.12)", phi_fan, 1.0, xi, |p| {
                        crate::homogeneous::ef_point(flux, phi0, sr, p).xi
                    })?;
                    let psi_ef = -sr * flux.df(p) * xi;
                    Ok(assemble(
                        xi,
                        vec![
                            constant(0.0, psi_one, 1.0),
                            Piece {
                                psi_lo: psi_one,
                                psi_hi: psi_ef,
                                law: fan,
                            },
                            constant(psi_ef, 1.0, 0.0),
                        ],
                    ))
                }
            }
            _ => Err(Error::MalformedSolution {
                defect: Defect::WavesDoNotMatchRegime,
            }),
        }
    }

    fn eval_law_direct<F: Flux + ?Sized>(
        &self,
        flux: &F,
        law: &Law,
        xi: f64,
        psi: f64,
    ) -> Result<f64> {
        match law {
            Law::NonCentredFan { .. } => Err(Error::MalformedSolution {
                defect: Defect::UnexpectedNonCentredFan,
            }),
            _ => eval_centred(flux, self.sr, law, xi, psi),
        }
    }
}

impl GradedSolution {
    /// psi on the semi-shock DE at DE parameter p (on the fan characteristic p, (6.18b)).
    pub(crate) fn psi_de<F: Flux + ?Sized>(&self, flux: &F, xi_de: f64, p: f64) -> f64 {
        self.psi_a - self.sr * flux.df(p) * xi_de
    }

    /// The image point p° of a DE parameter (3.6).
    pub(crate) fn image_of<F: Flux + ?Sized>(&self, flux: &F, p: f64) -> Result<f64> {
        image_point_with(flux, &self.inflections, p)?.ok_or_else(|| Error::NoImagePoint {
            flux: flux.name(),
            phi: p,
        })
    }

    /// psi at `xi` on the non-centred-fan characteristic leaving DE at parameter p, (6.19).
    fn psi_on_tangent<F: Flux + ?Sized>(
        &self,
        flux: &F,
        de: &crate::solution::ChebCurve,
        p: f64,
        xi: f64,
    ) -> Result<f64> {
        let x_de = de.eval(p);
        let q = self.image_of(flux, p)?;
        Ok(self.psi_de(flux, x_de, p) - self.sr * flux.df(q) * (xi - x_de))
    }
}

impl Field for GradedSolution {
    fn sr(&self) -> f64 {
        self.sr
    }
    fn mass_at<F: Flux + ?Sized>(&self, flux: &F, xi: f64) -> Result<f64> {
        check_flux(&self.fingerprint, flux, Recorded::Solution)?;
        match &self.mirrored {
            Some(m) => crate::mirror::mass_at(&Unmirrored(m.as_ref()), flux, xi),
            None => profile_mass(&Unmirrored(self), flux, xi),
        }
    }
    fn profile_at<F: Flux + ?Sized>(&self, flux: &F, xi: f64) -> Result<Profile> {
        check_flux(&self.fingerprint, flux, Recorded::Solution)?;
        match &self.mirrored {
            Some(m) => crate::mirror::profile_at(&Unmirrored(m.as_ref()), flux, xi),
            None => self.profile_direct(flux, xi),
        }
    }
    fn eval_law<F: Flux + ?Sized>(&self, flux: &F, law: &Law, xi: f64, psi: f64) -> Result<f64> {
        check_flux(&self.fingerprint, flux, Recorded::Solution)?;
        match &self.mirrored {
            Some(m) => crate::mirror::eval_law(&Unmirrored(m.as_ref()), flux, law, xi, psi),
            None => self.eval_law_direct(flux, law, xi, psi),
        }
    }
}

impl Direct for GradedSolution {
    fn sr(&self) -> f64 {
        self.sr
    }
    fn profile_direct<F: Flux + ?Sized>(&self, flux: &F, xi: f64) -> Result<Profile> {
        let xi = check_xi(xi)?;
        let (psi_a, sr) = (self.psi_a, self.sr);
        let top_final = 1.0 - psi_a;
        if xi >= self.f.xi {
            return Ok(assemble(
                xi,
                vec![constant(0.0, top_final, 1.0), constant(top_final, 1.0, 0.0)],
            ));
        }
        let fan = |lo: f64, hi: f64| Law::CentredFan {
            centre: self.a,
            phi_lo: lo,
            phi_hi: hi,
        };
        let char_psi = |phi: f64| psi_a - sr * flux.df(phi) * xi;
        let mut pieces: Vec<Piece> = Vec::new();
        // Lower part: the region of 0 below the phi = 0 characteristic, or of 1 below BF/BD
        // or below the phi = 1 characteristic DF.
        let (lower_top, fan_lo) = if xi < self.b.xi {
            let y = char_psi(0.0);
            pieces.push(constant(0.0, y, 0.0));
            (y, 0.0)
        } else {
            match self.d {
                Some(d) if self.regime.has_non_centred_fan() && xi >= d.xi => {
                    let y = d.psi - sr * slope_at_one(flux) * (xi - d.xi);
                    pieces.push(constant(0.0, y, 1.0));
                    (y, f64::NAN) // the non-centred fan follows
                }
                _ => {
                    let hi = self.phi_f.or(self.phi_d).unwrap_or(1.0);
                    let p = invert("shock BF (6.8)", 0.0, hi, xi, |p| xi_bf(flux, psi_a, sr, p))?;
                    let y = char_psi(p);
                    pieces.push(constant(0.0, y, 1.0));
                    (y, p)
                }
            }
        };
        // Upper boundary of the centred fan: the phi_top characteristic (or AC) before C,
        // CF/CE after it (only asked for where the centred fan is present).
        let phi_top = self.phi_top;
        let upper = || -> Result<(f64, Law, f64)> {
            if xi < self.c.xi || self.pinched.is_some() {
                Ok((char_psi(phi_top), Law::Constant { phi: 1.0 }, phi_top))
            } else {
                let lo_param = self.phi_f.or(self.phi_e).unwrap_or(phi_top);
                let p = invert("shock CF (6.6)", lo_param, phi_top, xi, |p| {
                    xi_cf(flux, psi_a, sr, p)
                })?;
                Ok((char_psi(p), Law::Constant { phi: 0.0 }, p))
            }
        };
        let ncf = match (&self.de, &self.ef, self.d) {
            (Some(de), Some(ef), Some(d)) if xi >= d.xi => Some((de, ef)),
            _ => None,
        };
        let Some((de, ef)) = ncf else {
            let (upper_bottom, upper_law, fan_hi) = upper()?;
            pieces.push(Piece {
                psi_lo: lower_top,
                psi_hi: upper_bottom,
                law: fan(fan_lo, fan_hi),
            });
            pieces.push(Piece {
                psi_lo: upper_bottom,
                psi_hi: 1.0,
                law: upper_law,
            });
            return Ok(assemble(xi, pieces));
        };
        let phi_d = de.lo;
        // Where DE ends: E (regime c) or G (pinched).
        let de_end = self.e.or(self.g()).ok_or(Error::MalformedSolution {
            defect: Defect::WavesDoNotMatchRegime,
        })?;
        let lens = |p_hi: f64| Law::NonCentredFan { p_lo: phi_d, p_hi };
        if xi < de_end.xi {
            // Non-centred fan up to DE, then the centred fan up to CE or AC.
            let (upper_bottom, upper_law, fan_hi) = upper()?;
            let p = invert("semi-shock DE (6.15)", phi_d, de.hi, xi, |p| de.eval(p))?;
            let y = self.psi_de(flux, de.eval(p), p);
            pieces.push(Piece {
                psi_lo: lower_top,
                psi_hi: y,
                law: lens(p),
            });
            pieces.push(Piece {
                psi_lo: y,
                psi_hi: upper_bottom,
                law: fan(p, fan_hi),
            });
            pieces.push(Piece {
                psi_lo: upper_bottom,
                psi_hi: 1.0,
                law: upper_law,
            });
            return Ok(assemble(xi, pieces));
        }
        // Past the end of DE: the non-centred fan up to the shock above it, GH (small
        // particles above, pinched structure before H) or EF/HF (large particles above).
        let (curve, above, what) = match (self.gh(), self.h()) {
            (Some(gh), Some(h)) if xi < h.xi => (gh, 1.0, "shock GH"),
            _ => (ef, 0.0, "shock EF (6.22)"),
        };
        // The curves hold 1/xi (0 where F is at infinity): invert that, which stays finite.
        let p = invert(what, curve.lo, curve.hi, 1.0 / xi, |p| curve.eval(p))?;
        let y = self.psi_on_tangent(flux, de, p, 1.0 / curve.eval(p))?;
        pieces.push(Piece {
            psi_lo: lower_top,
            psi_hi: y,
            law: lens(p),
        });
        pieces.push(constant(y, 1.0, above));
        Ok(assemble(xi, pieces))
    }

    fn eval_law_direct<F: Flux + ?Sized>(
        &self,
        flux: &F,
        law: &Law,
        xi: f64,
        psi: f64,
    ) -> Result<f64> {
        match *law {
            Law::NonCentredFan { p_lo, p_hi } => {
                let de = self.de.as_ref().ok_or(Error::MalformedSolution {
                    defect: Defect::NoDeCurve,
                })?;
                // The tangents do not cross inside the fan: psi on them is monotone in p.
                let h = |p: f64| self.psi_on_tangent(flux, de, p, xi).map(|y| y - psi);
                let (a, b) = (h(p_lo)?, h(p_hi)?);
                let p = if a.signum() == b.signum() {
                    if a.abs() < b.abs() {
                        p_lo
                    } else {
                        p_hi
                    }
                } else {
                    brent("non-centred fan (6.19)", p_lo, p_hi, |p| {
                        h(p).unwrap_or(f64::NAN)
                    })?
                };
                self.image_of(flux, p)
            }
            _ => eval_centred(flux, self.sr, law, xi, psi),
        }
    }
}

/// Panels of the composite Gauss rule of [`Field::mass_at`].
const MASS_PANELS: usize = 16;

/// 20-point Gauss-Legendre nodes and weights on [-1, 1].
pub(crate) const GAUSS_20: [(f64, f64); 20] = [
    (-0.993_128_599_185_094_9, 0.017_614_007_139_152_118),
    (-0.963_971_927_277_913_8, 0.040_601_429_800_386_94),
    (-0.912_234_428_251_326, 0.062_672_048_334_109_06),
    (-0.839_116_971_822_218_8, 0.083_276_741_576_704_75),
    (-0.746_331_906_460_150_8, 0.101_930_119_817_240_44),
    (-0.636_053_680_726_515, 0.118_194_531_961_518_42),
    (-0.510_867_001_950_827_1, 0.131_688_638_449_176_63),
    (-0.373_706_088_715_419_56, 0.142_096_109_318_382_05),
    (-0.227_785_851_141_645_08, 0.149_172_986_472_603_75),
    (-0.076_526_521_133_497_33, 0.152_753_387_130_725_85),
    (0.076_526_521_133_497_33, 0.152_753_387_130_725_85),
    (0.227_785_851_141_645_08, 0.149_172_986_472_603_75),
    (0.373_706_088_715_419_56, 0.142_096_109_318_382_05),
    (0.510_867_001_950_827_1, 0.131_688_638_449_176_63),
    (0.636_053_680_726_515, 0.118_194_531_961_518_42),
    (0.746_331_906_460_150_8, 0.101_930_119_817_240_44),
    (0.839_116_971_822_218_8, 0.083_276_741_576_704_75),
    (0.912_234_428_251_326, 0.062_672_048_334_109_06),
    (0.963_971_927_277_913_8, 0.040_601_429_800_386_94),
    (0.993_128_599_185_094_9, 0.017_614_007_139_152_118),
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solution::GradedRegime;
    use crate::{analyse, family::load_flux, solve_graded, solve_homogeneous};
    use approx::assert_relative_eq;

    /// Mass is integrated piecewise by 20-point Gauss-Legendre on smooth fan laws whose
    /// values come from root finding to a few ulps: 1e-10 absolute is far above that and
    /// far below any construction error (a misplaced wave moves mass by its offset).
    const MASS_TOL: f64 = 1e-10;

    fn stations(xi_end: f64) -> Vec<f64> {
        (0..=60).map(|i| xi_end * 1.2 * i as f64 / 60.0).collect()
    }

    #[test]
    fn homogeneous_mass_is_conserved_in_every_regime() {
        for (g, phi0) in [
            (0.35, 0.4),
            (0.9, 0.08),
            (0.9, 0.5),
            (0.9, 0.8),
            (0.65, 0.3),
            (0.65, 0.9),
        ] {
            let flux = load_flux("cubic", &[format!("gamma={g}")]).unwrap();
            let a = analyse(&flux).unwrap();
            let sol = solve_homogeneous(&flux, &a, phi0, 0.5).unwrap();
            for xi in stations(sol.xi_f) {
                let m = sol.mass_at(&flux, xi).unwrap();
                assert!(
                    (m - phi0).abs() < MASS_TOL,
                    "gamma {g} phi0 {phi0} xi {xi}: mass {m}"
                );
            }
        }
    }

    #[test]
    fn graded_mass_is_conserved_in_every_regime() {
        for (g, psi_a) in [
            (0.35, 0.5),
            (0.65, 0.5),
            (0.9, 0.5),
            (0.9, 0.2),
            (0.75, 0.7),
        ] {
            let flux = load_flux("cubic", &[format!("gamma={g}")]).unwrap();
            let a = analyse(&flux).unwrap();
            let sol = solve_graded(&flux, &a, psi_a, 0.5).unwrap();
            for xi in stations(sol.f.xi) {
                let m = sol.mass_at(&flux, xi).unwrap();
                assert!(
                    (m - (1.0 - psi_a)).abs() < MASS_TOL,
                    "gamma {g} psi_a {psi_a} xi {xi}: mass {m} regime {:?}",
                    sol.regime
                );
            }
        }
    }

    #[test]
    fn pinched_mass_is_conserved() {
        for (name, set, psi_a) in [
            ("cubic", "gamma=0.9", 0.03),
            ("cubic", "gamma=0.9", 0.003),
            ("cubic", "gamma=0.75", 0.01),
            ("cubic", "gamma=1", 0.05),
            ("quartic", "gamma=0.8", 0.02),
            ("quartic", "gamma=1", 0.2), // a triple zero at 1: F'(1) = F''(1) = 0
        ] {
            let flux = load_flux(name, &[set.to_string()]).unwrap();
            let a = analyse(&flux).unwrap();
            let sol = solve_graded(&flux, &a, psi_a, 0.5).unwrap();
            assert_eq!(
                sol.regime,
                GradedRegime::NonConvexPinched,
                "{name} {set} {psi_a}"
            );
            // The triple zero too: its curves are interpolated in s = sqrt(phi - phi_D).
            let tol = MASS_TOL;
            let h = sol.h().unwrap();
            assert_relative_eq!(sol.c.xi, h.xi);
            let end = if sol.f.xi.is_finite() {
                sol.f.xi
            } else {
                3.0 * h.xi
            };
            // Stations through every part of the structure, and just either side of G and H.
            let g = sol.g().unwrap();
            let mut xs = stations(end);
            xs.extend([
                g.xi * (1.0 - 1e-9),
                g.xi * (1.0 + 1e-9),
                h.xi * (1.0 - 1e-9),
            ]);
            xs.push(h.xi * (1.0 + 1e-9));
            for xi in xs {
                let m = sol.mass_at(&flux, xi).unwrap();
                assert!(
                    (m - (1.0 - psi_a)).abs() < tol,
                    "{name} {set} psi_a {psi_a} xi {xi}: mass {m}"
                );
            }
            // F on the final interface (mass conservation of the construction itself).
            assert!(
                (sol.f.psi - (1.0 - psi_a)).abs() < MASS_TOL,
                "psi_F {}",
                sol.f.psi
            );
        }
    }

    /// The lower limit psi_A* of regime (c), by bisection on the regime the solver returns.
    fn lower_limit(flux: &crate::ExprFlux, a: &crate::FluxAnalysis) -> f64 {
        let (mut lo, mut hi) = (1e-6, 0.5);
        for _ in 0..60 {
            let m = 0.5 * (lo + hi);
            let r = solve_graded(flux, a, m, 0.5).unwrap().regime;
            if r == GradedRegime::NonConvexPinched {
                lo = m;
            } else {
                hi = m;
            }
        }
        0.5 * (lo + hi)
    }

    /// Across psi_A* the pinched structure joins regime (c): G, E, H and C all tend to C,
    /// F is continuous, and so is the field everywhere.
    #[test]
    fn pinched_joins_regime_c_continuously() {
        /// The two sides are solved 2e-9 apart in psi_A; every quantity here is Lipschitz in
        /// psi_A with constants O(10-100) (xi_F ~ 10), so 1e-6 is far above that and far
        /// below any jump a wrong join would make (O(0.1) in xi, O(1) in phi).
        const JOIN_TOL: f64 = 1e-6;
        for (name, set) in [
            ("cubic", "gamma=0.9"),
            ("cubic", "gamma=0.75"),
            ("quartic", "gamma=0.8"),
        ] {
            let flux = load_flux(name, &[set.to_string()]).unwrap();
            let a = analyse(&flux).unwrap();
            let star = lower_limit(&flux, &a);
            let below = solve_graded(&flux, &a, star - 1e-9, 0.5).unwrap();
            let above = solve_graded(&flux, &a, star + 1e-9, 0.5).unwrap();
            assert_eq!(below.regime, GradedRegime::NonConvexPinched);
            assert_eq!(above.regime, GradedRegime::NonConvexSemiShock);
            let (g, h, e) = (below.g().unwrap(), below.h().unwrap(), above.e.unwrap());
            for (p, q) in [(g, e), (h, above.c), (below.c, above.c), (below.f, above.f)] {
                assert!(
                    (p.xi - q.xi).abs() < JOIN_TOL * q.xi && (p.psi - q.psi).abs() < JOIN_TOL,
                    "{name} {set}: {p:?} vs {q:?}"
                );
            }
            for i in 1..40 {
                let xi = 1.1 * above.f.xi * f64::from(i) / 40.0;
                for j in 0..=20 {
                    let psi = f64::from(j) / 20.0;
                    let (u, v) = (
                        below.phi_at(&flux, xi, psi).unwrap(),
                        above.phi_at(&flux, xi, psi).unwrap(),
                    );
                    // A point within JOIN_TOL of a wave may take either side's value.
                    if (u - v).abs() > JOIN_TOL {
                        let near = [-1.0, 1.0].iter().any(|s| {
                            let d = 1e-5 * s;
                            (below.phi_at(&flux, xi + d, psi).unwrap() - v).abs() < JOIN_TOL
                                || (above.phi_at(&flux, xi + d, psi).unwrap() - u).abs() < JOIN_TOL
                        });
                        assert!(near, "{name} {set} ({xi}, {psi}): {u} vs {v}");
                    }
                }
            }
        }
    }

    #[test]
    fn phi_at_inflow_and_far_field() {
        let flux = load_flux("cubic", &["gamma=0.9".to_string()]).unwrap();
        let a = analyse(&flux).unwrap();
        let sol = solve_graded(&flux, &a, 0.5, 0.5).unwrap();
        assert_relative_eq!(sol.phi_at(&flux, 0.0, 0.25).unwrap(), 0.0);
        assert_relative_eq!(sol.phi_at(&flux, 0.0, 0.75).unwrap(), 1.0);
        assert_relative_eq!(sol.phi_at(&flux, 100.0, 0.25).unwrap(), 1.0);
        assert_relative_eq!(sol.phi_at(&flux, 100.0, 0.75).unwrap(), 0.0);
        // Inside the centred fan the characteristic through the point has the value found.
        let (xi, psi) = (0.3, 0.5);
        let phi = sol.phi_at(&flux, xi, psi).unwrap();
        assert_relative_eq!(0.5 - 0.5 * flux.df(phi) * xi, psi, max_relative = 1e-13);
    }

    /// A triple zero of F at 1 (the quartic at gamma = 1) and a thin basal layer: the
    /// pinched structure with H far downstream. Near phi_D, 1 - phi° ~ sqrt(phi - phi_D) and
    /// (GH) gives xi_GH ~ (1 - phi°)^-3 and psi_GH ~ (1 - phi°)^-1 with a constant O(psi_A),
    /// so 1 - phi°_H ~ psi_A and xi_H ~ psi_A^-2: the ratio of xi_H at psi_A = 1e-3 and
    /// 1e-4 is 100 to O(psi_A). (segflux-fv at psi_A = 1e-2, 400 cells, shows the lens
    /// reaching the surface between xi = 1200 and 1269; exact xi_H = 1269.07.)
    #[test]
    fn triple_zero_thin_layer_reaches_the_surface_far_downstream() {
        let flux = load_flux("quartic", &["gamma=1".to_string()]).unwrap();
        let a = analyse(&flux).unwrap();
        let h = |psi_a: f64| {
            let s = solve_graded(&flux, &a, psi_a, 0.5).unwrap();
            assert_eq!(s.regime, GradedRegime::NonConvexPinched);
            s
        };
        let (s3, s4) = (h(1e-3), h(1e-4));
        let ratio = s4.h().unwrap().xi / s3.h().unwrap().xi;
        assert!((ratio / 100.0 - 1.0).abs() < 1e-2, "{ratio}");
        // Mass: see the sweep's TRIPLE_ZERO_THIN_MASS_TOL (1.5e-7 measured at 1e-4).
        for t in [0.5, 1.0, 1.5, 3.0] {
            let xi = t * s4.h().unwrap().xi;
            let m = s4.mass_at(&flux, xi).unwrap();
            assert!((m - (1.0 - 1e-4)).abs() < 2e-7, "xi {xi}: {m}");
        }
        // Closer to 1 than double precision resolves: a typed error, not a wrong structure.
        assert!(matches!(
            solve_graded(&flux, &a, 1e-7, 0.5),
            Err(Error::NotCovered {
                structure: crate::error::Structure::GhMissesSurface,
                ..
            })
        ));
    }
}
