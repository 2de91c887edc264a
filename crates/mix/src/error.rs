//! The error type of segflux-mix.

/// Everything that can go wrong in segflux-mix, with the values that explain it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A problem reported by segflux-generic (reading a file, the expression engine).
    #[error(transparent)]
    Generic(#[from] segflux_generic::Error),
    /// A problem reported by segflux-fv (the grid, a velocity-mapped grid).
    #[error(transparent)]
    Fv(#[from] segflux_fv::Error),
    /// A mixture or inflow file is not valid RON, or does not match its schema.
    #[error("{source_name}:{line}:{column}: {message}")]
    Ron {
        /// File name (or a description of where the text came from).
        source_name: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What the RON reader said.
        message: String,
    },
    /// The mixture's structure is wrong: species, pairs or parameter declarations.
    #[error("mixture `{mixture}`: {message}")]
    BadMixture {
        /// Mixture name.
        mixture: String,
        /// What is wrong.
        message: String,
    },
    /// A pair law formula does not parse (an unknown name, a syntax error).
    #[error("{pair}: formula, column {column}: {message}\n  {formula}\n  {caret}")]
    Formula {
        /// The mixture and the pair: ``mixture `m`, pair (large: L, small: S)``.
        pair: String,
        /// The formula text.
        formula: String,
        /// 1-based column in the formula.
        column: usize,
        /// What the parser said.
        message: String,
        /// A caret line pointing at the column.
        caret: String,
    },
    /// A pair rate is negative or not finite.
    #[error("{pair}: rate = {rate} must be finite and >= 0")]
    BadRate {
        /// The mixture and the pair.
        pair: String,
        /// The rate given.
        rate: f64,
    },
    /// A parameter was set that the mixture does not declare.
    #[error("mixture `{mixture}` has no parameter `{name}` (parameters: {known})")]
    UnknownParameter {
        /// Mixture name.
        mixture: String,
        /// The name set.
        name: String,
        /// The declared parameters, comma-separated (or `none`).
        known: String,
    },
    /// A parameter value is outside its declared range.
    #[error(
        "mixture `{mixture}`: parameter `{name}` = {value} is outside its range [{min}, {max}]"
    )]
    ParameterOutOfRange {
        /// Mixture name.
        mixture: String,
        /// Parameter name.
        name: String,
        /// Value given.
        value: f64,
        /// Declared minimum (-inf if none).
        min: f64,
        /// Declared maximum (+inf if none).
        max: f64,
    },
    /// A `name=value` setting does not read.
    #[error("setting `{text}`: {reason}")]
    BadSetting {
        /// The setting as given.
        text: String,
        /// Why it does not read.
        reason: String,
    },
    /// A pair law is negative, zero or not finite at a composition of the simplex.
    #[error("{pair}: g = `{formula}` is {value} at {composition}; a pair law must be finite on the simplex and positive wherever both species of the pair are present")]
    PairLawNotPositive {
        /// The mixture and the pair.
        pair: String,
        /// The formula (after the parameters were set).
        formula: String,
        /// Where, as `phi_NAME = value, ...`.
        composition: String,
        /// The value there.
        value: f64,
    },
    /// The interval proof of a one-variable pair law did not succeed on a box.
    #[error("{pair}: g = `{formula}` could not be proven finite and positive for {variable} in [{lo}, {hi}]: {reason}")]
    PairLawNotProven {
        /// The mixture and the pair.
        pair: String,
        /// The formula.
        formula: String,
        /// The variable of the formula.
        variable: String,
        /// Lower end of the box.
        lo: f64,
        /// Upper end of the box.
        hi: f64,
        /// Why.
        reason: String,
    },
    /// A partial derivative of a pair law is not finite where both species are present.
    #[error("{pair}: the derivative of g = `{formula}` in {variable} is {value} at {composition}; the Jacobian of the fluxes must be finite inside the simplex")]
    PairLawDerivative {
        /// The mixture and the pair.
        pair: String,
        /// The formula.
        formula: String,
        /// The species whose concentration the derivative is taken in (`phi_NAME`).
        variable: String,
        /// Where.
        composition: String,
        /// The value.
        value: f64,
    },
    /// A mixture inflow is not a valid composition profile.
    #[error("mixture inflow {source_name}: {reason}")]
    BadInflow {
        /// Where the inflow came from.
        source_name: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A numeric parameter of the solver or the analysis is outside its range.
    #[error("{name} = {value} is not allowed: {requirement}")]
    InvalidParameter {
        /// Name as the library knows it (`S_r`, `D_r`, `cells`, `xi_end`, ...).
        name: String,
        /// The value.
        value: f64,
        /// What it must satisfy.
        requirement: String,
    },
    /// The march met a composition with complex wave speeds and no diffusion to regularise
    /// the problem: marching an elliptic system in xi is ill-posed (Hadamard instability).
    #[error("the march reached an elliptic state at xi = {xi}, psi = {psi} (cell {cell}): {composition} has complex wave speeds (imaginary part {imaginary:e}); without diffusion the problem is ill-posed there. Continue only with D_r > 0 and the elliptic policy `Proceed`")]
    Elliptic {
        /// Station.
        xi: f64,
        /// Cell centre in psi.
        psi: f64,
        /// Cell index from the base.
        cell: usize,
        /// The composition, `phi_NAME = value, ...`.
        composition: String,
        /// Largest |imaginary part| of the wave speeds (times S_r).
        imaginary: f64,
    },
    /// A concentration went negative beyond rounding: the scheme's positivity argument
    /// failed (this is a defect, not an input error).
    #[error("species `{species}` became {value:e} in cell {cell} at xi = {xi}: positivity lost beyond rounding")]
    PositivityLost {
        /// Station.
        xi: f64,
        /// Cell.
        cell: usize,
        /// Species name.
        species: String,
        /// The value.
        value: f64,
    },
    /// The state became NaN or infinite.
    #[error("the concentrations became non-finite at xi = {xi} (cell {cell}); check the pair laws on the simplex")]
    NonFinite {
        /// Station.
        xi: f64,
        /// First offending cell.
        cell: usize,
    },
    /// The run would need more steps than allowed.
    #[error("reaching xi = {xi_end} needs about {steps} more steps of {step:e} with {cells} cells, beyond the limit of {max_steps} steps; use fewer cells, a shorter xi_end or a larger step limit")]
    TooManySteps {
        /// Requested end station.
        xi_end: f64,
        /// Estimated steps.
        steps: f64,
        /// Current step.
        step: f64,
        /// Cells.
        cells: usize,
        /// The limit.
        max_steps: usize,
    },
    /// Continuing through elliptic states was asked for without diffusion.
    #[error("allow_elliptic: continuing through elliptic states needs dr > 0 (D_r = {dr}): without diffusion the problem is ill-posed there")]
    EllipticNeedsDiffusion {
        /// The D_r given.
        dr: f64,
    },
    /// The exact ternary solution does not cover this mixture or inflow.
    #[error("no exact solution: {reason}")]
    ExactUnavailable {
        /// Why (which condition of the construction fails).
        reason: String,
    },
    /// An eigenvalue computation failed.
    #[error("eigenvalues of the {size} x {size} Jacobian at {composition} could not be computed")]
    Eigenvalues {
        /// Matrix size.
        size: usize,
        /// Where.
        composition: String,
    },
}

impl Error {
    /// The message with every field it names written by `names`
    /// ([`segflux_generic::error::Naming`]): flags on the command line, keywords in Python.
    pub fn message_with(&self, names: &dyn segflux_generic::error::Naming) -> String {
        match self {
            Error::Generic(e) => e.message_with(names),
            Error::Fv(e) => e.message_with(names),
            Error::EllipticNeedsDiffusion { dr } => format!(
                "{}: continuing through elliptic states needs {} > 0 (D_r = {dr}): without \
                 diffusion the problem is ill-posed there",
                names.field("allow_elliptic"),
                names.field("dr")
            ),
            other => other.to_string(),
        }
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

/// A composition for messages: `phi_fine = 0.2, phi_medium = 0.3, phi_coarse = 0.5`.
pub fn composition_text(species: &[String], phi: &[f64]) -> String {
    species
        .iter()
        .zip(phi)
        .map(|(s, p)| format!("phi_{s} = {}", segflux_generic::error::Num(*p)))
        .collect::<Vec<_>>()
        .join(", ")
}
