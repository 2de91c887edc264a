//! The error type of segflux-track.

use segflux_generic::error::{Naming, OwnNames};

/// Everything that can go wrong in front tracking, with the values that explain it.
///
/// Messages name the inputs by their fields (`delta`, `xi_end`, `sr`, `phi0`, `psi_a`,
/// `inflow`); [`Error::message_with`] writes them a front end's way.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The node spacing `delta` of F_delta is outside (0, 0.1].
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    BadDelta {
        /// The value given.
        value: f64,
    },
    /// `xi_end` is negative or not finite.
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    BadXiEnd {
        /// The value given.
        value: f64,
    },
    /// S_r (the field `sr`) is not positive and finite.
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    BadSr {
        /// The value given.
        value: f64,
    },
    /// An evaluation point outside the solved range.
    #[error("({xi}, {psi}) is outside the tracked domain xi in [0, {xi_end}], psi in [0, 1]")]
    BadPoint {
        /// xi.
        xi: f64,
        /// psi.
        psi: f64,
        /// The end of the run.
        xi_end: f64,
    },
    /// The run needs more fronts or interactions than the cap.
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    TooMany {
        /// `fronts` or `interactions`.
        what: &'static str,
        /// The count reached.
        count: usize,
        /// The cap.
        limit: usize,
        /// Where the run stopped.
        xi: f64,
    },
    /// The inflow profile is not valid.
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    Inflow {
        /// The input the inflow came from: `phi0`, `psi_a`, `layers`, `formula`, or `inflow`
        /// (a file, or a table), written through [`Error::message_with`].
        field: String,
        /// The file it was read from, if it was.
        path: Option<String>,
        /// What is wrong (with the line of a CSV table: `line 3: ...`).
        message: String,
    },
    /// The flux is not of class (2.13) or cannot be evaluated.
    #[error(transparent)]
    Flux(#[from] segflux_generic::Error),
}

impl Error {
    /// The message with every field it names written by `names` ([`Naming`]);
    /// `message_with(&OwnNames)` is the [`std::fmt::Display`] form.
    pub fn message_with(&self, names: &dyn Naming) -> String {
        match self {
            Error::Flux(e) => e.message_with(names),
            other => other.named(names).unwrap_or_else(|| other.to_string()),
        }
    }

    /// The message of a variant that names a field; `None` for the others.
    fn named(&self, names: &dyn Naming) -> Option<String> {
        Some(match self {
            Error::BadDelta { value } => format!(
                "{} = {value} must lie in (0, 0.1]: the node spacing of the piecewise-linear \
                 flux F_delta (at most 0.1, so that F_delta resolves F; 1/4096 is fine, 1e-5 \
                 means ~10^5 nodes)",
                names.field("delta")
            ),
            Error::BadXiEnd { value } => {
                format!(
                    "{} = {value} must be finite and >= 0",
                    names.field("xi_end")
                )
            }
            Error::BadSr { value } => {
                format!(
                    "{} = {value} must be positive and finite",
                    names.field("sr")
                )
            }
            Error::TooMany {
                what,
                count,
                limit,
                xi,
            } => format!(
                "front tracking stopped at xi = {xi}: {count} {what} reached the cap of \
                 {limit} (use a larger {} or a shorter {})",
                names.field("delta"),
                names.field("xi_end")
            ),
            Error::Inflow {
                field,
                path,
                message,
            } => match path {
                Some(p) => format!("{} {p}: {message}", names.field(field)),
                None => format!("{}: {message}", names.field(field)),
            },
            _ => return None,
        })
    }
}

/// Result alias of this crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;
