//! `segflux.verify(grid)`: the generic engine against every closed form of the cubic family
//! (segflux-verify), as `segflux verify` runs it.

use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::ParameterError;

/// Run the verification on the grid `full` or `ci`: (passed, one dict per check with the
/// JSON keys of `segflux verify --json` and `passed`).
#[pyfunction]
pub(crate) fn verify_grid<'py>(
    py: Python<'py>,
    grid: &str,
) -> PyResult<(bool, Vec<Bound<'py, PyDict>>)> {
    let g = segflux_verify::Grid::named(grid).ok_or_else(|| {
        ParameterError::new_err(format!("grid = {grid:?}: expected 'full' or 'ci'"))
    })?;
    let report = py.detach(|| segflux_verify::run(&g));
    let checks = report
        .checks
        .iter()
        .map(|c| {
            let d = PyDict::new(py);
            d.set_item("quantity", c.quantity.name())?;
            d.set_item("equation", &c.equation)?;
            d.set_item("cases", c.cases)?;
            d.set_item("worst_abs", c.worst_abs)?;
            d.set_item("worst_rel", c.worst_rel)?;
            d.set_item("worst_at", &c.worst_at)?;
            d.set_item("tolerance", c.tolerance)?;
            d.set_item("failures", c.failures)?;
            d.set_item("first_failure", &c.first_failure)?;
            d.set_item("max_allowance", c.max_allowance)?;
            d.set_item("passed", c.passed())?;
            Ok(d)
        })
        .collect::<PyResult<Vec<_>>>()?;
    Ok((report.passed(), checks))
}
