//! segflux-generic: everything that works for any segregation flux F(phi).
//!
//! The model is the steady, non-diffuse segregation equation of Gajjar & Gray (2014),
//! eq. (4.3), in mapped coordinates (xi, psi):
//!
//! d(phi)/d(xi) + d(-S_r F(phi))/d(psi) = 0,
//!
//! for any flux F with F(0) = F(1) = 0 and F > 0 inside (2.13). A flux is a [`Flux`]
//! (a Rust type, or a RON family through [`family`]); a [`Model`] holds it with its
//! analysis (section 3), solves the homogeneous (section 5) and normally graded (section 6)
//! problems, and its [`Solution`] evaluates the concentration anywhere.
//!
//! ```
//! use segflux_generic::{FluxFamily, Graded, Grid, Model, Regime, GradedRegime};
//!
//! // A RON family (here written inline; `FluxFamily::load("my.ron")` reads a file).
//! let family = FluxFamily::from_ron(
//!     r#"(name: "cubic", formula: "phi * (1 - phi) * (1 - gamma * phi)",
//!         parameters: { "gamma": (default: 0.9, min: 0.0, max: 1.0) })"#,
//!     "example",
//! )?;
//! let model = Model::new(family.instantiate(&[("gamma".into(), 0.9)])?)?;
//! let a = model.analysis();
//! assert!(!a.convex && a.inflections.len() == 1); // one inflection, (3.5)
//!
//! // Figure 10(c): psi_A = 0.2, S_r = 0.5.
//! let sol = model.solve(Graded::new(0.2, 0.5)?)?;
//! assert_eq!(sol.regime(), Regime::Graded(GradedRegime::NonConvexSemiShock));
//!
//! // The field on a grid, and the mass in mapped coordinates, 1 - psi_A at every station.
//! let grid = Grid::uniform(sol.xi_extent(), 50, 41)?;
//! let field = sol.field(&grid)?;
//! assert_eq!(field.phi.len(), 50 * 41);
//! assert!(field.phi.iter().all(|p| (0.0..=1.0).contains(p)));
//! assert!((sol.mass_at(0.7 * sol.xi_extent())? - 0.8).abs() < 1e-9);
//! # Ok::<(), segflux_generic::Error>(())
//! ```
//!
//! The free functions ([`analyse`], [`solve_homogeneous`], [`solve_graded`], the
//! [`Field`] trait) are the engine's building blocks, and the seam the closed-form crate
//! (segflux-cubic, which implements [`Engine`] for its `Cubic`) and the verification crate
//! compare through: they take the flux and its analysis separately, so the caller must pass
//! the analysis of the same flux. [`Model`] makes that impossible to get wrong. What those
//! crates need beyond the crate root is gathered, and documented, in [`seam`].
#![warn(missing_docs)]
#![deny(clippy::float_cmp)]

pub mod analysis;
pub mod error;
pub mod family;
mod field;
pub mod fingerprint;
mod flux;
pub mod graded;
pub mod homogeneous;
pub mod inflow;
pub mod input;
pub mod mirror;
pub mod model;
pub mod numerics;
pub mod riemann;
pub mod rigorous;
pub mod seam;
pub mod solution;
pub mod study;
pub mod velocity;

#[cfg(test)]
mod invariants;
#[cfg(test)]
mod robustness;
#[cfg(test)]
mod sweep;

pub use analysis::{
    analyse, image_point, oleinik, validate, Admissibility, FluxAnalysis, InflectionSide,
};
pub use error::{Error, Result};
pub use family::{load_flux, ExprFlux, FluxFamily};
pub use field::{Field, Law, Piece, Profile};
pub use fingerprint::FluxFingerprint;
pub use flux::{
    characteristic_speed, segregation_velocities, shock_speed, Flux, FnFlux, Quadratic,
    SegregationVelocities,
};
pub use graded::solve_graded;
pub use homogeneous::solve_homogeneous;
pub use inflow::{Inflow, Interpolation, Layer, Table};
pub use model::{
    Engine, Exact, FieldValues, Graded, Grid, Homogeneous, Model, ModelRef, Problem, Regime,
    Solution,
};
pub use solution::{
    ChebCurve, GradedRegime, GradedSolution, HomogeneousRegime, HomogeneousSolution, Point, Wave,
    WaveKind,
};
pub use velocity::VelocityProfile;

/// Formulas, their derivatives and tapes, interval arithmetic and enclosures
/// (segflux-expr).
pub use segflux_expr as expr;
/// Outward-rounded interval arithmetic (segflux-expr).
pub use segflux_expr::interval;
/// The ODE integrator (DOP853 with dense output) of segflux-numerics.
pub use segflux_numerics::ode;
