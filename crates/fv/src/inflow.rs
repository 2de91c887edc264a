//! Inflow profiles phi(0, psi): segflux-generic's [`Inflow`], the one inflow vocabulary of
//! every engine (homogeneous (5.1), normally graded (6.1), layers, a formula in psi, or a
//! table), re-exported here.

pub use segflux_generic::inflow::{Inflow, Interpolation, Layer, Table};
