//! The marching solver: finite volumes across the depth, steps in the downstream
//! coordinate xi.
//!
//! Semi-discrete form of (2.18) in mapped coordinates, cell i of width w_i in psi:
//!
//! ```text
//! w_i dphi_i/dxi = -(G_{i+1/2} - G_{i-1/2}) + (J_{i+1/2} - J_{i-1/2}),
//! G = Godunov flux of -S_r F (see [`crate::godunov`]),  J = D_r dphi/dz,
//! G = J = 0 at the base and the surface (no-flux walls, (2.21)).
//! ```
//!
//! * First order: piecewise-constant states, forward Euler in xi for G.
//! * Second order: MUSCL reconstruction (limited slopes, interface values kept between the
//!   neighbouring cell averages) and the two-stage SSP Runge-Kutta scheme of Shu & Osher
//!   (Heun's method written as a convex combination of Euler steps), with an entropy guard.
//! * Diffusion: each Euler stage is an IMEX step, explicit in G and backward Euler in J,
//!   (w_i + dxi A) phi^{new} = w_i phi^{explicit}, one tridiagonal solve whose pivots are
//!   sums of positive terms (so it keeps phi in [0, 1] for any D_r, even 1e15);
//!   for D_r(phi) the coefficients are iterated (Picard) to convergence, starting from the
//!   stage's input state. A state that balances G and J exactly is a fixed point of every
//!   stage, so the fully developed profile of the discrete equations does not depend on the
//!   step. The diffusive part is first order in xi (second order in depth).
//!
//! Every stage is a monotone, conservative update: the mass (the depth integral of phi in
//! psi) changes only by rounding, and phi stays in [0, 1] under the CFL condition
//! dxi S_r max|F'| <= w_min (first order) or w_min / 2 (second order), scaled by the CFL
//! number of the [`Config`].
//!
//! # The entropy guard of the second-order scheme
//! For a flux with inflection points a limited reconstruction can converge to a weak
//! solution that is not the entropy solution: it sharpens a composite wave (shock plus
//! attached fan, or shock-plateau-shock) into one shock that violates Oleinik's chord
//! condition, and refinement does not remove it (Kurganov, Petrova & Popov 2007, SIAM J.
//! Sci. Comput. 29, 2381-2401, who use a more dissipative limiter where the flux is not
//! convex; here even minmod failed: a two-layer inflow under
//! F = phi (1 - phi)(1 + 0.9 sin(12 phi)) kept an L1 distance of 0.043 from the entropy
//! solution at 3200 cells). The guard follows their idea and goes one step further. A
//! cell whose stencil phi_{i-1}, phi_i, phi_{i+1} jumps across an inflection point of F
//! (the span exceeds [`ENTROPY_GUARD_JUMP`] sqrt(w_i), see there) by a jump
//! phi_{i-1} -> phi_{i+1} that is not an admissible shock (Oleinik's chord condition of
//! the paper's section 4, checked by `oleinik_chord`) gets no slope: its interface values
//! are its average. Every interface Riemann problem is then one of cell averages (the
//! first-order Godunov scheme, which converges to the entropy solution for any flux), or
//! one inside a stencil on which F is convex or concave (a limited slope keeps the
//! interface values between the neighbouring averages), or one inside an admissible jump,
//! which sharpening does not make inadmissible. A jump that should split (a shock with an
//! attached fan, or shock-plateau-shock) is left to the first-order scheme, which splits
//! it. Smooth parts keep second order; `tests/oracle.rs` checks both against front
//! tracking and characteristics on random fluxes with two to five inflection points.

// Stencil loops read neighbours i - 1 and i + 1 of several arrays: index form is clearer.
#![allow(clippy::needless_range_loop)]

use segflux_generic::{analyse, Flux};
use serde::{Deserialize, Serialize};

use crate::diffusion::{solve_diffusion, Diffusivity};
use crate::error::{Error, Result};
use crate::godunov::Godunov;
use crate::grid::Grid;
use crate::inflow::Inflow;

/// Spatial and marching order of the scheme.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum Order {
    /// Godunov, piecewise constant, forward Euler.
    First,
    /// MUSCL with a limiter and SSP Runge-Kutta 2.
    Second,
}

/// Slope limiter of the second-order reconstruction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum Limiter {
    /// minmod: the most dissipative TVD limiter.
    Minmod,
    /// van Leer's harmonic limiter.
    VanLeer,
    /// The monotonised central limiter (van Leer 1977): the least dissipative of the three.
    MonotonisedCentral,
}

impl Limiter {
    /// The limited slope from the backward and forward slopes.
    #[inline]
    pub fn slope(self, back: f64, fwd: f64) -> f64 {
        if back * fwd <= 0.0 {
            return 0.0;
        }
        match self {
            Limiter::Minmod => {
                if back.abs() < fwd.abs() {
                    back
                } else {
                    fwd
                }
            }
            Limiter::VanLeer => 2.0 * back * fwd / (back + fwd),
            Limiter::MonotonisedCentral => {
                let m = (2.0 * back.abs())
                    .min(2.0 * fwd.abs())
                    .min(0.5 * (back + fwd).abs());
                m.copysign(back)
            }
        }
    }
}

/// Default CFL number, a fraction of the stability limit: 0.9 leaves a margin for the
/// rounding in max|F'| while costing only 10% more steps than the limit.
pub const DEFAULT_CFL: f64 = 0.9;
/// Default limit on the number of steps of one run (about 10 minutes at 10^4 cells).
pub const DEFAULT_MAX_STEPS: usize = 10_000_000;
/// Picard iterations for D_r(phi) stop when the max-norm change of the iterate is below
/// this: concentrations are O(1), so 1e-12 is far below the discretisation error and
/// well above the rounding of one tridiagonal solve (~1e-15 times its condition number).
pub const PICARD_TOL: f64 = 1e-12;
/// Picard iterations allowed per stage; a contraction that has not reached
/// [`PICARD_TOL`] in 100 iterations is too slow to be worth continuing (smaller steps help).
pub const PICARD_MAX_ITER: usize = 100;
/// Concentrations below this are set to zero after every stage. Ahead of a shock into a
/// pure phase the upwind scheme leaves values decaying geometrically towards zero, and
/// once they reach the subnormal range (< 2.2e-308) every arithmetic operation on them
/// costs ~100 cycles, which made whole runs 10-30x slower. 1e-280 is far above the
/// subnormal range and changes the mass by at most cells x 1e-280, nothing next to the
/// 1e-12 relative conservation this solver guarantees. The threshold is relative to the
/// largest inflow concentration (1e-280 for an inflow that reaches 1): an inflow of
/// phi0 = 1e-300 has all its mass below the absolute 1e-280, which the flush set to zero
/// in the first step.
pub const FLUSH_BELOW: f64 = 1e-280;
/// The entropy guard of the second-order reconstruction (see the [module docs](self)) looks
/// at a cell only if its three-cell stencil spans more than `ENTROPY_GUARD_JUMP * sqrt(w)`
/// in phi (w the cell width). A smooth profile spans 2 w |dphi/dpsi| = O(w) there, below
/// the threshold once w < (ENTROPY_GUARD_JUMP / (2 |dphi/dpsi|))^2, so smooth parts keep
/// second order; a jump of fixed size spans O(1) and is looked at on every grid finer than
/// its size squared. 1.0 was chosen on the oracle's random many-inflection problems
/// (`tests/oracle.rs`): at 100-400 cells the smooth-part L1 orders are those of the
/// unguarded scheme (1.56-2.39), while a guard without the threshold lost a factor ~100
/// in accuracy on smooth parts (L1 order ~1.3); 2, 4 and 8 changed the shock cases by
/// less than 20%.
pub const ENTROPY_GUARD_JUMP: f64 = 1.0;
/// A last step shorter than this fraction of the full step is merged into the previous
/// one instead (it would only add rounding).
const LAST_STEP_MERGE: f64 = 1e-9;

/// Solver settings.
#[derive(Debug, Clone)]
pub struct Config {
    /// Segregation number S_r > 0, (2.19a).
    pub sr: f64,
    /// Diffusive-remixing number D_r >= 0, (2.19b), constant or a function of phi.
    pub diffusivity: Diffusivity,
    /// First or second order.
    pub order: Order,
    /// Limiter of the second-order reconstruction.
    pub limiter: Limiter,
    /// Step as a fraction of the stability limit, in (0, 1].
    pub cfl: f64,
    /// Largest number of steps a run may take.
    pub max_steps: usize,
}

impl Config {
    /// First order, no diffusion, the default CFL number; `sr` is checked when the solver
    /// is built.
    pub fn new(sr: f64) -> Self {
        Config {
            sr,
            diffusivity: Diffusivity::None,
            order: Order::First,
            limiter: Limiter::VanLeer,
            cfl: DEFAULT_CFL,
            max_steps: DEFAULT_MAX_STEPS,
        }
    }
    /// With an order.
    pub fn order(mut self, order: Order) -> Self {
        self.order = order;
        self
    }
    /// With a diffusivity.
    pub fn diffusivity(mut self, d: Diffusivity) -> Self {
        self.diffusivity = d;
        self
    }
    /// With a limiter.
    pub fn limiter(mut self, l: Limiter) -> Self {
        self.limiter = l;
        self
    }
    /// With a CFL number.
    pub fn cfl(mut self, cfl: f64) -> Self {
        self.cfl = cfl;
        self
    }
}

/// What a run did: steps, mass conservation, bounds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Stats {
    /// Steps taken.
    pub steps: usize,
    /// The full step in xi (the last one may be shorter).
    pub step: f64,
    /// Mass at the inflow, the depth integral of phi over psi.
    pub mass_inflow: f64,
    /// Mass now.
    pub mass: f64,
    /// Largest relative change of the mass from its inflow value over the run.
    pub mass_drift: f64,
    /// Largest relative change of the mass in one step.
    pub max_step_mass_change: f64,
    /// Smallest concentration seen in any cell at any step.
    pub phi_min: f64,
    /// Largest concentration seen in any cell at any step.
    pub phi_max: f64,
    /// Most Picard iterations one stage needed (0 without a D_r(phi) formula).
    pub picard_max: usize,
}

/// The marching solver; see the [module documentation](self).
pub struct Solver<'a, F: Flux + ?Sized> {
    flux: &'a F,
    god: Godunov,
    grid: Grid,
    cfg: Config,
    phi: Vec<f64>,
    xi: f64,
    dxi_max: f64,
    stats: Stats,
    work: Work,
    /// [`FLUSH_BELOW`] times the largest inflow concentration.
    flush_below: f64,
    /// Inflection points of F in (0, 1), ascending: the second-order reconstruction puts no
    /// slope in a cell whose stencil straddles one.
    inflections: Vec<f64>,
}

/// Whether an inflection point of F (ascending in `inflections`) lies in the open interval
/// (lo, hi), i.e. whether F is neither convex nor concave between the states lo and hi.
#[inline]
fn straddles_inflection(inflections: &[f64], lo: f64, hi: f64) -> bool {
    let k = inflections.partition_point(|&x| x <= lo);
    k < inflections.len() && inflections[k] < hi
}

/// Points sampled on a chord by `oleinik_chord` besides the inflection points inside
/// it: between consecutive samples and inflections F is convex or concave, so F minus the
/// chord has at most one interior extremum per piece; 16 samples resolve the pieces of the
/// fluxes with up to ~8 inflection points in a span.
pub const CHORD_SAMPLES: usize = 16;
/// Relative rounding allowance of the chord test: a semi-shock's chord is tangent to F at
/// one end, where F minus the chord is zero to rounding (~1e-16 F_max).
const CHORD_TOL: f64 = 1e-12;

/// Whether the jump from `a` (below, lower psi) to `b` (above) satisfies Oleinik's chord
/// condition for g = -S_r F, (4.10): for a < b the flux F lies on or below the chord on
/// (a, b), for a > b on or above it. Sampled at [`CHORD_SAMPLES`] points and at the
/// inflection points inside.
fn oleinik_chord<F: Flux + ?Sized>(flux: &F, inflections: &[f64], a: f64, b: f64) -> bool {
    let (fa, fb) = (flux.f(a), flux.f(b));
    let side = if a < b { 1.0 } else { -1.0 };
    let tol = CHORD_TOL * (fa.abs() + fb.abs() + 1.0);
    // side * (F - chord) must be <= tol.
    let bad = |x: f64| {
        let chord = fa + (fb - fa) * (x - a) / (b - a);
        side * (flux.f(x) - chord) > tol
    };
    let (lo, hi) = (a.min(b), a.max(b));
    let k = inflections.partition_point(|&x| x <= lo);
    if inflections[k..]
        .iter()
        .take_while(|&&x| x < hi)
        .any(|&x| bad(x))
    {
        return false;
    }
    !(1..=CHORD_SAMPLES).any(|j| bad(lo + (hi - lo) * j as f64 / (CHORD_SAMPLES + 1) as f64))
}

/// Work arrays, allocated once.
struct Work {
    s1: Vec<f64>,
    s2: Vec<f64>,
    iface: Vec<f64>,
    fcell: Vec<f64>,
    top: Vec<f64>,
    bottom: Vec<f64>,
    rhs: Vec<f64>,
    scratch: Vec<f64>,
    coef: Vec<f64>,
    acoef: Vec<f64>,
    explicit: Vec<f64>,
}

impl Work {
    fn new(n: usize) -> Self {
        let v = || vec![0.0; n];
        Work {
            s1: v(),
            s2: v(),
            iface: vec![0.0; n + 1],
            fcell: v(),
            top: v(),
            bottom: v(),
            rhs: v(),
            scratch: v(),
            coef: v(),
            acoef: v(),
            explicit: v(),
        }
    }
}

impl<'a, F: Flux + ?Sized> Solver<'a, F> {
    /// Set up the march from the inflow profile at xi = 0.
    pub fn new(flux: &'a F, grid: Grid, inflow: &Inflow, cfg: Config) -> Result<Self> {
        crate::error::positive("S_r", cfg.sr)?;
        if !(cfg.cfl > 0.0 && cfg.cfl <= 1.0) {
            return Err(Error::InvalidParameter {
                name: "cfl".into(),
                value: cfg.cfl,
                requirement: "it must lie in (0, 1] (a fraction of the stability limit)".into(),
            });
        }
        let analysis = analyse(flux)?;
        let god = Godunov::new(flux, &analysis, cfg.sr)?;
        let phi = inflow.cell_averages(grid.psi_edges())?;
        let limit = grid.min_width() / god.max_speed();
        let dxi_max = cfg.cfl
            * match cfg.order {
                Order::First => limit,
                Order::Second => 0.5 * limit,
            };
        let mass = grid.integrate(&phi);
        let (lo, hi) = phi
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &p| {
                (a.min(p), b.max(p))
            });
        let n = grid.cells();
        Ok(Solver {
            flux,
            god,
            cfg,
            xi: 0.0,
            dxi_max,
            stats: Stats {
                steps: 0,
                step: dxi_max,
                mass_inflow: mass,
                mass,
                mass_drift: 0.0,
                max_step_mass_change: 0.0,
                phi_min: lo,
                phi_max: hi,
                picard_max: 0,
            },
            phi,
            grid,
            work: Work::new(n),
            flush_below: FLUSH_BELOW * hi.abs().max(lo.abs()),
            inflections: analysis.inflections.clone(),
        })
    }

    /// The current station.
    pub fn xi(&self) -> f64 {
        self.xi
    }
    /// Cell averages of phi at the current station.
    pub fn phi(&self) -> &[f64] {
        &self.phi
    }
    /// The grid.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }
    /// The full step in xi (CFL limit times the CFL number).
    pub fn step_size(&self) -> f64 {
        self.dxi_max
    }
    /// Run statistics so far.
    pub fn stats(&self) -> &Stats {
        &self.stats
    }
    /// The Godunov flux in use.
    pub fn godunov(&self) -> &Godunov {
        &self.god
    }

    /// Steps needed to reach `xi_end` from here.
    pub fn steps_to(&self, xi_end: f64) -> f64 {
        ((xi_end - self.xi).max(0.0) / self.dxi_max).ceil()
    }

    /// March to `xi_target` (>= the current station), calling `progress(xi)` after every
    /// step. The last step is shortened to land on `xi_target` exactly.
    pub fn advance_to(&mut self, xi_target: f64, progress: &mut dyn FnMut(f64)) -> Result<()> {
        if !(xi_target.is_finite() && xi_target >= self.xi) {
            return Err(Error::InvalidParameter {
                name: "xi".into(),
                value: xi_target,
                requirement: format!("it must be finite and >= the current station {}", self.xi),
            });
        }
        let steps = self.steps_to(xi_target);
        if self.stats.steps as f64 + steps > self.cfg.max_steps as f64 {
            return Err(Error::TooManySteps {
                xi_end: xi_target,
                steps: self.stats.steps as f64 + steps,
                step: self.dxi_max,
                cells: self.grid.cells(),
                max_steps: self.cfg.max_steps,
            });
        }
        while self.xi < xi_target {
            let remaining = xi_target - self.xi;
            let last = remaining <= self.dxi_max * (1.0 + LAST_STEP_MERGE);
            let dxi = if last { remaining } else { self.dxi_max };
            self.step(dxi)?;
            self.xi = if last { xi_target } else { self.xi + dxi };
            progress(self.xi);
        }
        Ok(())
    }

    /// One step of size `dxi` (at most [`Self::step_size`] for the bounds to hold). Does
    /// not move the station; [`Self::advance_to`] does.
    fn step(&mut self, dxi: f64) -> Result<()> {
        let n = self.grid.cells();
        let mut phi = std::mem::take(&mut self.phi);
        let mut s1 = std::mem::take(&mut self.work.s1);
        match self.cfg.order {
            Order::First => {
                self.stage(&phi, &mut s1, dxi)?;
                std::mem::swap(&mut phi, &mut s1);
            }
            Order::Second => {
                let mut s2 = std::mem::take(&mut self.work.s2);
                self.stage(&phi, &mut s1, dxi)?;
                self.stage(&s1, &mut s2, dxi)?;
                let mut i = 0;
                while i < n {
                    phi[i] = 0.5 * (phi[i] + s2[i]);
                    i += 1;
                }
                self.work.s2 = s2;
            }
        }
        self.work.s1 = s1;
        self.phi = phi;
        self.record()
    }

    /// Mass, bounds and finiteness after a step.
    fn record(&mut self) -> Result<()> {
        let m = self.grid.integrate(&self.phi);
        if !m.is_finite() {
            let cell = self.phi.iter().position(|p| !p.is_finite()).unwrap_or(0);
            return Err(Error::NonFinite { xi: self.xi, cell });
        }
        let scale = if self.stats.mass_inflow > 0.0 {
            self.stats.mass_inflow
        } else {
            1.0
        };
        let s = &mut self.stats;
        s.steps += 1;
        s.max_step_mass_change = s.max_step_mass_change.max((m - s.mass).abs() / scale);
        s.mass_drift = s.mass_drift.max((m - s.mass_inflow).abs() / scale);
        s.mass = m;
        let mut i = 0;
        while i < self.phi.len() {
            s.phi_min = s.phi_min.min(self.phi[i]);
            s.phi_max = s.phi_max.max(self.phi[i]);
            i += 1;
        }
        Ok(())
    }

    /// One IMEX Euler stage: explicit Godunov/MUSCL update of `src` into `dst`, then the
    /// implicit diffusion solve.
    fn stage(&mut self, src: &[f64], dst: &mut [f64], dxi: f64) -> Result<()> {
        self.interface_fluxes(src);
        let w = self.grid.widths();
        let g = &self.work.iface;
        // The loops of a step index with `while`: in the opt-level-1 builds that run the
        // tests, a `for` over a range or a `zip` is an out-of-line call per cell (a fifth
        // of a refinement study's time), and these loops are most of every march and fit.
        let mut i = 0;
        while i < src.len() {
            dst[i] = src[i] - dxi * (g[i + 1] - g[i]) / w[i];
            i += 1;
        }
        if !self.cfg.diffusivity.is_none() {
            self.diffuse(src, dst, dxi)?;
        }
        let mut i = 0;
        while i < dst.len() {
            if dst[i].abs() < self.flush_below {
                dst[i] = 0.0;
            }
            i += 1;
        }
        Ok(())
    }

    /// Interface fluxes G_{i+1/2} of `phi` into `work.iface` (zero at both walls).
    fn interface_fluxes(&mut self, phi: &[f64]) {
        let n = phi.len();
        let flux = self.flux;
        let god = &self.god;
        let sr = god.sr();
        let wk = &mut self.work;
        wk.iface[0] = 0.0;
        wk.iface[n] = 0.0;
        match self.cfg.order {
            Order::First => {
                let mut i = 0;
                while i < n {
                    wk.fcell[i] = flux.f(phi[i]);
                    i += 1;
                }
                let mut i = 1;
                while i < n {
                    wk.iface[i] = -sr * god.f_hat(phi[i - 1], wk.fcell[i - 1], phi[i], wk.fcell[i]);
                    i += 1;
                }
            }
            Order::Second => {
                let e = self.grid.psi_edges();
                let c = self.grid.psi_centres();
                let lim = self.cfg.limiter;
                // Walls: constant states (the ghost values beyond a no-flux wall are not data).
                wk.top[0] = phi[0];
                wk.bottom[0] = phi[0];
                wk.top[n - 1] = phi[n - 1];
                wk.bottom[n - 1] = phi[n - 1];
                let infl = &self.inflections;
                let mut i = 0;
                while i + 2 < n {
                    i += 1;
                    let d_back = phi[i] - phi[i - 1];
                    let d_fwd = phi[i + 1] - phi[i];
                    // Entropy guard (see the module docs): no slope where the stencil
                    // jumps across an inflection point of F by a jump that is not an
                    // admissible shock.
                    let lo = phi[i - 1].min(phi[i]).min(phi[i + 1]);
                    let hi = phi[i - 1].max(phi[i]).max(phi[i + 1]);
                    if hi - lo > ENTROPY_GUARD_JUMP * (e[i + 1] - e[i]).sqrt()
                        && straddles_inflection(infl, lo, hi)
                        && !oleinik_chord(flux, infl, phi[i - 1], phi[i + 1])
                    {
                        wk.top[i] = phi[i];
                        wk.bottom[i] = phi[i];
                        continue;
                    }
                    let s = lim.slope(d_back / (c[i] - c[i - 1]), d_fwd / (c[i + 1] - c[i]));
                    // Interface values stay between the neighbouring averages (this only
                    // acts on non-uniform grids): the stage is then monotone.
                    let cap = d_back.abs().min(d_fwd.abs());
                    let up = (s * (e[i + 1] - c[i])).clamp(-cap, cap);
                    let down = (s * (c[i] - e[i])).clamp(-cap, cap);
                    wk.top[i] = phi[i] + up;
                    wk.bottom[i] = phi[i] - down;
                }
                let mut i = 1;
                while i < n {
                    let (a, b) = (wk.top[i - 1], wk.bottom[i]);
                    wk.iface[i] = -sr * god.f_hat(a, flux.f(a), b, flux.f(b));
                    i += 1;
                }
            }
        }
    }

    /// Backward-Euler diffusion of the explicit result `dst` in place, with coefficients
    /// from `src` first (then Picard-iterated for D_r(phi)).
    ///
    /// The system is solved by [`solve_diffusion`], whose pivots keep their digits for any
    /// D_r, so the solution is non-negative exactly and at most 1 up to a few ulps (the
    /// discrete maximum principle of an M-matrix with row sums w). It is then put in [0, 1]
    /// and its mass made that of the explicit state by [`restore_mass`], which moves the
    /// mixed cells by a common fraction of phi (1 - phi): bounded and conservative for any
    /// D_r, however large (D_r = 1e15 left [0, 1] by tens with the plain Thomas solve and
    /// the flux-difference re-evaluation of the solved state that came after it, which
    /// multiplied the solve's rounding by dxi D_r / dz^2).
    fn diffuse(&mut self, src: &[f64], dst: &mut [f64], dxi: f64) -> Result<()> {
        let n = dst.len();
        let w = self.grid.widths();
        let zc = self.grid.z_centres();
        let d = &self.cfg.diffusivity;
        let wk = &mut self.work;
        wk.explicit.copy_from_slice(dst);
        wk.coef.copy_from_slice(src);
        let mass: f64 = w.iter().zip(&wk.explicit).map(|(w, p)| w * p).sum();
        let max_iter = if d.is_nonlinear() { PICARD_MAX_ITER } else { 1 };
        let mut change = f64::INFINITY;
        for iter in 1..=max_iter {
            // s_{i+1/2} = dxi D(phi at the interface) / dz; zero at the surface (no flux).
            for i in 0..n - 1 {
                let k = d.at(0.5 * (wk.coef[i] + wk.coef[i + 1]));
                wk.acoef[i] = dxi * k / (zc[i + 1] - zc[i]);
                if !wk.acoef[i].is_finite() {
                    return Err(Error::NonFinite {
                        xi: self.xi,
                        cell: i,
                    });
                }
            }
            wk.acoef[n - 1] = 0.0;
            for i in 0..n {
                wk.rhs[i] = w[i] * wk.explicit[i].max(0.0);
            }
            solve_diffusion(w, &wk.acoef, &mut wk.rhs, &mut wk.scratch);
            change = restore_mass(w, &mut wk.rhs, mass, dst);
            if !d.is_nonlinear() {
                return Ok(());
            }
            self.stats.picard_max = self.stats.picard_max.max(iter);
            if change < PICARD_TOL {
                return Ok(());
            }
            wk.coef.copy_from_slice(dst);
        }
        Err(Error::PicardNotConverged {
            xi: self.xi,
            iterations: max_iter,
            change,
            tolerance: PICARD_TOL,
        })
    }
}

/// Cut the solved `x` at 1 and give it the mass `target` (the sum of `w phi`) by
/// phi = x + c x (1 - x), one c for every cell, into `dst`; returns the largest change of
/// `dst`. For |c| <= 1 this keeps phi in [0, 1] (x (1 + c (1 - x)) >= 0 and
/// (1 - x) (1 - c x) >= 0) and leaves pure cells (0 or 1) exactly as they are. The defect
/// is a few ulps of the mass (the rounding of the solve and of the cut at 1), so c is of
/// that size too wherever the profile is mixed.
fn restore_mass(w: &[f64], x: &mut [f64], target: f64, dst: &mut [f64]) -> f64 {
    let mut mass = 0.0;
    let mut mixed = 0.0;
    for (w, p) in w.iter().zip(x.iter_mut()) {
        *p = p.min(1.0);
        mass += w * *p;
        mixed += w * *p * (1.0 - *p);
    }
    let defect = target - mass;
    let c = if defect != 0.0 && mixed > 0.0 {
        (defect / mixed).clamp(-1.0, 1.0)
    } else {
        0.0
    };
    let mut change = 0.0f64;
    for (d, &p) in dst.iter_mut().zip(x.iter()) {
        let v = (p + c * p * (1.0 - p)).clamp(0.0, 1.0);
        change = change.max((v - *d).abs());
        *d = v;
    }
    change
}

/// Concentrations at one station.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Station {
    /// The station xi.
    pub xi: f64,
    /// Cell averages of phi.
    pub phi: Vec<f64>,
}

/// A finished run: the profiles at the stations asked for (always including xi_end, last),
/// and the statistics.
#[derive(Debug, Clone)]
pub struct Run {
    /// The grid.
    pub grid: Grid,
    /// Profiles at the stations, ascending in xi.
    pub stations: Vec<Station>,
    /// What the run did.
    pub stats: Stats,
}

impl Run {
    /// The profile at xi_end.
    pub fn last(&self) -> &Station {
        self.stations
            .last()
            .expect("a run has at least the end station")
    }

    /// The field at the stations as CSV: `xi,psi,z,phi`, one row per cell and station.
    pub fn to_csv(&self) -> String {
        let mut s = String::from("xi,psi,z,phi\n");
        for st in &self.stations {
            for ((p, z), phi) in self
                .grid
                .psi_centres()
                .iter()
                .zip(self.grid.z_centres())
                .zip(&st.phi)
            {
                s.push_str(&format!("{},{},{},{}\n", st.xi, p, z, phi));
            }
        }
        s
    }
}

/// March from the inflow at xi = 0 to `xi_end`, keeping the profiles at `stations`
/// (those beyond xi_end are ignored; xi_end is always kept), calling `progress(xi)` after
/// every step.
pub fn simulate<F: Flux + ?Sized>(
    flux: &F,
    grid: Grid,
    inflow: &Inflow,
    cfg: Config,
    xi_end: f64,
    stations: &[f64],
    progress: &mut dyn FnMut(f64),
) -> Result<Run> {
    crate::error::non_negative("xi_end", xi_end)?;
    for &s in stations {
        crate::error::non_negative("station xi", s)?;
    }
    let mut solver = Solver::new(flux, grid, inflow, cfg)?;
    let total = solver.steps_to(xi_end);
    if total > solver.cfg.max_steps as f64 {
        return Err(Error::TooManySteps {
            xi_end,
            steps: total,
            step: solver.dxi_max,
            cells: solver.grid.cells(),
            max_steps: solver.cfg.max_steps,
        });
    }
    let mut at: Vec<f64> = stations.iter().copied().filter(|&s| s < xi_end).collect();
    at.sort_by(f64::total_cmp);
    at.dedup();
    at.push(xi_end);
    let mut out = Vec::with_capacity(at.len());
    for xi in at {
        solver.advance_to(xi, progress)?;
        out.push(Station {
            xi,
            phi: solver.phi.clone(),
        });
    }
    Ok(Run {
        grid: solver.grid,
        stations: out,
        stats: solver.stats,
    })
}
