//! The root finders of segflux-numerics with this crate's error type: each failure becomes
//! the [`Error`] variant of the same name (what was being solved, where, the iterations).

use crate::error::{Error, Result};

pub use segflux_numerics::{Root, ROOT_MAX_ITER, ROOT_X_ATOL, ROOT_X_RTOL};

impl From<segflux_numerics::Error> for Error {
    fn from(e: segflux_numerics::Error) -> Self {
        use segflux_numerics::Error as N;
        match e {
            N::NoBracket {
                what,
                lo,
                hi,
                f_lo,
                f_hi,
            } => Error::NoBracket {
                what,
                lo,
                hi,
                f_lo,
                f_hi,
            },
            N::NonFiniteValue { what, x, value } => Error::NonFiniteValue { what, x, value },
            N::IterationCap {
                what,
                iterations,
                lo,
                hi,
            } => Error::IterationCap {
                what,
                iterations,
                lo,
                hi,
            },
            N::Eigenvalues { what, degree } => Error::Eigenvalues { what, degree },
        }
    }
}

/// [`segflux_numerics::brent`]: Brent's method on a bracket with f(a) f(b) <= 0.
pub fn brent<F: FnMut(f64) -> f64>(what: &str, a: f64, b: f64, f: F) -> Result<f64> {
    Ok(segflux_numerics::brent(what, a, b, f)?)
}

/// [`segflux_numerics::newton_bracketed`]: Newton's method safeguarded by bisection on a
/// bracket; `g` returns the value and the derivative.
pub fn newton_bracketed<G: FnMut(f64) -> (f64, f64)>(
    what: &str,
    lo: f64,
    hi: f64,
    g: G,
) -> Result<f64> {
    Ok(segflux_numerics::newton_bracketed(what, lo, hi, g)?)
}

/// [`segflux_numerics::sign_changes`]: every sign change of `g` in (a, b), ascending.
pub(crate) fn sign_changes<G: Fn(f64) -> f64>(
    what: &str,
    a: f64,
    b: f64,
    g: &G,
) -> Result<Vec<f64>> {
    Ok(segflux_numerics::sign_changes(what, a, b, g)?)
}
