//! What the homogeneous and graded checks share: phi(xi, psi) over a grid, and the wave
//! paths point by point.

use segflux_generic::solution::WaveName;
use segflux_generic::Wave;

use crate::check::{Checks, Quantity};
use crate::ODE_TOL;

/// phi_at over an n x n grid with irrational offsets (no grid point on a wave), each value
/// held to `tol`.
pub(crate) fn compare_field<G: Fn(f64, f64) -> (Option<f64>, Option<f64>)>(
    ck: &mut Checks,
    quantity: Quantity,
    at: &str,
    n: usize,
    xi_end: f64,
    tol: f64,
    eval: G,
) {
    let chk = ck.get(quantity);
    for i in 0..n {
        let xi = xi_end * (i as f64 + 0.5 * std::f64::consts::FRAC_1_SQRT_2) / n as f64;
        for j in 0..n {
            let psi = (j as f64 + 0.5 * std::f64::consts::FRAC_1_SQRT_2 + 0.1) / (n as f64 + 0.2);
            let (g, c) = eval(xi, psi);
            let label = format!("{at} at ({xi:.6}, {psi:.6})");
            match (g, c) {
                (Some(a), Some(b)) => chk.num_tol(&label, a, b, tol),
                _ => chk.opt(&label, g, c),
            }
        }
    }
}

/// Whether the wave list is that of the graded problem, whose integrated waves are held to
/// [`ODE_TOL`]; the homogeneous problem's waves are all algebraic.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Problem {
    Homogeneous,
    Graded,
}

/// The same waves, in the same order, of the same kind, point by point: the check's
/// tolerance for algebraic waves, [`ODE_TOL`] for the waves the graded engine integrates
/// (DE, and the lens shocks EF, GH, HF) and for AC, which ends at G on DE in the pinched
/// structure.
pub(crate) fn compare_waves(
    ck: &mut Checks,
    quantity: Quantity,
    problem: Problem,
    at: &str,
    gw: &[Wave],
    cw: &[Wave],
) {
    let tol = quantity.tolerance();
    let names = |w: &[Wave]| w.iter().map(|w| w.name.clone()).collect::<Vec<_>>();
    ck.get(quantity)
        .same(&format!("{at} wave list"), names(gw), names(cw));
    let pinched = gw.iter().any(|w| w.is(WaveName::GH));
    for (a, b) in gw.iter().zip(cw) {
        if a.name != b.name || a.path.len() != b.path.len() {
            ck.get(quantity).fail(
                &format!("{at} {}", a.name),
                format!("{} points vs {}", a.path.len(), b.path.len()),
            );
            continue;
        }
        ck.get(quantity)
            .same(&format!("{at} {} kind", a.name), a.kind, b.kind);
        let integrated = [WaveName::DE, WaveName::EF, WaveName::GH, WaveName::HF]
            .into_iter()
            .any(|n| a.is(n))
            || (pinched && a.is(WaveName::AC));
        let t = if integrated && problem == Problem::Graded {
            ODE_TOL
        } else {
            tol
        };
        let chk = ck.get(quantity);
        for (k, (p, q)) in a.path.iter().zip(&b.path).enumerate() {
            chk.num_tol(&format!("{at} {}[{k}] xi", a.name), p.xi, q.xi, t);
            chk.num_tol(&format!("{at} {}[{k}] psi", a.name), p.psi, q.psi, t);
        }
    }
}
