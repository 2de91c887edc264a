//! The grid across the depth: cells in the mapped coordinate psi (4.2), optionally uniform
//! in the physical depth z through a velocity profile.

use crate::error::{Error, Result};

/// Fewest cells: the second-order reconstruction needs an interior neighbour on each side.
pub const MIN_CELLS: usize = 3;
/// Most cells: 10^7 cells already take ~0.5 GB of work arrays and hours to march.
pub const MAX_CELLS: usize = 10_000_000;

/// Cells across the depth, from the base (psi = z = 0) to the surface (psi = z = 1).
///
/// In mapped coordinates (plug flow, or any flow solved in (xi, psi)) z = psi. With a
/// velocity profile u(z), the cells are uniform in z and their edges in psi are
/// psi(z) = integral of u from 0 to z, (4.2): the cell width in psi is the volume flux
/// through the cell, so the marching law (4.3) stays exactly conservative and no division
/// by u appears anywhere (u(0) = 0, as for Bagnold flow, only makes the base cell thin in
/// psi). The diffusive flux D dphi/dz uses distances in z, since in mapped coordinates
/// (2.18) reads d(phi)/d(xi) + d(-S_r F)/d(psi) = d(D dphi/dz)/d(psi).
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    psi_edges: Vec<f64>,
    z_edges: Vec<f64>,
    widths: Vec<f64>,
    psi_centres: Vec<f64>,
    z_centres: Vec<f64>,
}

fn check_cells(cells: usize) -> Result<()> {
    if (MIN_CELLS..=MAX_CELLS).contains(&cells) {
        Ok(())
    } else {
        Err(Error::InvalidParameter {
            name: "cells".into(),
            value: cells as f64,
            requirement: format!("it must lie in [{MIN_CELLS}, {MAX_CELLS}]"),
        })
    }
}

/// The centres (i + 1/2) / n of n equal cells on [0, 1], each one correctly rounded
/// division, so that they print as the grid's own numbers (0.49125, not the
/// 0.49124999999999996 of the midpoint of two rounded edges).
fn uniform_centres(n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| (2 * i + 1) as f64 / (2 * n) as f64)
        .collect()
}

impl Grid {
    /// `cells` equal cells in psi (and z = psi).
    pub fn uniform(cells: usize) -> Result<Self> {
        check_cells(cells)?;
        let edges: Vec<f64> = (0..=cells).map(|i| i as f64 / cells as f64).collect();
        let mut g = Self::from_edges(edges.clone(), edges)?;
        g.psi_centres = uniform_centres(cells);
        g.z_centres = g.psi_centres.clone();
        Ok(g)
    }

    /// `cells` equal cells in z, mapped to psi by the stream function `psi_of_z`
    /// (psi(z) = integral of u from 0 to z, scaled so that psi(1) = 1), (4.2).
    pub fn physical(cells: usize, psi_of_z: impl Fn(f64) -> f64) -> Result<Self> {
        check_cells(cells)?;
        let z: Vec<f64> = (0..=cells).map(|i| i as f64 / cells as f64).collect();
        let p0 = psi_of_z(0.0);
        let p1 = psi_of_z(1.0);
        if !(p0.is_finite() && p1.is_finite() && p1 > p0) {
            return Err(Error::InvalidParameter {
                name: "psi(1) - psi(0)".into(),
                value: p1 - p0,
                requirement: "the stream function must increase from the base to the surface"
                    .into(),
            });
        }
        let psi: Vec<f64> = z.iter().map(|&z| (psi_of_z(z) - p0) / (p1 - p0)).collect();
        Self::from_edges(psi, z)
    }

    /// `cells` equal cells in psi (mapped coordinates, (4.2)), placed in the depth through
    /// the inverse stream function `z_of_psi` (z(psi) for the velocity profile u(z)).
    ///
    /// This is the grid to march a velocity profile on. The segregation part of (4.3) does
    /// not see u at all in (xi, psi), so it is marched exactly as for plug flow, with the
    /// CFL step of uniform psi cells; u enters only through the diffusive flux
    /// D dphi/dz = D u dphi/dpsi, evaluated with the z distance between the cells'
    /// centres, z(psi_i+1) - z(psi_i). Cells uniform in z ([`Grid::physical`]) instead make
    /// the base cell ~h^2 thin in psi where u(0) = 0 (Bagnold flow), and that one cell sets
    /// a CFL step ~cells/3 times smaller.
    pub fn mapped(cells: usize, z_of_psi: impl Fn(f64) -> f64) -> Result<Self> {
        check_cells(cells)?;
        let psi: Vec<f64> = (0..=cells).map(|i| i as f64 / cells as f64).collect();
        let mut z: Vec<f64> = psi.iter().map(|&p| z_of_psi(p)).collect();
        // The ends are the base and the surface whatever the inverse's rounding.
        z[0] = 0.0;
        z[cells] = 1.0;
        let mut g = Self::from_edges(psi, z)?;
        g.psi_centres = uniform_centres(cells);
        // A cell average in psi is the value at the cell's psi centre to second order,
        // which sits at z(psi centre) in the depth (not midway between the z edges: the
        // map is far from linear where u is small).
        let zc: Vec<f64> = g.psi_centres.iter().map(|&p| z_of_psi(p)).collect();
        if let Some(bad) = zc
            .iter()
            .enumerate()
            .position(|(i, &c)| !(c > g.z_edges[i] && c < g.z_edges[i + 1]))
        {
            return Err(Error::InvalidParameter {
                name: format!("z of cell centre {bad}"),
                value: zc[bad],
                requirement: "the inverse stream function must increase strictly".into(),
            });
        }
        g.z_centres = zc;
        Ok(g)
    }

    /// Cells with the given edges in psi and z (both ascending from 0 to 1).
    pub fn from_edges(psi_edges: Vec<f64>, z_edges: Vec<f64>) -> Result<Self> {
        let n = psi_edges.len().saturating_sub(1);
        check_cells(n)?;
        if z_edges.len() != psi_edges.len() {
            return Err(Error::InvalidParameter {
                name: "z edges".into(),
                value: z_edges.len() as f64,
                requirement: format!("there must be {} of them, as many as psi edges", n + 1),
            });
        }
        for (name, e) in [("psi", &psi_edges), ("z", &z_edges)] {
            let ends_ok = e[0].abs() < f64::EPSILON && (e[n] - 1.0).abs() < f64::EPSILON;
            let increasing = e.windows(2).all(|w| w[1] > w[0]);
            if !(ends_ok && increasing) {
                let bad = e
                    .windows(2)
                    .position(|w| w[1] <= w[0] || !w[1].is_finite())
                    .unwrap_or(0);
                return Err(Error::InvalidParameter {
                    name: format!("{name} edge {bad}"),
                    value: e[bad],
                    requirement: format!(
                        "{name} edges must increase strictly from 0 to 1 (a velocity profile \
                         that vanishes on a whole cell gives an empty cell)"
                    ),
                });
            }
        }
        let widths = psi_edges.windows(2).map(|w| w[1] - w[0]).collect();
        let psi_centres = psi_edges.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect();
        let z_centres = z_edges.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect();
        Ok(Grid {
            psi_edges,
            z_edges,
            widths,
            psi_centres,
            z_centres,
        })
    }

    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.widths.len()
    }
    /// Cell edges in psi, `cells + 1` values from 0 to 1.
    pub fn psi_edges(&self) -> &[f64] {
        &self.psi_edges
    }
    /// Cell edges in z.
    pub fn z_edges(&self) -> &[f64] {
        &self.z_edges
    }
    /// Cell widths in psi (the volume flux through each cell).
    pub fn widths(&self) -> &[f64] {
        &self.widths
    }
    /// Cell centres in psi.
    pub fn psi_centres(&self) -> &[f64] {
        &self.psi_centres
    }
    /// Cell centres in z.
    pub fn z_centres(&self) -> &[f64] {
        &self.z_centres
    }
    /// The narrowest cell in psi (it sets the CFL step).
    pub fn min_width(&self) -> f64 {
        self.widths.iter().copied().fold(f64::INFINITY, f64::min)
    }
    /// The depth integral of a cell-average field, sum of phi_i times the width in psi:
    /// the mass in mapped coordinates, the same at every xi.
    pub fn integrate(&self, phi: &[f64]) -> f64 {
        self.widths.iter().zip(phi).map(|(w, p)| w * p).sum()
    }
    /// L1 distance in psi between two cell-average fields.
    pub fn l1_distance(&self, a: &[f64], b: &[f64]) -> f64 {
        self.widths
            .iter()
            .zip(a.iter().zip(b))
            .map(|(w, (x, y))| w * (x - y).abs())
            .sum()
    }
}

/// 5-point Gauss-Legendre nodes and weights on [0, 1], for cell averages of smooth data.
pub(crate) const GAUSS5: [(f64, f64); 5] = [
    (0.046_910_077_030_668_004, 0.118_463_442_528_094_54),
    (0.230_765_344_947_158_45, 0.239_314_335_249_683_23),
    (0.5, 0.284_444_444_444_444_45),
    (0.769_234_655_052_841_6, 0.239_314_335_249_683_23),
    (0.953_089_922_969_332, 0.118_463_442_528_094_54),
];

/// The average of `f` over [lo, hi] by 5-point Gauss-Legendre.
pub(crate) fn gauss_average(lo: f64, hi: f64, mut f: impl FnMut(f64) -> f64) -> f64 {
    GAUSS5.iter().map(|&(x, w)| w * f(lo + (hi - lo) * x)).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_and_physical_grids() {
        let g = Grid::uniform(10).unwrap();
        assert!((g.integrate(&[1.0; 10]) - 1.0).abs() < 1e-15);
        // Linear shear u = 2z: psi = z^2; the base cell is thin in psi.
        let p = Grid::physical(10, |z| z * z).unwrap();
        assert!((p.widths()[0] - 0.01).abs() < 1e-15);
        assert!((p.z_centres()[0] - 0.05).abs() < 1e-15);
        assert!(matches!(
            Grid::uniform(2),
            Err(Error::InvalidParameter { .. })
        ));
        // A stream function that is flat over a cell gives an empty cell: an error.
        assert!(Grid::physical(10, |z: f64| (z - 0.5).max(0.0)).is_err());
        assert!((gauss_average(0.0, 2.0, |x| x * x) - 4.0 / 3.0).abs() < 1e-14);
        // Mapped: uniform in psi, z = sqrt(psi) for psi = z^2; centres at z(psi centre).
        let m = Grid::mapped(10, f64::sqrt).unwrap();
        assert!((m.widths()[0] - 0.1).abs() < 1e-15);
        assert!((m.z_edges()[1] - 0.1f64.sqrt()).abs() < 1e-15);
        assert!((m.z_centres()[0] - 0.05f64.sqrt()).abs() < 1e-15);
        assert!(Grid::mapped(10, |p: f64| p.min(0.5)).is_err());
    }
}
