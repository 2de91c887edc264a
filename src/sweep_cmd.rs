//! `segflux sweep`: the exact solutions over a grid of flux parameters, inflows and S_r, on
//! all cores (segflux-generic's [`segflux_generic::study`]).
//!
//! ```text
//! segflux sweep --flux F [--set k=v]... --grid NAME=LO:HI:N [--grid ...]
//!               (--phi0 X | --psi-a X) [--sr S] [--json | --csv] [--threads N]
//! ```
//! A grid may also vary `sr`, `phi0` or `psi_a`. CSV: one row per case, the axis values,
//! `regime`, `xi_f`, `phi_f`, `phi_e`, the key points `NAME.xi,NAME.psi` that occur in any
//! case, and `error` (empty when the case solved). JSON: `flux`, `problem`, `axes`, `cases`.

use std::io::IsTerminal;

use clap::Args;
use serde_json::{json, Value};

use segflux_generic::study::{Axis, Case, Kind, Study};
use segflux_generic::FluxFamily;

use crate::output::{num, opt};

/// Draw a progress bar only for sweeps of more than this many cases (about a second).
const PROGRESS_MIN_CASES: usize = 200;
/// The key points in the order of the paper's figures.
const POINTS: [&str; 8] = ["A", "B", "C", "D", "E", "F", "G", "H"];

/// `segflux sweep ...`.
#[derive(Args)]
pub struct SweepArgs {
    #[command(flatten)]
    pub flux: crate::flux_arg::FluxSource,
    /// Set a family parameter, NAME=VALUE (repeatable), for every case.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// An axis NAME=LO:HI:N: N values from LO to HI inclusive (repeatable; the cases are the
    /// product, the first axis slowest). NAME is a family parameter, sr, phi0 or psi_a.
    #[arg(long = "grid", value_name = "NAME=LO:HI:N", required = true)]
    pub grid: Vec<String>,
    /// Homogeneous inflow phi0 for every case (or an axis phi0), section 5.
    #[arg(long, allow_hyphen_values = true, conflicts_with = "psi_a")]
    pub phi0: Option<f64>,
    /// Normally graded inflow psi_A for every case (or an axis psi_a), section 6.
    #[arg(long = "psi-a", allow_hyphen_values = true)]
    pub psi_a: Option<f64>,
    /// Segregation number S_r > 0 for every case (or an axis sr).
    #[arg(long, allow_hyphen_values = true)]
    pub sr: Option<f64>,
    /// Threads to solve on [default: all cores].
    #[arg(long)]
    pub threads: Option<usize>,
    /// Print one JSON object.
    #[arg(long, conflicts_with = "csv")]
    pub json: bool,
    /// Print CSV, one row per case.
    #[arg(long)]
    pub csv: bool,
}

/// Run a sweep.
pub fn sweep(args: &SweepArgs) -> Result<String, Box<dyn std::error::Error>> {
    let family = args.flux.family(&args.set)?;
    let mut fixed = family.parse_settings(&args.set)?;
    if let Some(p) = args.phi0 {
        fixed.push(("phi0".into(), p));
    }
    if let Some(p) = args.psi_a {
        fixed.push(("psi_a".into(), p));
    }
    let axes = args
        .grid
        .iter()
        .map(|g| Axis::parse(g))
        .collect::<Result<Vec<_>, _>>()?;
    let study = Study::new(family.clone(), fixed.clone(), axes, args.sr)?;
    let threads = match args.threads {
        Some(0) => return Err("--threads must be at least 1".into()),
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let bar = (std::io::stderr().is_terminal() && study.len() > PROGRESS_MIN_CASES).then(|| {
        let pb = indicatif::ProgressBar::with_draw_target(
            Some(study.len() as u64),
            indicatif::ProgressDrawTarget::stderr(),
        );
        pb.set_style(
            indicatif::ProgressStyle::with_template("sweep {bar:40} {pos}/{len} cases {eta}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        pb
    });
    let cases = study.run(threads, &|n| {
        if let Some(pb) = &bar {
            pb.set_position(n as u64);
        }
    });
    if let Some(pb) = &bar {
        pb.finish_and_clear();
    }
    let fixed: Vec<(String, f64)> = fixed
        .into_iter()
        .filter(|(n, _)| n != "phi0" && n != "psi_a")
        .collect();
    if args.json {
        Ok(format!("{}\n", to_json(&family, &fixed, &study, &cases)))
    } else if args.csv {
        Ok(to_csv(&study, &cases))
    } else {
        Ok(summary(&study, &cases))
    }
}

fn problem_name(study: &Study) -> &'static str {
    match study.kind() {
        Kind::Homogeneous => "homogeneous",
        Kind::Graded => "graded",
    }
}

fn to_json(family: &FluxFamily, fixed: &[(String, f64)], study: &Study, cases: &[Case]) -> Value {
    let params: serde_json::Map<String, Value> =
        fixed.iter().map(|(k, v)| (k.clone(), num(*v))).collect();
    let axes: Vec<Value> = study
        .axes()
        .iter()
        .map(|a| json!({"name": a.name, "lo": num(a.lo), "hi": num(a.hi), "n": a.n}))
        .collect();
    let rows: Vec<Value> = cases
        .iter()
        .map(|c| {
            let values: serde_json::Map<String, Value> = study
                .axes()
                .iter()
                .zip(&c.values)
                .map(|(a, v)| (a.name.clone(), num(*v)))
                .collect();
            match &c.outcome {
                Ok(s) => {
                    let points: serde_json::Map<String, Value> = s
                        .points
                        .iter()
                        .map(|(n, p)| (n.to_string(), json!({"xi": num(p.xi), "psi": num(p.psi)})))
                        .collect();
                    json!({
                        "values": values,
                        "regime": s.regime.as_str(),
                        "xi_f": num(s.xi_f),
                        "phi_f": opt(s.phi_f),
                        "phi_e": opt(s.phi_e),
                        "points": points,
                        "error": Value::Null,
                    })
                }
                Err(e) => json!({
                    "values": values,
                    "regime": Value::Null,
                    "xi_f": Value::Null,
                    "phi_f": Value::Null,
                    "phi_e": Value::Null,
                    "points": {},
                    "error": e.to_string(),
                }),
            }
        })
        .collect();
    json!({
        "flux": {"family": family.name(), "parameters": params},
        "problem": problem_name(study),
        "axes": axes,
        "cases": rows,
    })
}

/// A number in a CSV cell: shortest round-trip digits, `inf` for an infinite distance.
fn cell(x: f64) -> String {
    if x == f64::INFINITY {
        "inf".into()
    } else {
        format!("{x}")
    }
}

/// A text field for CSV: quoted, with inner quotes doubled, when it holds a comma, quote or
/// line break.
fn quoted(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

fn to_csv(study: &Study, cases: &[Case]) -> String {
    let present: Vec<&str> = POINTS
        .iter()
        .copied()
        .filter(|n| {
            cases.iter().any(|c| {
                c.outcome
                    .as_ref()
                    .is_ok_and(|s| s.points.iter().any(|(m, _)| m == n))
            })
        })
        .collect();
    let mut head: Vec<String> = study.axes().iter().map(|a| a.name.clone()).collect();
    head.extend(["regime", "xi_f", "phi_f", "phi_e"].map(String::from));
    for n in &present {
        head.push(format!("{n}.xi"));
        head.push(format!("{n}.psi"));
    }
    head.push("error".into());
    let mut out = head.join(",") + "\n";
    for c in cases {
        let mut row: Vec<String> = c.values.iter().map(|&v| cell(v)).collect();
        match &c.outcome {
            Ok(s) => {
                row.push(s.regime.as_str().into());
                row.push(cell(s.xi_f));
                row.push(s.phi_f.map(cell).unwrap_or_default());
                row.push(s.phi_e.map(cell).unwrap_or_default());
                for n in &present {
                    match s.points.iter().find(|(m, _)| m == n) {
                        Some((_, p)) => {
                            row.push(cell(p.xi));
                            row.push(cell(p.psi));
                        }
                        None => row.extend([String::new(), String::new()]),
                    }
                }
                row.push(String::new());
            }
            Err(e) => {
                row.extend(std::iter::repeat_n(String::new(), 4 + 2 * present.len()));
                row.push(quoted(&e.to_string()));
            }
        }
        out += &row.join(",");
        out.push('\n');
    }
    out
}

fn summary(study: &Study, cases: &[Case]) -> String {
    let mut counts: std::collections::BTreeMap<&str, usize> = Default::default();
    let mut failed = Vec::new();
    for c in cases {
        match &c.outcome {
            Ok(s) => *counts.entry(s.regime.as_str()).or_default() += 1,
            Err(e) => failed.push((c, e)),
        }
    }
    let axes: Vec<String> = study
        .axes()
        .iter()
        .map(|a| format!("{} = {}..{} ({})", a.name, a.lo, a.hi, a.n))
        .collect();
    let mut s = format!(
        "sweep of the {} problem over {}: {} cases\n",
        problem_name(study),
        axes.join(", "),
        cases.len()
    );
    for (regime, n) in counts {
        s += &format!("  {regime:<24} {n}\n");
    }
    if !failed.is_empty() {
        s += &format!("  {:<24} {}\n", "failed", failed.len());
        for (c, e) in failed.iter().take(5) {
            let at: Vec<String> = study
                .axes()
                .iter()
                .zip(&c.values)
                .map(|(a, v)| format!("{} = {v}", a.name))
                .collect();
            s += &format!("    {}: {e}\n", at.join(", "));
        }
    }
    s += "(--csv or --json for every case)\n";
    s
}
