//! Inflow profiles phi(0, psi), the one vocabulary of every engine that marches from an
//! inflow (finite volumes, front tracking, fits, the command line and Python): homogeneous
//! (5.1), normally graded (6.1), a list of layers, a formula in psi, or a table of measured
//! values.
//!
//! As a RON file (`--inflow FILE`), one of
//! ```ron
//! Homogeneous(phi0: 0.5)
//! Graded(psi_a: 0.5)
//! Layers([(top: 0.3, phi: 1.0), (top: 0.7, phi: 0.2), (top: 1.0, phi: 0.0)])
//! Formula("0.5 + 0.4 * cos(pi * psi)")
//! ```
//! and as a CSV file (`--inflow FILE.csv`), a table with columns `psi,phi` (or `z,phi`,
//! mapped to psi through a velocity profile, (4.2)), ascending, covering [0, 1]:
//! ```text
//! psi,phi
//! 0.0,0.9
//! 0.5,0.6
//! 1.0,0.1
//! ```
//! interpolated piecewise constant (each value holds up to the next sample) or linear.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::expr::{parse, Tape};
use crate::velocity::VelocityProfile;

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

/// How a table of samples is read between the samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Interpolation {
    /// Each sample's value holds from its psi up to the next sample.
    Constant,
    /// Linear between neighbouring samples.
    #[default]
    Linear,
}

impl Interpolation {
    /// The name on the command line and in JSON.
    pub fn as_str(self) -> &'static str {
        match self {
            Interpolation::Constant => "constant",
            Interpolation::Linear => "linear",
        }
    }
}

/// A validated table phi(psi): ascending samples from psi = 0 to psi = 1, values in [0, 1].
/// Built only by [`Table::new`] (or by deserialising, which calls it), so every table in
/// the program has passed the checks.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "TableSpec", into = "TableSpec")]
pub struct Table {
    psi: Vec<f64>,
    phi: Vec<f64>,
    interpolation: Interpolation,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct TableSpec {
    psi: Vec<f64>,
    phi: Vec<f64>,
    #[serde(default)]
    interpolation: Interpolation,
}

impl TryFrom<TableSpec> for Table {
    type Error = Error;
    fn try_from(s: TableSpec) -> Result<Table> {
        Table::new(s.psi, s.phi, s.interpolation, "table")
    }
}

impl From<Table> for TableSpec {
    fn from(t: Table) -> TableSpec {
        TableSpec {
            psi: t.psi,
            phi: t.phi,
            interpolation: t.interpolation,
        }
    }
}

/// Largest distance of a table's first and last sample from the walls psi = 0 and 1
/// accepted as rounding (a z column mapped through a velocity profile lands within a few
/// ulps of them); the ends are then set to exactly 0 and 1.
pub const TABLE_END_SLACK: f64 = 1e-12;
/// Largest excursion of a formula inflow outside [0, 1] accepted as rounding (e.g.
/// `0.5 + 0.5 cos(pi psi)` at psi = 1 gives ~1e-17 below zero); values in the excursion
/// are clamped. Anything further out is an error.
const FORMULA_BOUND_SLACK: f64 = 1e-12;

impl Table {
    /// A table from samples; `source_name` is used in messages. The psi must ascend
    /// strictly from 0 to 1 (ends within `TABLE_END_SLACK` are snapped), the phi lie in
    /// [0, 1], and there must be at least two samples.
    pub fn new(
        mut psi: Vec<f64>,
        phi: Vec<f64>,
        interpolation: Interpolation,
        source_name: &str,
    ) -> Result<Table> {
        let bad = |reason: String| Error::BadInflow {
            source_name: source_name.to_string(),
            reason,
        };
        if psi.len() != phi.len() {
            return Err(bad(format!(
                "{} psi values but {} phi values",
                psi.len(),
                phi.len()
            )));
        }
        if psi.len() < 2 {
            return Err(bad(format!(
                "a table needs at least two samples (from psi = 0 to psi = 1), not {}",
                psi.len()
            )));
        }
        for (i, (&p, &v)) in psi.iter().zip(&phi).enumerate() {
            if !p.is_finite() {
                return Err(bad(format!("sample {}: psi = {p} is not finite", i + 1)));
            }
            if !(0.0..=1.0).contains(&v) {
                return Err(bad(format!(
                    "sample {} (psi = {p}): phi = {v} must lie in [0, 1]",
                    i + 1
                )));
            }
        }
        for (i, w) in psi.windows(2).enumerate() {
            if w[1] <= w[0] {
                return Err(bad(format!(
                    "psi must ascend: sample {} has psi = {} after {}",
                    i + 2,
                    w[1],
                    w[0]
                )));
            }
        }
        let n = psi.len();
        if psi[0].abs() > TABLE_END_SLACK || (psi[n - 1] - 1.0).abs() > TABLE_END_SLACK {
            return Err(bad(format!(
                "the table must cover the depth from psi = 0 to psi = 1; it runs from {} to {}",
                psi[0],
                psi[n - 1]
            )));
        }
        psi[0] = 0.0;
        psi[n - 1] = 1.0;
        Ok(Table {
            psi,
            phi,
            interpolation,
        })
    }

    /// Read a table from CSV text: a header naming the columns `psi,phi` or `z,phi` (in
    /// any order, other columns ignored), then one sample per line; blank lines and lines
    /// starting with `#` are skipped. A `z` column needs `velocity` to map it to psi.
    pub fn from_csv(
        text: &str,
        source_name: &str,
        velocity: Option<&VelocityProfile>,
        interpolation: Interpolation,
    ) -> Result<Table> {
        let bad = |line: usize, reason: String| Error::BadInflow {
            source_name: format!("{source_name}:{line}"),
            reason,
        };
        let mut lines = crate::input::strip_bom(text)
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
        let (hline, header) = lines.next().ok_or_else(|| {
            bad(
                1,
                "empty file: expected a header `psi,phi` or `z,phi`".into(),
            )
        })?;
        let names: Vec<&str> = header.split(',').map(str::trim).collect();
        let col = |name: &str| names.iter().position(|n| *n == name);
        let phi_col = col("phi")
            .ok_or_else(|| bad(hline, format!("no `phi` column in the header `{header}`")))?;
        let (depth_col, physical) = match (col("psi"), col("z")) {
            (Some(c), None) => (c, false),
            (None, Some(c)) => (c, true),
            (Some(_), Some(_)) => {
                return Err(bad(
                    hline,
                    "both `psi` and `z` columns: give one depth coordinate".into(),
                ))
            }
            (None, None) => {
                return Err(bad(
                    hline,
                    format!("no `psi` or `z` column in the header `{header}`"),
                ))
            }
        };
        if physical && velocity.is_none() {
            return Err(bad(
                hline,
                "a `z` column needs a velocity profile to map z to psi".into(),
            ));
        }
        let (mut psi, mut phi) = (Vec::new(), Vec::new());
        for (line, l) in lines {
            let cells: Vec<&str> = l.split(',').map(str::trim).collect();
            if cells.len() != names.len() {
                return Err(bad(
                    line,
                    format!(
                        "{} fields, but the header has {} columns",
                        cells.len(),
                        names.len()
                    ),
                ));
            }
            let num = |c: usize| -> Result<f64> {
                cells[c].parse::<f64>().map_err(|_| {
                    bad(
                        line,
                        format!("column `{}`: `{}` is not a number", names[c], cells[c]),
                    )
                })
            };
            let depth = num(depth_col)?;
            psi.push(match velocity {
                Some(v) if physical => {
                    if !(0.0..=1.0).contains(&depth) {
                        return Err(bad(line, format!("z = {depth} must lie in [0, 1]")));
                    }
                    v.psi(depth)
                }
                _ => depth,
            });
            phi.push(num(phi_col)?);
        }
        Table::new(psi, phi, interpolation, source_name)
    }

    /// A table from samples at heights `z` in [0, 1] (physical coordinates), mapped to psi
    /// through `velocity` by (4.2), then checked as [`Table::new`] checks.
    ///
    /// # Errors
    /// [`Error::BadInflow`] for a height outside [0, 1] or a table [`Table::new`] refuses.
    pub fn from_heights(
        z: &[f64],
        phi: Vec<f64>,
        velocity: &VelocityProfile,
        interpolation: Interpolation,
        source_name: &str,
    ) -> Result<Table> {
        let psi = z
            .iter()
            .enumerate()
            .map(|(i, &z)| {
                if (0.0..=1.0).contains(&z) {
                    Ok(velocity.psi(z))
                } else {
                    Err(Error::BadInflow {
                        source_name: source_name.to_string(),
                        reason: format!("sample {}: z = {z} must lie in [0, 1]", i + 1),
                    })
                }
            })
            .collect::<Result<Vec<f64>>>()?;
        Table::new(psi, phi, interpolation, source_name)
    }

    /// The sample positions in psi, ascending from 0 to 1.
    pub fn psi(&self) -> &[f64] {
        &self.psi
    }
    /// The sample values.
    pub fn phi(&self) -> &[f64] {
        &self.phi
    }
    /// How the table is read between samples.
    pub fn interpolation(&self) -> Interpolation {
        self.interpolation
    }

    /// The integral of the interpolant over [a, b] (0 <= a <= b <= 1), exact.
    fn integral(&self, a: f64, b: f64) -> f64 {
        let (p, v) = (&self.psi, &self.phi);
        let mut k = p.partition_point(|&x| x <= a).saturating_sub(1);
        let mut sum = 0.0;
        while k + 1 < p.len() && p[k] < b {
            let (lo, hi) = (a.max(p[k]), b.min(p[k + 1]));
            if hi > lo {
                sum += match self.interpolation {
                    Interpolation::Constant => v[k] * (hi - lo),
                    Interpolation::Linear => {
                        let slope = (v[k + 1] - v[k]) / (p[k + 1] - p[k]);
                        let at = |x: f64| v[k] + slope * (x - p[k]);
                        0.5 * (at(lo) + at(hi)) * (hi - lo)
                    }
                };
            }
            k += 1;
        }
        sum
    }
}

/// An inflow profile phi(0, psi); see the [module documentation](self) for the file forms.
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
    /// [`crate::expr`]).
    Formula(String),
    /// A table of samples phi(psi), e.g. a measured profile.
    Table(Table),
}

impl Inflow {
    /// Read an inflow from RON text; `source_name` is used in messages.
    pub fn from_ron(text: &str, source_name: &str) -> Result<Self> {
        let inflow: Inflow =
            ron::from_str(crate::input::strip_bom(text)).map_err(|e| Error::BadInflow {
                source_name: source_name.to_string(),
                reason: format!(
                    "line {}, column {}: {}",
                    e.span.start.line, e.span.start.col, e.code
                ),
            })?;
        inflow.validate(source_name)?;
        Ok(inflow)
    }

    /// Read an inflow file through the hardened reader ([`crate::input::read_text_file`]):
    /// a `.csv` file is a table (`velocity` maps a `z` column, `interpolation` reads between
    /// samples), anything else RON.
    pub fn from_file(
        path: &str,
        velocity: Option<&VelocityProfile>,
        interpolation: Interpolation,
    ) -> Result<Self> {
        let text = crate::input::read_text_file(path)?;
        if path.to_ascii_lowercase().ends_with(".csv") {
            Ok(Inflow::Table(Table::from_csv(
                &text,
                path,
                velocity,
                interpolation,
            )?))
        } else {
            Self::from_ron(&text, path)
        }
    }

    /// Check the profile: concentrations in [0, 1], layers ascending and ending at 1, the
    /// formula parses in `psi` (its values are checked where it is averaged).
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
            // Checked when it was built.
            Inflow::Table(_) => {}
        }
        Ok(())
    }

    /// Cell averages of the profile on the cells between consecutive `edges` (ascending
    /// from 0 to 1): exact for the piecewise-constant and tabulated profiles, 5-point
    /// Gauss-Legendre per cell for a formula.
    pub fn cell_averages(&self, edges: &[f64]) -> Result<Vec<f64>> {
        self.validate("inflow")?;
        let n = edges.len().saturating_sub(1);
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
            Inflow::Table(t) => {
                return Ok(edges
                    .windows(2)
                    .map(|w| (t.integral(w[0], w[1]) / (w[1] - w[0])).clamp(0.0, 1.0))
                    .collect())
            }
            Inflow::Formula(text) => {
                let tape = compile_formula(text)?;
                let mut out = Vec::with_capacity(n);
                for w in edges.windows(2) {
                    let mut worst: Option<(f64, f64)> = None;
                    let avg = gauss_average(w[0], w[1], |psi| {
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
                            source_name: format!("formula `{}`", crate::expr::excerpt(text, 1).0),
                            reason: format!("phi({psi}) = {v} is not a concentration in [0, 1]"),
                        });
                    }
                    out.push(avg);
                }
                return Ok(out);
            }
        };
        // Exact averages of a piecewise-constant profile: overlap lengths.
        let e = edges;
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
        for (o, w) in out.iter_mut().zip(e.windows(2)) {
            *o = (*o / (w[1] - w[0])).clamp(0.0, 1.0);
        }
        Ok(out)
    }

    /// The depth integral of phi over psi in [0, 1]; `None` for a formula (its integral is
    /// not known in closed form).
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
            Inflow::Table(t) => Some(t.integral(0.0, 1.0)),
            Inflow::Formula(_) => None,
        }
    }
}

fn compile_formula(text: &str) -> Result<Tape> {
    let e = parse(text, &["psi"]).map_err(|e| {
        let (excerpt, caret) = crate::expr::excerpt(text, e.column);
        Error::InflowFormula {
            excerpt,
            column: e.column,
            message: e.message.clone(),
            caret,
        }
    })?;
    Tape::compile(&[e], "psi").map_err(|e| Error::BadInflow {
        source_name: format!("formula `{}`", crate::expr::excerpt(text, 1).0),
        reason: e.to_string(),
    })
}

/// 5-point Gauss-Legendre average of f over [lo, hi] (exact for polynomials of degree 9).
pub fn gauss_average(lo: f64, hi: f64, mut f: impl FnMut(f64) -> f64) -> f64 {
    const X: [f64; 5] = [
        0.0,
        -0.538_469_310_105_683_1,
        0.538_469_310_105_683_1,
        -0.906_179_845_938_664,
        0.906_179_845_938_664,
    ];
    const W: [f64; 5] = [
        0.568_888_888_888_888_9,
        0.478_628_670_499_366_47,
        0.478_628_670_499_366_47,
        0.236_926_885_056_189_08,
        0.236_926_885_056_189_08,
    ];
    let (m, h) = (0.5 * (lo + hi), 0.5 * (hi - lo));
    0.5 * X.iter().zip(W).map(|(x, w)| w * f(m + h * x)).sum::<f64>()
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_table_of_heights_is_the_table_of_their_mapped_depths() {
        let v = VelocityProfile::Bagnold;
        let z = [0.0, 0.3, 0.8, 1.0];
        let phi = vec![0.9, 0.6, 0.2, 0.1];
        let t = Table::from_heights(&z, phi.clone(), &v, Interpolation::Constant, "t").unwrap();
        let psi: Vec<f64> = z.iter().map(|&z| v.psi(z)).collect();
        assert_eq!(
            t,
            Table::new(psi, phi.clone(), Interpolation::Constant, "t").unwrap()
        );
        let e = Table::from_heights(&[0.0, 1.2], vec![0.5, 0.5], &v, Interpolation::Linear, "t");
        assert!(e
            .unwrap_err()
            .to_string()
            .contains("sample 2: z = 1.2 must lie in [0, 1]"));
    }

    use super::*;

    fn uniform(n: usize) -> Vec<f64> {
        (0..=n).map(|i| i as f64 / n as f64).collect()
    }

    /// Mass of cell averages on a uniform grid.
    fn mass(avg: &[f64]) -> f64 {
        avg.iter().sum::<f64>() / avg.len() as f64
    }

    #[test]
    fn cell_averages_conserve_the_inflow_mass() {
        let e = uniform(7);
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
            Inflow::Table(
                Table::new(
                    vec![0.0, 0.3, 0.55, 1.0],
                    vec![0.9, 0.2, 0.7, 0.1],
                    Interpolation::Linear,
                    "t",
                )
                .unwrap(),
            ),
            Inflow::Table(
                Table::new(
                    vec![0.0, 0.3, 0.55, 1.0],
                    vec![0.9, 0.2, 0.7, 0.1],
                    Interpolation::Constant,
                    "t",
                )
                .unwrap(),
            ),
        ] {
            let avg = inflow.cell_averages(&e).unwrap();
            let m = mass(&avg);
            assert!(
                (m - inflow.mass().unwrap()).abs() < 1e-15,
                "{inflow:?}: {m}"
            );
        }
        let f = Inflow::Formula("0.5 + 0.5 * cos(pi * psi)".into());
        let avg = f.cell_averages(&e).unwrap();
        assert!((mass(&avg) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn table_masses_by_hand() {
        // Linear: trapezoids 0.3 (0.9 + 0.2) / 2 + 0.25 (0.2 + 0.7) / 2 + 0.45 (0.7 + 0.1) / 2.
        let lin = Table::new(
            vec![0.0, 0.3, 0.55, 1.0],
            vec![0.9, 0.2, 0.7, 0.1],
            Interpolation::Linear,
            "t",
        )
        .unwrap();
        let want = 0.3 * 0.55 + 0.25 * 0.45 + 0.45 * 0.4;
        assert!((Inflow::Table(lin).mass().unwrap() - want).abs() < 1e-15);
        // Constant: 0.3 * 0.9 + 0.25 * 0.2 + 0.45 * 0.7 (the last sample holds nowhere).
        let con = Table::new(
            vec![0.0, 0.3, 0.55, 1.0],
            vec![0.9, 0.2, 0.7, 0.1],
            Interpolation::Constant,
            "t",
        )
        .unwrap();
        let want = 0.3 * 0.9 + 0.25 * 0.2 + 0.45 * 0.7;
        assert!((Inflow::Table(con).mass().unwrap() - want).abs() < 1e-15);
    }

    #[test]
    fn csv_tables_and_their_errors() {
        let t = Table::from_csv(
            "# measured\npsi,phi\n0,0.9\n0.5,0.6\n\n1,0.1\n",
            "m.csv",
            None,
            Interpolation::Linear,
        )
        .unwrap();
        assert_eq!(t.psi(), &[0.0, 0.5, 1.0]);
        let e = |text: &str| {
            Table::from_csv(text, "m.csv", None, Interpolation::Linear)
                .unwrap_err()
                .to_string()
        };
        assert!(e("").contains("empty file"), "{}", e(""));
        assert!(e("psi,c\n0,1\n1,0\n").contains("no `phi` column"));
        assert!(e("z,phi\n0,1\n1,0\n").contains("needs a velocity profile"));
        let m = e("psi,phi\n0,1\n0.5,x\n1,0\n");
        assert!(
            m.contains("m.csv:3") && m.contains("`x` is not a number"),
            "{m}"
        );
        let m = e("psi,phi\n0,1\n0.5,1.5\n1,0\n");
        assert!(m.contains("phi = 1.5 must lie in [0, 1]"), "{m}");
        let m = e("psi,phi\n0,1\n0.6,0.5\n0.4,0.5\n1,0\n");
        assert!(m.contains("psi must ascend"), "{m}");
        let m = e("psi,phi\n0.1,1\n1,0\n");
        assert!(m.contains("must cover the depth"), "{m}");
        let m = e("psi,phi\n0,1,3\n1,0\n");
        assert!(m.contains("3 fields"), "{m}");
        // z through a velocity profile: plug flow maps z to psi = z.
        let plug = VelocityProfile::parse("plug").unwrap();
        let t = Table::from_csv(
            "z,phi\n0,1\n0.25,0.5\n1,0\n",
            "z.csv",
            Some(&plug),
            Interpolation::Constant,
        )
        .unwrap();
        assert!((t.psi()[1] - 0.25).abs() < 1e-15);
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
            .cell_averages(&uniform(4))
            .unwrap_err();
        assert!(err.to_string().contains("not a concentration"), "{err}");
        let err = Inflow::from_ron("Formula(\"psi + \")", "t").unwrap_err();
        assert!(matches!(err, Error::InflowFormula { .. }), "{err}");
        let err = Inflow::from_ron("Homogenous(phi0: 0.5)", "t").unwrap_err();
        assert!(matches!(err, Error::BadInflow { .. }), "{err}");
        // A table in RON is validated as it is read.
        let err = Inflow::from_ron("Table((psi: [0.0, 0.5], phi: [1.0, 0.0]))", "t").unwrap_err();
        assert!(err.to_string().contains("must cover the depth"), "{err}");
        let t = Inflow::from_ron(
            "Table((psi: [0.0, 1.0], phi: [1.0, 0.0], interpolation: constant))",
            "t",
        )
        .unwrap();
        assert_eq!(t.mass(), Some(1.0));
    }

    #[test]
    fn files_go_through_the_hardened_reader() {
        for path in ["/dev/zero", "/dev/null", "/tmp"] {
            let e = Inflow::from_file(path, None, Interpolation::Linear).unwrap_err();
            assert!(matches!(e, Error::NotARegularFile { .. }), "{path}: {e}");
        }
    }
}
