//! Workspace integration tests: the command line end to end, the paper's quoted numbers,
//! and every file in `fluxes/`.

mod cli;
mod figure_cli;
mod fit;
mod fluxes;
mod guide;
mod harden;
mod inflow;
mod library_words;
mod mirror;
mod mixture;
mod oracle;
mod paper;
mod pinched;
mod riemann;
mod schema;
mod sweep;
mod track;
mod verify;

use std::process::{Command, Output};

/// Run the segflux binary with arguments.
pub fn segflux(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_segflux"))
        .args(args)
        .output()
        .expect("the segflux binary runs")
}

/// Run segflux, require success, and parse its stdout as JSON.
pub fn segflux_json(args: &[&str]) -> serde_json::Value {
    let out = segflux(args);
    assert!(
        out.status.success(),
        "segflux {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is one JSON object")
}

/// Run segflux, require failure, and return stderr.
pub fn segflux_err(args: &[&str]) -> String {
    let out = segflux(args);
    assert!(!out.status.success(), "segflux {args:?} should fail");
    assert!(out.stdout.is_empty(), "nothing on stdout when failing");
    String::from_utf8_lossy(&out.stderr).into_owned()
}
