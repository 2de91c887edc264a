//! `segflux.sweep`: the parameter study of `segflux sweep` (segflux-generic's
//! [`segflux_generic::study`]) on all cores, with the GIL released while it runs, a
//! progress callback, and Ctrl-C (or a callback that raises) stopping it.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use segflux_generic::study::{Axis, Kind, Solved, Study};
use segflux_generic::FluxFamily;

use crate::{to_py, NativeFlux, ParameterError};

/// How often the progress callback is called and interrupts are looked for while a
/// sweep runs: often enough for a progress bar and a prompt Ctrl-C, rarely enough that the
/// callback (it needs the GIL) costs nothing next to the solves.
const REPORT_INTERVAL: Duration = Duration::from_millis(100);

/// An axis as plain values: (name, lo, hi, n, its values).
type AxisState = (String, f64, f64, usize, Vec<f64>);

/// The key points a case may have, in the order of the paper's figures.
const POINTS: [&str; 8] = ["A", "B", "C", "D", "E", "F", "G", "H"];

/// Solve a study: `flux` a family name, a RON file or a NativeFlux (its family); `settings`
/// the fixed family parameters and the inflow parameter (`phi0` or `psi_a`) when no axis
/// varies it; `grid` the axes as `NAME=LO:HI:N`. Returns a dict: `family`, `parameters`
/// (the fixed family parameters), `problem`, `axes`, and `columns`: one entry per case in
/// each, float arrays for the axes, `xi_f`, `phi_f`, `phi_e` and `NAME.xi`, `NAME.psi` of
/// every key point (NaN where the case has no such number: the library never gives NaN),
/// lists of str or None for `regime` and `error`.
#[pyfunction]
#[pyo3(signature = (flux, settings, grid, sr=None, threads=None, progress=None))]
pub(crate) fn sweep_study<'py>(
    py: Python<'py>,
    flux: &Bound<'py, PyAny>,
    settings: Option<&Bound<'py, PyDict>>,
    grid: Vec<String>,
    sr: Option<f64>,
    threads: Option<usize>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let family = match flux.cast::<NativeFlux>() {
        Ok(f) => f.get().family.clone(),
        Err(_) => FluxFamily::load(&flux.extract::<String>()?).map_err(to_py)?,
    };
    let fixed = crate::settings(settings)?;
    let axes = grid
        .iter()
        .map(|g| Axis::parse(g))
        .collect::<Result<Vec<_>, _>>()
        .map_err(to_py)?;
    let study = Study::new(family.clone(), fixed.clone(), axes, sr).map_err(to_py)?;
    let threads = match threads {
        Some(0) => {
            return Err(ParameterError::new_err(
                "threads = 0: a sweep needs at least 1 thread",
            ))
        }
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let total = study.len();
    let count = AtomicUsize::new(0);
    let cancel = AtomicBool::new(false);
    let finished = AtomicBool::new(false);
    let main = std::thread::current();
    let (cases, failure) = std::thread::scope(|s| {
        let runner = s.spawn(|| {
            let out = study.run_while(threads, &|n| {
                count.fetch_max(n, Ordering::Relaxed);
                !cancel.load(Ordering::Relaxed)
            });
            finished.store(true, Ordering::Release);
            main.unpark();
            out
        });
        let mut failure: Option<PyErr> = None;
        loop {
            py.detach(|| {
                let start = Instant::now();
                while !finished.load(Ordering::Acquire) {
                    let spent = start.elapsed();
                    if spent >= REPORT_INTERVAL {
                        break;
                    }
                    std::thread::park_timeout(REPORT_INTERVAL - spent);
                }
            });
            let done = finished.load(Ordering::Acquire);
            if failure.is_none() {
                let reported = match &progress {
                    Some(cb) => cb.call1((count.load(Ordering::Relaxed), total)).map(|_| ()),
                    None => Ok(()),
                };
                if let Err(e) = reported.and_then(|_| py.check_signals()) {
                    cancel.store(true, Ordering::Relaxed);
                    failure = Some(e);
                }
            }
            if done {
                break;
            }
        }
        (runner.join(), failure)
    });
    if let Some(e) = failure {
        return Err(e);
    }
    // Not stopped (no failure), the study returns every case; an Err is a solve that
    // panicked, which the library's typed errors are meant to rule out.
    let cases = match cases {
        Ok(Some(c)) => c,
        _ => {
            return Err(crate::NumericalError::new_err(
                "a case of the sweep did not finish (a solve panicked: a defect of segflux)",
            ))
        }
    };
    let d = PyDict::new(py);
    d.set_item("family", family.name())?;
    let parameters: Vec<(String, f64)> = fixed
        .into_iter()
        .filter(|(n, _)| n != "phi0" && n != "psi_a")
        .collect();
    d.set_item("parameters", parameters)?;
    d.set_item(
        "problem",
        match study.kind() {
            Kind::Homogeneous => "homogeneous",
            Kind::Graded => "graded",
        },
    )?;
    let axes: Vec<AxisState> = study
        .axes()
        .iter()
        .map(|a| {
            let values = (0..a.n).map(|i| a.value(i)).collect();
            (a.name.clone(), a.lo, a.hi, a.n, values)
        })
        .collect();
    d.set_item("axes", axes)?;
    let n = cases.len();
    let columns = PyDict::new(py);
    for (k, a) in study.axes().iter().enumerate() {
        let v: Vec<f64> = cases.iter().map(|c| c.values[k]).collect();
        columns.set_item(&a.name, v.into_pyarray(py))?;
    }
    let number = |f: &dyn Fn(&Solved) -> Option<f64>| -> Vec<f64> {
        cases
            .iter()
            .map(|c| c.outcome.as_ref().ok().and_then(f).unwrap_or(f64::NAN))
            .collect()
    };
    columns.set_item("xi_f", number(&|s| Some(s.xi_f)).into_pyarray(py))?;
    columns.set_item("phi_f", number(&|s| s.phi_f).into_pyarray(py))?;
    columns.set_item("phi_e", number(&|s| s.phi_e).into_pyarray(py))?;
    for name in POINTS {
        let at = |s: &Solved| s.points.iter().find(|(m, _)| *m == name).map(|(_, p)| *p);
        let xi = number(&|s| at(s).map(|p| p.xi));
        let psi = number(&|s| at(s).map(|p| p.psi));
        columns.set_item(format!("{name}.xi"), xi.into_pyarray(py))?;
        columns.set_item(format!("{name}.psi"), psi.into_pyarray(py))?;
    }
    let mut regime: Vec<Option<&str>> = Vec::with_capacity(n);
    let mut error: Vec<Option<String>> = Vec::with_capacity(n);
    for c in &cases {
        match &c.outcome {
            Ok(s) => {
                regime.push(Some(s.regime.as_str()));
                error.push(None);
            }
            Err(e) => {
                regime.push(None);
                error.push(Some(e.to_string()));
            }
        }
    }
    columns.set_item("regime", regime)?;
    columns.set_item("error", error)?;
    d.set_item("columns", columns)?;
    Ok(d)
}
