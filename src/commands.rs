//! Subcommands of the command line.

use clap::{Args, Subcommand, ValueEnum};
use serde_json::{json, Value};

use segflux_generic::{self as generic, Error, Flux, FluxFamily};

use crate::output::{num, opt};

/// The subcommands.
#[derive(Subcommand)]
pub enum Command {
    /// Analyse a flux: maximum, normalisation, convexity, inflections, phi_C, phi_D.
    Analyse(AnalyseArgs),
    /// The image point phi° of a concentration, eq. (3.6).
    Image(ImageArgs),
}

/// Which engine computes the answer.
#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum Engine {
    /// Root finding and ODE integration from F, F', F'': any flux.
    Generic,
    /// The paper's closed forms: the cubic family (3.4) only.
    ClosedForm,
}

/// Options shared by every command that takes a flux.
#[derive(Args)]
pub struct FluxArgs {
    /// A built-in family (quadratic, cubic, quartic, logarithmic) or a RON file.
    #[arg(long)]
    pub flux: String,
    /// Set a family parameter, NAME=VALUE (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Engine: generic (any flux) or closed-form (cubic only).
    #[arg(long, value_enum, default_value = "generic")]
    pub path: Engine,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// `segflux analyse`.
#[derive(Args)]
pub struct AnalyseArgs {
    #[command(flatten)]
    flux: FluxArgs,
}

/// `segflux image`.
#[derive(Args)]
pub struct ImageArgs {
    #[command(flatten)]
    flux: FluxArgs,
    /// The concentration whose image point is wanted.
    #[arg(long, allow_hyphen_values = true)]
    phi: f64,
}

/// Run a command; the text to print on success.
pub fn run(cmd: Command) -> Result<String, Error> {
    match cmd {
        Command::Analyse(a) => analyse(&a),
        Command::Image(a) => image(&a),
    }
}

fn closed_form_unavailable(what: &str) -> Error {
    Error::Unsupported {
        flux: what.to_string(),
        condition: "`--path closed-form` is not available for this command yet".into(),
    }
}

fn analyse(args: &AnalyseArgs) -> Result<String, Error> {
    let family = FluxFamily::load(&args.flux.flux)?;
    let settings = family.parse_settings(&args.flux.set)?;
    let flux = family.instantiate(&settings)?;
    if args.flux.path == Engine::ClosedForm {
        return Err(closed_form_unavailable(&flux.name()));
    }
    let a = generic::analyse(&flux)?;
    let [f, d1, d2, _] = family.formulas();
    let params: serde_json::Map<String, Value> =
        flux.parameters().iter().map(|(k, v)| (k.clone(), num(*v))).collect();
    if args.flux.json {
        let v = json!({
            "flux": family.name(),
            "parameters": params,
            "scale": num(a.scale),
            "phi_max": num(a.phi_max),
            "f_max": num(a.f_max),
            "convex": a.convex,
            "inflections": a.inflections.iter().map(|x| num(*x)).collect::<Vec<_>>(),
            "phi_inf": opt(a.phi_inf()),
            "phi_c": opt(a.phi_c),
            "phi_d": opt(a.phi_d),
            "formula": f,
            "derivative": d1,
            "second_derivative": d2,
        });
        return Ok(format!("{v}\n"));
    }
    let show = |x: Option<f64>| x.map_or("none".to_string(), |v| format!("{v:.12}"));
    let mut s = String::new();
    s += &format!("flux        {}\n", flux.name());
    s += &format!("F(phi)      = {} * ({f})\n", fmt_scale(a.scale));
    s += &format!("F'(phi)     = {} * ({d1})\n", fmt_scale(a.scale));
    s += &format!("F''(phi)    = {} * ({d2})\n", fmt_scale(a.scale));
    s += &format!("scale A     {:.12}   (max F = 1/4)\n", a.scale);
    s += &format!("phi_max     {:.12}\n", a.phi_max);
    s += &format!("convex      {}   (-S_r F'' > 0 on (0, 1))\n", a.convex);
    let infl: Vec<String> = a.inflections.iter().map(|x| format!("{x:.12}")).collect();
    s += &format!("inflections [{}]\n", infl.join(", "));
    s += &format!("phi_c = 1°  {}   (3.3)\n", show(a.phi_c));
    s += &format!("phi_d       {}   (3.9)\n", show(a.phi_d));
    Ok(s)
}

fn fmt_scale(a: f64) -> String {
    format!("{a:.12}")
}

fn image(args: &ImageArgs) -> Result<String, Error> {
    let flux = generic::load_flux(&args.flux.flux, &args.flux.set)?;
    if args.flux.path == Engine::ClosedForm {
        return Err(closed_form_unavailable(&flux.name()));
    }
    let a = generic::analyse(&flux)?;
    let img = generic::image_point(&flux, &a, args.phi)?;
    if args.flux.json {
        return Ok(format!("{}\n", json!({ "phi": num(args.phi), "image": opt(img) })));
    }
    Ok(match img {
        Some(y) => format!("image point of phi = {}: {y:.15}\n", args.phi),
        None => format!("phi = {} has no image point in [0, 1]\n", args.phi),
    })
}
