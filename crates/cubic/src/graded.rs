//! The normally graded inflow problem, section 6, in closed form for the cubic (3.4):
//! phi(0, psi) = 1 for psi >= psi_A, 0 below (6.1).
//!
//! Notation: A = A_g, g = gamma, w(phi) = 3 g phi - (1 + g) (negative below phi_inf),
//! G-(phi) = F - phi F' = A phi^2 (1 + g - 2 g phi), G+(phi) = F + (1 - phi) F' =
//! A (1 - phi)^2 (1 - 2 g phi). Then
//! - B (6.3) = (psi_A/(S_r A), 0); C (6.4) = ((1 - psi_A)/(S_r A (1 - g)), 1) for a convex
//!   flux, (6.13) = (4 g (1 - psi_A)/(S_r A), 1) otherwise;
//! - CF/CE (6.6): xi = (1 - psi_A)/(S_r G-(phi)); BF/BD (6.8): xi = psi_A/(S_r G+(phi));
//!   both with psi = psi_A - S_r F'(phi) xi on the fan characteristic (6.2);
//! - phi_F (6.9): psi_A G-(phi) = (1 - psi_A) G+(phi), a cubic in phi ([`phi_f`]);
//! - D (6.14), the semi-shock DE (6.18), E (DE meets CE), the shock EF (6.24)-(6.25).

use segflux_generic::seam::{brent, newton_bracketed};
use segflux_generic::seam::{wave_params, CURVE_DEGREE};
use segflux_generic::seam::{PinchedParts, WaveName};
use segflux_generic::{ChebCurve, GradedRegime, GradedSolution, Point, Wave, WaveKind};

use crate::analysis::{df_unit, g_minus, g_plus, image_unchecked, phi_c, phi_d, phi_inf, scale};
use crate::error::{check_gamma, check_open_unit, check_sr, Error, Result};

/// psi_A on the boundary between regimes (b) and (c) of figure 11, (6.26):
///
/// psi_A = (2g - 1)^3 / ((2g - 1)^3 + (1 - g)^2 (3g - 1))
///       = (8g^3 - 12g^2 + 6g - 1)/(11g^3 - 19g^2 + 11g - 2),
///
/// for gamma in (1/2, 1]; regime (c) is psi_A below it. 0 for gamma <= 1/2 (no regime c).
///
/// Derivation (checked in the tests): the structure changes when phi_F = phi_D (section
/// 6.2). Putting phi = phi_D = (1 - g)/g in (6.9) gives (1 - psi_A)/psi_A =
/// (1 - g)^2 (3g - 1)/(2g - 1)^3, i.e. the formula above. The paper's route, psi_F = 1 - psi_A
/// of (6.10) equal to psi_D of (6.14), gives the same: psi_D = psi_A (1 - g)^2 (3g - 1) /
/// (2g - 1)^3 = 1 - psi_A. The printed polynomial (6.26) is correct; it is evaluated here in
/// the factored form, which has no cancellation near g = 1/2.
pub fn graded_boundary(gamma: f64) -> f64 {
    if gamma <= 0.5 {
        return 0.0;
    }
    let m = 2.0 * gamma - 1.0;
    let m3 = m * m * m;
    let n = 1.0 - gamma;
    m3 / (m3 + n * n * (3.0 * gamma - 1.0))
}

/// The smallest psi_A for which the paper's structure (c) exists, for gamma in (1/2, 1]
/// (0 for gamma <= 1/2): psi_A* = k/(1 + k), k = 2^(-10/3) (2g - 1)^3 / g.
///
/// Not in the paper. The semi-shock DE climbs through the centred fan towards phi_C; (c)
/// needs it to meet the shock CE, i.e. to reach the phi_C characteristic no earlier than C
/// does: xi_DE(phi_C) >= xi_C. With w(phi_C) = -(2g - 1)/2, (6.18) gives
/// xi_DE(phi_C) = psi_A g^2 2^(16/3)/(S_r A (2g - 1)^3), and (6.13) xi_C = 4 g (1 - psi_A)/(S_r A);
/// equality is psi_A/(1 - psi_A) = 2^(-10/3) (2g - 1)^3/g. Below it DE runs into the
/// semi-shock AC first, a structure that section 6.2 does not construct; [`solve_graded`]
/// returns the pinched structure there ([`GradedRegime::NonConvexPinched`]). psi_A* rises from 0 at gamma = 1/2 to
/// 0.0902 at gamma = 1 (0.0534 at gamma = 0.9), always below the (b)/(c) boundary (6.26).
pub fn graded_lower_limit(gamma: f64) -> f64 {
    if gamma <= 0.5 {
        return 0.0;
    }
    let m = 2.0 * gamma - 1.0;
    let k = 2f64.powf(-10.0 / 3.0) * m * m * m / gamma;
    k / (1.0 + k)
}

/// The structure of the graded solution, figure 11: (a) convex for gamma <= 1/2;
/// for gamma > 1/2, (b) non-convex if psi_A >= [`graded_boundary`] (phi_F <= phi_D),
/// (c) non-convex with a semi-shock if psi_A is below it (phi_F > phi_D) down to
/// [`graded_lower_limit`], and the pinched structure below that. On the boundary
/// the two coincide (D = E = F).
pub fn graded_regime(gamma: f64, psi_a: f64) -> GradedRegime {
    if gamma <= 0.5 {
        GradedRegime::Convex
    } else if psi_a >= graded_boundary(gamma) {
        GradedRegime::NonConvex
    } else if psi_a >= graded_lower_limit(gamma) {
        GradedRegime::NonConvexSemiShock
    } else {
        GradedRegime::NonConvexPinched
    }
}

/// The top of the centred fan at A: 1 for a convex flux, phi_C = 1/(2 g) (3.8) otherwise.
fn phi_top(gamma: f64) -> f64 {
    phi_c(gamma).unwrap_or(1.0)
}

/// The polynomial form of (6.9), P(phi) = psi_A G-(phi)/A - (1 - psi_A) G+(phi)/A, with its
/// derivative. Expanded, P = c3 phi^3 + c2 phi^2 + c1 phi + c0 with
/// c3 = 2g (1 - 2 psi_A), c2 = (2 + 5g) psi_A - (1 + 4g), c1 = 2 (1 + g)(1 - psi_A),
/// c0 = -(1 - psi_A) ([`phi_f_coefficients`]).
fn phi_f_residual(gamma: f64, psi_a: f64, phi: f64) -> (f64, f64) {
    let g = gamma;
    let p = psi_a * g_minus(g, phi) - (1.0 - psi_a) * g_plus(g, phi);
    // d(G-)/dphi = -phi F''/A, d(G+)/dphi = (1 - phi) F''/A, F''/A = 6 g phi - 2 (1 + g).
    let d2 = 6.0 * g * phi - 2.0 * (1.0 + g);
    let dp = -d2 * (psi_a * phi + (1.0 - psi_a) * (1.0 - phi));
    (p, dp)
}

/// The coefficients [c0, c1, c2, c3] of the cubic (6.9) in phi_F (see [`phi_f`]).
fn phi_f_coefficients(gamma: f64, psi_a: f64) -> [f64; 4] {
    let g = gamma;
    let q = 1.0 - psi_a;
    [
        -q,
        2.0 * (1.0 + g) * q,
        (2.0 + 5.0 * g) * psi_a - (1.0 + 4.0 * g),
        2.0 * g * (1.0 - 2.0 * psi_a),
    ]
}

/// Real roots of the monic cubic x^3 + a2 x^2 + a1 x + a0, by Cardano's formula (one real
/// root) or the trigonometric form (three real roots), unpolished.
fn monic_cubic_roots(a2: f64, a1: f64, a0: f64) -> Vec<f64> {
    let shift = -a2 / 3.0;
    let p = a1 - a2 * a2 / 3.0;
    let q = (2.0 * a2 * a2 * a2 - 9.0 * a2 * a1) / 27.0 + a0;
    let disc = 0.25 * q * q + p * p * p / 27.0;
    if disc > 0.0 {
        // One real root; the larger of the two cube-root terms computed first, the other
        // from u v = -p/3, to avoid cancellation.
        let s = disc.sqrt();
        let u = (-0.5 * q - q.signum() * s).cbrt();
        let t = if u == 0.0 { 0.0 } else { u - p / (3.0 * u) };
        vec![t + shift]
    } else if p == 0.0 {
        vec![shift]
    } else {
        let r = 2.0 * (-p / 3.0).sqrt();
        let c = (1.5 * q / p * (-3.0 / p).sqrt()).clamp(-1.0, 1.0);
        let theta = c.acos() / 3.0;
        (0..3)
            .map(|k| r * (theta - 2.0 * std::f64::consts::PI * k as f64 / 3.0).cos() + shift)
            .collect()
    }
}

/// Real roots of c3 x^3 + c2 x^2 + c1 x + c0 with c3 or c0 nonzero. If |c3| < |c0| the
/// reversed polynomial (in u = 1/x) is solved instead, so that a vanishing leading
/// coefficient (psi_A = 1/2, gamma -> 0: the near-quadratic cases) sends one root of x to
/// infinity harmlessly (u -> 0) instead of ruining the others.
fn real_cubic_roots([c0, c1, c2, c3]: [f64; 4]) -> Vec<f64> {
    if c3.abs() >= c0.abs() {
        monic_cubic_roots(c2 / c3, c1 / c3, c0 / c3)
    } else {
        monic_cubic_roots(c1 / c0, c2 / c0, c3 / c0)
            .into_iter()
            .filter(|&u| u != 0.0)
            .map(|u| 1.0 / u)
            .collect()
    }
}

/// Newton iterations after the closed form: each doubles the correct digits, and the
/// closed form is already within a few ulps times the conditioning.
const PHI_F_NEWTON_STEPS: usize = 4;

/// phi_F, the fan characteristic through F, (6.9): the root in (0, phi_top) of
///
/// (1 - psi_A)/psi_A = phi^2 (1 + g - 2 g phi) / ((1 - phi)^2 (1 - 2 g phi)),
///
/// i.e. of the cubic P(phi) = c3 phi^3 + c2 phi^2 + c1 phi + c0 with c3 = 2g (1 - 2 psi_A),
/// c2 = (2 + 5g) psi_A - (1 + 4g), c1 = 2 (1 + g)(1 - psi_A) and c0 = -(1 - psi_A).
///
/// The right side of (6.9) increases strictly from 0 to +inf on [0, phi_top), where
/// phi_top is 1 or phi_C, so the root there is unique and simple. It is found in closed form
/// (Cardano or the trigonometric form; the reversed polynomial in 1/phi when |c3| < |c0|, so
/// that the near-quadratic cases psi_A -> 1/2 and gamma -> 0 lose nothing) and polished by
/// Newton on the factored residual. Should the closed form give no root in the bracket (a
/// guard; never seen), safeguarded Newton on [0, phi_top] is used instead.
///
/// Defined for every gamma (in regime c, phi_F > phi_D is not a point of the solution, but
/// it still decides the regime). Special cases: psi_A = 1/2 gives phi_F = phi_max (F' = 0);
/// gamma = 0 gives sqrt(1 - psi_A)/(sqrt(1 - psi_A) + sqrt(psi_A)).
pub fn phi_f(gamma: f64, psi_a: f64) -> Result<f64> {
    check_gamma(gamma)?;
    check_open_unit("psi_a", psi_a)?;
    let top = phi_top(gamma);
    let roots = real_cubic_roots(phi_f_coefficients(gamma, psi_a));
    let margin = 1e-6 * top;
    let candidate = roots
        .into_iter()
        .filter(|x| x.is_finite() && *x > -margin && *x < top + margin)
        .min_by(|a, b| {
            phi_f_residual(gamma, psi_a, *a)
                .0
                .abs()
                .total_cmp(&phi_f_residual(gamma, psi_a, *b).0.abs())
        });
    if let Some(mut x) = candidate {
        x = x.clamp(0.0, top);
        for _ in 0..PHI_F_NEWTON_STEPS {
            let (p, dp) = phi_f_residual(gamma, psi_a, x);
            if dp == 0.0 {
                break;
            }
            let next = x - p / dp;
            if !(next > 0.0 && next < top) {
                break;
            }
            x = next;
        }
        let (p, dp) = phi_f_residual(gamma, psi_a, x);
        // Accept if the last Newton correction is at rounding level.
        if x > 0.0 && x < top && (dp != 0.0) && (p / dp).abs() <= 16.0 * f64::EPSILON * x {
            return Ok(x);
        }
    }
    Ok(newton_bracketed("phi_F (6.9)", 0.0, top, |x| {
        phi_f_residual(gamma, psi_a, x)
    })?)
}

/// The ratio xi_C/xi_B of the distances at which the first large particle reaches the
/// surface and the first small particle the base: (6.28), (1 - psi_A)/(psi_A (1 - g)), for
/// a convex flux (gamma <= 1/2); (6.29), 4 g (1 - psi_A)/psi_A, otherwise. Both give 2
/// (1 - psi_A)/psi_A at gamma = 1/2; gamma = 0 gives (6.27).
pub fn ratio_xi_c_xi_b(gamma: f64, psi_a: f64) -> f64 {
    let r = (1.0 - psi_a) / psi_a;
    if gamma <= 0.5 {
        r / (1.0 - gamma)
    } else {
        4.0 * gamma * r
    }
}

/// gamma from a measured normalised ratio rho = (xi_C/xi_B)/((1 - psi_A)/psi_A), section 6.3:
/// the inverse of (6.28), gamma = 1 - 1/rho, for rho in [1, 2], and of (6.29), gamma = rho/4,
/// for rho in (2, 4]. The paper's rho = 1.86 (6.31) gives gamma = 0.4624 ~ 0.46 (6.32).
///
/// Note on the paper: (6.31) uses psi_A = 0.374 as the image of z_A = 0.7 under the
/// exponential profile (6.30) with beta = 3.3, but (6.30) gives psi_A = 0.3475 there
/// ([`crate::velocity::exponential_psi`]); with that psi_A the quoted xi_B = 0.17 and
/// xi_C = 0.53 give rho = 1.66 and gamma = 0.40. (beta ~ 3.0 would give 0.374.)
pub fn gamma_from_ratio(normalised_ratio: f64) -> Result<f64> {
    let rho = normalised_ratio;
    if (1.0..=2.0).contains(&rho) {
        Ok(1.0 - 1.0 / rho)
    } else if rho > 2.0 && rho <= 4.0 {
        Ok(rho / 4.0)
    } else {
        Err(Error::RatioOutOfRange { ratio: rho })
    }
}

/// The closed-form pieces of the graded solution for one (gamma, psi_A, S_r).
struct Graded {
    g: f64,
    psi_a: f64,
    sr: f64,
    a: f64,
}

impl Graded {
    /// psi on the centred-fan characteristic phi from A, (6.2).
    fn fan_psi(&self, phi: f64, xi: f64) -> f64 {
        self.psi_a - self.sr * self.a * df_unit(self.g, phi) * xi
    }
    /// xi on CF/CE, (6.6); +inf where G- = 0.
    fn xi_cf(&self, phi: f64) -> f64 {
        (1.0 - self.psi_a) / (self.sr * self.a * g_minus(self.g, phi))
    }
    /// xi on BF/BD, (6.8).
    fn xi_bf(&self, phi: f64) -> f64 {
        self.psi_a / (self.sr * self.a * g_plus(self.g, phi))
    }
    /// The point of the fan characteristic phi at xi.
    fn on_fan(&self, phi: f64, xi: f64) -> Point {
        Point::new(xi, self.fan_psi(phi, xi))
    }
    /// xi on the semi-shock DE, (6.18):
    /// xi_DE = (psi_A g^2/(S_r A)) (256/((2g - 1) w^8))^(1/3), w = 3 g phi - (1 + g).
    fn xi_de(&self, phi: f64) -> f64 {
        let g = self.g;
        let w = 3.0 * g * phi - (1.0 + g);
        let w2 = w * w;
        self.psi_a * g * g / (self.sr * self.a)
            * (256.0 / ((2.0 * g - 1.0) * w2 * w2 * w2 * w2)).cbrt()
    }
    /// g_1 of (6.25a): (A/(4g)) u (1 + g - g u)^2 = G-(u°), the EF denominator.
    fn g1(&self, u: f64) -> f64 {
        let s = 1.0 + self.g - self.g * u;
        self.a / (4.0 * self.g) * u * s * s
    }
    /// g_2 of (6.25b): (psi_A g/S_r) (4/(2g - 1))^(1/3) u (3 g u - (1 + g))^(-2/3), with the
    /// power of the negative base read as the real value (w^2)^(-1/3) > 0.
    fn g2(&self, u: f64) -> f64 {
        self.g2_factor(u) * u
    }
    /// (psi_A g/S_r) (4/(2g - 1))^(1/3) (w^2)^(-1/3), the common factor of g_2 and h_2.
    fn g2_factor(&self, u: f64) -> f64 {
        let g = self.g;
        let w = 3.0 * g * u - (1.0 + g);
        self.psi_a * g / self.sr * (4.0 / (2.0 * g - 1.0)).cbrt() / (w * w).cbrt()
    }
    /// h_1(u) = K(u°) = F(u°) + (1 - u°) F'(u°) = A G+(u°) in the DE parameter u:
    /// -(A/(4g)) (1 - u) (g u - (1 - g))^2, the GH denominator (zero at u = phi_D, u° = 1).
    fn h1(&self, u: f64) -> f64 {
        let g = self.g;
        let t = g * u - (1.0 - g);
        -self.a / (4.0 * g) * (1.0 - u) * t * t
    }
    /// h_2(u) = (psi_A g/S_r) (4/(2g - 1))^(1/3) (1 - u) (w^2)^(-1/3), the GH analogue of g_2.
    fn h2(&self, u: f64) -> f64 {
        self.g2_factor(u) * (1.0 - u)
    }
    /// xi on GH from G: (h_1(phi_C) xi_G + h_2(phi_C) - h_2(u))/h_1(u).
    fn xi_gh(&self, xi_g: f64, u: f64) -> f64 {
        let uc = 0.5 / self.g;
        (self.h1(uc) * xi_g + self.h2(uc) - self.h2(u)) / self.h1(u)
    }
    /// psi at `xi` on the non-centred-fan characteristic tangent to DE at u, (6.19).
    fn lens_psi(&self, u: f64, xi: f64) -> f64 {
        let x_de = self.xi_de(u);
        let image = image_unchecked(self.g, u);
        self.fan_psi(u, x_de) - self.sr * self.a * df_unit(self.g, image) * (xi - x_de)
    }

    /// The pinched structure below [`graded_lower_limit`] (see `segflux_generic::graded`).
    ///
    /// - G = DE (6.18) at phi_C = 1/(2g).
    /// - GH: d/du° [K(u°) xi] = (1 - u°) d/du° (psi_DE/S_r + F'(u°) xi_DE) with
    ///   K(u°) = h_1(u). By (6.17) psi_DE/S_r + F'(u°) xi_DE = psi_A/S_r - g_2(u)/u, and
    ///   u° = (k - u)/2 (3.7); integrating by parts as for (6.24), the constant drops out and
    ///   (1 - u°) (-g_2/u) - (1/2) integral of g_2/u du collapses to -h_2(u), so
    ///   xi_GH(u) = (h_1(phi_C) xi_G + h_2(phi_C) - h_2(u))/h_1(u), u from phi_C down to phi_H.
    /// - H: psi_GH(phi_H) = 1 (Brent; psi_GH increases as u decreases and grows without
    ///   bound as u -> phi_D, where h_1 -> 0).
    /// - HF: (6.24) from H instead of E, xi = (g_1(phi_H) xi_H + g_2(u) - g_2(phi_H))/g_1(u).
    /// - F = HF at phi_D, on DF.
    fn pinched(
        &self,
        pa: Point,
        pb: Point,
        pd: Point,
        mut waves: Vec<Wave>,
        inflections: Vec<f64>,
    ) -> Result<GradedSolution> {
        let (gamma, psi_a, sr) = (self.g, self.psi_a, self.sr);
        let far = |psi: f64| Point::new(f64::INFINITY, psi);
        let pd_phi = phi_d(gamma).expect("pinched structure is non-convex");
        let top = phi_top(gamma);
        let xi_g = self.xi_de(top);
        let pg = self.on_fan(top, xi_g);
        // AC ends at G.
        if let Some(ac) = waves.iter_mut().find(|w| w.is(WaveName::AC)) {
            ac.path[1] = pg;
        }
        let psi_gh = |u: f64| self.lens_psi(u, self.xi_gh(xi_g, u)) - 1.0;
        let lo = pd_phi + PINCH_SEARCH_OFFSET * (top - pd_phi);
        let ph_phi = if psi_gh(top) >= 0.0 {
            top // at graded_lower_limit up to rounding: G = H = C
        } else {
            brent("H: GH reaches the surface", lo, top, psi_gh)?
        };
        let xi_h = self.xi_gh(xi_g, ph_phi);
        let ph = Point::new(xi_h, 1.0);
        let (g1_h, g2_h) = (self.g1(ph_phi), self.g2(ph_phi));
        let xi_hf = |p: f64| (g1_h * xi_h + self.g2(p) - g2_h) / self.g1(p);
        let hf_point = |p: f64| {
            if self.g1(p) <= 0.0 {
                return far(1.0 - psi_a); // gamma = 1 at phi_D = 0: F at infinity
            }
            let x = xi_hf(p);
            Point::new(x, self.lens_psi(p, x))
        };
        let pf = hf_point(pd_phi);
        let params = |a: f64, b: f64| segflux_generic::seam::wave_params(a, b);
        let curve = |name: WaveName, kind, ps: Vec<f64>, point: &dyn Fn(f64) -> Point| Wave {
            name: name.as_str().into(),
            kind,
            path: ps.iter().map(|&p| point(p)).collect(),
            phi: Some(ps),
        };
        waves.push(curve(
            WaveName::BD,
            WaveKind::Shock,
            params(0.0, pd_phi),
            &|p| self.on_fan(p, self.xi_bf(p)),
        ));
        waves.push(curve(
            WaveName::DE,
            WaveKind::SemiShock,
            params(pd_phi, top),
            &|p| self.on_fan(p, self.xi_de(p)),
        ));
        waves.push(curve(
            WaveName::GH,
            WaveKind::Shock,
            params(top, ph_phi),
            &|p| {
                let x = self.xi_gh(xi_g, p);
                Point::new(x, self.lens_psi(p, x))
            },
        ));
        waves.push(curve(
            WaveName::HF,
            WaveKind::Shock,
            params(ph_phi, pd_phi),
            &hf_point,
        ));
        let df_end = if pf.xi.is_finite() { pf } else { far(pd.psi) };
        waves.push(Wave {
            name: WaveName::DF.as_str().into(),
            kind: WaveKind::FanEdge,
            path: vec![pd, df_end],
            phi: None,
        });
        waves.push(Wave {
            name: WaveName::FG.as_str().into(),
            kind: WaveKind::Shock,
            path: vec![pf, far(1.0 - psi_a)],
            phi: None,
        });
        let mut sol = GradedSolution::assemble(
            psi_a,
            sr,
            GradedRegime::NonConvexPinched,
            top,
            Some(pd_phi),
            phi_inf(gamma),
            inflections,
            [pa, pb, ph, pf],
        );
        sol.d = Some(pd);
        sol.de = Some(ChebCurve::from_fn(pd_phi, top, CURVE_DEGREE, |p| {
            Ok::<f64, Error>(self.xi_de(p))
        })?);
        // Stored as 1/xi (the generic crate's convention): 0 where F is at infinity.
        sol.ef = Some(ChebCurve::from_fn(pd_phi, ph_phi, CURVE_DEGREE, |p| {
            Ok::<f64, Error>(if self.g1(p) <= 0.0 {
                0.0
            } else {
                1.0 / xi_hf(p)
            })
        })?);
        sol.pinched = Some(Box::new(PinchedParts {
            g: pg,
            h: ph,
            phi_h: ph_phi,
            gh: ChebCurve::from_fn(ph_phi, top, CURVE_DEGREE, |p| {
                Ok::<f64, Error>(1.0 / self.xi_gh(xi_g, p))
            })?,
        }));
        sol.waves = waves;
        Ok(sol)
    }
}

/// The search for H on GH starts this fraction of [phi_D, phi_C] above phi_D, where h_1 = 0;
/// psi_GH there is O(1/offset) >> 1, so the bracket always holds.
const PINCH_SEARCH_OFFSET: f64 = 1e-6;

/// The exact solution of the normally graded inflow problem, section 6, for the cubic
/// (3.4) with asymmetry `gamma`, initial discontinuity height `psi_a` and segregation number
/// `sr`. Key points, waves and curves follow the conventions of
/// [`segflux_generic::GradedSolution`]; the waves, in order:
/// - (a) convex: AB (the phi = 0 fan edge), AC (the phi = 1 fan edge), BF ((6.8), phi from
///   0 to phi_F), CF ((6.6), phi from 1 to phi_F), FG;
/// - (b) non-convex: AB, AC (semi-shock (6.12)), BF (phi 0 -> phi_F), CF (phi_C -> phi_F), FG;
/// - (c) non-convex with a semi-shock: AB, AC, BD ((6.8), 0 -> phi_D), CE ((6.6),
///   phi_C -> phi_E), DE (semi-shock (6.18), phi_D -> phi_E), EF ((6.24), DE parameter
///   phi_E -> phi_D), DF (the phi = 1 characteristic tangent at D), FG.
///
/// Regime (c) in detail:
/// - D = (xi_BD(phi_D), psi on the phi_D characteristic), (6.14).
/// - DE: integrating (6.15) with (6.17), d ln xi/d phi = -8g/w, gives
///   xi = xi_D |w_D/w|^(8/3), w_D = -2 (2g - 1), which is (6.18) exactly (w^8 = |w|^8).
/// - E: phi_E in (phi_D, phi_C) solves xi_DE(phi) = xi_CE(phi) (both lie on the centred-fan
///   characteristic phi there); xi_DE increases and xi_CE decreases in phi, so the root is
///   unique. Solved (Brent) as xi_DE G- - (1 - psi_A)/(S_r A) = 0, finite at phi_D = 0.
/// - EF: along EF, d(G-(phi°) xi)/d phi = xi_DE d(G-(phi°))/d phi (this is (6.22)); with
///   G-(phi°(phi)) = g_1(phi) and g_2 an antiderivative of xi_DE g_1', integration from E
///   gives (6.24). The printed (6.24)-(6.25) are correct, reading (3 g u - (1 + g))^(-2/3)
///   as the positive real (w^2)^(-1/3) (w < 0 on the range); a principal complex power or
///   `powf` of the negative base would give NaN. (6.17) as printed omits the factor A_g:
///   F'(phi°) - F'(phi) = -(A_g/(4g)) w^2; the conclusion -3/4 F'' holds with it.
/// - F = EF at phi = phi_D; psi_F = 1 - psi_A follows (mass conservation; tested).
///
/// gamma = 1: phi_D = 0, so D = B and g_1(phi_D) = 0: F is at infinity,
/// (+inf, 1 - psi_A), the last EF sample too, and DF (the horizontal phi = 1
/// characteristic psi = 0) ends at (+inf, 0). The curve `ef` holds 1/xi_EF (the generic
/// crate's convention), which is 0 at phi_D and smooth for every gamma: xi_EF itself has a
/// pole at (or, for gamma < 1, just outside) phi_D that no polynomial interpolant holds.
///
/// Below [`graded_lower_limit`] the pinched structure (not in the paper): AB, AC (A -> G),
/// BD, DE (phi_D -> phi_C), GH, HF, DF, FG; see `Graded::pinched` for its closed forms.
///
/// Errors: gamma outside [0, 1], psi_A not strictly inside (0, 1), S_r not positive.
pub fn solve_graded(gamma: f64, psi_a: f64, sr: f64) -> Result<GradedSolution> {
    let mut sol = construct(gamma, psi_a, sr)?;
    sol.fingerprint = Some(segflux_generic::FluxFingerprint::of(
        &crate::Cubic { gamma },
        crate::analysis::phi_max(gamma),
    ));
    Ok(sol)
}

/// [`solve_graded`] before it records the fingerprint of its flux.
fn construct(gamma: f64, psi_a: f64, sr: f64) -> Result<GradedSolution> {
    check_gamma(gamma)?;
    check_open_unit("psi_a", psi_a)?;
    check_sr(sr)?;
    let s = Graded {
        g: gamma,
        psi_a,
        sr,
        a: scale(gamma),
    };
    let regime = graded_regime(gamma, psi_a);
    let top = phi_top(gamma);
    let pa = Point::new(0.0, psi_a);
    let pb = Point::new(psi_a / (sr * s.a), 0.0);
    let xi_c = match regime {
        // (6.4)
        GradedRegime::Convex => (1.0 - psi_a) / (sr * s.a * (1.0 - gamma)),
        // (6.13)
        _ => 4.0 * gamma * (1.0 - psi_a) / (sr * s.a),
    };
    let pc = Point::new(xi_c, 1.0);
    let far = |psi: f64| Point::new(f64::INFINITY, psi);
    let straight = |name: &str, kind, p: Point, q: Point| Wave {
        name: name.into(),
        kind,
        path: vec![p, q],
        phi: None,
    };
    let ac_kind = if regime == GradedRegime::Convex {
        WaveKind::FanEdge
    } else {
        WaveKind::SemiShock
    };
    let mut waves = vec![
        straight("AB", WaveKind::FanEdge, pa, pb),
        straight("AC", ac_kind, pa, pc),
    ];
    // A curved wave on the centred fan: its point for parameter phi, with C exactly at the
    // top of the fan.
    let cf_point = |p: f64| {
        if (p - top).abs() == 0.0 {
            pc
        } else {
            s.on_fan(p, s.xi_cf(p))
        }
    };
    let bf_point = |p: f64| s.on_fan(p, s.xi_bf(p));
    let curve = |name: &str, kind, params: Vec<f64>, point: &dyn Fn(f64) -> Point| Wave {
        name: name.into(),
        kind,
        path: params.iter().map(|&p| point(p)).collect(),
        phi: Some(params),
    };
    let phi_inf = phi_inf(gamma);
    let inflections: Vec<f64> = phi_inf.into_iter().collect();
    if !regime.has_non_centred_fan() {
        let pf_phi = phi_f(gamma, psi_a)?;
        // (6.10), psi from the fan characteristic phi_F (6.6b).
        let pf = s.on_fan(pf_phi, s.xi_cf(pf_phi));
        waves.push(curve(
            "BF",
            WaveKind::Shock,
            wave_params(0.0, pf_phi),
            &bf_point,
        ));
        waves.push(curve(
            "CF",
            WaveKind::Shock,
            wave_params(top, pf_phi),
            &cf_point,
        ));
        waves.push(straight("FG", WaveKind::Shock, pf, far(1.0 - psi_a)));
        let mut sol = GradedSolution::assemble(
            psi_a,
            sr,
            regime,
            top,
            phi_d(gamma),
            phi_inf,
            inflections,
            [pa, pb, pc, pf],
        );
        sol.phi_f = Some(pf_phi);
        sol.waves = waves;
        return Ok(sol);
    }
    // Regime (c).
    let pd_phi = phi_d(gamma).expect("regime c is non-convex");
    // (6.14): D = (psi_A g^2/(S_r A (2g - 1)^3), psi_A (1 - g)^2 (3g - 1)/(2g - 1)^3).
    let m = 2.0 * gamma - 1.0;
    let n = 1.0 - gamma;
    let pd = Point::new(
        psi_a * gamma * gamma / (sr * s.a * m * m * m),
        psi_a * n * n * (3.0 * gamma - 1.0) / (m * m * m),
    );
    if regime == GradedRegime::NonConvexPinched {
        return s.pinched(pa, pb, pd, waves, inflections);
    }
    // E: xi_DE = xi_CE, as xi_DE G- - (1 - psi_A)/(S_r A) (same sign, finite at phi = 0).
    let gap = |p: f64| s.xi_de(p) * g_minus(gamma, p) - (1.0 - psi_a) / (sr * s.a);
    let pe_phi = if gap(pd_phi) >= 0.0 {
        pd_phi // on the (b)/(c) boundary up to rounding: E = D
    } else if gap(top) <= 0.0 {
        top // at graded_lower_limit up to rounding: E = C
    } else {
        brent("E: DE (6.18) meets CE (6.6)", pd_phi, top, gap)?
    };
    let pe = s.on_fan(pe_phi, s.xi_de(pe_phi));
    // EF (6.24).
    let (g1_e, g2_e) = (s.g1(pe_phi), s.g2(pe_phi));
    let xi_ef = |p: f64| (g1_e * pe.xi + s.g2(p) - g2_e) / s.g1(p);
    let ef_point = |p: f64| {
        if s.g1(p) <= 0.0 {
            return far(1.0 - psi_a); // gamma = 1 at phi_D = 0: F at infinity
        }
        let x = xi_ef(p);
        let x_de = s.xi_de(p);
        let image = image_unchecked(gamma, p);
        Point::new(
            x,
            s.fan_psi(p, x_de) - sr * s.a * df_unit(gamma, image) * (x - x_de),
        )
    };
    let pf = ef_point(pd_phi);
    let de = ChebCurve::from_fn(pd_phi, pe_phi, CURVE_DEGREE, |p| {
        Ok::<f64, Error>(s.xi_de(p))
    })?;
    // Stored as 1/xi_EF (the generic crate's convention): 0 where F is at infinity.
    let ef = Some(ChebCurve::from_fn(pd_phi, pe_phi, CURVE_DEGREE, |p| {
        Ok::<f64, Error>(if s.g1(p) <= 0.0 { 0.0 } else { 1.0 / xi_ef(p) })
    })?);
    waves.push(curve(
        "BD",
        WaveKind::Shock,
        wave_params(0.0, pd_phi),
        &bf_point,
    ));
    waves.push(curve(
        "CE",
        WaveKind::Shock,
        wave_params(top, pe_phi),
        &cf_point,
    ));
    waves.push(curve(
        "DE",
        WaveKind::SemiShock,
        wave_params(pd_phi, pe_phi),
        &|p| s.on_fan(p, s.xi_de(p)),
    ));
    waves.push(curve(
        "EF",
        WaveKind::Shock,
        wave_params(pe_phi, pd_phi),
        &ef_point,
    ));
    let df_end = if pf.xi.is_finite() { pf } else { far(pd.psi) };
    waves.push(straight("DF", WaveKind::FanEdge, pd, df_end));
    waves.push(straight("FG", WaveKind::Shock, pf, far(1.0 - psi_a)));
    let mut sol = GradedSolution::assemble(
        psi_a,
        sr,
        regime,
        top,
        Some(pd_phi),
        phi_inf,
        inflections,
        [pa, pb, pc, pf],
    );
    sol.phi_e = Some(pe_phi);
    sol.d = Some(pd);
    sol.e = Some(pe);
    sol.de = Some(de);
    sol.ef = ef;
    sol.waves = waves;
    Ok(sol)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::Cubic;
    use crate::testing::{bisect, central_diff, rk4, rk4_clustered, GAMMAS};
    use approx::assert_relative_eq;
    use proptest::prelude::*;
    use segflux_generic::{oleinik, shock_speed, Flux};

    /// Closed forms against an independent derivation: a few ulps of O(1) quantities times
    /// modest conditioning.
    const EXACT: f64 = 1e-12;
    /// Direct marches (RK4, 2000 steps, clustered mesh) of the wave paths: error ~ h^4 times
    /// the path's curvature scale; measured <= 1e-11 on these cases.
    const MARCH_TOL: f64 = 1e-9;
    /// Finite-difference path slopes (h = 1e-5 in phi): truncation ~ h^2 ~ 1e-10, rounding
    /// ~ eps/h ~ 1e-11, times the O(1-10) size of the path derivatives.
    const SLOPE_TOL: f64 = 1e-7;
    /// The generic engine (DOP853 at rtol 1e-13, Newton/Brent to ulps) vs closed forms.
    const GENERIC_TOL: f64 = 1e-9;

    fn wave<'a>(s: &'a GradedSolution, name: &str) -> &'a Wave {
        s.waves
            .iter()
            .find(|w| w.name == name)
            .unwrap_or_else(|| panic!("no wave {name}"))
    }

    #[test]
    fn cubic_solver_on_known_roots() {
        let mut r = real_cubic_roots([-6.0, 11.0, -6.0, 1.0]);
        r.sort_by(f64::total_cmp);
        for (x, y) in r.iter().zip([1.0, 2.0, 3.0]) {
            assert_relative_eq!(*x, y, epsilon = 1e-12);
        }
        // x^3 + x + 1: one real root -0.6823278038280193.
        let r = real_cubic_roots([1.0, 1.0, 0.0, 1.0]);
        assert_eq!(r.len(), 1);
        assert_relative_eq!(r[0], -0.682_327_803_828_019_3, epsilon = 1e-14);
        // A tiny leading coefficient: 1e-14 x^3 + x^2 - 3x + 2, roots near 1 and 2.
        let mut r: Vec<f64> = real_cubic_roots([2.0, -3.0, 1.0, 1e-14])
            .into_iter()
            .filter(|x| x.abs() < 10.0)
            .collect();
        r.sort_by(f64::total_cmp);
        assert_relative_eq!(r[0], 1.0, epsilon = 1e-12);
        assert_relative_eq!(r[1], 2.0, epsilon = 1e-12);
    }

    #[test]
    fn phi_f_coefficients_expand_the_factored_residual() {
        for &g in GAMMAS {
            for &pa in &[0.1, 0.5, 0.8] {
                let c = phi_f_coefficients(g, pa);
                for i in 0..=10 {
                    let x = i as f64 / 10.0;
                    let poly = ((c[3] * x + c[2]) * x + c[1]) * x + c[0];
                    assert_relative_eq!(poly, phi_f_residual(g, pa, x).0, epsilon = 1e-14);
                    let d = central_diff(|y| phi_f_residual(g, pa, y).0, x);
                    assert_relative_eq!(d, phi_f_residual(g, pa, x).1, epsilon = 1e-8);
                }
            }
        }
    }

    #[test]
    fn phi_f_solves_6_9_as_printed() {
        for &g in GAMMAS {
            let top = phi_top(g);
            for &pa in &[
                1e-6,
                0.05,
                0.3,
                0.5 - 1e-12,
                0.5,
                0.5 + 1e-12,
                0.7,
                0.95,
                1.0 - 1e-6,
            ] {
                let x = phi_f(g, pa).unwrap();
                assert!(x > 0.0 && x < top, "g {g} psi_a {pa}: {x}");
                // The ratio form of (6.9), solved by bisection in log space (its two sides
                // span many decades near the ends).
                let ratio = |p: f64| {
                    (p * p * (1.0 + g - 2.0 * g * p)).ln()
                        - ((1.0 - p) * (1.0 - p) * (1.0 - 2.0 * g * p)).ln()
                        - ((1.0 - pa) / pa).ln()
                };
                let y = bisect(ratio, 1e-300, top * (1.0 - 1e-16));
                assert_relative_eq!(x, y, max_relative = 1e-12, epsilon = 1e-14);
            }
            // psi_A = 1/2: F - phi F' = F + (1 - phi) F' means F' = 0: phi_F = phi_max.
            assert_relative_eq!(
                phi_f(g, 0.5).unwrap(),
                crate::phi_max(g),
                max_relative = 1e-14
            );
        }
        // The quadratic: phi/(1 - phi) = sqrt((1 - psi_A)/psi_A).
        for pa in [0.1f64, 0.37, 0.5, 0.9] {
            let exact = (1.0 - pa).sqrt() / ((1.0 - pa).sqrt() + pa.sqrt());
            assert_relative_eq!(phi_f(0.0, pa).unwrap(), exact, max_relative = 1e-14);
            assert_relative_eq!(phi_f(1e-13, pa).unwrap(), exact, max_relative = 1e-12);
        }
        assert!(phi_f(0.5, 0.0).is_err() && phi_f(0.5, 1.0).is_err() && phi_f(2.0, 0.5).is_err());
    }

    #[test]
    fn boundary_6_26_is_phi_f_equal_phi_d_and_matches_the_printed_polynomial() {
        for i in 1..=50 {
            let g = 0.5 + 0.5 * i as f64 / 50.0;
            let b = graded_boundary(g);
            let printed = (8.0 * g.powi(3) - 12.0 * g * g + 6.0 * g - 1.0)
                / (11.0 * g.powi(3) - 19.0 * g * g + 11.0 * g - 2.0);
            assert_relative_eq!(b, printed, max_relative = 1e-9, epsilon = 1e-15);
            if b > 1e-12 && b < 1.0 {
                // phi_F = phi_D on the boundary (the definition in section 6.2).
                assert_relative_eq!(
                    phi_f(g, b).unwrap(),
                    phi_d(g).unwrap(),
                    max_relative = 1e-10
                );
                // psi_D of (6.14) = 1 - psi_A there (the paper's route).
                let s = solve_graded(g, b * (1.0 - 1e-12), 1.0).unwrap();
                assert_relative_eq!(s.d.unwrap().psi, 1.0 - b, epsilon = 1e-9);
            }
        }
        assert_eq!(graded_boundary(0.4).to_bits(), 0.0f64.to_bits());
        assert_relative_eq!(graded_boundary(1.0), 1.0);
        use GradedRegime::*;
        // Figure 10 with psi_A = 1/2: (a) 0.35, (b) 0.65, (c) 0.9.
        assert_eq!(graded_regime(0.35, 0.5), Convex);
        assert_eq!(graded_regime(0.65, 0.5), NonConvex);
        assert_eq!(graded_regime(0.9, 0.5), NonConvexSemiShock);
    }

    /// Inverse of the centred fan (6.2): the phi in [lo, hi] whose characteristic from A
    /// passes through (xi, psi) (F' is monotone on the range).
    fn fan_phi(c: &Cubic, pa: f64, sr: f64, lo: f64, hi: f64, xi: f64, psi: f64) -> f64 {
        bisect(|p| pa - sr * c.df(p) * xi - psi, lo, hi)
    }

    /// March a shock from `start` in xi with RH slope from the states found by `states`,
    /// and compare with the closed-form `target` point.
    fn march_to(start: Point, target: Point, slope: impl Fn(f64, f64) -> f64) -> f64 {
        rk4_clustered(slope, start.xi, start.psi, target.xi, 2000)
    }

    #[test]
    fn regimes_a_and_b_against_direct_constructions() {
        for &g in &[0.0, 0.2, 0.35, 0.5, 0.55, 0.65, 0.8] {
            for &pa in &[0.2, 0.5, 0.8] {
                let regime = graded_regime(g, pa);
                if regime == GradedRegime::NonConvexSemiShock {
                    continue;
                }
                let c = Cubic { gamma: g };
                let sr = 0.5;
                let s = solve_graded(g, pa, sr).unwrap();
                let top = s.phi_top;
                // B and C on their characteristics, general forms (6.3), (6.4), (6.13).
                assert_relative_eq!(s.b.xi, pa / (sr * c.df(0.0)), max_relative = EXACT);
                assert_relative_eq!(s.c.xi, -(1.0 - pa) / (sr * c.df(top)), max_relative = EXACT);
                assert_relative_eq!(
                    s.c.xi / s.b.xi,
                    ratio_xi_c_xi_b(g, pa),
                    max_relative = EXACT
                );
                if regime == GradedRegime::NonConvex {
                    // AC is a semi-shock: chord 1 / phi_C = characteristic slope at phi_C.
                    let slope = (s.c.psi - pa) / s.c.xi;
                    assert_relative_eq!(slope, shock_speed(&c, sr, 1.0, top), max_relative = EXACT);
                    assert!(oleinik(&c, top, 1.0).semi_shock);
                }
                // F: psi_F = 1 - psi_A, on both shocks.
                let pf = s.phi_f.unwrap();
                assert_relative_eq!(s.f.psi, 1.0 - pa, epsilon = EXACT);
                let bf = wave(&s, "BF");
                let cf = wave(&s, "CF");
                let last = |w: &Wave| *w.path.last().unwrap();
                assert_relative_eq!(last(bf).xi, s.f.xi, max_relative = EXACT);
                assert_relative_eq!(last(bf).psi, s.f.psi, epsilon = EXACT);
                assert_relative_eq!(cf.path[0].xi, s.c.xi, max_relative = EXACT);
                // March BF from B (phi_- = 1 below, fan phi above) and CF from C (fan phi
                // below, 0 above), states from the fan through the current point.
                for k in [20, 64] {
                    let t = bf.path[k];
                    let psi = march_to(s.b, t, |xi, psi| {
                        let p = fan_phi(&c, pa, sr, 0.0, pf, xi, psi);
                        shock_speed(&c, sr, p, 1.0)
                    });
                    assert!(
                        (psi - t.psi).abs() < MARCH_TOL,
                        "BF g {g} pa {pa} k {k}: {psi} {t:?}"
                    );
                    let t = cf.path[k];
                    let psi = march_to(s.c, t, |xi, psi| {
                        let p = fan_phi(&c, pa, sr, pf, top, xi, psi);
                        shock_speed(&c, sr, 0.0, p)
                    });
                    assert!(
                        (psi - t.psi).abs() < MARCH_TOL,
                        "CF g {g} pa {pa} k {k}: {psi} {t:?}"
                    );
                }
                // Mass at xi = xi_F / 2 (past B and, for these cases, before or after C):
                // the integral of phi over psi in [0, 1] is 1 - psi_A.
                let xi = 0.5 * s.f.xi;
                assert_relative_eq!(mass(&c, &s, xi), 1.0 - pa, epsilon = 1e-6);
            }
        }
    }

    /// The integral of phi over psi at `xi` for regimes a and b, by a midpoint rule on a
    /// test-only field: 1 below BF (or 0 before B), the fan between, 0 above CF (or 1
    /// above AC before C).
    fn mass(c: &Cubic, s: &GradedSolution, xi: f64) -> f64 {
        let (pa, sr, top, pf) = (s.psi_a, s.sr, s.phi_top, s.phi_f.unwrap());
        let lower = if xi <= s.b.xi {
            pa - sr * c.df(0.0) * xi
        } else {
            let p = bisect(
                |p| {
                    let x = pa / (sr * (c.f(p) + (1.0 - p) * c.df(p)));
                    x - xi
                },
                0.0,
                pf,
            );
            pa - sr * c.df(p) * xi
        };
        let (upper, top_phi) = if xi <= s.c.xi {
            (pa - sr * c.df(top) * xi, 1.0)
        } else {
            let p = bisect(|p| (1.0 - pa) / (sr * (c.f(p) - p * c.df(p))) - xi, pf, top);
            (pa - sr * c.df(p) * xi, 0.0)
        };
        let below = if xi <= s.b.xi { 0.0 } else { lower };
        let n = 4000;
        let mut m = below + top_phi * (1.0 - upper);
        for i in 0..n {
            let psi = lower + (upper - lower) * (i as f64 + 0.5) / n as f64;
            m += fan_phi(c, pa, sr, 0.0, top, xi, psi) * (upper - lower) / n as f64;
        }
        m
    }

    #[test]
    fn regime_c_against_direct_constructions() {
        for &(g, pa) in &[
            (0.9, 0.5),
            (0.75, 0.2),
            (0.95, 0.7),
            (0.99, 0.3),
            (0.7, 0.05),
        ] {
            assert_eq!(
                graded_regime(g, pa),
                GradedRegime::NonConvexSemiShock,
                "g {g} pa {pa}"
            );
            let c = Cubic { gamma: g };
            let sr = 0.5;
            let s = solve_graded(g, pa, sr).unwrap();
            let (pd_phi, pe_phi, top) = (s.phi_d.unwrap(), s.phi_e.unwrap(), s.phi_top);
            let (d, e) = (s.d.unwrap(), s.e.unwrap());
            assert!(pd_phi < pe_phi && pe_phi < top);
            // D: the end of BD, (6.8) in general form, and on the phi_D characteristic.
            let xi_d = pa / (sr * (c.f(pd_phi) + (1.0 - pd_phi) * c.df(pd_phi)));
            assert_relative_eq!(d.xi, xi_d, max_relative = EXACT);
            assert_relative_eq!(d.psi, pa - sr * c.df(pd_phi) * xi_d, epsilon = EXACT);
            // DE from (6.15) by crude RK4 in phi from D (general F, image point (3.7)).
            let de = wave(&s, "DE");
            let params = de.phi.as_ref().unwrap();
            let rhs = |p: f64, x: f64| {
                let q = image_unchecked(g, p);
                x * c.d2f(p) / (c.df(q) - c.df(p))
            };
            for k in [10, 40, 64] {
                let x = rk4(rhs, pd_phi, d.xi, params[k], 2000);
                assert_relative_eq!(x, de.path[k].xi, max_relative = 1e-11);
                assert_relative_eq!(
                    s.de.as_ref().unwrap().eval(params[k]),
                    de.path[k].xi,
                    max_relative = 1e-11
                );
            }
            // DE by direct march in xi: the semi-shock moves with the characteristic speed
            // of the image of the centred-fan concentration meeting it.
            let t = de.path[64];
            let psi = march_to(d, t, |xi, psi| {
                let p = fan_phi(&c, pa, sr, pd_phi, top, xi, psi);
                -sr * c.df(image_unchecked(g, p))
            });
            assert!((psi - t.psi).abs() < MARCH_TOL, "DE g {g}: {psi} {t:?}");
            // Semi-shock DE: path slope = chord phi/phi° = characteristic slope of phi°.
            for &p in &params[1..64] {
                let h = 1e-5;
                let pt = |p: f64| {
                    Point::new(
                        s.de.as_ref().unwrap().eval(p),
                        pa - sr * c.df(p) * s.de.as_ref().unwrap().eval(p),
                    )
                };
                let (u, v) = (pt(p + h), pt(p - h));
                let slope = (u.psi - v.psi) / (u.xi - v.xi);
                let q = image_unchecked(g, p);
                assert_relative_eq!(
                    slope,
                    -sr * c.df(q),
                    epsilon = SLOPE_TOL,
                    max_relative = SLOPE_TOL
                );
                assert_relative_eq!(shock_speed(&c, sr, p, q), -sr * c.df(q), epsilon = EXACT);
            }
            let adm = oleinik(
                &c,
                image_unchecked(g, 0.5 * (pd_phi + pe_phi)),
                0.5 * (pd_phi + pe_phi),
            );
            assert!(adm.admissible && adm.semi_shock, "{adm:?}");
            // E on CE (6.6) and on DE.
            let xi_ce = (1.0 - pa) / (sr * (c.f(pe_phi) - pe_phi * c.df(pe_phi)));
            assert_relative_eq!(e.xi, xi_ce, max_relative = 1e-11);
            assert_relative_eq!(wave(&s, "CE").path[64].xi, e.xi, max_relative = 1e-11);
            // EF against (6.22) integrated by quadrature: d(G(phi°) xi)/dphi = xi_DE dG(phi°)/dphi,
            // G = F - phi F', from E; composite Simpson in phi.
            let ef = wave(&s, "EF");
            let gg = |p: f64| {
                let q = image_unchecked(g, p);
                c.f(q) - q * c.df(q)
            };
            let xi_de = |p: f64| s.de.as_ref().unwrap().eval(p);
            let ef_params = ef.phi.as_ref().unwrap();
            for k in [8, 32, 64] {
                let p = ef_params[k];
                let n = 2000;
                let h = (p - pe_phi) / n as f64;
                let integrand = |x: f64| xi_de(x) * central_diff(gg, x);
                let mut sum = integrand(pe_phi) + integrand(p);
                for i in 1..n {
                    let w = if i % 2 == 1 { 4.0 } else { 2.0 };
                    sum += w * integrand(pe_phi + h * i as f64);
                }
                let xi = (gg(pe_phi) * e.xi + sum * h / 3.0) / gg(p);
                assert_relative_eq!(xi, ef.path[k].xi, max_relative = 1e-7);
                // The stored curve is 1/xi_EF, smooth for every gamma (see GradedSolution::ef).
                assert_relative_eq!(
                    1.0 / s.ef.as_ref().unwrap().eval(p),
                    ef.path[k].xi,
                    max_relative = 1e-11
                );
            }
            // EF by direct march in xi: the shock between 0 above and the non-centred-fan
            // state phi° below, phi° from the tangent of DE through the current point.
            let tangent_psi = |p: f64, xi: f64| {
                let x = xi_de(p);
                pa - sr * c.df(p) * x - sr * c.df(image_unchecked(g, p)) * (xi - x)
            };
            for k in [16, 64] {
                let t = ef.path[k];
                let psi = march_to(e, t, |xi, psi| {
                    let p = bisect(|p| tangent_psi(p, xi) - psi, pd_phi, pe_phi);
                    shock_speed(&c, sr, 0.0, image_unchecked(g, p))
                });
                assert!(
                    (psi - t.psi).abs() < MARCH_TOL,
                    "EF g {g} pa {pa} k {k}: {psi} {t:?}"
                );
            }
            // F: end of EF, psi_F = 1 - psi_A, on the phi = 1 characteristic from D.
            assert_relative_eq!(s.f.psi, 1.0 - pa, epsilon = EXACT);
            assert_relative_eq!(
                s.f.psi,
                d.psi - sr * c.df(1.0) * (s.f.xi - d.xi),
                epsilon = EXACT
            );
            assert_relative_eq!(ef.path[64].xi, s.f.xi, max_relative = EXACT);
        }
    }

    #[test]
    fn agrees_with_the_generic_engine() {
        for &g in &[0.0, 0.35, 0.5, 0.51, 0.65, 0.9, 0.99] {
            let c = Cubic { gamma: g };
            let an = segflux_generic::analyse(&c).unwrap();
            for &pa in &[0.1, 0.5, 0.9] {
                let a = solve_graded(g, pa, 0.5).unwrap();
                let b = segflux_generic::graded::solve_graded(&c, &an, pa, 0.5).unwrap();
                assert_eq!(a.regime, b.regime, "g {g} pa {pa}");
                let pts = |s: &GradedSolution| [Some(s.b), Some(s.c), s.d, s.e, Some(s.f)];
                for (p, q) in pts(&a).iter().zip(pts(&b)) {
                    assert_eq!(p.is_some(), q.is_some());
                    if let (Some(p), Some(q)) = (p, q) {
                        assert_relative_eq!(p.xi, q.xi, max_relative = GENERIC_TOL);
                        assert_relative_eq!(p.psi, q.psi, epsilon = GENERIC_TOL);
                    }
                }
                for (x, y) in [(a.phi_f, b.phi_f), (a.phi_e, b.phi_e), (a.phi_d, b.phi_d)] {
                    assert_eq!(x.is_some(), y.is_some());
                    if let (Some(x), Some(y)) = (x, y) {
                        assert_relative_eq!(x, y, epsilon = GENERIC_TOL);
                    }
                }
                let names =
                    |s: &GradedSolution| s.waves.iter().map(|w| w.name.clone()).collect::<Vec<_>>();
                assert_eq!(names(&a), names(&b));
            }
        }
    }

    /// The closed forms of GH and HF against the jump condition (4.9) itself, by finite
    /// differences along the closed-form paths (independent of the integration by parts):
    /// GH has dpsi/dxi = S_r F(u°)/(1 - u°) (1 above), HF -S_r F(u°)/u° (0 above), and both
    /// lie on the lens characteristic (6.19) of their parameter.
    #[test]
    fn pinched_shocks_satisfy_the_jump_condition() {
        for &(g, pa, sr) in &[(0.9, 0.03, 0.5), (0.75, 0.01, 1.0), (0.99, 0.02, 2.0)] {
            let sol = solve_graded(g, pa, sr).unwrap();
            assert_eq!(sol.regime, GradedRegime::NonConvexPinched);
            let s = Graded {
                g,
                psi_a: pa,
                sr,
                a: scale(g),
            };
            let c = Cubic { gamma: g };
            let (pd, pc, ph) = (phi_d(g).unwrap(), phi_c(g).unwrap(), sol.phi_h().unwrap());
            let xi_g = sol.g().unwrap().xi;
            let xi_h = sol.h().unwrap().xi;
            let gh_xi = |u: f64| s.xi_gh(xi_g, u);
            let hf_xi = |u: f64| (s.g1(ph) * xi_h + s.g2(u) - s.g2(ph)) / s.g1(u);
            for k in 1..20 {
                let t = k as f64 / 20.0;
                for (u, xi_of, above) in [
                    (ph + (pc - ph) * t, &gh_xi as &dyn Fn(f64) -> f64, 1.0),
                    (pd + (ph - pd) * t, &hf_xi as &dyn Fn(f64) -> f64, 0.0),
                ] {
                    let q = image_unchecked(g, u);
                    let slope =
                        central_diff(|v| s.lens_psi(v, xi_of(v)), u) / central_diff(xi_of, u);
                    let jump = -sr * (c.f(above) - c.f(q)) / (above - q);
                    assert_relative_eq!(slope, jump, epsilon = SLOPE_TOL, max_relative = SLOPE_TOL);
                }
            }
            // GH starts on DE at G, HF at H on the surface.
            assert_relative_eq!(gh_xi(pc), s.xi_de(pc), max_relative = EXACT);
            assert_relative_eq!(s.lens_psi(ph, xi_h), 1.0, max_relative = EXACT);
        }
    }

    #[test]
    fn below_the_lower_limit_de_reaches_ac_first() {
        for &g in &[0.6, 0.75, 0.9, 0.99, 1.0] {
            let lim = graded_lower_limit(g);
            assert!(lim > 0.0 && lim < graded_boundary(g));
            // Independently: at the limit, xi_DE(phi_C) of (6.18) equals xi_C of (6.13),
            // with xi_DE from the general form xi_D |w_D / w|^(8/3) (integrated (6.15)).
            let c = Cubic { gamma: g };
            let pd = phi_d(g).unwrap();
            let xi_d = lim / (c.f(pd) + (1.0 - pd) * c.df(pd));
            let w = |p: f64| 3.0 * g * p - (1.0 + g);
            let pc = phi_c(g).unwrap();
            let xi_de_c = xi_d * (w(pd) / w(pc)).abs().powf(8.0 / 3.0);
            assert_relative_eq!(xi_de_c, -(1.0 - lim) / c.df(pc), max_relative = 1e-12);
            // Just above: E -> C. Just below: the pinched structure, with G and H -> C.
            let s = solve_graded(g, lim * (1.0 + 1e-9), 1.0).unwrap();
            assert_relative_eq!(s.phi_e.unwrap(), pc, max_relative = 1e-6);
            let p = solve_graded(g, lim * (1.0 - 1e-9), 1.0).unwrap();
            assert_eq!(p.regime, GradedRegime::NonConvexPinched);
            let (pg, ph) = (p.g().unwrap(), p.h().unwrap());
            assert_relative_eq!(pg.xi, s.c.xi, max_relative = 1e-6);
            assert_relative_eq!(pg.psi, 1.0, max_relative = 1e-6);
            assert_relative_eq!(ph.xi, s.c.xi, max_relative = 1e-6);
            // phi_H approaches phi_C more slowly than linearly in psi_A* - psi_A (H is where
            // two nearly tangent curves, GH and the surface, meet): 3e-6 measured at 1e-9
            // below for gamma = 0.6.
            assert_relative_eq!(p.phi_h().unwrap(), pc, max_relative = 1e-4);
        }
        assert_eq!(graded_lower_limit(0.5).to_bits(), 0.0f64.to_bits());
    }

    #[test]
    fn curves_interpolate_the_closed_forms() {
        for &(g, pa) in &[
            (0.6, 0.01),
            (0.75, 0.3),
            (0.9, 0.06),
            (0.95, 0.5),
            (0.999, 0.1),
        ] {
            let s = solve_graded(g, pa, 1.0).unwrap();
            let sg = Graded {
                g,
                psi_a: pa,
                sr: 1.0,
                a: scale(g),
            };
            let (pd, pe, e) = (s.phi_d.unwrap(), s.phi_e.unwrap(), s.e.unwrap());
            let (de, ef) = (s.de.as_ref().unwrap(), s.ef.as_ref().unwrap());
            for i in 0..=200 {
                let p = pd + (pe - pd) * i as f64 / 200.0;
                let x = (sg.g1(pe) * e.xi + sg.g2(p) - sg.g2(pe)) / sg.g1(p);
                // Chebyshev interpolation of analytic functions: rounding level here.
                assert_relative_eq!(1.0 / ef.eval(p), x, max_relative = 1e-12);
                assert_relative_eq!(de.eval(p), sg.xi_de(p), max_relative = 1e-12);
            }
        }
    }

    #[test]
    fn gamma_one_has_f_at_infinity_and_no_nan() {
        // Below graded_lower_limit(1) = 0.0902: pinched, F at infinity, H finite.
        let p = solve_graded(1.0, 0.05, 0.5).unwrap();
        assert_eq!(p.regime, GradedRegime::NonConvexPinched);
        assert!(p.f.xi.is_infinite() && p.h().unwrap().xi.is_finite());
        for pa in [0.1, 0.3, 0.5, 0.99] {
            let s = solve_graded(1.0, pa, 0.5).unwrap();
            assert_eq!(s.regime, GradedRegime::NonConvexSemiShock);
            assert!(s.f.xi.is_infinite());
            assert_relative_eq!(s.f.psi, 1.0 - pa);
            assert_relative_eq!(s.d.unwrap().xi, s.b.xi, max_relative = EXACT);
            // 1/xi_EF is 0 at phi_D = 0, where F is at infinity.
            assert!(s.de.is_some());
            let ef = s.ef.as_ref().unwrap();
            assert!(ef.eval(ef.lo).abs() <= f64::MIN_POSITIVE && ef.eval(ef.hi) > 0.0);
            for w in &s.waves {
                for p in &w.path {
                    assert!(!p.xi.is_nan() && !p.psi.is_nan(), "{}: {p:?}", w.name);
                }
            }
        }
    }

    /// See the homogeneous module: the jump across a boundary is compared with the
    /// variation over the same distance on both sides.
    const CONTINUITY_SLACK: f64 = 1e-10;

    fn key_points(g: f64, pa: f64) -> [Point; 3] {
        let s = solve_graded(g, pa, 0.5).unwrap();
        // D and E tend to F where regime c closes.
        [s.c, s.f, s.e.unwrap_or(s.f)]
    }

    fn assert_continuous(at: impl Fn(f64) -> [Point; 3], b: f64, what: &str) {
        let d = 1e-9;
        let pts = [-3.0, -1.0, 1.0, 3.0].map(|k| at(b + k * d));
        let dist = |p: Point, q: Point| (p.xi - q.xi).abs() + (p.psi - q.psi).abs();
        #[allow(clippy::needless_range_loop)] // i indexes the point within each of four arrays
        for i in 0..3 {
            let jump = dist(pts[1][i], pts[2][i]);
            let drift = dist(pts[0][i], pts[1][i]) + dist(pts[2][i], pts[3][i]);
            assert!(
                jump <= drift + CONTINUITY_SLACK * pts[1][i].xi.max(1.0)
                    && jump < 1e-6 * pts[1][i].xi.max(1.0),
                "{what}: point {i}: {:?} {:?}",
                pts[1][i],
                pts[2][i]
            );
        }
    }

    #[test]
    fn continuous_across_the_boundaries() {
        for &g in &[0.6, 0.75, 0.9, 0.97] {
            let b = graded_boundary(g);
            assert_continuous(|pa| key_points(g, pa), b, &format!("(6.26) at gamma {g}"));
        }
        for &pa in &[0.2, 0.5, 0.8] {
            assert_continuous(
                |g| key_points(g, pa),
                0.5,
                &format!("gamma = 1/2 at psi_A {pa}"),
            );
        }
    }

    #[test]
    fn ratios_and_their_inverse() {
        // (6.32): 1.86 -> 0.46.
        assert_relative_eq!(gamma_from_ratio(1.86).unwrap(), 0.46, epsilon = 5e-3);
        for &g in GAMMAS {
            let rho = ratio_xi_c_xi_b(g, 0.3) / (0.7 / 0.3);
            assert_relative_eq!(gamma_from_ratio(rho).unwrap(), g, epsilon = 1e-14);
        }
        assert_relative_eq!(ratio_xi_c_xi_b(0.0, 0.25), 3.0, max_relative = 1e-15);
        assert!(matches!(
            gamma_from_ratio(0.9),
            Err(Error::RatioOutOfRange { .. })
        ));
        assert!(gamma_from_ratio(4.5).is_err() && gamma_from_ratio(f64::NAN).is_err());
    }

    #[test]
    fn rejects_bad_arguments() {
        assert!(solve_graded(0.5, 0.0, 1.0).is_err());
        assert!(solve_graded(0.5, 1.0, 1.0).is_err());
        assert!(solve_graded(0.5, 0.5, f64::INFINITY).is_err());
        assert!(solve_graded(-0.5, 0.5, 1.0).is_err());
    }

    /// psi_F = 1 - psi_A to rounding of O(1) quantities, where the flux is well conditioned.
    const PSI_F_TOL: f64 = 1e-12;
    /// Allowance on the conditioning estimate u / (1 - gamma), as in segflux-verify.
    const CONDITIONING_FACTOR: f64 = 100.0;

    proptest! {
        #[test]
        fn psi_f_is_one_minus_psi_a_and_xi_scales_as_one_over_sr(
            g in 0.0f64..=1.0, pa in 1e-3f64..(1.0 - 1e-3), sr in 1e-3f64..1e3
        ) {
            let s = solve_graded(g, pa, sr).unwrap();
            // The position of F carries a relative rounding ~ u |F'(0) / F'(1)| = u / (1 - g)
            // (the rule of segflux-verify: distances scale like 1 / |F'(1)|, which comes from
            // cancellation), times a factor 100 for the construction; g = 0.99983, psi_A =
            // 1e-3, S_r = 1e-3 (pinched, xi_F = 3.5e6) measured 2.5e-12.
            let tol = if g < 1.0 {
                PSI_F_TOL.max(CONDITIONING_FACTOR * f64::EPSILON / (1.0 - g))
            } else {
                PSI_F_TOL
            };
            prop_assert!((s.f.psi - (1.0 - pa)).abs() <= tol, "{:?} {:?}", s.regime, s.f);
            let s1 = solve_graded(g, pa, 1.0).unwrap();
            prop_assert_eq!(s.waves.len(), s1.waves.len());
            for (w, w1) in s.waves.iter().zip(&s1.waves) {
                for (p, p1) in w.path.iter().zip(&w1.path) {
                    prop_assert!((p.psi - p1.psi).abs() <= 1e-13, "{} {p:?} {p1:?}", w.name);
                    if p1.xi.is_finite() {
                        prop_assert!((p.xi * sr - p1.xi).abs() <= 1e-13 * p1.xi.abs().max(1.0),
                            "{} {p:?} {p1:?}", w.name);
                    } else {
                        prop_assert!(p.xi.is_infinite());
                    }
                }
            }
        }
    }
}
