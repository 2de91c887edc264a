//! `segflux figure` and `segflux plot`: formats, width, style and their errors.

use crate::{segflux, segflux_err};

fn tmp(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("segflux-figure-cli-{}-{name}", std::process::id()))
}

#[test]
fn figure_writes_the_formats_asked_for_at_the_width_asked_for() {
    let dir = tmp("fig");
    let d = dir.to_str().unwrap();
    let out = segflux(&[
        "figure", "4", "--out", d, "--format", "svg,pdf", "--width", "12cm",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let svg = std::fs::read_to_string(dir.join("figure_04.svg")).unwrap();
    assert!(svg.contains("width=\"120mm\""), "{}", &svg[..200]);
    assert!(dir.join("figure_04.pdf").exists());
    assert!(!dir.join("figure_04.png").exists());
    // Default: all three.
    let out = segflux(&["figure", "9", "--out", d, "--dpi", "30"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for ext in ["svg", "pdf", "png"] {
        assert!(dir.join(format!("figure_09.{ext}")).exists(), "{ext}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn plot_writes_next_to_the_stem() {
    let dir = tmp("plot");
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("flux.svg");
    let out = segflux(&[
        "plot",
        "flux",
        "--flux",
        "cubic",
        "--set",
        "gamma=0.9",
        "--out",
        f.to_str().unwrap(),
        "--format",
        "png",
        "--style",
        "slides",
        "--dpi",
        "30",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(dir.join("flux.png").exists());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_figure_options_are_named() {
    let e = segflux_err(&["figure", "7", "--out", "/tmp", "--format", "svg,jpg"]);
    assert!(e.contains("unknown format `jpg`"), "{e}");
    let e = segflux_err(&["figure", "7", "--out", "/tmp", "--width", "13"]);
    assert!(e.contains("--width `13`"), "{e}");
    let e = segflux_err(&["figure", "7", "--out", "/tmp", "--width", "0.5cm"]);
    assert!(e.contains("outside 4 to 60 cm"), "{e}");
    let e = segflux_err(&["figure", "7", "--out", "/tmp", "--style", "poster"]);
    assert!(e.contains("unknown --style `poster`"), "{e}");
    let e = segflux_err(&["figure", "7", "--out", "/tmp", "--dpi", "0"]);
    assert!(e.contains("--dpi 0 is outside"), "{e}");
    let e = segflux_err(&["figure", "14", "--out", "/tmp"]);
    assert!(e.contains("no figure 14"), "{e}");
}
