//! Wave speeds: the eigenvalues of the reduced Jacobian, their classification (strictly
//! hyperbolic, non-strictly hyperbolic, elliptic) and bounds on their size.
//!
//! The steady system d phi / d xi + S_r J(phi) d phi / d psi = 0 in the N - 1 independent
//! concentrations ([`Mixture::reduced_jacobian`]) has the wave speeds d psi / d xi = S_r
//! lambda_i, lambda_i the eigenvalues of J. Real and distinct: strictly hyperbolic; real
//! with a repeated value: non-strictly hyperbolic; a complex pair: elliptic, where marching
//! in xi is ill-posed (Hadamard: modes of wavenumber k grow like exp(k |Im lambda| S_r xi)).
//!
//! One species: no waves. Two species: J is 1 x 1 (the scalar speed -S_r F'(phi) of
//! (4.7)). Three: J is 2 x 2 and its eigenvalues have the closed form
//! mean +- sqrt(((a - d) / 2)^2 + b c) (written so that the discriminant of a repeated
//! eigenvalue is not the difference of two large numbers). Four: J is 3 x 3, and its
//! characteristic cubic is solved in closed form ([`eigenvalues_3x3`]: the trigonometric
//! form for three real roots, Cardano's for one), 20-50 times cheaper than a general
//! eigenvalue solver, which matters because the march classifies every cell at every
//! step. Five or more: faer's eigenvalue solver.

use faer::c64;

use crate::error::{composition_text, Error, Result};
use crate::mixture::Mixture;

/// Relative size (to the largest |eigenvalue|) below which the imaginary part of the 2 x 2
/// closed form, or the gap between two real eigenvalues, is taken as rounding: the
/// discriminant carries an error of a few ulps of the squared scale, so a repeated
/// eigenvalue comes out as a pair split by up to sqrt(eps) ~ 1.5e-8 of the scale, real or
/// complex. 1e-6 is 70 times that, and far below the imaginary parts of the elliptic
/// regions of interest (1e-2 and more of the scale).
pub const REPEATED_RTOL_2X2: f64 = 1e-6;

/// The same for four or more species (faer's eigenvalues of a 3 x 3 or larger matrix): a
/// triple eigenvalue is perturbed by rounding to a triple of size eps^(1/3) ~ 6e-6 of the
/// scale, so the tolerance is 1e-4, 16 times that.
pub const REPEATED_RTOL_GENERAL: f64 = 1e-4;

/// The class of a composition.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Class {
    /// Real, distinct wave speeds.
    Strict,
    /// Real wave speeds, two of them equal (within the tolerance).
    NonStrict,
    /// Complex wave speeds.
    Elliptic,
}

impl Class {
    /// The name used in output.
    pub fn as_str(self) -> &'static str {
        match self {
            Class::Strict => "strictly-hyperbolic",
            Class::NonStrict => "non-strictly-hyperbolic",
            Class::Elliptic => "elliptic",
        }
    }
}

/// The eigenvalues of a reduced Jacobian and what they say.
#[derive(Debug, Clone, PartialEq)]
pub struct Speeds {
    /// The eigenvalues (times nothing: multiply by S_r for d psi / d xi), real parts
    /// ascending.
    pub eigenvalues: Vec<c64>,
    /// The class.
    pub class: Class,
    /// Largest |imaginary part|.
    pub imaginary: f64,
    /// Smallest distance between two eigenvalues (0 for a single one).
    pub gap: f64,
    /// Largest |eigenvalue|.
    pub radius: f64,
}

/// Eigenvalues of the m x m row-major matrix `j`, real parts ascending; `what` names the
/// composition in an error.
pub fn eigenvalues(j: &[f64], m: usize, what: impl Fn() -> String) -> Result<Vec<c64>> {
    let mut ev = match m {
        0 => vec![],
        1 => vec![c64::new(j[0], 0.0)],
        2 => {
            let (a, b, c, d) = (j[0], j[1], j[2], j[3]);
            let mean = 0.5 * (a + d);
            let half = 0.5 * (a - d);
            let disc = half * half + b * c;
            if disc >= 0.0 {
                let r = disc.sqrt();
                vec![c64::new(mean - r, 0.0), c64::new(mean + r, 0.0)]
            } else {
                let r = (-disc).sqrt();
                vec![c64::new(mean, -r), c64::new(mean, r)]
            }
        }
        3 => eigenvalues_3x3(j).to_vec(),
        _ => {
            let mat = faer::Mat::<f64>::from_fn(m, m, |r, c| j[r * m + c]);
            mat.eigenvalues().map_err(|_| Error::Eigenvalues {
                size: m,
                composition: what(),
            })?
        }
    };
    if ev.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
        return Err(Error::Eigenvalues {
            size: m,
            composition: what(),
        });
    }
    ev.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
    Ok(ev)
}

/// The eigenvalues of the 3 x 3 row-major matrix `j` from its characteristic polynomial,
/// shifted by the mean eigenvalue p = tr / 3 to the depressed cubic x^3 + a x + b = 0 (a
/// the sum of the principal 2 x 2 minors of J - p I, b = -det(J - p I)): three real roots
/// 2 sqrt(-a/3) cos(theta / 3 - 2 pi k / 3) when 4 a^3 + 27 b^2 <= 0, else one real root r
/// by Cardano and the pair (-r +- sqrt(-3 r^2 - 4 a)) / 2 from the quadratic factor. Not
/// sorted. Near a repeated root the result carries the cube root of rounding (triple) or
/// its square root (double) relative to the scale, as every method does.
pub fn eigenvalues_3x3(j: &[f64]) -> [c64; 3] {
    let p = (j[0] + j[4] + j[8]) / 3.0;
    let b00 = j[0] - p;
    let b11 = j[4] - p;
    let b22 = j[8] - p;
    let (b01, b02, b10, b12, b20, b21) = (j[1], j[2], j[3], j[5], j[6], j[7]);
    let a = (b00 * b11 - b01 * b10) + (b00 * b22 - b02 * b20) + (b11 * b22 - b12 * b21);
    let det = b00 * (b11 * b22 - b12 * b21) - b01 * (b10 * b22 - b12 * b20)
        + b02 * (b10 * b21 - b11 * b20);
    let b = -det;
    let disc = 4.0 * a * a * a + 27.0 * b * b;
    if disc <= 0.0 && a < 0.0 {
        let m = 2.0 * (-a / 3.0).sqrt();
        let arg = ((3.0 * b / (a * m)).clamp(-1.0, 1.0)).acos() / 3.0;
        let two_pi_3 = 2.0 * std::f64::consts::PI / 3.0;
        [0.0, 1.0, 2.0].map(|k| c64::new(p + m * (arg - two_pi_3 * k).cos(), 0.0))
    } else if disc <= 0.0 {
        // a = 0 and b = 0: a triple root.
        [c64::new(p, 0.0); 3]
    } else {
        let s = (b * b / 4.0 + a * a * a / 27.0).max(0.0).sqrt();
        let r = (-b / 2.0 + s).cbrt() + (-b / 2.0 - s).cbrt();
        let q = -3.0 * r * r - 4.0 * a;
        if q >= 0.0 {
            let h = 0.5 * q.sqrt();
            [
                c64::new(p + r, 0.0),
                c64::new(p - 0.5 * r - h, 0.0),
                c64::new(p - 0.5 * r + h, 0.0),
            ]
        } else {
            let h = 0.5 * (-q).sqrt();
            [
                c64::new(p + r, 0.0),
                c64::new(p - 0.5 * r, -h),
                c64::new(p - 0.5 * r, h),
            ]
        }
    }
}

/// Classify the eigenvalues of an m x m reduced Jacobian.
pub fn classify(ev: Vec<c64>, m: usize) -> Speeds {
    let tol = if m <= 2 {
        REPEATED_RTOL_2X2
    } else {
        REPEATED_RTOL_GENERAL
    };
    let radius = ev.iter().map(|z| z.norm()).fold(0.0f64, f64::max);
    let imaginary = ev.iter().map(|z| z.im.abs()).fold(0.0f64, f64::max);
    let mut gap = f64::INFINITY;
    for (i, a) in ev.iter().enumerate() {
        for b in &ev[i + 1..] {
            gap = gap.min((*a - *b).norm());
        }
    }
    if ev.len() < 2 {
        gap = 0.0;
    }
    let class = if ev.len() < 2 {
        Class::Strict
    } else if radius == 0.0 {
        Class::NonStrict
    } else if imaginary > tol * radius {
        Class::Elliptic
    } else if gap <= 2.0 * tol * radius {
        Class::NonStrict
    } else {
        Class::Strict
    };
    Speeds {
        eigenvalues: ev,
        class,
        imaginary: if class == Class::Elliptic {
            imaginary
        } else {
            0.0
        },
        gap,
        radius,
    }
}

/// The wave speeds of `mix` at the composition `phi`.
pub fn speeds(mix: &Mixture, phi: &[f64]) -> Result<Speeds> {
    let m = mix.len() - 1;
    let j = mix.reduced_jacobian(phi);
    let ev = eigenvalues(&j, m, || composition_text(mix.species(), phi))?;
    Ok(classify(ev, m))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two eigenvalue computations of the same O(1) matrix (closed form, faer) agree to a
    /// few ulps of the scale away from repeated roots.
    const EIGEN_AGREEMENT: f64 = 1e-12;

    #[test]
    fn closed_form_and_faer_agree() {
        let j = [0.3, -1.2, 0.7, -0.4];
        let a = eigenvalues(&j, 2, String::new).unwrap();
        // The same matrix embedded in a 3 x 3 with an extra eigenvalue 5.
        let j3 = [0.3, -1.2, 0.0, 0.7, -0.4, 0.0, 0.0, 0.0, 5.0];
        let b = eigenvalues(&j3, 3, String::new).unwrap();
        for (x, y) in a.iter().zip(&b) {
            assert!((*x - *y).norm() < EIGEN_AGREEMENT, "{a:?} {b:?}");
        }
        assert!((b[2].re - 5.0).abs() < EIGEN_AGREEMENT);
        assert_eq!(classify(a, 2).class, Class::Elliptic);
        let r = eigenvalues(&[1.0, 2.0, 0.5, -1.0], 2, String::new).unwrap();
        let s = classify(r, 2);
        assert_eq!(s.class, Class::Strict);
        // A Jordan block and a multiple of the identity are both non-strict.
        assert_eq!(
            classify(
                eigenvalues(&[0.0, 0.5, 0.0, 0.0], 2, String::new).unwrap(),
                2
            )
            .class,
            Class::NonStrict
        );
        assert_eq!(
            classify(
                eigenvalues(&[2.0, 0.0, 0.0, 2.0], 2, String::new).unwrap(),
                2
            )
            .class,
            Class::NonStrict
        );
        // The 3 x 3 closed form against faer on matrices with real and complex spectra.
        for m3 in [
            [0.3, -1.2, 0.4, 0.7, -0.4, 0.1, 0.2, 0.5, 1.5],
            [1.0, 2.0, 0.0, -2.0, 1.0, 0.0, 0.5, 0.3, 0.2],
            [2.0, 1.0, 0.5, 1.0, 3.0, 0.2, 0.5, 0.2, 1.0],
        ] {
            let mut cf = eigenvalues_3x3(&m3).to_vec();
            cf.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
            let mat = faer::Mat::<f64>::from_fn(3, 3, |r, c| m3[r * 3 + c]);
            let mut fa = mat.eigenvalues().unwrap();
            fa.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
            for (x, y) in cf.iter().zip(&fa) {
                assert!((*x - *y).norm() < EIGEN_AGREEMENT, "{cf:?} {fa:?}");
            }
        }
    }
}
