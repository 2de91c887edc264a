//! Mixture inflow profiles phi_k(0, psi): a uniform composition, or layers.
//!
//! ```ron
//! Uniform([0.2, 0.3, 0.5])
//! Layers([(top: 0.3, phi: [0.1, 0.2, 0.7]), (top: 1.0, phi: [0.5, 0.5, 0.0])])
//! ```
//! One concentration per species in species order (smallest first), each >= 0, summing to
//! 1 within [`SUM_TOL`]; layers ascend from the base and the last ends at the surface.

use segflux_fv::Grid;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// Largest |sum - 1| of a composition accepted as rounding of its decimal digits: a
/// composition written to ten significant digits (1/3 as 0.3333333333) sums to 1 within
/// 1e-10, while a typo or a missing species is off by far more. The accepted composition
/// is divided by its sum, which moves each value by at most this relative amount, so that
/// the march starts from compositions that sum to 1 to rounding.
pub const SUM_TOL: f64 = 1e-9;

/// One layer of a layered mixture inflow, from the top of the layer below (or the base) up
/// to `top`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MixLayer {
    /// Upper edge of the layer in psi, in (0, 1]; the last layer ends at 1.
    pub top: f64,
    /// The composition in the layer, one concentration per species.
    pub phi: Vec<f64>,
}

/// A mixture inflow profile at xi = 0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum MixInflow {
    /// The same composition through the depth (the homogeneous inflow (5.1) of every species).
    Uniform(Vec<f64>),
    /// Piecewise-constant layers from the base up.
    Layers(Vec<MixLayer>),
}

impl MixInflow {
    /// Read an inflow from RON text and check it against `species` species.
    pub fn from_ron(text: &str, source_name: &str, species: usize) -> Result<Self> {
        let inflow: MixInflow =
            ron::from_str(segflux_generic::input::strip_bom(text)).map_err(|e| Error::Ron {
                source_name: source_name.to_string(),
                line: e.span.start.line,
                column: e.span.start.col,
                message: e.code.to_string(),
            })?;
        inflow.validate(source_name, species)?;
        Ok(inflow)
    }

    /// Read an inflow file.
    pub fn load(path: &str, species: usize) -> Result<Self> {
        let text = segflux_generic::input::read_text_file(path)?;
        Self::from_ron(&text, path, species)
    }

    /// Check every composition (length, >= 0, finite, sum 1 within [`SUM_TOL`]) and the
    /// layer tops (ascending in (0, 1], the last at 1).
    pub fn validate(&self, source_name: &str, species: usize) -> Result<()> {
        let bad = |reason: String| Error::BadInflow {
            source_name: source_name.to_string(),
            reason,
        };
        let check = |what: &str, phi: &[f64]| -> Result<()> {
            if phi.len() != species {
                return Err(bad(format!(
                    "{what}: {} concentrations given for {species} species",
                    phi.len()
                )));
            }
            if let Some((k, v)) = phi
                .iter()
                .enumerate()
                .find(|(_, v)| !(v.is_finite() && **v >= 0.0))
            {
                return Err(bad(format!(
                    "{what}: concentration {k} is {v}; every concentration must be finite and >= 0"
                )));
            }
            let sum: f64 = phi.iter().sum();
            if (sum - 1.0).abs() > SUM_TOL {
                return Err(bad(format!(
                    "{what}: the concentrations sum to {sum}, not 1 (within {SUM_TOL:e})"
                )));
            }
            Ok(())
        };
        match self {
            MixInflow::Uniform(phi) => check("Uniform", phi),
            MixInflow::Layers(layers) => {
                if layers.is_empty() {
                    return Err(bad("no layers".into()));
                }
                let mut below = 0.0;
                for (i, l) in layers.iter().enumerate() {
                    if !(l.top > below && l.top <= 1.0) {
                        return Err(bad(format!(
                            "layer {i}: top = {} must lie in ({below}, 1] (layers ascend from the base)",
                            l.top
                        )));
                    }
                    check(&format!("layer {i}"), &l.phi)?;
                    below = l.top;
                }
                #[allow(clippy::float_cmp)] // the last layer must end exactly at the surface
                if below != 1.0 {
                    return Err(bad(format!(
                        "the last layer ends at psi = {below}, not at the surface psi = 1"
                    )));
                }
                Ok(())
            }
        }
    }

    /// The layers from the base up, compositions divided by their sums.
    pub fn layers(&self) -> Vec<MixLayer> {
        let norm = |phi: &[f64]| {
            let s: f64 = phi.iter().sum();
            phi.iter().map(|p| p / s).collect::<Vec<f64>>()
        };
        match self {
            MixInflow::Uniform(phi) => vec![MixLayer {
                top: 1.0,
                phi: norm(phi),
            }],
            MixInflow::Layers(l) => l
                .iter()
                .map(|l| MixLayer {
                    top: l.top,
                    phi: norm(&l.phi),
                })
                .collect(),
        }
    }

    /// The mass of each species, the depth integral of phi_k over psi.
    pub fn masses(&self) -> Vec<f64> {
        let layers = self.layers();
        let n = layers[0].phi.len();
        let mut m = vec![0.0; n];
        let mut below = 0.0;
        for l in &layers {
            for (mk, p) in m.iter_mut().zip(&l.phi) {
                *mk += p * (l.top - below);
            }
            below = l.top;
        }
        m
    }

    /// Exact cell averages on `grid`, cell-major: `out[i * N + k]` is species k in cell i.
    /// Each cell's composition is the overlap-weighted mean of the layer compositions it
    /// meets, divided by its sum (so it sums to 1 to rounding).
    pub fn cell_averages(&self, grid: &Grid, species: usize) -> Result<Vec<f64>> {
        self.validate("inflow", species)?;
        let layers = self.layers();
        let e = grid.psi_edges();
        let cells = grid.cells();
        let mut out = vec![0.0; cells * species];
        let mut below = 0.0;
        for l in &layers {
            let (lo, hi) = (below, l.top);
            let first = e.partition_point(|&x| x <= lo).saturating_sub(1);
            for i in first..cells {
                if e[i] >= hi {
                    break;
                }
                let overlap = hi.min(e[i + 1]) - lo.max(e[i]);
                if overlap > 0.0 {
                    for (o, p) in out[i * species..(i + 1) * species].iter_mut().zip(&l.phi) {
                        *o += p * overlap;
                    }
                }
            }
            below = l.top;
        }
        for cell in out.chunks_mut(species) {
            let s: f64 = cell.iter().sum();
            cell.iter_mut().for_each(|p| *p /= s);
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inflows_validate_with_clear_reasons() {
        let ok = MixInflow::from_ron("Uniform([0.2, 0.3, 0.5])", "i", 3).unwrap();
        assert_eq!(ok.masses().len(), 3);
        let third = MixInflow::from_ron(
            "Uniform([0.3333333333, 0.3333333333, 0.3333333334])",
            "i",
            3,
        );
        assert!(third.is_ok());
        let e = |t: &str| MixInflow::from_ron(t, "i.ron", 3).unwrap_err().to_string();
        assert!(e("Uniform([0.2, 0.3])").contains("2 concentrations given for 3 species"));
        assert!(e("Uniform([0.2, 0.3, 0.6])").contains("sum to 1.1"));
        assert!(e("Uniform([-0.1, 0.6, 0.5])").contains("concentration 0 is -0.1"));
        assert!(e("Layers([])").contains("no layers"));
        assert!(e("Layers([(top: 0.5, phi: [1, 0, 0])])").contains("not at the surface"));
        assert!(
            e("Layers([(top: 0.5, phi: [1, 0, 0]), (top: 0.4, phi: [0, 0, 1])])")
                .contains("layer 1: top = 0.4 must lie in (0.5, 1]")
        );
        assert!(e("Layers([(top: 1.0, phi: [1, 0, 0], colour: 2)])").starts_with("i.ron:1:"));
        assert!(e("Graded(0.5)").starts_with("i.ron:1:"));
    }

    #[test]
    fn cell_averages_keep_the_masses_and_sum_to_one() {
        let inflow = MixInflow::from_ron(
            "Layers([(top: 0.31, phi: [0.1, 0.2, 0.7]), (top: 0.77, phi: [0.5, 0.5, 0.0]), (top: 1.0, phi: [0, 0, 1])])",
            "i",
            3,
        )
        .unwrap();
        let grid = Grid::uniform(13).unwrap();
        let c = inflow.cell_averages(&grid, 3).unwrap();
        let masses = inflow.masses();
        for k in 0..3 {
            let m: f64 = (0..13).map(|i| c[i * 3 + k] * grid.widths()[i]).sum();
            assert!((m - masses[k]).abs() < 1e-15, "{k}: {m} {}", masses[k]);
        }
        for cell in c.chunks(3) {
            assert!((cell.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        }
    }
}
