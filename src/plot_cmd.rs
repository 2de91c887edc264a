//! `segflux figure` and `segflux plot`: drawing is done by segflux-plot.

use std::path::{Path, PathBuf};

use clap::{Args, Subcommand, ValueEnum};

use segflux_generic::VelocityProfile;

/// How a figure is written: formats, page width, style, title and grid.
#[derive(Args, Clone)]
pub struct DrawArgs {
    /// Formats to write, comma-separated: svg, pdf, png. Default: `figure` writes all
    /// three; `plot` writes the one its --out extension names (all three when --out has
    /// no extension or is a directory).
    #[arg(long)]
    pub format: Option<String>,
    /// Page width with a unit (13cm, 130mm, 5.1in, 368pt). Default: 13 cm (the JFM
    /// text width) for figures with panels side by side, 8.5 cm for one-panel figures.
    #[arg(long)]
    pub width: Option<String>,
    /// Sizes: paper (8 pt text, 0.5 pt thinnest line) or slides (14 pt, 1 pt).
    #[arg(long, default_value = "paper")]
    pub style: String,
    /// Draw the figure's title across the top.
    #[arg(long)]
    pub title: bool,
    /// Draw grid lines at the ticks.
    #[arg(long)]
    pub grid: bool,
    /// PNG resolution in dots per inch (recorded in the file).
    #[arg(long, default_value_t = segflux_plot::render::DEFAULT_DPI)]
    pub dpi: f64,
}

impl DrawArgs {
    /// The output settings, or a typed error naming the bad option; without `--format`,
    /// every format.
    pub fn output(&self) -> Result<segflux_plot::Output, segflux_plot::Error> {
        self.output_with(None)
    }

    /// The output settings with `default` as the formats when `--format` is not given
    /// (None: every format).
    fn output_with(
        &self,
        default: Option<segflux_plot::Format>,
    ) -> Result<segflux_plot::Output, segflux_plot::Error> {
        let formats = match (&self.format, default) {
            (Some(list), _) => segflux_plot::Format::parse_list(list)?,
            (None, Some(f)) => vec![f],
            (None, None) => segflux_plot::Output::default().formats,
        };
        let style = segflux_plot::parse_style(&self.style)?;
        let width = self
            .width
            .as_deref()
            .map(segflux_plot::parse_width)
            .transpose()?;
        if !(self.dpi.is_finite() && self.dpi >= 10.0 && self.dpi <= 2400.0) {
            return Err(segflux_plot::Error::Invalid(format!(
                "--dpi {} is outside 10 to 2400",
                self.dpi
            )));
        }
        Ok(segflux_plot::Output {
            formats,
            dpi: self.dpi,
            opts: segflux_plot::Options {
                style,
                title: self.title,
                grid: self.grid,
                width,
            },
        })
    }
}

/// `segflux figure N --out DIR [--format svg,pdf,png] [--width 13cm] [--style paper|slides]`.
#[derive(Args)]
pub struct FigureArgs {
    /// The paper's figure number: 3, 4, 5, 6, 7, 8, 9, 10, 11, 12 or 13.
    pub number: u32,
    /// Output directory (figure_NN.svg, .pdf and .png are written there).
    #[arg(long, default_value = ".")]
    pub out: String,
    /// How to draw it.
    #[command(flatten)]
    pub draw: DrawArgs,
}

/// `segflux plot homogeneous|graded|flux ...`: each kind a subcommand with its own help.
#[derive(Subcommand)]
pub enum PlotCommand {
    /// Draw the homogeneous inflow solution (section 5) of any flux: concentration, waves,
    /// characteristics and key points; needs --phi0.
    Homogeneous(PlotArgs),
    /// Draw the normally graded inflow solution (section 6) of any flux: concentration,
    /// waves, characteristics and key points (crowded ones magnified in an inset); needs
    /// --psi-a.
    Graded(PlotArgs),
    /// Draw a flux: -F with its maximum, inflections, phi_C and phi_D, and the segregation
    /// velocities (3.1).
    Flux(PlotArgs),
}

impl PlotCommand {
    /// The arguments, with the kind of plot they are for.
    pub fn into_args(self) -> PlotArgs {
        let (what, mut args) = match self {
            PlotCommand::Homogeneous(a) => (PlotKind::Homogeneous, a),
            PlotCommand::Graded(a) => (PlotKind::Graded, a),
            PlotCommand::Flux(a) => (PlotKind::Flux, a),
        };
        args.what = what;
        args
    }
}

/// What `segflux plot` draws.
#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum PlotKind {
    /// The homogeneous inflow solution (section 5); needs --phi0.
    Homogeneous,
    /// The normally graded inflow solution (section 6); needs --psi-a.
    Graded,
    /// The flux curve, its key points and the segregation velocities (3.1).
    Flux,
}

/// `segflux plot homogeneous|graded|flux --flux F ... --out FILE.svg`.
#[derive(Args)]
pub struct PlotArgs {
    /// What to draw: set from the subcommand ([`PlotCommand`]).
    #[arg(skip = PlotKind::Flux)]
    pub what: PlotKind,
    #[command(flatten)]
    pub flux: crate::flux_arg::FluxSource,
    /// Set a family parameter, NAME=VALUE (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Inflow concentration phi0 in (0, 1) (homogeneous).
    #[arg(long, allow_hyphen_values = true)]
    pub phi0: Option<f64>,
    /// Height psi_A of the initial discontinuity in (0, 1) (graded).
    #[arg(long = "psi-a", allow_hyphen_values = true)]
    pub psi_a: Option<f64>,
    /// Segregation number S_r > 0 [default: 0.5].
    #[arg(long, allow_hyphen_values = true)]
    pub sr: Option<f64>,
    /// Draw in physical (x, z) through a velocity profile: bagnold, plug,
    /// exponential:BETA, linear:SLIP or a RON file. Default: mapped (xi, psi).
    #[arg(long)]
    pub velocity: Option<String>,
    /// Output file: its extension (.svg, .pdf, .png) is the format unless --format is
    /// given (then it is replaced by each format's; no extension: all three); a directory
    /// (an existing one, or a path ending in `/`): `homogeneous`, `graded` or `flux`
    /// inside it; `-`: standard output (one SVG: `--format svg`).
    #[arg(long)]
    pub out: String,
    /// Engine: the exact construction, or front tracking (needs --delta; graded and
    /// homogeneous only).
    #[arg(long, value_enum, default_value = "exact")]
    pub engine: crate::track_cmd::FieldEngine,
    /// Node spacing of F_delta for `--engine track`, in (0, 0.1].
    #[arg(long, allow_hyphen_values = true)]
    pub delta: Option<f64>,
    /// Downstream end of the picture (default: the exact solution's extent).
    #[arg(long = "xi-max", allow_hyphen_values = true)]
    pub xi_max: Option<f64>,
    /// How to draw it.
    #[command(flatten)]
    pub draw: DrawArgs,
}

fn written(paths: &[PathBuf]) -> String {
    paths
        .iter()
        .map(|p| format!("wrote {}\n", p.display()))
        .collect()
}

/// Draw figure N.
pub fn figure(args: &FigureArgs) -> Result<String, Box<dyn std::error::Error>> {
    let out = args.draw.output()?;
    let paths = segflux_plot::figure(args.number, Path::new(&args.out), &out)?;
    Ok(written(&paths))
}

/// S_r of `segflux plot` when `--sr` is not given.
const DEFAULT_PLOT_SR: f64 = 0.5;

/// Refuse the flags a kind of plot would ignore, naming them.
fn check_plot_flags(args: &PlotArgs) -> Result<(), segflux_generic::Error> {
    use crate::commands::ignored;
    let (kind, unused): (&str, &[(&str, bool)]) = match args.what {
        PlotKind::Homogeneous => ("homogeneous", &[("psi_a", args.psi_a.is_some())]),
        PlotKind::Graded => ("graded", &[("phi0", args.phi0.is_some())]),
        PlotKind::Flux => (
            "flux",
            &[
                ("phi0", args.phi0.is_some()),
                ("psi_a", args.psi_a.is_some()),
                ("sr", args.sr.is_some()),
                ("velocity", args.velocity.is_some()),
            ],
        ),
    };
    match unused.iter().find(|(_, given)| *given) {
        Some((field, _)) => Err(ignored(field, &format!("`plot {kind}` does not use it"))),
        None => Ok(()),
    }
}

/// Draw a plot.
pub fn plot(args: &PlotArgs) -> Result<String, Box<dyn std::error::Error>> {
    check_plot_flags(args)?;
    let named = out_format(args)?;
    let draw = args.draw.output_with(named)?;
    let to_stdout = args.out == "-";
    if to_stdout && draw.formats != [segflux_plot::Format::Svg] {
        return Err(segflux_generic::Error::BadArgument {
            field: "out".into(),
            text: "-".into(),
            reason:
                "standard output takes one text image: add `--format svg` (PDF and PNG need a file)"
                    .into(),
        }
        .into());
    }
    let flux = args.flux.member(&args.set)?;
    let velocity = args
        .velocity
        .as_deref()
        .map(VelocityProfile::parse)
        .transpose()?;
    let sr = args.sr.unwrap_or(DEFAULT_PLOT_SR);
    let scene = if args.engine == crate::track_cmd::FieldEngine::Track {
        tracked_scene(args, &flux, sr, velocity.as_ref(), &draw)?
    } else {
        if args.delta.is_some() || args.xi_max.is_some() {
            return Err("--delta and --xi-max belong to `--engine track`".into());
        }
        exact_scene(args, &flux, sr, velocity.as_ref(), &draw)?
    };
    if to_stdout {
        let bytes = segflux_plot::render(&scene, segflux_plot::Format::Svg, &draw)?;
        return Ok(String::from_utf8(bytes)?);
    }
    if named.is_some() {
        // The file as named, in the format of its extension.
        let path = segflux_plot::save_file(&scene, Path::new(&args.out), &draw)?;
        return Ok(written(&[path]));
    }
    let paths = segflux_plot::save(&scene, &plot_stem(&args.out, args.what), &draw)?;
    Ok(written(&paths))
}

/// The scene of `plot` from the exact construction.
fn exact_scene(
    args: &PlotArgs,
    flux: &segflux_generic::ExprFlux,
    sr: f64,
    velocity: Option<&VelocityProfile>,
    draw: &segflux_plot::Output,
) -> Result<segflux_plot::Scene, Box<dyn std::error::Error>> {
    Ok(match args.what {
        PlotKind::Homogeneous => {
            let phi0 = args
                .phi0
                .ok_or("`plot homogeneous` needs --phi0 X (the inflow concentration)")?;
            segflux_plot::plots::homogeneous_scene(flux, phi0, sr, velocity, &draw.opts)?
        }
        PlotKind::Graded => {
            let psi_a = args
                .psi_a
                .ok_or("`plot graded` needs --psi-a X (the height of the initial interface)")?;
            segflux_plot::plots::graded_scene(flux, psi_a, sr, velocity, &draw.opts)?
        }
        PlotKind::Flux => segflux_plot::plots::flux_scene(flux, &draw.opts)?,
    })
}

/// `plot graded|homogeneous --engine track`: the field from front tracking
/// (segflux_plot::tracked).
fn tracked_scene(
    args: &PlotArgs,
    flux: &segflux_generic::ExprFlux,
    sr: f64,
    velocity: Option<&VelocityProfile>,
    draw: &segflux_plot::Output,
) -> Result<segflux_plot::Scene, Box<dyn std::error::Error>> {
    use segflux_generic::{Exact, Flux, Graded, Homogeneous, Model, Problem};
    use segflux_plot::panels::Sol;
    let (inflow, problem, what): (_, Problem, String) = match args.what {
        PlotKind::Homogeneous => {
            let phi0 = args
                .phi0
                .ok_or("`plot homogeneous` needs --phi0 X (the inflow concentration)")?;
            (
                segflux_fv::Inflow::Homogeneous { phi0 },
                Homogeneous::new(phi0, sr)?.into(),
                format!("Homogeneous inflow, {}, $φ_0 = {phi0}$", flux.name()),
            )
        }
        PlotKind::Graded => {
            let psi_a = args
                .psi_a
                .ok_or("`plot graded` needs --psi-a X (the height of the initial interface)")?;
            (
                segflux_fv::Inflow::Graded { psi_a },
                Graded::new(psi_a, sr)?.into(),
                format!("Normally graded inflow, {}, $ψ_A = {psi_a}$", flux.name()),
            )
        }
        PlotKind::Flux => return Err("`plot flux` has no --engine track: it draws F itself".into()),
    };
    let xi_max = match args.xi_max {
        Some(x) => segflux_generic::error::check_positive("xi_max", x)?,
        // The extent `plot` gives the exact solution, so the two pictures compare.
        None => {
            let extent = |model: &Model<segflux_generic::ExprFlux>| {
                model.solve(problem).map(|s| match s.exact() {
                    Exact::Homogeneous(h) => Sol::Homogeneous(h).default_xi_max(),
                    Exact::Graded(g) => Sol::Graded(g).default_xi_max(),
                })
            };
            Model::new(flux.clone())
                .and_then(|m| extent(&m))
                .map_err(|e| {
                    format!(
                        "{}\n--engine track takes its default --xi-max from the exact \
                         solution, which does not answer here: give --xi-max X",
                        crate::flags::message(&e)
                    )
                })?
        }
    };
    let sol = crate::track_cmd::track_for_field(
        flux,
        sr,
        &inflow,
        args.delta,
        xi_max,
        segflux_plot::tracked::MAX_PLOT_FRONTS,
    )
    .map_err(|e| match e.downcast_ref::<segflux_track::Error>() {
        Some(segflux_track::Error::TooMany {
            what, count, xi, ..
        }) => format!(
            "`plot --engine track` draws every front, and stops at {} fronts and \
             interactions: {count} {what} by xi = {xi} of --xi-max {xi_max} (use a larger \
             --delta or a smaller --xi-max)",
            segflux_plot::tracked::MAX_PLOT_FRONTS
        )
        .into(),
        _ => e,
    })?;
    let work = segflux_plot::tracked::sweep_work(&sol, xi_max);
    if work > segflux_plot::tracked::MAX_PLOT_WORK {
        // The work grows about as 1/delta^2: the delta that would bring it under the cap,
        // with a margin of 10 % for that "about", rounded up to two digits.
        let d = args.delta.unwrap_or(f64::NAN);
        let x = 1.1 * d * (work as f64 / segflux_plot::tracked::MAX_PLOT_WORK as f64).sqrt();
        let unit = 10f64.powf(x.log10().floor() - 1.0);
        let suggest = (x / unit).ceil() * unit;
        return Err(format!(
            "`plot --engine track` would draw {work} front segments ({} fronts through {} \
             strips between events), more than its cap of {}: use a larger --delta (about \
             {suggest:.1e} or more) or a smaller --xi-max",
            sol.fronts.len(),
            sol.events.len(),
            segflux_plot::tracked::MAX_PLOT_WORK
        )
        .into());
    }
    // delta as 1/N when it is one (1/1024 reads better than 0.0009765625).
    let delta = args.delta.map_or(String::new(), |d| {
        let n = (1.0 / d).round();
        if n > 1.0 && (1.0 / n - d).abs() <= 4.0 * f64::EPSILON * d {
            format!("1/{n}")
        } else {
            format!("{d}")
        }
    });
    let title = format!(
        "{what}, $S_r = {}$, front tracking $δ = {delta}${}",
        sr,
        velocity.map_or(String::new(), |v| format!(
            ", physical space ({} velocity)",
            v.name()
        ))
    );
    Ok(segflux_plot::tracked::scene(
        &sol, &title, xi_max, velocity, &draw.opts,
    ))
}

/// The format `--out` names by its extension when `--format` is not given (as matplotlib's
/// `savefig` takes it): `.svg`, `.pdf` or `.png`; None for no extension, a directory or
/// standard output (then every format); another extension is an error, since it would
/// otherwise be replaced silently.
fn out_format(args: &PlotArgs) -> Result<Option<segflux_plot::Format>, segflux_plot::Error> {
    let path = Path::new(&args.out);
    if args.draw.format.is_some() || is_dir_arg(&args.out) || path.extension().is_none() {
        return Ok(None);
    }
    segflux_plot::Format::from_path(path)
        .map(Some)
        .map_err(|_| {
            segflux_plot::Error::Invalid(format!(
                "cannot tell the format of `{}` from its extension: name the file .svg, .png \
                 or .pdf, or give --format",
                args.out
            ))
        })
}

/// `--out` names a directory: an existing one, or a path ending in `/`.
fn is_dir_arg(out: &str) -> bool {
    out.ends_with('/') || out.ends_with(std::path::MAIN_SEPARATOR) || Path::new(out).is_dir()
}

/// The path of the files without their extension: `--out` with a known extension removed,
/// or the kind's name inside `--out` when it is a directory (exists, or ends in `/`).
fn plot_stem(out: &str, what: PlotKind) -> PathBuf {
    let path = Path::new(out);
    if is_dir_arg(out) {
        let name = what
            .to_possible_value()
            .map_or_else(|| "plot".to_string(), |v| v.get_name().to_string());
        return path.join(name);
    }
    match path.extension().and_then(|e| e.to_str()) {
        Some("svg") | Some("png") | Some("pdf") => path.with_extension(""),
        _ => path.to_path_buf(),
    }
}
