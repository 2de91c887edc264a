//! segflux-mix: polydisperse particle-size segregation, N species with asymmetric pairwise
//! fluxes (the extension the paper's section 7 points to: Gray & Ancey 2011, J. Fluid
//! Mech. 678, 535-588).
//!
//! Species are ordered smallest first, with concentrations phi_k >= 0 summing to 1. Each
//! pair (large L, small s) has a pair flux P = rate g(phi) phi_L phi_s, and in mapped
//! coordinates (4.2)
//!
//! ```text
//! d phi_k / d xi + S_r d Phi_k / d psi = 0,   Phi_k = sum_{k large} P - sum_{k small} P,
//! ```
//!
//! with Phi_k = 0 at the base psi = 0 and the surface psi = 1: the large species of a pair
//! rises, the small one sinks. With two species and g = A (1 - gamma phi_s) this is the
//! paper's (4.3) with the cubic (3.4) for phi = phi_s (the fines' flux is -P = -F).
//!
//! * [`mod@mixture`]: mixture files and instantiation, fluxes and the exact Jacobian;
//!   [`law`]: the pair laws and their validation on the simplex; [`inflow`]: inflows;
//! * [`mod@speeds`] and [`analysis`]: wave speeds, the hyperbolicity map, umbilic points;
//! * [`solver`]: the finite-volume march (HLL, MUSCL, SSP-RK2, implicit diffusion),
//!   positive, sum-preserving and conservative, with the elliptic policy;
//! * [`observables`]: final layers, purity distances; [`exact`]: the exact ternary
//!   homogeneous solution for constant rates.
//!
//! ```
//! use segflux_mix::{analyse, simulate, Grid, MixConfig, MixInflow, Mixture, Order, TernaryExact};
//!
//! // Three sizes, constant rates increasing with the size ratio (Gray & Ancey's linear theory).
//! let mix = Mixture::from_pairs(
//!     "ternary",
//!     &["fine", "medium", "coarse"],
//!     &[("medium", "fine", 1.0, "1"), ("coarse", "fine", 2.5, "1"), ("coarse", "medium", 1.5, "1")],
//!     &[],
//! )?;
//! assert!(analyse(&mix, 50)?.hyperbolic);
//!
//! let u0 = [0.3, 0.3, 0.4];
//! let run = simulate(
//!     &mix,
//!     Grid::uniform(100)?,
//!     &MixInflow::Uniform(u0.to_vec()),
//!     MixConfig::new(1.0).order(Order::Second),
//!     1.0,
//!     &[],
//!     &mut |_| {},
//! )?;
//! assert!(run.stats.mass_drift < 1e-13 && run.stats.phi_min >= 0.0);
//! // Fines at the base, coarse at the surface, each layer as thick as its inflow mass.
//! assert_eq!(run.observables.order, vec![0, 1, 2]);
//! let exact = TernaryExact::new(&mix, &u0, 1.0)?;
//! assert!((exact.fines_pure.1 - 0.3).abs() < 1e-12);
//! # Ok::<(), segflux_mix::Error>(())
//! ```
#![warn(missing_docs)]
#![deny(clippy::float_cmp)]

pub mod analysis;
pub mod error;
pub mod exact;
pub mod inflow;
pub mod law;
pub mod mixture;
pub mod observables;
pub mod setup;
pub mod solver;
pub mod speeds;

#[cfg(test)]
mod tests;

pub use analysis::{analyse, analyse_checked, Hyperbolicity, MostElliptic, Umbilic};
pub use error::{Error, Result};
pub use exact::{ExactShock, TernaryExact};
pub use inflow::{MixInflow, MixLayer};
pub use mixture::{load_mixture, Mixture, MixtureFamily, MixtureSpec, Pair, PairSpec};
pub use observables::{FinalLayer, Observables};
pub use segflux_fv::{Grid, Limiter, Order};
pub use setup::{ExactComparison, Outcome, Setup};
pub use solver::{
    simulate, EllipticEvent, EllipticPolicy, MixConfig, MixRun, MixSolver, MixStation, MixStats,
};
pub use speeds::{speeds, Class, Speeds};
