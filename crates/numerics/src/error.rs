//! The error type of the root finders.

/// A failure of a root finder or of the search for sign changes, with what was being
/// solved and where.
///
/// Not `#[non_exhaustive]`: the crates that map it into their own errors match it
/// exhaustively, so a new variant fails to compile until it is mapped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A root finder found no sign change where one must be.
    #[error("no root of {what} in [{lo}, {hi}]: values {f_lo:e} and {f_hi:e} have the same sign")]
    NoBracket {
        /// What was being solved.
        what: String,
        /// Lower end.
        lo: f64,
        /// Upper end.
        hi: f64,
        /// Value at lo.
        f_lo: f64,
        /// Value at hi.
        f_hi: f64,
    },
    /// A root finder (or a scan for sign changes) met a NaN or infinite function value.
    #[error("{what}: non-finite value {value} at {x}")]
    NonFiniteValue {
        /// What was being solved.
        what: String,
        /// Where.
        x: f64,
        /// The value there.
        value: f64,
    },
    /// A root finder reached its iteration cap without meeting its tolerance.
    #[error("{what}: no convergence in {iterations} iterations (bracket [{lo}, {hi}])")]
    IterationCap {
        /// What was being solved.
        what: String,
        /// Iterations done (the cap).
        iterations: usize,
        /// The bracket when it stopped.
        lo: f64,
        /// The bracket when it stopped.
        hi: f64,
    },
    /// The eigenvalue solver behind the Chebyshev root search failed.
    #[error("{what}: eigenvalues of the degree-{degree} colleague matrix failed")]
    Eigenvalues {
        /// What was being solved.
        what: String,
        /// Degree of the Chebyshev interpolant.
        degree: usize,
    },
}

/// Result alias of this crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;
