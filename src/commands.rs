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
    /// The homogeneous inflow problem, section 5.
    Homogeneous(HomogeneousArgs),
    /// The normally graded inflow problem, section 6.
    Graded(GradedArgs),
    /// Reproduce figure N of the paper (SVG and PNG).
    Figure(crate::plot_cmd::FigureArgs),
    /// Draw the solutions or the flux of any flux family.
    Plot(crate::plot_cmd::PlotArgs),
    /// March the segregation equation with the finite-volume solver.
    Simulate(crate::simulate_cmd::SimulateArgs),
}

/// `segflux homogeneous`.
#[derive(Args)]
pub struct HomogeneousArgs {
    #[command(flatten)]
    flux: FluxArgs,
    /// Inflow concentration phi0 in (0, 1), (5.1).
    #[arg(long, allow_hyphen_values = true)]
    phi0: f64,
    /// Segregation number S_r > 0, (2.19).
    #[arg(long, allow_hyphen_values = true)]
    sr: f64,
    /// Also evaluate the concentration at XI,PSI (repeatable).
    #[arg(long = "at", value_name = "XI,PSI")]
    at: Vec<String>,
    /// Include the wave geometry in the JSON.
    #[arg(long)]
    waves: bool,
}

/// `segflux graded`.
#[derive(Args)]
pub struct GradedArgs {
    #[command(flatten)]
    flux: FluxArgs,
    /// Height psi_A of the initial discontinuity, in (0, 1), (6.1).
    #[arg(long = "psi-a", allow_hyphen_values = true)]
    psi_a: f64,
    /// Segregation number S_r > 0, (2.19).
    #[arg(long, allow_hyphen_values = true)]
    sr: f64,
    /// Also evaluate the concentration at XI,PSI (repeatable).
    #[arg(long = "at", value_name = "XI,PSI")]
    at: Vec<String>,
    /// Include the wave geometry in the JSON.
    #[arg(long)]
    waves: bool,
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
pub fn run(cmd: Command) -> Result<String, Box<dyn std::error::Error>> {
    Ok(match cmd {
        Command::Analyse(a) => analyse(&a)?,
        Command::Image(a) => image(&a)?,
        Command::Homogeneous(a) => homogeneous(&a)?,
        Command::Graded(a) => graded(&a)?,
        Command::Figure(a) => crate::plot_cmd::figure(&a)?,
        Command::Plot(a) => crate::plot_cmd::plot(&a)?,
        Command::Simulate(a) => crate::simulate_cmd::simulate(&a)?,
    })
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
    let params: serde_json::Map<String, Value> = flux
        .parameters()
        .iter()
        .map(|(k, v)| (k.clone(), num(*v)))
        .collect();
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
        return Ok(format!(
            "{}\n",
            json!({ "phi": num(args.phi), "image": opt(img) })
        ));
    }
    Ok(match img {
        Some(y) => format!("image point of phi = {}: {y:.15}\n", args.phi),
        None => format!("phi = {} has no image point in [0, 1]\n", args.phi),
    })
}

fn point_json(p: &generic::Point) -> Value {
    json!({ "xi": num(p.xi), "psi": num(p.psi) })
}

fn points_json(points: &[(&str, Option<generic::Point>)]) -> Value {
    let m: serde_json::Map<String, Value> = points
        .iter()
        .filter_map(|(n, p)| p.as_ref().map(|p| (n.to_string(), point_json(p))))
        .collect();
    Value::Object(m)
}

fn waves_json(waves: &[generic::Wave]) -> Value {
    serde_json::to_value(waves).unwrap_or(Value::Null)
}

fn points_text(points: &[(&str, Option<generic::Point>)]) -> String {
    let mut s = String::new();
    for (n, p) in points {
        if let Some(p) = p {
            s += &format!("  {n}  xi = {:<22} psi = {}\n", fmt_len(p.xi), p.psi);
        }
    }
    s
}

fn fmt_len(x: f64) -> String {
    if x.is_finite() {
        format!("{x}")
    } else {
        "infinity".into()
    }
}

fn homogeneous(args: &HomogeneousArgs) -> Result<String, Error> {
    let flux = generic::load_flux(&args.flux.flux, &args.flux.set)?;
    if args.flux.path == Engine::ClosedForm {
        return Err(closed_form_unavailable(&flux.name()));
    }
    let a = generic::analyse(&flux)?;
    let sol = generic::solve_homogeneous(&flux, &a, args.phi0, args.sr)?;
    let pts = [
        ("A", Some(sol.a)),
        ("B", Some(sol.b)),
        ("E", sol.e),
        ("F", Some(sol.f)),
    ];
    if args.flux.json {
        let mut v = json!({
            "flux": flux.name(),
            "phi0": num(sol.phi0),
            "sr": num(sol.sr),
            "regime": sol.regime.as_str(),
            "points": points_json(&pts),
            "xi_f": num(sol.xi_f),
            "phi0_image": opt(sol.phi0_image),
        });
        if args.waves {
            v["waves"] = waves_json(&sol.waves);
        }
        return Ok(format!("{v}\n"));
    }
    let mut s = format!(
        "flux {}  phi0 = {}  S_r = {}\nregime {}\n",
        flux.name(),
        sol.phi0,
        sol.sr,
        sol.regime.as_str()
    );
    s += &points_text(&pts);
    s += &format!("xi_F = {}   (5.14)\n", fmt_len(sol.xi_f));
    Ok(s)
}

fn graded(args: &GradedArgs) -> Result<String, Error> {
    let flux = generic::load_flux(&args.flux.flux, &args.flux.set)?;
    if args.flux.path == Engine::ClosedForm {
        return Err(closed_form_unavailable(&flux.name()));
    }
    let a = generic::analyse(&flux)?;
    let sol = generic::solve_graded(&flux, &a, args.psi_a, args.sr)?;
    let pts = [
        ("A", Some(sol.a)),
        ("B", Some(sol.b)),
        ("C", Some(sol.c)),
        ("D", sol.d),
        ("E", sol.e),
        ("F", Some(sol.f)),
    ];
    if args.flux.json {
        let mut v = json!({
            "flux": flux.name(),
            "psi_a": num(sol.psi_a),
            "sr": num(sol.sr),
            "regime": sol.regime.as_str(),
            "points": points_json(&pts),
            "phi_f": opt(sol.phi_f),
            "phi_e": opt(sol.phi_e),
        });
        if args.waves {
            v["waves"] = waves_json(&sol.waves);
        }
        return Ok(format!("{v}\n"));
    }
    let mut s = format!(
        "flux {}  psi_A = {}  S_r = {}\nregime {}\n",
        flux.name(),
        sol.psi_a,
        sol.sr,
        sol.regime.as_str()
    );
    s += &points_text(&pts);
    if let Some(p) = sol.phi_f {
        s += &format!("phi_F = {p}   (6.9)\n");
    }
    if let Some(p) = sol.phi_e {
        s += &format!("phi_E = {p}\n");
    }
    Ok(s)
}
