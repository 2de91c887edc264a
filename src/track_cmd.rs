//! `segflux track`: wave-front tracking (segflux-track) for any flux and any inflow.
//!
//! ```text
//! segflux track --flux F [--set k=v]... --sr S (--phi0 X | --psi-a X | --inflow FILE)
//!               --delta D --xi-end X [--json] [--at XI,PSI]... [--fronts FILE.csv]
//!               [--stations XI,...] [--csv FILE]
//! ```
//! JSON keys: `fronts` (number of fronts created), `interactions` (number of collisions
//! resolved), `mass_drift` (largest relative change of the integral of phi over psi in
//! [0, 1] from the inflow's, over `segflux_track::MASS_STATIONS` stations from 0 to xi-end), `at` (with `--at`), and
//! `flux`, `sr`, `delta`, `nodes`, `xi_end`, `mass_inflow`, `fronts_at_end`, `groups`
//! ({`centred_fan`, `non_centred_fan`, `shock`}: counts). `--fronts FILE.csv` writes every
//! front: geometry, states, kind, group and the events that created and ended it.

use clap::{ArgGroup, Args};
use serde_json::{json, Value};

use segflux_fv::Inflow;
use segflux_generic::Flux;
use segflux_track::{solve, solve_capped, GroupKind};

use crate::output::num;

/// Which engine `segflux field` uses.
#[derive(Copy, Clone, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum FieldEngine {
    /// The exact constructions of sections 5 and 6.
    Exact,
    /// Front tracking (segflux-track), with `--delta`.
    Track,
}

/// Front tracking for `segflux field --engine track` and `segflux plot --engine track`,
/// under the caps of `segflux track` (the node table's memory, [`segflux_track::MAX_COUNT`]
/// fronts and interactions) and, below those, `cap` fronts and interactions.
pub fn track_for_field(
    flux: &dyn Flux,
    sr: f64,
    inflow: &Inflow,
    delta: Option<f64>,
    xi_end: f64,
    cap: usize,
) -> Result<segflux_track::TrackSolution, Box<dyn std::error::Error>> {
    let delta =
        delta.ok_or("--engine track needs --delta D (node spacing of F_delta, in (0, 0.1])")?;
    Ok(solve_capped(flux, sr, inflow, delta, xi_end, cap)?)
}

/// The tracked concentration on a grid (the same layout as the exact engine's
/// `Solution::field`), calling `done(i)` after station `i`.
pub fn field(
    sol: &segflux_track::TrackSolution,
    grid: &segflux_generic::Grid,
    done: impl FnMut(usize),
) -> Result<segflux_generic::FieldValues, Box<dyn std::error::Error>> {
    Ok(segflux_generic::FieldValues {
        xi: grid.xi().to_vec(),
        psi: grid.psi().to_vec(),
        z: grid.z().map(<[f64]>::to_vec),
        phi: sol.phi_on_grid(grid.xi(), grid.psi(), done)?,
    })
}

/// `segflux track ...`.
#[derive(Args)]
#[command(group(ArgGroup::new("inflow_kind").required(true).args(["phi0", "psi_a", "inflow"])))]
pub struct TrackArgs {
    #[command(flatten)]
    pub flux: crate::flux_arg::FluxSource,
    /// Set a family parameter, NAME=VALUE (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Segregation number S_r > 0, (2.19a).
    #[arg(long, allow_hyphen_values = true)]
    pub sr: f64,
    /// Homogeneous inflow phi0 in [0, 1], (5.1).
    #[arg(long, allow_hyphen_values = true)]
    pub phi0: Option<f64>,
    /// Normally graded inflow (6.1): phi = 0 below psi_A, 1 above.
    #[arg(long = "psi-a", allow_hyphen_values = true)]
    pub psi_a: Option<f64>,
    /// Inflow profile from a RON file, as for `simulate`: Homogeneous(phi0: X),
    /// Graded(psi_a: X), Layers([(top: PSI, phi: X), ...]) or Formula("... psi ...").
    #[arg(long, value_name = "FILE")]
    pub inflow: Option<String>,
    /// How a CSV inflow table is read between its samples: linear, or constant (each value
    /// holds up to the next sample) [default: linear].
    #[arg(long, value_enum)]
    pub interpolation: Option<crate::simulate_cmd::InterpolationArg>,
    /// Velocity profile that maps the z column of a CSV inflow table to psi (bagnold, plug,
    /// exponential:BETA, linear:SLIP, or a RON file).
    #[arg(long)]
    pub velocity: Option<String>,
    /// Node spacing of the piecewise-linear flux F_delta, in (0, 0.1].
    #[arg(long, allow_hyphen_values = true)]
    pub delta: f64,
    /// Track from xi = 0 to this station.
    #[arg(long = "xi-end", allow_hyphen_values = true)]
    pub xi_end: f64,
    /// Also evaluate the concentration at XI,PSI (repeatable).
    #[arg(long = "at", value_name = "XI,PSI")]
    pub at: Vec<String>,
    /// Write every front (geometry, states, group, topology) as CSV to this file.
    #[arg(long, value_name = "FILE.csv")]
    pub fronts: Option<std::path::PathBuf>,
    /// Also write the profiles at these stations (comma-separated, in [0, xi-end]) with
    /// --csv.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub stations: Vec<f64>,
    /// Write the profiles at the stations and at xi-end as CSV to this file:
    /// `xi,psi_lo,psi_hi,phi`, one row per constant piece between fronts (the tracked
    /// profile exactly; the columns of binned `fit --profiles` data).
    #[arg(long, value_name = "FILE")]
    pub csv: Option<std::path::PathBuf>,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Run `segflux track`.
pub fn track(args: &TrackArgs) -> Result<String, Box<dyn std::error::Error>> {
    if !args.stations.is_empty() && args.csv.is_none() {
        return Err(crate::commands::ignored(
            "stations",
            "the profiles at the stations are written only with --csv FILE",
        )
        .into());
    }
    if let Some(&xi) = args
        .stations
        .iter()
        .find(|&&x| !(x >= 0.0 && x <= args.xi_end))
    {
        return Err(format!(
            "--stations: {xi} is outside the tracked range [0, --xi-end = {}]",
            args.xi_end
        )
        .into());
    }
    let flux = args.flux.member(&args.set)?;
    let is_table = args
        .inflow
        .as_deref()
        .is_some_and(|p| p.to_ascii_lowercase().ends_with(".csv"));
    if args.velocity.is_some() && !is_table {
        return Err(crate::commands::ignored(
            "velocity",
            "track marches in mapped coordinates; the profile only maps the z column of a \
             tabulated inflow (--inflow FILE.csv)",
        )
        .into());
    }
    let profile = args
        .velocity
        .as_deref()
        .map(segflux_generic::VelocityProfile::parse)
        .transpose()?;
    let inflow = match crate::simulate_cmd::read_inflow(
        args.phi0,
        args.psi_a,
        args.inflow.as_deref(),
        profile.as_ref(),
        args.interpolation,
    ) {
        Ok((inflow, _)) => inflow,
        Err(e) => {
            // A file's errors as segflux-track words them (`inflow FILE: line 3: ...`).
            let path = args.inflow.clone().unwrap_or_default();
            return Err(match e.downcast::<segflux_generic::Error>() {
                Ok(g) => segflux_track::inflow::file_error(&path, *g).into(),
                Err(e) => e,
            });
        }
    };
    let at = crate::riemann_cmd::parse_at_line(&args.at)?;
    let sol = solve(&flux, args.sr, &inflow, args.delta, args.xi_end)?;
    let drift = sol.run_mass_drift()?;
    let mut values = Vec::with_capacity(at.len());
    for &(xi, psi) in &at {
        values.push((xi, psi, sol.phi_at(xi, psi)?));
    }
    if let Some(path) = &args.fronts {
        std::fs::write(path, sol.fronts_csv())
            .map_err(|e| format!("cannot write `{}`: {e}", path.display()))?;
    }
    if let Some(path) = &args.csv {
        let mut stations = args.stations.clone();
        stations.push(args.xi_end);
        std::fs::write(path, profiles_csv(&sol, &stations)?)
            .map_err(|e| format!("cannot write `{}`: {e}", path.display()))?;
    }
    let count = |k: GroupKind| sol.groups.iter().filter(|g| g.kind == k).count();
    let alive = sol.fronts.iter().filter(|f| f.ended_by.is_none()).count();
    if args.json {
        let mut v = json!({
            "flux": crate::output::flux_json(&flux),
            "sr": num(args.sr),
            "delta": num(args.delta),
            "nodes": sol.flux_delta.intervals() + 1,
            "xi_end": num(args.xi_end),
            "fronts": sol.fronts.len(),
            "interactions": sol.interactions,
            "mass_drift": num(drift),
            "mass_inflow": num(sol.mass_inflow),
            "fronts_at_end": alive,
            "groups": {
                "centred_fan": count(GroupKind::CentredFan),
                "non_centred_fan": count(GroupKind::NonCentredFan),
                "shock": count(GroupKind::Shock),
            },
        });
        if !values.is_empty() {
            v["at"] = Value::Array(
                values
                    .iter()
                    .map(|&(xi, psi, phi)| json!({"xi": num(xi), "psi": num(psi), "phi": num(phi)}))
                    .collect(),
            );
        }
        return Ok(format!("{v}\n"));
    }
    let mut s = format!(
        "{} | S_r = {} | F_delta on {} nodes (delta = {})\n\
         tracked to xi = {}: {} fronts, {} interactions, {} fronts at the end\n\
         groups: {} centred fans, {} non-centred fans, {} shocks\n\
         mass {:.15} (inflow), largest relative drift {:.2e}\n",
        flux.name(),
        args.sr,
        sol.flux_delta.intervals() + 1,
        args.delta,
        args.xi_end,
        sol.fronts.len(),
        sol.interactions,
        alive,
        count(GroupKind::CentredFan),
        count(GroupKind::NonCentredFan),
        count(GroupKind::Shock),
        sol.mass_inflow,
        drift
    );
    for (xi, psi, phi) in values {
        s += &format!("phi({xi}, {psi}) = {phi}\n");
    }
    Ok(s)
}

/// The tracked profiles at `stations` as CSV, `xi,psi_lo,psi_hi,phi`: one row per constant
/// piece, in the order of the stations and upwards through the depth.
fn profiles_csv(
    sol: &segflux_track::TrackSolution,
    stations: &[f64],
) -> Result<String, segflux_track::Error> {
    let mut s = String::from("xi,psi_lo,psi_hi,phi\n");
    for &xi in stations {
        for p in sol.profile_at(xi)? {
            s.push_str(&format!("{xi},{},{},{}\n", p.psi_lo, p.psi_hi, p.phi));
        }
    }
    Ok(s)
}
