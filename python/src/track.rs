//! `Flux.track(...)` / `segflux.track(...)`: wave-front tracking (segflux-track), as
//! `segflux track` runs it.

use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use segflux_generic::{Inflow, Interpolation, Layer, Table};
use segflux_track::{FrontKind, GroupKind, TrackSolution};

pub(crate) use crate::errors::track_to_py;
use crate::{to_py, ParameterError};

/// A table inflow as plain values: (psi, phi, interpolation), the samples of
/// `segflux_generic::Table` and `constant` or `linear`.
pub(crate) type TableState = (Vec<f64>, Vec<f64>, String);

/// The inflow keywords of `Flux.track` and `simulate`; exactly one inflow is given.
/// `table` is a tabulated inflow phi(psi) (the form a pickled track carries one in),
/// `heights` one phi(z) that `velocity` maps; `velocity` and `interpolation` also read an
/// inflow file that is a CSV table.
pub(crate) struct Given<'a> {
    pub phi0: Option<f64>,
    pub psi_a: Option<f64>,
    pub layers: Option<Vec<(f64, f64)>>,
    pub formula: Option<String>,
    pub path: Option<String>,
    pub table: Option<TableState>,
    pub heights: Option<TableState>,
    pub velocity: Option<&'a segflux_generic::VelocityProfile>,
}

/// How an inflow file is read: as `segflux track` reads it (errors naming the file in
/// segflux-track's words) or as `segflux simulate` does.
#[derive(Clone, Copy)]
pub(crate) enum Reader {
    Track,
    Simulate,
}

/// The name of the keyword that gave an inflow, or the file: the inflow's name in
/// messages.
pub(crate) fn source(g: &Given<'_>) -> String {
    match () {
        _ if g.phi0.is_some() => "phi0".into(),
        _ if g.psi_a.is_some() => "psi_a".into(),
        _ if g.layers.is_some() => "layers".into(),
        _ if g.formula.is_some() => "formula".into(),
        _ if g.heights.is_some() => "table (z, phi)".into(),
        _ => g.path.clone().unwrap_or_else(|| "table".into()),
    }
}

/// The interpolation named, or the default (linear) when none is.
pub(crate) fn interpolation_or_default(name: Option<&str>) -> PyResult<Interpolation> {
    Ok(name.map(interpolation).transpose()?.unwrap_or_default())
}

fn interpolation(name: &str) -> PyResult<Interpolation> {
    match name {
        "constant" => Ok(Interpolation::Constant),
        "linear" => Ok(Interpolation::Linear),
        other => Err(ParameterError::new_err(format!(
            "interpolation = {other:?}: expected 'constant' or 'linear'"
        ))),
    }
}

/// The inflow from exactly one of the keyword forms; `how` reads a file between the
/// samples of a CSV table.
pub(crate) fn inflow(g: Given<'_>, how: Interpolation, reader: Reader) -> PyResult<Inflow> {
    let count = [
        g.phi0.is_some(),
        g.psi_a.is_some(),
        g.layers.is_some(),
        g.formula.is_some(),
        g.path.is_some(),
        g.table.is_some(),
        g.heights.is_some(),
    ]
    .iter()
    .filter(|&&b| b)
    .count();
    let one = || {
        ParameterError::new_err(
            "give exactly one inflow: phi0 (homogeneous), psi_a (graded), layers \
             [(top, phi), ...], formula (in psi), table (psi or z, phi) or inflow (a RON or \
             CSV file)",
        )
    };
    if count != 1 {
        return Err(one());
    }
    if let Some(phi0) = g.phi0 {
        return Ok(Inflow::Homogeneous { phi0 });
    }
    if let Some(psi_a) = g.psi_a {
        return Ok(Inflow::Graded { psi_a });
    }
    if let Some(l) = g.layers {
        let layers = l.into_iter().map(|(top, phi)| Layer { top, phi }).collect();
        return Ok(Inflow::Layers(layers));
    }
    if let Some(f) = g.formula {
        return Ok(Inflow::Formula(f));
    }
    if let Some(p) = g.path {
        return match reader {
            Reader::Track => {
                segflux_track::inflow::read_inflow(&p, g.velocity, how).map_err(track_to_py)
            }
            Reader::Simulate => Inflow::from_file(&p, g.velocity, how).map_err(to_py),
        };
    }
    if let Some((z, phi, how)) = g.heights {
        let v = g.velocity.ok_or_else(|| {
            ParameterError::new_err("a table of heights z needs a velocity profile to map z to psi")
        })?;
        let t = Table::from_heights(&z, phi, v, interpolation(&how)?, "table").map_err(to_py)?;
        return Ok(Inflow::Table(t));
    }
    match g.table {
        Some((psi, phi, how)) => {
            let t = Table::new(psi, phi, interpolation(&how)?, "table").map_err(to_py)?;
            Ok(Inflow::Table(t))
        }
        None => Err(one()),
    }
}

/// The inflow as the keyword that rebuilds it: (keyword, value) with `phi0`, `psi_a`,
/// `layers`, `formula` or `table` (a `TableState`).
fn inflow_state<'py>(
    py: Python<'py>,
    inflow: &Inflow,
) -> PyResult<(&'static str, Bound<'py, PyAny>)> {
    Ok(match inflow {
        Inflow::Homogeneous { phi0 } => ("phi0", phi0.into_pyobject(py)?.into_any()),
        Inflow::Graded { psi_a } => ("psi_a", psi_a.into_pyobject(py)?.into_any()),
        Inflow::Layers(l) => (
            "layers",
            l.iter()
                .map(|l| (l.top, l.phi))
                .collect::<Vec<_>>()
                .into_pyobject(py)?
                .into_any(),
        ),
        Inflow::Formula(f) => ("formula", f.into_pyobject(py)?.into_any()),
        Inflow::Table(t) => (
            "table",
            (
                t.psi().to_vec(),
                t.phi().to_vec(),
                t.interpolation().as_str(),
            )
                .into_pyobject(py)?
                .into_any(),
        ),
        // Inflow is #[non_exhaustive]; a form added to it needs its keyword here.
        other => {
            return Err(crate::errors::Class::Segflux
                .err(format!("this inflow cannot be pickled yet: {other:?}")))
        }
    })
}

/// A tracked solution (the full front history) up to its xi_end.
#[pyclass(frozen, module = "segflux._native")]
pub(crate) struct NativeTrack {
    pub(crate) sol: TrackSolution,
    pub(crate) sr: f64,
    pub(crate) delta: f64,
    /// The inflow it was tracked from (for pickling).
    pub(crate) inflow: Inflow,
}

#[pymethods]
impl NativeTrack {
    /// Scalars of the run: the JSON keys of `segflux track` (without `flux` and `at`).
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = &self.sol;
        let d = PyDict::new(py);
        d.set_item("sr", self.sr)?;
        d.set_item("delta", self.delta)?;
        d.set_item("nodes", s.flux_delta.intervals() + 1)?;
        d.set_item("xi_end", s.xi_end)?;
        d.set_item("interactions", s.interactions)?;
        d.set_item("mass_drift", s.run_mass_drift().map_err(track_to_py)?)?;
        d.set_item("mass_inflow", s.mass_inflow)?;
        d.set_item(
            "fronts_at_end",
            s.fronts.iter().filter(|f| f.ended_by.is_none()).count(),
        )?;
        let count = |k: GroupKind| s.groups.iter().filter(|g| g.kind == k).count();
        let g = PyDict::new(py);
        g.set_item("centred_fan", count(GroupKind::CentredFan))?;
        g.set_item("non_centred_fan", count(GroupKind::NonCentredFan))?;
        g.set_item("shock", count(GroupKind::Shock))?;
        d.set_item("groups", g)?;
        Ok(d)
    }

    /// Every front as columns (the `--fronts` CSV): a dict of 1-D arrays; `xi1` is capped at
    /// xi_end, `ended_by` is -1 for a front that reaches xi_end.
    fn fronts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = &self.sol;
        let col = |f: &dyn Fn(&segflux_track::Front) -> f64| -> Vec<f64> {
            s.fronts.iter().map(f).collect()
        };
        let d = PyDict::new(py);
        d.set_item("xi0", col(&|f| f.xi0).into_pyarray(py))?;
        d.set_item("psi0", col(&|f| f.psi0).into_pyarray(py))?;
        d.set_item("xi1", col(&|f| f.xi1.min(s.xi_end)).into_pyarray(py))?;
        d.set_item(
            "psi1",
            col(&|f| f.psi_at(f.xi1.min(s.xi_end))).into_pyarray(py),
        )?;
        d.set_item("speed", col(&|f| f.speed).into_pyarray(py))?;
        d.set_item("below", col(&|f| f.below).into_pyarray(py))?;
        d.set_item("above", col(&|f| f.above).into_pyarray(py))?;
        let ints = |f: &dyn Fn(&segflux_track::Front) -> i64| -> Vec<i64> {
            s.fronts.iter().map(f).collect()
        };
        d.set_item("group", ints(&|f| i64::from(f.group)).into_pyarray(py))?;
        d.set_item(
            "created_by",
            ints(&|f| i64::from(f.created_by)).into_pyarray(py),
        )?;
        d.set_item(
            "ended_by",
            ints(&|f| f.ended_by.map_or(-1, i64::from)).into_pyarray(py),
        )?;
        d.set_item(
            "kind",
            s.fronts
                .iter()
                .map(|f| match f.kind {
                    FrontKind::Step => "step",
                    FrontKind::Shock => "shock",
                })
                .collect::<Vec<_>>(),
        )?;
        Ok(d)
    }

    /// The groups as [(kind, number of fronts)], indexed by a front's `group`.
    fn groups(&self) -> Vec<(&'static str, u32)> {
        self.sol
            .groups
            .iter()
            .map(|g| {
                let k = match g.kind {
                    GroupKind::CentredFan => "centred-fan",
                    GroupKind::NonCentredFan => "non-centred-fan",
                    GroupKind::Shock => "shock",
                };
                (k, g.fronts)
            })
            .collect()
    }

    /// The events as columns: xi, psi, fronts_in, fronts_out, first_out.
    fn events<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let e = &self.sol.events;
        let d = PyDict::new(py);
        d.set_item(
            "xi",
            e.iter().map(|v| v.xi).collect::<Vec<_>>().into_pyarray(py),
        )?;
        d.set_item(
            "psi",
            e.iter().map(|v| v.psi).collect::<Vec<_>>().into_pyarray(py),
        )?;
        let ints = |f: &dyn Fn(&segflux_track::Event) -> u32| -> Vec<i64> {
            e.iter().map(|v| i64::from(f(v))).collect()
        };
        d.set_item("fronts_in", ints(&|v| v.fronts_in).into_pyarray(py))?;
        d.set_item("fronts_out", ints(&|v| v.fronts_out).into_pyarray(py))?;
        d.set_item("first_out", ints(&|v| v.first_out).into_pyarray(py))?;
        Ok(d)
    }

    /// phi at the points (xi[k], psi[k]) of two 1-D arrays of one length (on a front, the
    /// value above it), without the GIL.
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
        let sol = &self.sol;
        let out = py
            .detach(|| sol.phi_at_points(xi, psi))
            .map_err(track_to_py)?;
        Ok(out.into_pyarray(py))
    }

    /// The profile at xi: (psi_lo, psi_hi, phi) of its constant pieces, from the base up.
    #[allow(clippy::type_complexity)]
    fn profile<'py>(
        &self,
        py: Python<'py>,
        xi: f64,
    ) -> PyResult<(
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<f64>>,
    )> {
        let p = self.sol.profile_at(xi).map_err(track_to_py)?;
        Ok((
            p.iter()
                .map(|q| q.psi_lo)
                .collect::<Vec<_>>()
                .into_pyarray(py),
            p.iter()
                .map(|q| q.psi_hi)
                .collect::<Vec<_>>()
                .into_pyarray(py),
            p.iter().map(|q| q.phi).collect::<Vec<_>>().into_pyarray(py),
        ))
    }

    /// Exact averages of the profile at xi over cells with the given ascending edges.
    fn cell_averages<'py>(
        &self,
        py: Python<'py>,
        xi: f64,
        edges: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let edges = edges.as_slice()?;
        if edges.len() < 2
            || edges.windows(2).any(|w| w[1] < w[0])
            || edges[0] < 0.0
            || edges[edges.len() - 1] > 1.0
        {
            return Err(ParameterError::new_err(
                "edges must be at least two ascending values in [0, 1]",
            ));
        }
        let out = self.sol.cell_averages(xi, edges).map_err(track_to_py)?;
        Ok(out.into_pyarray(py))
    }

    /// The mass (the integral of phi over psi in [0, 1]) at xi.
    fn mass(&self, xi: f64) -> PyResult<f64> {
        self.sol.mass_at(xi).map_err(track_to_py)
    }

    /// The inflow as the keyword of `Flux.track` that rebuilds it: (keyword, value).
    fn inflow_state<'py>(&self, py: Python<'py>) -> PyResult<(&'static str, Bound<'py, PyAny>)> {
        inflow_state(py, &self.inflow)
    }

    /// Every front in physical coordinates, through `velocity`: (x, z) arrays per front,
    /// the straight front refined into `samples` points (it is a curve in (x, z)).
    fn fronts_physical<'py>(
        &self,
        py: Python<'py>,
        velocity: PyRef<'py, crate::velocity::NativeVelocity>,
        samples: usize,
    ) -> PyResult<Vec<(crate::Array<'py>, crate::Array<'py>)>> {
        use segflux_generic::Point;
        let s = &self.sol;
        let ends = s.fronts.iter().map(|f| {
            let xi1 = f.xi1.min(s.xi_end);
            (Point::new(f.xi0, f.psi0), Point::new(xi1, f.psi_at(xi1)))
        });
        crate::velocity::segments(py, &velocity.v, ends, samples)
    }

    /// The fronts as the CSV that `segflux track --fronts FILE` writes.
    fn fronts_csv(&self) -> String {
        self.sol.fronts_csv()
    }
}
