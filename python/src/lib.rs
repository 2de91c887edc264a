//! segflux._native: the Rust side of the Python package. The Python layer
//! (`segflux/__init__.py`) adds broadcasting, the analysis dataclass and the documented
//! entry points; everything here works on plain values and 1-D contiguous float64 arrays.

use std::sync::Arc;

use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use segflux_generic::{
    Error, Exact, ExprFlux, FluxFamily, Graded, Homogeneous, Model, Problem, Solution,
};

mod errors;
mod fit;
mod mixture;
mod plot;
mod riemann;
mod simulate;
mod sweep;
mod track;
mod velocity;
mod verify;

pub(crate) use errors::{fv_to_py, to_py, DataError, FitError, NumericalError, ParameterError};

/// The engine behind a model: the generic constructions, or the closed forms of the cubic
/// (segflux-cubic), as the CLI's `--path` chooses.
type DynEngine = Box<dyn segflux_generic::Engine + Send + Sync>;
type Shared = Arc<Model<DynEngine>>;
pub(crate) type Array<'py> = Bound<'py, PyArray1<f64>>;
/// A declared parameter as plain values: (name, default, min, max, description).
type ParameterState = (String, f64, Option<f64>, Option<f64>, Option<String>);
/// A flux as plain values, for pickling: the family's specification (name, formula,
/// parameters, normalise, citation, description) and the parameter values of the member.
type FluxState = (
    String,
    String,
    Vec<ParameterState>,
    bool,
    Option<String>,
    Option<String>,
    Vec<(String, f64)>,
);

/// A flux family member with its analysis (a segflux Model).
#[pyclass(frozen, module = "segflux._native")]
struct NativeFlux {
    model: Shared,
    /// Kept for `simulate` (the solver takes the flux alone).
    flux: ExprFlux,
    /// The family it is a member of (for `fit`).
    family: FluxFamily,
}

pub(crate) fn settings(params: Option<&Bound<'_, PyDict>>) -> PyResult<Vec<(String, f64)>> {
    let mut out = Vec::new();
    if let Some(d) = params {
        for (k, v) in d.iter() {
            out.push((k.extract::<String>()?, v.extract::<f64>()?));
        }
    }
    Ok(out)
}

fn build(family: &FluxFamily, params: Option<&Bound<'_, PyDict>>) -> PyResult<NativeFlux> {
    let member = family.instantiate(&settings(params)?).map_err(to_py)?;
    let model = Model::new(Box::new(member.clone()) as DynEngine).map_err(to_py)?;
    Ok(NativeFlux {
        model: Arc::new(model),
        flux: member,
        family: family.clone(),
    })
}

#[pymethods]
impl NativeFlux {
    /// A built-in family (`quadratic`, `cubic`, ...) or a RON file.
    #[staticmethod]
    #[pyo3(signature = (name, params=None))]
    fn load(name: &str, params: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        build(&FluxFamily::load(name).map_err(to_py)?, params)
    }

    /// A family from a formula in `phi`; every key of `params` is a parameter.
    #[staticmethod]
    #[pyo3(signature = (formula, params=None, normalise=true, name="formula"))]
    fn from_formula(
        formula: &str,
        params: Option<&Bound<'_, PyDict>>,
        normalise: bool,
        name: &str,
    ) -> PyResult<Self> {
        let parameters = settings(params)?;
        let family =
            FluxFamily::from_formula(formula, &parameters, normalise, name).map_err(to_py)?;
        build(&family, None)
    }

    /// The flux as plain values (for pickling): rebuilt by `from_state`, it evaluates and
    /// solves bit for bit as this one does.
    fn state(&self) -> FluxState {
        let spec = self.family.spec();
        (
            spec.name.clone(),
            spec.formula.clone(),
            spec.parameters
                .iter()
                .map(|(k, p)| (k.clone(), p.default, p.min, p.max, p.description.clone()))
                .collect(),
            spec.normalise,
            spec.citation.clone(),
            spec.description.clone(),
            self.parameters(),
        )
    }

    /// The flux of a `state()`.
    #[staticmethod]
    fn from_state(state: FluxState) -> PyResult<Self> {
        use segflux_generic::family::{FamilySpec, ParameterSpec};
        let (name, formula, parameters, normalise, citation, description, values) = state;
        let spec = FamilySpec {
            name,
            formula,
            parameters: parameters
                .into_iter()
                .map(|(k, default, min, max, description)| {
                    (
                        k,
                        ParameterSpec {
                            default,
                            min,
                            max,
                            description,
                        },
                    )
                })
                .collect(),
            normalise,
            citation,
            description,
        };
        let family = FluxFamily::from_spec(spec).map_err(to_py)?;
        let member = family.instantiate(&values).map_err(to_py)?;
        let model = Model::new(Box::new(member.clone()) as DynEngine).map_err(to_py)?;
        Ok(NativeFlux {
            model: Arc::new(model),
            flux: member,
            family,
        })
    }

    /// `cubic(gamma=0.9)`.
    #[getter]
    fn name(&self) -> String {
        segflux_generic::Flux::name(&self.flux)
    }

    /// The family name.
    #[getter]
    fn family(&self) -> String {
        self.flux.family().to_string()
    }

    /// The parameter values.
    #[getter]
    fn parameters(&self) -> Vec<(String, f64)> {
        self.flux
            .parameters()
            .iter()
            .map(|(k, v)| (k.clone(), *v))
            .collect()
    }

    /// The analysis as a dict (the Python layer makes it a dataclass).
    fn analysis<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let a = self.model.analysis();
        let d = PyDict::new(py);
        d.set_item("scale", a.scale)?;
        d.set_item("phi_max", a.phi_max)?;
        d.set_item("f_max", a.f_max)?;
        d.set_item("convex", a.convex)?;
        d.set_item("inflections", a.inflections.clone())?;
        d.set_item("phi_inf", a.phi_inf())?;
        d.set_item("phi_c", a.phi_c)?;
        d.set_item("phi_d", a.phi_d)?;
        Ok(d)
    }

    /// F, F', F'' at phi (vectorised by the Python layer).
    fn eval<'py>(
        &self,
        py: Python<'py>,
        phi: PyReadonlyArray1<'py, f64>,
        derivative: u8,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        use segflux_generic::Flux;
        let phi = phi.as_slice()?;
        let f = &self.flux;
        let out: Vec<f64> = phi
            .iter()
            .map(|&p| {
                segflux_generic::error::check_unit("phi", p).map(|p| match derivative {
                    0 => f.f(p),
                    1 => f.df(p),
                    _ => f.d2f(p),
                })
            })
            .collect::<Result<_, Error>>()
            .map_err(to_py)?;
        Ok(out.into_pyarray(py))
    }

    /// The image point (3.6) of phi, or None.
    fn image_point(&self, phi: f64) -> PyResult<Option<f64>> {
        self.model.image_point(phi).map_err(to_py)
    }

    /// The image points (3.6) of a 1-D array, NaN where none exists in [0, 1], without the
    /// GIL.
    fn image_points<'py>(
        &self,
        py: Python<'py>,
        phi: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Array<'py>> {
        let phi = phi.as_slice()?;
        let model = &self.model;
        let out = py
            .detach(|| {
                phi.iter()
                    .map(|&p| Ok(model.image_point(p)?.unwrap_or(f64::NAN)))
                    .collect::<Result<Vec<f64>, Error>>()
            })
            .map_err(to_py)?;
        Ok(out.into_pyarray(py))
    }

    /// The homogeneous inflow problem, section 5, by the engine `path` names.
    #[pyo3(signature = (phi0, sr, path="generic"))]
    fn homogeneous(&self, phi0: f64, sr: f64, path: &str) -> PyResult<NativeSolution> {
        let p = Homogeneous::new(phi0, sr).map_err(to_py)?;
        self.solve(p.into(), path)
    }

    /// The normally graded inflow problem, section 6, by the engine `path` names.
    #[pyo3(signature = (psi_a, sr, path="generic"))]
    fn graded(&self, psi_a: f64, sr: f64, path: &str) -> PyResult<NativeSolution> {
        let p = Graded::new(psi_a, sr).map_err(to_py)?;
        self.solve(p.into(), path)
    }

    /// The finite-volume march from exactly one inflow (`segflux simulate`): a dict of
    /// the run.
    #[pyo3(signature = (sr, cells, xi_end, phi0=None, psi_a=None, layers=None, formula=None,
        inflow=None, table=None, heights=None, interpolation=None, dr=None, order=2,
        limiter=None, cfl=segflux_fv::solver::DEFAULT_CFL,
        max_steps=segflux_fv::solver::DEFAULT_MAX_STEPS, velocity=None, grid=None,
        stations=Vec::new()))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        sr: f64,
        cells: usize,
        xi_end: f64,
        phi0: Option<f64>,
        psi_a: Option<f64>,
        layers: Option<Vec<(f64, f64)>>,
        formula: Option<String>,
        inflow: Option<String>,
        table: Option<track::TableState>,
        heights: Option<track::TableState>,
        interpolation: Option<String>,
        dr: Option<String>,
        order: u8,
        limiter: Option<String>,
        cfl: f64,
        max_steps: usize,
        velocity: Option<PyRef<'py, velocity::NativeVelocity>>,
        grid: Option<String>,
        stations: Vec<f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let v = velocity.as_ref().map(|v| v.v.clone());
        let given = track::Given {
            phi0,
            psi_a,
            layers,
            formula,
            path: inflow,
            table,
            heights,
            velocity: v.as_ref(),
        };
        let source = track::source(&given);
        let how = track::interpolation_or_default(interpolation.as_deref())?;
        let inflow = track::inflow(given, how, track::Reader::Simulate)?;
        let options = simulate::Options {
            sr,
            cells,
            xi_end,
            dr,
            order,
            limiter,
            cfl,
            max_steps,
            velocity: v,
            grid,
            stations,
        };
        let setup = simulate::setup(inflow, &source, options)?;
        simulate::run(py, &self.flux, &setup)
    }

    /// The Riemann problem `left` (psi < 0) | `right` (psi > 0) on the whole psi-line.
    fn riemann(
        &self,
        py: Python<'_>,
        left: f64,
        right: f64,
        sr: f64,
    ) -> PyResult<riemann::NativeRiemann> {
        let flux = &self.flux;
        let sol = py
            .detach(|| segflux_generic::riemann::solve_riemann(flux, left, right, sr))
            .map_err(riemann::riemann_to_py)?;
        Ok(riemann::NativeRiemann {
            sol,
            flux: self.flux.clone(),
        })
    }

    /// Front tracking from exactly one inflow up to xi_end with F_delta of spacing delta.
    #[pyo3(signature = (sr, delta, xi_end, phi0=None, psi_a=None, layers=None, formula=None,
        inflow=None, cap=segflux_track::MAX_COUNT, table=None, heights=None, interpolation=None,
        velocity=None))]
    #[allow(clippy::too_many_arguments)]
    fn track(
        &self,
        py: Python<'_>,
        sr: f64,
        delta: f64,
        xi_end: f64,
        phi0: Option<f64>,
        psi_a: Option<f64>,
        layers: Option<Vec<(f64, f64)>>,
        formula: Option<String>,
        inflow: Option<String>,
        cap: usize,
        table: Option<track::TableState>,
        heights: Option<track::TableState>,
        interpolation: Option<String>,
        velocity: Option<PyRef<'_, velocity::NativeVelocity>>,
    ) -> PyResult<track::NativeTrack> {
        let given = track::Given {
            phi0,
            psi_a,
            layers,
            formula,
            path: inflow,
            table,
            heights,
            velocity: velocity.as_ref().map(|v| &v.v),
        };
        let how = track::interpolation_or_default(interpolation.as_deref())?;
        let inflow = track::inflow(given, how, track::Reader::Track)?;
        let flux = &self.flux;
        let sol = py
            .detach(|| segflux_track::solve_capped(flux, sr, &inflow, delta, xi_end, cap))
            .map_err(track::track_to_py)?;
        Ok(track::NativeTrack {
            sol,
            sr,
            delta,
            inflow,
        })
    }
}

impl NativeFlux {
    /// Solve `p` by the generic engine (`path` = `generic`) or the closed forms of the
    /// cubic (3.4) (`closed-form`, the CLI's `--path closed-form`).
    fn solve(&self, p: Problem, path: &str) -> PyResult<NativeSolution> {
        let model = match path {
            "generic" => Arc::clone(&self.model),
            "closed-form" => {
                let cubic =
                    segflux_cubic::Cubic::try_from(&self.flux).map_err(|e| to_py(e.into()))?;
                Arc::new(Model::new(Box::new(cubic) as DynEngine).map_err(to_py)?)
            }
            other => {
                return Err(ParameterError::new_err(format!(
                    "path `{other}`: the paths are generic and closed-form"
                )))
            }
        };
        let s = model.solve_shared(p).map_err(to_py)?;
        Ok(NativeSolution { s })
    }
}

/// Below this many points `phi` evaluates on the calling thread: spawning costs ~10 us a
/// thread, about 50 evaluations.
const PARALLEL_MIN_POINTS: usize = 4096;

/// An exact solution with its model.
#[pyclass(frozen, module = "segflux._native")]
struct NativeSolution {
    s: Solution<'static, DynEngine>,
}

#[pymethods]
impl NativeSolution {
    /// The engine that built it, as the JSON's `path` names it.
    #[getter]
    fn path(&self) -> &'static str {
        self.s.model().flux().engine_name()
    }

    /// The JSON regime name.
    #[getter]
    fn regime(&self) -> &'static str {
        self.s.regime().as_str()
    }

    /// `homogeneous` or `graded`.
    #[getter]
    fn problem(&self) -> &'static str {
        match self.s.exact() {
            Exact::Homogeneous(_) => "homogeneous",
            Exact::Graded(_) => "graded",
        }
    }

    /// The key points as [(name, xi, psi)].
    fn points(&self) -> Vec<(&'static str, f64, f64)> {
        self.s
            .points()
            .into_iter()
            .map(|(n, p)| (n, p.xi, p.psi))
            .collect()
    }

    /// Scalar quantities of the solution (phi0, psi_a, sr, xi_f, phi_f, phi_e, image, ...).
    fn quantities<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        match self.s.exact() {
            Exact::Homogeneous(h) => {
                d.set_item("phi0", h.phi0)?;
                d.set_item("sr", h.sr)?;
                d.set_item("xi_f", h.xi_f)?;
                d.set_item("image", h.phi0_image)?;
                d.set_item("phi_fan", h.phi_fan)?;
            }
            Exact::Graded(g) => {
                d.set_item("psi_a", g.psi_a)?;
                d.set_item("sr", g.sr)?;
                d.set_item("phi_f", g.phi_f)?;
                d.set_item("phi_e", g.phi_e)?;
            }
        }
        Ok(d)
    }

    /// The waves as [(name, kind, xi array, psi array)].
    fn waves<'py>(&self, py: Python<'py>) -> Vec<(String, &'static str, Array<'py>, Array<'py>)> {
        self.s
            .waves()
            .iter()
            .map(|w| {
                let (xi, psi) = velocity::path_arrays(py, &w.path);
                (w.name.clone(), wave_kind(w.kind), xi, psi)
            })
            .collect()
    }

    /// The waves in physical coordinates through `velocity`, as [(name, kind, x, z)]: the
    /// straight ones refined into `samples` points a segment
    /// (`VelocityProfile::wave_to_physical`).
    fn waves_physical<'py>(
        &self,
        py: Python<'py>,
        velocity: PyRef<'py, velocity::NativeVelocity>,
        samples: usize,
    ) -> PyResult<Vec<(String, &'static str, Array<'py>, Array<'py>)>> {
        self.s
            .waves()
            .iter()
            .map(|w| {
                let m = velocity.v.wave_to_physical(w, samples).map_err(to_py)?;
                let (x, z) = velocity::path_arrays(py, &m.path);
                Ok((m.name, wave_kind(m.kind), x, z))
            })
            .collect()
    }

    /// phi at the points (xi[k], psi[k]) of two 1-D arrays of one length, evaluated without
    /// the GIL, in parallel for large inputs.
    fn phi<'py>(
        &self,
        py: Python<'py>,
        xi: PyReadonlyArray1<'py, f64>,
        psi: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (xi, psi) = (xi.as_slice()?, psi.as_slice()?);
        if xi.len() != psi.len() {
            return Err(ParameterError::new_err("xi and psi differ in length"));
        }
        let s = &self.s;
        let out = py.detach(|| evaluate(s, xi, psi)).map_err(to_py)?;
        Ok(out.into_pyarray(py))
    }

    /// The profile at xi sampled at n depths uniform in psi: (psi, phi).
    fn profile<'py>(
        &self,
        py: Python<'py>,
        xi: f64,
        n: usize,
    ) -> PyResult<(Array<'py>, Array<'py>)> {
        if n < 2 {
            return Err(ParameterError::new_err("n must be at least 2"));
        }
        let prof = self.s.profile_at(xi).map_err(to_py)?;
        let psi: Vec<f64> = (0..n).map(|j| j as f64 / (n - 1) as f64).collect();
        let phi = psi
            .iter()
            .map(|&p| self.s.phi_in_profile(&prof, p))
            .collect::<Result<Vec<f64>, Error>>()
            .map_err(to_py)?;
        Ok((psi.into_pyarray(py), phi.into_pyarray(py)))
    }

    /// The mass in mapped coordinates at xi (the integral of phi over psi).
    fn mass(&self, xi: f64) -> PyResult<f64> {
        self.s.mass_at(xi).map_err(to_py)
    }

    /// A downstream extent that shows the whole structure.
    fn xi_extent(&self) -> f64 {
        self.s.xi_extent()
    }
}

/// A wave's kind as the JSON names it.
fn wave_kind(k: segflux_generic::WaveKind) -> &'static str {
    use segflux_generic::WaveKind;
    match k {
        WaveKind::Shock => "shock",
        WaveKind::SemiShock => "semi-shock",
        _ => "fan-edge",
    }
}

fn evaluate(s: &Solution<'static, DynEngine>, xi: &[f64], psi: &[f64]) -> Result<Vec<f64>, Error> {
    let serial = |xi: &[f64], psi: &[f64]| -> Result<Vec<f64>, Error> {
        xi.iter().zip(psi).map(|(&x, &p)| s.phi_at(x, p)).collect()
    };
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    if xi.len() < PARALLEL_MIN_POINTS || threads < 2 {
        return serial(xi, psi);
    }
    let chunk = xi.len().div_ceil(threads);
    let parts: Vec<Result<Vec<f64>, Error>> = std::thread::scope(|scope| {
        let handles: Vec<_> = xi
            .chunks(chunk)
            .zip(psi.chunks(chunk))
            .map(|(a, b)| scope.spawn(move || serial(a, b)))
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("evaluation does not panic"))
            .collect()
    });
    let mut out = Vec::with_capacity(xi.len());
    for p in parts {
        out.extend(p?);
    }
    Ok(out)
}

/// The extension module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<NativeFlux>()?;
    m.add_class::<NativeSolution>()?;
    m.add_class::<riemann::NativeRiemann>()?;
    m.add_class::<track::NativeTrack>()?;
    m.add_class::<velocity::NativeVelocity>()?;
    m.add_class::<mixture::NativeMixture>()?;
    m.add_function(wrap_pyfunction!(fit::fit_family, m)?)?;
    m.add_function(wrap_pyfunction!(plot::plot, m)?)?;
    m.add_function(wrap_pyfunction!(plot::plot_track, m)?)?;
    m.add_function(wrap_pyfunction!(plot::figure, m)?)?;
    m.add_function(wrap_pyfunction!(plot::plot_error_cases, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_study, m)?)?;
    m.add_function(wrap_pyfunction!(verify::verify_grid, m)?)?;
    errors::register(m)?;
    // The Cargo package version: python/Cargo.toml, which pyproject.toml reads too.
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
