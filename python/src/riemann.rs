//! `Flux.riemann(left, right, sr)`: the exact Riemann problem of (4.3) on the whole psi-line
//! (segflux-generic's `riemann` module), as `segflux riemann` solves it.

use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use segflux_generic::riemann::{RiemannError, RiemannSolution, RiemannWaveKind};
use segflux_generic::ExprFlux;

pub(crate) use crate::errors::riemann_to_py;
use crate::ParameterError;

/// The entropy solution of one Riemann problem, with its flux.
#[pyclass(frozen, module = "segflux._native")]
pub(crate) struct NativeRiemann {
    pub(crate) sol: RiemannSolution,
    pub(crate) flux: ExprFlux,
}

#[pymethods]
impl NativeRiemann {
    /// (left, right, sr).
    fn states(&self) -> (f64, f64, f64) {
        (self.sol.left, self.sol.right, self.sol.sr)
    }

    /// The waves in increasing order of speed, each a dict with the JSON keys of
    /// `segflux riemann` (`speed` for jumps only, `tangent` for semi-shocks only).
    fn waves<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.sol
            .waves
            .iter()
            .map(|w| {
                let d = PyDict::new(py);
                d.set_item("kind", w.kind.as_str())?;
                d.set_item("below", w.below)?;
                d.set_item("above", w.above)?;
                d.set_item("speed_lo", w.speed_lo)?;
                d.set_item("speed_hi", w.speed_hi)?;
                let jump = w.kind != RiemannWaveKind::Fan;
                d.set_item("speed", jump.then_some(w.speed_lo))?;
                let tangent = (w.kind == RiemannWaveKind::SemiShock).then_some(
                    match (w.tangent_below, w.tangent_above) {
                        (true, true) => "both",
                        (true, false) => "below",
                        _ => "above",
                    },
                );
                d.set_item("tangent", tangent)?;
                Ok(d)
            })
            .collect()
    }

    /// phi at the points (xi[k], psi[k]) of two 1-D arrays of one length, without the GIL.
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
        let (sol, flux) = (&self.sol, &self.flux);
        let out: Result<Vec<f64>, RiemannError> = py.detach(|| {
            xi.iter()
                .zip(psi)
                .map(|(&x, &p)| sol.phi_at(flux, x, p))
                .collect()
        });
        Ok(out.map_err(riemann_to_py)?.into_pyarray(py))
    }
}
