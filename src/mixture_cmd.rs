//! `segflux mixture analyse|simulate`: polydisperse mixtures (segflux-mix).
//!
//! ```text
//! segflux mixture analyse  --mixture M.ron [--set k=v]... [--divisions M] [--samples FILE.csv] [--json]
//! segflux mixture simulate --mixture M.ron [--set k=v]... --inflow I.ron --sr S --cells N --xi-end X
//!                          [--order 1|2] [--dr D] [--allow-elliptic] [--velocity V [--grid G]]
//!                          [--limiter L] [--cfl C] [--max-steps N] [--json] [--csv FILE [--stations XI,...]]
//! ```
//! `analyse` JSON: `mixture` {`name`, `species`, `parameters`}, `hyperbolic`,
//! `elliptic_fraction`, `most_elliptic` (composition or null), `umbilic` (list of
//! {`composition`, `speed`, `diagonalisable`, `found_on`}), and `divisions`, `counts`,
//! `most_elliptic_imaginary`, `coincident_segments`, `speed_range`.
//!
//! `simulate` JSON: `mixture`, `species`, `xi`, `profile` {`psi`, `phi`: one array per
//! species}, `mass` and `mass_inflow` (per species), `mass_drift`, `elliptic` (null, or
//! {`xi`, `psi`, `cell`, `composition`, `imaginary`}), and the run's details (`steps`,
//! `sum_error`, `observables`, `mass_along_xi`, `exact`, ...).
//!
//! `--allow-elliptic`: continue through compositions with complex wave speeds instead of
//! stopping; only with `--dr` > 0 (diffusion makes the problem well posed there). The first
//! elliptic state met is still reported in `elliptic`.

use std::io::IsTerminal;

use clap::{Args, Subcommand};
use serde_json::{json, Value};

use segflux_mix::{
    analyse_checked, load_mixture, Error as MixError, MixInflow, MixRun, Mixture, Order, Outcome,
    Setup,
};

use crate::flags::Flags;

use crate::output::{num, opt};
use crate::simulate_cmd::{GridArg, LimiterArg};

/// Draw a progress bar only for runs of more than this many cell-species updates (~1 s).
const PROGRESS_MIN_WORK: f64 = 5e7;

/// `segflux mixture ...`.
#[derive(Args)]
pub struct MixtureArgs {
    #[command(subcommand)]
    pub command: MixtureCommand,
}

/// The mixture subcommands.
#[derive(Subcommand)]
pub enum MixtureCommand {
    /// The hyperbolicity map: wave speeds over the simplex, elliptic regions, umbilic points.
    Analyse(MixAnalyseArgs),
    /// March the N-species segregation equations with finite volumes.
    Simulate(MixSimulateArgs),
}

/// Options shared by both mixture commands.
#[derive(Args)]
pub struct MixtureFileArgs {
    /// The mixture file (RON: species smallest first, pairs, parameters).
    #[arg(long)]
    pub mixture: String,
    /// Set a mixture parameter, NAME=VALUE (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// `segflux mixture analyse`.
#[derive(Args)]
pub struct MixAnalyseArgs {
    #[command(flatten)]
    pub file: MixtureFileArgs,
    /// Lattice divisions M (compositions k / M) [default: 200 for three species, ~20 000
    /// compositions beyond].
    #[arg(long)]
    pub divisions: Option<usize>,
    /// Write every lattice composition with its class and wave speeds as CSV.
    #[arg(long, value_name = "FILE")]
    pub samples: Option<std::path::PathBuf>,
}

/// `segflux mixture simulate`.
#[derive(Args)]
pub struct MixSimulateArgs {
    #[command(flatten)]
    pub file: MixtureFileArgs,
    /// Inflow composition profile (RON): Uniform([..]) or Layers([(top: PSI, phi: [..]), ..]).
    #[arg(long, value_name = "FILE")]
    pub inflow: String,
    /// Segregation number S_r > 0, (2.19a).
    #[arg(long, allow_hyphen_values = true)]
    pub sr: f64,
    /// Diffusive-remixing number D_r >= 0, (2.19b), the same for every species.
    #[arg(long, allow_hyphen_values = true, default_value_t = 0.0)]
    pub dr: f64,
    /// Continue through elliptic states (complex wave speeds) instead of stopping; needs
    /// --dr > 0.
    #[arg(long = "allow-elliptic")]
    pub allow_elliptic: bool,
    /// Number of cells across the depth.
    #[arg(long)]
    pub cells: usize,
    /// March from xi = 0 to this station.
    #[arg(long = "xi-end", allow_hyphen_values = true)]
    pub xi_end: f64,
    /// 1: HLL, forward Euler; 2: MUSCL (one slope factor for all species) + SSP Runge-Kutta.
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u8).range(1..=2))]
    pub order: u8,
    /// Slope limiter of the second-order scheme [default: van-leer].
    #[arg(long, value_enum)]
    pub limiter: Option<LimiterArg>,
    /// Step as a fraction of the positivity limit, in (0, 1].
    #[arg(long, default_value_t = segflux_mix::solver::DEFAULT_CFL, allow_hyphen_values = true)]
    pub cfl: f64,
    /// Largest number of steps the run may take.
    #[arg(long = "max-steps", default_value_t = segflux_mix::solver::DEFAULT_MAX_STEPS)]
    pub max_steps: usize,
    /// Velocity profile for physical coordinates (bagnold, plug, exponential:BETA,
    /// linear:SLIP, or a RON file).
    #[arg(long)]
    pub velocity: Option<String>,
    /// With --velocity: `mapped` (cells uniform in psi, the default) or `physical` (cells
    /// uniform in z).
    #[arg(long, value_enum)]
    pub grid: Option<GridArg>,
    /// Write the profiles at the stations and xi-end as CSV: `xi,psi,phi_NAME...`, or
    /// `x,z,psi,phi_NAME...` with --velocity.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<std::path::PathBuf>,
    /// Also keep the profiles at these stations (comma-separated) for --csv.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub stations: Vec<f64>,
}

/// Run a mixture command.
pub fn run(args: &MixtureArgs) -> Result<String, Box<dyn std::error::Error>> {
    match &args.command {
        MixtureCommand::Analyse(a) => analyse(a),
        MixtureCommand::Simulate(a) => simulate(a),
    }
}

/// `mixture` {`name`, `species`, `parameters`} for the JSON.
fn mixture_json(mix: &Mixture) -> Value {
    let params: serde_json::Map<String, Value> = mix
        .parameters()
        .iter()
        .map(|(k, v)| (k.clone(), num(*v)))
        .collect();
    json!({ "name": mix.name(), "species": mix.species(), "parameters": params })
}

fn composition_json(phi: &[f64]) -> Value {
    Value::Array(phi.iter().map(|&p| num(p)).collect())
}

/// A composition as `fine = 0.2, medium = 0.3, ...`.
fn composition_text(mix: &Mixture, phi: &[f64]) -> String {
    mix.species()
        .iter()
        .zip(phi)
        .map(|(s, p)| format!("{s} = {}", crate::output::text(*p)))
        .collect::<Vec<_>>()
        .join(", ")
}

fn analyse(args: &MixAnalyseArgs) -> Result<String, Box<dyn std::error::Error>> {
    let mix = load_mixture(&args.file.mixture, &args.file.set)?;
    let h = analyse_checked(&mix, args.divisions)?;
    if let Some(path) = &args.samples {
        let mut s = String::from("class");
        for name in mix.species() {
            s.push_str(&format!(",phi_{name}"));
        }
        for i in 1..mix.len() {
            s.push_str(&format!(",re_{i},im_{i}"));
        }
        s.push('\n');
        for p in &h.samples {
            s.push_str(p.class.as_str());
            for c in &p.composition {
                s.push_str(&format!(",{c}"));
            }
            for (re, im) in &p.speeds {
                s.push_str(&format!(",{re},{im}"));
            }
            s.push('\n');
        }
        std::fs::write(path, s).map_err(|e| format!("cannot write `{}`: {e}", path.display()))?;
    }
    let umbilic: Vec<Value> = h
        .umbilic
        .iter()
        .map(|u| {
            json!({
                "composition": composition_json(&u.composition),
                "speed": num(u.speed),
                "diagonalisable": u.diagonalisable,
                "found_on": u.found_on,
            })
        })
        .collect();
    if args.file.json {
        let v = json!({
            "mixture": mixture_json(&mix),
            "hyperbolic": h.hyperbolic,
            "elliptic_fraction": num(h.elliptic_fraction),
            "most_elliptic": h.most_elliptic.as_ref().map_or(Value::Null, |m| composition_json(&m.composition)),
            "most_elliptic_imaginary": opt(h.most_elliptic.as_ref().map(|m| m.imaginary)),
            "umbilic": umbilic,
            "coincident_segments": h.coincident_segments.iter().map(|(a, b)| json!([composition_json(a), composition_json(b)])).collect::<Vec<_>>(),
            "divisions": h.divisions,
            "counts": {
                "strictly_hyperbolic": h.counts[0],
                "non_strictly_hyperbolic": h.counts[1],
                "elliptic": h.counts[2],
            },
            "speed_range": [num(h.speed_range.0), num(h.speed_range.1)],
        });
        return Ok(format!("{v}\n"));
    }
    let mut out = format!(
        "mixture {} ({}), {} lattice compositions (divisions {})\n\
         strictly hyperbolic {}, non-strictly hyperbolic {}, elliptic {}\n\
         wave speeds (S_r = 1) in [{}, {}]\n",
        mix.name(),
        mix.species().join(", "),
        h.samples.len(),
        h.divisions,
        h.counts[0],
        h.counts[1],
        h.counts[2],
        crate::output::text(h.speed_range.0),
        crate::output::text(h.speed_range.1),
    );
    if h.hyperbolic {
        out.push_str("hyperbolic: no composition sampled has complex wave speeds\n");
    } else {
        out.push_str(&format!(
            "elliptic fraction of the simplex: {}\n",
            crate::output::text(h.elliptic_fraction)
        ));
        if let Some(m) = &h.most_elliptic {
            out.push_str(&format!(
                "most elliptic: {} (imaginary part {})\n",
                composition_text(&mix, &m.composition),
                crate::output::text(m.imaginary)
            ));
        }
    }
    for u in &h.umbilic {
        out.push_str(&format!(
            "coinciding speeds {} at {} ({})\n",
            crate::output::text(u.speed),
            composition_text(&mix, &u.composition),
            if u.diagonalisable {
                "umbilic: the Jacobian is a multiple of the identity"
            } else {
                "a Jordan block"
            }
        ));
    }
    for (a, b) in &h.coincident_segments {
        out.push_str(&format!(
            "speeds coincide along the edge from {} to {}\n",
            composition_text(&mix, a),
            composition_text(&mix, b)
        ));
    }
    Ok(out)
}

/// Refuse a flag that only the command line has and that would do nothing here; the
/// rest is checked by segflux-mix's [`Setup::validate`].
fn check_flags(args: &MixSimulateArgs) -> Result<(), segflux_generic::Error> {
    if !args.stations.is_empty() && args.csv.is_none() {
        return Err(crate::commands::ignored(
            "--stations",
            "the profiles at the stations are written only with --csv FILE",
        ));
    }
    Ok(())
}

/// The march's set-up from the flags.
fn setup(args: &MixSimulateArgs) -> Result<Setup, Box<dyn std::error::Error>> {
    let mut setup = Setup::new(args.sr, args.cells, args.xi_end);
    setup.dr = args.dr;
    if args.order == 1 {
        setup.order = Order::First;
    }
    setup.limiter = args.limiter.map(Into::into);
    setup.cfl = args.cfl;
    setup.max_steps = args.max_steps;
    setup.allow_elliptic = args.allow_elliptic;
    setup.velocity = args
        .velocity
        .as_deref()
        .map(segflux_generic::VelocityProfile::parse)
        .transpose()?;
    setup.placement = args.grid.map(Into::into);
    setup.stations = args.stations.clone();
    Ok(setup)
}

fn simulate(args: &MixSimulateArgs) -> Result<String, Box<dyn std::error::Error>> {
    check_flags(args)?;
    let mix = load_mixture(&args.file.mixture, &args.file.set)?;
    let n = mix.len();
    let setup = setup(args)?;
    setup.validate(&mix).map_err(|e| e.message_with(&Flags))?;
    let inflow = MixInflow::load(&args.inflow, n)?;
    let limiter_arg = LimiterArg::from(setup.limiter());
    let work = args.xi_end.max(0.0) * args.sr.max(0.0) * (args.cells as f64).powi(2) * n as f64;
    let bar = (std::io::stderr().is_terminal() && work.is_finite() && work > PROGRESS_MIN_WORK)
        .then(|| {
            let pb = indicatif::ProgressBar::with_draw_target(
                Some(1000),
                indicatif::ProgressDrawTarget::stderr(),
            );
            crate::output::march_style(&pb, "mixture simulate", args.xi_end);
            pb
        });
    let xi_end = args.xi_end;
    let mut last_tick = 0u64;
    let mut progress = |xi: f64| {
        if let Some(pb) = &bar {
            let tick = ((xi / xi_end) * 1000.0) as u64;
            if tick > last_tick {
                last_tick = tick;
                pb.set_position(tick);
            }
        }
    };
    let result = setup.run(&mix, &inflow, &mut progress);
    if let Some(pb) = &bar {
        pb.finish_and_clear();
    }
    let Outcome {
        run,
        exact,
        exact_unavailable,
    } = match result {
        Ok(r) => r,
        Err(MixError::Elliptic {
            xi,
            psi,
            composition,
            imaginary,
            ..
        }) => {
            return Err(format!(
                "the march reached an elliptic state at xi = {}, psi = {}: {composition} has complex wave speeds (imaginary part {}); marching there is ill-posed without diffusion. Rerun with --dr > 0 and --allow-elliptic to continue, or check the pair rates with `segflux mixture analyse`",
                crate::output::text(xi),
                crate::output::text(psi),
                crate::output::text(imaginary)
            )
            .into())
        }
        Err(e) => return Err(e.message_with(&Flags).into()),
    };
    let exact = exact.map(|c| {
        json!({
            "l1": num(c.l1),
            "l1_species": composition_json(&c.l1_species),
            "purity_distance": composition_json(&c.purity_distance),
            "meet": [num(c.meet.0), num(c.meet.1)],
        })
    });
    let exact_note = exact_unavailable.map(|e| e.message_with(&Flags));

    if let Some(path) = &args.csv {
        std::fs::write(path, field_csv(&run, args.velocity.is_some()))
            .map_err(|e| format!("cannot write `{}`: {e}", path.display()))?;
    }
    let s = &run.stats;
    let obs = &run.observables;
    let last = run.last();
    if args.file.json {
        let species_profiles: Vec<Value> = (0..n)
            .map(|k| {
                Value::Array(
                    last.species(k, n)
                        .into_iter()
                        .map(num)
                        .collect::<Vec<Value>>(),
                )
            })
            .collect();
        let mut profile = json!({
            "psi": run.grid.psi_centres().iter().map(|&p| num(p)).collect::<Vec<_>>(),
            "phi": species_profiles,
        });
        if args.velocity.is_some() {
            profile["z"] = Value::Array(run.grid.z_centres().iter().map(|&p| num(p)).collect());
        }
        let v = json!({
            "mixture": mixture_json(&mix),
            "species": mix.species(),
            "xi": num(last.xi),
            "profile": profile,
            "mass": composition_json(&s.mass),
            "mass_inflow": composition_json(&s.mass_inflow),
            "mass_drift": num(s.mass_drift),
            "elliptic": run.elliptic.as_ref().map_or(Value::Null, |e| json!({
                "xi": num(e.xi),
                "psi": num(e.psi),
                "cell": e.cell,
                "composition": composition_json(&e.composition),
                "imaginary": num(e.imaginary),
            })),
            "elliptic_steps": s.elliptic_steps,
            "sr": num(args.sr),
            "dr": num(args.dr),
            "cells": args.cells,
            "order": args.order,
            "limiter": if args.order == 1 { Value::Null } else {
                Value::String(clap::ValueEnum::to_possible_value(&limiter_arg).map(|v| v.get_name().to_string()).unwrap_or_default())
            },
            "cfl": num(args.cfl),
            "steps": s.steps,
            "retries": s.retries,
            "step_range": [num(s.step_range.0.min(s.step_range.1)), num(s.step_range.1)],
            "sum_error": num(s.sum_error),
            "march_phi_min": num(s.phi_min),
            "negative_flushes": s.negative_flushes,
            "observables": {
                "layers": obs.layers.iter().map(|l| json!({
                    "species": mix.species()[l.species],
                    "bottom": num(l.bottom),
                    "top": num(l.top),
                })).collect::<Vec<_>>(),
                "layers_determined": obs.determined,
                "purity_distance": obs.purity_distance.iter().map(|d| opt(*d)).collect::<Vec<_>>(),
                "deviation": composition_json(&obs.deviation),
                "purity_threshold": num(obs.purity_threshold),
                "order": obs.order.iter().map(|&k| mix.species()[k].clone()).collect::<Vec<_>>(),
                "centre_of_mass": obs.centre_of_mass.iter().map(|c| opt(*c)).collect::<Vec<_>>(),
            },
            "mass_along_xi": {
                "xi": run.mass_history.iter().map(|h| num(h.0)).collect::<Vec<_>>(),
                "mass": (0..n).map(|k| Value::Array(run.mass_history.iter().map(|h| num(h.1[k])).collect())).collect::<Vec<_>>(),
            },
            "exact": exact.clone().unwrap_or(Value::Null),
            "exact_unavailable": exact_note.clone().map_or(Value::Null, Value::String),
        });
        return Ok(format!("{v}\n"));
    }
    let mut out = format!(
        "mixture {} ({}) | S_r = {} | D_r = {} | {} cells, order {}, CFL {}\n\
         marched to xi = {} in {} steps ({} repeated)\n\
         mass per species {} (inflow {}), largest drift {:.2e}; largest |sum - 1| {:.2e}; smallest phi {}\n",
        mix.name(),
        mix.species().join(", "),
        crate::output::text(args.sr),
        crate::output::text(args.dr),
        args.cells,
        args.order,
        crate::output::text(args.cfl),
        crate::output::text(args.xi_end),
        s.steps,
        s.retries,
        composition_text(&mix, &s.mass),
        composition_text(&mix, &s.mass_inflow),
        s.mass_drift,
        s.sum_error,
        crate::output::text(s.phi_min),
    );
    if let Some(e) = &run.elliptic {
        out.push_str(&format!(
            "elliptic state first met at xi = {}, psi = {}: {} (continued with D_r > 0 for {} steps)\n",
            crate::output::text(e.xi),
            crate::output::text(e.psi),
            composition_text(&mix, &e.composition),
            s.elliptic_steps
        ));
    }
    out.push_str("final layers from the base (predicted):");
    for l in &obs.layers {
        out.push_str(&format!(
            " {} [{}, {}]",
            mix.species()[l.species],
            crate::output::text(l.bottom),
            crate::output::text(l.top)
        ));
    }
    out.push('\n');
    for (k, d) in obs.purity_distance.iter().enumerate() {
        out.push_str(&format!(
            "  {}: final layer pure {}\n",
            mix.species()[k],
            d.map_or("not by xi-end".to_string(), |x| format!(
                "from xi = {}",
                crate::output::text(x)
            ))
        ));
    }
    if let Some(note) = exact_note {
        out.push_str(&format!("no exact comparison: {note}\n"));
    }
    if let Some(Value::Object(e)) = &exact {
        if let Some(l1) = e.get("l1").and_then(Value::as_f64) {
            out.push_str(&format!(
                "L1 distance to the exact ternary solution (all species): {l1:.6e}\n"
            ));
        }
    }
    Ok(out)
}

/// The kept profiles as CSV: `xi,psi,phi_NAME...` (mapped) or `x,z,psi,phi_NAME...`
/// (with --velocity; x = xi, (4.2)).
fn field_csv(run: &MixRun, physical: bool) -> String {
    let n = run.species.len();
    let mut s = String::from(if physical { "x,z,psi" } else { "xi,psi" });
    for name in &run.species {
        s.push_str(&format!(",phi_{name}"));
    }
    s.push('\n');
    let (psi, z) = (run.grid.psi_centres(), run.grid.z_centres());
    for st in &run.stations {
        for j in 0..run.grid.cells() {
            if physical {
                s.push_str(&format!("{},{},{}", st.xi, z[j], psi[j]));
            } else {
                s.push_str(&format!("{},{}", st.xi, psi[j]));
            }
            for k in 0..n {
                s.push_str(&format!(",{}", st.phi[j * n + k]));
            }
            s.push('\n');
        }
    }
    s
}
