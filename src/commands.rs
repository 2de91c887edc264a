//! Subcommands of the command line.

use clap::{Args, Subcommand, ValueEnum};
use serde_json::{json, Value};

use segflux_generic::{
    self as generic, Error, Exact, Flux, FluxFamily, Graded, Grid, Homogeneous, Model, Solution,
};

use crate::output::{flux_json, num, opt};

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
    /// The exact concentration profile through the depth at one station xi.
    Profile(ProfileArgs),
    /// The exact concentration on a grid, written as CSV (for plotting).
    Field(FieldArgs),
    /// Verify the generic engine against every cubic closed form; non-zero exit on failure.
    Verify(VerifyArgs),
    /// Reproduce figure N of the paper (SVG, PDF and PNG).
    Figure(crate::plot_cmd::FigureArgs),
    /// Draw the solutions or the flux of any flux family.
    #[command(subcommand)]
    Plot(crate::plot_cmd::PlotCommand),
    /// March the segregation equation with the finite-volume solver.
    Simulate(crate::simulate_cmd::SimulateArgs),
    /// Fit flux parameters, S_r, D_r and the inflow to measured profiles or observables.
    Fit(crate::fit_cmd::FitArgs),
    /// The exact Riemann problem of (4.3) for any flux: the waves from A below to B above.
    Riemann(crate::riemann_cmd::RiemannArgs),
    /// Wave-front tracking for any flux and any inflow (exact for the piecewise-linear F_delta).
    Track(crate::track_cmd::TrackArgs),
    /// The exact solutions over a grid of flux parameters, inflows and S_r, on all cores:
    /// regime, key points and segregation distances per case.
    Sweep(crate::sweep_cmd::SweepArgs),
    /// Polydisperse mixtures: N species with pairwise fluxes (hyperbolicity map, march).
    Mixture(crate::mixture_cmd::MixtureArgs),
}

/// Which inflow problem: exactly one of `--phi0` (section 5) or `--psi-a` (section 6).
#[derive(Args)]
#[group(required = true, multiple = false)]
pub struct ProblemArgs {
    /// Homogeneous inflow concentration phi0 in (0, 1), (5.1).
    #[arg(long, allow_hyphen_values = true)]
    phi0: Option<f64>,
    /// Normally graded inflow with the discontinuity at psi_A in (0, 1), (6.1).
    #[arg(long = "psi-a", allow_hyphen_values = true)]
    psi_a: Option<f64>,
}

/// `segflux verify`.
#[derive(Args)]
pub struct VerifyArgs {
    /// The grid: `full` (gamma densely over (0, 1]) or `ci` (the smaller grid the tests run).
    #[arg(long, default_value = "full")]
    grid: String,
    /// Print the report as one JSON object.
    #[arg(long)]
    json: bool,
}

/// `segflux profile`.
#[derive(Args)]
pub struct ProfileArgs {
    #[command(flatten)]
    flux: FluxArgs,
    #[command(flatten)]
    problem: ProblemArgs,
    /// Segregation number S_r > 0, (2.19).
    #[arg(long, allow_hyphen_values = true)]
    sr: f64,
    /// The downstream station xi >= 0 (x in physical coordinates).
    #[arg(long, allow_hyphen_values = true)]
    xi: f64,
    /// Velocity profile for physical coordinates: bagnold, plug, exponential:BETA,
    /// linear:SLIP, or a RON file `(name: "..", formula: "u(z)")`.
    #[arg(long)]
    velocity: Option<String>,
    /// Sample points through the depth, besides the exact pieces.
    #[arg(long, default_value_t = 21)]
    points: usize,
}

/// `segflux field`.
#[derive(Args)]
pub struct FieldArgs {
    #[command(flatten)]
    flux: FluxArgs,
    #[command(flatten)]
    problem: ProblemArgs,
    /// Segregation number S_r > 0, (2.19).
    #[arg(long, allow_hyphen_values = true)]
    sr: f64,
    /// Grid points downstream.
    #[arg(long, default_value_t = 200)]
    nx: usize,
    /// Grid points through the depth.
    #[arg(long, default_value_t = 100)]
    nz: usize,
    /// Downstream extent (default: 1.25 xi_F, or 3 xi_E when F is at infinity).
    #[arg(long = "xi-max", allow_hyphen_values = true)]
    xi_max: Option<f64>,
    /// Velocity profile for physical coordinates (as for `profile`).
    #[arg(long)]
    velocity: Option<String>,
    /// The file to write (`-`: standard output, CSV only; a directory: `field.csv` or
    /// `field.npy` inside it).
    #[arg(long)]
    out: String,
    /// csv: one row per grid point, `xi,psi,phi` (or `x,z,psi,phi`), xi slowest; npy: the
    /// same columns as a NumPy array of shape (nx, nz, columns), so `np.load(f)[..., -1]`
    /// is phi on the grid.
    #[arg(long, value_enum, default_value = "csv")]
    format: FieldFormat,
    /// Engine: the exact construction, or front tracking (needs --delta).
    #[arg(long, value_enum, default_value = "exact")]
    engine: crate::track_cmd::FieldEngine,
    /// Node spacing of F_delta for `--engine track`, in (0, 0.1].
    #[arg(long, allow_hyphen_values = true)]
    delta: Option<f64>,
}

/// The file format of `segflux field`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum FieldFormat {
    /// Comma-separated values with a header, one grid point per row.
    Csv,
    /// A NumPy `.npy` array (little-endian f64) of shape (nx, nz, columns).
    Npy,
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
    #[command(flatten)]
    pub flux: crate::flux_arg::FluxSource,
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
        Command::Profile(a) => profile(&a)?,
        Command::Field(a) => field(&a)?,
        Command::Verify(a) => verify(&a)?,
        Command::Figure(a) => crate::plot_cmd::figure(&a)?,
        Command::Plot(a) => crate::plot_cmd::plot(&a.into_args())?,
        Command::Simulate(a) => crate::simulate_cmd::simulate(&a)?,
        Command::Fit(a) => crate::fit_cmd::fit(&a)?,
        Command::Riemann(a) => crate::riemann_cmd::riemann(&a)?,
        Command::Track(a) => crate::track_cmd::track(&a)?,
        Command::Sweep(a) => crate::sweep_cmd::sweep(&a)?,
        Command::Mixture(a) => crate::mixture_cmd::run(&a)?,
    })
}

/// A loaded flux and the model (flux, engine and analysis) that answers for it.
struct Setup {
    family: FluxFamily,
    model: Model<Box<dyn generic::Engine>>,
    name: String,
    /// `{"family": .., "parameters": {..}}` for the JSON.
    identity: Value,
    /// log10 of the member's normalisation factor, finite where the factor overflows f64.
    log10_scale: f64,
}

impl Setup {
    fn load(args: &FluxArgs) -> Result<Setup, Error> {
        let family = args.flux.family(&args.set)?;
        let settings = family.parse_settings(&args.set)?;
        let member = family.instantiate(&settings)?;
        let name = member.name();
        let identity = flux_json(&member);
        let log10_scale = member.log10_scale();
        // The closed forms are for the cubic family (3.4), recognised by its structure.
        let engine: Box<dyn generic::Engine> = match args.path {
            Engine::Generic => Box::new(member),
            Engine::ClosedForm => Box::new(segflux_cubic::Cubic::try_from(&member)?),
        };
        Ok(Setup {
            family,
            model: Model::new(engine)?,
            name,
            identity,
            log10_scale,
        })
    }

    /// `flux` and `path`, the keys every command's JSON starts from.
    fn json(&self) -> Value {
        json!({ "flux": self.identity, "path": self.model.flux().engine_name() })
    }

    fn solve(
        &self,
        problem: &ProblemArgs,
        sr: f64,
    ) -> Result<Solution<'_, Box<dyn generic::Engine>>, Error> {
        match (problem.phi0, problem.psi_a) {
            (Some(phi0), _) => self.model.solve(Homogeneous::new(phi0, sr)?),
            (_, Some(psi_a)) => self.model.solve(Graded::new(psi_a, sr)?),
            _ => unreachable!("clap requires one of --phi0, --psi-a"),
        }
    }
}

type Sol<'m> = Solution<'m, Box<dyn generic::Engine>>;

fn analyse(args: &AnalyseArgs) -> Result<String, Error> {
    let setup = Setup::load(&args.flux)?;
    let a = setup.model.analysis().clone();
    let family = &setup.family;
    let [f, d1, d2, _] = family.formulas();
    if args.flux.json {
        let mut v = setup.json();
        extend(
            &mut v,
            json!({
                "scale": if a.scale.is_finite() { num(a.scale) } else { Value::Null },
                "log10_scale": num(setup.log10_scale + (0.25 / a.f_max).log10()),
                "phi_max": num(a.phi_max),
                "f_max": num(a.f_max),
                "convex": a.convex,
                "inflections": a.inflections.iter().map(|x| num(*x)).collect::<Vec<_>>(),
                "phi_inf": opt(a.phi_inf()),
                "inflection_side": a.inflection_side().map(|x| x.as_str()),
                "phi_c": opt(a.phi_c),
                "phi_d": opt(a.phi_d),
                "formula": f,
                "derivative": d1,
                "second_derivative": d2,
            }),
        );
        return Ok(format!("{v}\n"));
    }
    let show = |x: Option<f64>| x.map_or("none".to_string(), |v| format!("{v:.12}"));
    let mut s = String::new();
    s += &format!("flux        {}\n", setup.name);
    s += &format!("F(phi)      = A * ({f})\n");
    s += &format!("F'(phi)     = A * ({d1})\n");
    s += &format!("F''(phi)    = A * ({d2})\n");
    let scale = if a.scale.is_finite() {
        crate::output::text(a.scale)
    } else {
        format!(
            "10^{:.6} (beyond the f64 range)",
            setup.log10_scale + (0.25 / a.f_max).log10()
        )
    };
    s += &format!("scale A     {scale}   (max F = 1/4)\n");
    s += &format!("phi_max     {}\n", crate::output::text(a.phi_max));
    s += &format!("convex      {}   (-S_r F'' > 0 on (0, 1))\n", a.convex);
    let infl: Vec<String> = a.inflections.iter().map(|x| format!("{x:.12}")).collect();
    s += &format!("inflections [{}]\n", infl.join(", "));
    if let Some(side) = a.inflection_side() {
        s += &format!(
            "side        {}   ({})\n",
            side.as_str(),
            match side {
                generic::InflectionSide::AboveMax => "the paper's class (3.5)",
                generic::InflectionSide::BelowMax =>
                    "the mirrored class: solved as F(1 - phi) reflected, psi -> 1 - psi",
            }
        );
    }
    s += &format!("phi_c = 1°  {}   (3.3)\n", show(a.phi_c));
    s += &format!("phi_d       {}   (3.9)\n", show(a.phi_d));
    Ok(s)
}

fn image(args: &ImageArgs) -> Result<String, Error> {
    let setup = Setup::load(&args.flux)?;
    let img = setup.model.image_point(args.phi)?;
    if args.flux.json {
        let mut v = setup.json();
        extend(&mut v, json!({ "phi": num(args.phi), "image": opt(img) }));
        return Ok(format!("{v}\n"));
    }
    Ok(match img {
        Some(y) => format!("image point of phi = {}: {y:.15}\n", args.phi),
        None => format!("phi = {} has no image point in [0, 1]\n", args.phi),
    })
}

fn homogeneous(args: &HomogeneousArgs) -> Result<String, Error> {
    if args.waves && !args.flux.json {
        return Err(ignored(
            "waves",
            "the wave geometry is printed only in the JSON; add --json",
        ));
    }
    let setup = Setup::load(&args.flux)?;
    let at = parse_at(&args.at)?;
    let solution = setup.model.solve(Homogeneous::new(args.phi0, args.sr)?)?;
    let Exact::Homogeneous(sol) = solution.exact() else {
        unreachable!("a homogeneous problem has a homogeneous solution")
    };
    let pts = [
        ("A", Some(sol.a)),
        ("B", Some(sol.b)),
        ("E", sol.e),
        ("F", Some(sol.f)),
    ];
    if args.flux.json {
        let mut v = setup.json();
        extend(
            &mut v,
            json!({
                "phi0": num(sol.phi0),
                "sr": num(sol.sr),
                "regime": sol.regime.as_str(),
                "points": points_json(&pts),
                "xi_f": num(sol.xi_f),
                "image": opt(sol.phi0_image),
                "phi_fan": opt(sol.phi_fan),
                "mirrored": sol.mirrored.is_some(),
            }),
        );
        if args.waves {
            v["waves"] = waves_json(&sol.waves);
        }
        if !at.is_empty() {
            v["at"] = at_json(&solution, &at)?;
        }
        return Ok(format!("{v}\n"));
    }
    let mut s = format!(
        "flux {}  phi0 = {}  S_r = {}\nregime {}\n",
        setup.name,
        sol.phi0,
        sol.sr,
        sol.regime.as_str()
    );
    s += &mirror_text(sol.mirrored.is_some(), "phi0");
    s += &points_text(&pts);
    s += &format!("xi_F = {}   (5.14)\n", fmt_len(sol.xi_f));
    s += &at_text(&solution, &at)?;
    Ok(s)
}

fn graded(args: &GradedArgs) -> Result<String, Error> {
    if args.waves && !args.flux.json {
        return Err(ignored(
            "waves",
            "the wave geometry is printed only in the JSON; add --json",
        ));
    }
    let setup = Setup::load(&args.flux)?;
    let at = parse_at(&args.at)?;
    let solution = setup.model.solve(Graded::new(args.psi_a, args.sr)?)?;
    let Exact::Graded(sol) = solution.exact() else {
        unreachable!("a graded problem has a graded solution")
    };
    let pts = [
        ("A", Some(sol.a)),
        ("B", Some(sol.b)),
        ("C", Some(sol.c)),
        ("D", sol.d),
        ("E", sol.e),
        ("F", Some(sol.f)),
        ("G", sol.g()),
        ("H", sol.h()),
    ];
    if args.flux.json {
        let mut v = setup.json();
        extend(
            &mut v,
            json!({
                "psi_a": num(sol.psi_a),
                "sr": num(sol.sr),
                "regime": sol.regime.as_str(),
                "points": points_json(&pts),
                "phi_f": opt(sol.phi_f),
                "phi_e": opt(sol.phi_e),
                "mirrored": sol.mirrored.is_some(),
            }),
        );
        if args.waves {
            v["waves"] = waves_json(&sol.waves);
        }
        if !at.is_empty() {
            v["at"] = at_json(&solution, &at)?;
        }
        return Ok(format!("{v}\n"));
    }
    let mut s = format!(
        "flux {}  psi_A = {}  S_r = {}\nregime {}\n",
        setup.name,
        sol.psi_a,
        sol.sr,
        sol.regime.as_str()
    );
    s += &mirror_text(sol.mirrored.is_some(), "psi_A");
    s += &points_text(&pts);
    if let Some(p) = sol.phi_f {
        s += &format!("phi_F = {p}   (6.9)\n");
    }
    if let Some(p) = sol.phi_e {
        s += &format!("phi_E = {p}\n");
    }
    s += &at_text(&solution, &at)?;
    Ok(s)
}

/// The line that says a solution is the reflection of the problem of F(1 - phi).
fn mirror_text(mirrored: bool, parameter: &str) -> String {
    if mirrored {
        format!(
            "mirrored: the solution for F(1 - phi) with 1 - {parameter}, reflected (psi -> 1 - psi, phi -> 1 - phi); the letters keep their walls (see the README)\n"
        )
    } else {
        String::new()
    }
}

fn at_text(sol: &Sol, at: &[(f64, f64)]) -> Result<String, Error> {
    let mut s = String::new();
    for &(xi, psi) in at {
        s += &format!("phi({xi}, {psi}) = {}\n", sol.phi_at(xi, psi)?);
    }
    Ok(s)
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

fn profile(args: &ProfileArgs) -> Result<String, Error> {
    let setup = Setup::load(&args.flux)?;
    let sol = setup.solve(&args.problem, args.sr)?;
    let velocity = args
        .velocity
        .as_deref()
        .map(generic::VelocityProfile::parse)
        .transpose()?;
    if args.points < 2 {
        return Err(Error::BadArgument {
            field: "points".into(),
            text: args.points.to_string(),
            reason: "at least 2 sample points are needed (both ends of the depth)".into(),
        });
    }
    // A sample costs its tuple and its JSON or text line: about 200 bytes.
    generic::input::check_memory("points", args.points as u128, 200)?;
    let prof = sol.profile_at(args.xi)?;
    let n = args.points;
    let mut samples = Vec::with_capacity(n);
    for i in 0..n {
        let t = i as f64 / (n - 1) as f64;
        // Uniform in z with a velocity profile, uniform in psi otherwise.
        let (z, psi) = match &velocity {
            Some(v) => (Some(t), v.psi(t)),
            None => (None, t),
        };
        let phi = sol.phi_in_profile(&prof, psi.clamp(0.0, 1.0))?;
        samples.push((z, psi, phi));
    }
    let pieces: Vec<Value> = prof
        .pieces
        .iter()
        .map(|q| {
            let mut v = json!({ "psi_lo": num(q.psi_lo), "psi_hi": num(q.psi_hi), "law": q.law });
            if let Some(vel) = &velocity {
                v["z_lo"] = opt(vel.z(q.psi_lo).ok());
                v["z_hi"] = opt(vel.z(q.psi_hi).ok());
            }
            v
        })
        .collect();
    if args.flux.json {
        let pts: Vec<Value> = samples
            .iter()
            .map(|(z, psi, phi)| {
                let mut v = json!({ "psi": num(*psi), "phi": num(*phi) });
                if let Some(z) = z {
                    v["z"] = num(*z);
                }
                v
            })
            .collect();
        let mut v = setup.json();
        extend(
            &mut v,
            json!({
                "xi": num(args.xi),
                "velocity": velocity.as_ref().map(|v| v.name()),
                "pieces": pieces,
                "samples": pts,
            }),
        );
        return Ok(format!("{v}\n"));
    }
    let mut s = format!("profile at xi = {} ({})\n", args.xi, setup.name);
    for q in &prof.pieces {
        let law = match &q.law {
            generic::Law::Constant { phi } => format!("phi = {phi}"),
            generic::Law::CentredFan {
                centre,
                phi_lo,
                phi_hi,
            } => format!(
                "centred fan at ({}, {}), phi in [{phi_lo:.6}, {phi_hi:.6}]",
                centre.xi, centre.psi
            ),
            generic::Law::NonCentredFan { .. } => "non-centred fan (6.19)".to_string(),
        };
        s += &format!("  psi [{:.6}, {:.6}]  {law}\n", q.psi_lo, q.psi_hi);
    }
    s += if velocity.is_some() {
        "      z        psi       phi\n"
    } else {
        "    psi       phi\n"
    };
    for (z, psi, phi) in samples {
        match z {
            Some(z) => s += &format!("  {z:8.5}  {psi:8.5}  {phi:8.5}\n"),
            None => s += &format!("  {psi:8.5}  {phi:8.5}\n"),
        }
    }
    Ok(s)
}

fn field(args: &FieldArgs) -> Result<String, Box<dyn std::error::Error>> {
    if args.flux.json {
        return Err(ignored(
            "json",
            "`field` writes CSV (to --out, or to standard output with --out -)",
        )
        .into());
    }
    let setup = Setup::load(&args.flux)?;
    if args.nx < 2 || args.nz < 2 {
        return Err("--nx and --nz must be at least 2".into());
    }
    // A grid point costs one CSV line of three or four shortest round-trip numbers.
    generic::input::check_memory("nx * nz", args.nx as u128 * args.nz as u128, 80)?;
    let track = args.engine == crate::track_cmd::FieldEngine::Track;
    if args.delta.is_some() && !track {
        return Err(ignored("delta", "F_delta is used only with --engine track").into());
    }
    // The exact solution answers, or gives the default extent for tracking.
    let sol = if track && args.xi_max.is_some() {
        None
    } else {
        Some(setup.solve(&args.problem, args.sr)?)
    };
    let velocity = args
        .velocity
        .as_deref()
        .map(generic::VelocityProfile::parse)
        .transpose()?;
    let xi_max = match (args.xi_max, &sol) {
        (Some(x), _) => generic::error::check_positive("xi_max", x)?,
        (None, Some(sol)) => sol.xi_extent(),
        (None, None) => unreachable!("solved above when --xi-max is absent"),
    };
    let grid = match &velocity {
        Some(v) => Grid::physical(xi_max, args.nx, args.nz, v)?,
        None => Grid::uniform(xi_max, args.nx, args.nz)?,
    };
    let total = (args.nx * args.nz) as u64;
    let bar = if total > 200_000 && std::io::IsTerminal::is_terminal(&std::io::stderr()) {
        let b = indicatif::ProgressBar::new(args.nx as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template("field {bar:40} {pos}/{len} columns {eta}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Some(b)
    } else {
        None
    };
    let tick = |_| {
        if let Some(b) = &bar {
            b.inc(1);
        }
    };
    let values = if track {
        let inflow = match (args.problem.phi0, args.problem.psi_a) {
            (Some(phi0), _) => segflux_fv::Inflow::Homogeneous { phi0 },
            (_, Some(psi_a)) => segflux_fv::Inflow::Graded { psi_a },
            _ => unreachable!("clap requires one of --phi0, --psi-a"),
        };
        let tracked = crate::track_cmd::track_for_field(
            setup.model.flux(),
            args.sr,
            &inflow,
            args.delta,
            xi_max,
            segflux_track::MAX_COUNT,
        )?;
        crate::track_cmd::field(&tracked, &grid, tick)?
    } else {
        let sol = sol
            .as_ref()
            .expect("the exact solution is solved without tracking");
        sol.field_with_progress(&grid, tick)?
    };
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let columns: &[&str] = if values.z.is_some() {
        &["x", "z", "psi", "phi"]
    } else {
        &["xi", "psi", "phi"]
    };
    let nz = values.psi.len();
    let row = |i: usize, j: usize| -> Vec<f64> {
        let (xi, psi, phi) = (values.xi[i], values.psi[j], values.phi[i * nz + j]);
        match &values.z {
            Some(z) => vec![xi, z[j], psi, phi],
            None => vec![xi, psi, phi],
        }
    };
    let bytes = match args.format {
        FieldFormat::Csv => {
            let mut out = String::with_capacity(args.nx * args.nz * 32);
            out += &columns.join(",");
            out.push('\n');
            for i in 0..values.xi.len() {
                for j in 0..nz {
                    let cells: Vec<String> = row(i, j).iter().map(f64::to_string).collect();
                    out += &cells.join(",");
                    out.push('\n');
                }
            }
            if args.out == "-" {
                return Ok(out);
            }
            out.into_bytes()
        }
        FieldFormat::Npy => {
            if args.out == "-" {
                return Err(Error::BadArgument {
                    field: "out".into(),
                    text: "-".into(),
                    reason: "an .npy array is binary: give a file or a directory".into(),
                }
                .into());
            }
            let data: Vec<f64> = (0..values.xi.len())
                .flat_map(|i| (0..nz).flat_map(move |j| row(i, j)))
                .collect();
            crate::output::npy(&[values.xi.len(), nz, columns.len()], &data)
        }
    };
    // `--out DIR/` (or an existing directory) writes DIR/field.csv (or field.npy).
    let path = {
        let p = std::path::Path::new(&args.out);
        if args.out.ends_with('/') || p.is_dir() {
            p.join(match args.format {
                FieldFormat::Csv => "field.csv",
                FieldFormat::Npy => "field.npy",
            })
        } else {
            p.to_path_buf()
        }
    };
    std::fs::write(&path, bytes).map_err(|e| format!("cannot write `{}`: {e}", path.display()))?;
    Ok(format!(
        "wrote {} x {} grid ({}) to {}\n",
        args.nx,
        args.nz,
        columns.join(", "),
        path.display()
    ))
}

/// The error for a flag that would do nothing in this combination: `field` is the library's
/// name of its input, which [`crate::flags`] writes as the flag.
pub(crate) fn ignored(field: &str, reason: &str) -> Error {
    Error::IgnoredArgument {
        field: field.into(),
        reason: reason.into(),
    }
}

/// Add the keys of `more` (an object) to `v` (an object).
fn extend(v: &mut Value, more: Value) {
    if let (Value::Object(v), Value::Object(more)) = (v, more) {
        v.extend(more);
    }
}

/// Parse `--at XI,PSI` arguments.
fn parse_at(at: &[String]) -> Result<Vec<(f64, f64)>, Error> {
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
            generic::error::check_unit("psi", y)?;
            Ok((x, y))
        })
        .collect()
}

fn at_json(sol: &Sol, at: &[(f64, f64)]) -> Result<Value, Error> {
    let mut v = Vec::with_capacity(at.len());
    for &(xi, psi) in at {
        v.push(json!({ "xi": num(xi), "psi": num(psi), "phi": num(sol.phi_at(xi, psi)?) }));
    }
    Ok(Value::Array(v))
}

/// Verification failed: the report is printed on stdout and the exit code is 2.
#[derive(Debug)]
pub struct VerificationFailed(pub String);

impl std::fmt::Display for VerificationFailed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "verification failed")
    }
}

impl std::error::Error for VerificationFailed {}

fn verify(args: &VerifyArgs) -> Result<String, Box<dyn std::error::Error>> {
    let grid = segflux_verify::Grid::named(&args.grid)
        .ok_or_else(|| format!("--grid {}: expected `full` or `ci`", args.grid))?;
    let report = segflux_verify::run(&grid);
    let text = if args.json {
        let mut v = serde_json::to_value(&report)?;
        v["passed"] = Value::Bool(report.passed());
        format!("{v}\n")
    } else {
        report.table()
    };
    if report.passed() {
        Ok(text)
    } else {
        Err(Box::new(VerificationFailed(text)))
    }
}
