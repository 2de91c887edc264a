//! Comparison with the exact non-diffuse solutions of segflux-generic (sections 5 and 6).

use segflux_generic::{Field, Flux, Law};

use crate::error::Result;
use crate::grid::{gauss_average, Grid};

/// Exact cell averages of an exact solution at station `xi`: each cell is split at the
/// breakpoints of the exact profile (shocks, semi-shocks, fan edges), constant pieces are
/// integrated exactly and fan pieces by 5-point Gauss-Legendre.
pub fn exact_cell_averages<S: Field, F: Flux + ?Sized>(
    sol: &S,
    flux: &F,
    grid: &Grid,
    xi: f64,
) -> Result<Vec<f64>> {
    let profile = sol.profile_at(flux, xi)?;
    let e = grid.psi_edges();
    let mut out = Vec::with_capacity(grid.cells());
    let mut k = 0; // first piece that can overlap the current cell
    for i in 0..grid.cells() {
        let (lo, hi) = (e[i], e[i + 1]);
        while k + 1 < profile.pieces.len() && profile.pieces[k].psi_hi <= lo {
            k += 1;
        }
        let mut sum = 0.0;
        for piece in &profile.pieces[k..] {
            if piece.psi_lo >= hi {
                break;
            }
            let (a, b) = (lo.max(piece.psi_lo), hi.min(piece.psi_hi));
            if b <= a {
                continue;
            }
            sum += match piece.law {
                Law::Constant { phi } => phi * (b - a),
                ref law => {
                    let mut err = None;
                    let avg = gauss_average(a, b, |psi| match sol.eval_law(flux, law, xi, psi) {
                        Ok(v) => v,
                        Err(e) => {
                            err.get_or_insert(e);
                            0.0
                        }
                    });
                    if let Some(e) = err {
                        return Err(e.into());
                    }
                    avg * (b - a)
                }
            };
        }
        out.push(sum / (hi - lo));
    }
    Ok(out)
}

/// L1 distance in psi, at station `xi`, between cell averages `phi` and the exact
/// solution's cell averages on the same grid: sum of w_i |phi_i - exact_i|.
pub fn l1_error<S: Field, F: Flux + ?Sized>(
    sol: &S,
    flux: &F,
    grid: &Grid,
    xi: f64,
    phi: &[f64],
) -> Result<f64> {
    let exact = exact_cell_averages(sol, flux, grid, xi)?;
    Ok(grid.l1_distance(phi, &exact))
}
