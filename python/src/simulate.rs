//! `segflux.simulate(...)`: the finite-volume march, set up by segflux-fv's [`Setup`] as
//! `segflux simulate` sets it up.

use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use segflux_fv::{Diffusivity, Limiter, Order, Outcome, Placement, Setup};
use segflux_generic::ExprFlux;

use crate::{fv_to_py, ParameterError};

/// The keywords of `simulate` besides the flux and the inflow.
pub(crate) struct Options {
    pub sr: f64,
    pub cells: usize,
    pub xi_end: f64,
    /// D_r: None, a number or a formula in phi.
    pub dr: Option<String>,
    pub order: u8,
    pub limiter: Option<String>,
    pub cfl: f64,
    pub max_steps: usize,
    pub velocity: Option<segflux_generic::VelocityProfile>,
    pub grid: Option<String>,
    pub stations: Vec<f64>,
}

pub(crate) fn limiter(name: &str) -> PyResult<Limiter> {
    match name {
        "minmod" => Ok(Limiter::Minmod),
        "van-leer" => Ok(Limiter::VanLeer),
        "mc" => Ok(Limiter::MonotonisedCentral),
        other => Err(ParameterError::new_err(format!(
            "limiter = {other:?}: expected 'minmod', 'van-leer' or 'mc'"
        ))),
    }
}

/// The name of a limiter, as `limiter` takes it.
pub(crate) fn limiter_name(l: Limiter) -> &'static str {
    match l {
        Limiter::Minmod => "minmod",
        Limiter::MonotonisedCentral => "mc",
        _ => "van-leer",
    }
}

pub(crate) fn placement(name: &str) -> PyResult<Placement> {
    match name {
        "mapped" => Ok(Placement::Mapped),
        "physical" => Ok(Placement::Physical),
        other => Err(ParameterError::new_err(format!(
            "grid = {other:?}: expected 'mapped' or 'physical'"
        ))),
    }
}

/// The set-up of a run from `inflow` (named `source` in messages).
pub(crate) fn setup(inflow: segflux_generic::Inflow, source: &str, o: Options) -> PyResult<Setup> {
    let mut s = Setup::new(inflow, source, o.sr, o.cells, o.xi_end);
    if let Some(dr) = &o.dr {
        s.diffusivity = Diffusivity::parse(dr).map_err(fv_to_py)?;
    }
    s.order = match o.order {
        1 => Order::First,
        2 => Order::Second,
        _ => return Err(ParameterError::new_err("order must be 1 or 2")),
    };
    s.limiter = o.limiter.as_deref().map(limiter).transpose()?;
    s.cfl = o.cfl;
    s.max_steps = o.max_steps;
    s.velocity = o.velocity;
    s.placement = o.grid.as_deref().map(placement).transpose()?;
    s.stations = o.stations;
    Ok(s)
}

/// Run `setup` without the GIL: a dict of the run (`segflux simulate --json`'s keys, the
/// kept stations, the grid).
pub(crate) fn run<'py>(
    py: Python<'py>,
    flux: &ExprFlux,
    setup: &Setup,
) -> PyResult<Bound<'py, PyDict>> {
    let out = py
        .detach(|| setup.run(flux, &mut |_| {}))
        .map_err(fv_to_py)?;
    let Outcome {
        run,
        l1_error,
        exact_unavailable,
        balance_l1_error,
    } = out;
    let d = PyDict::new(py);
    let s = &run.stats;
    d.set_item("steps", s.steps)?;
    d.set_item("step", s.step)?;
    d.set_item("mass", s.mass)?;
    d.set_item("mass_inflow", s.mass_inflow)?;
    d.set_item("mass_drift", s.mass_drift)?;
    d.set_item("max_step_mass_change", s.max_step_mass_change)?;
    d.set_item("march_phi_min", s.phi_min)?;
    d.set_item("march_phi_max", s.phi_max)?;
    d.set_item("xi", run.last().xi)?;
    d.set_item("l1_error", l1_error)?;
    d.set_item("balance_l1_error", balance_l1_error)?;
    d.set_item(
        "exact_unavailable",
        exact_unavailable.map(|e| e.to_string()),
    )?;
    d.set_item("limiter", limiter_name(setup.limiter()))?;
    d.set_item(
        "dr",
        match &setup.diffusivity {
            Diffusivity::None => "0".to_string(),
            other => other.describe(),
        },
    )?;
    let g = &run.grid;
    d.set_item("psi", g.psi_centres().to_vec().into_pyarray(py))?;
    d.set_item("psi_edges", g.psi_edges().to_vec().into_pyarray(py))?;
    if setup.velocity.is_some() {
        d.set_item("z", g.z_centres().to_vec().into_pyarray(py))?;
        d.set_item("z_edges", g.z_edges().to_vec().into_pyarray(py))?;
    }
    let stations: Vec<(f64, Bound<'py, numpy::PyArray1<f64>>)> = run
        .stations
        .iter()
        .map(|st| (st.xi, st.phi.clone().into_pyarray(py)))
        .collect();
    d.set_item("stations", stations)?;
    Ok(d)
}
