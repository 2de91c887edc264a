//! `segflux figure` and `segflux plot`: drawing is done by segflux-plot.

use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};

use segflux_generic::{load_flux, VelocityProfile};

/// `segflux figure N --out DIR`.
#[derive(Args)]
pub struct FigureArgs {
    /// The paper's figure number: 3, 4, 5, 6, 7, 8, 9, 10, 11 or 13.
    pub number: u32,
    /// Output directory (figure_NN.svg and figure_NN.png are written there).
    #[arg(long, default_value = ".")]
    pub out: String,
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
    /// Output SVG file; a PNG is written next to it.
    #[arg(long)]
    pub out: String,
}

fn written(paths: &[PathBuf]) -> String {
    paths
        .iter()
        .map(|p| format!("wrote {}\n", p.display()))
        .collect()
}

/// Draw figure N.
pub fn figure(args: &FigureArgs) -> Result<String, Box<dyn std::error::Error>> {
    let paths = segflux_plot::figure(args.number, Path::new(&args.out))?;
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
    let out = Path::new(&args.out);
    let stem = match out.extension().and_then(|e| e.to_str()) {
        Some("svg") | Some("png") => out.with_extension(""),
        _ => out.to_path_buf(),
    };
    let paths = match args.what {
        PlotKind::Homogeneous => {
            let phi0 = args
                .phi0
                .ok_or("`plot homogeneous` needs --phi0 X (the inflow concentration)")?;
            segflux_plot::plot_homogeneous(&flux, phi0, args.sr, velocity.as_ref(), &stem)?
        }
        PlotKind::Graded => {
            let psi_a = args
                .psi_a
                .ok_or("`plot graded` needs --psi-a X (the height of the initial interface)")?;
            segflux_plot::plot_graded(&flux, psi_a, args.sr, velocity.as_ref(), &stem)?
        }
        PlotKind::Flux => segflux_plot::plot_flux(&flux, &stem)?,
    };
    Ok(written(&paths))
}
