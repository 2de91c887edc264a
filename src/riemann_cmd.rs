//! `segflux riemann`: the exact Riemann problem of (4.3) for any flux of class (2.13).
//!
//! ```text
//! segflux riemann --flux F [--set k=v]... --left A --right B --sr S [--json] [--at XI,PSI]...
//! ```
//! The jump sits at psi = 0 on the whole psi-line, A below, B above. JSON keys: `flux`,
//! `left`, `right`, `sr`, `waves` (in increasing order of speed, each {`kind` in `shock` |
//! `semi-shock` | `fan`, `below`, `above`, `speed_lo`, `speed_hi`, `speed` (jumps only),
//! `tangent` (semi-shocks: `below`, `above` or `both`)}) and, with `--at`, `at`: a list of
//! {`xi`, `psi`, `phi`}.

use clap::Args;
use serde_json::{json, Value};

use segflux_generic::riemann::{solve_riemann, RiemannSolution, RiemannWaveKind};
use segflux_generic::Error;

use crate::output::num;

/// `segflux riemann ...`.
#[derive(Args)]
pub struct RiemannArgs {
    #[command(flatten)]
    pub flux: crate::flux_arg::FluxSource,
    /// Set a family parameter, NAME=VALUE (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// The state A below the jump (psi < 0), in [0, 1].
    #[arg(long, allow_hyphen_values = true)]
    pub left: f64,
    /// The state B above the jump (psi > 0), in [0, 1].
    #[arg(long, allow_hyphen_values = true)]
    pub right: f64,
    /// Segregation number S_r > 0, (2.19a).
    #[arg(long, allow_hyphen_values = true)]
    pub sr: f64,
    /// Also evaluate the concentration at XI,PSI (repeatable; psi may be negative).
    #[arg(long = "at", value_name = "XI,PSI", allow_hyphen_values = true)]
    pub at: Vec<String>,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Parse `--at XI,PSI` for the whole psi-line: XI >= 0, PSI any finite number.
pub fn parse_at_line(at: &[String]) -> Result<Vec<(f64, f64)>, Error> {
    at.iter()
        .map(|s| {
            let bad = |reason: &str| Error::BadArgument {
                field: "at".into(),
                text: s.clone(),
                reason: reason.into(),
            };
            let (x, y) = s.split_once(',').ok_or_else(|| bad("expected XI,PSI"))?;
            let x: f64 = x.trim().parse().map_err(|_| bad("XI is not a number"))?;
            let y: f64 = y.trim().parse().map_err(|_| bad("PSI is not a number"))?;
            if !(x.is_finite() && x >= 0.0) {
                return Err(bad("XI must be finite and >= 0"));
            }
            if !y.is_finite() {
                return Err(bad("PSI must be finite"));
            }
            Ok((x, y))
        })
        .collect()
}

fn wave_json(w: &segflux_generic::riemann::RiemannWave) -> Value {
    let mut v = json!({
        "kind": w.kind.as_str(),
        "below": num(w.below),
        "above": num(w.above),
        "speed_lo": num(w.speed_lo),
        "speed_hi": num(w.speed_hi),
    });
    if w.kind != RiemannWaveKind::Fan {
        v["speed"] = num(w.speed_lo);
    }
    if w.kind == RiemannWaveKind::SemiShock {
        v["tangent"] = Value::String(
            match (w.tangent_below, w.tangent_above) {
                (true, true) => "both",
                (true, false) => "below",
                _ => "above",
            }
            .into(),
        );
    }
    v
}

/// Run `segflux riemann`.
pub fn riemann(args: &RiemannArgs) -> Result<String, Box<dyn std::error::Error>> {
    let flux = args.flux.member(&args.set)?;
    segflux_generic::validate(&flux)?;
    let at = parse_at_line(&args.at)?;
    let sol: RiemannSolution = solve_riemann(&flux, args.left, args.right, args.sr)?;
    let mut values = Vec::with_capacity(at.len());
    for &(xi, psi) in &at {
        values.push((xi, psi, sol.phi_at(&flux, xi, psi)?));
    }
    let name = segflux_generic::Flux::name(&flux);
    if args.json {
        let mut v = json!({
            "flux": crate::output::flux_json(&flux),
            "left": num(sol.left),
            "right": num(sol.right),
            "sr": num(sol.sr),
            "waves": sol.waves.iter().map(wave_json).collect::<Vec<_>>(),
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
        "flux {name}  A = {} below, B = {} above psi = 0  S_r = {}\n",
        sol.left, sol.right, sol.sr
    );
    if sol.waves.is_empty() {
        s += "no wave: the states are equal\n";
    }
    for w in &sol.waves {
        match w.kind {
            RiemannWaveKind::Fan => {
                s += &format!(
                    "  fan         {:.12} -> {:.12}   speeds [{:.12}, {:.12}]\n",
                    w.below, w.above, w.speed_lo, w.speed_hi
                )
            }
            k => {
                let t = match (w.tangent_below, w.tangent_above) {
                    (true, true) => "  (tangent on both sides)",
                    (true, false) => "  (tangent below)",
                    (false, true) => "  (tangent above)",
                    _ => "",
                };
                s += &format!(
                    "  {:<11} {:.12} -> {:.12}   speed {:.12}{t}\n",
                    k.as_str(),
                    w.below,
                    w.above,
                    w.speed_lo
                )
            }
        }
    }
    for (xi, psi, phi) in values {
        s += &format!("phi({xi}, {psi}) = {phi}\n");
    }
    Ok(s)
}
