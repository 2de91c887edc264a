//! Any input: every reproducer of the robustness review as a command-line test, with the
//! expected outcome (a correct answer, or a clear error naming the flag or the file).

use crate::{segflux, segflux_err, segflux_json};

fn write_temp(name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("segflux-harden-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

fn family(name: &str, formula: &str) -> String {
    write_temp(
        &format!("{name}.ron"),
        &format!("(name: \"{name}\", formula: \"{formula}\")"),
    )
}

/// Class 1: deep formulas are refused with the limit named, never a stack overflow.
#[test]
fn deep_formulas_are_clear_errors() {
    let n = 10_000;
    let cases = [
        (
            "parens",
            format!("{}phi{}*(1-phi)", "(".repeat(n), ")".repeat(n)),
        ),
        (
            "exps",
            format!("phi*(1-phi)*{}phi{}", "exp(".repeat(n), ")".repeat(n)),
        ),
        (
            "horner",
            format!("phi*(1-phi)*{}1{}", "(1+phi*".repeat(n), ")".repeat(n)),
        ),
        ("minus", format!("phi*(1-phi)*{}1", "-".repeat(100_000))),
        (
            "sum",
            format!("phi*(1-phi)*({})", vec!["phi"; 40_000].join("+")),
        ),
    ];
    for (name, formula) in cases {
        let p = family(name, &formula);
        let out = segflux(&["analyse", "--flux", &p]);
        assert_eq!(out.status.code(), Some(1), "{name}: {out:?}");
        let e = String::from_utf8_lossy(&out.stderr);
        assert!(e.contains("limit of"), "{name}: {e}");
    }
}

/// Class 2: a 1000-factor product analyses quickly (the time is measured in the benches;
/// here the answer): with equal factors the derivative is collected into a power, with
/// distinct factors it is evaluated by Taylor propagation and not printed.
#[test]
fn thousand_factor_products_analyse() {
    let equal = String::from("phi*(1-phi)*") + &vec!["(1+0.001*phi)"; 998].join("*");
    let v = segflux_json(&["analyse", "--flux", &family("equal", &equal), "--json"]);
    assert_eq!(
        v["derivative"],
        "(1 - 2 * phi) * (1 + 0.001 * phi)^998 + 0.998 * phi * (1 - phi) * (1 + 0.001 * phi)^997"
    );
    // F = phi (1 - phi) (1 + h phi)^n, h = 1e-3, n = 998: F' = 0 where
    // (1 - 2 phi)(1 + h phi) + n h phi (1 - phi) = 0, i.e. a phi^2 + b phi + c = 0.
    let (h, n) = (1e-3f64, 998.0f64);
    let (a, b, c) = (-(2.0 * h + n * h), h - 2.0 + n * h, 1.0);
    let root = (-b - (b * b - 4.0 * a * c).sqrt()) / (2.0 * a);
    let got = v["phi_max"].as_f64().unwrap();
    assert!((got - root).abs() < 1e-12, "{got} vs {root}");

    let distinct = String::from("phi*(1-phi)*")
        + &(0..998)
            .map(|k| format!("(1+{}*phi)", 1e-3 + k as f64 * 1e-6))
            .collect::<Vec<_>>()
            .join("*");
    let v = segflux_json(&[
        "analyse",
        "--flux",
        &family("distinct", &distinct),
        "--json",
    ]);
    assert!(
        v["derivative"].as_str().unwrap().contains("not shown"),
        "{}",
        v["derivative"]
    );
    assert!(v["phi_max"].as_f64().unwrap() > 0.5);
}

/// Class 3: devices, FIFOs and huge files are refused without reading.
#[test]
fn unbounded_reads_are_refused() {
    for dev in ["/dev/zero", "/dev/urandom"] {
        let e = segflux_err(&["analyse", "--flux", dev]);
        assert!(e.contains("is not a regular file"), "{dev}: {e}");
        let e = segflux_err(&[
            "profile",
            "--flux",
            "cubic",
            "--phi0",
            "0.5",
            "--sr",
            "1",
            "--xi",
            "0.1",
            "--velocity",
            dev,
        ]);
        assert!(e.contains("is not a regular file"), "{dev}: {e}");
    }
    let fifo = std::env::temp_dir().join(format!("segflux-fifo-{}", std::process::id()));
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if made.is_ok_and(|s| s.success()) {
        let e = segflux_err(&["analyse", "--flux", fifo.to_str().unwrap()]);
        assert!(e.contains("is not a regular file"), "{e}");
        let _ = std::fs::remove_file(&fifo);
    }
    let big = write_temp("big.ron", &" ".repeat(2 << 20));
    let e = segflux_err(&["analyse", "--flux", &big]);
    assert!(e.contains("more than the limit of 1048576 bytes"), "{e}");
}

/// Class 4: grid and point counts beyond the memory cap are refused before allocation.
#[test]
fn huge_grids_are_refused() {
    let out = write_temp("never.csv", "");
    let base = [
        "field", "--flux", "cubic", "--phi0", "0.5", "--sr", "1", "--out", &out,
    ];
    let mut a = base.to_vec();
    a.extend(["--nx", "1000000000"]);
    let e = segflux_err(&a);
    assert!(e.contains("--nx * --nz = 100000000000"), "{e}");
    let mut a = base.to_vec();
    a.extend(["--nx", "100000", "--nz", "100000"]);
    let e = segflux_err(&a);
    assert!(e.contains("more than the limit"), "{e}");
    let e = segflux_err(&[
        "profile",
        "--flux",
        "cubic",
        "--phi0",
        "0.5",
        "--sr",
        "1",
        "--xi",
        "0.1",
        "--points",
        "100000000000",
    ]);
    assert!(e.contains("--points = 100000000000"), "{e}");
    let e = segflux_err(&[
        "profile", "--flux", "cubic", "--phi0", "0.5", "--sr", "1", "--xi", "0.1", "--points", "0",
    ]);
    assert!(e.contains("at least 2 sample points"), "{e}");
}

/// Class 10: a file starting with a UTF-8 byte-order mark is read.
#[test]
fn byte_order_mark_is_accepted() {
    let p = write_temp("bom.ron", "\u{feff}(name: \"q\", formula: \"phi*(1-phi)\")");
    let v = segflux_json(&["analyse", "--flux", &p, "--json"]);
    assert_eq!(v["phi_max"], 0.5);
}
