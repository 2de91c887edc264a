//! The error type of segflux-track.

/// Everything that can go wrong in front tracking, with the values that explain it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The node spacing of F_delta is outside (0, 0.1].
    #[error("--delta = {value} must lie in (0, 0.1]: the node spacing of the piecewise-linear flux F_delta (at most 0.1, so that F_delta resolves F; 1/4096 is fine, 1e-5 means ~10^5 nodes)")]
    BadDelta {
        /// The value given.
        value: f64,
    },
    /// xi-end is negative or not finite.
    #[error("--xi-end = {value} must be finite and >= 0")]
    BadXiEnd {
        /// The value given.
        value: f64,
    },
    /// S_r is not positive and finite.
    #[error("--sr = {value} must be positive and finite")]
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
    #[error("front tracking stopped at xi = {xi}: {count} {what} reached the cap of {limit} (use a larger --delta or a shorter --xi-end)")]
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
    /// The inflow profile is not valid (the message names the flag and the source).
    #[error("{flag}: {message}")]
    Inflow {
        /// `--phi0`, `--psi-a` or `--inflow FILE`.
        flag: String,
        /// What is wrong.
        message: String,
    },
    /// The flux is not of class (2.13) or cannot be evaluated.
    #[error(transparent)]
    Flux(#[from] segflux_generic::Error),
}

/// Result alias of this crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;
