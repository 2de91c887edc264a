//! The seam between the generic core and the engines and checks built on it.
//!
//! A closed-form engine ([`Engine`], implemented by segflux-cubic's `Cubic`) returns its
//! results in the generic crate's own solution types, so that every consumer (the field,
//! the profiles, the CLI, the plots) handles both engines alike; the verification crate
//! (segflux-verify) then compares the two engines wave by wave and point by point. This
//! module is everything such a crate needs beyond the user API at the crate root, and the
//! promise that these items keep their meaning:
//!
//! - **Building solutions**: [`GradedSolution`], [`HomogeneousSolution`], [`Wave`],
//!   [`WaveKind`], [`Point`], [`ChebCurve`] and the regimes; [`WaveName`], the typed name
//!   by which the engines, the field and the checks address a wave; [`PinchedParts`], the
//!   extra parts of the pinched graded structure.
//! - **Sampling waves identically**: curved waves are sampled at [`wave_params`] (uniform
//!   in the wave's parameter, [`WAVE_SAMPLES`] points), and Chebyshev pieces have degree
//!   [`CURVE_DEGREE`], so the engines' waves compare point by point.
//! - **Root finding with the core's conventions**: [`brent`] and [`newton_bracketed`],
//!   which return the core's typed errors (iteration cap, no bracket) with what and where.
//! - **Argument checks and error data**: [`check_unit`], [`check_positive`] and
//!   [`Structure`] (the solution structure of a [`Error::NotCovered`]).
//!
//! What is neither here nor at the crate root is an implementation detail of the generic
//! engine that may change without notice, even where a module still shows it.

pub use crate::error::{check_positive, check_unit, Defect, Error, Structure};
pub use crate::fingerprint::FluxFingerprint;
pub use crate::model::{Engine, Regime};
pub use crate::numerics::{brent, newton_bracketed};
pub use crate::solution::{
    wave_params, ChebCurve, GradedRegime, GradedSolution, HomogeneousRegime, HomogeneousSolution,
    PinchedParts, Point, Wave, WaveKind, WaveName, CURVE_DEGREE, WAVE_SAMPLES,
};
