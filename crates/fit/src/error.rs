//! The error type of segflux-fit.

use segflux_generic::error::{Naming, OwnNames};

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
    /// Data given as columns are malformed: the source, the 1-based row (none for the
    /// whole table), the column, and what is wrong.
    #[error("{source_name}: {}{message}", place(*row, column.as_deref()))]
    Columns {
        /// The name of the data.
        source_name: String,
        /// 1-based row, or `None` for a problem of the whole table (a missing column).
        row: Option<usize>,
        /// The column, or `None` for a problem of no one column.
        column: Option<String>,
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
    /// The fit was set up inconsistently (free names, models, data kinds), in words that
    /// name no input.
    #[error("{0}")]
    Setup(String),
    /// S_r (`sr`) was neither given nor free.
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    SrRequired,
    /// Not exactly one of the inflow inputs `phi0`, `psi_a`, `z_a`, `inflow` was given.
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    InflowChoice {
        /// How many were given.
        given: usize,
    },
    /// An input that is a depth z (`z_a`) or data in physical columns (a file) was given
    /// without a velocity profile to map z to psi by (4.2).
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    NeedsVelocity {
        /// `z_a`, or the data file with physical columns.
        what: VelocityNeed,
    },
    /// A number of the set-up is outside its range.
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    OutOfRange {
        /// The input (`z_a`, `point_window`, `delta`).
        field: &'static str,
        /// The value given.
        value: f64,
        /// The range, as text (`(0, 1)`).
        range: &'static str,
        /// Why the range is what it is.
        reason: &'static str,
    },
    /// A non-diffuse forward model (`exact`, `track`) was chosen with D_r > 0.
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    DiffuseNeedsFv {
        /// The model chosen.
        model: &'static str,
        /// The D_r given.
        dr: f64,
    },
    /// `dr` is free but the forward model is non-diffuse.
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    DrNotFree {
        /// The model.
        model: &'static str,
    },
    /// The node spacing `delta` was given for a model other than front tracking.
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    DeltaNeedsTrack,
    /// A name is listed twice among the free parameters.
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    ListedTwice {
        /// The name.
        name: String,
    },
    /// The inflow parameter named free is not that of the problem's inflow.
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    InflowNotFree {
        /// The name given (`psi_a` or `phi0`).
        name: String,
        /// The problem's own inflow parameter.
        inflow: &'static str,
    },
    /// The exact model was asked to solve a given inflow profile (it solves the
    /// homogeneous and graded inflows only).
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    ExactGivenInflow {
        /// Where the profile came from (a file name, `table`).
        source_name: String,
    },
    /// `psi_a` or `phi0` was named free with a given inflow profile, which has no parameter.
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    GivenInflowNotFree {
        /// The name given.
        name: String,
    },
    /// An interpolation was given for an inflow that is not a table of samples.
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    InterpolationNeedsTable,
    /// A model that fits profiles only was given observables.
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    ProfilesOnly {
        /// The model.
        model: &'static str,
    },
    /// The forward model failed everywhere the fit looked, or the optimiser found nothing.
    #[error("fit failed: {0}")]
    Failed(String),
    /// The linear algebra (faer's SVD) failed.
    #[error("singular value decomposition failed: {0}")]
    Svd(String),
}

/// What needs a velocity profile ([`Error::NeedsVelocity`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum VelocityNeed {
    /// The depth `z_a` of a graded inflow.
    ZA,
    /// A tabulated inflow of heights z.
    InflowHeights,
    /// A data file with physical columns (x, z).
    PhysicalData {
        /// The file.
        file: String,
    },
}

impl Error {
    /// The message with every input it names written by `names` ([`Naming`]: the command
    /// line writes `--sr`, Python `sr`); `message_with(&OwnNames)` is the
    /// [`std::fmt::Display`] form. The errors of the crates the fit runs are passed on with
    /// the same naming.
    pub fn message_with(&self, names: &dyn Naming) -> String {
        match self {
            Error::Generic(e) => e.message_with(names),
            Error::Fv(e) => e.message_with(names),
            Error::Track(e) => e.message_with(names),
            other => other.named(names).unwrap_or_else(|| other.to_string()),
        }
    }

    /// The message of a variant that names an input; `None` for the others.
    fn named(&self, n: &dyn Naming) -> Option<String> {
        Some(match self {
            Error::SrRequired => format!("{} is required unless sr is free", n.field("sr")),
            Error::InflowChoice { given } => format!(
                "give exactly one inflow ({given} given): {} (homogeneous), {} or {} (graded), \
                 or {} (a fixed profile: a table, layers or a formula)",
                n.field("phi0"),
                n.field("psi_a"),
                n.field("z_a"),
                n.field("inflow")
            ),
            Error::ExactGivenInflow { source_name } => format!(
                "the exact model solves the homogeneous ({}) and graded ({}) inflows only, \
                 not the profile of {} `{source_name}`: use {} or {}",
                n.field("phi0"),
                n.field("psi_a"),
                n.field("inflow"),
                n.argument("model", "fv"),
                n.argument("model", "track")
            ),
            Error::GivenInflowNotFree { name } => format!(
                "`{name}` cannot be free: the inflow is the fixed profile of {}, which has no \
                 parameter (give {} for a fitted inflow)",
                n.field("inflow"),
                n.field(name)
            ),
            Error::InterpolationNeedsTable => format!(
                "{} reads a tabulated inflow between its samples: it needs {} a table (a CSV \
                 file psi,phi or z,phi)",
                n.field("interpolation"),
                n.field("inflow")
            ),
            Error::NeedsVelocity { what } => match what {
                VelocityNeed::ZA => format!(
                    "{} needs a velocity profile ({}) to map z_A to psi_A by (4.2)",
                    n.field("z_a"),
                    n.field("velocity")
                ),
                VelocityNeed::InflowHeights => format!(
                    "a tabulated {} of heights z needs a velocity profile ({}) to map z to psi \
                     by (4.2)",
                    n.field("inflow"),
                    n.field("velocity")
                ),
                VelocityNeed::PhysicalData { file } => format!(
                    "{file}: physical columns (x, z) need a velocity profile ({}) to map z to \
                     psi by (4.2)",
                    n.field("velocity")
                ),
            },
            Error::OutOfRange {
                field,
                value,
                range,
                reason,
            } => format!(
                "{} = {value} must lie in {range}{}",
                n.field(field),
                if reason.is_empty() {
                    String::new()
                } else {
                    format!(" ({reason})")
                }
            ),
            Error::DiffuseNeedsFv { model, dr } => format!(
                "{} is non-diffuse (D_r = 0), but {} = {dr} was given: use {}",
                n.argument("model", model),
                n.field("dr"),
                n.argument("model", "fv")
            ),
            Error::DrNotFree { model } => format!(
                "`dr` cannot be free with the {model} model, which is non-diffuse (D_r = 0): \
                 use {}",
                n.argument("model", "fv")
            ),
            Error::DeltaNeedsTrack => format!(
                "{} is the node spacing of front tracking: it needs {}",
                n.field("delta"),
                n.argument("model", "track")
            ),
            Error::ListedTwice { name } => {
                format!("`{name}` is listed twice in {}", n.field("free"))
            }
            Error::InflowNotFree { name, inflow } => format!(
                "`{name}` cannot be free: the inflow is {} (given by {})",
                if *inflow == "phi0" {
                    "homogeneous"
                } else {
                    "normally graded"
                },
                n.field(inflow)
            ),
            Error::ProfilesOnly { model } => format!(
                "the {model} model fits profiles only: the key points of observables are \
                 properties of the non-diffuse exact solution (use {})",
                n.argument("model", "exact")
            ),
            _ => return None,
        })
    }
}

/// `row 3, column `phi`: ` and its shorter forms, for [`Error::Columns`].
fn place(row: Option<usize>, column: Option<&str>) -> String {
    match (row, column) {
        (Some(r), Some(c)) => format!("row {r}, column `{c}`: "),
        (Some(r), None) => format!("row {r}: "),
        (None, Some(c)) => format!("column `{c}`: "),
        (None, None) => String::new(),
    }
}

/// Result with this crate's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;
