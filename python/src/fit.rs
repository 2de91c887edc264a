//! `segflux.fit(...)`: flux parameters, S_r, D_r and the inflow from measurements
//! (segflux-fit), set up as `segflux fit` sets them up (src/fit_cmd.rs).

use std::collections::BTreeMap;

use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use segflux_fit::data::{parse_observables, parse_profiles, read_observables, read_profiles};
use segflux_fit::{Data, Fit, FitResult, InflowKind, ModelKind, Problem};
use segflux_generic::{FluxFamily, VelocityProfile};

use crate::{fv_to_py, to_py, DataError, FitError, NumericalError, ParameterError};

/// Starting S_r when `sr` is free and not given: the CLI's `DEFAULT_SR_START` (the paper's
/// examples use 0.5-1).
const DEFAULT_SR_START: f64 = 1.0;
/// Starting D_r when `dr` is free and not given: the CLI's `DEFAULT_DR_START` (a Péclet
/// number S_r/D_r of 100, in the range measured in experiments).
const DEFAULT_DR_START: f64 = 0.01;

/// The fit error as the exception of the same kind; a data error carries file, line and
/// column.
pub(crate) fn fit_to_py(e: segflux_fit::Error) -> PyErr {
    use segflux_fit::Error as E;
    let msg = e.to_string();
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
        E::Io { path, .. } => {
            let err = DataError::new_err(msg);
            Python::attach(|py| {
                let _ = err.value(py).setattr("file", path);
            });
            err
        }
        E::Setup(_) => ParameterError::new_err(msg),
        E::Track(t) => crate::track::track_to_py(t),
        E::Failed(_) => FitError::new_err(msg),
        E::Svd(_) => NumericalError::new_err(msg),
        // Forced by #[non_exhaustive]: crate::errors states the rule and its test.
        _ => crate::errors::Class::Segflux.err(msg),
    }
}

/// Where the data come from: a file, or CSV text made by the Python layer from arrays.
pub(crate) enum Source {
    File(String),
    Text { name: String, text: String },
}

/// Everything a fit needs, owned (so it runs without the GIL).
pub(crate) struct Request {
    pub family: FluxFamily,
    pub settings: Vec<(String, f64)>,
    pub free: Vec<String>,
    pub profiles: Option<Source>,
    pub observables: Option<Source>,
    pub phi0: Option<f64>,
    pub psi_a: Option<f64>,
    pub z_a: Option<f64>,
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
            (Some(Source::Text { name, text }), None) => {
                Data::Profiles(parse_profiles(name, text).map_err(f)?)
            }
            (None, Some(Source::File(p))) => Data::Observables(read_observables(p).map_err(f)?),
            (None, Some(Source::Text { name, text })) => {
                Data::Observables(parse_observables(name, text).map_err(f)?)
            }
            _ => {
                return Err(setup_err(
                    "give exactly one of profiles or observables".into(),
                ))
            }
        })
    }

    /// The forward model: the CLI's rule (exact unless D_r is free or given > 0).
    fn model_kind(&self) -> PyRes<ModelKind> {
        let is_free = |n: &str| self.free.iter().any(|f| f == n);
        let diffuse = is_free("dr") || self.dr.is_some_and(|d| d > 0.0);
        let fv = ModelKind::Fv { cells: self.cells };
        if self.delta.is_some() && self.model.as_deref() != Some("track") {
            return Err(setup_err(
                "delta is the node spacing of front tracking: it needs model='track'".into(),
            ));
        }
        match self.model.as_deref() {
            None => Ok(if diffuse { fv } else { ModelKind::Exact }),
            Some("exact") if self.dr.is_some_and(|d| d > 0.0) => Err(setup_err(format!(
                "model='exact' is the non-diffuse solution (D_r = 0), but dr = {} was given: \
                 use model='fv'",
                self.dr.unwrap_or(0.0)
            ))),
            Some("exact") => Ok(ModelKind::Exact),
            Some("fv") => Ok(fv),
            Some("track") if self.dr.is_some_and(|d| d > 0.0) => Err(setup_err(format!(
                "model='track' is non-diffuse (D_r = 0), but dr = {} was given: use model='fv'",
                self.dr.unwrap_or(0.0)
            ))),
            Some("track") => {
                let delta = self
                    .delta
                    .unwrap_or(segflux_fit::model::TRACK_DEFAULT_DELTA);
                segflux_track::node_intervals(delta).map_err(crate::track::track_to_py)?;
                Ok(ModelKind::Track { delta })
            }
            Some(other) => Err(setup_err(format!(
                "model={other:?}: expected 'exact', 'fv' or 'track'"
            ))),
        }
    }

    /// Run the fit (the CLI's `setup` and `Fit::run`): the model's name, the result and the
    /// fitted member's identity (family, parameters).
    pub(crate) fn run(self) -> PyRes<(String, FitResult, Identity)> {
        let velocity = self
            .velocity
            .as_deref()
            .map(VelocityProfile::parse)
            .transpose()
            .map_err(to_py)?;
        let data = self.data()?;
        let mut values = self.family.resolve(&self.settings).map_err(to_py)?;
        let is_free = |n: &str| self.free.iter().any(|f| f == n);
        // Unknown free names first: a misspelt name (`gama` for `gamma`) can be why `sr`
        // looks missing. `psi_a` and `phi0` are checked against the inflow in Fit::new.
        let kind = match self.phi0 {
            Some(_) => InflowKind::Homogeneous,
            None => InflowKind::Graded,
        };
        let names = Problem::new(self.family.clone(), kind, None, ModelKind::Exact);
        for name in self
            .free
            .iter()
            .filter(|n| !matches!(n.as_str(), "psi_a" | "phi0"))
        {
            segflux_fit::fit::free_parameter(&names, name, 1.0).map_err(fit_to_py)?;
        }
        let sr = match self.sr {
            Some(s) => s,
            None if is_free("sr") => DEFAULT_SR_START,
            None => return Err(setup_err("sr is required unless sr is free".into())),
        };
        values.insert("sr".into(), sr);
        let dr = match self.dr {
            Some(d) => d,
            None if is_free("dr") => DEFAULT_DR_START,
            None => 0.0,
        };
        values.insert("dr".into(), dr);
        let given = [self.phi0, self.psi_a, self.z_a]
            .iter()
            .filter(|v| v.is_some())
            .count();
        if given != 1 {
            return Err(setup_err(
                "give exactly one inflow: phi0 (homogeneous), psi_a or z_a (graded)".into(),
            ));
        }
        let inflow = match (self.phi0, self.psi_a, self.z_a) {
            (Some(phi0), _, _) => {
                values.insert("phi0".into(), phi0);
                InflowKind::Homogeneous
            }
            (_, Some(psi_a), _) => {
                values.insert("psi_a".into(), psi_a);
                InflowKind::Graded
            }
            (_, _, Some(z_a)) => {
                let v = velocity.as_ref().ok_or_else(|| {
                    setup_err("z_a needs velocity to map z_A to psi_A by (4.2)".into())
                })?;
                if !(z_a > 0.0 && z_a < 1.0) {
                    return Err(setup_err(format!("z_a = {z_a}: z_A must lie in (0, 1)")));
                }
                values.insert("psi_a".into(), v.psi(z_a));
                InflowKind::Graded
            }
            _ => unreachable!("exactly one inflow is given"),
        };
        if !(self.point_window >= 0.0 && self.point_window < 0.5) {
            return Err(setup_err(format!(
                "point_window = {}: the half-width must lie in [0, 0.5)",
                self.point_window
            )));
        }
        let model = self.model_kind()?;
        let mut problem = Problem::new(self.family, inflow, velocity, model);
        problem.point_half_width = self.point_window;
        let mut f = Fit::new(&problem, &data, values, &self.free).map_err(fit_to_py)?;
        f.intervals = self.intervals;
        let r = f.run().map_err(fit_to_py)?;
        let member = problem.flux(&r.values).map_err(fit_to_py)?;
        let identity = (member.family().to_string(), member.parameters().clone());
        Ok((problem.model.name().to_string(), r, identity))
    }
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
