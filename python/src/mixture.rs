//! `segflux.Mixture`: a polydisperse mixture (segflux-mix) and its hyperbolicity map, as
//! `segflux mixture analyse` computes it.

use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use segflux_mix::{analyse_checked, Mixture, MixtureFamily};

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
