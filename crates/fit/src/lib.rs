//! segflux-fit: which flux, and which parameters, fit measured segregation data.
//!
//! Given concentration profiles phi at stations xi (or observables such as the distance
//! xi_B at which the first small particle reaches the base, (6.3)), the fit finds the flux
//! family parameters, S_r, D_r and the inflow parameter that minimise the weighted sum of
//! squares between the data and a forward model, the exact non-diffuse solution of
//! Gajjar & Gray (2014), sections 5-6, or the finite-volume solution of (2.18) with
//! diffusion; it reports standard errors, correlations, 95 % profile-likelihood intervals,
//! chi^2, AIC/BIC and identifiability warnings.
//!
//! ```
//! use std::collections::BTreeMap;
//! use segflux_fit::{data::parse_observables, Data, Fit, InflowKind, ModelKind, Problem};
//! use segflux_generic::FluxFamily;
//! // Section 6.3: xi_B = 0.17, xi_C = 0.53 with psi_A = 0.374; gamma and S_r free.
//! let data = Data::Observables(
//!     parse_observables("6.3", "name,value,sigma\nB.xi,0.17,0.01\nC.xi,0.53,0.01\n").unwrap(),
//! );
//! let problem = Problem::new(FluxFamily::load("cubic").unwrap(), InflowKind::Graded, None,
//!                            ModelKind::Exact);
//! let values = BTreeMap::from([("gamma".to_string(), 0.3), ("sr".to_string(), 1.0),
//!                              ("dr".to_string(), 0.0), ("psi_a".to_string(), 0.374)]);
//! let fit = Fit::new(&problem, &data, values, &["gamma".into(), "sr".into()]).unwrap();
//! let r = fit.run().unwrap();
//! assert!((r.parameters[0].value - 0.4631).abs() < 1e-4);
//! ```
#![warn(missing_docs)]
#![deny(clippy::float_cmp)]

pub mod average;
pub mod compare;
pub mod data;
pub mod error;
pub mod fit;
pub mod lm;
pub mod model;
pub mod path;
pub mod request;
pub mod testing;

pub use data::{read_observables, read_profiles, Data, Measurement, Observables, Profiles, Sample};
pub use error::{Error, Result};
pub use fit::{Estimate, Fit, FitResult, Interval, IntervalEnd};
pub use model::{GivenInflow, InflowKind, ModelKind, Problem};
pub use request::{InflowSource, ModelChoice, Request, Setup};
