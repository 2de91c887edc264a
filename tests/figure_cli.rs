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

/// `plot --out FILE` writes the one format its extension names (as matplotlib's savefig);
/// `--format` overrides it (the extension then replaced by each format's); no extension
/// writes every format; an extension that names no format is refused, nothing written.
#[test]
fn plot_takes_the_format_from_the_out_extension() {
    let dir = tmp("plot-ext");
    std::fs::remove_dir_all(&dir).ok();
    std::fs::create_dir_all(&dir).unwrap();
    let run = |out: &str, extra: &[&str]| {
        let path = dir.join(out);
        let mut args = vec![
            "plot",
            "flux",
            "--flux",
            "cubic",
            "--dpi",
            "30",
            "--out",
            path.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        segflux(&args)
    };
    let listing = || {
        let mut v: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    };
    assert!(run("a.png", &[]).status.success());
    assert_eq!(listing(), ["a.png"]);
    assert!(std::fs::read(dir.join("a.png"))
        .unwrap()
        .starts_with(b"\x89PNG"));
    assert!(run("b.PDF", &[]).status.success());
    assert_eq!(listing(), ["a.png", "b.PDF"]);
    assert!(std::fs::read(dir.join("b.PDF"))
        .unwrap()
        .starts_with(b"%PDF"));
    assert!(run("c.png", &["--format", "svg"]).status.success());
    assert_eq!(listing(), ["a.png", "b.PDF", "c.svg"]);
    assert!(run("d", &[]).status.success());
    assert_eq!(
        listing(),
        ["a.png", "b.PDF", "c.svg", "d.pdf", "d.png", "d.svg"]
    );
    let out = run("e.jpg", &[]);
    assert!(!out.status.success());
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        e.contains("cannot tell the format of") && e.contains("e.jpg") && e.contains("--format"),
        "{e}"
    );
    assert_eq!(listing().len(), 6, "nothing written for e.jpg");
    std::fs::remove_dir_all(&dir).ok();
}
