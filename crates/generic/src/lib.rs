//! segflux-generic: everything that works for any segregation flux F(phi).
//!
//! The model is the steady, non-diffuse segregation equation of Gajjar & Gray (2014),
//! eq. (4.3), in mapped coordinates (xi, psi):
//!
//! d(phi)/d(xi) + d(-S_r F(phi))/d(psi) = 0,
//!
//! for any flux F with F(0) = F(1) = 0 and F > 0 inside (2.13). A flux is a [`Flux`]
//! (a Rust type, or a RON family through [`family`]); [`analyse`] gives its key points.
#![warn(missing_docs)]
#![deny(clippy::float_cmp)]

pub mod analysis;
pub mod error;
pub mod expr;
pub mod family;
pub mod field;
pub mod flux;
pub mod graded;
pub mod homogeneous;
pub mod numerics;
pub mod ode;
pub mod riemann;
pub mod solution;
pub mod velocity;

#[cfg(test)]
mod invariants;
#[cfg(test)]
mod sweep;

pub use analysis::{analyse, image_point, oleinik, validate, Admissibility, FluxAnalysis};
pub use error::{Error, Result};
pub use family::{load_flux, ExprFlux, FluxFamily};
pub use field::{Field, Law, Piece, Profile};
pub use flux::{
    characteristic_speed, segregation_velocities, shock_speed, Flux, FnFlux, Quadratic,
    SegregationVelocities,
};
pub use graded::solve_graded;
pub use homogeneous::solve_homogeneous;
pub use solution::{
    ChebCurve, GradedRegime, GradedSolution, HomogeneousRegime, HomogeneousSolution, Point, Wave,
    WaveKind,
};
pub use velocity::VelocityProfile;
