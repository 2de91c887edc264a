//! `segflux figure` and `segflux plot`: drawing is done by segflux-plot.

use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};

use segflux_generic::{load_flux, VelocityProfile};

/// How a figure is written: formats, page width, style, title and grid.
#[derive(Args, Clone)]
pub struct DrawArgs {
    /// Formats to write, comma-separated: svg, pdf, png.
    #[arg(long, default_value = "svg,pdf,png")]
    pub format: String,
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
    /// The output settings, or a typed error naming the bad option.
    pub fn output(&self) -> Result<segflux_plot::Output, segflux_plot::Error> {
        let formats = segflux_plot::Format::parse_list(&self.format)?;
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
    /// What to draw.
    #[arg(value_enum)]
    pub what: PlotKind,
    /// A built-in family (quadratic, cubic, quartic, logarithmic) or a RON file.
    #[arg(long)]
    pub flux: String,
    /// Set a family parameter, NAME=VALUE (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Inflow concentration phi0 in (0, 1) (homogeneous).
    #[arg(long, allow_hyphen_values = true)]
    pub phi0: Option<f64>,
    /// Height psi_A of the initial discontinuity in (0, 1) (graded).
    #[arg(long = "psi-a", allow_hyphen_values = true)]
    pub psi_a: Option<f64>,
    /// Segregation number S_r > 0.
    #[arg(long, allow_hyphen_values = true, default_value_t = 0.5)]
    pub sr: f64,
    /// Draw in physical (x, z) through a velocity profile: bagnold, plug,
    /// exponential:BETA, linear:SLIP or a RON file. Default: mapped (xi, psi).
    #[arg(long)]
    pub velocity: Option<String>,
    /// Output file (its extension is replaced by each format's).
    #[arg(long)]
    pub out: String,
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

/// Draw a plot.
pub fn plot(args: &PlotArgs) -> Result<String, Box<dyn std::error::Error>> {
    let flux = load_flux(&args.flux, &args.set)?;
    let velocity = args
        .velocity
        .as_deref()
        .map(VelocityProfile::parse)
        .transpose()?;
    let draw = args.draw.output()?;
    let out = Path::new(&args.out);
    let stem = match out.extension().and_then(|e| e.to_str()) {
        Some("svg") | Some("png") | Some("pdf") => out.with_extension(""),
        _ => out.to_path_buf(),
    };
    let paths = match args.what {
        PlotKind::Homogeneous => {
            let phi0 = args
                .phi0
                .ok_or("`plot homogeneous` needs --phi0 X (the inflow concentration)")?;
            segflux_plot::plot_homogeneous(&flux, phi0, args.sr, velocity.as_ref(), &stem, &draw)?
        }
        PlotKind::Graded => {
            let psi_a = args
                .psi_a
                .ok_or("`plot graded` needs --psi-a X (the height of the initial interface)")?;
            segflux_plot::plot_graded(&flux, psi_a, args.sr, velocity.as_ref(), &stem, &draw)?
        }
        PlotKind::Flux => segflux_plot::plot_flux(&flux, &stem, &draw)?,
    };
    Ok(written(&paths))
}
