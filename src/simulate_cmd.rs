//! `segflux simulate`: the finite-volume solver of segflux-fv.
//!
//! ```text
//! segflux simulate --flux F [--set k=v]... (--phi0 X | --psi-a X | --inflow FILE) --sr S
//!                  [--dr D] --cells N --xi-end X [--order 1|2] [--limiter L] [--cfl C]
//!                  [--stations XI,...] [--csv FILE] [--json]
//! ```
//! JSON keys: `mass_drift` (largest relative change of the depth integral of phi over the
//! run), `l1_error` (L1 distance in psi between the cell averages and the exact solution's
//! cell averages at xi-end; `null` unless D_r = 0 with homogeneous or graded inflow), and
//! the run's details (`steps`, `step`, `phi_min`, `phi_max`, `profile`, ...).

use std::io::IsTerminal;

use clap::{ArgGroup, Args, ValueEnum};
use serde_json::{json, Value};

use segflux_fv::{Diffusivity, Inflow, Limiter, Order, Outcome, Placement, Setup};
use segflux_generic::error::Num;

use crate::output::num;

/// Draw a progress bar only for runs of more than this many cell updates (~1 s).
const PROGRESS_MIN_WORK: f64 = 5e7;

/// Slope limiter names on the command line.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum LimiterArg {
    /// minmod.
    Minmod,
    /// van Leer (default).
    VanLeer,
    /// Monotonised central.
    Mc,
}

impl From<LimiterArg> for Limiter {
    fn from(a: LimiterArg) -> Self {
        match a {
            LimiterArg::Minmod => Limiter::Minmod,
            LimiterArg::VanLeer => Limiter::VanLeer,
            LimiterArg::Mc => Limiter::MonotonisedCentral,
        }
    }
}

impl From<Limiter> for LimiterArg {
    fn from(l: Limiter) -> Self {
        match l {
            Limiter::Minmod => LimiterArg::Minmod,
            Limiter::MonotonisedCentral => LimiterArg::Mc,
            _ => LimiterArg::VanLeer,
        }
    }
}

/// How a tabulated inflow is read between its samples.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum InterpolationArg {
    /// Linear between neighbouring samples.
    Linear,
    /// Each sample's value holds up to the next sample.
    Constant,
}

impl From<InterpolationArg> for segflux_generic::Interpolation {
    fn from(a: InterpolationArg) -> Self {
        match a {
            InterpolationArg::Linear => segflux_generic::Interpolation::Linear,
            InterpolationArg::Constant => segflux_generic::Interpolation::Constant,
        }
    }
}

/// The inflow of `--phi0`, `--psi-a` or `--inflow FILE` (RON, or a CSV table read with
/// the velocity profile and interpolation given), and the name of its source for messages.
pub(crate) fn read_inflow(
    phi0: Option<f64>,
    psi_a: Option<f64>,
    path: Option<&str>,
    velocity: Option<&segflux_generic::VelocityProfile>,
    interpolation: Option<InterpolationArg>,
) -> Result<(Inflow, String), Box<dyn std::error::Error>> {
    let is_table = path.is_some_and(|p| p.to_ascii_lowercase().ends_with(".csv"));
    if interpolation.is_some() && !is_table {
        return Err(crate::commands::ignored(
            "interpolation",
            "it reads a tabulated inflow (--inflow FILE.csv) between its samples",
        )
        .into());
    }
    Ok(match (phi0, psi_a, path) {
        (Some(phi0), _, _) => (Inflow::Homogeneous { phi0 }, "--phi0".to_string()),
        (_, Some(psi_a), _) => (Inflow::Graded { psi_a }, "--psi-a".to_string()),
        (_, _, Some(path)) => (
            Inflow::from_file(
                path,
                velocity,
                interpolation.map_or_else(Default::default, Into::into),
            )?,
            path.to_string(),
        ),
        _ => return Err("one of --phi0, --psi-a, --inflow is required".into()),
    })
}

/// Where the cells of a run with a velocity profile lie.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum GridArg {
    /// Uniform in psi (mapped coordinates).
    Mapped,
    /// Uniform in z (physical coordinates).
    Physical,
}

impl From<GridArg> for Placement {
    fn from(g: GridArg) -> Self {
        match g {
            GridArg::Mapped => Placement::Mapped,
            GridArg::Physical => Placement::Physical,
        }
    }
}

/// `segflux simulate ...`.
#[derive(Args)]
#[command(group(ArgGroup::new("inflow_kind").required(true).args(["phi0", "psi_a", "inflow"])))]
pub struct SimulateArgs {
    #[command(flatten)]
    pub flux: crate::flux_arg::FluxSource,
    /// Set a family parameter, NAME=VALUE (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Homogeneous inflow phi0 in [0, 1], (5.1).
    #[arg(long, allow_hyphen_values = true)]
    pub phi0: Option<f64>,
    /// Normally graded inflow (6.1): phi = 0 below psi_A, 1 above.
    #[arg(long = "psi-a", allow_hyphen_values = true)]
    pub psi_a: Option<f64>,
    /// Inflow profile from a RON file: Homogeneous(phi0: X), Graded(psi_a: X),
    /// Layers([(top: PSI, phi: X), ...]) or Formula("... psi ..."); or a table from a CSV
    /// file (FILE.csv) with columns psi,phi (or z,phi with --velocity), ascending, covering
    /// [0, 1].
    #[arg(long, value_name = "FILE")]
    pub inflow: Option<String>,
    /// How a CSV inflow table is read between its samples: linear, or constant (each value
    /// holds up to the next sample) [default: linear].
    #[arg(long, value_enum)]
    pub interpolation: Option<InterpolationArg>,
    /// Segregation number S_r > 0, (2.19a).
    #[arg(long, allow_hyphen_values = true)]
    pub sr: f64,
    /// Diffusive-remixing number D_r >= 0, (2.19b): a number or a formula in phi.
    #[arg(long, allow_hyphen_values = true, default_value = "0")]
    pub dr: String,
    /// Number of cells across the depth.
    #[arg(long)]
    pub cells: usize,
    /// March from xi = 0 to this station.
    #[arg(long = "xi-end", allow_hyphen_values = true)]
    pub xi_end: f64,
    /// 1: Godunov; 2: MUSCL + SSP Runge-Kutta.
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u8).range(1..=2))]
    pub order: u8,
    /// Slope limiter of the second-order scheme [default: van-leer].
    #[arg(long, value_enum)]
    pub limiter: Option<LimiterArg>,
    /// Step as a fraction of the stability limit, in (0, 1].
    #[arg(long, default_value_t = segflux_fv::solver::DEFAULT_CFL, allow_hyphen_values = true)]
    pub cfl: f64,
    /// Also keep the profiles at these stations (comma-separated) for --csv.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub stations: Vec<f64>,
    /// Write the field at the stations and xi-end as CSV to this file: `xi,psi,phi`, or
    /// `x,z,psi,phi` with `--velocity` (the columns of `segflux field`).
    #[arg(long, value_name = "FILE")]
    pub csv: Option<std::path::PathBuf>,
    /// March in physical coordinates: cells uniform in z, mapped to psi through this
    /// velocity profile (bagnold, plug, exponential:BETA, linear:SLIP, or a RON file).
    #[arg(long)]
    pub velocity: Option<String>,
    /// With --velocity: `mapped` marches cells uniform in psi (4.2), placed in z by the
    /// inverse map (fast: the step is that of plug flow); `physical` cells uniform in z
    /// (the base cell is thin in psi where u(0) = 0, and sets a much smaller step)
    /// [default: mapped].
    #[arg(long, value_enum)]
    pub grid: Option<GridArg>,
    /// Largest number of steps the run may take.
    #[arg(long = "max-steps", default_value_t = segflux_fv::solver::DEFAULT_MAX_STEPS)]
    pub max_steps: usize,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Run a simulation.
pub fn simulate(args: &SimulateArgs) -> Result<String, Box<dyn std::error::Error>> {
    check_flags(args)?;
    let flux = args.flux.member(&args.set)?;
    let profile = args
        .velocity
        .as_deref()
        .map(segflux_generic::VelocityProfile::parse)
        .transpose()?;
    let (inflow, source) = read_inflow(
        args.phi0,
        args.psi_a,
        args.inflow.as_deref(),
        profile.as_ref(),
        args.interpolation,
    )?;
    let mut setup = Setup::new(inflow, &source, args.sr, args.cells, args.xi_end);
    setup.diffusivity = Diffusivity::parse(&args.dr)?;
    if args.order == 1 {
        setup.order = Order::First;
    }
    setup.limiter = args.limiter.map(Into::into);
    setup.cfl = args.cfl;
    setup.max_steps = args.max_steps;
    setup.velocity = profile;
    setup.placement = args.grid.map(Into::into);
    setup.stations = args.stations.clone();
    let limiter = setup.limiter();

    // A progress bar on stderr, for long runs on a terminal only.
    let bar = (std::io::stderr().is_terminal()
        && args.xi_end.is_finite()
        && args.sr.is_finite()
        && estimated_work(args) > PROGRESS_MIN_WORK)
        .then(|| {
            let pb = indicatif::ProgressBar::with_draw_target(
                Some(1000),
                indicatif::ProgressDrawTarget::stderr(),
            );
            crate::output::march_style(&pb, "simulate", args.xi_end);
            pb
        });
    let mut last_tick = 0u64;
    let xi_end = args.xi_end;
    let mut progress = |xi: f64| {
        if let Some(pb) = &bar {
            let tick = ((xi / xi_end) * 1000.0) as u64;
            if tick > last_tick {
                last_tick = tick;
                pb.set_position(tick);
            }
        }
    };
    let result = setup.run(&flux, &mut progress);
    if let Some(pb) = &bar {
        pb.finish_and_clear();
    }
    let Outcome {
        run,
        l1_error: l1,
        exact_unavailable,
        balance_l1_error: balance_l1,
    } = result?;
    let exact_note = exact_unavailable.map(|e| crate::flags::message(&e));
    let diffusivity = &setup.diffusivity;

    if let Some(path) = &args.csv {
        std::fs::write(path, field_csv(&run, args.velocity.is_some()))
            .map_err(|e| format!("cannot write `{}`: {e}", path.display()))?;
    }

    let s = &run.stats;
    if args.json {
        let last = run.last();
        let v = json!({
            "flux": crate::output::flux_json(&flux),
            "sr": num(args.sr),
            "dr": match diffusivity {
                Diffusivity::Constant(d) => num(*d),
                Diffusivity::None => num(0.0),
                other => Value::String(other.describe()),
            },
            "cells": args.cells,
            "order": args.order,
            "limiter": LimiterArg::from(limiter).to_possible_value().map(|v| v.get_name().to_string()),
            "cfl": num(args.cfl),
            "xi_end": num(args.xi_end),
            "steps": s.steps,
            "step": num(s.step),
            "mass_inflow": num(s.mass_inflow),
            "mass": num(s.mass),
            "mass_drift": num(s.mass_drift),
            "max_step_mass_change": num(s.max_step_mass_change),
            "march_phi_min": num(s.phi_min),
            "march_phi_max": num(s.phi_max),
            "l1_error": l1.map_or(Value::Null, num),
            "balance_l1_error": balance_l1.map_or(Value::Null, num),
            "exact_unavailable": exact_note.map_or(Value::Null, Value::String),
            "profile": {
                "xi": num(last.xi),
                "psi": run.grid.psi_centres().iter().map(|&p| num(p)).collect::<Vec<_>>(),
                "phi": last.phi.iter().map(|&p| num(p)).collect::<Vec<_>>(),
            },
        });
        Ok(format!("{v}\n"))
    } else {
        let mut out = format!(
            "{} | S_r = {} | D_r = {} | {} cells, order {} ({:?}), CFL {}\n\
             marched to xi = {} in {} steps of {:.3e}\n\
             mass {} (inflow {}), largest drift {:.2e}, largest change in one step {:.2e}\n\
             phi in [{}, {}]\n",
            segflux_generic::Flux::name(&flux),
            args.sr,
            diffusivity.describe(),
            args.cells,
            args.order,
            limiter,
            args.cfl,
            args.xi_end,
            s.steps,
            s.step,
            Num(s.mass),
            Num(s.mass_inflow),
            s.mass_drift,
            s.max_step_mass_change,
            Num(s.phi_min),
            Num(s.phi_max)
        );
        if let Some(b) = balance_l1 {
            out.push_str(&format!(
                "L1 distance to the fully developed balance S_r F = -D_r dphi/dz: {b:.6e}\n"
            ));
        }
        match (l1, exact_note) {
            (Some(e), _) => out.push_str(&format!("L1 distance to the exact solution: {e:.6e}\n")),
            (None, Some(note)) => out.push_str(&format!("no exact comparison: {note}\n")),
            _ => {}
        }
        Ok(out)
    }
}

/// The kept profiles as CSV, in the columns of `segflux field`: `xi,psi,phi` in mapped
/// coordinates, `x,z,psi,phi` in physical ones (with `--velocity`; x = xi, (4.2)).
fn field_csv(run: &segflux_fv::Run, physical: bool) -> String {
    let mut s = String::from(if physical {
        "x,z,psi,phi\n"
    } else {
        "xi,psi,phi\n"
    });
    let (psi, z) = (run.grid.psi_centres(), run.grid.z_centres());
    for st in &run.stations {
        for (j, phi) in st.phi.iter().enumerate() {
            if physical {
                s.push_str(&format!("{},{},{},{phi}\n", st.xi, z[j], psi[j]));
            } else {
                s.push_str(&format!("{},{},{phi}\n", st.xi, psi[j]));
            }
        }
    }
    s
}

/// Refuse flags that would do nothing on the command line (the settings of the run itself
/// are checked by [`Setup::validate`]).
fn check_flags(args: &SimulateArgs) -> Result<(), segflux_generic::Error> {
    if !args.stations.is_empty() && args.csv.is_none() {
        return Err(crate::commands::ignored(
            "stations",
            "the profiles at the stations are written only with --csv FILE",
        ));
    }
    Ok(())
}

/// Cell updates a run will take, for deciding whether to draw a progress bar.
fn estimated_work(args: &SimulateArgs) -> f64 {
    // S_r max|F'| is at most ~2 S_r for normalised fluxes; an estimate is enough here.
    let n = args.cells as f64;
    let per_step = if args.order == 1 { 1.0 } else { 4.0 };
    args.xi_end * 2.0 * args.sr * n / args.cfl.max(1e-3) * n * per_step
}
