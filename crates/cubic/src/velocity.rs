//! Physical coordinates, section 6.4: the map (4.2), psi(z) = integral of u from 0 to z with
//! psi(1) = 1, for the Bagnold profile (6.34)-(6.35) and the exponential profile (6.30), and
//! their inverses z(psi).
//!
//! Arguments outside [0, 1] are clamped to it (documented per function); NaN stays NaN.

use segflux_generic::seam::newton_bracketed;

/// Below this depth [`bagnold_psi`] sums its Taylor series: the closed form
/// 5/3 z - 2/3 (1 - (1 - z)^(5/2)) cancels its O(z) terms and keeps only eps/z of relative
/// accuracy near the base, where psi ~ 5 z^2 / 4.
const BAGNOLD_SERIES_BELOW: f64 = 0.125;

/// The Bagnold velocity profile (6.34), u(z) = 5/3 (1 - (1 - z)^(3/2)), normalised so that
/// psi(1) = 1. z is clamped to [0, 1].
pub fn bagnold_u(z: f64) -> f64 {
    let z = z.clamp(0.0, 1.0);
    5.0 / 3.0 * (1.0 - (1.0 - z).powf(1.5))
}

/// The Bagnold map (6.35), psi(z) = 5/3 z - 2/3 (1 - (1 - z)^(5/2)), the integral of
/// [`bagnold_u`]. For z < 1/8 the Taylor series psi = (2/3) sum_{k>=2} binom(5/2, k) (-z)^k
/// (= 5/4 z^2 - 5/24 z^3 - ...) is summed instead, so psi keeps full relative accuracy near
/// the base. z is clamped to [0, 1].
pub fn bagnold_psi(z: f64) -> f64 {
    let z = z.clamp(0.0, 1.0);
    if z < BAGNOLD_SERIES_BELOW {
        // c_k = binom(5/2, k) (-1)^k, c_k = c_{k-1} (k - 1 - 5/2) / k.
        let mut c = -2.5; // c_1
        let mut zk = z;
        let mut sum = 0.0;
        for k in 2..60 {
            c *= (k as f64 - 1.0 - 2.5) / k as f64;
            zk *= z;
            let term = c * zk;
            sum += term;
            if term.abs() <= f64::EPSILON * 1e-3 * sum.abs() {
                break;
            }
        }
        2.0 / 3.0 * sum
    } else {
        5.0 / 3.0 * z - 2.0 / 3.0 * (1.0 - (1.0 - z).powf(2.5))
    }
}

/// The inverse of the Bagnold map (6.35), z(psi), which has no closed form (section 6.4):
/// safeguarded Newton on [0, 1] (bisection whenever a Newton step leaves the bracket, as
/// near the base where d psi/dz = u(0) = 0). psi is clamped to [0, 1]. The paper's
/// psi_A = 0.5 maps to z_A = 0.676 (figure 13).
pub fn bagnold_z(psi: f64) -> f64 {
    if psi.is_nan() {
        return psi;
    }
    if psi <= 0.0 {
        return 0.0;
    }
    if psi >= 1.0 {
        return 1.0;
    }
    // psi(0) - psi < 0 < psi(1) - psi: the bracket always holds.
    newton_bracketed("z(psi), inverse of (6.35)", 0.0, 1.0, |z| {
        (bagnold_psi(z) - psi, bagnold_u(z))
    })
    .expect("psi(z) - psi changes sign on [0, 1] for psi in (0, 1)")
}

/// The exponential map: psi(z) = (e^(beta z) - 1)/(e^beta - 1), the integral of the
/// exponential profile (6.30), u = beta e^(beta z)/(e^beta - 1), with psi(1) = 1.
///
/// Evaluated as expm1(beta z)/expm1(beta) for beta < 0 and as
/// e^(beta (z - 1)) expm1(-beta z)/expm1(-beta) for beta > 0, which cannot overflow for large
/// beta; beta = 0 is the plug flow limit, psi = z. z is clamped to [0, 1].
///
/// Note on the paper: section 6.3 maps z_A = 0.7 to psi_A = 0.374 with beta = 3.3, but this
/// formula gives psi_A = 0.3475 there (beta = 3.01 would give 0.374).
pub fn exponential_psi(z: f64, beta: f64) -> f64 {
    let z = z.clamp(0.0, 1.0);
    if beta == 0.0 {
        z
    } else if beta > 0.0 {
        (beta * (z - 1.0)).exp() * (-beta * z).exp_m1() / (-beta).exp_m1()
    } else {
        (beta * z).exp_m1() / beta.exp_m1()
    }
}

/// The inverse of [`exponential_psi`] in closed form: z = ln(1 + psi (e^beta - 1))/beta,
/// evaluated as ln_1p(psi expm1(beta))/beta for beta <= 1 (accurate as beta -> 0) and as
/// 1 + ln(psi (1 - e^-beta) + e^-beta)/beta for beta > 1 (no overflow for large beta);
/// z = psi for beta = 0. psi is clamped to [0, 1].
pub fn exponential_z(psi: f64, beta: f64) -> f64 {
    let psi = psi.clamp(0.0, 1.0);
    if beta == 0.0 {
        psi
    } else if beta > 1.0 {
        1.0 + (psi * -(-beta).exp_m1() + (-beta).exp()).ln() / beta
    } else {
        (psi * beta.exp_m1()).ln_1p() / beta
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::central_diff;
    use approx::assert_relative_eq;
    use proptest::prelude::*;
    use segflux_generic::velocity::VelocityProfile;

    /// Closed forms vs their definitions: a few ulps.
    const EXACT: f64 = 1e-13;
    /// Central differences (h = 1e-5) of smooth O(1) functions.
    const FD_TOL: f64 = 1e-8;

    #[test]
    fn bagnold_is_the_integral_of_its_velocity() {
        assert_relative_eq!(bagnold_psi(1.0), 1.0, epsilon = EXACT);
        assert_eq!(bagnold_psi(0.0).to_bits(), 0.0f64.to_bits());
        for i in 1..100 {
            let z = i as f64 / 100.0;
            assert_relative_eq!(central_diff(bagnold_psi, z), bagnold_u(z), epsilon = FD_TOL);
            assert_relative_eq!(bagnold_z(bagnold_psi(z)), z, epsilon = EXACT);
            // Series and closed form agree where both are accurate.
            let closed = 5.0 / 3.0 * z - 2.0 / 3.0 * (1.0 - (1.0 - z).powf(2.5));
            assert_relative_eq!(bagnold_psi(z), closed, max_relative = 1e-12);
        }
        // Near the base psi ~ 5 z^2 / 4 (1 - z/6): full relative accuracy.
        for z in [1e-12, 1e-8, 1e-4] {
            assert_relative_eq!(
                bagnold_psi(z),
                1.25 * z * z * (1.0 - z / 6.0),
                max_relative = 1e-7
            );
            assert_relative_eq!(bagnold_z(bagnold_psi(z)), z, max_relative = 1e-12);
        }
        let gen = VelocityProfile::Bagnold;
        for i in 0..=20 {
            let psi = i as f64 / 20.0;
            assert_relative_eq!(bagnold_z(psi), gen.z(psi).unwrap(), epsilon = 1e-12);
        }
    }

    #[test]
    fn the_papers_z_a_under_bagnold() {
        // Figure 13: psi_A = 0.50 maps to z_A = 0.676.
        assert_relative_eq!(bagnold_z(0.5), 0.676, epsilon = 5e-4);
    }

    #[test]
    fn exponential_is_the_integral_of_6_30() {
        for beta in [-5.0, -1e-3, 1e-9, 0.5, 3.3, 40.0] {
            let u = |z: f64| beta * (beta * z).exp() / beta.exp_m1();
            assert_relative_eq!(exponential_psi(1.0, beta), 1.0, epsilon = EXACT);
            assert_relative_eq!(exponential_psi(0.0, beta), 0.0, epsilon = EXACT);
            for i in 1..20 {
                let z = i as f64 / 20.0;
                let d = central_diff(|x| exponential_psi(x, beta), z);
                // Truncation h^2 u''/6 grows like beta^2.
                let tol = FD_TOL * (1.0 + beta * beta);
                assert_relative_eq!(d, u(z), max_relative = tol, epsilon = FD_TOL);
                assert_relative_eq!(
                    exponential_z(exponential_psi(z, beta), beta),
                    z,
                    epsilon = 1e-12
                );
            }
        }
        assert_relative_eq!(exponential_psi(0.3, 0.0), 0.3);
        // Large beta does not overflow.
        assert!(exponential_psi(0.5, 1000.0).is_finite() && exponential_z(0.5, 1000.0).is_finite());
        let gen = VelocityProfile::Exponential { beta: 3.3 };
        assert_relative_eq!(
            exponential_z(0.374, 3.3),
            gen.z(0.374).unwrap(),
            epsilon = 1e-12
        );
    }

    #[test]
    fn section_6_3_psi_a_does_not_follow_from_beta_3_3() {
        // The paper: z_A = 0.7, beta = 3.3 -> psi_A = 0.374. The map (6.30) gives 0.3475.
        let psi = exponential_psi(0.7, 3.3);
        assert_relative_eq!(
            psi,
            (3.3f64 * 0.7).exp_m1() / 3.3f64.exp_m1(),
            max_relative = 1e-14
        );
        assert_relative_eq!(psi, 0.3475, epsilon = 5e-4);
        // With the paper's xi_B = 0.17, xi_C = 0.53: rho = 1.86 only with psi_A = 0.374.
        let rho = |pa: f64| (0.53 / 0.17) / ((1.0 - pa) / pa);
        assert_relative_eq!(rho(0.374), 1.86, epsilon = 5e-3);
        assert_relative_eq!(rho(psi), 1.66, epsilon = 5e-3);
    }

    proptest! {
        #[test]
        fn inverses_round_trip(psi in 0.0f64..=1.0, beta in -20.0f64..20.0) {
            prop_assert!((bagnold_psi(bagnold_z(psi)) - psi).abs() <= 1e-14);
            prop_assert!((exponential_psi(exponential_z(psi, beta), beta) - psi).abs() <= 1e-13);
        }
    }
}
