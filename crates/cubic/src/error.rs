//! The error type of segflux-cubic.

/// Everything that can go wrong in segflux-cubic, with the values that explain it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// gamma outside [0, 1], the range of the cubic family (3.4) (F > 0 needs gamma <= 1).
    #[error("gamma = {gamma} is outside [0, 1], the range of the cubic family (3.4)")]
    GammaOutOfRange {
        /// The value given.
        gamma: f64,
    },
    /// An inflow parameter (phi0 or psi_A) that must lie strictly inside (0, 1) does not:
    /// at 0 or 1 the inflow is a pure phase and there is nothing to segregate.
    #[error(
        "{name} = {value} must lie strictly inside (0, 1): at 0 or 1 the inflow is a single \
         pure phase and nothing segregates"
    )]
    NotInOpenUnit {
        /// `phi0` or `psi_a`.
        name: String,
        /// The value given.
        value: f64,
    },
    /// A normalised ratio (xi_C/xi_B)/((1 - psi_A)/psi_A) that no cubic produces: (6.28)
    /// gives [1, 2] for gamma in [0, 1/2], (6.29) gives (2, 4] for gamma in (1/2, 1].
    #[error(
        "normalised ratio (xi_C/xi_B)/((1 - psi_A)/psi_A) = {ratio} is outside [1, 4], \
         the range of (6.28) and (6.29) for the cubic family"
    )]
    RatioOutOfRange {
        /// The value given.
        ratio: f64,
    },
    /// Normally graded inflow below [`crate::graded::graded_lower_limit`]: the semi-shock
    /// DE (6.18) reaches the semi-shock AC (the phi_C characteristic) before C, so the
    /// centred fan is cut off below the surface and neither structure (b) nor (c) of section
    /// 6.2 applies. The paper does not construct this case (figure 11 omits it).
    #[error(
        "psi_a = {psi_a} is below {psi_a_min} for gamma = {gamma}: the semi-shock DE (6.18) \
         reaches the semi-shock AC before C (xi_DE(phi_C) < xi_C), a structure that section \
         6.2 and figure 11 of the paper do not construct"
    )]
    GradedNotCovered {
        /// gamma.
        gamma: f64,
        /// The psi_A given.
        psi_a: f64,
        /// The smallest psi_A the construction covers, for this gamma.
        psi_a_min: f64,
    },
    /// A flux that is not a member of the cubic family (3.4), so the closed forms do not
    /// apply (see [`crate::Cubic`]'s `TryFrom<&ExprFlux>`).
    #[error(
        "flux `{flux}` is not the cubic family (3.4) A phi (1 - phi)(1 - gamma phi), \
         normalised to max F = 1/4: the closed forms do not apply"
    )]
    NotCubic {
        /// The flux's name.
        flux: String,
    },
    /// An error of the generic crate (argument checks, root finders).
    #[error(transparent)]
    Generic(#[from] segflux_generic::Error),
}

/// The cubic crate's errors as the generic crate's, for callers that handle both engines
/// with one type (the same conditions map to the same variants).
impl From<Error> for segflux_generic::Error {
    fn from(e: Error) -> Self {
        use segflux_generic::Error as G;
        match e {
            Error::GammaOutOfRange { gamma } => G::ParameterOutOfRange {
                family: "cubic".into(),
                name: "gamma".into(),
                value: gamma,
                min: 0.0,
                max: 1.0,
            },
            Error::NotInOpenUnit { name, value } => G::NotInOpenUnit { name, value },
            Error::RatioOutOfRange { ratio } => G::ParameterOutOfRange {
                family: "cubic".into(),
                name: "(xi_C/xi_B)/((1 - psi_A)/psi_A)".into(),
                value: ratio,
                min: 1.0,
                max: 4.0,
            },
            Error::GradedNotCovered {
                gamma,
                psi_a,
                psi_a_min,
            } => G::NotCovered {
                flux: segflux_generic::Flux::name(&crate::Cubic { gamma }),
                structure: segflux_generic::seam::Structure::DeMeetsAcBelowC,
                psi_a,
                psi_a_min: Some(psi_a_min),
            },
            Error::NotCubic { flux } => G::NoClosedForm { flux },
            Error::Generic(g) => g,
        }
    }
}

/// Result alias of this crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Check that gamma lies in [0, 1].
pub(crate) fn check_gamma(gamma: f64) -> Result<f64> {
    if (0.0..=1.0).contains(&gamma) {
        Ok(gamma)
    } else {
        Err(Error::GammaOutOfRange { gamma })
    }
}

/// Check that an inflow parameter lies strictly inside (0, 1).
pub(crate) fn check_open_unit(name: &str, value: f64) -> Result<f64> {
    if value > 0.0 && value < 1.0 {
        Ok(value)
    } else {
        Err(Error::NotInOpenUnit {
            name: name.to_string(),
            value,
        })
    }
}

/// Check that S_r is positive and finite.
pub(crate) fn check_sr(sr: f64) -> Result<f64> {
    Ok(segflux_generic::seam::check_positive("sr", sr)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_the_value_and_the_rule() {
        let e = check_gamma(1.5).unwrap_err();
        assert_eq!(
            e.to_string(),
            "gamma = 1.5 is outside [0, 1], the range of the cubic family (3.4)"
        );
        let e = check_open_unit("phi0", 1.0).unwrap_err();
        assert!(e
            .to_string()
            .starts_with("phi0 = 1 must lie strictly inside (0, 1)"));
        let e = check_sr(-1.0).unwrap_err();
        assert_eq!(e.to_string(), "sr = -1 must be positive and finite");
        assert!(check_gamma(f64::NAN).is_err());
        assert!(check_open_unit("psi_a", f64::NAN).is_err());
    }
}
