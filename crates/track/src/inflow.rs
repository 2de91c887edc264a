//! Inflow profiles projected onto the nodes of F_delta, keeping the mass exactly.
//!
//! Every inflow (segflux-generic's [`Inflow`]) becomes piecewise-constant layers first:
//! homogeneous (5.1) and graded (6.1) directly, `Layers` and piecewise-constant tables as
//! given, a `Formula` or a linear `Table` as its cell averages on N cells of width 1/N
//! ([`Inflow::cell_averages`]: 5-point Gauss-Legendre per cell for a formula, exact for a
//! table). A layer whose value v lies
//! between two nodes k/N < v < (k+1)/N is then split into a lower part at k/N and an upper
//! part at (k+1)/N, of thicknesses (1 - theta) and theta times the layer's with
//! theta = N v - k: the projected data have exactly the inflow's mass (to rounding), and
//! differ from the inflow by at most 1/N in value on each layer.

use segflux_generic::{Inflow, Interpolation, VelocityProfile};

use crate::error::{Error, Result};

/// A layer of node-valued data: `psi_lo..psi_hi` at node `k`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodeLayer {
    /// Lower edge.
    pub psi_lo: f64,
    /// Upper edge.
    pub psi_hi: f64,
    /// Node index of the value.
    pub k: u32,
}

/// Read an inflow file (RON, or a CSV table read with `velocity` and `interpolation`, see
/// [`Inflow::from_file`]); errors name the file ([`file_error`]).
pub fn read_inflow(
    path: &str,
    velocity: Option<&VelocityProfile>,
    interpolation: Interpolation,
) -> Result<Inflow> {
    Inflow::from_file(path, velocity, interpolation).map_err(|e| file_error(path, e))
}

/// The error of reading the inflow file `path`: an invalid profile as [`Error::Inflow`] of
/// the field `inflow` with the path (and the line, for a CSV table: `line 3: ...`), any
/// other error (the file cannot be read, is not UTF-8, ...) as it is.
pub fn file_error(path: &str, e: segflux_generic::Error) -> Error {
    match e {
        segflux_generic::Error::BadInflow {
            reason,
            source_name,
        } => {
            // A CSV table names the line as `path:LINE`.
            let line = source_name
                .strip_prefix(path)
                .and_then(|r| r.strip_prefix(':'));
            Error::Inflow {
                field: "inflow".into(),
                path: Some(path.to_string()),
                message: match line {
                    Some(l) => format!("line {l}: {reason}"),
                    None => reason,
                },
            }
        }
        // Unreadable, not a regular file, too large: still a fault of the inflow input.
        other => Error::Inflow {
            field: "inflow".into(),
            path: Some(path.to_string()),
            message: other.to_string(),
        },
    }
}

/// The input an inflow is given by, as the field of its messages: `phi0`, `psi_a`,
/// `layers`, `formula`, or `inflow` for a table.
pub fn inflow_field(inflow: &Inflow) -> &'static str {
    match inflow {
        Inflow::Homogeneous { .. } => "phi0",
        Inflow::Graded { .. } => "psi_a",
        Inflow::Layers(_) => "layers",
        Inflow::Formula(_) => "formula",
        _ => "inflow",
    }
}

/// The inflow as layers `(psi_lo, psi_hi, phi)`, from the base up; an invalid inflow is
/// [`Error::Inflow`] naming its field ([`inflow_field`]).
pub fn inflow_layers(inflow: &Inflow, n: u32) -> Result<Vec<(f64, f64, f64)>> {
    let field = inflow_field(inflow);
    let bad = |e: segflux_generic::Error| Error::Inflow {
        field: field.to_string(),
        path: None,
        message: match e {
            segflux_generic::Error::BadInflow { reason, .. } => reason,
            other => other.to_string(),
        },
    };
    inflow.validate(field).map_err(bad)?;
    Ok(match inflow {
        Inflow::Homogeneous { phi0 } => vec![(0.0, 1.0, *phi0)],
        Inflow::Graded { psi_a } => vec![(0.0, *psi_a, 0.0), (*psi_a, 1.0, 1.0)],
        Inflow::Layers(layers) => {
            let mut below = 0.0;
            layers
                .iter()
                .map(|l| {
                    let r = (below, l.top, l.phi);
                    below = l.top;
                    r
                })
                .collect()
        }
        // A piecewise-constant table is a list of layers: each sample holds up to the next.
        Inflow::Table(t) if t.interpolation() == Interpolation::Constant => t
            .psi()
            .windows(2)
            .zip(t.phi())
            .map(|(w, &phi)| (w[0], w[1], phi))
            .collect(),
        _ => {
            let e: Vec<f64> = (0..=n).map(|i| f64::from(i) / f64::from(n)).collect();
            let avg = inflow.cell_averages(&e).map_err(bad)?;
            avg.iter()
                .enumerate()
                .map(|(i, &v)| (e[i], e[i + 1], v))
                .collect()
        }
    })
}

/// Project layers onto the nodes k / n, mass-exactly (see the module docs); empty layers
/// are dropped and neighbours with the same node merged.
pub fn project(layers: &[(f64, f64, f64)], n: u32) -> Vec<NodeLayer> {
    let mut out: Vec<NodeLayer> = Vec::with_capacity(2 * layers.len());
    let mut push = |lo: f64, hi: f64, k: u32| {
        if hi <= lo {
            return;
        }
        match out.last_mut() {
            Some(last) if last.k == k => last.psi_hi = hi,
            _ => out.push(NodeLayer {
                psi_lo: lo,
                psi_hi: hi,
                k,
            }),
        }
    };
    for &(lo, hi, v) in layers {
        let x = v.clamp(0.0, 1.0) * n as f64;
        let k = (x.floor() as u32).min(n);
        let theta = x - k as f64;
        if theta <= 0.0 || k == n {
            push(lo, hi, k);
        } else {
            let cut = lo + (1.0 - theta) * (hi - lo);
            push(lo, cut, k);
            push(cut, hi, k + 1);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn projection_keeps_the_mass_and_stays_within_one_node() {
        let layers = [(0.0, 0.3, 0.123), (0.3, 0.7, 0.5), (0.7, 1.0, 0.987654)];
        for n in [10, 64, 1000] {
            let p = project(&layers, n);
            let mass: f64 = p
                .iter()
                .map(|l| (l.psi_hi - l.psi_lo) * l.k as f64 / n as f64)
                .sum();
            let want: f64 = layers.iter().map(|(a, b, v)| (b - a) * v).sum();
            assert!((mass - want).abs() < 1e-15, "{mass} {want}");
            for l in &p {
                let (a, b, v) = layers
                    .iter()
                    .find(|(a, b, _)| l.psi_lo >= *a - 1e-15 && l.psi_hi <= *b + 1e-15)
                    .unwrap();
                assert!(a <= b && (l.k as f64 / n as f64 - v).abs() < 1.0 / n as f64);
            }
        }
    }
}
