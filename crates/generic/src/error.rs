//! The error type of segflux-generic.

use crate::ode::OdeError;

/// Everything that can go wrong in segflux-generic, with the values that explain it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A flux file is not valid RON, or does not match the family schema.
    #[error("{source_name}:{line}:{column}: {message}")]
    Ron {
        /// File name or built-in family name.
        source_name: String,
        /// 1-based line of the error.
        line: usize,
        /// 1-based column of the error.
        column: usize,
        /// What the RON reader said.
        message: String,
    },
    /// The formula of a family does not parse. The message quotes a window of the formula
    /// around the column ([`crate::expr::excerpt`]), never the whole of a long formula.
    #[error("family `{family}`: formula, column {column}: {message}\n  {excerpt}\n  {caret}")]
    Formula {
        /// Family name.
        family: String,
        /// 1-based column in the formula.
        column: usize,
        /// What was expected or found.
        message: String,
        /// The part of the formula around the column that the message quotes (the whole
        /// formula when it is short).
        excerpt: String,
        /// A caret line pointing at the column in `excerpt`.
        caret: String,
    },
    /// An inflow profile is not a valid concentration profile.
    #[error("inflow {source_name}: {reason}")]
    BadInflow {
        /// Where the inflow came from (a file name, or `phi0`, `psi_a`).
        source_name: String,
        /// What is wrong with it.
        reason: String,
    },
    /// An inflow formula phi(psi) does not parse.
    #[error("inflow phi(psi), column {column}: {message}\n  {excerpt}\n  {caret}")]
    InflowFormula {
        /// The formula, or at most 60 characters each side of the column of a long one
        /// ([`crate::expr::excerpt`]).
        excerpt: String,
        /// 1-based column of the problem.
        column: usize,
        /// What the parser said.
        message: String,
        /// A caret line pointing at the column.
        caret: String,
    },
    /// A problem parameter is a valid number but one the solvers cannot work with: S_r so
    /// small or large that the distances (which scale as 1/S_r) overflow, or a subnormal
    /// concentration that carries too few digits.
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    Unsolvable {
        /// The parameter (`sr`, `phi0`, `psi_a`).
        name: String,
        /// The value given.
        value: f64,
        /// Why, and what is accepted.
        reason: String,
    },
    /// An axis of a parameter study is not `NAME=LO:HI:N`.
    #[error("study axis `{text}`: {reason}")]
    BadAxis {
        /// The axis as given.
        text: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A parameter study is not well posed (see [`crate::study::Study::new`]).
    #[error("study: {reason}")]
    BadStudy {
        /// What is wrong with it.
        reason: String,
    },
    /// A file could not be read.
    #[error("cannot read `{path}`: {message}")]
    Io {
        /// The path.
        path: String,
        /// The operating-system message.
        message: String,
    },
    /// A flux name that is neither a file nor a built-in family.
    #[error("unknown flux `{name}`: not a file, and not a built-in family (built-in: {known})")]
    UnknownFlux {
        /// What was asked for.
        name: String,
        /// Comma-separated built-in names.
        known: String,
    },
    /// A parameter was set that the family does not declare.
    #[error("family `{family}` has no parameter `{name}` (parameters: {known})")]
    UnknownParameter {
        /// Family name.
        family: String,
        /// The offending name.
        name: String,
        /// Comma-separated declared parameters.
        known: String,
    },
    /// A parameter setting ([`crate::FluxFamily::parse_settings`]) is not of the form
    /// `name=value` with a finite number. The message names the argument as of the field
    /// `setting` ([`Naming::argument`]).
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    BadSetting {
        /// The setting as given.
        text: String,
        /// Why it was rejected.
        reason: String,
    },
    /// A parameter value lies outside the declared range.
    #[error("family `{family}`: parameter `{name}` = {value} is outside its range [{min}, {max}]")]
    ParameterOutOfRange {
        /// Family name.
        family: String,
        /// Parameter name.
        name: String,
        /// The value given.
        value: f64,
        /// Declared minimum.
        min: f64,
        /// Declared maximum.
        max: f64,
    },
    /// The family declaration itself is inconsistent (e.g. default outside [min, max]).
    #[error("family `{family}`: {message}")]
    BadFamily {
        /// Family name.
        family: String,
        /// What is wrong.
        message: String,
    },
    /// F is not zero at a pure phase, violating (2.13).
    #[error(
        "flux `{flux}`: F({end}) = {value:e}, but (2.13) requires F = 0 at phi = 0 and phi = 1"
    )]
    NotZeroAtEnd {
        /// Flux name.
        flux: String,
        /// 0 or 1.
        end: f64,
        /// The value of F there.
        value: f64,
    },
    /// F is not positive somewhere inside (0, 1), so large particles would not rise.
    #[error("flux `{flux}`: F({phi}) = {value:e} <= 0; a segregation flux must be positive inside (0, 1)")]
    NotPositive {
        /// Flux name.
        flux: String,
        /// Where.
        phi: f64,
        /// The value there.
        value: f64,
    },
    /// F or a derivative is NaN or infinite where it must be finite.
    #[error("flux `{flux}`: {what}({phi}) = {value} is not finite")]
    NonFinite {
        /// Flux name.
        flux: String,
        /// Which function (`F`, `F'`, `F''`).
        what: String,
        /// Where.
        phi: f64,
        /// The value.
        value: f64,
    },
    /// A concentration argument outside [0, 1] (or not a number).
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    OutOfUnitInterval {
        /// Which argument (a field such as `psi`, written through [`Error::message_with`]).
        name: String,
        /// The value given.
        value: f64,
    },
    /// An inflow parameter (phi0, psi_A) that must lie strictly inside (0, 1) does not.
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    NotInOpenUnit {
        /// Which argument (a field such as `phi0` or `psi_a`, written through
        /// [`Error::message_with`]).
        name: String,
        /// The value given.
        value: f64,
    },
    /// An argument that must be positive and finite is not.
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    NotPositiveFinite {
        /// Which argument (a field such as `sr` or `xi_max`, written through
        /// [`Error::message_with`]).
        name: String,
        /// The value given.
        value: f64,
    },
    /// An argument that must be finite and at least zero is not (a station xi: xi = 0 is
    /// the inflow).
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    NotFiniteNonNegative {
        /// Which argument (a field such as `xi`, written through [`Error::message_with`]).
        name: String,
        /// The value given.
        value: f64,
    },
    /// F or F' cannot be evaluated (or is infinite) at a pure phase phi = 0 or 1, where
    /// (2.13) needs F = 0 and the wall characteristics (4.7) need a finite F'.
    #[error(
        "flux `{flux}`: {what}({end}) = {value} is not finite at the pure phase phi = {end}: \
         (2.13) needs F = 0 there and the wall characteristics (4.7) need a finite F'; write \
         the formula so that it evaluates there, or regularise it \
         (e.g. phi ln((1 + eps)/(phi + eps)) for phi ln(1/phi))"
    )]
    SingularAtEnd {
        /// Flux name.
        flux: String,
        /// `F` or `F'`.
        what: String,
        /// 0 or 1.
        end: f64,
        /// The value there (NaN or infinite).
        value: f64,
    },
    /// F' has no sign change in (0, 1), so F has no interior maximum to normalise by.
    #[error("flux `{flux}`: F' has no sign change in (0, 1), so F has no interior maximum")]
    NoInteriorMaximum {
        /// Flux name.
        flux: String,
    },
    /// The flux lies outside the class the exact constructions of sections 5-6 are derived
    /// for: convex, or a single inflection point in (phi_max, 1) where F'' turns from
    /// negative to positive (3.5), or its mirror image, a single inflection in (0, phi_max)
    /// ([`crate::mirror`]). The finite-volume march (`segflux simulate`) and front tracking
    /// (`segflux track`) solve any flux.
    #[error(
        "flux `{flux}`: the exact constructions of sections 5-6 need a convex flux or a single \
         inflection point, in (phi_max, 1) = ({phi_max:.6}, 1) where F'' turns from negative \
         to positive, or in (0, phi_max) (the mirrored class); this flux has inflection points \
         at {inflections:?}. `segflux simulate` (finite volumes) and `segflux track` (front \
         tracking) solve any flux"
    )]
    OutsideClass {
        /// Flux name.
        flux: String,
        /// Where F is largest.
        phi_max: f64,
        /// Every point in (0, 1) where F'' changes sign, ascending.
        inflections: Vec<f64>,
    },
    /// A concentration that the construction needs an image point (3.6) of has none in
    /// [0, 1].
    #[error("flux `{flux}`: phi = {phi} has no image point (3.6) in [0, 1]")]
    NoImagePoint {
        /// Flux name.
        flux: String,
        /// The concentration.
        phi: f64,
    },
    /// A non-convex flux without phi_D (3.9), the concentration whose image point is 1.
    #[error(
        "flux `{flux}`: non-convex, but no concentration has the image point 1 (phi_D, (3.9))"
    )]
    NoPhiD {
        /// Flux name.
        flux: String,
    },
    /// The problem's parameters fall in a part of the parameter space whose solution
    /// structure the construction does not build. `psi_a_min`, when known, is the smallest
    /// psi_A the construction covers for this flux.
    #[error(
        "flux `{flux}`: psi_a = {psi_a}{}: {structure}",
        .psi_a_min.map_or(String::new(), |m| format!(" is below {m}"))
    )]
    NotCovered {
        /// Flux name.
        flux: String,
        /// Which structure arises instead.
        structure: Structure,
        /// The psi_A given.
        psi_a: f64,
        /// The smallest psi_A the construction covers (independent of S_r: xi scales as
        /// 1/S_r), where it has been computed.
        psi_a_min: Option<f64>,
    },
    /// A flux of the mirrored class is solved through the problem of F~(phi) = F(1 - phi)
    /// with 1 - phi0 or 1 - psi_A, which rounds to 0 or 1 here.
    #[error(
        "{name} = {value:e}: a flux of the mirrored class is solved through its reflection, \
         which needs 1 - {name} strictly inside (0, 1), and 1 - {name} rounds to a pure phase \
         in f64; use {name} >= 1.2e-16"
    )]
    MirrorRoundsAway {
        /// The parameter (`phi0` or `psi_A`).
        name: String,
        /// Its value.
        value: f64,
    },
    /// The closed-form engine (`"closed-form"`, [`crate::model::Engine::engine_name`]) was
    /// asked for a flux that is not the cubic family (3.4).
    ///
    /// The message names the family as the argument `cubic` of the field `flux`
    /// ([`Naming::argument`]).
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    NoClosedForm {
        /// Flux name.
        flux: String,
    },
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
    /// The ODE integrator failed.
    #[error("integrating {what}: {source}")]
    Ode {
        /// Which curve.
        what: String,
        /// The integrator's error (it says where).
        source: OdeError,
    },
    /// A solution value (e.g. one deserialised from JSON, or built by hand) is not one the
    /// solvers produce, so it cannot be evaluated; or a solution or an analysis is given
    /// with a flux other than the one it was computed for ([`Defect::OtherFlux`]).
    #[error("malformed solution: {defect}")]
    MalformedSolution {
        /// What is wrong with it.
        defect: Defect,
    },
    /// An input path names a device, FIFO, directory or other non-regular file.
    #[error("`{path}` is not a regular file (devices, FIFOs and directories are not read)")]
    NotARegularFile {
        /// The path.
        path: String,
    },
    /// An input file is larger than the cap.
    #[error("`{path}` has {bytes} bytes, more than the limit of {limit} bytes for an input file")]
    FileTooLarge {
        /// The path.
        path: String,
        /// Its size (at least; reading stops one byte past the limit).
        bytes: u64,
        /// The cap, [`crate::input::MAX_INPUT_FILE_BYTES`].
        limit: u64,
    },
    /// An input file is not UTF-8 text.
    #[error("`{path}` is not UTF-8 text (invalid byte at offset {byte_offset})")]
    NotUtf8 {
        /// The path.
        path: String,
        /// Offset of the first invalid byte.
        byte_offset: usize,
    },
    /// Interval arithmetic could not prove (2.13) on a box of phi.
    #[error("flux `{flux}`: cannot prove the flux valid on phi in [{}, {}]: {reason}", Num(*lo), Num(*hi))]
    NotProven {
        /// Flux name.
        flux: String,
        /// Lower end of the box.
        lo: f64,
        /// Upper end of the box.
        hi: f64,
        /// What could not be proven.
        reason: crate::rigorous::Unproven,
    },
    /// Interval arithmetic could not prove a velocity profile finite and positive.
    #[error("velocity profile `{profile}`: cannot prove u finite and positive on z in [{}, {}]: {}", Num(*lo), Num(*hi), reason.for_profile())]
    ProfileNotProven {
        /// Profile name.
        profile: String,
        /// Lower end of the box.
        lo: f64,
        /// Upper end of the box.
        hi: f64,
        /// What could not be proven.
        reason: crate::rigorous::Unproven,
    },
    /// An argument given as text (a velocity profile name, an evaluation point) could not be
    /// read.
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    BadArgument {
        /// The field the text is for, e.g. `velocity` (the message writes the field and the
        /// text through [`Naming::argument`]).
        field: String,
        /// The value as given.
        text: String,
        /// Why it was rejected.
        reason: String,
    },
    /// An argument that would have no effect in this combination: refused rather than
    /// silently ignored.
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    IgnoredArgument {
        /// The field, e.g. `waves` (written through [`Error::message_with`]).
        field: String,
        /// Why it does nothing, and what would make it count.
        reason: String,
    },
    /// The factor that normalises max F to 1/4 (or undoes the prescaling of an
    /// unnormalised family) is not a finite positive f64.
    #[error(
        "flux `{flux}`: the normalisation factor overflows (max F = {max_f:e} after scaling by 2^{prescale})"
    )]
    ScaleOverflow {
        /// Flux name.
        flux: String,
        /// The maximum of the prescaled F.
        max_f: f64,
        /// The power of two the formula was prescaled by.
        prescale: i32,
    },
    /// A requested grid or sample count would need more memory than allowed.
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    TooLarge {
        /// Which count, in field names (e.g. `nx * nz`, `points`; each field in it is written
        /// through [`Error::message_with`]).
        what: String,
        /// The count asked for.
        count: u128,
        /// The estimated memory.
        bytes: u128,
        /// The cap.
        limit: u128,
    },
}

/// A number in messages: shortest round-trip digits, in scientific form when very small or
/// very large (never 300 digits of a positional decimal).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

impl std::fmt::Display for Num {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let a = self.0.abs();
        if a == 0.0 || !a.is_finite() || (1e-4..1e15).contains(&a) {
            write!(f, "{}", self.0)
        } else {
            write!(f, "{:e}", self.0)
        }
    }
}

/// A solution structure that a construction does not build (see [`Error::NotCovered`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[non_exhaustive]
pub enum Structure {
    /// Normally graded inflow, non-convex flux: the semi-shock DE (6.18) reaches the
    /// semi-shock AC (the phi_C characteristic) before C, so the centred fan is cut off
    /// below the surface and neither structure (b) nor (c) of section 6.2 applies.
    DeMeetsAcBelowC,
    /// Normally graded inflow far below psi_A*: the shock GH above the non-centred fan
    /// reaches the surface (it always does: the lens holds the psi_A of large particles and
    /// rises) only on lens characteristics whose states are within double-precision reach
    /// of phi = 1 (1e-12 of [phi_D, phi_C] in the DE parameter; 1e-6 in phi° for a triple
    /// zero of F at 1, where xi_H ~ psi_A^-2), so H and HF are not computed.
    GhMissesSurface,
}

impl std::fmt::Display for Structure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Structure::DeMeetsAcBelowC => write!(
                f,
                "the semi-shock DE (6.18) reaches the semi-shock AC before C \
                 (xi_DE(phi_C) < xi_C), a structure that section 6.2 and figure 11 of the \
                 paper do not construct"
            ),
            Structure::GhMissesSurface => write!(
                f,
                "the shock GH of the pinched structure reaches the surface only on lens \
                 characteristics next to phi_D, whose states lie closer to phi = 1 than double \
                 precision resolves F there (the thinnest basal layers; for a triple zero of F \
                 at 1, H lies at xi of order psi_A^-2); the structure is the pinched one, but \
                 its H and HF are not computed"
            ),
        }
    }
}

/// What is wrong with a malformed solution (see [`Error::MalformedSolution`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Defect {
    /// A solution or an analysis was given with a flux other than the one it was computed
    /// for: the flux's fingerprint ([`crate::FluxFingerprint`]) differs at `phi`.
    OtherFlux {
        /// What recorded the fingerprint.
        recorded: crate::fingerprint::Recorded,
        /// Where the values differ.
        phi: f64,
        /// F(phi) of the flux it was computed for.
        was: f64,
        /// F(phi) of the flux given.
        given: f64,
    },
    /// A profile with no pieces.
    EmptyProfile,
    /// A non-centred fan where only constants and centred fans can be.
    UnexpectedNonCentredFan,
    /// The waves do not match the regime.
    WavesDoNotMatchRegime,
    /// A graded solution with a non-centred fan but no DE curve.
    NoDeCurve,
}

impl std::fmt::Display for Defect {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let text = match self {
            Defect::OtherFlux {
                recorded,
                phi,
                was,
                given,
            } => {
                return write!(
                    f,
                    "the {recorded} was computed for another flux: F({phi}) = {was:e} for that \
                     flux, {given:e} for the flux given"
                )
            }
            Defect::EmptyProfile => "a profile with no pieces",
            Defect::UnexpectedNonCentredFan => {
                "a non-centred fan where only constants and centred fans arise"
            }
            Defect::WavesDoNotMatchRegime => "its waves do not match its regime",
            Defect::NoDeCurve => "a non-centred fan without the semi-shock DE it leaves",
        };
        f.write_str(text)
    }
}

/// Result alias of this crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// How a message writes the inputs it names: each field (an input such as `delta`,
/// `xi_end`, `psi_a`, `nx`) and each argument given as text.
///
/// The messages of the library ([`std::fmt::Display`]) write each field as it is
/// ([`OwnNames`]); a front end that spells its inputs its own way passes its spelling to
/// `message_with` ([`Error::message_with`] here, and the same method on the errors of the
/// other segflux crates), so that every message is worded once, in the library. A command
/// line, for example, writes the field `psi_a` as `--psi-a`, and the argument `velocity`
/// given as `exponential:0` as `` `--velocity exponential:0` ``.
pub trait Naming {
    /// The name of `field`. A word that is no field of the front end comes back as it is:
    /// a count such as `delta nodes` asks for each of its words ([`name_fields`]).
    fn field(&self, field: &str) -> String;
    /// The argument `text` given for `field`: by default the field's name and the text in
    /// backticks, `` velocity `exponential:0` ``.
    fn argument(&self, field: &str, text: &str) -> String {
        format!("{} `{text}`", self.field(field))
    }
}

/// A function from a field to its name is a naming (with the default [`Naming::argument`]).
impl<F: Fn(&str) -> String> Naming for F {
    fn field(&self, field: &str) -> String {
        self(field)
    }
}

/// The library's own spelling of the inputs: each field as it is.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct OwnNames;

impl Naming for OwnNames {
    fn field(&self, field: &str) -> String {
        field.to_owned()
    }
}

/// `expr` (a count such as `nx * nz`, or `delta nodes`) with each identifier in it (a run of
/// ASCII letters, digits and `_`) written as a field by `names`, and everything else as it
/// is.
pub fn name_fields(expr: &str, names: &dyn Naming) -> String {
    let mut out = String::with_capacity(expr.len());
    let mut word = String::new();
    for c in expr.chars() {
        if c.is_ascii_alphanumeric() || c == '_' {
            word.push(c);
        } else {
            if !word.is_empty() {
                out += &names.field(&word);
                word.clear();
            }
            out.push(c);
        }
    }
    if !word.is_empty() {
        out += &names.field(&word);
    }
    out
}

/// Check that a concentration lies in [0, 1].
pub fn check_unit(name: &str, value: f64) -> Result<f64> {
    if (0.0..=1.0).contains(&value) {
        Ok(value)
    } else {
        Err(Error::OutOfUnitInterval {
            name: name.to_string(),
            value,
        })
    }
}

/// Check that a number is finite and >= 0.
pub fn check_non_negative(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(Error::NotFiniteNonNegative {
            name: name.to_string(),
            value,
        })
    }
}

/// Check that a number is positive and finite.
pub fn check_positive(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(Error::NotPositiveFinite {
            name: name.to_string(),
            value,
        })
    }
}

impl Error {
    /// The message with the inputs it names written by `names` (see [`Naming`]);
    /// `message_with(&OwnNames)` is the [`std::fmt::Display`] form.
    pub fn message_with(&self, names: &dyn Naming) -> String {
        self.named(names).unwrap_or_else(|| self.to_string())
    }

    /// The message of a variant that names an input, with the input written by `names`;
    /// `None` for the variants whose messages name none (their Display is the whole
    /// message).
    fn named(&self, names: &dyn Naming) -> Option<String> {
        Some(match self {
            Error::BadSetting { text, reason } => {
                format!("cannot read {}: {reason}", names.argument("setting", text))
            }
            Error::OutOfUnitInterval { name, value } => {
                format!("{} = {value} is outside [0, 1]", names.field(name))
            }
            Error::NotInOpenUnit { name, value } => format!(
                "{} = {value} must lie strictly inside (0, 1): at 0 or 1 the inflow is a single \
                 pure phase, which does not segregate",
                names.field(name)
            ),
            Error::NotPositiveFinite { name, value } => {
                format!(
                    "{} = {value} must be positive and finite",
                    names.field(name)
                )
            }
            Error::Unsolvable {
                name,
                value,
                reason,
            } => format!("{} = {value:e}: {reason}", names.field(name)),
            Error::NotFiniteNonNegative { name, value } => {
                format!("{} = {value} must be finite and >= 0", names.field(name))
            }
            Error::BadArgument {
                field,
                text,
                reason,
            } => format!("cannot read {}: {reason}", names.argument(field, text)),
            Error::IgnoredArgument { field, reason } => {
                format!("`{}` has no effect here: {reason}", names.field(field))
            }
            Error::NoClosedForm { flux } => format!(
                "flux `{flux}`: closed forms exist for the cubic family (3.4) only ({}); use \
                 the generic engine for this flux",
                names.argument("flux", "cubic")
            ),
            Error::TooLarge {
                what,
                count,
                bytes,
                limit,
            } => format!(
                "{} = {count} needs about {bytes} bytes, more than the limit of {limit} bytes; \
                 use fewer points",
                name_fields(what, names)
            ),
            _ => return None,
        })
    }

    /// [`Error::Formula`] for the parse error `e` of `formula` in `family`, quoting the
    /// window of the formula around the error's column.
    pub fn formula(family: &str, formula: &str, e: &crate::expr::ParseError) -> Self {
        let (excerpt, caret) = crate::expr::excerpt(formula, e.column);
        Error::Formula {
            family: family.to_string(),
            column: e.column,
            message: e.message.clone(),
            excerpt,
            caret,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A command line's naming: the fields it has flags for as `<flag>`, an argument as
    /// typed.
    struct Cli;

    impl Naming for Cli {
        fn field(&self, field: &str) -> String {
            match field {
                "psi_a" => "<psi-a>".into(),
                "phi0" | "velocity" | "waves" | "setting" | "nx" | "nz" | "sr" | "flux" => {
                    format!("<{}>", if field == "setting" { "set" } else { field })
                }
                other => other.to_owned(),
            }
        }
        fn argument(&self, field: &str, text: &str) -> String {
            format!("`{} {text}`", self.field(field))
        }
    }

    #[test]
    fn messages_name_fields_and_a_front_end_names_them_its_way() {
        let cases = [
            (
                Error::BadSetting {
                    text: "gamma=x".into(),
                    reason: "`x` is not a number".into(),
                },
                "cannot read setting `gamma=x`: `x` is not a number",
                "cannot read `<set> gamma=x`: `x` is not a number",
            ),
            (
                Error::BadArgument {
                    field: "velocity".into(),
                    text: "exponential:0".into(),
                    reason: "beta must be non-zero".into(),
                },
                "cannot read velocity `exponential:0`: beta must be non-zero",
                "cannot read `<velocity> exponential:0`: beta must be non-zero",
            ),
            (
                Error::IgnoredArgument {
                    field: "waves".into(),
                    reason: "it adds to the JSON output".into(),
                },
                "`waves` has no effect here: it adds to the JSON output",
                "`<waves>` has no effect here: it adds to the JSON output",
            ),
            (
                Error::TooLarge {
                    what: "nx * nz".into(),
                    count: 4,
                    bytes: 8,
                    limit: 2,
                },
                "nx * nz = 4 needs about 8 bytes, more than the limit of 2 bytes; use fewer points",
                "<nx> * <nz> = 4 needs about 8 bytes, more than the limit of 2 bytes; use fewer \
                 points",
            ),
            (
                check_unit("psi", 2.0).unwrap_err(),
                "psi = 2 is outside [0, 1]",
                "psi = 2 is outside [0, 1]",
            ),
            (
                Error::NotInOpenUnit {
                    name: "psi_a".into(),
                    value: 1.0,
                },
                "psi_a = 1 must lie strictly inside (0, 1): at 0 or 1 the inflow is a single pure \
                 phase, which does not segregate",
                "<psi-a> = 1 must lie strictly inside (0, 1): at 0 or 1 the inflow is a single \
                 pure phase, which does not segregate",
            ),
            (
                check_positive("sr", -1.0).unwrap_err(),
                "sr = -1 must be positive and finite",
                "<sr> = -1 must be positive and finite",
            ),
            (
                check_non_negative("sr", -1.0).unwrap_err(),
                "sr = -1 must be finite and >= 0",
                "<sr> = -1 must be finite and >= 0",
            ),
        ];
        for (e, own, cli) in cases {
            assert_eq!(e.to_string(), own);
            assert_eq!(e.message_with(&OwnNames), own);
            assert_eq!(e.message_with(&Cli), cli);
        }
        let e = Error::NoClosedForm { flux: "f".into() };
        assert_eq!(
            e.to_string(),
            "flux `f`: closed forms exist for the cubic family (3.4) only (flux `cubic`); use \
             the generic engine for this flux"
        );
        assert!(e.message_with(&Cli).contains("only (`<flux> cubic`); use"));
        // A variant that names no input reads the same for every naming.
        let e = Error::NoPhiD { flux: "f".into() };
        assert_eq!(e.message_with(&Cli), e.to_string());
        assert_eq!(name_fields("delta nodes", &Cli), "delta nodes");
        assert_eq!(name_fields("(nx*nz)", &Cli), "(<nx>*<nz>)");
    }
}
