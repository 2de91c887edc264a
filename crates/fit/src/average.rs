//! Model values for measurements: the average of a concentration profile over a depth
//! interval.
//!
//! A measurement that averages over [psi_lo, psi_hi] (binned DEM or imaging data) is
//! compared with the average of the model over the same interval, not with its value at
//! the midpoint: the average moves continuously as a shock crosses the bin, so the
//! least-squares objective stays continuous in the parameters (a point value jumps).
//! A point measurement is compared with the model's value at its depth, or, when the
//! problem gives point data a window (a probe of finite size, half-width
//! [`POINT_HALF_WIDTH`] by default: none), with the model's average over the window
//! centred on the point (clipped to [0, 1]).
//!
//! For the exact solution the average over psi is computed piece by piece of the exact
//! profile ([`segflux_generic::Profile`]): constants exactly; centred fans in closed form
//! (on a fan psi = psi_c - S_r F'(phi)(xi - xi_c), (6.2), so the integral of phi dpsi is
//! -S_r (xi - xi_c) [phi F'(phi) - F(phi)] between the end concentrations, the same
//! identity `mass_at` uses); non-centred fans (6.19) by composite Gauss-Legendre after the
//! substitution psi = psi_hi - s^2 that removes the square-root behaviour at their
//! envelope DE. Averages over z (physical data) integrate phi(psi(z)) over z by the same
//! rules in z, split at the pieces' ends.

use std::sync::OnceLock;

use segflux_generic::{Field, Flux, Law, Profile, VelocityProfile};

use crate::error::Result;

/// Half-width of the window over which a point measurement is compared with the model
/// unless told otherwise (in the data's depth coordinate, psi or z): none. A point datum
/// is compared with the model's value at its depth, the data as given: a window is a
/// smoothing of the model that biases the fit wherever the profile curves or a shock
/// passes within it (on exact point values of `phi (1 - phi) exp(-k phi)` with noise
/// sigma = 0.03, a window of +-0.005 put the S_r interval off the truth in 10 of 10
/// draws). A window describes a probe of finite size; the fit's first stage smooths the
/// rugged objective of point data on its own ([`crate::path`]), without touching the
/// statistics.
pub const POINT_HALF_WIDTH: f64 = 0.0;

/// Panels of the composite Gauss rule on a fan piece.
const PANELS: usize = 4;
/// Gauss-Legendre points per panel. Four panels of 8 points over a whole piece integrate
/// the fan laws (analytic on each piece once the envelope substitution is made) to ~1e-15
/// on the cases of `bins_tile_the_mass` (measured), well inside the 1e-10 the averages
/// are promised to; more points only cost time (every point of a non-centred fan is a
/// root find).
const GAUSS_POINTS: usize = 8;

/// Gauss-Legendre nodes and weights on [-1, 1] (Newton on the Legendre recurrence).
fn gauss() -> &'static [(f64, f64)] {
    static RULE: OnceLock<Vec<(f64, f64)>> = OnceLock::new();
    RULE.get_or_init(|| {
        let n = GAUSS_POINTS;
        (0..n)
            .map(|i| {
                let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
                let mut dp = 1.0;
                for _ in 0..100 {
                    let (mut p0, mut p1) = (1.0, x);
                    for k in 2..=n {
                        let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                        p0 = p1;
                        p1 = p2;
                    }
                    dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                    let dx = p1 / dp;
                    x -= dx;
                    if dx.abs() < 1e-16 {
                        break;
                    }
                }
                (x, 2.0 / ((1.0 - x * x) * dp * dp))
            })
            .collect()
    })
}

/// Integral of `g(s)` over [a, b] by the composite rule, with panels no longer than
/// `whole / PANELS` (`whole` the length of the piece's full range of s): a bin covering a
/// small part of a piece costs proportionally less, at the same accuracy.
fn composite(a: f64, b: f64, whole: f64, mut g: impl FnMut(f64) -> Result<f64>) -> Result<f64> {
    let panels = if whole > 0.0 {
        ((PANELS as f64 * (b - a) / whole).ceil() as usize).clamp(1, PANELS)
    } else {
        1
    };
    let h = (b - a) / panels as f64;
    let mut sum = 0.0;
    for k in 0..panels {
        let lo = a + h * k as f64;
        for &(x, w) in gauss() {
            sum += 0.5 * h * w * g(lo + 0.5 * h * (1.0 + x))?;
        }
    }
    Ok(sum)
}

/// The window of a point measurement at `c`: [c - h, c + h] clipped to [0, 1].
pub fn point_window(c: f64, half_width: f64) -> (f64, f64) {
    ((c - half_width).max(0.0), (c + half_width).min(1.0))
}

/// The integral of phi over psi in [a, b] at the station of `profile`.
pub fn integral_psi<S: Field, F: Flux + ?Sized>(
    sol: &S,
    flux: &F,
    profile: &Profile,
    a: f64,
    b: f64,
) -> Result<f64> {
    let mut m = 0.0;
    for q in &profile.pieces {
        let (lo, hi) = (q.psi_lo.max(a), q.psi_hi.min(b));
        if hi > lo {
            m += piece_integral(sol, flux, profile.xi, q, lo, hi)?;
        }
    }
    Ok(m)
}

/// The average of phi over psi in [a, b] (a < b).
pub fn average_psi<S: Field, F: Flux + ?Sized>(
    sol: &S,
    flux: &F,
    profile: &Profile,
    a: f64,
    b: f64,
) -> Result<f64> {
    Ok(integral_psi(sol, flux, profile, a, b)? / (b - a))
}

/// The average of phi over z in [a, b] (a < b) through the velocity profile `v`.
pub fn average_z<S: Field, F: Flux + ?Sized>(
    sol: &S,
    flux: &F,
    profile: &Profile,
    v: &VelocityProfile,
    a: f64,
    b: f64,
) -> Result<f64> {
    let xi = profile.xi;
    let mut m = 0.0;
    for q in &profile.pieces {
        let (zlo, zhi) = (v.z(q.psi_lo)?, v.z(q.psi_hi)?);
        let (lo, hi) = (zlo.max(a), zhi.min(b));
        if hi <= lo {
            continue;
        }
        m += match q.law {
            Law::Constant { phi } => phi * (hi - lo),
            _ => composite(
                (zhi - hi).sqrt(),
                (zhi - lo).sqrt(),
                (zhi - zlo).sqrt(),
                |s| {
                    let z = zhi - s * s;
                    let psi = v.psi(z).clamp(q.psi_lo, q.psi_hi);
                    Ok(2.0 * s * sol.eval_law(flux, &q.law, xi, psi)?)
                },
            )?,
        };
    }
    Ok(m / (b - a))
}

/// Degrees of the Chebyshev interpolants tried on a non-centred-fan piece, each twice the
/// last so that the nodes nest (every node of one is a node of the next).
const FAN_DEGREES: [usize; 4] = [16, 32, 64, 128];
/// An interpolant of degree N is accepted when the one of degree N/2 already agrees with
/// the fan law at the N/2 new nodes to within this. The interpolants converge
/// geometrically (phi is analytic in s on the piece), so degree N errs by about the square
/// of that estimate: 1e-11 keeps the interpolated averages well inside the 1e-10 they are
/// promised to (and `fan_interpolants_match_the_direct_rule` measures it).
const FAN_ACCEPT: f64 = 1e-11;

/// phi on one non-centred-fan piece at one station as a Chebyshev interpolant in
/// s = sqrt(psi_hi - psi) on [0, sqrt(psi_hi - psi_lo)] (the substitution that makes phi
/// analytic at the envelope DE), barycentric on Chebyshev-Lobatto nodes. Every node costs
/// one root find of the fan law (6.19); the interpolant replaces the root finds of every
/// quadrature node of every datum on the piece by one evaluation of a polynomial.
#[derive(Debug, Clone)]
struct FanInterpolant {
    top: f64,
    s_max: f64,
    /// phi at x_j = cos(j pi / N), j = 0..=N (s = s_max (1 + x) / 2).
    values: Vec<f64>,
}

impl FanInterpolant {
    fn node(j: usize, n: usize) -> f64 {
        (std::f64::consts::PI * j as f64 / n as f64).cos()
    }

    /// The interpolant of `g(s)` on [0, s_max], or None when no degree up to the largest
    /// of [`FAN_DEGREES`] passes the acceptance test.
    fn build(
        top: f64,
        s_max: f64,
        mut g: impl FnMut(f64) -> Result<f64>,
    ) -> Result<Option<FanInterpolant>> {
        let s_of = |x: f64| (0.5 * s_max * (1.0 + x)).clamp(0.0, s_max);
        let n0 = FAN_DEGREES[0];
        let mut values = (0..=n0)
            .map(|j| g(s_of(Self::node(j, n0))))
            .collect::<Result<Vec<f64>>>()?;
        for &n in &FAN_DEGREES[1..] {
            let coarse = FanInterpolant { top, s_max, values };
            let mut next = vec![0.0; n + 1];
            let mut err: f64 = 0.0;
            for (j, v) in next.iter_mut().enumerate() {
                if j % 2 == 0 {
                    *v = coarse.values[j / 2];
                } else {
                    let x = Self::node(j, n);
                    *v = g(s_of(x))?;
                    err = err.max((coarse.at_x(x) - *v).abs());
                }
            }
            values = next;
            if err < FAN_ACCEPT {
                return Ok(Some(FanInterpolant { top, s_max, values }));
            }
        }
        Ok(None)
    }

    /// The interpolant at x in [-1, 1] (barycentric formula of the second kind).
    fn at_x(&self, x: f64) -> f64 {
        let n = self.values.len() - 1;
        let (mut num, mut den) = (0.0, 0.0);
        for (j, &v) in self.values.iter().enumerate() {
            let d = x - Self::node(j, n);
            if d == 0.0 {
                return v;
            }
            let mut w = if j % 2 == 0 { 1.0 } else { -1.0 };
            if j == 0 || j == n {
                w *= 0.5;
            }
            let t = w / d;
            num += t * v;
            den += t;
        }
        num / den
    }

    /// phi at s.
    fn at_s(&self, s: f64) -> f64 {
        if self.s_max <= 0.0 {
            return self.values[0];
        }
        self.at_x((2.0 * s / self.s_max - 1.0).clamp(-1.0, 1.0))
    }

    /// phi at psi in the piece.
    fn at_psi(&self, psi: f64) -> f64 {
        self.at_s((self.top - psi).max(0.0).sqrt())
    }
}

/// A profile at one station with what repeated averages over it can share: the
/// interpolants of its non-centred-fan pieces, built when a datum first touches them.
/// A fit averages the profile of each station over tens of windows; [`integral_psi`]
/// solves the fan law anew at every quadrature node of every window.
#[derive(Debug)]
pub struct Station {
    profile: Profile,
    /// One per piece: not yet built, or the interpolant (None: fall back to the direct
    /// rule, the interpolants did not converge).
    fans: Vec<Option<Option<FanInterpolant>>>,
    /// The last centred-fan values (psi, phi): the closed-form integral needs phi at the
    /// ends of each window, adjacent bins share their ends, and the S_r derivative asks
    /// for the same ends again ([`Station::phi_at`]).
    memo: Vec<(f64, f64)>,
}

/// Centred-fan values a [`Station`] remembers: the two ends of the last window and the
/// two of the one before.
const MEMO: usize = 4;

impl Station {
    /// The station of `profile`.
    pub fn new(profile: Profile) -> Self {
        let fans = vec![None; profile.pieces.len()];
        Station {
            profile,
            fans,
            memo: Vec::with_capacity(MEMO),
        }
    }

    /// phi on centred-fan piece `q` at psi, remembered.
    fn centred<S: Field, F: Flux + ?Sized>(
        &mut self,
        sol: &S,
        flux: &F,
        q: &segflux_generic::Piece,
        psi: f64,
    ) -> Result<f64> {
        if let Some(&(_, v)) = self.memo.iter().find(|m| m.0.to_bits() == psi.to_bits()) {
            return Ok(v);
        }
        let v = sol.eval_law(flux, &q.law, self.profile.xi, psi)?;
        if self.memo.len() == MEMO {
            self.memo.remove(0);
        }
        self.memo.push((psi, v));
        Ok(v)
    }

    /// phi at depth psi (on a jump between pieces, the value of the piece below).
    pub fn phi_at<S: Field, F: Flux + ?Sized>(
        &mut self,
        sol: &S,
        flux: &F,
        psi: f64,
    ) -> Result<f64> {
        let pieces = &self.profile.pieces;
        let k = pieces
            .partition_point(|q| q.psi_hi < psi)
            .min(pieces.len().saturating_sub(1));
        let q = pieces[k].clone();
        match q.law {
            Law::Constant { phi } => Ok(phi),
            Law::CentredFan { .. } => self.centred(sol, flux, &q, psi.clamp(q.psi_lo, q.psi_hi)),
            // The interpolant where an average has built it; otherwise one root find of the
            // fan law (building the interpolant costs 33 or more, which only the many
            // quadrature nodes of averages repay, not the few point values on a piece).
            Law::NonCentredFan { .. } => match &self.fans[k] {
                Some(Some(f)) => Ok(f.at_psi(psi)),
                _ => Ok(sol.eval_law(flux, &q.law, self.profile.xi, psi)?),
            },
        }
    }

    /// The profile.
    pub fn profile(&self) -> &Profile {
        &self.profile
    }

    /// The interpolant of non-centred-fan piece `k` (None if it did not converge).
    fn fan<S: Field, F: Flux + ?Sized>(
        &mut self,
        sol: &S,
        flux: &F,
        k: usize,
    ) -> Result<Option<&FanInterpolant>> {
        if self.fans[k].is_none() {
            let q = &self.profile.pieces[k];
            let (top, xi) = (q.psi_hi, self.profile.xi);
            let s_max = (top - q.psi_lo).max(0.0).sqrt();
            let lo = q.psi_lo;
            let built = FanInterpolant::build(top, s_max, |s| {
                Ok(sol.eval_law(flux, &q.law, xi, (top - s * s).clamp(lo, top))?)
            })?;
            self.fans[k] = Some(built);
        }
        Ok(self.fans[k].as_ref().and_then(|f| f.as_ref()))
    }

    /// The integral of phi over psi in [a, b]: as [`integral_psi`], with the fan law
    /// interpolated.
    pub fn integral_psi<S: Field, F: Flux + ?Sized>(
        &mut self,
        sol: &S,
        flux: &F,
        a: f64,
        b: f64,
    ) -> Result<f64> {
        let xi = self.profile.xi;
        let mut m = 0.0;
        for k in 0..self.profile.pieces.len() {
            let q = self.profile.pieces[k].clone();
            let (lo, hi) = (q.psi_lo.max(a), q.psi_hi.min(b));
            if hi <= lo {
                continue;
            }
            m += match q.law {
                Law::NonCentredFan { .. } => {
                    let top = q.psi_hi;
                    let whole = (top - q.psi_lo).sqrt();
                    let (sa, sb) = ((top - hi).sqrt(), (top - lo).sqrt());
                    match self.fan(sol, flux, k)? {
                        Some(fan) => composite(sa, sb, whole, |s| Ok(2.0 * s * fan.at_s(s)))?,
                        None => composite(sa, sb, whole, |s| {
                            Ok(2.0 * s * sol.eval_law(flux, &q.law, xi, top - s * s)?)
                        })?,
                    }
                }
                Law::CentredFan { centre, .. } => {
                    let pa = self.centred(sol, flux, &q, lo)?;
                    let pb = self.centred(sol, flux, &q, hi)?;
                    centred_integral(sol, flux, xi, centre.xi, pa, pb)
                }
                Law::Constant { phi } => phi * (hi - lo),
            };
        }
        Ok(m)
    }

    /// The average of phi over psi in [a, b] (a < b).
    pub fn average_psi<S: Field, F: Flux + ?Sized>(
        &mut self,
        sol: &S,
        flux: &F,
        a: f64,
        b: f64,
    ) -> Result<f64> {
        Ok(self.integral_psi(sol, flux, a, b)? / (b - a))
    }

    /// The average of phi over z in [a, b] (a < b) through `v`: as [`average_z`], with the
    /// fan law interpolated.
    pub fn average_z<S: Field, F: Flux + ?Sized>(
        &mut self,
        sol: &S,
        flux: &F,
        v: &VelocityProfile,
        a: f64,
        b: f64,
    ) -> Result<f64> {
        let xi = self.profile.xi;
        let mut m = 0.0;
        for k in 0..self.profile.pieces.len() {
            let q = self.profile.pieces[k].clone();
            let (zlo, zhi) = (v.z(q.psi_lo)?, v.z(q.psi_hi)?);
            let (lo, hi) = (zlo.max(a), zhi.min(b));
            if hi <= lo {
                continue;
            }
            let fan = match q.law {
                Law::NonCentredFan { .. } => self.fan(sol, flux, k)?.cloned(),
                _ => None,
            };
            m += match q.law {
                Law::Constant { phi } => phi * (hi - lo),
                _ => composite(
                    (zhi - hi).sqrt(),
                    (zhi - lo).sqrt(),
                    (zhi - zlo).sqrt(),
                    |s| {
                        let z = zhi - s * s;
                        let psi = v.psi(z).clamp(q.psi_lo, q.psi_hi);
                        let phi = match &fan {
                            Some(f) => f.at_psi(psi),
                            None => sol.eval_law(flux, &q.law, xi, psi)?,
                        };
                        Ok(2.0 * s * phi)
                    },
                )?,
            };
        }
        Ok(m / (b - a))
    }
}

/// The integral of phi over psi across a centred fan at `xi` centred at `xi_c`, between
/// the concentrations `pa` (at the lower end) and `pb`: on the fan
/// psi = psi_c - S_r F'(phi)(xi - xi_c), (6.2), so the integral of phi dpsi is
/// -S_r (xi - xi_c) [phi F'(phi) - F(phi)] from pa to pb.
fn centred_integral<S: Field, F: Flux + ?Sized>(
    sol: &S,
    flux: &F,
    xi: f64,
    xi_c: f64,
    pa: f64,
    pb: f64,
) -> f64 {
    let g = |v: f64| {
        let [f, d1] = flux.eval1(v);
        v * d1 - f
    };
    -sol.sr() * (xi - xi_c) * (g(pb) - g(pa))
}

/// The integral of phi over [lo, hi] inside piece `q` at `xi` (constants and centred fans
/// in closed form, non-centred fans by the composite rule).
fn piece_integral<S: Field, F: Flux + ?Sized>(
    sol: &S,
    flux: &F,
    xi: f64,
    q: &segflux_generic::Piece,
    lo: f64,
    hi: f64,
) -> Result<f64> {
    Ok(match q.law {
        Law::Constant { phi } => phi * (hi - lo),
        Law::CentredFan { centre, .. } => {
            let pa = sol.eval_law(flux, &q.law, xi, lo)?;
            let pb = sol.eval_law(flux, &q.law, xi, hi)?;
            centred_integral(sol, flux, xi, centre.xi, pa, pb)
        }
        Law::NonCentredFan { .. } => {
            let top = q.psi_hi;
            let whole = (top - q.psi_lo).sqrt();
            composite((top - hi).sqrt(), (top - lo).sqrt(), whole, |s| {
                Ok(2.0 * s * sol.eval_law(flux, &q.law, xi, top - s * s)?)
            })?
        }
    })
}

/// The value at `c` of the profile whose cell averages are `values` on `edges`: linear
/// between the cell centres (second-order accurate where the profile is smooth, as the
/// second-order scheme's reconstruction is), constant beyond the outermost centres.
pub fn interpolate_cells(edges: &[f64], values: &[f64], c: f64) -> f64 {
    let n = values.len();
    let centre = |i: usize| 0.5 * (edges[i] + edges[i + 1]);
    if n == 1 || c <= centre(0) {
        return values[0];
    }
    if c >= centre(n - 1) {
        return values[n - 1];
    }
    // The cell whose centre is the last at or below c.
    let mut i = edges
        .partition_point(|&e| e <= c)
        .saturating_sub(1)
        .min(n - 1);
    if c < centre(i) {
        i -= 1;
    }
    let (x0, x1) = (centre(i), centre(i + 1));
    let t = (c - x0) / (x1 - x0);
    values[i] + t * (values[i + 1] - values[i])
}

/// The average over [a, b] of a piecewise-constant profile: `values[i]` on
/// \[edges\[i\], edges\[i + 1\]\] (finite-volume cell averages).
pub fn average_cells(edges: &[f64], values: &[f64], a: f64, b: f64) -> f64 {
    let mut m = 0.0;
    // First cell that can overlap: edges ascending.
    let start = edges.partition_point(|&e| e <= a).saturating_sub(1);
    for i in start..values.len() {
        let (lo, hi) = (edges[i].max(a), edges[i + 1].min(b));
        if edges[i] >= b {
            break;
        }
        if hi > lo {
            m += values[i] * (hi - lo);
        }
    }
    m / (b - a)
}

#[cfg(test)]
mod tests {
    use super::*;
    use segflux_generic::{analyse, load_flux, solve_graded, solve_homogeneous};

    /// The averages are promised to 1e-10.
    const AVERAGE_TOL: f64 = 1e-10;

    /// Bins tiling [0, 1] add up to `mass_at` (its own Gauss rule, independent of the
    /// closed-form fan integral here) and to the inflow mass, 1 - psi_A, which the exact
    /// solution conserves: a check of every piece law, including the non-centred fan.
    #[test]
    fn bins_tile_the_mass() {
        let mut worst: f64 = 0.0;
        let mut ncf = 0;
        for (gamma, psi_a) in [(0.35, 0.5), (0.65, 0.5), (0.9, 0.5), (0.9, 0.3)] {
            let flux = load_flux("cubic", &[format!("gamma={gamma}")]).unwrap();
            let a = analyse(&flux).unwrap();
            let sol = solve_graded(&flux, &a, psi_a, 0.5).unwrap();
            let xi_f = sol.f.xi;
            for k in 1..12 {
                let xi = xi_f * k as f64 / 10.0;
                let p = sol.profile_at(&flux, xi).unwrap();
                ncf += p
                    .pieces
                    .iter()
                    .filter(|q| matches!(q.law, Law::NonCentredFan { .. }))
                    .count();
                let edges: Vec<f64> = (0..=37).map(|i| (i as f64 / 37.0).powf(1.3)).collect();
                let sum: f64 = edges
                    .windows(2)
                    .map(|w| integral_psi(&sol, &flux, &p, w[0], w[1]).unwrap())
                    .sum();
                let mass = sol.mass_at(&flux, xi).unwrap();
                worst = worst.max((sum - mass).abs());
                assert!(
                    (sum - mass).abs() < AVERAGE_TOL,
                    "gamma {gamma} xi {xi}: {sum} vs {mass}"
                );
                assert!((sum - (1.0 - psi_a)).abs() < AVERAGE_TOL, "{sum}");
            }
        }
        eprintln!("largest |sum of bins - mass_at|: {worst:.2e}; {ncf} non-centred fan pieces");
        assert!(
            ncf > 0,
            "the cases must include the non-centred fan of section 6.2"
        );
    }

    /// A z-average through the plug profile (z = psi) equals the psi-average, and a
    /// z-average through Bagnold flow integrates to the depth integral of phi over z, which
    /// a fine midpoint sum of phi(psi(z)) reproduces.
    #[test]
    fn z_averages() {
        let flux = load_flux("cubic", &["gamma=0.9".to_string()]).unwrap();
        let a = analyse(&flux).unwrap();
        let sol = solve_homogeneous(&flux, &a, 0.5, 0.5).unwrap();
        let p = sol.profile_at(&flux, 0.6 * sol.xi_f).unwrap();
        let plug = VelocityProfile::Plug;
        let za = average_z(&sol, &flux, &p, &plug, 0.1, 0.7).unwrap();
        let pa = average_psi(&sol, &flux, &p, 0.1, 0.7).unwrap();
        assert!((za - pa).abs() < AVERAGE_TOL, "{za} vs {pa}");
        let bag = VelocityProfile::Bagnold;
        let zb = average_z(&sol, &flux, &p, &bag, 0.0, 1.0).unwrap();
        let n = 200_000;
        let mid: f64 = (0..n)
            .map(|i| {
                let z = (i as f64 + 0.5) / n as f64;
                sol.phi_in_profile(&flux, &p, bag.psi(z)).unwrap()
            })
            .sum::<f64>()
            / n as f64;
        // The midpoint sum errs by O(1/n) at the discontinuities: 2 jumps / n.
        assert!((zb - mid).abs() < 2.0 / n as f64, "{zb} vs {mid}");
    }

    /// The interpolated fan law ([`Station`]) against the direct rule (a root find of
    /// (6.19) at every quadrature node): point windows, bins and z-averages, on profiles
    /// that cross the non-centred fan; and the bins of a station tile `mass_at`.
    #[test]
    fn fan_interpolants_match_the_direct_rule() {
        let mut worst: f64 = 0.0;
        let mut fans = 0;
        let mut degrees = Vec::new();
        let bag = VelocityProfile::Bagnold;
        for (gamma, psi_a) in [(0.65, 0.5), (0.9, 0.5), (0.9, 0.3)] {
            let flux = load_flux("cubic", &[format!("gamma={gamma}")]).unwrap();
            let a = analyse(&flux).unwrap();
            let sol = solve_graded(&flux, &a, psi_a, 0.5).unwrap();
            for k in 1..10 {
                let xi = sol.f.xi * k as f64 / 10.0;
                let p = sol.profile_at(&flux, xi).unwrap();
                let mut st = Station::new(p.clone());
                let mut windows: Vec<(f64, f64)> = (0..50)
                    .map(|i| point_window((i as f64 + 0.5) / 50.0, POINT_HALF_WIDTH))
                    .collect();
                windows.extend((0..20).map(|i| (i as f64 / 20.0, (i + 1) as f64 / 20.0)));
                for (lo, hi) in windows {
                    let d = average_psi(&sol, &flux, &p, lo, hi).unwrap();
                    let i = st.average_psi(&sol, &flux, lo, hi).unwrap();
                    worst = worst.max((d - i).abs());
                    let dz = average_z(&sol, &flux, &p, &bag, lo, hi).unwrap();
                    let iz = st.average_z(&sol, &flux, &bag, lo, hi).unwrap();
                    worst = worst.max((dz - iz).abs());
                }
                let tiles: f64 = (0..37)
                    .map(|i| st.integral_psi(&sol, &flux, i as f64 / 37.0, (i + 1) as f64 / 37.0))
                    .sum::<Result<f64>>()
                    .unwrap();
                let mass = sol.mass_at(&flux, xi).unwrap();
                assert!((tiles - mass).abs() < AVERAGE_TOL, "{tiles} vs {mass}");
                for f in st.fans.iter().flatten().flatten() {
                    fans += 1;
                    degrees.push(f.values.len() - 1);
                }
            }
        }
        eprintln!(
            "largest |interpolated - direct| average: {worst:.2e}; {fans} fan interpolants of \
             degrees {degrees:?}"
        );
        assert!(fans > 0, "the cases must cross the non-centred fan");
        assert!(worst < AVERAGE_TOL, "{worst:e}");
    }

    #[test]
    fn cell_values() {
        let edges = [0.0, 0.25, 0.5, 1.0];
        let v = [1.0, 0.0, 0.5];
        // Centres 0.125, 0.375, 0.75.
        assert!((interpolate_cells(&edges, &v, 0.0) - 1.0).abs() < 1e-15);
        assert!((interpolate_cells(&edges, &v, 0.25) - 0.5).abs() < 1e-15);
        assert!((interpolate_cells(&edges, &v, 0.375)).abs() < 1e-15);
        assert!((interpolate_cells(&edges, &v, 0.5625) - 0.25).abs() < 1e-15);
        assert!((interpolate_cells(&edges, &v, 1.0) - 0.5).abs() < 1e-15);
    }

    #[test]
    fn cell_averages() {
        let edges = [0.0, 0.25, 0.5, 1.0];
        let v = [1.0, 0.0, 0.5];
        assert!((average_cells(&edges, &v, 0.0, 1.0) - 0.5).abs() < 1e-15);
        assert!((average_cells(&edges, &v, 0.2, 0.3) - 0.5).abs() < 1e-15);
        assert!((average_cells(&edges, &v, 0.6, 0.7) - 0.5).abs() < 1e-15);
    }
}
