//! segflux: particle-size segregation with asymmetric flux functions
//! (Gajjar & Gray, J. Fluid Mech. 2014). This package is the command line; the library
//! crates are re-exported here.

pub use segflux_cubic as cubic;
pub use segflux_fit as fit;
pub use segflux_generic as generic;
pub use segflux_verify as verify;

/// The README's Rust examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;

/// The Rust examples of the guide's library page, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../docs/library.md")]
pub struct GuideLibraryDoctests;
