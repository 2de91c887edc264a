//! `segflux.fit(...)`: flux parameters, S_r, D_r and the inflow from measurements
//! (segflux-fit), set up as `segflux fit` sets them up (src/fit_cmd.rs).

use std::collections::BTreeMap;

use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use segflux_fit::data::{read_observables, read_profiles};
use segflux_fit::{Data, Fit, FitResult, InflowSource, ModelChoice, Observables, Profiles};
use segflux_generic::{FluxFamily, VelocityProfile};

use crate::{fv_to_py, to_py, DataError, FitError, NativeFlux, NumericalError, ParameterError};

/// The fit error as the exception of the same kind; a data error carries file, line and
/// column.
pub(crate) fn fit_to_py(e: segflux_fit::Error) -> PyErr {
    use segflux_fit::Error as E;
    let msg = e.message_with(&crate::errors::PyNames);
    match e {
        E::Generic(g) => to_py(g),
        E::Fv(f) => fv_to_py(f),
        E::Data {
            file, line, column, ..
        } => {
            let err = DataError::new_err(msg);
            Python::attach(|py| {
                let v = err.value(py);
                let _ = v.setattr("file", file);
                let _ = v.setattr("line", line);
                let _ = v.setattr("column", column);
            });
            err
        }
        E::Columns {
            source_name,
            row,
            column,
            ..
        } => {
            let err = DataError::new_err(msg);
            Python::attach(|py| {
                let v = err.value(py);
                let _ = v.setattr("file", source_name);
                let _ = v.setattr("row", row);
                let _ = v.setattr("column", column);
            });
            err
        }
        E::Io { path, .. } => {
            let err = DataError::new_err(msg);
            Python::attach(|py| {
                let _ = err.value(py).setattr("file", path);
            });
            err
        }
        E::Setup(_)
        | E::SrRequired
        | E::InflowChoice { .. }
        | E::NeedsVelocity { .. }
        | E::OutOfRange { .. }
        | E::DiffuseNeedsFv { .. }
        | E::DrNotFree { .. }
        | E::DeltaNeedsTrack
        | E::ListedTwice { .. }
        | E::InflowNotFree { .. }
        | E::ExactGivenInflow { .. }
        | E::GivenInflowNotFree { .. }
        | E::InterpolationNeedsTable
        | E::ProfilesOnly { .. } => ParameterError::new_err(msg),
        E::Track(t) => crate::track::track_to_py(t),
        E::Failed(_) => FitError::new_err(msg),
        E::Svd(_) => NumericalError::new_err(msg),
        // Forced by #[non_exhaustive]: crate::errors states the rule and its test.
        _ => crate::errors::Class::Segflux.err(msg),
    }
}

/// Profiles given as named columns: the source's name and the columns.
pub(crate) type ProfileColumns = (String, Vec<(String, Vec<f64>)>);
/// Observables given as columns: the source's name, the names, values and sigmas.
pub(crate) type ObservableColumns = (String, Vec<String>, Vec<f64>, Option<Vec<f64>>);

/// Where the data come from: a file, or columns of numbers from the Python layer (checked
/// by segflux-fit's `from_columns`, as a file is).
pub(crate) enum Source<C> {
    File(String),
    Columns(C),
}

/// Everything a fit needs, owned (so it runs without the GIL).
pub(crate) struct Request {
    pub family: FluxFamily,
    pub settings: Vec<(String, f64)>,
    pub free: Vec<String>,
    pub profiles: Option<Source<ProfileColumns>>,
    pub observables: Option<Source<ObservableColumns>>,
    pub phi0: Option<f64>,
    pub psi_a: Option<f64>,
    pub z_a: Option<f64>,
    pub inflow: Option<InflowSource>,
    pub interpolation: Option<String>,
    pub velocity: Option<String>,
    pub sr: Option<f64>,
    pub dr: Option<f64>,
    pub model: Option<String>,
    pub cells: usize,
    pub delta: Option<f64>,
    pub point_window: f64,
    pub intervals: bool,
}

type PyRes<T> = Result<T, PyErr>;

/// A flux's identity as the JSON gives it: family and parameter values.
pub(crate) type Identity = (String, BTreeMap<String, f64>);

fn setup_err(m: String) -> PyErr {
    ParameterError::new_err(m)
}

impl Request {
    fn data(&self) -> PyRes<Data> {
        let f = fit_to_py;
        Ok(match (&self.profiles, &self.observables) {
            (Some(Source::File(p)), None) => Data::Profiles(read_profiles(p).map_err(f)?),
            (Some(Source::Columns((name, cols))), None) => {
                let refs: Vec<(&str, &[f64])> = cols
                    .iter()
                    .map(|(n, v)| (n.as_str(), v.as_slice()))
                    .collect();
                Data::Profiles(Profiles::from_columns(name, &refs).map_err(f)?)
            }
            (None, Some(Source::File(p))) => Data::Observables(read_observables(p).map_err(f)?),
            (None, Some(Source::Columns((name, names, values, sigmas)))) => {
                let names: Vec<&str> = names.iter().map(String::as_str).collect();
                Data::Observables(
                    Observables::from_columns(name, &names, values, sigmas.as_deref())
                        .map_err(f)?,
                )
            }
            _ => {
                return Err(setup_err(
                    "give exactly one of profiles or observables".into(),
                ))
            }
        })
    }

    /// The library's request (segflux-fit's defaults, model rule and checks, shared with
    /// the command line).
    fn request(&self) -> PyRes<segflux_fit::Request> {
        let model = match self.model.as_deref() {
            None => None,
            Some("exact") => Some(ModelChoice::Exact),
            Some("fv") => Some(ModelChoice::Fv),
            Some("track") => Some(ModelChoice::Track),
            Some(other) => {
                return Err(setup_err(format!(
                    "model={other:?}: expected 'exact', 'fv' or 'track'"
                )))
            }
        };
        let velocity = self
            .velocity
            .as_deref()
            .map(VelocityProfile::parse)
            .transpose()
            .map_err(to_py)?;
        let mut r = segflux_fit::Request::new(self.family.clone());
        r.settings = self.settings.clone();
        r.free = self.free.clone();
        r.phi0 = self.phi0;
        r.psi_a = self.psi_a;
        r.z_a = self.z_a;
        r.inflow = self.inflow.clone();
        r.interpolation = self
            .interpolation
            .as_deref()
            .map(|h| crate::track::interpolation_or_default(Some(h)))
            .transpose()?;
        r.velocity = velocity;
        r.sr = self.sr;
        r.dr = self.dr;
        r.model = model;
        r.cells = self.cells;
        r.delta = self.delta;
        r.point_window = self.point_window;
        Ok(r)
    }

    /// Run the fit: the model's name, the result and the fitted member's identity (family,
    /// parameters).
    pub(crate) fn run(self) -> PyRes<(String, FitResult, Identity)> {
        let request = self.request()?;
        let s = request.setup().map_err(fit_to_py)?;
        let data = self.data()?;
        let mut f = Fit::new(&s.problem, &data, s.values, &s.free).map_err(fit_to_py)?;
        f.intervals = self.intervals;
        let r = f.run().map_err(fit_to_py)?;
        let member = s.problem.flux(&r.values).map_err(fit_to_py)?;
        let identity = (member.family().to_string(), member.parameters().clone());
        Ok((s.problem.model.name().to_string(), r, identity))
    }
}

/// Fit the free parameters of a family to measurements: a dict of the result. The inflow is
/// `phi0`, `psi_a`, `z_a`, or a fixed profile: `inflow` (a file), `table` (psi, phi) or
/// `heights` (z, phi), read by `interpolation`.
#[pyfunction]
#[pyo3(signature = (flux, settings, free, profiles=None, profiles_columns=None,
    observables=None, observables_columns=None, phi0=None, psi_a=None, z_a=None, inflow=None,
    table=None, heights=None, interpolation=None, velocity=None, sr=None, dr=None,
    model=None, cells=segflux_fit::model::FV_DEFAULT_CELLS, delta=None,
    point_window=segflux_fit::average::POINT_HALF_WIDTH, intervals=true))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn fit_family<'py>(
    py: Python<'py>,
    flux: &Bound<'py, PyAny>,
    settings: Option<&Bound<'py, PyDict>>,
    free: Vec<String>,
    profiles: Option<String>,
    profiles_columns: Option<ProfileColumns>,
    observables: Option<String>,
    observables_columns: Option<ObservableColumns>,
    phi0: Option<f64>,
    psi_a: Option<f64>,
    z_a: Option<f64>,
    inflow: Option<String>,
    table: Option<(Vec<f64>, Vec<f64>)>,
    heights: Option<(Vec<f64>, Vec<f64>)>,
    interpolation: Option<String>,
    velocity: Option<String>,
    sr: Option<f64>,
    dr: Option<f64>,
    model: Option<String>,
    cells: usize,
    delta: Option<f64>,
    point_window: f64,
    intervals: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let family = match flux.cast::<NativeFlux>() {
        Ok(f) => f.get().family.clone(),
        Err(_) => FluxFamily::load(&flux.extract::<String>()?).map_err(to_py)?,
    };
    fn source<C>(file: Option<String>, columns: Option<C>) -> Option<Source<C>> {
        match (file, columns) {
            (Some(f), _) => Some(Source::File(f)),
            (_, Some(c)) => Some(Source::Columns(c)),
            _ => None,
        }
    }
    let given = [inflow.is_some(), table.is_some(), heights.is_some()];
    if given.iter().filter(|&&g| g).count() > 1 {
        return Err(setup_err(
            "give one fixed inflow: inflow (a file) or table (psi or z, phi)".into(),
        ));
    }
    let inflow = match (inflow, table, heights) {
        (Some(p), _, _) => Some(InflowSource::File(p)),
        (_, Some((psi, phi)), _) => Some(InflowSource::Table { psi, phi }),
        (_, _, Some((z, phi))) => Some(InflowSource::Heights { z, phi }),
        _ => None,
    };
    let req = Request {
        family,
        settings: crate::settings(settings)?,
        free,
        profiles: source(profiles, profiles_columns),
        observables: source(observables, observables_columns),
        phi0,
        psi_a,
        z_a,
        inflow,
        interpolation,
        velocity,
        sr,
        dr,
        model,
        cells,
        delta,
        point_window,
        intervals,
    };
    let (model, r, identity) = py.detach(|| req.run())?;
    result_dict(py, &model, &r, &identity)
}

/// The result as a dict (the Python layer makes it a dataclass).
pub(crate) fn result_dict<'py>(
    py: Python<'py>,
    model: &str,
    r: &FitResult,
    identity: &Identity,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let flux = PyDict::new(py);
    flux.set_item("family", &identity.0)?;
    flux.set_item("parameters", identity.1.clone())?;
    d.set_item("flux", flux)?;
    // An open interval end is None, as the JSON's null.
    type Row = (String, f64, Option<f64>, Option<(Option<f64>, Option<f64>)>);
    let params: Vec<Row> = r
        .parameters
        .iter()
        .map(|e| {
            (
                e.name.clone(),
                e.value,
                e.stderr,
                e.interval.map(|i| i.ends()),
            )
        })
        .collect();
    d.set_item("parameters", params)?;
    let values: BTreeMap<String, f64> = r.values.clone();
    d.set_item("values", values)?;
    d.set_item("correlation", r.correlation.clone())?;
    d.set_item("chi2", r.chi2)?;
    d.set_item("dof", r.dof)?;
    d.set_item("reduced_chi2", r.reduced_chi2())?;
    d.set_item("regime", r.regime.clone())?;
    d.set_item("warnings", r.warnings.clone())?;
    d.set_item("aic", r.aic)?;
    d.set_item("bic", r.bic)?;
    d.set_item("n_data", r.n)?;
    d.set_item("sigma", if r.sigma_known { "given" } else { "estimated" })?;
    d.set_item("model", model)?;
    d.set_item("fitted", r.model.clone().into_pyarray(py))?;
    Ok(d)
}
