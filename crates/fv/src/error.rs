//! The error type of segflux-fv.

use segflux_generic::error::{Naming, Num, OwnNames};
use segflux_generic::ode::OdeError;

/// Everything that can go wrong in segflux-fv, with the values that explain it.
///
/// Messages name the inputs by their fields (`cells`, `xi_end`, `max_steps`, ...);
/// [`Error::message_with`] writes them a front end's way.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A problem in the flux or the exact solution (segflux-generic).
    #[error(transparent)]
    Generic(#[from] segflux_generic::Error),
    /// A numeric parameter is outside the range the solver accepts.
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    InvalidParameter {
        /// Name of the parameter: a field (`cells`, `cfl`, `xi_end`), written through
        /// [`Error::message_with`], or a quantity of the paper (`S_r`, `D_r`).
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
        /// ([`segflux_expr::excerpt`]).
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
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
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
    /// A station asked for lies beyond the end of the march, where no profile is made.
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    StationBeyondEnd {
        /// The station.
        station: f64,
        /// Where the march ends.
        xi_end: f64,
    },
    /// A file could not be read.
    #[error("cannot read `{path}`: {message}")]
    Io {
        /// The path.
        path: String,
        /// The operating-system message.
        message: String,
    },
}

impl Error {
    /// The message with every field it names written by `names` ([`Naming`]);
    /// `message_with(&OwnNames)` is the [`std::fmt::Display`] form.
    pub fn message_with(&self, names: &dyn Naming) -> String {
        match self {
            Error::Generic(e) => e.message_with(names),
            other => other.named(names).unwrap_or_else(|| other.to_string()),
        }
    }

    /// The message of a variant that names a field; `None` for the others.
    fn named(&self, names: &dyn Naming) -> Option<String> {
        Some(match self {
            Error::InvalidParameter {
                name: field,
                value,
                requirement,
            } => format!(
                "{} = {value} is not allowed: {requirement}",
                names.field(field)
            ),
            Error::TooManySteps {
                xi_end,
                steps,
                step,
                cells,
                max_steps,
            } => format!(
                "reaching xi = {xi_end} needs about {steps} steps of {step:e} (CFL limit with \
                 {cells} cells), more than the limit of {max_steps}; use fewer cells, a \
                 shorter {}, or raise the step limit ({})",
                names.field("xi_end"),
                names.field("max_steps")
            ),
            Error::StationBeyondEnd { station, xi_end } => format!(
                "cannot read {}: the station lies beyond {} {}, where the march stops",
                names.argument("stations", &Num(*station).to_string()),
                names.field("xi_end"),
                Num(*xi_end)
            ),
            _ => return None,
        })
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_fields_and_a_front_end_names_them_its_way() {
        let flags = |word: &str| match word {
            "xi_end" => "<xi-end>".to_string(),
            "max_steps" => "<max-steps>".to_string(),
            other => other.to_owned(),
        };
        let e = Error::TooManySteps {
            xi_end: 10.0,
            steps: 2000.0,
            step: 0.005,
            cells: 100,
            max_steps: 10,
        };
        assert!(
            e.to_string().ends_with(
                "more than the limit of 10; use fewer cells, a shorter xi_end, or raise the \
                 step limit (max_steps)"
            ),
            "{e}"
        );
        assert!(
            e.message_with(&flags).ends_with(
                "more than the limit of 10; use fewer cells, a shorter <xi-end>, or raise the \
                 step limit (<max-steps>)"
            ),
            "{}",
            e.message_with(&flags)
        );
        let e = non_negative("xi_end", -1.0).unwrap_err();
        assert_eq!(
            e.to_string(),
            "xi_end = -1 is not allowed: it must be >= 0 and finite"
        );
        assert_eq!(
            e.message_with(&flags),
            "<xi-end> = -1 is not allowed: it must be >= 0 and finite"
        );
        // Errors of segflux-generic inside are named the same way.
        let e = Error::from(segflux_generic::Error::NotPositiveFinite {
            name: "xi_end".into(),
            value: 0.0,
        });
        assert_eq!(
            e.message_with(&flags),
            "<xi-end> = 0 must be positive and finite"
        );
    }
}
