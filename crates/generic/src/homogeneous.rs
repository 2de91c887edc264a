//! The homogeneous inflow problem, section 5: phi(0, psi) = phi0 (5.1), for any flux of the
//! paper's class (convex, or one inflection point in (phi_max, 1)).

use crate::analysis::{image_point, FluxAnalysis};
use crate::error::{Error, Result};
use crate::fingerprint::FluxFingerprint;
use crate::flux::Flux;
use crate::solution::{wave_params, HomogeneousRegime, HomogeneousSolution, Point, Wave, WaveKind};

/// |F'(1)| below this fraction of max |F'| on [0, 1] is a double zero of F at 1 (the cubic
/// with gamma = 1): the phi = 1 characteristic is then horizontal and F lies at infinity.
/// Rounding in F'(1) of a formula with an exact double zero is ~1e-16 of its scale.
pub(crate) const DOUBLE_ZERO_RTOL: f64 = 1e-13;

/// Check the flux is in the class the section 5-6 constructions are derived for, and return
/// its single inflection point phi_inf (None for a convex flux).
pub(crate) fn construction_class<F: Flux + ?Sized>(
    flux: &F,
    a: &FluxAnalysis,
) -> Result<Option<f64>> {
    match a.inflections.as_slice() {
        [] => Ok(None),
        [x] if *x > a.phi_max && flux.d2f(0.5 * (x + 1.0)) > 0.0 => Ok(Some(*x)),
        infl => Err(Error::OutsideClass {
            flux: flux.name(),
            phi_max: a.phi_max,
            inflections: infl.to_vec(),
        }),
    }
}

/// F'(1), with a double zero of F at 1 returned as exactly 0.
pub(crate) fn slope_at_one<F: Flux + ?Sized>(flux: &F) -> f64 {
    let d1 = flux.df(1.0);
    let scale = flux.df(0.0).abs().max(d1.abs());
    if d1.abs() <= DOUBLE_ZERO_RTOL * scale {
        0.0
    } else {
        d1
    }
}

/// The regime of figure 8 for inflow phi0: three shocks for a convex flux or phi0 <= phi_D,
/// a semi-shock for phi_D < phi0 < phi_inf, a fan for phi0 >= phi_inf. (Section 5.2 writes
/// the semi-shock range as closed; at both ends the structures coincide, so the choice of
/// side only names the same solution.)
pub fn homogeneous_regime(a: &FluxAnalysis, phi_inf: Option<f64>, phi0: f64) -> HomogeneousRegime {
    match (phi_inf, a.phi_d) {
        (Some(pi), Some(pd)) if phi0 > pd => {
            if phi0 >= pi {
                HomogeneousRegime::Fan
            } else {
                HomogeneousRegime::SemiShock
            }
        }
        (Some(pi), None) if phi0 >= pi => HomogeneousRegime::Fan,
        _ => HomogeneousRegime::ThreeShock,
    }
}

/// Check an inflow concentration or discontinuity height lies strictly inside (0, 1).
pub(crate) fn check_open_unit(name: &str, value: f64) -> Result<f64> {
    if value > 0.0 && value < 1.0 {
        Ok(value)
    } else {
        Err(Error::NotInOpenUnit {
            name: name.to_string(),
            value,
        })
    }
}

/// Solve the homogeneous inflow problem of section 5 for any flux of the paper's class.
///
/// Three shocks (5.2)-(5.5); or the semi-shock AE (5.6) with the fan (5.7) at A, E (5.8),
/// the curved shock EF (5.12) and F (5.13); or the fan at A with phi0 in place of phi0°
/// (section 5.3). Only F, F' and the image point (3.6) are needed: the EF ODE (5.11)
/// integrates in closed form for every flux.
///
/// `a` must be the analysis of `flux`: another flux's analysis is refused
/// ([`crate::error::Defect::OtherFlux`]), and the solution records the fingerprint of
/// `flux`, which its [`crate::Field`] methods check.
pub fn solve_homogeneous<F: Flux + ?Sized>(
    flux: &F,
    a: &FluxAnalysis,
    phi0: f64,
    sr: f64,
) -> Result<HomogeneousSolution> {
    a.check_flux(flux)?;
    let mut sol = construct_homogeneous(flux, a, phi0, sr)?;
    sol.fingerprint = Some(FluxFingerprint::of(flux, a.phi_max));
    Ok(sol)
}

/// [`solve_homogeneous`] without the check and the fingerprint.
fn construct_homogeneous<F: Flux + ?Sized>(
    flux: &F,
    a: &FluxAnalysis,
    phi0: f64,
    sr: f64,
) -> Result<HomogeneousSolution> {
    check_open_unit("phi0", phi0)?;
    crate::error::check_positive("S_r", sr)?;
    if crate::mirror::is_mirrored(a) {
        return crate::mirror::solve_homogeneous(flux, a, phi0, sr);
    }
    let phi_inf = construction_class(flux, a)?;
    let regime = homogeneous_regime(a, phi_inf, phi0);
    let f0 = flux.f(phi0);
    let pa = Point::new(0.0, 0.0);
    let pb = Point::new(0.0, 1.0);
    let phi0_image = image_point(flux, a, phi0)?;
    let far = |psi: f64| Point::new(f64::INFINITY, psi);
    match regime {
        HomogeneousRegime::ThreeShock => {
            // (5.4): AF (5.2) and BF (5.3) meet at F.
            let xi_f = phi0 * (1.0 - phi0) / (sr * f0);
            let pf = Point::new(xi_f, phi0);
            let waves = vec![
                straight("AF", WaveKind::Shock, pa, pf),
                straight("BF", WaveKind::Shock, pb, pf),
                straight("FG", WaveKind::Shock, pf, far(phi0)),
            ];
            Ok(HomogeneousSolution {
                phi0,
                sr,
                regime,
                phi0_image,
                phi_fan: None,
                a: pa,
                b: pb,
                e: None,
                f: pf,
                xi_f,
                waves,
                mirrored: None,
                fingerprint: None,
            })
        }
        HomogeneousRegime::SemiShock | HomogeneousRegime::Fan => {
            let phi_fan = if regime == HomogeneousRegime::SemiShock {
                phi0_image.ok_or_else(|| Error::NoImagePoint {
                    flux: flux.name(),
                    phi: phi0,
                })?
            } else {
                phi0
            };
            // (5.8): AE (5.6) meets BE (5.3).
            let d_fan = flux.df(phi_fan);
            let xi_e = phi0 / (sr * (f0 - phi0 * d_fan));
            let pe = Point::new(xi_e, -sr * d_fan * xi_e);
            // (5.13): F at the end of EF; infinitely far for a double zero at 1.
            let d1 = slope_at_one(flux);
            let xi_f = if d1 == 0.0 {
                f64::INFINITY
            } else {
                phi0 / (-sr * d1)
            };
            let pf = Point::new(xi_f, phi0);
            let ef_params = wave_params(phi_fan, 1.0);
            let ef_path = ef_params
                .iter()
                .map(|&p| ef_point(flux, phi0, sr, p))
                .collect();
            let kind_ae = if regime == HomogeneousRegime::SemiShock {
                WaveKind::SemiShock
            } else {
                WaveKind::FanEdge
            };
            let one_edge_end = if xi_f.is_finite() { pf } else { far(0.0) };
            let waves = vec![
                straight("AE", kind_ae, pa, pe),
                straight("BE", WaveKind::Shock, pb, pe),
                Wave {
                    name: "EF".into(),
                    kind: WaveKind::Shock,
                    path: ef_path,
                    phi: Some(ef_params),
                },
                straight("AF", WaveKind::FanEdge, pa, one_edge_end),
                straight("FG", WaveKind::Shock, pf, far(phi0)),
            ];
            Ok(HomogeneousSolution {
                phi0,
                sr,
                regime,
                phi0_image,
                phi_fan: Some(phi_fan),
                a: pa,
                b: pb,
                e: Some(pe),
                f: pf,
                xi_f,
                waves,
                mirrored: None,
                fingerprint: None,
            })
        }
    }
}

/// A point of the shock EF, (5.12): xi = phi0 / (S_r (F - phi F')), psi = -S_r F' xi; at
/// phi = 1 this is F (5.13), at infinity (psi = phi0) for a double zero of F at 1.
pub(crate) fn ef_point<F: Flux + ?Sized>(flux: &F, phi0: f64, sr: f64, phi: f64) -> Point {
    if phi >= 1.0 {
        let d1 = slope_at_one(flux);
        let xi = if d1 == 0.0 {
            f64::INFINITY
        } else {
            phi0 / (-sr * d1)
        };
        return Point::new(xi, phi0);
    }
    let [f, d1] = flux.eval1(phi);
    let den = f - phi * d1;
    Point::new(phi0 / (sr * den), -d1 * phi0 / den)
}

/// A straight wave from `p` to `q`.
pub(crate) fn straight(name: &str, kind: WaveKind, p: Point, q: Point) -> Wave {
    Wave {
        name: name.to_string(),
        kind,
        path: vec![p, q],
        phi: None,
    }
}
