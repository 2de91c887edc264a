//! The exact Godunov flux of the segregation law (4.3) for any flux F, convex or not.
//!
//! Equation (4.3) is the scalar conservation law d(phi)/d(xi) + d g(phi)/d(psi) = 0 with
//! g = -S_r F, marched in xi across the depth psi. Godunov's flux at an interface with
//! state `a` below (lower psi) and `b` above is the flux of the exact Riemann solution
//! evaluated on the interface, which for any scalar law is (Osher 1984)
//!
//! ```text
//! G(a, b) = min over [a, b] of g   if a <= b,
//!           max over [b, a] of g   if a >  b,
//! ```
//!
//! i.e. `-S_r max F` on [a, b] when a <= b and `-S_r min F` on [b, a] otherwise. The
//! extremum over the interval is attained at an end or at an interior critical point of F:
//! taking the min/max of the end values alone is wrong whenever a critical point lies
//! between the states (e.g. phi_max for a <= phi_max <= b). The critical points are found
//! once, from the flux analysis: between consecutive inflection points F' is monotone, so
//! each such piece holds at most one zero of F', bracketed by a sign change of F' at its ends.
//! The exact Riemann solution contains the semi-shocks (section 4) of non-convex fluxes, so
//! the scheme converges to the entropy (Oleinik) solution.

use segflux_generic::{numerics::brent, Flux, FluxAnalysis};

use crate::error::Result;

/// The Godunov flux of -S_r F, with the interior critical points of F precomputed.
#[derive(Debug, Clone, PartialEq)]
pub struct Godunov {
    sr: f64,
    /// Interior critical points of F with the value of F there, ascending.
    extrema: Vec<(f64, f64)>,
    /// max |F'| on [0, 1].
    max_slope: f64,
}

/// Two critical points closer than this are the same one found from both sides of a cut
/// (an inflection point where F' is also zero); the ulp-level difference is irrelevant.
const SAME_POINT_TOL: f64 = 1e-12;

impl Godunov {
    /// Build the flux for segregation number `sr` from the flux and its analysis.
    pub fn new<F: Flux + ?Sized>(flux: &F, analysis: &FluxAnalysis, sr: f64) -> Result<Self> {
        let mut cuts = Vec::with_capacity(analysis.inflections.len() + 2);
        cuts.push(0.0);
        cuts.extend(analysis.inflections.iter().copied());
        cuts.push(1.0);
        let mut crit: Vec<f64> = Vec::new();
        for w in cuts.windows(2) {
            let (lo, hi) = (w[0], w[1]);
            let (dlo, dhi) = (flux.df(lo), flux.df(hi));
            if dlo == 0.0 && lo > 0.0 {
                crit.push(lo);
            }
            if dlo != 0.0 && dhi != 0.0 && dlo.signum() != dhi.signum() {
                crit.push(brent("critical point of F", lo, hi, |x| flux.df(x))?);
            }
        }
        // phi_max comes from an independent search in the analysis: make sure it is there.
        if !crit
            .iter()
            .any(|&c| (c - analysis.phi_max).abs() <= SAME_POINT_TOL)
        {
            crit.push(analysis.phi_max);
        }
        crit.sort_by(f64::total_cmp);
        crit.dedup_by(|a, b| (*a - *b).abs() <= SAME_POINT_TOL);
        let extrema = crit
            .into_iter()
            .filter(|&c| c > 0.0 && c < 1.0)
            .map(|c| (c, flux.f(c)))
            .collect();
        // |F'| is largest at an end or where F'' = 0 (an inflection point).
        let max_slope = cuts
            .iter()
            .map(|&x| flux.df(x).abs())
            .fold(0.0f64, f64::max);
        Ok(Godunov {
            sr,
            extrema,
            max_slope,
        })
    }

    /// The segregation number S_r.
    pub fn sr(&self) -> f64 {
        self.sr
    }

    /// Interior critical points of F, `(phi, F(phi))`, ascending.
    pub fn extrema(&self) -> &[(f64, f64)] {
        &self.extrema
    }

    /// The largest characteristic speed S_r max |F'| on [0, 1], (4.7).
    pub fn max_speed(&self) -> f64 {
        self.sr * self.max_slope
    }

    /// The F value F^(a, b) of the Riemann solution on the interface, given `fa = F(a)` and
    /// `fb = F(b)`: max F on [a, b] if a <= b, min F on [b, a] otherwise. The interface flux
    /// is `-S_r F^`.
    #[inline]
    pub fn f_hat(&self, a: f64, fa: f64, b: f64, fb: f64) -> f64 {
        if a <= b {
            let mut m = fa.max(fb);
            for &(p, fp) in &self.extrema {
                if p > a && p < b {
                    m = m.max(fp);
                }
            }
            m
        } else {
            let mut m = fa.min(fb);
            for &(p, fp) in &self.extrema {
                if p > b && p < a {
                    m = m.min(fp);
                }
            }
            m
        }
    }

    /// The Godunov flux G(a, b) of g = -S_r F, with `a` the state below the interface.
    #[inline]
    pub fn flux<F: Flux + ?Sized>(&self, flux: &F, a: f64, b: f64) -> f64 {
        -self.sr * self.f_hat(a, flux.f(a), b, flux.f(b))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use segflux_generic::{analyse, load_flux};

    /// Brute-force reference: the extremum of g over a fine sampling of the interval.
    fn brute<F: Flux>(flux: &F, sr: f64, a: f64, b: f64) -> f64 {
        let n = 20_000;
        let (lo, hi) = (a.min(b), a.max(b));
        let vals = (0..=n).map(|i| -sr * flux.f(lo + (hi - lo) * i as f64 / n as f64));
        if a <= b {
            vals.fold(f64::INFINITY, f64::min)
        } else {
            vals.fold(f64::NEG_INFINITY, f64::max)
        }
    }

    /// Sampling [a, b] with 20 000 points finds the extremum of a smooth F to within
    /// max|F''| (h/2)^2 / 2 ~ 1e-9 for |F''| <= 10.
    const BRUTE_TOL: f64 = 1e-8;

    #[test]
    fn matches_brute_force_for_convex_and_non_convex_fluxes() {
        for g in [0.0, 0.35, 0.9, 1.0] {
            let flux = load_flux("cubic", &[format!("gamma={g}")]).unwrap();
            let a = analyse(&flux).unwrap();
            let god = Godunov::new(&flux, &a, 0.7).unwrap();
            assert_eq!(god.extrema().len(), 1, "gamma {g}");
            let grid: Vec<f64> = (0..=20).map(|i| i as f64 / 20.0).collect();
            for &x in &grid {
                for &y in &grid {
                    let got = god.flux(&flux, x, y);
                    let want = brute(&flux, 0.7, x, y);
                    assert!((got - want).abs() < BRUTE_TOL, "gamma {g} ({x}, {y})");
                }
            }
        }
    }

    #[test]
    fn end_values_alone_would_be_wrong() {
        // Across phi_max the exact flux is the maximum of F, not either end value.
        let flux = load_flux("cubic", &["gamma=0.9".to_string()]).unwrap();
        let a = analyse(&flux).unwrap();
        let god = Godunov::new(&flux, &a, 1.0).unwrap();
        let got = god.flux(&flux, 0.0, 1.0);
        assert!((got + 0.25).abs() < 1e-12, "{got}");
        // For a > b across phi_max the minimum is at an end: here both ends give 0.
        assert!(god.flux(&flux, 1.0, 0.0).abs() < 1e-15);
    }

    #[test]
    fn max_speed_is_the_largest_wall_or_inflection_slope() {
        let flux = load_flux("cubic", &["gamma=0.9".to_string()]).unwrap();
        let a = analyse(&flux).unwrap();
        let god = Godunov::new(&flux, &a, 2.0).unwrap();
        let sampled = (0..=10_000)
            .map(|i| flux.df(i as f64 / 10_000.0).abs())
            .fold(0.0, f64::max);
        assert!((god.max_speed() - 2.0 * sampled).abs() < 1e-9);
    }
}
