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
//! with Phi_k = 0 at the base psi = 0 and the surface psi = 1. With two species and
//! g = A (1 - gamma phi_s) this is the paper's (4.3) with the cubic (3.4) for phi = phi_s.
#![warn(missing_docs)]
#![deny(clippy::float_cmp)]

pub mod analysis;
pub mod error;
pub mod exact;
pub mod inflow;
pub mod law;
pub mod mixture;
pub mod observables;
pub mod solver;
pub mod speeds;

#[cfg(test)]
mod tests;

pub use analysis::{analyse, Hyperbolicity, MostElliptic, Umbilic};
pub use error::{Error, Result};
pub use exact::{ExactShock, TernaryExact};
pub use inflow::{MixInflow, MixLayer};
pub use mixture::{load_mixture, Mixture, MixtureFamily, MixtureSpec, Pair, PairSpec};
pub use observables::{FinalLayer, Observables};
pub use segflux_fv::{Grid, Limiter, Order};
pub use solver::{
    simulate, EllipticEvent, EllipticPolicy, MixConfig, MixRun, MixSolver, MixStation, MixStats,
};
pub use speeds::{speeds, Class, Speeds};
