//! `segflux.Velocity`: a downslope velocity profile u(z) and the map (4.2) between physical
//! (x, z) and mapped (xi, psi) coordinates (segflux-generic's `VelocityProfile`).

use numpy::{IntoPyArray, PyReadonlyArray1};
use pyo3::prelude::*;

use segflux_generic::error::check_unit;
use segflux_generic::{Error, Point, VelocityProfile};

use crate::{to_py, Array};

/// A velocity profile as plain values, for pickling: the name the CLI's `--velocity` takes
/// for a built-in profile, or the (name, formula) of a user profile.
pub(crate) type VelocityState = (Option<String>, Option<(String, String)>);

/// A velocity profile.
#[pyclass(frozen, module = "segflux._native")]
pub(crate) struct NativeVelocity {
    pub(crate) v: VelocityProfile,
}

/// Each value of `x` through `f`, erring at the first value `f` refuses.
fn each<'py>(
    py: Python<'py>,
    x: PyReadonlyArray1<'py, f64>,
    f: impl Fn(f64) -> Result<f64, Error>,
) -> PyResult<Array<'py>> {
    let out = x
        .as_slice()?
        .iter()
        .map(|&v| f(v))
        .collect::<Result<Vec<f64>, Error>>()
        .map_err(to_py)?;
    Ok(out.into_pyarray(py))
}

#[pymethods]
impl NativeVelocity {
    /// A profile by the name `--velocity` takes (`bagnold`, `plug`, `exponential:BETA`,
    /// `linear:SLIP`) or a RON file of a user profile.
    #[staticmethod]
    fn parse(spec: &str) -> PyResult<Self> {
        Ok(NativeVelocity {
            v: VelocityProfile::parse(spec).map_err(to_py)?,
        })
    }

    /// A user profile from a formula u(z).
    #[staticmethod]
    fn user(name: &str, formula: &str) -> PyResult<Self> {
        Ok(NativeVelocity {
            v: VelocityProfile::parse_user(name, formula).map_err(to_py)?,
        })
    }

    /// The profile of a `state()`.
    #[staticmethod]
    fn from_state(state: VelocityState) -> PyResult<Self> {
        match state {
            (Some(spec), _) => Self::parse(&spec),
            (None, Some((name, formula))) => Self::user(&name, &formula),
            (None, None) => Err(crate::ParameterError::new_err("an empty velocity state")),
        }
    }

    /// The profile as plain values; `from_state` rebuilds it (built-in parameters are
    /// written in shortest round-trip digits, so the rebuilt profile is the same bit for
    /// bit).
    fn state(&self) -> PyResult<VelocityState> {
        Ok(match &self.v {
            VelocityProfile::Bagnold => (Some("bagnold".into()), None),
            VelocityProfile::Plug => (Some("plug".into()), None),
            VelocityProfile::Exponential { beta } => (Some(format!("exponential:{beta}")), None),
            VelocityProfile::LinearShear { slip } => (Some(format!("linear:{slip}")), None),
            VelocityProfile::User(u) => (None, Some((self.v.name(), u.formula().to_string()))),
            // VelocityProfile is #[non_exhaustive]; a new profile needs its state here.
            other => {
                return Err(crate::errors::Class::Segflux.err(format!(
                    "this velocity profile cannot be pickled yet: {other:?}"
                )))
            }
        })
    }

    /// A short name, e.g. `exponential(beta=3.3)`.
    #[getter]
    fn name(&self) -> String {
        self.v.name()
    }

    /// u(z) at heights in [0, 1], normalised to unit depth average.
    fn u<'py>(&self, py: Python<'py>, z: PyReadonlyArray1<'py, f64>) -> PyResult<Array<'py>> {
        each(py, z, |z| Ok(self.v.u(check_unit("z", z)?)))
    }

    /// psi(z), (4.2), at heights in [0, 1].
    fn psi<'py>(&self, py: Python<'py>, z: PyReadonlyArray1<'py, f64>) -> PyResult<Array<'py>> {
        each(py, z, |z| Ok(self.v.psi(check_unit("z", z)?)))
    }

    /// z(psi), the inverse of (4.2), at depths in [0, 1].
    fn z<'py>(&self, py: Python<'py>, psi: PyReadonlyArray1<'py, f64>) -> PyResult<Array<'py>> {
        each(py, psi, |p| self.v.z(p))
    }
}

/// Straight segments (xi0, psi0) -> (xi1, psi1) in physical coordinates, each refined into
/// `samples` points ([`VelocityProfile::segment_to_physical`]): (x, z) arrays per segment.
pub(crate) fn segments<'py>(
    py: Python<'py>,
    v: &VelocityProfile,
    ends: impl Iterator<Item = (Point, Point)>,
    samples: usize,
) -> PyResult<Vec<(Array<'py>, Array<'py>)>> {
    ends.map(|(p, q)| {
        let pts = v.segment_to_physical(p, q, samples).map_err(to_py)?;
        let x: Vec<f64> = pts.iter().map(|p| p.xi).collect();
        let z: Vec<f64> = pts.iter().map(|p| p.psi).collect();
        Ok((x.into_pyarray(py), z.into_pyarray(py)))
    })
    .collect()
}

/// The arrays of a path of points: (first coordinates, second coordinates).
pub(crate) fn path_arrays<'py>(py: Python<'py>, path: &[Point]) -> (Array<'py>, Array<'py>) {
    let a: Vec<f64> = path.iter().map(|p| p.xi).collect();
    let b: Vec<f64> = path.iter().map(|p| p.psi).collect();
    (a.into_pyarray(py), b.into_pyarray(py))
}
