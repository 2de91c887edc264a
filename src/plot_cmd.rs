//! `segflux figure` and `segflux plot`: drawing is done by segflux-plot.

use clap::Args;

/// `segflux figure N --out DIR`.
#[derive(Args)]
pub struct FigureArgs {
    /// The paper's figure number.
    pub number: u32,
    /// Output directory.
    #[arg(long)]
    pub out: String,
}

/// `segflux plot ...`.
#[derive(Args)]
pub struct PlotArgs {
    /// What to draw.
    pub what: String,
}

/// Draw figure N.
pub fn figure(args: &FigureArgs) -> Result<String, Box<dyn std::error::Error>> {
    Err(format!(
        "figure {} into {}: the plotting crate is not built yet",
        args.number, args.out
    )
    .into())
}

/// Draw a plot.
pub fn plot(args: &PlotArgs) -> Result<String, Box<dyn std::error::Error>> {
    Err(format!("plot {}: the plotting crate is not built yet", args.what).into())
}
