//! Inflow profiles phi(0, psi): homogeneous (5.1), normally graded (6.1), a list of layers,
//! or a formula in psi.

use segflux_generic::expr::{parse, Tape};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::grid::{gauss_average, Grid};

/// One layer of a layered inflow: concentration `phi` from the top of the layer below (or
/// the base) up to `top`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Layer {
    /// Upper edge of the layer in psi, in (0, 1]; the last layer must end at 1.
    pub top: f64,
    /// Small-particle concentration in the layer, in [0, 1].
    pub phi: f64,
}

/// An inflow profile phi(0, psi).
///
/// As a RON file (`--inflow FILE`), one of
/// ```ron
/// Homogeneous(phi0: 0.5)
/// Graded(psi_a: 0.5)
/// Layers([(top: 0.3, phi: 1.0), (top: 0.7, phi: 0.2), (top: 1.0, phi: 0.0)])
/// Formula("0.5 + 0.4 * cos(pi * psi)")
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum Inflow {
    /// Homogeneous inflow phi = phi0 through the depth, (5.1).
    Homogeneous {
        /// The concentration.
        phi0: f64,
    },
    /// Normally graded inflow, (6.1): phi = 0 below psi_A (large particles at the base),
    /// phi = 1 above (fines on top).
    Graded {
        /// Height of the interface in psi.
        psi_a: f64,
    },
    /// Piecewise-constant layers, from the base up.
    Layers(Vec<Layer>),
    /// A formula in `psi` with values in [0, 1] (the expression language of
    /// `segflux_generic::expr`).
    Formula(String),
}

/// Largest excursion of a formula inflow outside [0, 1] accepted as rounding (e.g.
/// `0.5 + 0.5 cos(pi psi)` at psi = 1 gives ~1e-17 below zero); values in the excursion
/// are clamped. Anything further out is an error.
const FORMULA_BOUND_SLACK: f64 = 1e-12;

impl Inflow {
    /// Read an inflow from RON text; `source_name` is used in messages.
    pub fn from_ron(text: &str, source_name: &str) -> Result<Self> {
        let inflow: Inflow = ron::from_str(text).map_err(|e| Error::BadInflow {
            source_name: source_name.to_string(),
            reason: format!(
                "line {}, column {}: {}",
                e.span.start.line, e.span.start.col, e.code
            ),
        })?;
        inflow.validate(source_name)?;
        Ok(inflow)
    }

    /// Read an inflow from a RON file.
    pub fn from_file(path: &str) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
            path: path.to_string(),
            message: e.to_string(),
        })?;
        Self::from_ron(&text, path)
    }

    /// Check the profile: concentrations in [0, 1], layers ascending and ending at 1, the
    /// formula parses in `psi`.
    pub fn validate(&self, source_name: &str) -> Result<()> {
        let bad = |reason: String| Error::BadInflow {
            source_name: source_name.to_string(),
            reason,
        };
        match self {
            Inflow::Homogeneous { phi0 } => {
                if !(0.0..=1.0).contains(phi0) {
                    return Err(bad(format!("phi0 = {phi0} must lie in [0, 1]")));
                }
            }
            Inflow::Graded { psi_a } => {
                if !(0.0..=1.0).contains(psi_a) {
                    return Err(bad(format!("psi_A = {psi_a} must lie in [0, 1]")));
                }
            }
            Inflow::Layers(layers) => {
                if layers.is_empty() {
                    return Err(bad("no layers".into()));
                }
                let mut below = 0.0;
                for (i, l) in layers.iter().enumerate() {
                    if !(l.top > below && l.top <= 1.0) {
                        return Err(bad(format!(
                            "layer {i}: top = {} must lie in ({below}, 1] (layers ascend from \
                             the base)",
                            l.top
                        )));
                    }
                    if !(0.0..=1.0).contains(&l.phi) {
                        return Err(bad(format!(
                            "layer {i}: phi = {} must lie in [0, 1]",
                            l.phi
                        )));
                    }
                    below = l.top;
                }
                #[allow(clippy::float_cmp)] // the last layer must end exactly at the surface
                if below != 1.0 {
                    return Err(bad(format!(
                        "the last layer ends at psi = {below}, not at the surface psi = 1"
                    )));
                }
            }
            Inflow::Formula(text) => {
                compile_formula(text)?;
            }
        }
        Ok(())
    }

    /// Cell averages of the profile on `grid` (exact for the piecewise-constant profiles,
    /// 5-point Gauss-Legendre per cell for a formula).
    pub fn cell_averages(&self, grid: &Grid) -> Result<Vec<f64>> {
        self.validate("inflow")?;
        let e = grid.psi_edges();
        let n = grid.cells();
        let layers: Vec<Layer> = match self {
            Inflow::Homogeneous { phi0 } => vec![Layer {
                top: 1.0,
                phi: *phi0,
            }],
            Inflow::Graded { psi_a } => vec![
                Layer {
                    top: *psi_a,
                    phi: 0.0,
                },
                Layer { top: 1.0, phi: 1.0 },
            ],
            Inflow::Layers(l) => l.clone(),
            Inflow::Formula(text) => {
                let tape = compile_formula(text)?;
                let mut out = Vec::with_capacity(n);
                for i in 0..n {
                    let mut worst: Option<(f64, f64)> = None;
                    let avg = gauss_average(e[i], e[i + 1], |psi| {
                        let v = tape.eval1(psi);
                        if !(v.is_finite()
                            && (-FORMULA_BOUND_SLACK..=1.0 + FORMULA_BOUND_SLACK).contains(&v))
                        {
                            worst.get_or_insert((psi, v));
                        }
                        v.clamp(0.0, 1.0)
                    });
                    if let Some((psi, v)) = worst {
                        return Err(Error::BadInflow {
                            source_name: format!("formula `{text}`"),
                            reason: format!("phi({psi}) = {v} is not a concentration in [0, 1]"),
                        });
                    }
                    out.push(avg);
                }
                return Ok(out);
            }
        };
        // Exact averages of a piecewise-constant profile: overlap lengths.
        let mut out = vec![0.0; n];
        let mut below = 0.0;
        for l in &layers {
            let (lo, hi) = (below, l.top);
            if hi > lo {
                let first = e.partition_point(|&x| x <= lo).saturating_sub(1);
                for i in first..n {
                    if e[i] >= hi {
                        break;
                    }
                    let overlap = hi.min(e[i + 1]) - lo.max(e[i]);
                    if overlap > 0.0 {
                        out[i] += l.phi * overlap;
                    }
                }
            }
            below = l.top;
        }
        for (o, w) in out.iter_mut().zip(grid.widths()) {
            *o = (*o / w).clamp(0.0, 1.0);
        }
        Ok(out)
    }

    /// The depth integral of phi over psi in [0, 1].
    pub fn mass(&self) -> Option<f64> {
        match self {
            Inflow::Homogeneous { phi0 } => Some(*phi0),
            Inflow::Graded { psi_a } => Some(1.0 - psi_a),
            Inflow::Layers(l) => {
                let mut below = 0.0;
                let mut m = 0.0;
                for layer in l {
                    m += layer.phi * (layer.top - below);
                    below = layer.top;
                }
                Some(m)
            }
            Inflow::Formula(_) => None,
        }
    }
}

fn compile_formula(text: &str) -> Result<Tape> {
    let e = parse(text, &["psi"]).map_err(|e| Error::Formula {
        what: "inflow phi(psi)".into(),
        formula: text.to_string(),
        column: e.column,
        message: e.message.clone(),
        caret: format!("{}^", " ".repeat(e.column.saturating_sub(1))),
    })?;
    Tape::compile(&[e], "psi").map_err(|e| Error::BadInflow {
        source_name: format!("formula `{text}`"),
        reason: e.to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cell_averages_conserve_the_inflow_mass() {
        let g = Grid::uniform(7).unwrap();
        for inflow in [
            Inflow::Homogeneous { phi0: 0.3 },
            Inflow::Graded { psi_a: 0.4 },
            Inflow::Layers(vec![
                Layer {
                    top: 0.25,
                    phi: 1.0,
                },
                Layer { top: 0.5, phi: 0.1 },
                Layer { top: 1.0, phi: 0.6 },
            ]),
        ] {
            let avg = inflow.cell_averages(&g).unwrap();
            let m = g.integrate(&avg);
            assert!(
                (m - inflow.mass().unwrap()).abs() < 1e-15,
                "{inflow:?}: {m}"
            );
        }
        let f = Inflow::Formula("0.5 + 0.5 * cos(pi * psi)".into());
        let avg = f.cell_averages(&g).unwrap();
        assert!((g.integrate(&avg) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn ron_files_and_bad_profiles() {
        let l =
            Inflow::from_ron("Layers([(top: 0.5, phi: 1.0), (top: 1.0, phi: 0.0)])", "t").unwrap();
        assert_eq!(l.mass(), Some(0.5));
        let err = Inflow::from_ron("Layers([(top: 0.5, phi: 1.5), (top: 1.0, phi: 0.0)])", "t")
            .unwrap_err();
        assert!(err.to_string().contains("phi = 1.5"), "{err}");
        let err = Inflow::from_ron("Layers([(top: 0.5, phi: 1.0)])", "t").unwrap_err();
        assert!(err.to_string().contains("not at the surface"), "{err}");
        let err = Inflow::from_ron("Formula(\"2 * psi\")", "t")
            .unwrap()
            .cell_averages(&Grid::uniform(4).unwrap())
            .unwrap_err();
        assert!(err.to_string().contains("not a concentration"), "{err}");
        let err = Inflow::from_ron("Formula(\"psi + \")", "t").unwrap_err();
        assert!(matches!(err, Error::Formula { .. }), "{err}");
        let err = Inflow::from_ron("Homogenous(phi0: 0.5)", "t").unwrap_err();
        assert!(matches!(err, Error::BadInflow { .. }), "{err}");
    }
}
