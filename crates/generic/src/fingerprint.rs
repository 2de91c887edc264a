//! The fingerprint of a flux that an analysis or a solution records, so that the functions
//! taking a flux beside an analysis ([`crate::solve_graded`], [`crate::solve_homogeneous`],
//! [`crate::graded::graded_regime`]) or beside a solution (the [`crate::Field`] methods,
//! [`crate::riemann::RiemannSolution::phi_at`])
//! refuse a flux other than the one it was computed for, instead of answering for a
//! problem that was never posed.
//!
//! The fingerprint is the value of F at [`FINGERPRINT_PHI`] and at the flux's maximum
//! phi_max. It is not a proof that two fluxes are equal (two fluxes that agree at these
//! six points pass), but a flux of another family, or the cubic family (3.4) with gamma
//! changed by more than about 1e-9, differs from it at one of them by more than
//! [`FINGERPRINT_RTOL`].

use crate::error::{Defect, Error, Result};
use crate::flux::Flux;

/// The fixed concentrations at which a fingerprint records F: spread over (0, 1), away
/// from the pure phases where every flux vanishes, and not symmetric about 1/2 (a flux and
/// its reflection F(1 - phi) agree at symmetric pairs of points).
pub const FINGERPRINT_PHI: [f64; 5] = [0.1, 0.3, 0.5, 0.65, 0.85];

/// Largest difference between a recorded and a recomputed value of F, relative to the
/// recorded maximum of F, that counts as the same flux. The same flux evaluated by other
/// code (the closed-form cubic of segflux-cubic, a compiled tape of its formula) differs by
/// rounding, a few ulps; gamma of the cubic family (3.4) changed by 1e-9 moves F(0.65) by
/// 1.5e-10, about 1e-9 of its maximum (0.14 at gamma = 0.9). 1e-10 lies between the two.
pub const FINGERPRINT_RTOL: f64 = 1e-10;

/// What a fingerprint was recorded for, for the message of a mismatch.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Recorded {
    /// A flux analysis ([`crate::FluxAnalysis`]).
    Analysis,
    /// A solution ([`crate::GradedSolution`], [`crate::HomogeneousSolution`]).
    Solution,
    /// A Riemann solution ([`crate::riemann::RiemannSolution`]).
    Riemann,
}

impl std::fmt::Display for Recorded {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Recorded::Analysis => "flux analysis",
            Recorded::Solution => "solution",
            Recorded::Riemann => "Riemann solution",
        })
    }
}

/// F at [`FINGERPRINT_PHI`] and at phi_max, as recorded when an analysis or a solution was
/// computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FluxFingerprint {
    /// The points: [`FINGERPRINT_PHI`], then phi_max.
    phi: [f64; 6],
    /// F at each point.
    values: [f64; 6],
    /// The largest of `values`: the scale of the comparison.
    scale: f64,
}

impl FluxFingerprint {
    /// The fingerprint of `flux`, whose maximum is at `phi_max`.
    pub fn of<F: Flux + ?Sized>(flux: &F, phi_max: f64) -> Self {
        let mut phi = [phi_max; 6];
        phi[..5].copy_from_slice(&FINGERPRINT_PHI);
        Self::at(flux, phi)
    }

    /// The fingerprint of `flux` where its maximum is not known (a Riemann solution): the
    /// sixth point is the one of [`FINGERPRINT_PHI`] where F is largest.
    pub fn sampled<F: Flux + ?Sized>(flux: &F) -> Self {
        let mut phi = [FINGERPRINT_PHI[0]; 6];
        phi[..5].copy_from_slice(&FINGERPRINT_PHI);
        phi[5] = FINGERPRINT_PHI
            .into_iter()
            .max_by(|a, b| flux.f(*a).total_cmp(&flux.f(*b)))
            .unwrap_or(FINGERPRINT_PHI[0]);
        Self::at(flux, phi)
    }

    fn at<F: Flux + ?Sized>(flux: &F, phi: [f64; 6]) -> Self {
        let values = phi.map(|x| flux.f(x));
        FluxFingerprint {
            phi,
            values,
            scale: values.iter().fold(0.0f64, |m, v| m.max(v.abs())),
        }
    }

    /// `Ok` if `flux` has this fingerprint within [`FINGERPRINT_RTOL`]; otherwise
    /// [`Error::MalformedSolution`] with [`Defect::OtherFlux`], which names the first
    /// point where they differ and both values.
    pub fn check<F: Flux + ?Sized>(&self, flux: &F, recorded: Recorded) -> Result<()> {
        let tol = FINGERPRINT_RTOL * self.scale;
        for (&phi, &was) in self.phi.iter().zip(&self.values) {
            let given = flux.f(phi);
            let same = (given - was).abs() <= tol; // false when either side is NaN
            if !same {
                return Err(Error::MalformedSolution {
                    defect: Defect::OtherFlux {
                        recorded,
                        phi,
                        was,
                        given,
                    },
                });
            }
        }
        Ok(())
    }
}

/// [`FluxFingerprint::check`] where a fingerprint was recorded; values built by hand or
/// read back from JSON carry none, and are not checked.
pub(crate) fn check_flux<F: Flux + ?Sized>(
    fingerprint: &Option<FluxFingerprint>,
    flux: &F,
    recorded: Recorded,
) -> Result<()> {
    match fingerprint {
        Some(fp) => fp.check(flux, recorded),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use crate::error::{Defect, Error};
    use crate::{analyse, solve_graded, Field, Flux, FluxFamily, GradedRegime, Regime};

    fn cubic(gamma: f64) -> crate::ExprFlux {
        FluxFamily::load("cubic")
            .unwrap()
            .instantiate(&[("gamma".into(), gamma)])
            .unwrap()
    }

    fn other_flux(e: Error) -> (f64, f64, f64) {
        match e {
            Error::MalformedSolution {
                defect:
                    Defect::OtherFlux {
                        phi, was, given, ..
                    },
            } => (phi, was, given),
            other => panic!("not a flux mismatch: {other:?}"),
        }
    }

    /// A solution evaluated with another flux: on the 50 x 41 grid of the crate example
    /// (psi_A = 0.2, S_r = 0.5, gamma = 0.9, evaluated with gamma = 0.1) the values were
    /// wrong by up to 1.0 and came back `Ok`; now every point is refused, naming the values.
    #[test]
    fn a_solution_refuses_another_flux() {
        let (f9, f1) = (cubic(0.9), cubic(0.1));
        let sol = solve_graded(&f9, &analyse(&f9).unwrap(), 0.2, 0.5).unwrap();
        let xi_end = sol.f.xi.max(1.0) * 1.5;
        for i in 0..50 {
            for j in 0..41 {
                let (xi, psi) = (xi_end * i as f64 / 49.0, j as f64 / 40.0);
                assert!(sol.phi_at(&f9, xi, psi).is_ok(), "({xi}, {psi})");
                let e = sol.phi_at(&f1, xi, psi).unwrap_err();
                let (phi, was, given) = other_flux(e);
                assert_eq!(was.to_bits(), f9.f(phi).to_bits());
                assert_eq!(given.to_bits(), f1.f(phi).to_bits());
            }
        }
        assert!(sol.mass_at(&f1, 1.0).is_err() && sol.profile_at(&f1, 1.0).is_err());
        let msg = sol.phi_at(&f1, 1.0, 0.5).unwrap_err().to_string();
        assert!(msg.contains("computed for another flux"), "{msg}");
    }

    /// The analysis of another flux: solve_graded(gamma = 0.9, analysis of gamma = 0.1)
    /// returned Ok(Convex), though the problem is non-convex-semi-shock; now refused.
    #[test]
    fn a_solve_refuses_the_analysis_of_another_flux() {
        let (f9, f1) = (cubic(0.9), cubic(0.1));
        let right = solve_graded(&f9, &analyse(&f9).unwrap(), 0.2, 0.5).unwrap();
        assert_eq!(
            Regime::Graded(right.regime),
            Regime::Graded(GradedRegime::NonConvexSemiShock)
        );
        let e = solve_graded(&f9, &analyse(&f1).unwrap(), 0.2, 0.5).unwrap_err();
        other_flux(e);
        let e = crate::solve_homogeneous(&f9, &analyse(&f1).unwrap(), 0.5, 0.5).unwrap_err();
        other_flux(e);
        let e = crate::graded::graded_regime(&f9, &analyse(&f1).unwrap(), 0.2).unwrap_err();
        other_flux(e);
    }

    /// Speeds in the fan are of order S_r |F'| ~ 0.5 and its state is a root of F' found to
    /// a few ulps: 1e-12 is a thousand times the rounding.
    const FAN_SPEED_TOL: f64 = 1e-12;

    /// A Riemann solution evaluated in its fan with another flux: refused, wrapped in
    /// RiemannError::Flux; with its own flux, the fan state has -S_r F'(phi) = psi / xi.
    #[test]
    fn a_riemann_solution_refuses_another_flux() {
        use crate::riemann::{solve_riemann, RiemannError};
        let (f9, f1) = (cubic(0.9), cubic(0.1));
        let sol = solve_riemann(&f9, 0.0, 1.0, 0.5).unwrap();
        let fan = sol.waves.iter().find(|w| w.speed_lo < w.speed_hi).unwrap();
        let s = 0.5 * (fan.speed_lo + fan.speed_hi);
        let phi = sol.phi_at(&f9, 1.0, s).unwrap();
        assert!((-0.5 * f9.df(phi) - s).abs() < FAN_SPEED_TOL, "phi {phi}");
        match sol.phi_at(&f1, 1.0, s) {
            Err(RiemannError::Flux(e)) => {
                other_flux(e);
            }
            other => panic!("{other:?}"),
        }
    }

    /// The tolerance separates a parameter change of 1e-8 from the same flux: gamma
    /// moved by 1e-8 is refused, gamma itself passes.
    #[test]
    fn a_small_parameter_change_is_another_flux() {
        let a = analyse(&cubic(0.9)).unwrap();
        assert!(a.check_flux(&cubic(0.9)).is_ok());
        other_flux(a.check_flux(&cubic(0.9 + 1e-8)).unwrap_err());
    }
}
