//! The error type of segflux-fit.

/// Everything that can go wrong in segflux-fit, with the values that explain it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A data file could not be read.
    #[error("cannot read `{path}`: {message}")]
    Io {
        /// The path.
        path: String,
        /// The operating-system message.
        message: String,
    },
    /// A data file is malformed: the file, 1-based line and column, and what is wrong.
    #[error("{file}:{line}:{column}: {message}")]
    Data {
        /// The file name.
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based column (field number in the CSV row; 1 for whole-line problems).
        column: usize,
        /// What is wrong.
        message: String,
    },
    /// A problem in the flux, the velocity profile or the exact solution.
    #[error(transparent)]
    Generic(#[from] segflux_generic::Error),
    /// A problem in the finite-volume model.
    #[error(transparent)]
    Fv(#[from] segflux_fv::Error),
    /// A problem in the front-tracking model.
    #[error(transparent)]
    Track(#[from] segflux_track::Error),
    /// The fit was set up inconsistently (free names, models, data kinds).
    #[error("{0}")]
    Setup(String),
    /// The forward model failed everywhere the fit looked, or the optimiser found nothing.
    #[error("fit failed: {0}")]
    Failed(String),
    /// The linear algebra (faer's SVD) failed.
    #[error("singular value decomposition failed: {0}")]
    Svd(String),
}

/// Result with this crate's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;
