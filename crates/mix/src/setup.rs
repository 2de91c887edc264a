//! A mixture march as a front end asks for it: the numbers, the velocity profile and where
//! the cells lie, the stations to keep, checked together with the mixture
//! ([`Setup::validate`]) and run with the comparison that exists for it ([`Setup::run`]):
//! the L1 distance to the exact ternary solution (three species, uniform inflow, D_r = 0).
//! The command line's `segflux mixture simulate` and Python's `Mixture.simulate` both
//! build one.

use segflux_fv::{check_march, grid_for, Placement};
use segflux_generic::VelocityProfile;

use crate::error::{Error, Result};
use crate::{
    simulate, EllipticPolicy, Grid, Limiter, MixConfig, MixInflow, MixRun, Mixture, Order,
    TernaryExact,
};

/// Bytes a cell needs per species: the march keeps about 16 values per cell and species
/// (state, stages, reconstructions, fluxes, speeds), 8 bytes each.
pub const BYTES_PER_CELL_SPECIES: u128 = 128;

/// Everything a mixture march needs besides the mixture and its inflow.
#[derive(Debug, Clone)]
pub struct Setup {
    /// Segregation number S_r > 0, (2.19a).
    pub sr: f64,
    /// Diffusive-remixing number D_r >= 0, (2.19b), the same for every species.
    pub dr: f64,
    /// Cells across the depth.
    pub cells: usize,
    /// Where the march ends.
    pub xi_end: f64,
    /// First order (HLL, forward Euler) or second (MUSCL, SSP Runge-Kutta).
    pub order: Order,
    /// The limiter of the second order (van Leer when `None`); giving one with the first
    /// order is an error.
    pub limiter: Option<Limiter>,
    /// Step as a fraction of the positivity limit, in (0, 1].
    pub cfl: f64,
    /// Largest number of steps the run may take.
    pub max_steps: usize,
    /// Continue through elliptic states (complex wave speeds) instead of stopping; only
    /// with D_r > 0, which makes the problem well posed there.
    pub allow_elliptic: bool,
    /// The velocity profile that places the cells in z.
    pub velocity: Option<VelocityProfile>,
    /// Where the cells lie (only with a velocity profile).
    pub placement: Option<Placement>,
    /// Stations in [0, xi_end] whose profiles are kept besides xi_end's.
    pub stations: Vec<f64>,
}

/// The run's distance to the exact ternary solution at xi_end.
#[derive(Debug, Clone, PartialEq)]
pub struct ExactComparison {
    /// L1 distance in psi over all species.
    pub l1: f64,
    /// L1 distance of each species.
    pub l1_species: Vec<f64>,
    /// Where each species' final layer becomes pure in the exact solution.
    pub purity_distance: Vec<f64>,
    /// Where the exact solution's two lower shocks meet, (xi, psi).
    pub meet: (f64, f64),
}

/// A finished march with the comparison that exists for it.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The profiles at the stations and xi_end, the statistics and the observables.
    pub run: MixRun,
    /// The distance to the exact ternary solution (three species, uniform inflow,
    /// D_r = 0).
    pub exact: Option<ExactComparison>,
    /// Why there is no exact comparison for a run without diffusion of three species (the
    /// inflow is not uniform, or the construction does not apply); `None` where the
    /// question does not arise.
    pub exact_unavailable: Option<Error>,
}

impl Setup {
    /// A march of `cells` cells to `xi_end`: second order, van Leer, no diffusion, the
    /// default CFL number and step limit, stopping at elliptic states, cells uniform in
    /// psi, no stations.
    pub fn new(sr: f64, cells: usize, xi_end: f64) -> Self {
        Setup {
            sr,
            dr: 0.0,
            cells,
            xi_end,
            order: Order::Second,
            limiter: None,
            cfl: crate::solver::DEFAULT_CFL,
            max_steps: crate::solver::DEFAULT_MAX_STEPS,
            allow_elliptic: false,
            velocity: None,
            placement: None,
            stations: Vec::new(),
        }
    }

    /// The limiter the run uses: the one given, or van Leer.
    pub fn limiter(&self) -> Limiter {
        self.limiter.unwrap_or(Limiter::VanLeer)
    }

    /// Check what the march itself does not: settings that would do nothing (a limiter
    /// with the first order, a placement without a velocity profile), a station beyond
    /// xi_end, continuing through elliptic states without diffusion, and the memory the
    /// cells of `mix`'s species need.
    ///
    /// # Errors
    /// [`Error::Generic`] with `IgnoredArgument` (fields `limiter`, `grid`) or `TooLarge`
    /// (`cells`); [`Error::Fv`] with `StationBeyondEnd`; [`Error::EllipticNeedsDiffusion`].
    pub fn validate(&self, mix: &Mixture) -> Result<()> {
        check_march(
            self.order,
            self.limiter.is_some(),
            self.placement.is_some(),
            self.velocity.is_some(),
            &self.stations,
            self.xi_end,
        )?;
        if self.allow_elliptic && self.dr.is_finite() && self.dr <= 0.0 {
            return Err(Error::EllipticNeedsDiffusion { dr: self.dr });
        }
        segflux_generic::input::check_memory(
            "cells",
            (self.cells as u128) * mix.len() as u128,
            BYTES_PER_CELL_SPECIES,
        )?;
        Ok(())
    }

    /// The march's settings.
    pub fn config(&self) -> MixConfig {
        let mut cfg = MixConfig::new(self.sr)
            .order(self.order)
            .limiter(self.limiter())
            .cfl(self.cfl)
            .dr(self.dr);
        cfg.max_steps = self.max_steps;
        if self.allow_elliptic {
            cfg = cfg.elliptic(EllipticPolicy::Proceed);
        }
        cfg
    }

    /// The grid (segflux-fv's `grid_for`).
    ///
    /// # Errors
    /// For zero cells or a grid whose cells would be empty.
    pub fn grid(&self) -> Result<Grid> {
        Ok(grid_for(
            self.cells,
            self.velocity.as_ref(),
            self.placement,
        )?)
    }

    /// Validate, march `mix` from `inflow` (calling `progress(xi)` after every step), and
    /// compare with the exact ternary solution where it exists.
    ///
    /// # Errors
    /// Those of [`Setup::validate`], [`Setup::grid`] and [`simulate`]. A failed
    /// comparison is no error: it is reported in [`Outcome::exact_unavailable`].
    pub fn run(
        &self,
        mix: &Mixture,
        inflow: &MixInflow,
        progress: &mut dyn FnMut(f64),
    ) -> Result<Outcome> {
        self.validate(mix)?;
        let run = simulate(
            mix,
            self.grid()?,
            inflow,
            self.config(),
            self.xi_end,
            &self.stations,
            progress,
        )?;
        let (mut exact, mut exact_unavailable) = (None, None);
        if mix.len() == 3 && self.dr <= 0.0 {
            match self.exact_comparison(mix, inflow, &run) {
                Ok(c) => exact = Some(c),
                Err(e) => exact_unavailable = Some(e),
            }
        }
        Ok(Outcome {
            run,
            exact,
            exact_unavailable,
        })
    }

    /// The distance at xi_end to the exact ternary solution.
    fn exact_comparison(
        &self,
        mix: &Mixture,
        inflow: &MixInflow,
        run: &MixRun,
    ) -> Result<ExactComparison> {
        let MixInflow::Uniform(u0) = inflow else {
            return Err(Error::ExactUnavailable {
                reason: "the exact ternary solution is for a uniform inflow".into(),
            });
        };
        let ex = TernaryExact::new(mix, u0, self.sr)?;
        let last = run.last();
        let cells = ex.cell_averages(last.xi, run.grid.psi_edges());
        let w = run.grid.widths();
        let mut per = vec![0.0; 3];
        for (idx, (a, b)) in last.phi.iter().zip(&cells).enumerate() {
            per[idx % 3] += w[idx / 3] * (a - b).abs();
        }
        Ok(ExactComparison {
            l1: per.iter().sum(),
            l1_species: per,
            purity_distance: ex.purity_distances().to_vec(),
            meet: ex.meet,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The refusals of `validate`, each naming its field.
    #[test]
    fn settings_that_do_nothing_are_refused() {
        let mix = crate::tests::ternary_additive();
        let mut s = Setup::new(0.5, 40, 0.2);
        s.order = Order::First;
        s.limiter = Some(Limiter::Minmod);
        assert!(s
            .validate(&mix)
            .unwrap_err()
            .to_string()
            .contains("limiter"));
        let mut s = Setup::new(0.5, 40, 0.2);
        s.placement = Some(Placement::Physical);
        assert!(s.validate(&mix).unwrap_err().to_string().contains("grid"));
        let mut s = Setup::new(0.5, 40, 0.2);
        s.stations = vec![0.1, 0.3];
        let e = s.validate(&mix).unwrap_err().to_string();
        assert!(e.contains("stations") && e.contains("0.3"), "{e}");
        let mut s = Setup::new(0.5, 40, 0.2);
        s.allow_elliptic = true;
        let e = s.validate(&mix).unwrap_err().to_string();
        assert!(e.contains("allow_elliptic") && e.contains("dr > 0"), "{e}");
        let s = Setup::new(0.5, usize::MAX / 4, 0.2);
        assert!(s.validate(&mix).unwrap_err().to_string().contains("cells"));
    }

    /// A ternary run from a uniform inflow is compared with the exact solution: the total
    /// is the sum of the species' distances, and it falls when the cells are doubled (a
    /// comparison with the wrong solution would not); from layers there is no comparison,
    /// and the outcome says why; with diffusion the question does not arise.
    #[test]
    fn the_exact_comparison_is_made_where_it_exists() {
        /// The L1 distance at 80 cells is 2.04e-2 (measured): an upper bound that a
        /// comparison with another solution (distances of order 0.1 to 1) would exceed.
        const L1_AT_80_CELLS: f64 = 3e-2;
        let mix = crate::tests::ternary_additive();
        let uniform = MixInflow::Uniform(vec![0.3, 0.3, 0.4]);
        let l1 = |cells: usize| {
            let out = Setup::new(1.0, cells, 0.3)
                .run(&mix, &uniform, &mut |_| {})
                .unwrap();
            assert!(out.exact_unavailable.is_none());
            let c = out.exact.expect("the exact ternary solution exists");
            assert!((c.l1 - c.l1_species.iter().sum::<f64>()).abs() <= 1e-15);
            c.l1
        };
        let (coarse, fine) = (l1(80), l1(160));
        assert!(coarse < L1_AT_80_CELLS, "{coarse}");
        assert!(fine < coarse, "{fine} at 160 cells, {coarse} at 80");
        let s = Setup::new(1.0, 40, 0.3);
        let layers = MixInflow::from_ron(
            "Layers([(top: 0.5, phi: [1.0, 0.0, 0.0]), (top: 1.0, phi: [0.0, 0.5, 0.5])])",
            "layers",
            3,
        )
        .unwrap();
        let out = s.run(&mix, &layers, &mut |_| {}).unwrap();
        assert!(out.exact.is_none());
        let why = out.exact_unavailable.unwrap().to_string();
        assert!(why.contains("uniform inflow"), "{why}");
        let mut d = Setup::new(1.0, 40, 0.1);
        d.dr = 0.01;
        let out = d.run(&mix, &uniform, &mut |_| {}).unwrap();
        assert!(out.exact.is_none() && out.exact_unavailable.is_none());
    }
}
