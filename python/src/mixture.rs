//! `segflux.Mixture`: a polydisperse mixture (segflux-mix) and its hyperbolicity map, as
//! `segflux mixture analyse` computes it.

use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use segflux_mix::{
    analyse_checked, MixInflow, MixLayer, Mixture, MixtureFamily, Order, Outcome, Setup,
};

use crate::errors::mix_to_py;

/// A mixture as plain values, for pickling: the RON text of its file, the file's name (for
/// messages) and the parameter settings.
pub(crate) type MixtureState = (String, String, Vec<(String, f64)>);

/// A member of a mixture family: species, pair laws, parameter values.
#[pyclass(frozen, module = "segflux._native")]
pub(crate) struct NativeMixture {
    mix: Mixture,
    text: String,
    source: String,
    settings: Vec<(String, f64)>,
}

impl NativeMixture {
    fn build(text: String, source: String, settings: Vec<(String, f64)>) -> PyResult<Self> {
        let family = MixtureFamily::from_ron(&text, &source).map_err(mix_to_py)?;
        let mix = family.instantiate(&settings).map_err(mix_to_py)?;
        Ok(NativeMixture {
            mix,
            text,
            source,
            settings,
        })
    }
}

#[pymethods]
impl NativeMixture {
    /// The mixture of a RON file (read through the hardened reader) with these settings.
    #[staticmethod]
    #[pyo3(signature = (path, params=None))]
    fn load(path: &str, params: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let text = segflux_generic::input::read_text_file(path).map_err(crate::to_py)?;
        Self::build(text, path.to_string(), crate::settings(params)?)
    }

    /// The mixture of a `state()`.
    #[staticmethod]
    fn from_state(state: MixtureState) -> PyResult<Self> {
        let (text, source, settings) = state;
        Self::build(text, source, settings)
    }

    /// The mixture as plain values; `from_state` rebuilds it (no file is read again).
    fn state(&self) -> MixtureState {
        (
            self.text.clone(),
            self.source.clone(),
            self.settings.clone(),
        )
    }

    /// The mixture's name.
    #[getter]
    fn name(&self) -> String {
        self.mix.name().to_string()
    }

    /// The species, smallest first.
    #[getter]
    fn species(&self) -> Vec<String> {
        self.mix.species().to_vec()
    }

    /// Every parameter value, by name.
    #[getter]
    fn parameters(&self) -> Vec<(String, f64)> {
        self.mix
            .parameters()
            .iter()
            .map(|(k, v)| (k.clone(), *v))
            .collect()
    }

    /// The segregation fluxes of every species at a composition.
    fn flux(&self, phi: Vec<f64>) -> PyResult<Vec<f64>> {
        self.check(&phi)?;
        Ok(self.mix.flux(&phi))
    }

    /// The hyperbolicity map as a dict of the JSON keys of `segflux mixture analyse`
    /// (without `mixture`), and `samples` (compositions, classes, speeds).
    #[pyo3(signature = (divisions=None))]
    fn analyse<'py>(
        &self,
        py: Python<'py>,
        divisions: Option<usize>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let mix = &self.mix;
        let h = py
            .detach(|| analyse_checked(mix, divisions).map_err(Box::new))
            .map_err(|e| mix_to_py(*e))?;
        let d = PyDict::new(py);
        d.set_item("hyperbolic", h.hyperbolic)?;
        d.set_item("elliptic_fraction", h.elliptic_fraction)?;
        d.set_item(
            "most_elliptic",
            h.most_elliptic.as_ref().map(|m| m.composition.clone()),
        )?;
        d.set_item(
            "most_elliptic_imaginary",
            h.most_elliptic.as_ref().map(|m| m.imaginary),
        )?;
        let umbilic: Vec<(Vec<f64>, f64, bool, String)> = h
            .umbilic
            .iter()
            .map(|u| {
                (
                    u.composition.clone(),
                    u.speed,
                    u.diagonalisable,
                    u.found_on.clone(),
                )
            })
            .collect();
        d.set_item("umbilic", umbilic)?;
        d.set_item("coincident_segments", h.coincident_segments.clone())?;
        d.set_item("divisions", h.divisions)?;
        d.set_item("counts", h.counts.to_vec())?;
        d.set_item("speed_range", h.speed_range)?;
        let n = mix.len();
        let comp: Vec<f64> = h
            .samples
            .iter()
            .flat_map(|s| s.composition.iter().copied())
            .collect();
        let re: Vec<f64> = h
            .samples
            .iter()
            .flat_map(|s| s.speeds.iter().map(|p| p.0))
            .collect();
        let im: Vec<f64> = h
            .samples
            .iter()
            .flat_map(|s| s.speeds.iter().map(|p| p.1))
            .collect();
        let class: Vec<&'static str> = h.samples.iter().map(|s| s.class.as_str()).collect();
        d.set_item("sample_compositions", (comp.into_pyarray(py), n))?;
        d.set_item(
            "sample_speeds",
            (re.into_pyarray(py), im.into_pyarray(py), n - 1),
        )?;
        d.set_item("sample_classes", class)?;
        Ok(d)
    }

    /// The march of `segflux mixture simulate` from exactly one inflow: `uniform` (one
    /// composition), `layers` ((top, composition) from the base up) or `inflow` (a RON
    /// file); a dict of the run. The set-up is segflux-mix's `Setup`, as on the command
    /// line.
    #[pyo3(signature = (sr, cells, xi_end, uniform=None, layers=None, inflow=None, dr=0.0,
        order=2, limiter=None, cfl=segflux_mix::solver::DEFAULT_CFL,
        max_steps=segflux_mix::solver::DEFAULT_MAX_STEPS, allow_elliptic=false, velocity=None,
        grid=None, stations=Vec::new()))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        sr: f64,
        cells: usize,
        xi_end: f64,
        uniform: Option<Vec<f64>>,
        layers: Option<Vec<(f64, Vec<f64>)>>,
        inflow: Option<String>,
        dr: f64,
        order: u8,
        limiter: Option<String>,
        cfl: f64,
        max_steps: usize,
        allow_elliptic: bool,
        velocity: Option<PyRef<'py, crate::velocity::NativeVelocity>>,
        grid: Option<String>,
        stations: Vec<f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let n = self.mix.len();
        let (inflow, source) = match (uniform, layers, inflow) {
            (Some(u), None, None) => (MixInflow::Uniform(u), "uniform".to_string()),
            (None, Some(l), None) => (
                MixInflow::Layers(
                    l.into_iter()
                        .map(|(top, phi)| MixLayer { top, phi })
                        .collect(),
                ),
                "layers".to_string(),
            ),
            (None, None, Some(path)) => (MixInflow::load(&path, n).map_err(mix_to_py)?, path),
            _ => {
                return Err(crate::ParameterError::new_err(
                    "give exactly one inflow: uniform, layers or inflow",
                ))
            }
        };
        inflow.validate(&source, n).map_err(mix_to_py)?;
        let mut setup = Setup::new(sr, cells, xi_end);
        setup.dr = dr;
        setup.order = match order {
            1 => Order::First,
            2 => Order::Second,
            _ => return Err(crate::ParameterError::new_err("order must be 1 or 2")),
        };
        setup.limiter = limiter
            .as_deref()
            .map(crate::simulate::limiter)
            .transpose()?;
        setup.cfl = cfl;
        setup.max_steps = max_steps;
        setup.allow_elliptic = allow_elliptic;
        setup.velocity = velocity.as_ref().map(|v| v.v.clone());
        setup.placement = grid
            .as_deref()
            .map(crate::simulate::placement)
            .transpose()?;
        setup.stations = stations;
        let mix = &self.mix;
        let out = py
            .detach(|| setup.run(mix, &inflow, &mut |_| {}).map_err(Box::new))
            .map_err(|e| mix_to_py(*e))?;
        outcome_dict(py, &setup, out)
    }
}

/// The keys of `segflux mixture simulate --json`, with the profiles as arrays (species x
/// cells) and the kept stations.
fn outcome_dict<'py>(py: Python<'py>, setup: &Setup, out: Outcome) -> PyResult<Bound<'py, PyDict>> {
    let Outcome {
        run,
        exact,
        exact_unavailable,
    } = out;
    let n = run.species.len();
    let by_species = |phi: &[f64]| -> Vec<Vec<f64>> {
        (0..n)
            .map(|k| phi.iter().skip(k).step_by(n).copied().collect())
            .collect()
    };
    let d = PyDict::new(py);
    let s = &run.stats;
    d.set_item("species", run.species.clone())?;
    d.set_item("xi", run.last().xi)?;
    d.set_item("phi", by_species(&run.last().phi))?;
    let g = &run.grid;
    d.set_item("psi", g.psi_centres().to_vec().into_pyarray(py))?;
    d.set_item("psi_edges", g.psi_edges().to_vec().into_pyarray(py))?;
    if setup.velocity.is_some() {
        d.set_item("z", g.z_centres().to_vec().into_pyarray(py))?;
    }
    d.set_item("mass", s.mass.clone())?;
    d.set_item("mass_inflow", s.mass_inflow.clone())?;
    d.set_item("mass_drift", s.mass_drift)?;
    d.set_item(
        "elliptic",
        run.elliptic
            .as_ref()
            .map(|e| (e.xi, e.psi, e.cell, e.composition.clone(), e.imaginary)),
    )?;
    d.set_item("elliptic_steps", s.elliptic_steps)?;
    d.set_item("sr", setup.sr)?;
    d.set_item("dr", setup.dr)?;
    d.set_item("cells", setup.cells)?;
    d.set_item("order", if setup.order == Order::First { 1 } else { 2 })?;
    d.set_item(
        "limiter",
        (setup.order == Order::Second).then(|| crate::simulate::limiter_name(setup.limiter())),
    )?;
    d.set_item("cfl", setup.cfl)?;
    d.set_item("steps", s.steps)?;
    d.set_item("retries", s.retries)?;
    d.set_item(
        "step_range",
        (s.step_range.0.min(s.step_range.1), s.step_range.1),
    )?;
    d.set_item("sum_error", s.sum_error)?;
    d.set_item("march_phi_min", s.phi_min)?;
    d.set_item("negative_flushes", s.negative_flushes)?;
    let o = &run.observables;
    let obs = PyDict::new(py);
    obs.set_item(
        "layers",
        o.layers
            .iter()
            .map(|l| (run.species[l.species].clone(), l.bottom, l.top))
            .collect::<Vec<_>>(),
    )?;
    obs.set_item("layers_determined", o.determined)?;
    obs.set_item("purity_distance", o.purity_distance.clone())?;
    obs.set_item("deviation", o.deviation.clone())?;
    obs.set_item("purity_threshold", o.purity_threshold)?;
    obs.set_item(
        "order",
        o.order
            .iter()
            .map(|&k| run.species[k].clone())
            .collect::<Vec<_>>(),
    )?;
    obs.set_item("centre_of_mass", o.centre_of_mass.clone())?;
    d.set_item("observables", obs)?;
    d.set_item(
        "mass_along_xi",
        (
            run.mass_history.iter().map(|h| h.0).collect::<Vec<_>>(),
            (0..n)
                .map(|k| run.mass_history.iter().map(|h| h.1[k]).collect())
                .collect::<Vec<Vec<f64>>>(),
        ),
    )?;
    d.set_item(
        "exact",
        exact.map(|c| (c.l1, c.l1_species, c.purity_distance, c.meet)),
    )?;
    d.set_item(
        "exact_unavailable",
        exact_unavailable.map(|e| e.to_string()),
    )?;
    d.set_item(
        "stations",
        run.stations
            .iter()
            .map(|st| (st.xi, by_species(&st.phi)))
            .collect::<Vec<_>>(),
    )?;
    Ok(d)
}

impl NativeMixture {
    /// A composition of this mixture: one value per species, each in [0, 1].
    fn check(&self, phi: &[f64]) -> PyResult<()> {
        if phi.len() != self.mix.len() {
            return Err(crate::ParameterError::new_err(format!(
                "phi has {} values; the mixture has {} species",
                phi.len(),
                self.mix.len()
            )));
        }
        for &p in phi {
            segflux_generic::error::check_unit("phi", p).map_err(crate::to_py)?;
        }
        Ok(())
    }
}
