//! The N-species march: finite volumes across the depth, steps in xi.
//!
//! Semi-discrete form in mapped coordinates, cell i of width w_i in psi, every species k:
//!
//! ```text
//! w_i d phi_{k,i} / d xi = -(G_{k,i+1/2} - G_{k,i-1/2}) + (J_{k,i+1/2} - J_{k,i-1/2}),
//! G = S_r [ s_R Phi_k(U_L) - s_L Phi_k(U_R) + s_L s_R (phi_k(U_R) - phi_k(U_L)) ] / (s_R - s_L),
//! G = J = 0 at the base and the surface (no-flux walls),
//! ```
//!
//! the HLL flux (Harten, Lax & van Leer 1983): it needs no eigenvectors and no Riemann
//! solver, so it is robust where the system is non-strictly hyperbolic (umbilic and
//! coincidence points, the simplex's edges) and stays defined where it is elliptic. Its
//! wave-speed bounds are in the manner of Einfeldt's HLLE (Einfeldt 1988, SIAM J. Numer.
//! Anal. 25, 294-318), widened by the species velocities:
//!
//! ```text
//! s_L = min(0, lambda_min(U_L), lambda_min(Jbar), min_{k present in U_L} h_k(U_L)),
//! s_R = max(0, lambda_max(U_R), lambda_max(Jbar), max_{k present in U_R} h_k(U_R)),
//! ```
//!
//! lambda the eigenvalues of the reduced Jacobian (closed form for N <= 4, faer's beyond;
//! a complex pair of modulus r counts as [-r, r]), Jbar the mean Jacobian of the
//! chord from U_L to U_R (Roe's speed for N = 2), and h_k the species velocities
//! (Phi_k = phi_k h_k) of the species present (phi_k > 0). The slowest speed of the state
//! below and the fastest of the state above, with the chord's, decide whether the jump
//! spreads: a stable interface between two pure phases (smaller species below) has
//! s_L = 0, so G = Phi(U_L) = 0 and it stays exactly sharp, like the exact stationary
//! shock, even where the pure phase above carries a transverse wave (pure medium: the
//! coarse would rise through it), which a single dissipation coefficient (local
//! Lax-Friedrichs) cannot tell apart, leaking species across the interface for ever; an
//! unstable interface (larger species below) has lambda_min(U_L) < 0 < lambda_max(U_R)
//! and opens into its fan.
//!
//! # Positivity, the sum and the masses
//! Write the flux as G_k = S_r (alpha_k phi_k(U_L) - beta_k phi_k(U_R)) with, for
//! t = s_R / (s_R - s_L),
//!
//! ```text
//! alpha_k = t h_k(U_L) + (1 - t) s_R,     beta_k = -t s_L - (1 - t) h_k(U_R),
//! ```
//!
//! both >= 0 where the species is present (s_L <= h_k(U_L), s_R >= h_k(U_R)).
//!
//! **Claim.** If dxi S_r D_i <= w_i in every cell, with D_i the cell's positivity coefficient
//! below, every stage maps compositions (phi_k >= 0, sum 1) to compositions and conserves
//! each species' mass.
//!
//! **Proof.** First order, lambda_i = dxi S_r / w_i:
//!
//! ```text
//! phi_k^new = phi_{k,i} (1 - lambda_i (alpha_{k,i+1/2} + beta_{k,i-1/2}))
//!           + lambda_i beta_{k,i+1/2} phi_{k,i+1} + lambda_i alpha_{k,i-1/2} phi_{k,i-1},
//! ```
//!
//! a sum of non-negative terms for D_i = max over the species present in cell i of
//! alpha_{k,i+1/2} + beta_{k,i-1/2} (alpha of the surface and beta of the base are 0: no
//! wall flux); a species absent from a neighbour contributes nothing. Second order: the
//! interface values are phi_i -+ (slope) w / 2, so phi_i is their mean, and the update is
//! the mean of two first-order updates with 2 lambda_i on the states (U_{i-1}^+, U_i^-,
//! U_i^+) and (U_i^-, U_i^+, U_{i+1}^-), with a virtual local Lax-Friedrichs flux between
//! U_i^- and U_i^+ (it cancels) whose coefficient a_v bounds |h_k| of the species present
//! in either: D_i = 2 max over the species of (a_v + h_k(U_i^-)) / 2 + beta_{k,i-1/2} and
//! (a_v - h_k(U_i^+)) / 2 + alpha_{k,i+1/2}, the limiter keeping every reconstructed value
//! non-negative. SSP-RK2 is a convex combination of such stages. The sum: the HLL fluxes of one
//! interface sum over k to (s_R sum_k Phi_k(U_L) - s_L sum_k Phi_k(U_R)) / (s_R - s_L)
//! plus a multiple of sum_k phi_k(U_R) - sum_k phi_k(U_L); sum_k Phi_k = 0 identically
//! (every pair flux enters once with each sign) and the reconstruction keeps
//! sum_k phi_k = 1 (below), so the fluxes sum to zero and the cell sums stay 1. The
//! masses: the update is in flux form, so sum_i w_i phi_{k,i} changes only by the wall
//! fluxes, which are zero. QED.
//!
//! In floating point all three hold to rounding: [`MixStats`] records the largest
//! |sum_k phi_k - 1|, the mass drift, and the smallest concentration; a value below
//! -[`NEGATIVE_ROUNDING`] is reported as [`Error::PositivityLost`] (it would be a defect).
//!
//! # The reconstruction keeps the sum
//! Limiting each species on its own does not keep sum_k phi_k = 1 at the interfaces (a
//! limiter is not linear), and then the HLL fluxes no longer sum to zero. Here every
//! species gets the central slope c_k = (back_k + fwd_k) / 2, which sums to zero over k,
//! scaled by one factor theta_i for all species: theta_i = min over k of theta_k, where
//! theta_k c_k is the limiter's slope for species k ([`Limiter`] of segflux-fv: minmod, van
//! Leer or MC, each |slope| <= |c_k| with the sign of c_k) and keeps its interface values
//! between the neighbouring averages. Each species' slope is then within its own TVD
//! bound, and the slopes still sum to zero. The price: a cell where any species has a
//! local extremum gets no slope for any species.
//!
//! # Steps
//! The step is the CFL number times the largest step allowed by both the positivity
//! coefficients (dxi S_r D_i <= w_i) and the waves (dxi S_r max |s| <= w_min, w_min / 2 at
//! second order: no wave bound crosses more than a cell, whether or not the species it
//! would carry are present yet), from the state at the start of the step. At second order
//! the stage state has its own bound; if the step breaks it, the step is repeated with the
//! smaller step (counted in [`MixStats::retries`]).
//!
//! # Diffusion
//! With D_r > 0 every Euler stage is an IMEX step, explicit in G and backward Euler in J,
//! one tridiagonal solve per species with the matrix of segflux-fv
//! ([`segflux_fv::diffusion::solve_diffusion`]): its rows sum to w, so the species' sum
//! stays 1, and its solution is >= 0 for a right-hand side >= 0.
//!
//! # Elliptic states
//! Every state the march reaches is classified, cell by cell ([`crate::speeds()`]): at the
//! start of each step, from the Jacobians the step computes anyway when the laws are
//! constant (the Jacobian is then linear in phi, and a cell average is the mean of its
//! reconstructed values), and at the inflow and at every station landed on. The first
//! cell with complex wave speeds is recorded ([`EllipticEvent`]); with
//! [`EllipticPolicy::Refuse`] the march stops there with [`Error::Elliptic`], with
//! [`EllipticPolicy::Proceed`] (only allowed with D_r > 0, which regularises the problem)
//! it continues and counts the steps in which some cell was elliptic.

// Stencil loops read neighbours i - 1 and i + 1 of several arrays: index form is clearer.
#![allow(clippy::needless_range_loop)]

use segflux_fv::diffusion::solve_diffusion;
use segflux_fv::{Grid, Limiter, Order};
use serde::{Deserialize, Serialize};

use crate::error::{composition_text, non_negative, positive, Error, Result};
use crate::inflow::MixInflow;
use crate::mixture::Mixture;
use crate::observables::{centres_of_mass, final_layers, Observables, PurityTracker};
use crate::speeds::{classify, Class, REPEATED_RTOL_2X2};

/// Default CFL number, a fraction of the positivity limit (the margin covers the rounding
/// of a_max; 0.9 costs 10% more steps than the limit), as in segflux-fv.
pub const DEFAULT_CFL: f64 = 0.9;
/// Default limit on the steps of one run.
pub const DEFAULT_MAX_STEPS: usize = 10_000_000;
/// A concentration in [-NEGATIVE_ROUNDING, 0) after a stage is rounding and set to 0: an
/// update's rounding error is a few ulps of its largest term, and every term is a
/// concentration or a flux of size at most ~1 times the rates (so at most ~1e-15 for
/// rates of order 1); 1e-13 leaves a factor 100. Below it, positivity is lost for real.
pub const NEGATIVE_ROUNDING: f64 = 1e-13;
/// Concentrations below this are set to zero after every stage: ahead of a front into a
/// pure phase the upwind scheme leaves values decaying geometrically, and once subnormal
/// (< 2.2e-308) every operation on them costs ~100 cycles (segflux-fv measured 10-30 times
/// slower runs). 1e-280 changes a mass by at most cells x 1e-280.
pub const FLUSH_BELOW: f64 = 1e-280;
/// The step never uses a speed below this fraction of the mixture's speed scale (the
/// largest a(U) over a coarse lattice of the simplex): a pure state, or a state where all
/// species are at rest, has a_max = 0 and would allow an unbounded step, which a later
/// stage (or the diffusion) could not follow. 1e-3 costs nothing where the state moves.
pub const SPEED_FLOOR_FRACTION: f64 = 1e-3;
/// Lattice divisions for the speed scale (see [`SPEED_FLOOR_FRACTION`]).
const SPEED_SCALE_DIVISIONS: usize = 8;
/// A last step shorter than this fraction of the full step is merged into the previous one.
const LAST_STEP_MERGE: f64 = 1e-9;
/// Smallest jump |phi(R) - phi(L)| for which the two-species chord speed is Roe's quotient
/// (Phi(R) - Phi(L)) / (phi(R) - phi(L)): the flux difference carries a rounding error of
/// ~1e-16 of the flux, so across a jump of 1e-300 (ahead of a front, where the upwind scheme
/// leaves geometrically decaying values) the quotient is noise of size 1e284 and collapsed
/// the step; below 1e-10 the mean of the two states' derivatives is used, which differs from
/// the quotient by O(jump) and carries no such error.
const ROE_MIN_JUMP: f64 = 1e-10;
/// Mass samples kept along xi by [`simulate`] (besides the stations).
pub const MASS_SAMPLES: usize = 64;
/// Largest number of times one step is repeated with a smaller step before giving up: the
/// second stage's speed exceeds the first's by a bounded factor for a Lipschitz flux, and
/// each repeat uses the larger of the two, so two repeats suffice in practice.
const MAX_RETRIES: usize = 8;

/// Called after every step with the station, the state (cell-major) and the masses.
type Recorder<'r> = dyn FnMut(f64, &[f64], &[f64]) + 'r;

/// What the march does on meeting complex wave speeds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum EllipticPolicy {
    /// Stop with [`Error::Elliptic`] (the default).
    Refuse,
    /// Record the first event and continue: allowed only with D_r > 0.
    Proceed,
}

/// Solver settings.
#[derive(Debug, Clone)]
pub struct MixConfig {
    /// Segregation number S_r > 0, (2.19a).
    pub sr: f64,
    /// Diffusive-remixing number D_r >= 0, (2.19b), the same for every species.
    pub dr: f64,
    /// First or second order.
    pub order: Order,
    /// Limiter of the second-order reconstruction (applied as one factor for all species).
    pub limiter: Limiter,
    /// Step as a fraction of the positivity limit, in (0, 1].
    pub cfl: f64,
    /// Largest number of steps of one run.
    pub max_steps: usize,
    /// What to do on complex wave speeds.
    pub elliptic: EllipticPolicy,
}

impl MixConfig {
    /// First order, no diffusion, van Leer, the default CFL; refuse elliptic states.
    pub fn new(sr: f64) -> Self {
        MixConfig {
            sr,
            dr: 0.0,
            order: Order::First,
            limiter: Limiter::VanLeer,
            cfl: DEFAULT_CFL,
            max_steps: DEFAULT_MAX_STEPS,
            elliptic: EllipticPolicy::Refuse,
        }
    }
    /// With an order.
    pub fn order(mut self, order: Order) -> Self {
        self.order = order;
        self
    }
    /// With a limiter.
    pub fn limiter(mut self, l: Limiter) -> Self {
        self.limiter = l;
        self
    }
    /// With a diffusivity D_r.
    pub fn dr(mut self, dr: f64) -> Self {
        self.dr = dr;
        self
    }
    /// With a CFL number.
    pub fn cfl(mut self, cfl: f64) -> Self {
        self.cfl = cfl;
        self
    }
    /// With an elliptic policy.
    pub fn elliptic(mut self, p: EllipticPolicy) -> Self {
        self.elliptic = p;
        self
    }
}

/// Where and when the march first met complex wave speeds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EllipticEvent {
    /// Station.
    pub xi: f64,
    /// Cell centre in psi.
    pub psi: f64,
    /// Cell index from the base.
    pub cell: usize,
    /// The composition.
    pub composition: Vec<f64>,
    /// Largest |imaginary part| of the wave speeds d psi / d xi (times S_r).
    pub imaginary: f64,
}

/// What a run did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MixStats {
    /// Steps taken.
    pub steps: usize,
    /// Steps repeated with a smaller step (second order, see the module docs).
    pub retries: usize,
    /// Smallest and largest step (the last step of a segment may be shorter).
    pub step_range: (f64, f64),
    /// Mass of each species at the inflow.
    pub mass_inflow: Vec<f64>,
    /// Mass of each species now.
    pub mass: Vec<f64>,
    /// Largest change of any species' mass from its inflow value over the run (the total
    /// mass is 1 in mapped coordinates, so this is also relative to it).
    pub mass_drift: f64,
    /// Largest |sum_k phi_k - 1| over the cells and the steps.
    pub sum_error: f64,
    /// Smallest concentration seen (after the rounding flush of [`NEGATIVE_ROUNDING`]).
    pub phi_min: f64,
    /// Values in [-NEGATIVE_ROUNDING, 0) set to zero.
    pub negative_flushes: usize,
    /// Most negative value flushed (0 if none).
    pub most_negative: f64,
    /// Steps after which some cell was elliptic (with [`EllipticPolicy::Proceed`]).
    pub elliptic_steps: usize,
}

/// Work arrays, allocated once.
struct Work {
    s1: Vec<f64>,
    s2: Vec<f64>,
    /// Interface fluxes, (cells + 1) x N.
    iface: Vec<f64>,
    /// Fluxes and speeds at the cell states (first order) or the reconstructed states
    /// (second order: bottom then top of each cell).
    fst: Vec<f64>,
    ast: Vec<Bounds>,
    /// Species velocities at the states, 2 cells x N.
    hst: Vec<f64>,
    /// Reduced Jacobians at the states, 2 cells x (N - 1)^2.
    jst: Vec<f64>,
    /// A chord's mean Jacobian, (N - 1)^2.
    mean: Vec<f64>,
    /// Scratch of length N for a chord's evaluations.
    chord_grad: Vec<f64>,
    /// The HLL flux as alpha_k phi_k(L) - beta_k phi_k(R) at each interface, (cells + 1) x N.
    alpha: Vec<f64>,
    beta: Vec<f64>,
    /// Reconstructed states: bottom and top of each cell, cells x N each.
    bottom: Vec<f64>,
    top: Vec<f64>,
    /// The state on a chord (the interface coefficients' Jacobian).
    mid_state: Vec<f64>,
    /// Scratch of one evaluation.
    vel: Vec<f64>,
    jac: Vec<f64>,
    red: Vec<f64>,
    grad: Vec<f64>,
    /// Diffusion: coefficients, one species' column, scratch.
    acoef: Vec<f64>,
    col: Vec<f64>,
    scratch: Vec<f64>,
}

/// What the interface coefficients need of one state: bounds on its wave speeds (the
/// eigenvalues of the reduced Jacobian; for a complex pair the interval [-|z|, |z|]) and the
/// extreme velocities h_k of the species present (phi_k > 0).
#[derive(Debug, Clone, Copy, Default)]
struct Bounds {
    lmin: f64,
    lmax: f64,
    hmin: f64,
    hmax: f64,
}

/// Bounds on the real parts of the eigenvalues of the m x m matrix `j`: exact for m <= 2
/// (for a complex pair of modulus r: [-r, r]); for m >= 3 the eigenvalues (closed form for
/// m = 3, faer's beyond: real parts, or [-r, r] with r the largest modulus if any is
/// complex), or Gershgorin's discs by rows
/// and by columns if faer fails (every eigenvalue lies in the union of the discs of either
/// kind). Gershgorin alone is too loose: at a pure phase it gives lambda_min < 0 where
/// every wave speed is >= 0, and the stable interfaces it borders would leak for ever.
#[inline]
fn eig_bounds(j: &[f64], m: usize) -> (f64, f64) {
    match m {
        1 => (j[0], j[0]),
        2 => {
            let (a, b, c, d) = (j[0], j[1], j[2], j[3]);
            let mean = 0.5 * (a + d);
            let half = 0.5 * (a - d);
            let disc = half * half + b * c;
            if disc >= 0.0 {
                let r = disc.sqrt();
                (mean - r, mean + r)
            } else {
                let r = (mean * mean - disc).sqrt();
                (-r, r)
            }
        }
        _ => {
            let ev = if m == 3 {
                Ok(crate::speeds::eigenvalues_3x3(j).to_vec())
            } else {
                faer::Mat::<f64>::from_fn(m, m, |r, c| j[r * m + c]).eigenvalues()
            };
            if let Ok(ev) = ev {
                if ev.iter().all(|z| z.re.is_finite() && z.im.is_finite()) {
                    let complex = ev.iter().any(|z| z.im != 0.0);
                    if complex {
                        let r = ev.iter().map(|z| z.norm()).fold(0.0, f64::max);
                        return (-r, r);
                    }
                    return ev
                        .iter()
                        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), z| {
                            (lo.min(z.re), hi.max(z.re))
                        });
                }
            }
            let (mut lo_r, mut hi_r) = (f64::INFINITY, f64::NEG_INFINITY);
            let (mut lo_c, mut hi_c) = (f64::INFINITY, f64::NEG_INFINITY);
            for i in 0..m {
                let (mut rr, mut rc) = (0.0, 0.0);
                for k in 0..m {
                    if k != i {
                        rr += j[i * m + k].abs();
                        rc += j[k * m + i].abs();
                    }
                }
                let d = j[i * m + i];
                lo_r = lo_r.min(d - rr);
                hi_r = hi_r.max(d + rr);
                lo_c = lo_c.min(d - rc);
                hi_c = hi_c.max(d + rc);
            }
            (lo_r.max(lo_c), hi_r.min(hi_c))
        }
    }
}

/// The marching solver; see the [module documentation](self).
pub struct MixSolver<'a> {
    mix: &'a Mixture,
    grid: Grid,
    cfg: MixConfig,
    n: usize,
    phi: Vec<f64>,
    xi: f64,
    stats: MixStats,
    work: Work,
    /// Mid-points of the cells in psi (the reconstruction's centres).
    mid: Vec<f64>,
    speed_floor: f64,
    elliptic: Option<EllipticEvent>,
    /// Every pair law is a constant: the Jacobian is linear in phi, and the mean Jacobian
    /// of a chord is the Jacobian at its midpoint.
    linear_jacobian: bool,
    /// The step count at which the state was last classified (each state once).
    checked_at: Option<usize>,
    /// The smallest cell width in psi.
    w_min: f64,
}

impl<'a> MixSolver<'a> {
    /// Set up the march from the inflow at xi = 0 (checked against the elliptic policy).
    pub fn new(mix: &'a Mixture, grid: Grid, inflow: &MixInflow, cfg: MixConfig) -> Result<Self> {
        positive("S_r", cfg.sr)?;
        non_negative("D_r", cfg.dr)?;
        if !(cfg.cfl > 0.0 && cfg.cfl <= 1.0) {
            return Err(Error::InvalidParameter {
                name: "cfl".into(),
                value: cfg.cfl,
                requirement: "it must lie in (0, 1] (a fraction of the positivity limit)".into(),
            });
        }
        if cfg.elliptic == EllipticPolicy::Proceed && cfg.dr <= 0.0 {
            return Err(Error::InvalidParameter {
                name: "D_r".into(),
                value: cfg.dr,
                requirement: "marching through elliptic states (policy Proceed) needs D_r > 0: without diffusion the problem is ill-posed there".into(),
            });
        }
        let n = mix.len();
        let cells = grid.cells();
        let phi = inflow.cell_averages(&grid, n)?;
        let mass = masses(&grid, &phi, n);
        let e = grid.psi_edges();
        let mid: Vec<f64> = (0..cells).map(|i| 0.5 * (e[i] + e[i + 1])).collect();
        let v = |len: usize| vec![0.0; len];
        let work = Work {
            s1: v(cells * n),
            s2: v(cells * n),
            iface: v((cells + 1) * n),
            fst: v(2 * cells * n),
            ast: vec![Bounds::default(); 2 * cells],
            hst: v(2 * cells * n),
            jst: v(2 * cells * (n - 1) * (n - 1)),
            mean: v((n - 1) * (n - 1)),
            chord_grad: v(n),
            alpha: v((cells + 1) * n),
            beta: v((cells + 1) * n),
            mid_state: v(n),
            bottom: v(cells * n),
            top: v(cells * n),
            vel: v(n),
            jac: v(n * n),
            red: v((n - 1) * (n - 1)),
            grad: v(n),
            acoef: v(cells),
            col: v(cells),
            scratch: v(cells),
        };
        let phi_min = phi.iter().copied().fold(f64::INFINITY, f64::min);
        let sum_error = phi
            .chunks(n)
            .map(|c| (c.iter().sum::<f64>() - 1.0).abs())
            .fold(0.0, f64::max);
        let mut s = MixSolver {
            mix,
            grid,
            cfg,
            n,
            phi,
            xi: 0.0,
            stats: MixStats {
                steps: 0,
                retries: 0,
                step_range: (f64::INFINITY, 0.0),
                mass_inflow: mass.clone(),
                mass,
                mass_drift: 0.0,
                sum_error,
                phi_min,
                negative_flushes: 0,
                most_negative: 0.0,
                elliptic_steps: 0,
            },
            work,
            mid,
            speed_floor: 0.0,
            elliptic: None,
            linear_jacobian: mix.constant_rates().is_some(),
            checked_at: None,
            w_min: 0.0,
        };
        s.w_min = s.grid.min_width();
        s.speed_floor = SPEED_FLOOR_FRACTION * s.speed_scale();
        s.check_elliptic()?;
        Ok(s)
    }

    /// The largest wave speed or species velocity over a coarse lattice of the simplex
    /// (1 if that is 0: no pair segregates).
    fn speed_scale(&mut self) -> f64 {
        let n = self.n;
        let mut best = 0.0f64;
        let mut buf = vec![0.0; n];
        crate::law::for_each_lattice_point(n, SPEED_SCALE_DIVISIONS, |phi| {
            let b = self.state_at(phi, &mut buf, None);
            best = best
                .max(b.lmin.abs())
                .max(b.lmax.abs())
                .max(b.hmin.abs())
                .max(b.hmax.abs());
        });
        if best > 0.0 && best.is_finite() {
            best
        } else {
            1.0
        }
    }

    /// The fluxes at `phi` into `flux`, the reduced Jacobian into slot `slot` of
    /// `work.jst` (if any), and the state's [`Bounds`] (without S_r).
    #[inline]
    fn state_at(&mut self, phi: &[f64], flux: &mut [f64], slot: Option<usize>) -> Bounds {
        let n = self.n;
        let wk = &mut self.work;
        self.mix
            .eval_into(phi, flux, &mut wk.vel, Some(&mut wk.jac), &mut wk.grad);
        let m = n - 1;
        for i in 0..m {
            for j in 0..m {
                wk.red[i * m + j] = wk.jac[i * n + j] - wk.jac[i * n + m];
            }
        }
        let (lmin, lmax) = eig_bounds(&wk.red, m);
        if let Some(k) = slot {
            wk.jst[k * m * m..(k + 1) * m * m].copy_from_slice(&wk.red);
        }
        let (mut hmin, mut hmax) = (0.0f64, 0.0f64);
        for (&p, &h) in phi.iter().zip(&wk.vel) {
            if p > 0.0 {
                hmin = hmin.min(h);
                hmax = hmax.max(h);
            }
        }
        Bounds {
            lmin,
            lmax,
            hmin,
            hmax,
        }
    }

    /// Bounds on the eigenvalues of the mean Jacobian of the chord from `ul` to `ur` (the
    /// Roe speed (Phi(R) - Phi(L)) / (phi(R) - phi(L)) for two species; when the Jacobian
    /// is linear in phi (every law constant) the mean of the two states' Jacobians, slots
    /// `sl` and `sr` of `work.jst`; else the two-point Gauss mean, exact for laws linear in
    /// the concentrations).
    #[inline]
    fn chord(
        &mut self,
        ul: &[f64],
        ur: &[f64],
        fl: &[f64],
        fr: &[f64],
        slots: (usize, usize),
    ) -> (f64, f64) {
        let n = self.n;
        if n == 2 {
            let d = ur[0] - ul[0];
            if d.abs() > ROE_MIN_JUMP {
                let r = (fr[0] - fl[0]) / d;
                return (r, r);
            }
        }
        let m = n - 1;
        let mm = m * m;
        let mut mean = std::mem::take(&mut self.work.mean);
        if self.linear_jacobian || n == 2 {
            // Two species across a jump too small for Roe's quotient: the mean of the two
            // states' derivatives, which differs from it by O(jump).
            let jst = &self.work.jst;
            let (a, b) = (
                &jst[slots.0 * mm..(slots.0 + 1) * mm],
                &jst[slots.1 * mm..(slots.1 + 1) * mm],
            );
            for k in 0..mm {
                mean[k] = 0.5 * (a[k] + b[k]);
            }
        } else {
            mean.iter_mut().for_each(|v| *v = 0.0);
            let mut mid = std::mem::take(&mut self.work.mid_state);
            let mut flux = std::mem::take(&mut self.work.grad);
            let mut scratch = std::mem::take(&mut self.work.chord_grad);
            // Gauss-Legendre on [0, 1]: 1/2 -+ 1/(2 sqrt 3), weights 1/2.
            for t in [0.211_324_865_405_187_1, 0.788_675_134_594_812_9] {
                for k in 0..n {
                    mid[k] = ul[k] + t * (ur[k] - ul[k]);
                }
                let wk = &mut self.work;
                self.mix.eval_into(
                    &mid,
                    &mut flux,
                    &mut wk.vel,
                    Some(&mut wk.jac),
                    &mut scratch,
                );
                for i in 0..m {
                    for j in 0..m {
                        mean[i * m + j] += 0.5 * (wk.jac[i * n + j] - wk.jac[i * n + m]);
                    }
                }
            }
            self.work.mid_state = mid;
            self.work.grad = flux;
            self.work.chord_grad = scratch;
        }
        let bounds = eig_bounds(&mean, m);
        self.work.mean = mean;
        bounds
    }

    /// The current station.
    pub fn xi(&self) -> f64 {
        self.xi
    }
    /// Cell averages at the current station, cell-major (`phi[i * N + k]`).
    pub fn phi(&self) -> &[f64] {
        &self.phi
    }
    /// The grid.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }
    /// Run statistics so far.
    pub fn stats(&self) -> &MixStats {
        &self.stats
    }
    /// The first elliptic state met, if any.
    pub fn elliptic_event(&self) -> Option<&EllipticEvent> {
        self.elliptic.as_ref()
    }

    /// March to `xi_target` (>= the current station), calling `progress(xi)` after every
    /// step; the last step lands on `xi_target` exactly.
    pub fn advance_to(&mut self, xi_target: f64, progress: &mut dyn FnMut(f64)) -> Result<()> {
        self.advance_recording(xi_target, progress, &mut |_, _, _| {})
    }

    /// [`Self::advance_to`], also calling `record(xi, phi, masses)` after every step.
    fn advance_recording(
        &mut self,
        xi_target: f64,
        progress: &mut dyn FnMut(f64),
        record: &mut Recorder,
    ) -> Result<()> {
        if !(xi_target.is_finite() && xi_target >= self.xi) {
            return Err(Error::InvalidParameter {
                name: "xi".into(),
                value: xi_target,
                requirement: format!("it must be finite and >= the current station {}", self.xi),
            });
        }
        while self.xi < xi_target {
            if self.stats.steps >= self.cfg.max_steps {
                let step = self.stats.step_range.1.max(f64::MIN_POSITIVE);
                return Err(Error::TooManySteps {
                    xi_end: xi_target,
                    steps: ((xi_target - self.xi) / step).ceil(),
                    step,
                    cells: self.grid.cells(),
                    max_steps: self.cfg.max_steps,
                });
            }
            let remaining = xi_target - self.xi;
            let taken = self.step(remaining)?;
            self.xi = if taken >= remaining {
                xi_target
            } else {
                self.xi + taken
            };
            record(self.xi, &self.phi, &self.stats.mass);
            progress(self.xi);
        }
        // The end state (the next step would check it first).
        self.check_elliptic()
    }

    /// The positivity limit on the step for `rate` = max over cells of D_i / w_i (see
    /// [`Self::interface_fluxes`]; without S_r), never below the speed floor's.
    fn limit(&self, rate: f64) -> f64 {
        let floor = self.speed_floor / self.w_min
            * match self.cfg.order {
                Order::First => 1.0,
                _ => 2.0,
            };
        1.0 / (self.cfg.sr * rate.max(floor))
    }

    /// One step of at most `remaining`; returns the step taken.
    fn step(&mut self, remaining: f64) -> Result<f64> {
        let mut phi = std::mem::take(&mut self.phi);
        let mut s1 = std::mem::take(&mut self.work.s1);
        let mut s2 = std::mem::take(&mut self.work.s2);
        let result = self.step_inner(&mut phi, &mut s1, &mut s2, remaining);
        self.phi = phi;
        self.work.s1 = s1;
        self.work.s2 = s2;
        let dxi = result?;
        self.record(dxi)?;
        Ok(dxi)
    }

    fn step_inner(
        &mut self,
        phi: &mut [f64],
        s1: &mut [f64],
        s2: &mut [f64],
        remaining: f64,
    ) -> Result<f64> {
        let mut a = self.interface_fluxes(phi);
        // The state at the start of the step (the previous step's result).
        self.check_elliptic_of(phi, true)?;
        let mut tries = 0;
        loop {
            let full = self.cfg.cfl * self.limit(a);
            let dxi = if remaining <= full * (1.0 + LAST_STEP_MERGE) {
                remaining
            } else {
                full
            };
            if tries > 0 {
                self.interface_fluxes(phi);
            }
            self.apply(phi, s1, dxi)?;
            match self.cfg.order {
                Order::First => {
                    phi.copy_from_slice(s1);
                    return Ok(dxi);
                }
                _ => {
                    let a1 = self.interface_fluxes(s1);
                    if dxi > self.limit(a1) && tries < MAX_RETRIES {
                        // The stage state moves faster than the step allows: repeat.
                        a = a.max(a1);
                        tries += 1;
                        self.stats.retries += 1;
                        continue;
                    }
                    self.apply(s1, s2, dxi)?;
                    for (p, q) in phi.iter_mut().zip(s2.iter()) {
                        *p = 0.5 * (*p + *q);
                    }
                    return Ok(dxi);
                }
            }
        }
    }

    /// The Euler update of `src` by the interface fluxes in `work.iface` into `dst`, then
    /// diffusion and the rounding flush.
    fn apply(&mut self, src: &[f64], dst: &mut [f64], dxi: f64) -> Result<()> {
        let n = self.n;
        let w = self.grid.widths();
        let g = &self.work.iface;
        for i in 0..w.len() {
            let r = dxi / w[i];
            for k in 0..n {
                dst[i * n + k] = src[i * n + k] - r * (g[(i + 1) * n + k] - g[i * n + k]);
            }
        }
        if self.cfg.dr > 0.0 {
            self.diffuse(dst, dxi);
        }
        for (idx, p) in dst.iter_mut().enumerate() {
            if *p < FLUSH_BELOW {
                if *p < 0.0 {
                    if *p < -NEGATIVE_ROUNDING {
                        return Err(Error::PositivityLost {
                            xi: self.xi,
                            cell: idx / n,
                            species: self.mix.species()[idx % n].clone(),
                            value: *p,
                        });
                    }
                    if !p.is_finite() {
                        return Err(Error::NonFinite {
                            xi: self.xi,
                            cell: idx / n,
                        });
                    }
                    self.stats.negative_flushes += 1;
                    self.stats.most_negative = self.stats.most_negative.min(*p);
                }
                *p = 0.0;
            } else if !p.is_finite() {
                return Err(Error::NonFinite {
                    xi: self.xi,
                    cell: idx / n,
                });
            }
        }
        Ok(())
    }

    /// Backward-Euler diffusion of each species of `dst` in place.
    fn diffuse(&mut self, dst: &mut [f64], dxi: f64) {
        let n = self.n;
        let w = self.grid.widths();
        let zc = self.grid.z_centres();
        let cells = w.len();
        let wk = &mut self.work;
        for i in 0..cells - 1 {
            wk.acoef[i] = dxi * self.cfg.dr / (zc[i + 1] - zc[i]);
        }
        wk.acoef[cells - 1] = 0.0;
        for k in 0..n {
            for i in 0..cells {
                wk.col[i] = w[i] * dst[i * n + k].max(0.0);
            }
            solve_diffusion(w, &wk.acoef, &mut wk.col, &mut wk.scratch);
            for i in 0..cells {
                dst[i * n + k] = wk.col[i];
            }
        }
    }

    /// HLL fluxes of `phi` (times S_r) into `work.iface`, zero at the walls (see the module
    /// docs); returns the rate that bounds the step (without S_r): the largest of D_i / w_i,
    /// D_i the positivity coefficient of cell i (the step is positive for dxi S_r D_i <= w_i
    /// in every cell), and of the CFL rate max |s| / w_min (times 2 at second order).
    fn interface_fluxes(&mut self, phi: &[f64]) -> f64 {
        let n = self.n;
        let cells = self.grid.cells();
        let sr = self.cfg.sr;
        let mut fst = std::mem::take(&mut self.work.fst);
        let mut hst = std::mem::take(&mut self.work.hst);
        let mut ast = std::mem::take(&mut self.work.ast);
        let mut iface = std::mem::take(&mut self.work.iface);
        let mut alpha = std::mem::take(&mut self.work.alpha);
        let mut beta = std::mem::take(&mut self.work.beta);
        let mut bottom = std::mem::take(&mut self.work.bottom);
        let mut top = std::mem::take(&mut self.work.top);
        iface[..n].iter_mut().for_each(|v| *v = 0.0);
        iface[cells * n..].iter_mut().for_each(|v| *v = 0.0);
        // No flux through the walls: alpha of the surface, beta of the base are zero.
        alpha[cells * n..].iter_mut().for_each(|v| *v = 0.0);
        beta[..n].iter_mut().for_each(|v| *v = 0.0);
        let first = self.cfg.order == Order::First;
        if first {
            bottom.copy_from_slice(phi);
            top.copy_from_slice(phi);
        } else {
            self.reconstruct(phi, &mut bottom, &mut top);
        }
        // States: bottom of cell i at slot 2 i, top at 2 i + 1 (first order: both the cell
        // average, evaluated once).
        for i in 0..cells {
            let (b0, b1) = (2 * i * n, (2 * i + 1) * n);
            let bb = self.state_at(
                &bottom[i * n..(i + 1) * n],
                &mut fst[b0..b0 + n],
                Some(2 * i),
            );
            hst[b0..b0 + n].copy_from_slice(&self.work.vel);
            let bt = if first {
                fst.copy_within(b0..b0 + n, b1);
                hst.copy_within(b0..b0 + n, b1);
                let mm = (n - 1) * (n - 1);
                self.work
                    .jst
                    .copy_within(2 * i * mm..(2 * i + 1) * mm, (2 * i + 1) * mm);
                bb
            } else {
                let bt = self.state_at(
                    &top[i * n..(i + 1) * n],
                    &mut fst[b1..b1 + n],
                    Some(2 * i + 1),
                );
                hst[b1..b1 + n].copy_from_slice(&self.work.vel);
                bt
            };
            ast[2 * i] = bb;
            ast[2 * i + 1] = bt;
        }
        let mut smax = 0.0f64;
        for i in 1..cells {
            // Top of cell i - 1 below (L), bottom of cell i above (R).
            let (l, r) = (ast[2 * (i - 1) + 1], ast[2 * i]);
            let (fl0, fr0) = ((2 * (i - 1) + 1) * n, 2 * i * n);
            let (cmin, cmax) = self.chord(
                &top[(i - 1) * n..i * n],
                &bottom[i * n..(i + 1) * n],
                &fst[fl0..fl0 + n],
                &fst[fr0..fr0 + n],
                (2 * (i - 1) + 1, 2 * i),
            );
            let s_l = 0.0f64.min(l.lmin).min(cmin).min(l.hmin);
            let s_r = 0.0f64.max(r.lmax).max(cmax).max(r.hmax);
            let width = s_r - s_l;
            smax = smax.max(-s_l).max(s_r);
            // t = s_R / (s_R - s_L); 1/2 when both bounds are zero (the flux is then the
            // mean of the two, which are zero-flux states moving nowhere).
            let t = if width > 0.0 { s_r / width } else { 0.5 };
            for k in 0..n {
                let (fl, fr) = (fst[fl0 + k], fst[fr0 + k]);
                let (ul, ur) = (top[(i - 1) * n + k], bottom[i * n + k]);
                let f = if width > 0.0 {
                    (s_r * fl - s_l * fr + s_l * s_r * (ur - ul)) / width
                } else {
                    0.5 * (fl + fr)
                };
                iface[i * n + k] = sr * f;
                // F_k = alpha_k phi_k(L) - beta_k phi_k(R) (module docs).
                let (hl, hr) = (hst[fl0 + k], hst[fr0 + k]);
                alpha[i * n + k] = t * hl + (1.0 - t) * s_r;
                beta[i * n + k] = -t * s_l - (1.0 - t) * hr;
            }
        }
        // The positivity coefficient of each cell, and the CFL condition of the waves: no
        // wave bound may cross more than a cell (half a cell at second order) in a step,
        // whether or not the species it would carry are present yet.
        let w = self.grid.widths();
        let mut rate = smax / self.w_min * if first { 1.0 } else { 2.0 };
        for i in 0..cells {
            let (b0, b1) = (2 * i * n, (2 * i + 1) * n);
            let mut d = 0.0f64;
            if first {
                for k in 0..n {
                    if phi[i * n + k] > 0.0 {
                        d = d.max(alpha[(i + 1) * n + k] + beta[i * n + k]);
                    }
                }
            } else {
                // The cell average is the mean of its bottom and top values; each half is a
                // first-order update with twice the step, with a virtual local
                // Lax-Friedrichs flux between them whose coefficient a_v bounds |h_k| of
                // the species present at both.
                let mut av = 0.0f64;
                for k in 0..n {
                    if bottom[i * n + k] > 0.0 {
                        av = av.max(hst[b0 + k].abs());
                    }
                    if top[i * n + k] > 0.0 {
                        av = av.max(hst[b1 + k].abs());
                    }
                }
                for k in 0..n {
                    if bottom[i * n + k] > 0.0 {
                        d = d.max(2.0 * (0.5 * (av + hst[b0 + k]) + beta[i * n + k]));
                    }
                    if top[i * n + k] > 0.0 {
                        d = d.max(2.0 * (0.5 * (av - hst[b1 + k]) + alpha[(i + 1) * n + k]));
                    }
                }
            }
            rate = rate.max(d / w[i]);
        }
        self.work.bottom = bottom;
        self.work.top = top;
        self.work.fst = fst;
        self.work.hst = hst;
        self.work.ast = ast;
        self.work.iface = iface;
        self.work.alpha = alpha;
        self.work.beta = beta;
        rate
    }

    /// MUSCL interface values with one slope factor per cell for all species (see the
    /// module docs); the wall cells are constant.
    fn reconstruct(&self, phi: &[f64], bottom: &mut [f64], top: &mut [f64]) {
        let n = self.n;
        let cells = self.grid.cells();
        let e = self.grid.psi_edges();
        let c = &self.mid;
        let lim = self.cfg.limiter;
        for i in [0, cells - 1] {
            bottom[i * n..(i + 1) * n].copy_from_slice(&phi[i * n..(i + 1) * n]);
            top[i * n..(i + 1) * n].copy_from_slice(&phi[i * n..(i + 1) * n]);
        }
        for i in 1..cells - 1 {
            let (hb, hf) = (c[i] - c[i - 1], c[i + 1] - c[i]);
            let (up, down) = (e[i + 1] - c[i], c[i] - e[i]);
            let mut theta = 1.0f64;
            for k in 0..n {
                let b = phi[i * n + k] - phi[(i - 1) * n + k];
                let f = phi[(i + 1) * n + k] - phi[i * n + k];
                let (sb, sf) = (b / hb, f / hf);
                let central = 0.5 * (sb + sf);
                if central == 0.0 {
                    continue; // any factor keeps this species' slope at zero
                }
                let limited = lim.slope(sb, sf);
                let mut t = (limited / central).clamp(0.0, 1.0);
                let cap = b.abs().min(f.abs());
                let reach = central.abs() * up.max(down);
                if t * reach > cap {
                    t = cap / reach;
                }
                theta = theta.min(t);
                if theta == 0.0 {
                    break;
                }
            }
            for k in 0..n {
                let idx = i * n + k;
                if theta == 0.0 {
                    bottom[idx] = phi[idx];
                    top[idx] = phi[idx];
                    continue;
                }
                let sb = (phi[idx] - phi[idx - n]) / hb;
                let sf = (phi[idx + n] - phi[idx]) / hf;
                let s = theta * 0.5 * (sb + sf);
                top[idx] = phi[idx] + s * up;
                bottom[idx] = phi[idx] - s * down;
            }
        }
    }

    /// Masses, sums and bounds after a step.
    fn record(&mut self, dxi: f64) -> Result<()> {
        let n = self.n;
        let m = masses(&self.grid, &self.phi, n);
        let s = &mut self.stats;
        s.steps += 1;
        s.step_range = (s.step_range.0.min(dxi), s.step_range.1.max(dxi));
        for (mk, m0) in m.iter().zip(&s.mass_inflow) {
            s.mass_drift = s.mass_drift.max((mk - m0).abs());
        }
        s.mass = m;
        for cell in self.phi.chunks(n) {
            let mut sum = 0.0;
            for &p in cell {
                sum += p;
                s.phi_min = s.phi_min.min(p);
            }
            s.sum_error = s.sum_error.max((sum - 1.0).abs());
        }
        Ok(())
    }

    /// Classify every cell of `phi`; record (and with [`EllipticPolicy::Refuse`] refuse)
    /// the first elliptic one. With `from_states` and a Jacobian linear in phi (constant
    /// laws), the cells' Jacobians are the means of their bottom and top values' in
    /// `work.jst` (the cell average is their mean), which the step has just computed;
    /// otherwise each cell is evaluated.
    fn check_elliptic_of(&mut self, phi: &[f64], from_states: bool) -> Result<()> {
        let n = self.n;
        if n < 3 || self.checked_at == Some(self.stats.steps) {
            return Ok(());
        }
        self.checked_at = Some(self.stats.steps);
        let m = n - 1;
        let mm = m * m;
        let cells = self.grid.cells();
        let mut found: Option<(usize, f64)> = None;
        let use_states = from_states && self.linear_jacobian;
        let mut red = std::mem::take(&mut self.work.mean);
        let mut flux = std::mem::take(&mut self.work.mid_state);
        for i in 0..cells {
            let cell = &phi[i * n..(i + 1) * n];
            if use_states {
                let jst = &self.work.jst;
                for k in 0..mm {
                    red[k] = 0.5 * (jst[2 * i * mm + k] + jst[(2 * i + 1) * mm + k]);
                }
            } else {
                let wk = &mut self.work;
                self.mix.eval_into(
                    cell,
                    &mut flux,
                    &mut wk.vel,
                    Some(&mut wk.jac),
                    &mut wk.grad,
                );
                for r in 0..m {
                    for c in 0..m {
                        red[r * m + c] = wk.jac[r * n + c] - wk.jac[r * n + m];
                    }
                }
            }
            if let Some(im) = elliptic_imaginary(&red, m) {
                if found.is_none_or(|(_, best)| im > best) {
                    found = Some((i, im));
                }
            }
        }
        self.work.mean = red;
        self.work.mid_state = flux;
        let Some((cell, im)) = found else {
            return Ok(());
        };
        let composition = phi[cell * n..(cell + 1) * n].to_vec();
        let psi = self.grid.psi_centres()[cell];
        let imaginary = im * self.cfg.sr;
        if self.elliptic.is_none() {
            self.elliptic = Some(EllipticEvent {
                xi: self.xi,
                psi,
                cell,
                composition: composition.clone(),
                imaginary,
            });
        }
        match self.cfg.elliptic {
            EllipticPolicy::Proceed => {
                self.stats.elliptic_steps += 1;
                Ok(())
            }
            _ => Err(Error::Elliptic {
                xi: self.xi,
                psi,
                cell,
                composition: composition_text(self.mix.species(), &composition),
                imaginary,
            }),
        }
    }

    /// [`Self::check_elliptic_of`] on the current state, evaluating every cell.
    fn check_elliptic(&mut self) -> Result<()> {
        let phi = std::mem::take(&mut self.phi);
        let r = self.check_elliptic_of(&phi, false);
        self.phi = phi;
        r
    }
}

/// The largest |imaginary part| of the eigenvalues of the m x m matrix `j` when it is
/// classed elliptic ([`crate::speeds::classify`]'s tolerances), `None` otherwise; without
/// allocation for m <= 3.
#[inline]
fn elliptic_imaginary(j: &[f64], m: usize) -> Option<f64> {
    match m {
        0 | 1 => None,
        2 => {
            let (a, b, c, d) = (j[0], j[1], j[2], j[3]);
            let mean = 0.5 * (a + d);
            let half = 0.5 * (a - d);
            let disc = half * half + b * c;
            if disc >= 0.0 {
                return None;
            }
            let im = (-disc).sqrt();
            let radius = (mean * mean - disc).sqrt();
            (im > REPEATED_RTOL_2X2 * radius).then_some(im)
        }
        _ => {
            let ev = if m == 3 {
                crate::speeds::eigenvalues_3x3(j).to_vec()
            } else {
                faer::Mat::<f64>::from_fn(m, m, |r, c| j[r * m + c])
                    .eigenvalues()
                    .ok()?
            };
            let sp = classify(ev, m);
            (sp.class == Class::Elliptic).then_some(sp.imaginary)
        }
    }
}

/// The mass of each species, sum_i w_i phi_{k,i}.
pub fn masses(grid: &Grid, phi: &[f64], n: usize) -> Vec<f64> {
    let mut m = vec![0.0; n];
    for (cell, w) in phi.chunks(n).zip(grid.widths()) {
        for (mk, p) in m.iter_mut().zip(cell) {
            *mk += w * p;
        }
    }
    m
}

/// The concentrations at one station, cell-major.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MixStation {
    /// The station xi.
    pub xi: f64,
    /// Cell averages, `phi[i * N + k]`.
    pub phi: Vec<f64>,
}

impl MixStation {
    /// Species k's profile through the depth.
    pub fn species(&self, k: usize, n: usize) -> Vec<f64> {
        self.phi.iter().skip(k).step_by(n).copied().collect()
    }
}

/// A finished run.
#[derive(Debug, Clone)]
pub struct MixRun {
    /// The grid.
    pub grid: Grid,
    /// Species names.
    pub species: Vec<String>,
    /// Profiles at the stations asked for and at xi_end (last), ascending.
    pub stations: Vec<MixStation>,
    /// The masses along xi: (xi, mass of each species), at about [`MASS_SAMPLES`] stations.
    pub mass_history: Vec<(f64, Vec<f64>)>,
    /// What the run did.
    pub stats: MixStats,
    /// Final layers, purity distances, the final order ([`crate::observables`]).
    pub observables: Observables,
    /// The first elliptic state met (with [`EllipticPolicy::Proceed`]; with `Refuse` the
    /// run ends in [`Error::Elliptic`] instead).
    pub elliptic: Option<EllipticEvent>,
}

impl MixRun {
    /// The profile at xi_end.
    pub fn last(&self) -> &MixStation {
        self.stations
            .last()
            .expect("a run has at least the end station")
    }
}

/// March `mix` from `inflow` at xi = 0 to `xi_end`, keeping the profiles at `stations` (all
/// in [0, xi_end]; xi_end is always kept).
pub fn simulate(
    mix: &Mixture,
    grid: Grid,
    inflow: &MixInflow,
    cfg: MixConfig,
    xi_end: f64,
    stations: &[f64],
    progress: &mut dyn FnMut(f64),
) -> Result<MixRun> {
    non_negative("xi_end", xi_end)?;
    for &s in stations {
        non_negative("station xi", s)?;
        if s > xi_end {
            return Err(Error::InvalidParameter {
                name: "station xi".into(),
                value: s,
                requirement: format!("it must not lie beyond xi_end = {xi_end}"),
            });
        }
    }
    let mut solver = MixSolver::new(mix, grid, inflow, cfg)?;
    let mut at: Vec<f64> = stations.iter().copied().filter(|&s| s < xi_end).collect();
    at.sort_by(f64::total_cmp);
    at.dedup();
    at.push(xi_end);
    let mut out = Vec::with_capacity(at.len());
    // Mass samples: the first step end at or after each multiple of xi_end / MASS_SAMPLES
    // (the march does not land on them, so they do not change the steps).
    let sample = xi_end / MASS_SAMPLES as f64;
    let mut history = vec![(0.0, solver.stats.mass.clone())];
    let mut next_sample = sample;
    let (layers, determined) = final_layers(mix, &solver.stats.mass_inflow);
    let mut purity = PurityTracker::new(layers.clone(), solver.grid.psi_edges());
    purity.update(0.0, &solver.phi);
    for xi in at {
        {
            let mut record = |x: f64, phi: &[f64], m: &[f64]| {
                purity.update(x, phi);
                if sample > 0.0 && x >= next_sample {
                    history.push((x, m.to_vec()));
                    while next_sample <= x {
                        next_sample += sample;
                    }
                }
            };
            solver.advance_recording(xi, progress, &mut record)?;
        }
        out.push(MixStation {
            xi,
            phi: solver.phi.clone(),
        });
    }
    if history.last().is_none_or(|h| h.0 < xi_end) {
        history.push((xi_end, solver.stats.mass.clone()));
    }
    let n = mix.len();
    let observables = Observables {
        layers,
        determined,
        purity_distance: purity.distances(),
        deviation: purity.deviations().to_vec(),
        purity_threshold: purity.threshold(),
        order: {
            let com = centres_of_mass(&solver.phi, solver.grid.psi_edges(), n);
            let mut order: Vec<usize> = (0..n).filter(|&k| com[k].is_some()).collect();
            order.sort_by(|&a, &b| com[a].unwrap_or(0.0).total_cmp(&com[b].unwrap_or(0.0)));
            order
        },
        centre_of_mass: centres_of_mass(&solver.phi, solver.grid.psi_edges(), n),
    };
    Ok(MixRun {
        observables,
        species: mix.species().to_vec(),
        stations: out,
        mass_history: history,
        stats: solver.stats.clone(),
        elliptic: solver.elliptic.clone(),
        grid: solver.grid,
    })
}
