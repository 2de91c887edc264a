//! The error type of segflux-fv.

use segflux_generic::ode::OdeError;

/// Everything that can go wrong in segflux-fv, with the values that explain it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A problem in the flux or the exact solution (segflux-generic).
    #[error(transparent)]
    Generic(#[from] segflux_generic::Error),
    /// A numeric parameter is outside the range the solver accepts.
    #[error("{name} = {value} is not allowed: {requirement}")]
    InvalidParameter {
        /// Name of the parameter as the user knows it (`S_r`, `D_r`, `cells`, ...).
        name: String,
        /// The value given.
        value: f64,
        /// What it must satisfy.
        requirement: String,
    },
    /// A diffusivity formula D(phi) does not parse.
    #[error("{what}, column {column}: {message}\n  {excerpt}\n  {caret}")]
    Formula {
        /// Which formula (`diffusivity D(phi)`).
        what: String,
        /// The formula, or at most 60 characters each side of the column of a long one
        /// ([`segflux_generic::expr::excerpt`]).
        excerpt: String,
        /// 1-based column of the problem.
        column: usize,
        /// What the parser said.
        message: String,
        /// A caret line pointing at the column.
        caret: String,
    },
    /// A diffusivity formula is negative or not finite somewhere in [0, 1].
    #[error("diffusivity D(phi) = `{formula}` is {value} at phi = {phi}; it must be finite and >= 0 on [0, 1]")]
    BadDiffusivity {
        /// The formula.
        formula: String,
        /// Where.
        phi: f64,
        /// The value there.
        value: f64,
    },
    /// The run would need more steps than allowed.
    #[error("reaching xi = {xi_end} needs about {steps} steps of {step:e} (CFL limit with {cells} cells), more than the limit of {max_steps}; use fewer cells, a shorter xi-end, or raise the step limit (--max-steps)")]
    TooManySteps {
        /// Requested end station.
        xi_end: f64,
        /// Estimated number of steps.
        steps: f64,
        /// Step size in xi.
        step: f64,
        /// Number of cells.
        cells: usize,
        /// The limit.
        max_steps: usize,
    },
    /// The Picard iteration for a concentration-dependent diffusivity did not converge.
    #[error("Picard iteration for D(phi) did not converge at xi = {xi}: change {change:e} after {iterations} iterations (tolerance {tolerance:e}); use more cells or a smaller CFL number")]
    PicardNotConverged {
        /// Station where it failed.
        xi: f64,
        /// Iterations done.
        iterations: usize,
        /// Last max-norm change.
        change: f64,
        /// The tolerance.
        tolerance: f64,
    },
    /// The state became NaN or infinite (a flux or diffusivity that misbehaves in [0, 1]).
    #[error("the concentration became non-finite at xi = {xi} (cell {cell}); check the flux and diffusivity formulas on [0, 1]")]
    NonFinite {
        /// Station.
        xi: f64,
        /// First offending cell.
        cell: usize,
    },
    /// The fully developed balance profile could not be computed.
    #[error("fully developed profile: {reason}")]
    Balance {
        /// Why.
        reason: String,
    },
    /// ODE integration failed in the fully developed balance profile.
    #[error("fully developed profile: {0}")]
    Ode(#[from] OdeError),
    /// A file could not be read.
    #[error("cannot read `{path}`: {message}")]
    Io {
        /// The path.
        path: String,
        /// The operating-system message.
        message: String,
    },
}

/// Result alias of this crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// `value` must be positive and finite.
pub(crate) fn positive(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(Error::InvalidParameter {
            name: name.to_string(),
            value,
            requirement: "it must be positive and finite".to_string(),
        })
    }
}

/// `value` must be >= 0 and finite.
pub(crate) fn non_negative(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(Error::InvalidParameter {
            name: name.to_string(),
            value,
            requirement: "it must be >= 0 and finite".to_string(),
        })
    }
}
