//! segflux-generic: everything that works for any segregation flux F(phi).
#![warn(missing_docs)]
#![deny(clippy::float_cmp)]

pub mod expr;
pub mod ode;
