//! A finite-volume run as a front end asks for it: the inflow, the numbers, the velocity
//! profile and where the cells lie, the stations to keep, checked together
//! ([`Setup::validate`]) and run with the comparisons that exist for it ([`Setup::run`]):
//! the L1 distance to the exact solution (D_r = 0, homogeneous or graded inflow) and to
//! the fully developed balance (D_r > 0). The command line's `segflux simulate` and
//! Python's `segflux.simulate` both build one.

use segflux_generic::{analyse, solve_graded, solve_homogeneous, Flux, VelocityProfile};

use crate::error::{Error, Result};
use crate::{
    fully_developed, l1_error, simulate, Config, Diffusivity, Grid, Inflow, Limiter, Order, Run,
};

/// Bytes a cell of a run needs: the solver keeps about a dozen f64 arrays over the cells
/// (state, stages, slopes, fluxes, the tridiagonal diffusion system).
pub const BYTES_PER_CELL: u128 = 128;

/// Where the cells of a run with a velocity profile lie.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Placement {
    /// Uniform in psi (mapped coordinates), placed in z by the inverse of (4.2): the step
    /// is that of plug flow.
    Mapped,
    /// Uniform in z (physical coordinates): the base cell is thin in psi where u(0) = 0,
    /// and sets a much smaller step.
    Physical,
}

impl Placement {
    /// The name on the command line and in Python: `mapped` or `physical`.
    pub fn as_str(self) -> &'static str {
        match self {
            Placement::Mapped => "mapped",
            Placement::Physical => "physical",
        }
    }
}

/// The grid of `cells` cells: uniform in psi without a velocity profile; with one, placed
/// as `placement` says (mapped by default).
///
/// # Errors
/// [`Error::InvalidParameter`] for zero cells or a grid whose cells would be empty.
pub fn grid_for(
    cells: usize,
    velocity: Option<&VelocityProfile>,
    placement: Option<Placement>,
) -> Result<Grid> {
    match velocity {
        Some(profile) => match placement.unwrap_or(Placement::Mapped) {
            Placement::Mapped => {
                // z(psi) fails only for psi outside [0, 1]; the edges are inside.
                Grid::mapped(cells, |psi| profile.z(psi).unwrap_or(f64::NAN))
            }
            Placement::Physical => Grid::physical(cells, |z| profile.psi(z)),
        },
        None => Grid::uniform(cells),
    }
}

/// The checks every march's set-up shares (this crate's and the mixtures'): a limiter
/// given with the first order, a cell placement without a velocity profile, a station
/// beyond `xi_end`.
///
/// # Errors
/// [`Error::Generic`] with `IgnoredArgument` (fields `limiter`, `grid`);
/// [`Error::StationBeyondEnd`].
pub fn check_march(
    order: Order,
    limiter_given: bool,
    placement_given: bool,
    velocity_given: bool,
    stations: &[f64],
    xi_end: f64,
) -> Result<()> {
    use segflux_generic::Error as G;
    if order == Order::First && limiter_given {
        return Err(G::IgnoredArgument {
            field: "limiter".into(),
            reason: "the first-order scheme (order 1) reconstructs no slopes".into(),
        }
        .into());
    }
    if placement_given && !velocity_given {
        return Err(G::IgnoredArgument {
            field: "grid".into(),
            reason: "cells are placed in z only with a velocity profile".into(),
        }
        .into());
    }
    if let Some(&station) = stations.iter().find(|&&s| s > xi_end) {
        return Err(Error::StationBeyondEnd { station, xi_end });
    }
    Ok(())
}

/// Everything a finite-volume run needs besides the flux.
#[derive(Debug, Clone)]
pub struct Setup {
    /// The inflow profile phi(0, psi).
    pub inflow: Inflow,
    /// The inflow's name in messages (a file name, or the field that gave it).
    pub source: String,
    /// Segregation number S_r > 0, (2.19a).
    pub sr: f64,
    /// Diffusive remixing, (2.19b).
    pub diffusivity: Diffusivity,
    /// Cells across the depth.
    pub cells: usize,
    /// Where the march ends.
    pub xi_end: f64,
    /// First or second order.
    pub order: Order,
    /// The limiter of the second order (van Leer when `None`); giving one with the first
    /// order is an error.
    pub limiter: Option<Limiter>,
    /// Step as a fraction of the stability limit, in (0, 1].
    pub cfl: f64,
    /// Largest number of steps the run may take.
    pub max_steps: usize,
    /// The velocity profile that places the cells in z.
    pub velocity: Option<VelocityProfile>,
    /// Where the cells lie (only with a velocity profile).
    pub placement: Option<Placement>,
    /// Stations in [0, xi_end] whose profiles are kept besides xi_end's.
    pub stations: Vec<f64>,
}

/// A finished run with the comparisons that exist for it.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The profiles at the stations and xi_end, and the run's statistics.
    pub run: Run,
    /// The L1 distance in psi between the cell averages at xi_end and those of the exact
    /// solution (D_r = 0 with homogeneous or graded inflow only).
    pub l1_error: Option<f64>,
    /// Why there is no exact comparison where one was looked for (the exact construction
    /// does not cover this flux or inflow).
    pub exact_unavailable: Option<Error>,
    /// With diffusion: the L1 distance at xi_end to the fully developed balance
    /// S_r F = -D_r dphi/dz (meaningful far downstream, where the march converges to it).
    pub balance_l1_error: Option<f64>,
}

impl Setup {
    /// A run of `cells` cells from `inflow` to `xi_end`: second order, van Leer, no
    /// diffusion, the default CFL number and step limit, cells uniform in psi, no stations.
    pub fn new(inflow: Inflow, source: &str, sr: f64, cells: usize, xi_end: f64) -> Self {
        Setup {
            inflow,
            source: source.to_string(),
            sr,
            diffusivity: Diffusivity::None,
            cells,
            xi_end,
            order: Order::Second,
            limiter: None,
            cfl: crate::solver::DEFAULT_CFL,
            max_steps: crate::solver::DEFAULT_MAX_STEPS,
            velocity: None,
            placement: None,
            stations: Vec::new(),
        }
    }

    /// The limiter the run uses: the one given, or van Leer.
    pub fn limiter(&self) -> Limiter {
        self.limiter.unwrap_or(Limiter::VanLeer)
    }

    /// Check what the march itself does not: the inflow, the memory the cells need, and
    /// settings that would do nothing (a limiter with the first order, a placement
    /// without a velocity profile) or that the march would drop (a station beyond
    /// xi_end).
    ///
    /// # Errors
    /// [`Error::Generic`] with `IgnoredArgument` (fields `limiter`, `grid`), `TooLarge`
    /// (`cells`) or the inflow's error; [`Error::StationBeyondEnd`].
    pub fn validate(&self) -> Result<()> {
        check_march(
            self.order,
            self.limiter.is_some(),
            self.placement.is_some(),
            self.velocity.is_some(),
            &self.stations,
            self.xi_end,
        )?;
        segflux_generic::input::check_memory("cells", self.cells as u128, BYTES_PER_CELL)?;
        self.inflow.validate(&self.source)?;
        Ok(())
    }

    /// The solver's settings.
    pub fn config(&self) -> Config {
        let mut cfg = Config::new(self.sr)
            .order(self.order)
            .limiter(self.limiter())
            .cfl(self.cfl)
            .diffusivity(self.diffusivity.clone());
        cfg.max_steps = self.max_steps;
        cfg
    }

    /// The grid ([`grid_for`]).
    ///
    /// # Errors
    /// As [`grid_for`].
    pub fn grid(&self) -> Result<Grid> {
        grid_for(self.cells, self.velocity.as_ref(), self.placement)
    }

    /// Validate, march (calling `progress(xi)` after every step), and compare with the
    /// exact solution or the fully developed balance where one exists.
    ///
    /// # Errors
    /// Those of [`Setup::validate`], [`grid_for`] and [`simulate`]. A failed comparison is
    /// no error: it is reported in [`Outcome::exact_unavailable`] (or the balance is
    /// left out).
    pub fn run<F: Flux + ?Sized>(
        &self,
        flux: &F,
        progress: &mut dyn FnMut(f64),
    ) -> Result<Outcome> {
        self.validate()?;
        let run = simulate(
            flux,
            self.grid()?,
            &self.inflow,
            self.config(),
            self.xi_end,
            &self.stations,
            progress,
        )?;
        let (mut l1, mut exact_unavailable, mut balance) = (None, None, None);
        if self.diffusivity.is_none() {
            match self.exact_l1(flux, &run) {
                Ok(v) => l1 = v,
                Err(e) => exact_unavailable = Some(e),
            }
        } else {
            balance = fully_developed(flux, self.sr, &self.diffusivity, run.stats.mass_inflow)
                .ok()
                .map(|b| {
                    run.grid
                        .l1_distance(&run.last().phi, &b.cell_averages(&run.grid))
                });
        }
        Ok(Outcome {
            run,
            l1_error: l1,
            exact_unavailable,
            balance_l1_error: balance,
        })
    }

    /// The L1 distance at xi_end to the exact solution, for homogeneous and graded inflow.
    fn exact_l1<F: Flux + ?Sized>(&self, flux: &F, run: &Run) -> Result<Option<f64>> {
        let last = run.last();
        let a = analyse(flux)?;
        Ok(match self.inflow {
            Inflow::Homogeneous { phi0 } => {
                let sol = solve_homogeneous(flux, &a, phi0, self.sr)?;
                Some(l1_error(&sol, flux, &run.grid, last.xi, &last.phi)?)
            }
            Inflow::Graded { psi_a } => {
                let sol = solve_graded(flux, &a, psi_a, self.sr)?;
                Some(l1_error(&sol, flux, &run.grid, last.xi, &last.phi)?)
            }
            _ => None,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use segflux_generic::load_flux;

    fn cubic() -> segflux_generic::ExprFlux {
        load_flux("cubic", &["gamma=0.9".to_string()]).unwrap()
    }

    #[test]
    fn settings_that_do_nothing_are_refused_in_the_libraries_words() {
        let graded = || Setup::new(Inflow::Graded { psi_a: 0.5 }, "psi_a", 0.5, 20, 0.5);
        let mut s = graded();
        s.order = Order::First;
        s.limiter = Some(Limiter::Minmod);
        assert!(s
            .validate()
            .unwrap_err()
            .to_string()
            .contains("`limiter` has no effect"));
        let mut s = graded();
        s.placement = Some(Placement::Physical);
        assert!(s
            .validate()
            .unwrap_err()
            .to_string()
            .contains("`grid` has no effect"));
        let mut s = graded();
        s.stations = vec![0.2, 0.7];
        let e = s.validate().unwrap_err();
        assert_eq!(
            e.to_string(),
            "cannot read stations `0.7`: the station lies beyond xi_end 0.5, where the march stops"
        );
        let flags = |f: &str| format!("<{}>", f.replace('_', "-"));
        assert_eq!(
            e.message_with(&flags),
            "cannot read <stations> `0.7`: the station lies beyond <xi-end> 0.5, where the march stops"
        );
        let mut s = graded();
        s.cells = usize::MAX;
        assert!(s.validate().unwrap_err().to_string().contains("cells"));
        assert!(graded().validate().is_ok());
    }

    #[test]
    fn a_run_compares_with_the_exact_solution_or_the_balance() {
        let f = cubic();
        let mut s = Setup::new(Inflow::Graded { psi_a: 0.5 }, "psi_a", 0.5, 100, 1.0);
        s.stations = vec![0.5];
        let out = s.run(&f, &mut |_| {}).unwrap();
        assert_eq!(out.run.stations.len(), 2);
        let l1 = out.l1_error.unwrap();
        // The same distance as segflux-fv's own comparison of the run.
        let a = analyse(&f).unwrap();
        let exact = solve_graded(&f, &a, 0.5, 0.5).unwrap();
        let last = out.run.last();
        let again = l1_error(&exact, &f, &out.run.grid, 1.0, &last.phi).unwrap();
        assert_eq!(l1.to_bits(), again.to_bits());
        assert!(l1 < 0.02 && out.balance_l1_error.is_none());
        // Layers have no exact solution here; with diffusion, the balance is compared.
        let layers = Inflow::Layers(vec![
            crate::Layer { top: 0.4, phi: 1.0 },
            crate::Layer { top: 1.0, phi: 0.0 },
        ]);
        let mut s = Setup::new(layers, "layers", 0.5, 40, 0.5);
        let out = s.run(&f, &mut |_| {}).unwrap();
        assert!(out.l1_error.is_none() && out.exact_unavailable.is_none());
        s.diffusivity = Diffusivity::constant(0.05).unwrap();
        let out = s.run(&f, &mut |_| {}).unwrap();
        assert!(out.l1_error.is_none() && out.balance_l1_error.unwrap() > 0.0);
    }

    #[test]
    fn cells_are_placed_through_the_velocity_profile() {
        let v = VelocityProfile::Bagnold;
        let mapped = grid_for(10, Some(&v), None).unwrap();
        for (p, z) in mapped.psi_edges().iter().zip(mapped.z_edges()) {
            assert!((v.psi(*z) - p).abs() < 1e-12);
        }
        let physical = grid_for(10, Some(&v), Some(Placement::Physical)).unwrap();
        for (k, z) in physical.z_edges().iter().enumerate() {
            assert!((z - k as f64 / 10.0).abs() < 1e-15);
        }
        assert_eq!(
            grid_for(10, None, None).unwrap().psi_edges()[5].to_bits(),
            0.5f64.to_bits()
        );
    }
}
