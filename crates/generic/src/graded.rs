//! The normally graded inflow problem, section 6: phi = 1 above psi_A and 0 below at
//! xi = 0 (6.1), for any flux of the paper's class. The semi-shock DE (6.15) and the shock
//! EF (6.22) are integrated numerically (DOP853, [`crate::ode`]).

use crate::analysis::FluxAnalysis;
use crate::error::{Error, Result, Structure};
use crate::flux::Flux;
use crate::homogeneous::{check_open_unit, construction_class, slope_at_one, straight};
use crate::numerics::{brent, newton_bracketed};
use crate::ode::{integrate, OdeOptions};
use crate::solution::{
    wave_params, ChebCurve, GradedRegime, GradedSolution, Point, Wave, WaveKind, CURVE_DEGREE,
};

/// Relative tolerance of the DE and EF integrations: one decade below the 1e-12 wanted on
/// the key points, which DOP853 reaches in a few dozen steps on these smooth curves.
pub const CURVE_RTOL: f64 = 1e-13;
/// Absolute tolerance of the same: xi and phi are O(1/S_r) and O(1).
pub const CURVE_ATOL: f64 = 1e-15;
/// For a double zero of F at 1 the EF integration stops this fraction of [phi_D, phi_E]
/// short of phi_D, where its equation is singular; 1/xi_EF is linear over that last
/// stretch, so the continuation to 0 is exact to O(offset^2) ~ 1e-18.
pub const EF_END_OFFSET: f64 = 1e-9;

/// xi on the shock CF/CE (6.6) for fan characteristic phi: (1 - psi_A)/(S_r (F - phi F')).
pub fn xi_cf<F: Flux + ?Sized>(flux: &F, psi_a: f64, sr: f64, phi: f64) -> f64 {
    let [f, d1] = flux.eval1(phi);
    (1.0 - psi_a) / (sr * (f - phi * d1))
}

/// xi on the shock BF/BD (6.8) for fan characteristic phi: psi_A/(S_r (F + (1 - phi) F')).
pub fn xi_bf<F: Flux + ?Sized>(flux: &F, psi_a: f64, sr: f64, phi: f64) -> f64 {
    let [f, d1] = flux.eval1(phi);
    psi_a / (sr * (f + (1.0 - phi) * d1))
}

/// psi on the centred-fan characteristic phi from A at xi, (6.2).
pub fn psi_fan(flux: &(impl Flux + ?Sized), psi_a: f64, sr: f64, phi: f64, xi: f64) -> f64 {
    psi_a - sr * flux.df(phi) * xi
}

/// The left side minus the right side of (6.9) times the denominators:
/// H(phi) = psi_A (F - phi F') - (1 - psi_A)(F + (1 - phi) F'), zero at phi_F. H is strictly
/// increasing where F'' < 0 (H' = -F'' (phi psi_A + (1 - phi)(1 - psi_A))).
pub fn phi_f_residual<F: Flux + ?Sized>(flux: &F, psi_a: f64, phi: f64) -> (f64, f64) {
    let [f, d1, d2] = flux.eval2(phi);
    let h = psi_a * (f - phi * d1) - (1.0 - psi_a) * (f + (1.0 - phi) * d1);
    let dh = -d2 * (phi * psi_a + (1.0 - phi) * (1.0 - psi_a));
    (h, dh)
}

/// The regime of figure 10 and, where it exists, phi_F of (6.9).
pub fn graded_regime<F: Flux + ?Sized>(
    flux: &F,
    a: &FluxAnalysis,
    psi_a: f64,
) -> Result<(GradedRegime, Option<f64>)> {
    let phi_inf = construction_class(flux, a)?;
    match phi_inf {
        None => {
            let r = newton_bracketed("phi_F (6.9)", 0.0, 1.0, |p| phi_f_residual(flux, psi_a, p))?;
            Ok((GradedRegime::Convex, Some(r)))
        }
        Some(_) => {
            let pd = a.phi_d.ok_or_else(|| Error::NoPhiD { flux: flux.name() })?;
            let (h_d, _) = phi_f_residual(flux, psi_a, pd);
            if h_d >= 0.0 {
                let r =
                    newton_bracketed("phi_F (6.9)", 0.0, pd, |p| phi_f_residual(flux, psi_a, p))?;
                Ok((GradedRegime::NonConvex, Some(r)))
            } else {
                Ok((GradedRegime::NonConvexSemiShock, None))
            }
        }
    }
}

/// d(phi°)/d(phi) from implicit differentiation of (3.6):
/// (F'(phi) - F'(phi°)) / (F''(phi°) (phi - phi°)). Takes F'(p) already evaluated, and
/// returns `[F, F', F'']` at q with the slope.
#[inline]
fn image_slope<F: Flux + ?Sized>(flux: &F, p: f64, dp: f64, q: f64) -> ([f64; 3], f64) {
    let fq = flux.eval2(q);
    (fq, (dp - fq[1]) / (fq[2] * (p - q)))
}

/// Solve the normally graded inflow problem of section 6 for any flux of the paper's class.
///
/// Regime (a), convex: fan (6.2) with phi in [0, 1], B (6.3), C (6.4), shocks CF (6.6) and
/// BF (6.8) meeting at F (6.9)-(6.10). Regime (b): semi-shock AC (6.12), C (6.13), fan
/// [0, phi_C], otherwise as (a). Regime (c): BD (6.8) to D (6.14), CE (6.6); the semi-shock
/// DE integrated from D by (6.15) and the shock EF by (6.22), in the form
///
/// dxi_EF/dphi = phi° F''(phi°) (dphi°/dphi) (xi_EF - xi_DE(phi)) / (F(phi°) - phi° F'(phi°)),
///
/// which is (6.22) expanded with the tangency of DE to the phi° characteristic,
/// dpsi_DE = -S_r F'(phi°) dxi_DE, and written in the DE parameter phi. The image point phi°
/// is carried as a third ODE state with d(phi°)/d(phi) from (3.6), starting from
/// phi_D° = 1, so no root finding runs inside the right-hand side.
pub fn solve_graded<F: Flux + ?Sized>(
    flux: &F,
    a: &FluxAnalysis,
    psi_a: f64,
    sr: f64,
) -> Result<GradedSolution> {
    check_open_unit("psi_A", psi_a)?;
    crate::error::check_positive("S_r", sr)?;
    let (regime, phi_f) = graded_regime(flux, a, psi_a)?;
    let phi_inf = construction_class(flux, a)?;
    let pa = Point::new(0.0, psi_a);
    let xi_b = psi_a / (sr * flux.df(0.0));
    let pb = Point::new(xi_b, 0.0);
    let phi_top = if regime == GradedRegime::Convex {
        1.0
    } else {
        a.phi_c.unwrap_or(1.0)
    };
    // (6.4) / (6.13): C on the phi_top characteristic (or the semi-shock AC).
    let d_top = if regime == GradedRegime::Convex {
        slope_at_one(flux)
    } else {
        flux.df(phi_top)
    };
    let xi_c = if d_top == 0.0 {
        f64::INFINITY
    } else {
        -(1.0 - psi_a) / (sr * d_top)
    };
    let pc = Point::new(xi_c, 1.0);
    let far = |psi: f64| Point::new(f64::INFINITY, psi);
    let ac_kind = if regime == GradedRegime::Convex {
        WaveKind::FanEdge
    } else {
        WaveKind::SemiShock
    };
    let mut waves = vec![
        straight("AB", WaveKind::FanEdge, pa, pb),
        straight("AC", ac_kind, pa, pc),
    ];
    let curve = |name: &str, params: Vec<f64>, xi_of: &dyn Fn(f64) -> f64| Wave {
        name: name.into(),
        kind: WaveKind::Shock,
        path: params
            .iter()
            .map(|&p| Point::new(xi_of(p), psi_fan(flux, psi_a, sr, p, xi_of(p))))
            .collect(),
        phi: Some(params),
    };
    let inflections = a.inflections.clone();
    if regime != GradedRegime::NonConvexSemiShock {
        let pf_phi = phi_f.expect("regimes a and b have phi_F");
        let xi_f = xi_cf(flux, psi_a, sr, pf_phi);
        let pf = Point::new(xi_f, 1.0 - psi_a);
        waves.push(curve("BF", wave_params(0.0, pf_phi), &|p| {
            xi_bf(flux, psi_a, sr, p)
        }));
        waves.push(curve("CF", wave_params(phi_top, pf_phi), &|p| {
            cf_or_c(flux, psi_a, sr, p, phi_top, xi_c)
        }));
        waves.push(straight("FG", WaveKind::Shock, pf, far(1.0 - psi_a)));
        return Ok(GradedSolution {
            psi_a,
            sr,
            regime,
            phi_top,
            phi_d: a.phi_d,
            phi_f,
            phi_e: None,
            phi_inf,
            inflections,
            a: pa,
            b: pb,
            c: pc,
            d: None,
            e: None,
            f: pf,
            de: None,
            ef: None,
            waves,
        });
    }
    // Regime (c).
    let phi_d = a.phi_d.expect("regime c has phi_D");
    let phi_c = phi_top;
    let xi_d = xi_bf(flux, psi_a, sr, phi_d);
    let pd = Point::new(xi_d, psi_fan(flux, psi_a, sr, phi_d, xi_d));
    let opts = OdeOptions {
        rtol: CURVE_RTOL,
        atol: CURVE_ATOL,
        ..OdeOptions::default()
    };
    // DE forward from D: state [xi_DE, phi°], (6.15) and d(phi°)/d(phi).
    let de_rhs = |p: f64, y: &[f64; 2]| {
        let [_, d1p, d2p] = flux.eval2(p);
        let (fq, dq) = image_slope(flux, p, d1p, y[1]);
        [y[0] * d2p / (fq[1] - d1p), dq]
    };
    let start_image = 1.0;
    let fwd = integrate(de_rhs, phi_d, [xi_d, start_image], phi_c, &opts).map_err(|source| {
        Error::Ode {
            what: "semi-shock DE (6.15)".into(),
            source,
        }
    })?;
    // E: DE and CE on the same fan characteristic, xi_DE(phi) = xi_CE(phi) (6.6), written
    // as xi_DE (F - phi F') - (1 - psi_A)/S_r: the same sign (F - phi F' > 0 below phi_inf)
    // and finite at phi_D = 0 (a double zero of F at 1).
    let gap = |p: f64| {
        let [f, d] = flux.eval1(p);
        fwd.eval(p)[0] * (f - p * d) - (1.0 - psi_a) / sr
    };
    if gap(phi_c) < 0.0 {
        // The DE reaches the phi_C characteristic at xi = fwd.eval(phi_c)[0] < xi_C.
        return Err(Error::NotCovered {
            flux: flux.name(),
            structure: Structure::DeMeetsAcBelowC,
            psi_a,
            psi_a_min: None,
        });
    }
    let phi_e = brent("E: DE meets CE", phi_d, phi_c, gap)?;
    let [xi_e, image_e] = fwd.eval(phi_e);
    let pe = Point::new(xi_e, psi_fan(flux, psi_a, sr, phi_e, xi_e));
    // EF backward from E: state [xi_DE, phi°, w = 1/xi_EF]. With w the EF equation reads
    // dw/dphi = -a w (1 - xi_DE w), a = phi° F''(phi°) (dphi°/dphi)/(F(phi°) - phi° F'(phi°)),
    // and w stays smooth where xi_EF has a pole: at phi_D itself for a double zero of F at 1
    // (F'(1) = 0: F at infinity, w(phi_D) = 0), just outside [phi_D, phi_E] when F'(1) is small.
    let ef_rhs = |p: f64, y: &[f64; 3]| {
        let q = y[1];
        let dp = flux.eval2(p);
        let (fq, dq) = image_slope(flux, p, dp[1], q);
        let dxi_de = y[0] * dp[2] / (fq[1] - dp[1]);
        let a = q * fq[2] * dq / (fq[0] - q * fq[1]);
        [dxi_de, dq, -a * y[2] * (1.0 - y[0] * y[2])]
    };
    let d1 = slope_at_one(flux);
    // With F'(1) = 0 the equation is singular at phi_D (a ~ 1/(phi - phi_D), w ~ phi - phi_D):
    // stop just short of it; w is linear there and is continued to w(phi_D) = 0.
    let p_end = if d1 == 0.0 {
        phi_d + EF_END_OFFSET * (phi_e - phi_d)
    } else {
        phi_d
    };
    let bwd =
        integrate(ef_rhs, phi_e, [xi_e, image_e, 1.0 / xi_e], p_end, &opts).map_err(|source| {
            Error::Ode {
                what: "shock EF (6.22)".into(),
                source,
            }
        })?;
    let w_ef = |p: f64| -> f64 {
        let p = p.clamp(phi_d, phi_e);
        if p < p_end {
            bwd.y_end()[2] * (p - phi_d) / (p_end - phi_d)
        } else {
            bwd.eval(p)[2]
        }
    };
    let ef_point = |p: f64| -> Point {
        let w = w_ef(p);
        if w <= 0.0 {
            return far(1.0 - psi_a);
        }
        let [x_de, q, _] = bwd.eval(p.max(p_end));
        let x_ef = 1.0 / w;
        let psi_de = psi_fan(flux, psi_a, sr, p, x_de);
        Point::new(x_ef, psi_de - sr * flux.df(q) * (x_ef - x_de))
    };
    // F on the phi = 1 characteristic tangent to DE at D.
    let pf = if d1 == 0.0 {
        far(1.0 - psi_a)
    } else {
        let xi_f = 1.0 / bwd.y_end()[2];
        Point::new(xi_f, pd.psi - sr * d1 * (xi_f - xi_d))
    };
    let de = ChebCurve::from_fn(phi_d, phi_e, CURVE_DEGREE, |p| {
        Ok::<f64, Error>(fwd.eval(p)[0])
    })?;
    let ef = ChebCurve::from_fn(phi_d, phi_e, CURVE_DEGREE, |p| Ok::<f64, Error>(w_ef(p)))?;
    waves.push(curve("BD", wave_params(0.0, phi_d), &|p| {
        xi_bf(flux, psi_a, sr, p)
    }));
    waves.push(curve("CE", wave_params(phi_c, phi_e), &|p| {
        cf_or_c(flux, psi_a, sr, p, phi_c, xi_c)
    }));
    let de_params = wave_params(phi_d, phi_e);
    waves.push(Wave {
        name: "DE".into(),
        kind: WaveKind::SemiShock,
        path: de_params
            .iter()
            .map(|&p| {
                let x = fwd.eval(p)[0];
                Point::new(x, psi_fan(flux, psi_a, sr, p, x))
            })
            .collect(),
        phi: Some(de_params),
    });
    let ef_params = wave_params(phi_e, phi_d);
    waves.push(Wave {
        name: "EF".into(),
        kind: WaveKind::Shock,
        path: ef_params.iter().map(|&p| ef_point(p)).collect(),
        phi: Some(ef_params),
    });
    let df_end = if pf.xi.is_finite() { pf } else { far(pd.psi) };
    waves.push(straight("DF", WaveKind::FanEdge, pd, df_end));
    waves.push(straight("FG", WaveKind::Shock, pf, far(1.0 - psi_a)));
    Ok(GradedSolution {
        psi_a,
        sr,
        regime,
        phi_top,
        phi_d: Some(phi_d),
        phi_f: None,
        phi_e: Some(phi_e),
        phi_inf,
        inflections,
        a: pa,
        b: pb,
        c: pc,
        d: Some(pd),
        e: Some(pe),
        f: pf,
        de: Some(de),
        ef: Some(ef),
        waves,
    })
}

/// xi on CF/CE, (6.6), with C itself returned exactly at the top of the fan (where
/// F - phi F' = -F'(phi_top) by (3.6), and xi_C may be infinite for a double zero at 1).
fn cf_or_c<F: Flux + ?Sized>(
    flux: &F,
    psi_a: f64,
    sr: f64,
    p: f64,
    phi_top: f64,
    xi_c: f64,
) -> f64 {
    if (p - phi_top).abs() == 0.0 {
        xi_c
    } else {
        xi_cf(flux, psi_a, sr, p)
    }
}
