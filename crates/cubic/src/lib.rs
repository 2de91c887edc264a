//! segflux-cubic: every closed-form result of Gajjar & Gray (2014) for the cubic flux family
//! (3.4),
//!
//! F(phi) = A_g phi (1 - phi)(1 - g phi),   g = gamma in [0, 1],
//!
//! returned in the *generic* crate's types ([`segflux_generic::FluxAnalysis`],
//! [`segflux_generic::HomogeneousSolution`], [`segflux_generic::GradedSolution`]), so the
//! verification crate compares the two engines like with like.
//!
//! - Section 3 ([`analysis`]): [`Cubic`] (a [`segflux_generic::Flux`] with exact
//!   derivatives), A_g and phi_max, phi_inf (3.5), the image point (3.7), phi_C (3.8),
//!   phi_D (3.9), the velocities (3.1).
//! - Section 5 ([`homogeneous`]): the homogeneous inflow problem, figure 8.
//! - Section 6 ([`graded`]): the normally graded inflow problem, figure 11, with phi_F of
//!   (6.9) as a root of a cubic polynomial, the semi-shock DE (6.18), the shock EF
//!   (6.24)-(6.25), the regime boundary (6.26) and the ratios (6.28), (6.29).
//! - Section 6.4 ([`velocity`]): Bagnold (6.35) and exponential (6.30) coordinates.
//!
//! Every formula was re-derived before it was coded; where the printed text needed a
//! correction or a non-obvious reading, the function's doc comment says so ("Note on the
//! paper").
//!
//! ```
//! let s = segflux_cubic::solve_homogeneous(0.35, 0.5, 0.5).unwrap();
//! // (5.14): xi_F = 1 / (S_r A_g (1 - g phi0)).
//! let a = segflux_cubic::scale(0.35);
//! assert!((s.xi_f - 1.0 / (0.5 * a * (1.0 - 0.35 * 0.5))).abs() < 1e-12);
//! ```
#![warn(missing_docs)]
#![deny(clippy::float_cmp)]

pub mod analysis;
pub mod engine;
pub mod error;
pub mod graded;
pub mod homogeneous;
pub mod velocity;

#[cfg(test)]
mod testing;

#[cfg(test)]
mod model_tests;

pub use analysis::{
    analyse, image_point, phi_c, phi_d, phi_inf, phi_max, scale, segregation_velocities, Cubic,
};
pub use error::{Error, Result};
pub use graded::{
    gamma_from_ratio, graded_boundary, graded_lower_limit, graded_regime, phi_f, ratio_xi_c_xi_b,
    solve_graded,
};
pub use homogeneous::{homogeneous_regime, solve_homogeneous};
pub use velocity::{bagnold_psi, bagnold_u, bagnold_z, exponential_psi, exponential_z};
