//! segflux-numerics: the numerical building blocks of segflux, with no knowledge of
//! segregation.
//!
//! - [`root`]: bracketed scalar solvers (Brent, safeguarded Newton) that report their
//!   iteration counts, and every sign change of a smooth function on an interval (Chebyshev
//!   interpolation with colleague-matrix eigenvalues from faer, polished by bracketing);
//! - [`ode`]: DOP853 (Dormand & Prince 8(5,3)) with a dense output of order 7, on which the
//!   callers locate events by root finding in the dense output.
//!
//! Every failure is a typed [`Error`] (or [`ode::OdeError`]) carrying what was being
//! solved, where, and the iterations or steps spent.
#![warn(missing_docs)]
#![deny(clippy::float_cmp)]

mod error;
pub mod ode;
pub mod root;

pub use error::{Error, Result};
pub use ode::{integrate, OdeError, OdeOptions, OdeSolution, OdeStats};
pub use root::{
    brent, brent_root, newton_bracketed, newton_root, sign_changes, Root, ROOT_MAX_ITER,
    ROOT_X_ATOL, ROOT_X_RTOL,
};
