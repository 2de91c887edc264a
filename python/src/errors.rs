//! The exception classes of segflux and the place where the Rust crates' errors become them.
//!
//! Every class subclasses `segflux.SegfluxError` and the builtin it means: `ValueError` for
//! bad values, parameters, data and input files; `RuntimeError` for a computation that did
//! not finish (a root finder, an ODE, a march, a tracking cap, an optimiser). Their
//! `__module__` is `segflux`, so they pickle and print as `segflux.ParameterError`.
//!
//! The rule for the mapping: every variant of every error enum is named in a match arm. The
//! enums of the segflux crates are `#[non_exhaustive]`, so the compiler demands a wildcard
//! arm as well; it maps to the base class, and `python/tests/test_conventions.py` reads the
//! variants from the crates' sources and checks each one against [`error_cases`], which
//! builds one value of every variant and converts it here. A new variant therefore fails that
//! test until it is given its class.

use pyo3::exceptions::{PyException, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};

use segflux_generic::riemann::RiemannError;
use segflux_generic::Error;

/// Python's naming of the library's inputs ([`segflux_generic::error::Naming`]): each field
/// is its keyword argument (`delta`, `psi_a`), and an argument as it is written in a call,
/// `model='fv'`.
pub(crate) struct PyNames;

impl segflux_generic::error::Naming for PyNames {
    fn field(&self, field: &str) -> String {
        field.to_owned()
    }

    fn argument(&self, field: &str, text: &str) -> String {
        format!("{field}='{text}'")
    }
}

/// The exception classes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Class {
    Segflux,
    Flux,
    NotCovered,
    Parameter,
    Family,
    Numerical,
    Simulation,
    Tracking,
    Data,
    Fit,
}

/// The builtin a class also subclasses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Builtin {
    /// `Exception` (the base class only).
    Exception,
    /// Bad values, parameters, data and input files.
    Value,
    /// A computation that did not finish.
    Runtime,
}

impl Class {
    /// Every class, the base first (the order of [`TYPES`]).
    pub(crate) const ALL: [Class; 10] = [
        Class::Segflux,
        Class::Flux,
        Class::NotCovered,
        Class::Parameter,
        Class::Family,
        Class::Numerical,
        Class::Simulation,
        Class::Tracking,
        Class::Data,
        Class::Fit,
    ];

    fn index(self) -> usize {
        self as usize
    }

    pub(crate) fn name(self) -> &'static str {
        match self {
            Class::Segflux => "SegfluxError",
            Class::Flux => "FluxError",
            Class::NotCovered => "NotCoveredError",
            Class::Parameter => "ParameterError",
            Class::Family => "FamilyError",
            Class::Numerical => "NumericalError",
            Class::Simulation => "SimulationError",
            Class::Tracking => "TrackingError",
            Class::Data => "DataError",
            Class::Fit => "FitError",
        }
    }

    fn builtin(self) -> Builtin {
        match self {
            Class::Segflux => Builtin::Exception,
            Class::Flux | Class::NotCovered | Class::Parameter | Class::Family | Class::Data => {
                Builtin::Value
            }
            Class::Numerical | Class::Simulation | Class::Tracking | Class::Fit => Builtin::Runtime,
        }
    }

    fn doc(self) -> &'static str {
        match self {
            Class::Segflux => {
                "Base class of every error raised by segflux.\n\n\
                 Each subclass also subclasses the builtin it means: ``ValueError`` for bad\n\
                 values, parameters, data and input files (:class:`ParameterError`,\n\
                 :class:`FluxError`, :class:`NotCoveredError`, :class:`FamilyError`,\n\
                 :class:`DataError`), ``RuntimeError`` for a computation that did not finish\n\
                 (:class:`NumericalError`, :class:`SimulationError`, :class:`TrackingError`,\n\
                 :class:`FitError`).\n\n\
                 Examples\n\
                 --------\n\
                 >>> import segflux\n\
                 >>> try:\n\
                 ...     segflux.Flux.family(\"cubic\", gamma=2.0)\n\
                 ... except ValueError as e:\n\
                 ...     print(type(e).__name__, isinstance(e, segflux.SegfluxError))\n\
                 ParameterError True\n"
            }
            Class::Flux => {
                "A flux that violates (2.13) or lies outside the exact constructions' class.\n\n\
                 A ``ValueError``, raised when F is not zero at phi = 0 and 1, not positive\n\
                 inside, not finite, cannot be normalised, or, for the exact solutions of\n\
                 sections 5-6, has more than one inflection point (front tracking and finite\n\
                 volumes solve any flux).\n"
            }
            Class::NotCovered => {
                "Parameters whose solution structure the exact construction does not build.\n\n\
                 A ``ValueError``.\n\n\
                 Attributes\n\
                 ----------\n\
                 psi_a_min : float or None\n\
                 \x20   The smallest psi_A the construction covers for this flux, where known.\n"
            }
            Class::Parameter => {
                "An argument outside its range (a ``ValueError``).\n\n\
                 A concentration outside [0, 1], S_r <= 0, a station xi < 0, an unknown parameter name, an inflow\n\
                 that is not a concentration profile, a count that would not fit in memory.\n"
            }
            Class::Family => {
                "A flux family that cannot be read (a ``ValueError``).\n\n\
                 RON syntax, formula syntax, unknown names, a file that cannot be read.\n"
            }
            Class::Numerical => {
                "A root finder, eigenvalue solver or ODE integration that failed.\n\n\
                 A ``RuntimeError``; the message says what and where.\n"
            }
            Class::Simulation => {
                "A finite-volume march that did not finish (a ``RuntimeError``).\n\n\
                 More steps than the limit, a Picard iteration that did not converge, a state that\n\
                 became non-finite.\n"
            }
            Class::Tracking => {
                "Front tracking stopped at its cap on fronts or interactions.\n\n\
                 A ``RuntimeError``.\n\n\
                 Attributes\n\
                 ----------\n\
                 what : str\n\
                 \x20   ``fronts`` or ``interactions``.\n\
                 count : int\n\
                 \x20   The count reached.\n\
                 limit : int\n\
                 \x20   The cap.\n\
                 xi : float\n\
                 \x20   Where the run stopped.\n"
            }
            Class::Data => {
                "A measurement file or table that cannot be read (a ``ValueError``).\n\n\
                 Attributes\n\
                 ----------\n\
                 file : str\n\
                 \x20   The file (or the name of the table given as arrays).\n\
                 line : int\n\
                 \x20   1-based line, where known.\n\
                 column : int\n\
                 \x20   1-based column (CSV field), where known.\n"
            }
            Class::Fit => {
                "A fit whose model failed everywhere it looked, or that found nothing.\n\n\
                 A ``RuntimeError``.\n"
            }
        }
    }

    /// The class object, made on first use: `type(name, (SegfluxError, builtin), ...)`.
    pub(crate) fn type_object(self, py: Python<'_>) -> PyResult<Bound<'_, PyType>> {
        TYPES[self.index()]
            .get_or_try_init(py, || {
                let bases = match self.builtin() {
                    Builtin::Exception => PyTuple::new(py, [py.get_type::<PyException>()])?,
                    b => PyTuple::new(
                        py,
                        [
                            Class::Segflux.type_object(py)?,
                            match b {
                                Builtin::Value => py.get_type::<PyValueError>(),
                                _ => py.get_type::<PyRuntimeError>(),
                            },
                        ],
                    )?,
                };
                let ns = PyDict::new(py);
                ns.set_item("__module__", "segflux")?;
                ns.set_item("__doc__", self.doc())?;
                let ty = py
                    .get_type::<PyType>()
                    .call1((self.name(), bases, ns))?
                    .cast_into::<PyType>()?;
                Ok::<_, PyErr>(ty.unbind())
            })
            .map(|t| t.bind(py).clone())
    }

    /// An exception of this class with `msg`.
    pub(crate) fn err(self, msg: impl Into<String>) -> PyErr {
        let msg = msg.into();
        Python::attach(|py| match self.type_object(py) {
            Ok(t) => PyErr::from_type(t, msg),
            Err(e) => e,
        })
    }
}

static TYPES: [PyOnceLock<Py<PyType>>; 10] = [const { PyOnceLock::new() }; 10];

macro_rules! handle {
    ($($rust:ident => $class:ident),* $(,)?) => {$(
        #[doc = concat!("`segflux.", stringify!($rust), "`.")]
        pub(crate) struct $rust;
        impl $rust {
            /// The exception with this message.
            pub(crate) fn new_err(msg: impl Into<String>) -> PyErr {
                Class::$class.err(msg)
            }
        }
    )*};
}

handle!(
    ParameterError => Parameter,
    NumericalError => Numerical,
    DataError => Data,
    FitError => Fit,
);

/// Set attributes on the exception value (best effort: a failure leaves the message).
fn with_attrs(err: PyErr, attrs: impl FnOnce(&Bound<'_, PyAny>) -> PyResult<()>) -> PyErr {
    Python::attach(|py| {
        let _ = attrs(err.value(py));
    });
    err
}

/// The class of a segflux-generic error.
pub(crate) fn generic_class(e: &Error) -> Class {
    match e {
        Error::NotCovered { .. } => Class::NotCovered,
        Error::NotZeroAtEnd { .. }
        | Error::NotPositive { .. }
        | Error::NonFinite { .. }
        | Error::SingularAtEnd { .. }
        | Error::NoInteriorMaximum { .. }
        | Error::OutsideClass { .. }
        | Error::NoImagePoint { .. }
        | Error::NoPhiD { .. }
        | Error::NoClosedForm { .. }
        | Error::NotProven { .. }
        | Error::ScaleOverflow { .. } => Class::Flux,
        Error::OutOfUnitInterval { .. }
        | Error::NotInOpenUnit { .. }
        | Error::NotPositiveFinite { .. }
        | Error::NotFiniteNonNegative { .. }
        | Error::ParameterOutOfRange { .. }
        | Error::UnknownParameter { .. }
        | Error::BadSetting { .. }
        | Error::BadArgument { .. }
        | Error::IgnoredArgument { .. }
        | Error::TooLarge { .. }
        | Error::BadInflow { .. }
        | Error::InflowFormula { .. }
        | Error::MirrorRoundsAway { .. }
        | Error::ProfileNotProven { .. }
        | Error::MalformedSolution { .. }
        | Error::Unsolvable { .. }
        | Error::BadAxis { .. }
        | Error::BadStudy { .. } => Class::Parameter,
        Error::Ron { .. }
        | Error::Formula { .. }
        | Error::Io { .. }
        | Error::UnknownFlux { .. }
        | Error::BadFamily { .. }
        | Error::NotARegularFile { .. }
        | Error::FileTooLarge { .. }
        | Error::NotUtf8 { .. } => Class::Family,
        Error::NoBracket { .. }
        | Error::NonFiniteValue { .. }
        | Error::IterationCap { .. }
        | Error::Eigenvalues { .. }
        | Error::Ode { .. } => Class::Numerical,
        // Forced by #[non_exhaustive]; test_conventions.py fails on any variant not above.
        _ => Class::Segflux,
    }
}

/// A segflux-generic error as the exception of its class (the message is the Rust one).
pub(crate) fn to_py(e: Error) -> PyErr {
    let class = generic_class(&e);
    let err = class.err(e.to_string());
    match e {
        Error::NotCovered { psi_a_min, .. } => {
            with_attrs(err, |v| v.setattr("psi_a_min", psi_a_min))
        }
        _ => err,
    }
}

/// A segflux-fv error as the exception of its class.
pub(crate) fn fv_to_py(e: segflux_fv::Error) -> PyErr {
    use segflux_fv::Error as E;
    let msg = e.to_string();
    match e {
        E::Generic(g) => to_py(g),
        E::InvalidParameter { .. }
        | E::Formula { .. }
        | E::BadDiffusivity { .. }
        | E::StationBeyondEnd { .. } => Class::Parameter.err(msg),
        E::Io { path, .. } => with_attrs(Class::Data.err(msg), |v| v.setattr("file", path)),
        E::TooManySteps { .. }
        | E::PicardNotConverged { .. }
        | E::NonFinite { .. }
        | E::Balance { .. } => Class::Simulation.err(msg),
        E::Ode(_) => Class::Numerical.err(msg),
        // Forced by #[non_exhaustive]; test_conventions.py fails on any variant not above.
        _ => Class::Segflux.err(msg),
    }
}

/// A mixture error as the exception of its class.
pub(crate) fn mix_to_py(e: segflux_mix::Error) -> PyErr {
    use segflux_mix::Error as E;
    let msg = e.to_string();
    match e {
        E::Generic(g) => to_py(g),
        E::Fv(f) => fv_to_py(f),
        E::Ron { .. } | E::BadMixture { .. } | E::Formula { .. } => Class::Family.err(msg),
        E::BadRate { .. }
        | E::UnknownParameter { .. }
        | E::ParameterOutOfRange { .. }
        | E::BadSetting { .. }
        | E::BadInflow { .. }
        | E::InvalidParameter { .. }
        | E::ExactUnavailable { .. }
        | E::EllipticNeedsDiffusion { .. } => Class::Parameter.err(msg),
        E::PairLawNotPositive { .. } | E::PairLawNotProven { .. } | E::PairLawDerivative { .. } => {
            Class::Flux.err(msg)
        }
        E::Elliptic { .. }
        | E::PositivityLost { .. }
        | E::NonFinite { .. }
        | E::TooManySteps { .. } => Class::Simulation.err(msg),
        E::Eigenvalues { .. } => Class::Numerical.err(msg),
        // Forced by #[non_exhaustive]; test_conventions.py fails on any variant not above.
        _ => Class::Segflux.err(msg),
    }
}

/// A front-tracking error as the exception of its class; `TooMany` carries its counts.
pub(crate) fn track_to_py(e: segflux_track::Error) -> PyErr {
    use segflux_track::Error as E;
    let msg = e.to_string();
    match e {
        E::Flux(g) => to_py(g),
        E::TooMany {
            what,
            count,
            limit,
            xi,
        } => with_attrs(Class::Tracking.err(msg), |v| {
            v.setattr("what", what)?;
            v.setattr("count", count)?;
            v.setattr("limit", limit)?;
            v.setattr("xi", xi)
        }),
        E::BadDelta { .. }
        | E::BadXiEnd { .. }
        | E::BadSr { .. }
        | E::BadPoint { .. }
        | E::Inflow { .. } => Class::Parameter.err(msg),
        // Forced by #[non_exhaustive]; test_conventions.py fails on any variant not above.
        _ => Class::Segflux.err(msg),
    }
}

/// A Riemann-problem error as the exception of its class.
pub(crate) fn riemann_to_py(e: RiemannError) -> PyErr {
    let msg = e.to_string();
    match e {
        RiemannError::BadState { .. }
        | RiemannError::BadSr { .. }
        | RiemannError::BadPoint { .. } => Class::Parameter.err(msg),
        RiemannError::Contact { .. } | RiemannError::EnvelopeCrossing { .. } => {
            Class::Numerical.err(msg)
        }
        RiemannError::Flux(g) => to_py(g),
        // Forced by #[non_exhaustive]; test_conventions.py fails on any variant not above.
        _ => Class::Segflux.err(msg),
    }
}

/// The variant's name, from its `Debug` form (`NoBracket { .. }` -> `NoBracket`).
fn variant(debug: String) -> String {
    debug
        .split(|c: char| !c.is_alphanumeric() && c != '_')
        .next()
        .unwrap_or_default()
        .to_string()
}

/// One value of every variant of every error enum the package converts, converted: a list
/// of (enum, variant, exception). For `test_conventions.py`, which checks each exception's
/// class and that no variant of the crates' sources is missing here.
#[pyfunction]
#[pyo3(name = "_error_cases")]
pub(crate) fn error_cases(py: Python<'_>) -> Vec<(&'static str, String, Py<PyAny>)> {
    use segflux_generic::error::{Defect, Structure};
    use segflux_generic::ode::OdeError;
    use segflux_generic::rigorous::Unproven;
    let s = || "x".to_string();
    let ode = OdeError::MaxSteps { t: 0.5, steps: 9 };
    let generic = || -> Vec<Error> {
        vec![
            Error::Ron {
                source_name: s(),
                line: 1,
                column: 2,
                message: s(),
            },
            Error::Formula {
                family: s(),
                column: 1,
                message: s(),
                excerpt: s(),
                caret: s(),
            },
            Error::BadInflow {
                source_name: s(),
                reason: s(),
            },
            Error::InflowFormula {
                excerpt: s(),
                column: 1,
                message: s(),
                caret: s(),
            },
            Error::Io {
                path: s(),
                message: s(),
            },
            Error::UnknownFlux {
                name: s(),
                known: s(),
            },
            Error::UnknownParameter {
                family: s(),
                name: s(),
                known: s(),
            },
            Error::BadSetting {
                text: s(),
                reason: s(),
            },
            Error::ParameterOutOfRange {
                family: s(),
                name: s(),
                value: 2.0,
                min: 0.0,
                max: 1.0,
            },
            Error::BadFamily {
                family: s(),
                message: s(),
            },
            Error::NotZeroAtEnd {
                flux: s(),
                end: 1.0,
                value: 0.1,
            },
            Error::NotPositive {
                flux: s(),
                phi: 0.5,
                value: -1.0,
            },
            Error::NonFinite {
                flux: s(),
                what: s(),
                phi: 0.5,
                value: f64::NAN,
            },
            Error::OutOfUnitInterval {
                name: s(),
                value: 2.0,
            },
            Error::NotInOpenUnit {
                name: s(),
                value: 1.0,
            },
            Error::NotPositiveFinite {
                name: s(),
                value: -1.0,
            },
            Error::NotFiniteNonNegative {
                name: s(),
                value: -1.0,
            },
            Error::SingularAtEnd {
                flux: s(),
                what: s(),
                end: 0.0,
                value: f64::INFINITY,
            },
            Error::NoInteriorMaximum { flux: s() },
            Error::OutsideClass {
                flux: s(),
                phi_max: 0.5,
                inflections: vec![0.2, 0.8],
            },
            Error::NoImagePoint {
                flux: s(),
                phi: 0.5,
            },
            Error::NoPhiD { flux: s() },
            Error::NotCovered {
                flux: s(),
                structure: Structure::DeMeetsAcBelowC,
                psi_a: 0.01,
                psi_a_min: Some(0.02),
            },
            Error::MirrorRoundsAway {
                name: s(),
                value: 1e-17,
            },
            Error::NoClosedForm { flux: s() },
            Error::NoBracket {
                what: s(),
                lo: 0.0,
                hi: 1.0,
                f_lo: 1.0,
                f_hi: 1.0,
            },
            Error::NonFiniteValue {
                what: s(),
                x: 0.5,
                value: f64::NAN,
            },
            Error::IterationCap {
                what: s(),
                iterations: 100,
                lo: 0.0,
                hi: 1.0,
            },
            Error::Eigenvalues {
                what: s(),
                degree: 8,
            },
            Error::Ode {
                what: s(),
                source: ode.clone(),
            },
            Error::MalformedSolution {
                defect: Defect::EmptyProfile,
            },
            Error::NotARegularFile { path: s() },
            Error::FileTooLarge {
                path: s(),
                bytes: 2,
                limit: 1,
            },
            Error::NotUtf8 {
                path: s(),
                byte_offset: 0,
            },
            Error::NotProven {
                flux: s(),
                lo: 0.0,
                hi: 1.0,
                reason: Unproven::Positivity,
            },
            Error::ProfileNotProven {
                profile: s(),
                lo: 0.0,
                hi: 1.0,
                reason: Unproven::Unbounded,
            },
            Error::BadArgument {
                field: s(),
                text: s(),
                reason: s(),
            },
            Error::IgnoredArgument {
                field: s(),
                reason: s(),
            },
            Error::Unsolvable {
                name: s(),
                value: 1e-200,
                reason: s(),
            },
            Error::BadAxis {
                text: s(),
                reason: s(),
            },
            Error::BadStudy { reason: s() },
            Error::ScaleOverflow {
                flux: s(),
                max_f: 1e300,
                prescale: 1000,
            },
            Error::TooLarge {
                what: s(),
                count: 1 << 70,
                bytes: 1 << 80,
                limit: 1 << 30,
            },
        ]
    };
    let generic_one = || Error::NoPhiD { flux: s() };
    let fv = vec![
        segflux_fv::Error::Generic(generic_one()),
        segflux_fv::Error::InvalidParameter {
            name: s(),
            value: 0.0,
            requirement: s(),
        },
        segflux_fv::Error::Formula {
            what: s(),
            excerpt: s(),
            column: 1,
            message: s(),
            caret: s(),
        },
        segflux_fv::Error::BadDiffusivity {
            formula: s(),
            phi: 0.5,
            value: -1.0,
        },
        segflux_fv::Error::TooManySteps {
            xi_end: 1.0,
            steps: 1e9,
            step: 1e-9,
            cells: 10,
            max_steps: 10,
        },
        segflux_fv::Error::PicardNotConverged {
            xi: 0.5,
            iterations: 50,
            change: 1e-3,
            tolerance: 1e-12,
        },
        segflux_fv::Error::NonFinite { xi: 0.5, cell: 3 },
        segflux_fv::Error::Balance { reason: s() },
        segflux_fv::Error::Ode(ode.clone()),
        segflux_fv::Error::Io {
            path: s(),
            message: s(),
        },
        segflux_fv::Error::StationBeyondEnd {
            station: 2.0,
            xi_end: 1.0,
        },
    ];
    let mix = vec![
        segflux_mix::Error::Generic(generic_one()),
        segflux_mix::Error::Fv(segflux_fv::Error::Balance { reason: s() }),
        segflux_mix::Error::Ron {
            source_name: s(),
            line: 1,
            column: 2,
            message: s(),
        },
        segflux_mix::Error::BadMixture {
            mixture: s(),
            message: s(),
        },
        segflux_mix::Error::Formula {
            pair: s(),
            formula: s(),
            column: 1,
            message: s(),
            caret: s(),
        },
        segflux_mix::Error::BadRate {
            pair: s(),
            rate: -1.0,
        },
        segflux_mix::Error::UnknownParameter {
            mixture: s(),
            name: s(),
            known: s(),
        },
        segflux_mix::Error::ParameterOutOfRange {
            mixture: s(),
            name: s(),
            value: 2.0,
            min: 0.0,
            max: 1.0,
        },
        segflux_mix::Error::BadSetting {
            text: s(),
            reason: s(),
        },
        segflux_mix::Error::PairLawNotPositive {
            pair: s(),
            formula: s(),
            composition: s(),
            value: -1.0,
        },
        segflux_mix::Error::PairLawNotProven {
            pair: s(),
            formula: s(),
            variable: s(),
            lo: 0.0,
            hi: 1.0,
            reason: s(),
        },
        segflux_mix::Error::PairLawDerivative {
            pair: s(),
            formula: s(),
            variable: s(),
            composition: s(),
            value: f64::NAN,
        },
        segflux_mix::Error::BadInflow {
            source_name: s(),
            reason: s(),
        },
        segflux_mix::Error::InvalidParameter {
            name: s(),
            value: 0.0,
            requirement: s(),
        },
        segflux_mix::Error::Elliptic {
            xi: 0.5,
            psi: 0.5,
            cell: 3,
            composition: s(),
            imaginary: 0.1,
        },
        segflux_mix::Error::PositivityLost {
            xi: 0.5,
            cell: 3,
            species: s(),
            value: -0.1,
        },
        segflux_mix::Error::NonFinite { xi: 0.5, cell: 3 },
        segflux_mix::Error::TooManySteps {
            xi_end: 1.0,
            steps: 1e9,
            step: 1e-9,
            cells: 10,
            max_steps: 10,
        },
        segflux_mix::Error::ExactUnavailable { reason: s() },
        segflux_mix::Error::EllipticNeedsDiffusion { dr: 0.0 },
        segflux_mix::Error::Eigenvalues {
            size: 2,
            composition: s(),
        },
    ];
    let track = || {
        vec![
            segflux_track::Error::BadDelta { value: 1.0 },
            segflux_track::Error::BadXiEnd { value: -1.0 },
            segflux_track::Error::BadSr { value: 0.0 },
            segflux_track::Error::BadPoint {
                xi: -1.0,
                psi: 0.5,
                xi_end: 1.0,
            },
            segflux_track::Error::TooMany {
                what: "fronts",
                count: 11,
                limit: 10,
                xi: 0.5,
            },
            segflux_track::Error::Inflow {
                field: s(),
                path: Some(s()),
                message: s(),
            },
            segflux_track::Error::Flux(generic_one()),
        ]
    };
    let fit = vec![
        segflux_fit::Error::Io {
            path: s(),
            message: s(),
        },
        segflux_fit::Error::Data {
            file: s(),
            line: 2,
            column: 3,
            message: s(),
        },
        segflux_fit::Error::Columns {
            source_name: s(),
            row: Some(2),
            column: Some("phi".into()),
            message: s(),
        },
        segflux_fit::Error::Generic(generic_one()),
        segflux_fit::Error::Fv(segflux_fv::Error::Balance { reason: s() }),
        segflux_fit::Error::Track(segflux_track::Error::BadSr { value: 0.0 }),
        segflux_fit::Error::Setup(s()),
        segflux_fit::Error::SrRequired,
        segflux_fit::Error::InflowChoice { given: 2 },
        segflux_fit::Error::NeedsVelocity {
            what: segflux_fit::error::VelocityNeed::ZA,
        },
        segflux_fit::Error::OutOfRange {
            field: "z_a",
            value: 2.0,
            range: "(0, 1)",
            reason: "",
        },
        segflux_fit::Error::DiffuseNeedsFv {
            model: "exact",
            dr: 0.1,
        },
        segflux_fit::Error::DrNotFree { model: "exact" },
        segflux_fit::Error::DeltaNeedsTrack,
        segflux_fit::Error::ListedTwice { name: s() },
        segflux_fit::Error::InflowNotFree {
            name: "phi0".into(),
            inflow: "psi_a",
        },
        segflux_fit::Error::ExactGivenInflow { source_name: s() },
        segflux_fit::Error::GivenInflowNotFree { name: s() },
        segflux_fit::Error::InterpolationNeedsTable,
        segflux_fit::Error::ProfilesOnly { model: "fv" },
        segflux_fit::Error::Failed(s()),
        segflux_fit::Error::Svd(s()),
    ];
    let riemann = vec![
        RiemannError::BadState {
            field: s(),
            value: 2.0,
        },
        RiemannError::BadSr { value: 0.0 },
        RiemannError::BadPoint { xi: -1.0 },
        RiemannError::Contact {
            lo: 0.0,
            hi: 1.0,
            near: 0.5,
            reason: s(),
        },
        RiemannError::EnvelopeCrossing {
            lo: 0.0,
            hi: 1.0,
            phi: 0.5,
            by: 1e-3,
        },
        RiemannError::Flux(generic_one()),
    ];
    let mut out = Vec::new();
    let mut add = |name: &'static str, debug: String, e: PyErr| {
        out.push((name, variant(debug), e.into_value(py).into_any()));
    };
    for e in generic() {
        add("segflux_generic::Error", format!("{e:?}"), to_py(e));
    }
    for e in fv {
        add("segflux_fv::Error", format!("{e:?}"), fv_to_py(e));
    }
    for e in track() {
        add("segflux_track::Error", format!("{e:?}"), track_to_py(e));
    }
    for e in mix {
        add("segflux_mix::Error", format!("{e:?}"), mix_to_py(e));
    }
    for e in fit {
        add(
            "segflux_fit::Error",
            format!("{e:?}"),
            crate::fit::fit_to_py(e),
        );
    }
    for e in riemann {
        add(
            "segflux_generic::riemann::RiemannError",
            format!("{e:?}"),
            riemann_to_py(e),
        );
    }
    out
}

/// Add the classes to the module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    for c in Class::ALL {
        m.add(c.name(), c.type_object(m.py())?)?;
    }
    m.add_function(wrap_pyfunction!(error_cases, m)?)?;
    Ok(())
}
