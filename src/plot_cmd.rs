//! `segflux figure` and `segflux plot`: drawing is done by segflux-plot.

use std::path::PathBuf;

use clap::{Args, Subcommand};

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
    /// The request these flags make (checked by segflux-plot).
    pub fn request(&self) -> segflux_plot::DrawRequest {
        segflux_plot::DrawRequest {
            format: self.format.clone(),
            width: self.width.clone(),
            style: self.style.clone(),
            title: self.title,
            grid: self.grid,
            dpi: self.dpi,
        }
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
            PlotCommand::Homogeneous(a) => (segflux_plot::PlotKind::Homogeneous, a),
            PlotCommand::Graded(a) => (segflux_plot::PlotKind::Graded, a),
            PlotCommand::Flux(a) => (segflux_plot::PlotKind::Flux, a),
        };
        args.what = what;
        args
    }
}

/// `segflux plot homogeneous|graded|flux --flux F ... --out FILE.svg`.
#[derive(Args)]
pub struct PlotArgs {
    /// What to draw: set from the subcommand ([`PlotCommand`]).
    #[arg(skip = segflux_plot::PlotKind::Flux)]
    pub what: segflux_plot::PlotKind,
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
    let request = segflux_plot::FigureRequest {
        number: args.number,
        dir: PathBuf::from(&args.out),
        draw: args.draw.request(),
    };
    Ok(written(&request.run()?))
}

impl PlotArgs {
    /// The request these flags make (the velocity profile parsed).
    fn request(&self) -> Result<segflux_plot::PlotRequest, segflux_generic::Error> {
        Ok(segflux_plot::PlotRequest {
            kind: self.what,
            phi0: self.phi0,
            psi_a: self.psi_a,
            sr: self.sr,
            velocity: self
                .velocity
                .as_deref()
                .map(VelocityProfile::parse)
                .transpose()?,
            out: self.out.clone(),
            draw: self.draw.request(),
        })
    }
}

/// Draw a plot.
pub fn plot(args: &PlotArgs) -> Result<String, Box<dyn std::error::Error>> {
    let request = args.request()?;
    request.check_fields()?;
    let draw = request.output()?;
    let flux = args.flux.member(&args.set)?;
    let scene = if args.engine == crate::track_cmd::FieldEngine::Track {
        tracked_scene(args, &request, &flux, &draw)?
    } else {
        if args.delta.is_some() || args.xi_max.is_some() {
            return Err("--delta and --xi-max belong to `--engine track`".into());
        }
        request.exact_scene(&flux, &draw)?
    };
    Ok(match request.write(&scene, &draw)? {
        segflux_plot::Written::Stdout(svg) => svg,
        segflux_plot::Written::Files(paths) => written(&paths),
    })
}

/// `plot graded|homogeneous --engine track`: the field from front tracking
/// (segflux_plot::tracked).
fn tracked_scene(
    args: &PlotArgs,
    request: &segflux_plot::PlotRequest,
    flux: &segflux_generic::ExprFlux,
    draw: &segflux_plot::Output,
) -> Result<segflux_plot::Scene, Box<dyn std::error::Error>> {
    use segflux_generic::{Exact, Flux, Graded, Homogeneous, Model, Problem};
    use segflux_plot::panels::Sol;
    use segflux_plot::PlotKind;
    let sr = request.sr();
    let velocity = request.velocity.as_ref();
    let value = request.inflow_value()?;
    let (inflow, problem): (_, Problem) = match (args.what, value) {
        (PlotKind::Homogeneous, Some(phi0)) => (
            segflux_fv::Inflow::Homogeneous { phi0 },
            Homogeneous::new(phi0, sr)?.into(),
        ),
        (PlotKind::Graded, Some(psi_a)) => (
            segflux_fv::Inflow::Graded { psi_a },
            Graded::new(psi_a, sr)?.into(),
        ),
        _ => return Err("`plot flux` has no --engine track: it draws F itself".into()),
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
    let plot = segflux_plot::TrackedPlot {
        sol: &sol,
        flux_name: &flux.name(),
        inflow: &inflow,
        sr,
        delta: args.delta.unwrap_or(f64::NAN),
        xi_max,
        velocity,
    };
    Ok(plot.scene(&draw.opts)?)
}
