//! `segflux.sweep(...)`: the exact solutions over a grid of flux parameters, inflows and
//! S_r (segflux-generic's `study`), as `segflux sweep` solves them.

use pyo3::prelude::*;
use pyo3::types::PyDict;

use segflux_generic::study::{Axis, Kind, Study};
use segflux_generic::FluxFamily;

use crate::{to_py, NativeFlux, ParameterError};

/// One case as plain values: (axis values, regime, xi_f, phi_f, phi_e, [(point, xi, psi)],
/// error).
type CaseState = (
    Vec<f64>,
    Option<&'static str>,
    Option<f64>,
    Option<f64>,
    Option<f64>,
    Vec<(&'static str, f64, f64)>,
    Option<String>,
);

/// Solve every case of a study on `threads` threads (all cores by default): (family name,
/// problem, cases in index order, the first axis slowest).
#[pyfunction]
#[pyo3(signature = (flux, settings, axes, sr=None, phi0=None, psi_a=None, threads=None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn sweep_family(
    py: Python<'_>,
    flux: &Bound<'_, PyAny>,
    settings: Option<&Bound<'_, PyDict>>,
    axes: Vec<(String, f64, f64, usize)>,
    sr: Option<f64>,
    phi0: Option<f64>,
    psi_a: Option<f64>,
    threads: Option<usize>,
) -> PyResult<(String, &'static str, Vec<CaseState>)> {
    let axes = axes
        .into_iter()
        .map(|(name, lo, hi, n)| Axis::new(&name, lo, hi, n))
        .collect::<Result<Vec<_>, _>>()
        .map_err(to_py)?;
    let is_axis = |name: &str| axes.iter().any(|a| a.name == name);
    // A Flux's values are the settings of the parameters that no axis varies.
    let (family, mut fixed) = match flux.cast::<NativeFlux>() {
        Ok(f) => {
            let f = f.get();
            let values: Vec<(String, f64)> = f
                .parameters()
                .into_iter()
                .filter(|(k, _)| !is_axis(k))
                .collect();
            (f.family.clone(), values)
        }
        Err(_) => (
            FluxFamily::load(&flux.extract::<String>()?).map_err(to_py)?,
            Vec::new(),
        ),
    };
    for (k, v) in crate::settings(settings)? {
        fixed.retain(|(n, _)| *n != k);
        fixed.push((k, v));
    }
    if let Some(p) = phi0 {
        fixed.push(("phi0".into(), p));
    }
    if let Some(p) = psi_a {
        fixed.push(("psi_a".into(), p));
    }
    let study = Study::new(family.clone(), fixed, axes, sr).map_err(to_py)?;
    let threads = match threads {
        Some(0) => return Err(ParameterError::new_err("threads must be at least 1")),
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let cases = py.detach(|| study.run(threads, &|_| {}));
    let problem = match study.kind() {
        Kind::Homogeneous => "homogeneous",
        Kind::Graded => "graded",
    };
    let rows = cases
        .into_iter()
        .map(|c| match c.outcome {
            Ok(s) => (
                c.values,
                Some(s.regime.as_str()),
                Some(s.xi_f),
                s.phi_f,
                s.phi_e,
                s.points.iter().map(|(n, p)| (*n, p.xi, p.psi)).collect(),
                None,
            ),
            Err(e) => (
                c.values,
                None,
                None,
                None,
                None,
                Vec::new(),
                Some(e.to_string()),
            ),
        })
        .collect();
    Ok((family.name().to_string(), problem, rows))
}
