//! Diffusive remixing, the right-hand side of (2.18): d/dpsi (D_r dphi/dz) in mapped
//! coordinates, treated implicitly, with tridiagonal systems solved by the Thomas algorithm.

use segflux_expr::{parse, Tape};

use crate::error::{Error, Result};

/// Points of [0, 1] where a diffusivity formula is checked to be finite and >= 0.
const DIFFUSIVITY_CHECK_POINTS: usize = 1024;

/// The diffusive-remixing number D_r of (2.19b): none, a constant, or a formula in phi.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub enum Diffusivity {
    /// D_r = 0: the non-diffuse limit (2.20).
    None,
    /// A constant D_r > 0.
    Constant(f64),
    /// D_r(phi), a formula in `phi`, finite and >= 0 on [0, 1].
    Formula {
        /// The formula as given.
        text: String,
        /// Its compiled form.
        tape: Tape,
    },
}

impl Diffusivity {
    /// A constant; 0 gives [`Diffusivity::None`].
    pub fn constant(d: f64) -> Result<Self> {
        crate::error::non_negative("D_r", d)?;
        Ok(if d > 0.0 {
            Diffusivity::Constant(d)
        } else {
            Diffusivity::None
        })
    }

    /// A formula in `phi`, checked to be finite and >= 0 on [0, 1].
    pub fn formula(text: &str) -> Result<Self> {
        let e = parse(text, &["phi"]).map_err(|e| {
            let (excerpt, caret) = segflux_expr::excerpt(text, e.column);
            Error::Formula {
                what: "diffusivity D(phi)".into(),
                excerpt,
                column: e.column,
                message: e.message.clone(),
                caret,
            }
        })?;
        let tape = Tape::compile(&[e], "phi").map_err(|e| Error::Formula {
            what: "diffusivity D(phi)".into(),
            excerpt: segflux_expr::excerpt(text, 1).0,
            column: 1,
            message: e.to_string(),
            caret: "^".into(),
        })?;
        for i in 0..=DIFFUSIVITY_CHECK_POINTS {
            let phi = i as f64 / DIFFUSIVITY_CHECK_POINTS as f64;
            let v = tape.eval1(phi);
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::BadDiffusivity {
                    formula: segflux_expr::excerpt(text, 1).0,
                    phi,
                    value: v,
                });
            }
        }
        Ok(Diffusivity::Formula {
            text: text.to_string(),
            tape,
        })
    }

    /// A number (`0.1`) as a constant, anything else as a formula in phi.
    pub fn parse(text: &str) -> Result<Self> {
        match text.trim().parse::<f64>() {
            Ok(d) => Self::constant(d),
            Err(_) => Self::formula(text),
        }
    }

    /// D_r at phi.
    #[inline]
    pub fn at(&self, phi: f64) -> f64 {
        match self {
            Diffusivity::None => 0.0,
            Diffusivity::Constant(d) => *d,
            Diffusivity::Formula { tape, .. } => tape.eval1(phi.clamp(0.0, 1.0)),
        }
    }

    /// Whether there is no diffusion.
    pub fn is_none(&self) -> bool {
        matches!(self, Diffusivity::None)
    }

    /// Whether D_r depends on phi (the implicit step is then nonlinear).
    pub fn is_nonlinear(&self) -> bool {
        matches!(self, Diffusivity::Formula { .. })
    }

    /// A description for output: the number or the formula.
    pub fn describe(&self) -> String {
        match self {
            Diffusivity::None => "0".into(),
            Diffusivity::Constant(d) => d.to_string(),
            Diffusivity::Formula { text, .. } => text.clone(),
        }
    }
}

/// Solve the tridiagonal system `lower[i] x[i-1] + diag[i] x[i] + upper[i] x[i+1] = rhs[i]`
/// in place (the solution overwrites `rhs`), by the Thomas algorithm. `lower[0]` and
/// `upper[n-1]` are ignored; `scratch` must have length n.
///
/// No pivoting: the implicit diffusion matrices are symmetric and strictly diagonally
/// dominant (diagonal = cell width + the sum of the off-diagonal magnitudes), for which
/// elimination without pivoting is stable.
pub fn thomas(lower: &[f64], diag: &[f64], upper: &[f64], rhs: &mut [f64], scratch: &mut [f64]) {
    let n = diag.len();
    debug_assert!(lower.len() == n && upper.len() == n && rhs.len() == n && scratch.len() == n);
    if n == 0 {
        return;
    }
    let mut beta = diag[0];
    scratch[0] = upper[0] / beta;
    rhs[0] /= beta;
    for i in 1..n {
        beta = diag[i] - lower[i] * scratch[i - 1];
        scratch[i] = upper[i] / beta;
        rhs[i] = (rhs[i] - lower[i] * rhs[i - 1]) / beta;
    }
    for i in (0..n - 1).rev() {
        rhs[i] -= scratch[i] * rhs[i + 1];
    }
}

/// Solve `w[i] x[i] + s[i-1] (x[i] - x[i-1]) + s[i] (x[i] - x[i+1]) = rhs[i]` (no-flux ends:
/// `s[n-1]` is ignored, and there is no `s[-1]`) in place: the solution overwrites `rhs`;
/// `scratch` must have length n. `w[i] > 0` and `s[i] >= 0`.
///
/// This is the backward-Euler diffusion matrix: symmetric, an M-matrix whose row sums are
/// `w`. The Thomas algorithm in its usual form computes the pivots as
/// `beta[i] = diag[i] - s[i-1]^2 / beta[i-1]`, a difference of two numbers of size `s`:
/// when `s / w` is large (D_r = 1e15 gives 1e17) it loses all the digits of `w`, the pivots
/// come out wrong or negative and the solution leaves [0, 1] by tens. Here the pivots are
/// carried as `beta[i] = r[i] + s[i]` with the excess over the off-diagonal
/// `r[i] = w[i] + s[i-1] r[i-1] / beta[i-1]`, a sum of positive terms (the idea of the
/// Grassmann-Taksar-Heyman elimination): every quantity is computed from sums, products and
/// quotients of non-negative numbers, so each is accurate to a few ulps relative, for any
/// `s / w`, and `rhs >= 0` gives `x >= 0` exactly, in floating point.
pub fn solve_diffusion(w: &[f64], s: &[f64], rhs: &mut [f64], scratch: &mut [f64]) {
    let n = w.len();
    debug_assert!(s.len() == n && rhs.len() == n && scratch.len() == n);
    if n == 0 {
        return;
    }
    let upper = |i: usize| if i + 1 < n { s[i] } else { 0.0 };
    // Forward elimination: scratch[i] = s[i] / beta[i], rhs[i] the eliminated right side.
    // One division a row: the reciprocal of the pivot, then products (each a few ulps).
    let mut r = w[0];
    let mut inv = 1.0 / (r + upper(0));
    scratch[0] = upper(0) * inv;
    rhs[0] *= inv;
    for i in 1..n {
        let t = s[i - 1];
        r = w[i] + t * (r * inv);
        inv = 1.0 / (r + upper(i));
        scratch[i] = upper(i) * inv;
        rhs[i] = (rhs[i] + t * rhs[i - 1]) * inv;
    }
    for i in (0..n - 1).rev() {
        rhs[i] += scratch[i] * rhs[i + 1];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thomas_solves_a_dominant_system() {
        let n = 50;
        let lower: Vec<f64> = (0..n).map(|i| -0.3 - 0.01 * i as f64).collect();
        let upper: Vec<f64> = (0..n).map(|i| -0.2 + 0.005 * i as f64).collect();
        let diag: Vec<f64> = (0..n).map(|i| 2.0 + 0.1 * (i as f64).sin()).collect();
        let x: Vec<f64> = (0..n).map(|i| (0.3 * i as f64).cos()).collect();
        let mut b: Vec<f64> = (0..n)
            .map(|i| {
                let mut s = diag[i] * x[i];
                if i > 0 {
                    s += lower[i] * x[i - 1];
                }
                if i + 1 < n {
                    s += upper[i] * x[i + 1];
                }
                s
            })
            .collect();
        let mut scratch = vec![0.0; n];
        thomas(&lower, &diag, &upper, &mut b, &mut scratch);
        for (got, want) in b.iter().zip(&x) {
            assert!((got - want).abs() < 1e-14);
        }
    }

    /// Componentwise residual bound of [`solve_diffusion`]: every step is a sum, product
    /// or quotient of non-negative numbers, so the backward error is a few ulps per row
    /// (measured below 1e-15); 1e-13 leaves a margin of 100 and fails for the plain Thomas
    /// pivots, whose error at s / w = 1e17 is of order 1.
    const DIFFUSION_BACKWARD_RTOL: f64 = 1e-13;

    #[test]
    fn diffusion_solve_is_accurate_and_positive_for_any_coupling() {
        let n = 60;
        let w: Vec<f64> = (0..n)
            .map(|i| 0.01 + 0.005 * (i as f64).sin().abs())
            .collect();
        let rhs0: Vec<f64> = (0..n)
            .map(|i| {
                w[i] * if i < n / 3 {
                    0.0
                } else {
                    0.5 + 0.5 * (i as f64).cos()
                }
            })
            .collect();
        for scale in [1e-6, 1.0, 1e3, 1e15, 1e17, 1e300] {
            let s: Vec<f64> = (0..n)
                .map(|i| scale * (1.0 + 0.5 * (i as f64).cos()))
                .collect();
            let mut x = rhs0.clone();
            let mut scratch = vec![0.0; n];
            solve_diffusion(&w, &s, &mut x, &mut scratch);
            assert!(
                x.iter().all(|v| v.is_finite() && *v >= 0.0),
                "{scale}: {x:?}"
            );
            // Row i of A x against rhs, relative to the size of its terms.
            for i in 0..n {
                let (mut ax, mut size) = (w[i] * x[i], w[i] * x[i]);
                if i > 0 {
                    ax += s[i - 1] * (x[i] - x[i - 1]);
                    size += s[i - 1] * (x[i] + x[i - 1]);
                }
                if i + 1 < n {
                    ax += s[i] * (x[i] - x[i + 1]);
                    size += s[i] * (x[i] + x[i + 1]);
                }
                let err = (ax - rhs0[i]).abs();
                assert!(
                    err <= DIFFUSION_BACKWARD_RTOL * (size + rhs0[i]),
                    "{scale}: row {i} residual {err:e} of {size:e}"
                );
            }
            // The mass is conserved (the columns of A sum to w) and, for a strong coupling,
            // the solution is the mean everywhere (the discrete maximum principle).
            let mass: f64 = rhs0.iter().sum();
            let m: f64 = w.iter().zip(&x).map(|(w, x)| w * x).sum();
            assert!(
                (m - mass).abs() <= DIFFUSION_BACKWARD_RTOL * mass,
                "{scale}: {m} {mass}"
            );
            if scale >= 1e15 {
                let mean = mass / w.iter().sum::<f64>();
                assert!(
                    x.iter().all(|v| (v - mean).abs() <= 1e-12),
                    "{scale}: {x:?}"
                );
            }
        }
    }

    #[test]
    fn diffusivity_inputs() {
        assert!(Diffusivity::parse("0").unwrap().is_none());
        assert!(matches!(
            Diffusivity::parse("0.1").unwrap(),
            Diffusivity::Constant(d) if (d - 0.1).abs() < 1e-16
        ));
        let f = Diffusivity::parse("0.1 * (1 + phi)").unwrap();
        assert!((f.at(1.0) - 0.2).abs() < 1e-15);
        assert!(matches!(
            Diffusivity::parse("-0.1"),
            Err(Error::InvalidParameter { .. })
        ));
        assert!(matches!(
            Diffusivity::parse("0.1 - phi"),
            Err(Error::BadDiffusivity { .. })
        ));
        assert!(matches!(
            Diffusivity::parse("0.1 * (1 + "),
            Err(Error::Formula { .. })
        ));
        assert!(matches!(
            Diffusivity::parse("0.1 * ln(phi)"),
            Err(Error::BadDiffusivity { .. })
        ));
        assert!(matches!(
            Diffusivity::parse("nan"),
            Err(Error::InvalidParameter { .. })
        ));
    }
}
