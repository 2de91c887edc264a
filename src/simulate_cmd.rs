//! `segflux simulate`: the finite-volume solver of segflux-fv.

use clap::Args;

/// `segflux simulate ...`.
#[derive(Args)]
pub struct SimulateArgs {
    /// A built-in family or a RON file.
    #[arg(long)]
    pub flux: String,
}

/// Run a simulation.
pub fn simulate(args: &SimulateArgs) -> Result<String, Box<dyn std::error::Error>> {
    Err(format!(
        "simulate --flux {}: the finite-volume solver is not built yet",
        args.flux
    )
    .into())
}
