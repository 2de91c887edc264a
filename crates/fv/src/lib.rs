//! segflux-fv: a finite-volume solver for the steady segregation equation of Gajjar & Gray
//! (2014), marched in the downstream coordinate, for any flux F(phi), with or without
//! diffusive remixing.
//!
//! In mapped coordinates (4.2) the steady form of (2.18) is
//!
//! ```text
//! d(phi)/d(xi) + d(-S_r F(phi))/d(psi) = d(D_r dphi/dz)/d(psi),   psi in [0, 1],
//! ```
//!
//! with no net flux through the base and the surface. xi is time-like (section 4), so the
//! solver marches it from the inflow profile at xi = 0, on cells across the depth:
//!
//! * the segregation flux by the exact Godunov flux for -S_r F ([`godunov`]), which is
//!   correct for non-convex F (semi-shocks, section 4);
//! * first order, or second order by MUSCL reconstruction and SSP Runge-Kutta ([`solver`]);
//! * diffusion implicitly, with a constant D_r or a formula D_r(phi) ([`diffusion`]);
//! * inflows: homogeneous (5.1), normally graded (6.1), layers or a formula ([`inflow`]);
//! * the grid uniform in psi, or uniform in z through a stream function psi(z) ([`grid`]);
//! * checks: exact solutions for D_r = 0 ([`exact`]), the fully developed balance
//!   S_r F = -D_r dphi/dz for D_r > 0 ([`balance`]).
//!
//! ```
//! use segflux_fv::{simulate, Config, Grid, Inflow, Order};
//! let flux = segflux_generic::load_flux("cubic", &["gamma=0.9".to_string()]).unwrap();
//! let run = simulate(
//!     &flux,
//!     Grid::uniform(100).unwrap(),
//!     &Inflow::Homogeneous { phi0: 0.5 },
//!     Config::new(0.5).order(Order::Second),
//!     1.0,
//!     &[],
//!     &mut |_| {},
//! )
//! .unwrap();
//! assert!(run.stats.mass_drift < 1e-12);
//! ```
#![warn(missing_docs)]
#![deny(clippy::float_cmp)]

pub mod balance;
pub mod diffusion;
pub mod error;
pub mod exact;
pub mod godunov;
pub mod grid;
pub mod inflow;
pub mod setup;
pub mod solver;

pub use balance::{fully_developed, fully_developed_with, Balance};
pub use diffusion::Diffusivity;
pub use error::{Error, Result};
pub use exact::{exact_cell_averages, l1_error};
pub use godunov::Godunov;
pub use grid::Grid;
pub use inflow::{Inflow, Interpolation, Layer, Table};
pub use setup::{check_march, grid_for, Outcome, Placement, Setup};
pub use solver::{simulate, Config, Limiter, Order, Run, Solver, Station, Stats};
