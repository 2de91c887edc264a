//! The `segflux` command line: parses arguments, calls the library, renders the output.
//! The contract (names, flags, JSON keys) is in DESIGN.md; errors go to stderr with exit 1.

mod commands;
mod fit_cmd;
mod fit_plot;
mod output;
mod plot_cmd;
mod riemann_cmd;
mod simulate_cmd;
mod track_cmd;
mod track_plot;

use clap::Parser;

/// Exact steady solutions of particle-size segregation with asymmetric flux functions
/// (Gajjar & Gray 2014).
#[derive(Parser)]
#[command(name = "segflux", version, about)]
struct Cli {
    #[command(subcommand)]
    command: commands::Command,
}

fn main() {
    let cli = Cli::parse();
    match commands::run(cli.command) {
        Ok(text) => {
            print!("{text}");
        }
        Err(e) => {
            if let Some(commands::VerificationFailed(report)) = e.downcast_ref() {
                print!("{report}");
                eprintln!("error: verification failed");
                std::process::exit(2);
            }
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}
