//! The `segflux` command line: parses arguments, calls the library, renders the output.
//! The contract (names, flags, JSON keys) is in DESIGN.md; errors go to stderr with exit 1.

mod commands;
mod fit_cmd;
mod flags;
mod flux_arg;
mod mixture_cmd;
mod output;
mod plot_cmd;
mod riemann_cmd;
mod simulate_cmd;
mod sweep_cmd;
mod track_cmd;

use std::io::Write;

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
        Ok(text) => emit(&text),
        Err(e) => {
            if let Some(commands::VerificationFailed(report)) = e.downcast_ref() {
                emit(report);
                eprintln!("error: verification failed");
                std::process::exit(2);
            }
            eprintln!("error: {}", flags::message(&*e));
            std::process::exit(1);
        }
    }
}

/// Write the output to stdout. A reader that has gone away (`segflux ... | head`: EPIPE) is
/// not an error of ours, so the command ends quietly with its own status; any other write
/// failure (a full disk) is reported with exit 1. `print!` would panic on either.
fn emit(text: &str) {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => {}
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {}
        Err(e) => {
            eprintln!("error: cannot write to standard output: {e}");
            std::process::exit(1);
        }
    }
}
