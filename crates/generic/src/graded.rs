//! The normally graded inflow problem, section 6: phi = 1 above psi_A and 0 below at
//! xi = 0 (6.1), for any flux of the paper's class. The semi-shock DE (6.15) and the shock
//! EF (6.22) are integrated numerically (DOP853, [`crate::ode`]).
//!
//! # Below psi_A*: the pinched structure (not in the paper)
//!
//! Regime (c) needs the semi-shock DE, climbing through the centred fan from D with its
//! parameter phi increasing, to meet the shock CE (phi = phi_E < phi_C). For psi_A below a
//! lower limit psi_A* (for the cubic psi_A* = k/(1 + k), k = 2^(-10/3) (2g - 1)^3/g: 0.0534
//! at gamma = 0.9, see `segflux_cubic::graded::graded_lower_limit`) DE reaches the top
//! characteristic phi_C of the fan first, i.e. meets the semi-shock AC below C. Then
//! ([`GradedRegime::NonConvexPinched`], `non-convex-pinched`):
//!
//! - **A, B, D, AB, BD, DE, DF** as in regime (c). DE is the semi-shock (6.15) on
//!   phi in [phi_D, phi_C], with the non-centred fan (6.19) of states phi° in [phi_C°, 1]
//!   below it.
//! - **G** = DE at phi = phi_C = AC ∩ DE: xi_G = xi_DE(phi_C), psi_G = psi_A - S_r F'(phi_C) xi_G.
//!   The semi-shock AC (6.12) ends there, and the centred fan is pinched off: past G the
//!   non-centred fan (the "lens") lies directly below phi = 1. The Riemann problem at G is
//!   phi_- = phi_C° below, phi_+ = 1 above: both states lie above phi_inf, where -S_r F is
//!   concave, so it is a single compressive shock (Lax, hence Oleinik admissible).
//! - **GH**, a shock between the lens below (phi_- = phi° of the characteristic tangent to
//!   DE at phi) and phi_+ = 1 above, slope (4.9) dpsi/dxi = S_r F(phi°)/(1 - phi°), which lies
//!   strictly between c(phi°) and c(1) (F convex on (phi_inf, 1)): both sides' characteristics
//!   run into it. As for (6.20)-(6.22), eliminating psi between (4.9) and the lens
//!   characteristic (6.19) gives, with K(u) = F(u) + (1 - u) F'(u) (so K' = (1 - u) F''),
//!
//!   d/dphi° [K(phi°) xi_GH] = (1 - phi°) d/dphi° (psi_DE/S_r + F'(phi°) xi_DE),      (GH)
//!
//!   the analogue of (6.22) with the states 0 and 1 exchanged (the extra psi_A/S_r in
//!   psi_DE/S_r drops out), from xi_GH = xi_G at phi = phi_C. GH consumes the lens
//!   characteristics from the top (phi decreasing from phi_C); it never reaches DF (the
//!   phi° = 1 characteristic, slope c(1) < slope of GH), where K = 0 and (GH) is singular.
//!   Near phi° = 1, K is O((1 - phi°)^2) (O((1 - phi°)^3) for a triple zero of F at 1) and
//!   is taken from its integral form, K(u) = -(1 - u)^2 integral_0^1 t F''(1 - (1 - u) t) dt.
//! - **H**, where GH reaches the surface psi = 1: the first large particle at the surface,
//!   so C = H in this structure (`points.C` = `points.H`); phi_H is the DE parameter of the
//!   lens characteristic through H. For F'(1) < 0 DF rises, GH above it rises faster, and H
//!   is finite; for F'(1) = 0 (the cubic with gamma = 1) psi_GH still grows like
//!   1/(phi - phi_D) near phi_D, so H is finite too. For a triple zero (F'(1) = F''(1) = 0,
//!   the quartic with gamma = 1) 1 - phi° ~ sqrt(phi - phi_D) and, with (GH) in the form
//!   d/dphi° [K xi_GH] = (1 - phi°) F''(phi°) xi_DE, K ~ -2a(1 - phi°)^3 (F ~ a (1 - phi)^3):
//!   xi_GH ~ C/(1 - phi°)^3 and psi_GH ~ 3 S_r C/(2 (1 - phi°)) with C = O(psi_A), so H is
//!   finite with 1 - phi°_H ~ psi_A and xi_H ~ psi_A^-2 (1.25e7 at psi_A = 1e-4). There every
//!   equation is integrated in s = sqrt(phi - phi_D) (see `Param`). When H lies on lens
//!   states closer to 1 than double precision resolves F (the thinnest layers), the result
//!   is the typed error [`Structure::GhMissesSurface`].
//! - **HF**, the shock between the lens below and the layer of large particles (phi_+ = 0)
//!   that grows at the surface from H: exactly the equation of EF, (6.22), started from H
//!   instead of E, for phi from phi_H down to phi_D. Admissibility as for EF: F - u F' > 0 on
//!   (phi_inf, 1], so the chord from phi° to 0 keeps the flux on its left.
//! - **F**, where HF meets DF (the lens is used up), on the phi = 1 characteristic from D;
//!   psi_F = 1 - psi_A follows from mass conservation and is checked, not imposed. F is at
//!   infinity when F'(1) = 0, as in regime (c). **FG** as (6.11).
//!
//! The field: below DF phi = 1; between DF and the top of the lens, the lens (6.19); above
//! it, for xi < xi_G the centred fan up to AC and 1 above; for xi_G <= xi < xi_H phi = 1
//! above GH; for xi_H <= xi < xi_F phi = 0 above HF. At psi_A = psi_A* the points G, E, H
//! and C coincide and the pinched structure joins regime (c) continuously (tested).
//! The cubic closed forms of GH and HF are in `segflux_cubic::graded`.

use crate::analysis::FluxAnalysis;
use crate::error::{Error, Result, Structure};
use crate::fingerprint::FluxFingerprint;
use crate::flux::Flux;
use crate::homogeneous::{check_open_unit, construction_class, slope_at_one, straight};
use crate::numerics::{brent, newton_bracketed};
use crate::ode::{integrate_until, OdeOptions, OdeStats};
use crate::solution::{
    wave_params, ChebCurve, GradedRegime, GradedSolution, PinchedParts, Point, Wave, WaveKind,
    WaveName, CURVE_DEGREE,
};

/// Relative tolerance of the DE and EF integrations: one decade below the 1e-12 wanted on
/// the key points, which DOP853 reaches in a few dozen steps on these smooth curves.
pub(crate) const CURVE_RTOL: f64 = 1e-13;
/// Absolute tolerance of the same: xi and phi are O(1/S_r) and O(1).
pub(crate) const CURVE_ATOL: f64 = 1e-15;
/// For a double zero of F at 1 the EF integration stops this fraction of [phi_D, phi_E]
/// short of phi_D, where its equation is singular; 1/xi_EF is linear over that last
/// stretch, so the continuation to 0 is exact to O(offset^2) ~ 1e-18.
pub(crate) const EF_END_OFFSET: f64 = 1e-9;
/// For a triple zero of F at 1 the EF (HF) integration, in s = sqrt(phi - phi_D), stops at
/// this fraction of s at E (or H), where the lens states are within about 1e-4 (1 - phi_E°)
/// of 1 and F'' there has lost four digits; the rest is the two-term expansion of 1/xi_EF,
/// c2 s^2 + c3 s^3, whose relative error O((s/s_E)^2) is below 1e-4 over that stretch,
/// which lies beyond xi = 1e4 xi_E.
pub(crate) const TRIPLE_EF_END_S: f64 = 1e-2;
/// For F'(1) = 0 the EF (HF) integration, and for a triple zero of F at 1 also GH, stop
/// where the lens state comes within this of 1: F' (double zero) or F'' (triple zero) is
/// O(1 - phi°) there and known to only ~1e-10 relative (phi° itself rounds to 1.1e-16),
/// the noise floor the tolerance [`CURVE_RTOL`] can still be met through. 1/xi_EF continues
/// by its two-term expansion at phi_D matched in value and slope (in phi - phi_D for a
/// double zero, in s for a triple zero, see [`TRIPLE_EF_END_S`]), whose relative error is
/// O(offset^2); GH not reaching the surface by then is [`Structure::GhMissesSurface`].
pub(crate) const TRIPLE_MIN_GAP: f64 = 1e-6;
/// The search for H along GH stops this fraction of [phi_D, phi_C] short of phi_D, where
/// GH's equation is singular (phi° = 1): H is far from it in every case of the class with
/// F'(1) < 0, and for F'(1) = 0 psi_GH grows like 1/(phi - phi_D) there.
pub(crate) const GH_END_OFFSET: f64 = 1e-12;

/// xi on the shock CF/CE (6.6) for fan characteristic phi: (1 - psi_A)/(S_r (F - phi F')).
pub(crate) fn xi_cf<F: Flux + ?Sized>(flux: &F, psi_a: f64, sr: f64, phi: f64) -> f64 {
    let [f, d1] = flux.eval1(phi);
    (1.0 - psi_a) / (sr * (f - phi * d1))
}

/// xi on the shock BF/BD (6.8) for fan characteristic phi: psi_A/(S_r (F + (1 - phi) F')).
pub(crate) fn xi_bf<F: Flux + ?Sized>(flux: &F, psi_a: f64, sr: f64, phi: f64) -> f64 {
    let [f, d1] = flux.eval1(phi);
    psi_a / (sr * (f + (1.0 - phi) * d1))
}

/// psi on the centred-fan characteristic phi from A at xi, (6.2).
pub(crate) fn psi_fan(flux: &(impl Flux + ?Sized), psi_a: f64, sr: f64, phi: f64, xi: f64) -> f64 {
    psi_a - sr * flux.df(phi) * xi
}

/// The left side minus the right side of (6.9) times the denominators:
/// H(phi) = psi_A (F - phi F') - (1 - psi_A)(F + (1 - phi) F'), zero at phi_F. H is strictly
/// increasing where F'' < 0 (H' = -F'' (phi psi_A + (1 - phi)(1 - psi_A))).
pub(crate) fn phi_f_residual<F: Flux + ?Sized>(flux: &F, psi_a: f64, phi: f64) -> (f64, f64) {
    let [f, d1, d2] = flux.eval2(phi);
    let h = psi_a * (f - phi * d1) - (1.0 - psi_a) * (f + (1.0 - phi) * d1);
    let dh = -d2 * (phi * psi_a + (1.0 - phi) * (1.0 - psi_a));
    (h, dh)
}

/// The regime of figure 10 and, where it exists, phi_F of (6.9). The pinched structure
/// below regime (c) is told from (c) only by integrating DE (in [`solve_graded`]): this
/// returns [`GradedRegime::NonConvexSemiShock`] for both.
pub fn graded_regime<F: Flux + ?Sized>(
    flux: &F,
    a: &FluxAnalysis,
    psi_a: f64,
) -> Result<(GradedRegime, Option<f64>)> {
    a.check_flux(flux)?;
    if crate::mirror::is_mirrored(a) {
        return crate::mirror::graded_regime(flux, a, psi_a);
    }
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
/// F''(phi°) d(phi°)/d(phi) = (F'(phi) - F'(phi°)) / (phi - phi°). Takes F'(p) already
/// evaluated, and returns `[F, F', F'']` at q, the slope, and the product F''(q) dq/dp
/// (finite even where F''(q) = 0 and the slope is not: q = 1 for a triple zero of F at 1).
#[inline]
fn image_slope<F: Flux + ?Sized>(flux: &F, p: f64, dp: f64, q: f64) -> ([f64; 3], f64, f64) {
    let fq = flux.eval2(q);
    let curv = (dp - fq[1]) / (p - q);
    (fq, curv / fq[2], curv)
}

/// Where F''(1) = 0 (a triple zero of F at 1, e.g. the quartic with gamma = 1) the image
/// point leaves phi_D° = 1 like the square root of phi - phi_D, and DE is started this
/// fraction of [phi_D, phi_C] above D from the image point found by root finding and the
/// first-order Taylor step of (6.15) (its error, O(offset^2), is far below the 1e-13
/// tolerance). One decade below [`EF_END_OFFSET`], where EF stops.
pub(crate) const DE_START_OFFSET: f64 = 1e-10;
/// |F''(1)| below this fraction of |F'(0)| counts as zero (see [`DE_START_OFFSET`]).
pub(crate) const FLAT_AT_ONE_RTOL: f64 = 1e-12;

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
/// phi_D° = 1, so no root finding runs inside the right-hand side. The DE integration stops
/// at the first step past E (an event on the gap DE - CE), not at phi_C.
///
/// Below psi_A* (DE reaches phi_C before CE exists) the pinched structure of the module
/// documentation: G, the shock GH by (GH) below, H, the shock HF by the EF equation from H.
///
/// `a` must be the analysis of `flux`: another flux's analysis is refused
/// ([`crate::error::Defect::OtherFlux`]), and the solution records the fingerprint of
/// `flux`, which its [`crate::Field`] methods check.
pub fn solve_graded<F: Flux + ?Sized>(
    flux: &F,
    a: &FluxAnalysis,
    psi_a: f64,
    sr: f64,
) -> Result<GradedSolution> {
    solve_graded_counted(flux, a, psi_a, sr).map(|(sol, _)| sol)
}

/// The work of one [`solve_graded`]: the counters of each integration it ran (all zero in
/// regimes (a) and (b), which integrate nothing).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) struct GradedWork {
    /// DE forward from D, (6.15).
    pub de: OdeStats,
    /// EF (regime c) or HF (pinched) backward, (6.22).
    pub ef: OdeStats,
    /// GH backward from G (pinched only).
    pub gh: Option<OdeStats>,
}

/// [`solve_graded`] with its [`GradedWork`].
pub(crate) fn solve_graded_counted<F: Flux + ?Sized>(
    flux: &F,
    a: &FluxAnalysis,
    psi_a: f64,
    sr: f64,
) -> Result<(GradedSolution, GradedWork)> {
    a.check_flux(flux)?;
    let (mut sol, work) = construct_graded(flux, a, psi_a, sr)?;
    sol.fingerprint = Some(FluxFingerprint::of(flux, a.phi_max));
    Ok((sol, work))
}

/// [`solve_graded_counted`] without the check and the fingerprint.
fn construct_graded<F: Flux + ?Sized>(
    flux: &F,
    a: &FluxAnalysis,
    psi_a: f64,
    sr: f64,
) -> Result<(GradedSolution, GradedWork)> {
    check_open_unit("psi_A", psi_a)?;
    crate::error::check_positive("S_r", sr)?;
    if crate::mirror::is_mirrored(a) {
        // One inflection in (0, phi_max): the reflection of the problem of F(1 - phi).
        // Its counters are not carried through the reflection (GradedWork is zero).
        return crate::mirror::solve_graded(flux, a, psi_a, sr).map(|s| (s, GradedWork::default()));
    }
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
    let curve = |name: WaveName, params: Vec<f64>, xi_of: &dyn Fn(f64) -> f64| Wave {
        name: name.as_str().into(),
        kind: WaveKind::Shock,
        path: params
            .iter()
            .map(|&p| {
                let x = xi_of(p);
                Point::new(x, psi_fan(flux, psi_a, sr, p, x))
            })
            .collect(),
        phi: Some(params),
    };
    let assemble = |regime, c: Point, f: Point| {
        GradedSolution::assemble(
            psi_a,
            sr,
            regime,
            phi_top,
            a.phi_d,
            phi_inf,
            a.inflections.clone(),
            [pa, pb, c, f],
        )
    };
    if regime != GradedRegime::NonConvexSemiShock {
        let pf_phi = phi_f.expect("regimes a and b have phi_F");
        let xi_f = xi_cf(flux, psi_a, sr, pf_phi);
        let pf = Point::new(xi_f, 1.0 - psi_a);
        let mut sol = assemble(regime, pc, pf);
        sol.phi_f = phi_f;
        sol.waves = vec![
            straight(WaveName::AB.as_str(), WaveKind::FanEdge, pa, pb),
            straight(WaveName::AC.as_str(), ac_kind, pa, pc),
            curve(WaveName::BF, wave_params(0.0, pf_phi), &|p| {
                xi_bf(flux, psi_a, sr, p)
            }),
            curve(WaveName::CF, wave_params(phi_top, pf_phi), &|p| {
                cf_or_c(flux, psi_a, sr, p, phi_top, xi_c)
            }),
            straight(WaveName::FG.as_str(), WaveKind::Shock, pf, far(1.0 - psi_a)),
        ];
        return Ok((sol, GradedWork::default()));
    }
    // Regime (c), or the pinched structure below it.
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
        let (fq, dq, _) = image_slope(flux, p, d1p, y[1]);
        [y[0] * d2p / (fq[1] - d1p), dq]
    };
    // E: DE and CE on the same fan characteristic, xi_DE(phi) = xi_CE(phi) (6.6), written
    // as xi_DE (F - phi F') - (1 - psi_A)/S_r: the same sign (F - phi F' > 0 below phi_inf)
    // and finite at phi_D = 0 (a double zero of F at 1).
    let gap_at = |p: f64, xi_de: f64| {
        let [f, d] = flux.eval1(p);
        xi_de * (f - p * d) - (1.0 - psi_a) / sr
    };
    let flat_at_one = flux.d2f(1.0).abs() <= FLAT_AT_ONE_RTOL * flux.df(0.0).abs();
    let (p_start, start) = if flat_at_one {
        let p0 = phi_d + DE_START_OFFSET * (phi_c - phi_d);
        let q0 = crate::analysis::image_point_with(flux, &a.inflections, p0)?.ok_or(
            Error::NoImagePoint {
                flux: flux.name(),
                phi: p0,
            },
        )?;
        let [_, d1p, d2p] = flux.eval2(phi_d);
        let slope = xi_d * d2p / (flux.df(q0) - d1p);
        (p0, [xi_d + slope * (p0 - phi_d), q0])
    } else {
        (phi_d, [xi_d, 1.0])
    };
    // For a triple zero the equations are integrated in s = sqrt(phi - phi_D) (see Param).
    let par = Param {
        phi_d,
        sqrt: flat_at_one,
    };
    let fwd = par
        .integrate_until(de_rhs, p_start, start, phi_c, &opts, |p, y| {
            gap_at(p, y[0]) >= 0.0
        })
        .map_err(|source| Error::Ode {
            what: "semi-shock DE (6.15)".into(),
            source,
        })?;
    let gap = |p: f64| gap_at(p, fwd.eval(p)[0]);
    let p_top = fwd.t_end();
    let pinched = gap(p_top) < 0.0;
    // Where DE ends (E, or G at phi_C) and the shock with the large particles above starts
    // (E, or H).
    let (phi_end_de, phi_ef_start, ef_start, gh_part) = if pinched {
        let [xi_g, image_g] = fwd.y_end();
        let pg = Point::new(xi_g, psi_fan(flux, psi_a, sr, phi_c, xi_g));
        let gh = shock_gh(flux, psi_a, sr, par, phi_c, [xi_g, image_g], &opts)?;
        let start = gh.h_state;
        (phi_c, gh.phi_h, start, Some((pg, gh)))
    } else {
        let phi_e = if gap(phi_d) >= 0.0 {
            phi_d // on the (b)/(c) boundary up to rounding: E = D
        } else {
            brent("E: DE meets CE", phi_d, p_top, gap)?
        };
        let [xi_e, image_e] = fwd.eval(phi_e);
        (phi_e, phi_e, [xi_e, image_e, 1.0 / xi_e], None)
    };
    // EF (or HF) backward from E (or H): state [xi_DE, phi°, w = 1/xi_EF]. With w the EF
    // equation reads dw/dphi = -a w (1 - xi_DE w),
    // a = phi° F''(phi°) (dphi°/dphi)/(F(phi°) - phi° F'(phi°)), and w stays smooth where
    // xi_EF has a pole: at phi_D itself for a double zero of F at 1 (F'(1) = 0: F at
    // infinity, w(phi_D) = 0), just outside [phi_D, phi_E] when F'(1) is small.
    let ef_rhs = |p: f64, y: &[f64; 3]| {
        let q = y[1];
        let dp = flux.eval2(p);
        let (fq, dq, curv) = image_slope(flux, p, dp[1], q);
        let dxi_de = y[0] * dp[2] / (fq[1] - dp[1]);
        let a = q * curv / (fq[0] - q * fq[1]);
        [dxi_de, dq, -a * y[2] * (1.0 - y[0] * y[2])]
    };
    let d1 = slope_at_one(flux);
    // With F'(1) = 0 the equation is singular at phi_D (a ~ 1/(phi - phi_D), w ~ phi - phi_D):
    // stop just short of it; w is linear there and is continued to w(phi_D) = 0.
    // For a triple zero (integrated in s = sqrt(phi - phi_D)) the states next to phi_D are
    // within O(s) of phi° = 1, where F'' = O(1 - phi°) is known to only ~1e-16/(1 - phi°)
    // relative: stop at s = TRIPLE_EF_END_S s_start, and continue w = c2 s^2 + c3 s^3 (its
    // expansion at s = 0, w ~ (1 - phi°)^2 ~ s^2) matched in value and slope there.
    let p_end = if d1 == 0.0 && flat_at_one {
        par.p(TRIPLE_EF_END_S * par.t(phi_ef_start))
    } else if d1 == 0.0 {
        phi_d + EF_END_OFFSET * (phi_ef_start - phi_d)
    } else {
        phi_d
    };
    let ef_name = if pinched {
        "shock HF (6.22)"
    } else {
        "shock EF (6.22)"
    };
    let bwd = par
        .integrate_until(ef_rhs, phi_ef_start, ef_start, p_end, &opts, |_, y| {
            d1 == 0.0 && 1.0 - y[1] < TRIPLE_MIN_GAP
        })
        .map_err(|source| Error::Ode {
            what: ef_name.into(),
            source,
        })?;
    let p_end = bwd.t_end();
    let (c2, c3) = if flat_at_one && d1 == 0.0 {
        let y = bwd.y_end();
        let se = par.t(p_end);
        let dw = ef_rhs(p_end, &y)[2] * 2.0 * se; // dw/ds
        (
            (3.0 * y[2] - se * dw) / (se * se),
            (se * dw - 2.0 * y[2]) / (se * se * se),
        )
    } else if d1 == 0.0 {
        // A double zero: w = c1 x + c2 x^2, x = phi - phi_D, matched in value and slope.
        let y = bwd.y_end();
        let x = p_end - phi_d;
        let dw = ef_rhs(p_end, &y)[2];
        ((2.0 * y[2] - x * dw) / x, (x * dw - y[2]) / (x * x))
    } else {
        (0.0, 0.0)
    };
    let w_ef = |p: f64| -> f64 {
        let p = p.clamp(phi_d, phi_ef_start);
        if p < p_end && flat_at_one {
            let s = par.t(p);
            (c2 + c3 * s) * s * s
        } else if p < p_end {
            let x = p - phi_d;
            (c2 + c3 * x) * x
        } else {
            bwd.eval(p)[2]
        }
    };
    let tangent_point = |p: f64, x_de: f64, q: f64, w: f64| -> Point {
        if w <= 0.0 {
            return far(1.0 - psi_a);
        }
        let x = 1.0 / w;
        let psi_de = psi_fan(flux, psi_a, sr, p, x_de);
        Point::new(x, psi_de - sr * flux.df(q) * (x - x_de))
    };
    let ef_point = |p: f64| -> Point {
        let [x_de, q, w] = bwd.eval(p.max(p_end));
        // The same value as w_ef(p), without a second dense evaluation where it is one.
        let w = if p.clamp(phi_d, phi_ef_start) < p_end {
            w_ef(p)
        } else {
            w
        };
        tangent_point(p, x_de, q, w)
    };
    // F on the phi = 1 characteristic tangent to DE at D.
    let pf = if d1 == 0.0 {
        far(1.0 - psi_a)
    } else {
        let xi_f = 1.0 / bwd.y_end()[2];
        Point::new(xi_f, pd.psi - sr * d1 * (xi_f - xi_d))
    };
    let de = par.curve(phi_d, phi_end_de, |p| Ok::<f64, Error>(fwd.eval(p)[0]))?;
    let ef = par.curve(phi_d, phi_ef_start, |p| Ok::<f64, Error>(w_ef(p)))?;
    let end_of_de = match &gh_part {
        Some((pg, _)) => *pg,
        None => {
            let [xi_e, _] = fwd.eval(phi_end_de);
            Point::new(xi_e, psi_fan(flux, psi_a, sr, phi_end_de, xi_e))
        }
    };
    let c_point = match &gh_part {
        Some((_, gh)) => Point::new(1.0 / gh.h_state[2], 1.0),
        None => pc,
    };
    let mut sol = assemble(
        if pinched {
            GradedRegime::NonConvexPinched
        } else {
            GradedRegime::NonConvexSemiShock
        },
        c_point,
        pf,
    );
    let mut waves = vec![
        straight(WaveName::AB.as_str(), WaveKind::FanEdge, pa, pb),
        straight(
            WaveName::AC.as_str(),
            WaveKind::SemiShock,
            pa,
            if pinched { end_of_de } else { pc },
        ),
        curve(WaveName::BD, wave_params(0.0, phi_d), &|p| {
            xi_bf(flux, psi_a, sr, p)
        }),
    ];
    if !pinched {
        waves.push(curve(WaveName::CE, wave_params(phi_c, phi_end_de), &|p| {
            cf_or_c(flux, psi_a, sr, p, phi_c, xi_c)
        }));
    }
    let de_params = wave_params(phi_d, phi_end_de);
    waves.push(Wave {
        name: WaveName::DE.as_str().into(),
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
    let work = GradedWork {
        de: fwd.stats(),
        ef: bwd.stats(),
        gh: gh_part.as_ref().map(|(_, gh)| gh.sol.stats()),
    };
    if let Some((pg, gh)) = gh_part {
        let gh_params = wave_params(phi_c, gh.phi_h);
        waves.push(Wave {
            name: WaveName::GH.as_str().into(),
            kind: WaveKind::Shock,
            path: gh_params
                .iter()
                .map(|&p| {
                    let [x_de, q, w] = gh.sol.eval(p);
                    tangent_point(p, x_de, q, w)
                })
                .collect(),
            phi: Some(gh_params),
        });
        let curve_gh = par.curve(gh.phi_h, phi_c, |p| Ok::<f64, Error>(gh.sol.eval(p)[2]))?;
        sol.pinched = Some(Box::new(PinchedParts {
            g: pg,
            h: c_point,
            phi_h: gh.phi_h,
            gh: curve_gh,
        }));
    } else {
        sol.e = Some(end_of_de);
        sol.phi_e = Some(phi_end_de);
    }
    let ef_params = wave_params(phi_ef_start, phi_d);
    waves.push(Wave {
        name: if pinched { WaveName::HF } else { WaveName::EF }
            .as_str()
            .into(),
        kind: WaveKind::Shock,
        path: ef_params.iter().map(|&p| ef_point(p)).collect(),
        phi: Some(ef_params),
    });
    let df_end = if pf.xi.is_finite() { pf } else { far(pd.psi) };
    waves.push(straight(
        WaveName::DF.as_str(),
        WaveKind::FanEdge,
        pd,
        df_end,
    ));
    waves.push(straight(
        WaveName::FG.as_str(),
        WaveKind::Shock,
        pf,
        far(1.0 - psi_a),
    ));
    sol.d = Some(pd);
    sol.de = Some(de);
    sol.ef = Some(ef);
    sol.waves = waves;
    Ok((sol, work))
}

/// The variable the DE, GH and EF/HF equations are integrated in: the DE parameter phi
/// itself, or, for a triple zero of F at 1 (F'(1) = F''(1) = 0), s = sqrt(phi - phi_D).
/// There the image point leaves phi_D° = 1 like sqrt(phi - phi_D) (F(phi°) = O((1 - phi°)^3)
/// against F(phi) - F(phi_D) = O(phi - phi_D) in (3.6)), so every state is a smooth
/// function of s but not of phi, and d(phi°)/d(phi) is unbounded at D: in phi the steps
/// shrink without end towards phi_D and the Chebyshev curves resolve xi only to ~1e-8.
/// With dphi = 2 s ds the right-hand sides are bounded and the curves smooth in s.
#[derive(Debug, Clone, Copy)]
struct Param {
    phi_d: f64,
    sqrt: bool,
}

impl Param {
    fn t(self, p: f64) -> f64 {
        if self.sqrt {
            (p - self.phi_d).max(0.0).sqrt()
        } else {
            p
        }
    }
    fn p(self, t: f64) -> f64 {
        if self.sqrt {
            self.phi_d + t * t
        } else {
            t
        }
    }
    /// Integrate `rhs` (d/dphi) from phi = p0 to p1 in this variable; `stop` as for
    /// [`integrate_until`], in phi.
    fn integrate_until<const N: usize>(
        self,
        rhs: impl Fn(f64, &[f64; N]) -> [f64; N],
        p0: f64,
        y0: [f64; N],
        p1: f64,
        opts: &OdeOptions,
        mut stop: impl FnMut(f64, &[f64; N]) -> bool,
    ) -> std::result::Result<PSol<N>, crate::ode::OdeError> {
        let sol = if self.sqrt {
            integrate_until(
                |t, y| rhs(self.p(t), y).map(|v| 2.0 * t * v),
                self.t(p0),
                y0,
                self.t(p1),
                opts,
                |t, y| stop(self.p(t), y),
            )?
        } else {
            integrate_until(rhs, p0, y0, p1, opts, stop)?
        };
        Ok(PSol { sol, par: self })
    }
    /// A curve of phi on [lo, hi], interpolated in this variable.
    fn curve(self, lo: f64, hi: f64, g: impl FnMut(f64) -> Result<f64>) -> Result<ChebCurve> {
        if self.sqrt {
            ChebCurve::from_fn_sqrt(self.phi_d, lo, hi, CURVE_DEGREE, g)
        } else {
            ChebCurve::from_fn(lo, hi, CURVE_DEGREE, g)
        }
    }
}

/// An ODE solution integrated in the variable of a [`Param`], evaluated in phi.
struct PSol<const N: usize> {
    sol: crate::ode::OdeSolution<N>,
    par: Param,
}

impl<const N: usize> PSol<N> {
    fn eval(&self, p: f64) -> [f64; N] {
        self.sol.eval(self.par.t(p))
    }
    fn t_end(&self) -> f64 {
        self.par.p(self.sol.t_end())
    }
    fn y_end(&self) -> [f64; N] {
        self.sol.y_end()
    }
    fn stats(&self) -> OdeStats {
        self.sol.stats()
    }
}

/// The shock GH of the pinched structure, integrated from G.
struct ShockGh {
    /// [xi_DE, phi°, 1/xi_GH] against the DE parameter, from phi_C down to phi_H (or a
    /// little further).
    sol: PSol<3>,
    /// The DE parameter of the characteristic through H.
    phi_h: f64,
    /// The state at H.
    h_state: [f64; 3],
}

/// GH: the jump (4.9) between the non-centred fan below (phi_- = phi°) and phi_+ = 1 above,
/// dpsi/dxi = S_r F(phi°)/(1 - phi°), on the characteristic (6.19) tangent to DE at phi.
/// Differentiating (6.19) along the shock as for (6.20)-(6.22) gives
///
/// d/dphi° [(F(phi°) + (1 - phi°) F'(phi°)) xi_GH] = (1 - phi°) d/dphi° (psi_DE/S_r + F'(phi°) xi_DE),
///
/// the analogue of (6.22) with the roles of 0 and 1 exchanged; expanded like EF,
/// dxi_GH/dphi = b (xi_GH - xi_DE), b = -(1 - phi°) F''(phi°) (dphi°/dphi) / (F(phi°) +
/// (1 - phi°) F'(phi°)), integrated in w = 1/xi_GH from G (w = 1/xi_G, xi_GH = xi_DE) with
/// decreasing phi until psi_GH = 1 (H). F + (1 - phi) F' < 0 on (phi_inf, 1) (it is 0 at 1
/// and increasing there), so b is finite until phi° = 1, i.e. phi = phi_D.
fn shock_gh<F: Flux + ?Sized>(
    flux: &F,
    psi_a: f64,
    sr: f64,
    par: Param,
    phi_c: f64,
    [xi_g, image_g]: [f64; 2],
    opts: &OdeOptions,
) -> Result<ShockGh> {
    let phi_d = par.phi_d;
    let rhs = |p: f64, y: &[f64; 3]| {
        let q = y[1];
        let dp = flux.eval2(p);
        let (fq, dq, curv) = image_slope(flux, p, dp[1], q);
        let dxi_de = y[0] * dp[2] / (fq[1] - dp[1]);
        let k = k_gh(flux, q, fq);
        let b = -(1.0 - q) * curv / k;
        [dxi_de, dq, -b * y[2] * (1.0 - y[0] * y[2])]
    };
    let psi_gh = |p: f64, y: &[f64; 3]| {
        let x = 1.0 / y[2];
        psi_fan(flux, psi_a, sr, p, y[0]) - sr * flux.df(y[1]) * (x - y[0])
    };
    // phi° -> 1 at phi_D, where GH's equation is singular (xi_GH ~ (phi - phi_D)^-2): the
    // surface is reached before; stop the search that close to it.
    let p_end = phi_d + GH_END_OFFSET * (phi_c - phi_d);
    let sol = par
        .integrate_until(
            rhs,
            phi_c,
            [xi_g, image_g, 1.0 / xi_g],
            p_end,
            opts,
            |p, y| psi_gh(p, y) >= 1.0 || (par.sqrt && 1.0 - y[1] < TRIPLE_MIN_GAP),
        )
        .map_err(|source| Error::Ode {
            what: "shock GH".into(),
            source,
        })?;
    let t_stop = sol.t_end();
    if psi_gh(t_stop, &sol.y_end()) < 1.0 {
        return Err(Error::NotCovered {
            flux: flux.name(),
            structure: Structure::GhMissesSurface,
            psi_a,
            psi_a_min: None,
        });
    }
    let phi_h = brent("H: GH reaches the surface", t_stop, phi_c, |p| {
        psi_gh(p, &sol.eval(p)) - 1.0
    })?;
    let h_state = sol.eval(phi_h);
    Ok(ShockGh {
        sol,
        phi_h,
        h_state,
    })
}

/// K(u) = F(u) + (1 - u) F'(u) of (GH), given `[F, F', F'']` at u. Near u = 1 both terms
/// are O(1 - u) (or O((1 - u)^2) for F'(1) = 0) while K is O((1 - u)^2) (O((1 - u)^3)):
/// the cancellation leaves K with a relative error ~ 1e-16/(1 - u), which near phi_D
/// becomes noise the GH integration cannot meet its tolerance through. There K comes from
/// its integral form K(u) = -(1 - u)^2 integral_0^1 t F''(1 - (1 - u) t) dt (K(1) = 0,
/// K' = (1 - u) F''), by 8-point Gauss-Legendre, exact for F'' of degree 14.
fn k_gh<F: Flux + ?Sized>(flux: &F, u: f64, fu: [f64; 3]) -> f64 {
    let e = 1.0 - u;
    if e >= K_GH_INTEGRAL_BELOW {
        return fu[0] + e * fu[1];
    }
    let integral: f64 = crate::analysis::GAUSS_8_UNIT
        .iter()
        .map(|(t, w)| w * t * flux.d2f(1.0 - e * t))
        .sum();
    -e * e * integral
}

/// Below this distance of phi° from 1, K of (GH) comes from its integral form (see `k_gh`):
/// there the direct form has lost two or more digits.
const K_GH_INTEGRAL_BELOW: f64 = 1e-2;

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{analyse, load_flux};

    /// Accepted-step bands (inclusive) of each integration of one case.
    struct Bands {
        name: &'static str,
        psi_a: f64,
        de: (usize, usize),
        ef: (usize, usize),
        gh: (usize, usize),
    }

    /// Accepted steps of each integration, with the RON cubic at gamma = 0.9 and S_r = 0.5
    /// (measured: regime (c) at psi_A = 0.5 DE 17, EF 18; pinched at psi_A = 0.03 DE 42,
    /// GH 30, HF 16; no more than one rejection anywhere), as bands of about +-15 %: a
    /// regression of the step-size control, of the initial step or of the event that stops
    /// DE at E moves a count out of its band.
    const STEP_BANDS: [Bands; 2] = [
        Bands {
            name: "regime (c)",
            psi_a: 0.5,
            de: (15, 20),
            ef: (15, 21),
            gh: (0, 0),
        },
        Bands {
            name: "pinched",
            psi_a: 0.03,
            de: (36, 48),
            ef: (14, 19),
            gh: (26, 35),
        },
    ];
    /// Right-hand sides per integration: 1 initial + 1 for the initial-step heuristic + 15
    /// per accepted step (12 stages, 3 dense-output stages, the FSAL stage starting the
    /// next) + 11 per rejected attempt.
    fn rhs_count(s: OdeStats) -> usize {
        2 + 15 * s.steps + 11 * s.rejected
    }

    #[test]
    fn work_is_pinned_on_reference_cases() {
        let flux = load_flux("cubic", &["gamma=0.9".to_string()]).unwrap();
        let a = analyse(&flux).unwrap();
        for Bands {
            name,
            psi_a,
            de,
            ef,
            gh,
        } in STEP_BANDS
        {
            let (sol, work) = solve_graded_counted(&flux, &a, psi_a, 0.5).unwrap();
            println!("{name}: {work:?}");
            let in_band = |s: OdeStats, (lo, hi): (usize, usize)| (lo..=hi).contains(&s.steps);
            assert!(
                in_band(work.de, de),
                "{name}: DE {:?} outside {de:?}",
                work.de
            );
            assert!(
                in_band(work.ef, ef),
                "{name}: EF/HF {:?} outside {ef:?}",
                work.ef
            );
            let gh_stats = work.gh.unwrap_or_default();
            assert!(
                in_band(gh_stats, gh),
                "{name}: GH {gh_stats:?} outside {gh:?}"
            );
            assert_eq!(
                work.gh.is_some(),
                sol.regime == GradedRegime::NonConvexPinched
            );
            for s in [work.de, work.ef, gh_stats] {
                assert!(s.rejected <= 2, "{name}: {s:?}");
                if s.steps > 0 {
                    assert_eq!(s.evaluations, rhs_count(s), "{name}: {s:?}");
                }
            }
        }
        // Regime (c) stops DE at the first step past E: fewer than half the steps of the
        // pinched case, whose DE runs to phi_C.
        let (_, c) = solve_graded_counted(&flux, &a, 0.5, 0.5).unwrap();
        let (_, p) = solve_graded_counted(&flux, &a, 0.03, 0.5).unwrap();
        assert!(2 * c.de.steps < p.de.steps, "{c:?} vs {p:?}");
    }

    #[test]
    fn regimes_a_and_b_integrate_nothing() {
        for (gamma, psi_a) in [(0.35, 0.5), (0.65, 0.5)] {
            let flux = load_flux("cubic", &[format!("gamma={gamma}")]).unwrap();
            let a = analyse(&flux).unwrap();
            let (sol, work) = solve_graded_counted(&flux, &a, psi_a, 0.5).unwrap();
            assert!(!sol.regime.has_non_centred_fan());
            assert_eq!(work, GradedWork::default());
        }
    }
}
