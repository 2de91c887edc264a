//! The fully developed profile far downstream with diffusion: zero net normal flux,
//! S_r F(phi) = -D_r dphi/dz, (2.18) without the xi derivative, with the mass fixed by the
//! inflow. Integrated independently of the finite-volume solver (DOP853 of segflux-generic)
//! so that the solver can be checked against it.

use segflux_generic::numerics::brent;
use segflux_generic::ode::{integrate, OdeOptions, OdeSolution};
use segflux_generic::{analyse, Flux};

use crate::diffusion::Diffusivity;
use crate::error::{Error, Result};
use crate::grid::{gauss_average, Grid};

/// Points of [0, 1] where D_r(phi) is checked to be positive (the ODE divides by it).
const POSITIVITY_POINTS: usize = 1024;
/// Bracket expansions allowed when searching the height of the reference point: each
/// doubles the bracket, so 30 reach |z*| ~ 1e9, where the profile is a pure phase to
/// rounding anyway.
const BRACKET_EXPANSIONS: usize = 30;

/// The fully developed profile phi(z): two ODE solutions from the height z* where
/// phi = phi_max (where the profile is steepest), one down to the base and one up to the
/// surface. z* is fixed by the mass, the depth integral of phi.
#[derive(Debug, Clone)]
pub struct Balance {
    /// Height where phi = phi_max (may lie outside [0, 1] for nearly pure flows).
    pub z_star: f64,
    /// phi at z*.
    pub phi_star: f64,
    /// The depth integral of u phi (of phi for plug flow).
    pub mass: f64,
    down: OdeSolution<2>,
    up: OdeSolution<2>,
}

impl Balance {
    /// phi at height z in [0, 1].
    pub fn phi(&self, z: f64) -> f64 {
        if z <= self.z_star {
            self.down.eval(z)[0]
        } else {
            self.up.eval(z)[0]
        }
    }

    /// Cell averages on `grid`, in z (5-point Gauss-Legendre per cell; in mapped coordinates
    /// of plug flow z = psi).
    pub fn cell_averages(&self, grid: &Grid) -> Vec<f64> {
        grid.z_edges()
            .windows(2)
            .map(|w| gauss_average(w[0], w[1], |z| self.phi(z)))
            .collect()
    }
}

/// The pair of solutions from z* = `z_star` and the mass they give.
fn shoot<F: Flux + ?Sized>(
    flux: &F,
    sr: f64,
    d: &Diffusivity,
    u: &dyn Fn(f64) -> f64,
    phi_star: f64,
    z_star: f64,
) -> Result<(OdeSolution<2>, OdeSolution<2>, f64)> {
    let rhs = |z: f64, y: &[f64; 2]| {
        let p = y[0].clamp(0.0, 1.0);
        [-sr * flux.f(p) / d.at(p), u(z.clamp(0.0, 1.0)) * p]
    };
    let opts = OdeOptions::default();
    let down = integrate(rhs, z_star, [phi_star, 0.0], 0.0, &opts)?;
    let up = integrate(rhs, z_star, [phi_star, 0.0], 1.0, &opts)?;
    let mass = up.y_end()[1] - down.y_end()[1];
    Ok((down, up, mass))
}

/// The fully developed profile for segregation number `sr`, diffusivity `d` (> 0 on
/// [0, 1]) and depth-integrated concentration `mass` in (0, 1), for plug flow (z = psi).
pub fn fully_developed<F: Flux + ?Sized>(
    flux: &F,
    sr: f64,
    d: &Diffusivity,
    mass: f64,
) -> Result<Balance> {
    fully_developed_with(flux, sr, d, mass, &|_| 1.0)
}

/// [`fully_developed`] for a velocity profile u(z), scaled so that its integral over the
/// depth is 1: the balance S_r F = -D_r dphi/dz is the same ODE in z whatever u is, but the
/// conserved mass is the volume-flux-weighted integral of u phi over z (psi = integral of u).
pub fn fully_developed_with<F: Flux + ?Sized>(
    flux: &F,
    sr: f64,
    d: &Diffusivity,
    mass: f64,
    u: &dyn Fn(f64) -> f64,
) -> Result<Balance> {
    crate::error::positive("S_r", sr)?;
    if !(mass > 0.0 && mass < 1.0) {
        return Err(Error::Balance {
            reason: format!(
                "the mass {mass} must lie in (0, 1): a pure phase has no diffusive balance"
            ),
        });
    }
    for i in 0..=POSITIVITY_POINTS {
        let phi = i as f64 / POSITIVITY_POINTS as f64;
        let v = d.at(phi);
        if !(v > 0.0 && v.is_finite()) {
            return Err(Error::Balance {
                reason: format!(
                    "D_r({phi}) = {v}: the balance S_r F = -D_r dphi/dz needs D_r > 0 on [0, 1]"
                ),
            });
        }
    }
    let phi_star = analyse(flux)?.phi_max;
    let mut first_err: Option<Error> = None;
    let mut h = |z: f64| match shoot(flux, sr, d, u, phi_star, z) {
        Ok((_, _, m)) => m - mass,
        Err(e) => {
            first_err.get_or_insert(e);
            f64::NAN
        }
    };
    let (mut lo, mut hi) = (-1.0, 2.0);
    let mut expansions = 0;
    while h(lo) > 0.0 || h(hi) < 0.0 {
        let w = hi - lo;
        lo -= w;
        hi += w;
        expansions += 1;
        if expansions > BRACKET_EXPANSIONS {
            if let Some(e) = first_err {
                return Err(e);
            }
            return Err(Error::Balance {
                reason: format!(
                    "no height z* of phi_max in [{lo:e}, {hi:e}] gives the mass {mass} after {BRACKET_EXPANSIONS} widenings of the bracket"
                ),
            });
        }
    }
    let z_star = brent("height of phi_max in the balance profile", lo, hi, &mut h);
    if let Some(e) = first_err {
        return Err(e);
    }
    let z_star = z_star?;
    let (down, up, m) = shoot(flux, sr, d, u, phi_star, z_star)?;
    Ok(Balance {
        z_star,
        phi_star,
        mass: m,
        down,
        up,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use segflux_generic::Quadratic;

    /// The logistic closed form for the quadratic flux with constant D_r (Gray & Chugunov
    /// 2006): phi = 1 / (1 + exp(Pe (z - z0))), Pe = S_r / D_r, z0 fixed by the mass.
    fn logistic_z0(pe: f64, mass: f64) -> f64 {
        // mass(z0) = 1 - [ln(1 + e^{Pe(1 - z0)}) - ln(1 + e^{-Pe z0})] / Pe, increasing.
        let m = |z0: f64| {
            let l = |x: f64| x.max(0.0) + (-x.abs()).exp().ln_1p();
            1.0 - (l(pe * (1.0 - z0)) - l(-pe * z0)) / pe
        };
        let (mut a, mut b) = (-10.0, 10.0);
        for _ in 0..200 {
            let c = 0.5 * (a + b);
            if m(c) < mass {
                a = c;
            } else {
                b = c;
            }
        }
        0.5 * (a + b)
    }

    /// DOP853 at rtol 1e-12 integrates phi to ~1e-12 and the mass with it; the root of the
    /// mass condition then places z* to ~1e-12 / phi', so 1e-9 is a safe bound on phi.
    const BALANCE_TOL: f64 = 1e-9;

    #[test]
    fn quadratic_balance_is_the_logistic_profile() {
        for (sr, dr, mass) in [(1.0, 0.1, 0.5), (1.0, 0.1, 0.3), (2.0, 0.05, 0.7)] {
            let b = fully_developed(&Quadratic, sr, &Diffusivity::Constant(dr), mass).unwrap();
            let pe = sr / dr;
            let z0 = logistic_z0(pe, mass);
            for i in 0..=50 {
                let z = i as f64 / 50.0;
                let exact = 1.0 / (1.0 + (pe * (z - z0)).exp());
                assert!(
                    (b.phi(z) - exact).abs() < BALANCE_TOL,
                    "S_r {sr} D_r {dr} mass {mass} z {z}: {} vs {exact}",
                    b.phi(z)
                );
            }
            assert!((b.mass - mass).abs() < BALANCE_TOL);
        }
    }

    #[test]
    fn balance_rejects_bad_input() {
        let d = Diffusivity::Constant(0.1);
        assert!(matches!(
            fully_developed(&Quadratic, 1.0, &d, 1.0),
            Err(Error::Balance { .. })
        ));
        assert!(matches!(
            fully_developed(&Quadratic, 1.0, &Diffusivity::None, 0.5),
            Err(Error::Balance { .. })
        ));
        let vanishing = Diffusivity::formula("0.1 * phi").unwrap();
        assert!(matches!(
            fully_developed(&Quadratic, 1.0, &vanishing, 0.5),
            Err(Error::Balance { .. })
        ));
    }
}
