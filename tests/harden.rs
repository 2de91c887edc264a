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

/// Longest error message for a formula of any length: the message itself (~150
/// characters), a window of 60 characters each side of the column with two ellipses, and
/// the caret line under it.
const FORMULA_MESSAGE_MAX: usize = 500;

/// Class 1: deep formulas are refused with the limit named, never a stack overflow; the
/// message quotes a window around the column, never the whole formula.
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
        // Past the length limit (over 200 000 characters).
        ("long", vec!["phi*(1-phi)"; 40_000].join("+")),
        // A name of 100 000 characters.
        ("name", format!("phi*(1-phi)*{}", "x".repeat(100_000))),
    ];
    for (name, formula) in cases {
        let p = family(name, &formula);
        let out = segflux(&["analyse", "--flux", &p]);
        assert_eq!(out.status.code(), Some(1), "{name}: {out:?}");
        let e = String::from_utf8_lossy(&out.stderr);
        assert!(e.contains("limit of") || name == "name", "{name}: {e}");
        assert!(
            e.chars().count() <= FORMULA_MESSAGE_MAX,
            "{name}: {} characters: {}",
            e.chars().count(),
            &e[..FORMULA_MESSAGE_MAX]
        );
        assert!(e.contains("..."), "{name}: {e}");
        // The caret points into the quoted line: the last two lines are the window and the
        // caret, which is no longer than the window.
        let lines: Vec<&str> = e.trim_end().lines().collect();
        let (window, caret) = (lines[lines.len() - 2], lines[lines.len() - 1]);
        assert!(
            caret.trim_start() == "^" && caret.len() <= window.len(),
            "{name}: {e}"
        );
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
        "(1 + 0.001 * phi)^997 * (1 - 1.001 * phi - phi^2)"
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
    // Inflow files (RON and CSV), data files and velocity files, through the same reader,
    // for every command that reads them.
    let inflow_runs = |path: &str| {
        [
            vec![
                "simulate", "--flux", "cubic", "--sr", "1", "--cells", "10", "--xi-end", "0.1",
                "--inflow", path,
            ],
            vec![
                "track", "--flux", "cubic", "--sr", "1", "--delta", "0.05", "--xi-end", "0.1",
                "--inflow", path,
            ],
            vec![
                "fit",
                "--flux",
                "cubic",
                "--free",
                "gamma",
                "--sr",
                "1",
                "--psi-a",
                "0.3",
                "--profiles",
                path,
            ],
            vec![
                "fit",
                "--flux",
                "cubic",
                "--free",
                "gamma",
                "--sr",
                "1",
                "--psi-a",
                "0.3",
                "--observables",
                path,
            ],
            vec![
                "fit",
                "--flux",
                "cubic",
                "--free",
                "gamma",
                "--sr",
                "1",
                "--z-a",
                "0.3",
                "--velocity",
                path,
                "--observables",
                "data/section63_observables.csv",
            ],
            vec![
                "simulate",
                "--flux",
                "cubic",
                "--sr",
                "1",
                "--cells",
                "10",
                "--xi-end",
                "0.1",
                "--psi-a",
                "0.3",
                "--velocity",
                path,
            ],
        ]
        .into_iter()
        .map(|a| a.into_iter().map(String::from).collect::<Vec<_>>())
        .collect::<Vec<_>>()
    };
    for dev in ["/dev/zero", "/dev/urandom"] {
        for a in inflow_runs(dev) {
            let a: Vec<&str> = a.iter().map(String::as_str).collect();
            let e = segflux_err(&a);
            assert!(e.contains("is not a regular file"), "{a:?}: {e}");
        }
    }
    for name in ["fifo", "fifo.csv"] {
        let fifo = std::env::temp_dir().join(format!("segflux-{}-{name}", std::process::id()));
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if made.is_ok_and(|s| s.success()) {
            let f = fifo.to_str().unwrap();
            let e = segflux_err(&["analyse", "--flux", f]);
            assert!(e.contains("is not a regular file"), "{e}");
            for a in inflow_runs(f) {
                let a: Vec<&str> = a.iter().map(String::as_str).collect();
                let e = segflux_err(&a);
                assert!(e.contains("is not a regular file"), "{a:?}: {e}");
            }
            let _ = std::fs::remove_file(&fifo);
        }
    }
    let big = write_temp("big.ron", &" ".repeat(2 << 20));
    let o = segflux(&["analyse", "--flux", &big]);
    assert!(
        !o.status.success(),
        "analyse of the {}-byte {big} must fail; stdout: {}",
        std::fs::metadata(&big).map_or(0, |m| m.len()),
        String::from_utf8_lossy(&o.stdout)
    );
    let e = String::from_utf8_lossy(&o.stderr);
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

/// Class 5: invalid fluxes are rejected with the place named; `simulate` never runs them.
#[test]
fn invalid_fluxes_are_rejected() {
    let pole = family("pole", "phi*(1-phi)/((phi-0.3)^2)");
    let e = segflux_err(&["analyse", "--flux", &pole]);
    assert!(
        e.contains("cannot prove the flux valid on phi in [0.29999"),
        "{e}"
    );
    assert!(e.contains("a pole"), "{e}");
    let e = segflux_err(&[
        "simulate", "--flux", &pole, "--sr", "1", "--phi0", "0.5", "--cells", "20", "--xi-end",
        "0.1",
    ]);
    assert!(e.contains("a pole"), "{e}");
    let dip = family("dip", "phi*(1-phi)*(1-2*exp(-((phi-0.3001)/1e-4)^2))");
    let e = segflux_err(&["homogeneous", "--flux", &dip, "--phi0", "0.5", "--sr", "1"]);
    assert!(
        e.contains("<= 0; a segregation flux must be positive"),
        "{e}"
    );
}

/// Class 5 for velocity profiles: a pole or a negative dip between the sample points.
#[test]
fn invalid_velocity_profiles_are_rejected() {
    let base = [
        "profile", "--flux", "cubic", "--phi0", "0.5", "--sr", "1", "--xi", "0.1",
    ];
    let run = |formula: &str, name: &str| {
        let p = write_temp(
            &format!("{name}.ron"),
            &format!("(name: \"{name}\", formula: \"{formula}\")"),
        );
        let mut a = base.to_vec();
        a.extend(["--velocity", &p]);
        crate::segflux(&a)
    };
    let out = run("1/((z-0.3)^2)", "upole");
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && e.contains("velocity profile `upole`"),
        "{e}"
    );
    assert!(e.contains("no finite bound"), "{e}");
    let out = run("1-1.5*exp(-((z-0.3001)/1e-4)^2)", "udip");
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && e.contains("positive inside"),
        "{e}"
    );
    // Valid ones, including u = 0 at a wall and an infinite slope there.
    for (f, n) in [
        ("5/3*(1-(1-z)^1.5)", "ubagnold"),
        ("z^0.25", "upower"),
        ("sqrt(z)*(1-z)", "uzero"),
    ] {
        let out = run(f, n);
        assert!(
            out.status.success(),
            "{f}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

/// Class 7: valid fluxes that used to be rejected, with answers checked in closed form.
#[test]
fn valid_fluxes_at_any_scale_are_accepted() {
    let golden = (5f64.sqrt() - 1.0) / 2.0;
    for (name, formula) in [
        ("big", "phi*(1-phi)*exp(phi)*1e200"),
        ("tiny", "phi*(1-phi)*exp(phi)*1e-320"),
        ("shifted", "phi*(1-phi)*exp(547+phi)"),
    ] {
        let v = segflux_json(&["analyse", "--flux", &family(name, formula), "--json"]);
        let x = v["phi_max"].as_f64().unwrap();
        assert!((x - golden).abs() < 1e-14, "{name}: {x}");
        assert!(v["log10_scale"].as_f64().unwrap().is_finite(), "{name}");
    }
    // The scale of the tiny one is beyond f64: null, with its logarithm.
    let v = segflux_json(&[
        "analyse",
        "--flux",
        &family("tiny", "phi*(1-phi)*exp(phi)*1e-320"),
        "--json",
    ]);
    assert!(v["scale"].is_null(), "{}", v["scale"]);
    let l = v["log10_scale"].as_f64().unwrap();
    // 0.25 / max F with max F = 1e-320 golden (1 - golden) e^golden (1e-320 as parsed).
    let want = (0.25 / (golden * (1.0 - golden) * golden.exp())).log10() - 1e-320f64.log10();
    assert!((l - want).abs() < 1e-9, "{l} vs {want}");
    let v = segflux_json(&[
        "analyse",
        "--flux",
        &family("steep", "phi*(1-phi)*exp(-300*phi)"),
        "--json",
    ]);
    let root = (302.0 - (302.0f64 * 302.0 - 1200.0).sqrt()) / 600.0;
    assert!(
        (v["phi_max"].as_f64().unwrap() - root).abs() < 1e-15,
        "{}",
        v["phi_max"]
    );
}

/// Class 6: a feature of width 1e-6 is the maximum, with all four inflections.
#[test]
fn narrow_features_are_analysed() {
    let f = family("bump", "phi*(1-phi)*(1+1/(1+1e12*(phi-0.3001)^2))");
    let v = segflux_json(&["analyse", "--flux", &f, "--json"]);
    assert!(
        (v["phi_max"].as_f64().unwrap() - 0.3001).abs() < 1e-8,
        "{}",
        v["phi_max"]
    );
    assert_eq!(
        v["inflections"].as_array().unwrap().len(),
        4,
        "{}",
        v["inflections"]
    );
}

/// Class 9: messages name the flag that was wrong.
#[test]
fn messages_name_the_flag() {
    let e = segflux_err(&[
        "homogeneous",
        "--flux",
        "cubic",
        "--phi0",
        "0.5",
        "--sr",
        "1",
        "--at",
        "2",
    ]);
    assert!(e.contains("cannot read `--at 2`: expected XI,PSI"), "{e}");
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
        "exponential:0",
    ]);
    assert!(e.contains("cannot read `--velocity exponential:0`"), "{e}");
    // `--at` of the whole-line commands (track, riemann) is `--at`, not `--set`.
    for cmd in [
        &[
            "track", "--flux", "cubic", "--sr", "0.5", "--psi-a", "0.5", "--delta", "0.05",
            "--xi-end", "1", "--at", "1,nan",
        ][..],
        &[
            "riemann", "--flux", "cubic", "--left", "0", "--right", "1", "--sr", "1", "--at",
            "1,nan",
        ][..],
    ] {
        let e = segflux_err(cmd);
        assert!(
            e.contains("cannot read `--at 1,nan`: PSI must be finite"),
            "{e}"
        );
        assert!(!e.contains("--set"), "{e}");
    }
}

/// `figure N --out DIR` where DIR exists and is not a directory: the error is that it is
/// not a directory, not "File exists" (which is what creating it says).
#[test]
fn figure_out_that_is_a_file_says_not_a_directory() {
    let file = write_temp("not-a-directory", "");
    let mut outs = vec![file];
    if std::path::Path::new("/dev/full").exists() {
        outs.push("/dev/full".into());
    }
    for out in outs {
        let e = segflux_err(&["figure", "10", "--format", "svg", "--out", &out]);
        assert!(
            e.contains(&format!("cannot write `{out}`: not a directory")),
            "{e}"
        );
        assert!(!e.contains("File exists"), "{e}");
    }
}

/// Class 8: an extreme exponential profile stays finite.
#[test]
fn extreme_exponential_profiles_are_finite() {
    for beta in ["1e300", "-1e300", "800", "-800"] {
        let v = segflux_json(&[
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
            &format!("exponential:{beta}"),
            "--points",
            "5",
            "--json",
        ]);
        for s in v["samples"].as_array().unwrap() {
            for k in ["z", "psi", "phi"] {
                let x = s[k].as_f64().unwrap_or(f64::NAN);
                assert!((0.0..=1.0).contains(&x), "beta {beta}: {k} = {}", s[k]);
            }
        }
    }
}

/// Class 10: values given to profiles that take none are refused.
#[test]
fn profiles_without_values_refuse_one() {
    for v in ["bagnold:2", "plug:1"] {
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
            v,
        ]);
        assert!(e.contains("takes no value"), "{v}: {e}");
    }
}

/// Class 11: `--out -` writes to stdout, `--out DIR/` inside DIR.
#[test]
fn field_out_is_stdout_or_inside_a_directory() {
    let out = segflux(&[
        "field", "--flux", "cubic", "--phi0", "0.5", "--sr", "1", "--nx", "3", "--nz", "2",
        "--out", "-",
    ]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.starts_with("xi,psi,phi\n") && text.lines().count() == 7,
        "{text}"
    );
    let dir = std::env::temp_dir().join(format!("segflux-outdir-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let arg = format!("{}/", dir.display());
    let out = segflux(&[
        "field", "--flux", "cubic", "--phi0", "0.5", "--sr", "1", "--nx", "3", "--nz", "2",
        "--out", &arg,
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(dir.join("field.csv").is_file());
    assert!(!std::path::Path::new(&format!("{}.csv", dir.display())).exists());
}

/// Class 8: extreme S_r and subnormal concentrations are refused with the flag named, never
/// printed as an "infinity" that means something else.
#[test]
fn extreme_values_are_clear_errors() {
    for sr in ["5e-324", "1e-308", "1e300"] {
        let e = segflux_err(&[
            "homogeneous",
            "--flux",
            "cubic",
            "--phi0",
            "0.5",
            "--sr",
            sr,
        ]);
        assert!(
            e.contains(&format!("--sr = {:e}", sr.parse::<f64>().unwrap()))
                && e.contains("S_r must lie in"),
            "{sr}: {e}"
        );
    }
    let e = segflux_err(&[
        "homogeneous",
        "--flux",
        "cubic",
        "--phi0",
        "5e-324",
        "--sr",
        "1",
    ]);
    assert!(
        e.contains("--phi0 = 5e-324") && e.contains("subnormal"),
        "{e}"
    );
    let v = segflux_json(&[
        "homogeneous",
        "--flux",
        "cubic",
        "--phi0",
        "1e-300",
        "--sr",
        "1",
        "--json",
    ]);
    assert!(v.is_object());
}

/// Run segflux with its stdout a pipe whose reader has already gone: every write is EPIPE.
fn segflux_closed_stdout(args: &[&str]) -> std::process::Output {
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    std::process::Command::new(env!("CARGO_BIN_EXE_segflux"))
        .args(args)
        .stdout(writer)
        .stderr(std::process::Stdio::piped())
        .output()
        .unwrap()
}

/// `segflux ... | head`: a reader that stops early ends the command quietly (exit 0, nothing on
/// stderr), never with a panic; a stdout that cannot be written (a full device) is an error.
#[test]
fn closed_stdout_is_quiet() {
    let cases: [&[&str]; 5] = [
        &["analyse", "--flux", "cubic"],
        &["analyse", "--flux", "cubic", "--json"],
        &[
            "simulate", "--flux", "cubic", "--phi0", "0.5", "--sr", "1", "--cells", "2000",
            "--xi-end", "0.001", "--json",
        ],
        &[
            "field", "--flux", "cubic", "--phi0", "0.5", "--sr", "1", "--nx", "300", "--nz", "300",
            "--out", "-",
        ],
        &["verify", "--grid", "ci", "--json"],
    ];
    for args in cases {
        let out = segflux_closed_stdout(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{args:?}: {:?} {err}", out.status);
        assert!(err.is_empty(), "{args:?}: {err}");
    }
    if std::path::Path::new("/dev/full").exists() {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_segflux"))
            .args(["analyse", "--flux", "cubic"])
            .stdout(full)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{err}");
        assert!(
            err.contains("cannot write to standard output") && !err.contains("panicked"),
            "{err}"
        );
    }
}

/// Class 10: a flag that would do nothing is refused with its name, never silently ignored.
#[test]
fn flags_that_do_nothing_are_refused() {
    let sim = [
        "simulate", "--flux", "cubic", "--phi0", "0.5", "--sr", "1", "--cells", "20", "--xi-end",
        "0.1",
    ];
    let with = |base: &[&str], more: &[&str]| -> Vec<String> {
        base.iter().chain(more).map(|s| s.to_string()).collect()
    };
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            with(
                &[
                    "homogeneous",
                    "--flux",
                    "cubic",
                    "--phi0",
                    "0.5",
                    "--sr",
                    "1",
                ],
                &["--waves"],
            ),
            "`--waves` has no effect",
        ),
        (
            with(
                &["graded", "--flux", "cubic", "--psi-a", "0.5", "--sr", "1"],
                &["--waves"],
            ),
            "`--waves` has no effect",
        ),
        (
            with(&sim, &["--order", "1", "--limiter", "mc"]),
            "`--limiter` has no effect",
        ),
        (
            with(&sim, &["--grid", "physical"]),
            "`--grid` has no effect",
        ),
        (
            with(&sim, &["--stations", "0.05"]),
            "`--stations` has no effect",
        ),
        (
            with(
                &sim,
                &["--stations", "0.05,0.2", "--csv", "/nonexistent/x.csv"],
            ),
            "cannot read `--stations 0.2`: the station lies beyond --xi-end 0.1",
        ),
        (
            with(
                &[
                    "field", "--flux", "cubic", "--phi0", "0.5", "--sr", "1", "--out", "-",
                ],
                &["--json"],
            ),
            "`--json` has no effect",
        ),
        (
            with(
                &[
                    "field", "--flux", "cubic", "--phi0", "0.5", "--sr", "1", "--out", "-",
                ],
                &["--delta", "0.01"],
            ),
            "`--delta` has no effect",
        ),
    ];
    for (args, want) in &cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let e = segflux_err(&args);
        assert!(e.contains(want), "{args:?}: {e}");
    }
    for flag in [
        ["--phi0", "0.5"],
        ["--psi-a", "0.5"],
        ["--sr", "2"],
        ["--velocity", "bagnold"],
    ] {
        let e = segflux_err(&[
            "plot", "flux", "--flux", "cubic", "--out", "-", flag[0], flag[1],
        ]);
        assert!(
            e.contains(&format!(
                "`{}` has no effect here: a flux plot does not use it",
                flag[0]
            )),
            "{e}"
        );
    }
    let e = segflux_err(&[
        "plot", "graded", "--flux", "cubic", "--psi-a", "0.5", "--phi0", "0.5", "--out", "-",
    ]);
    assert!(e.contains("`--phi0` has no effect"), "{e}");
    // The flags still work where they count.
    let v = segflux_json(&[
        "homogeneous",
        "--flux",
        "cubic",
        "--phi0",
        "0.5",
        "--sr",
        "1",
        "--waves",
        "--json",
    ]);
    assert!(v["waves"].is_array(), "{v}");
    let v = segflux_json(&[&sim[..], &["--order", "1", "--json"]].concat());
    assert_eq!(v["order"], 1);
    let csv = std::env::temp_dir().join(format!("segflux-stations-{}.csv", std::process::id()));
    let csv = csv.to_str().unwrap();
    let out = segflux(&[&sim[..], &["--stations", "0.05,0.1", "--csv", csv]].concat());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(csv).unwrap();
    // Two stations (0.1 is xi-end itself) of 20 cells and the header.
    assert_eq!(text.lines().count(), 41, "{text}");
    std::fs::remove_file(csv).ok();
}

/// Class 11: `plot --out DIR/` writes inside DIR under the kind's name, `--out -` writes one
/// SVG to stdout, and a binary format to stdout is a clear error.
#[test]
fn plot_out_is_stdout_or_inside_a_directory() {
    let out = segflux(&[
        "plot", "flux", "--flux", "cubic", "--format", "svg", "--out", "-",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.starts_with("<?xml") || text.starts_with("<svg"),
        "{}",
        &text[..80.min(text.len())]
    );
    assert!(text.trim_end().ends_with("</svg>"));
    assert!(!std::path::Path::new("-").exists() && !std::path::Path::new("-.svg").exists());
    let e = segflux_err(&["plot", "flux", "--flux", "cubic", "--out", "-"]);
    assert!(
        e.contains("`--out -` writes to standard output") && e.contains("`--format svg`"),
        "{e}"
    );

    let dir = std::env::temp_dir().join(format!("segflux-plotdir-{}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    let arg = format!("{}/", dir.display());
    let out = segflux(&[
        "plot",
        "homogeneous",
        "--flux",
        "cubic",
        "--phi0",
        "0.5",
        "--format",
        "svg",
        "--out",
        &arg,
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(dir.join("homogeneous.svg").is_file());
    assert!(!std::path::Path::new(&format!("{}.svg", dir.display())).exists());
    // An existing directory without the slash is a directory too.
    let out = segflux(&[
        "plot",
        "flux",
        "--flux",
        "cubic",
        "--format",
        "svg",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(dir.join("flux.svg").is_file());
    std::fs::remove_dir_all(&dir).ok();
}

/// Relative mass drift allowed over a run: each step rounds every cell once (~1e-16), and
/// 180 steps of 100 cells stay near 1e-14; 1e-12 catches any real leak.
const MASS_DRIFT_MAX: f64 = 1e-12;
/// A fully mixed profile equals the inflow's mean to the rounding of the solves (~1e-15).
const MIXED_TOL: f64 = 1e-12;

/// Class 8: `simulate --dr 1e15` (and any D_r) keeps phi in [0, 1]; so strong a remixing
/// mixes the profile fully, to the inflow's mean.
#[test]
fn any_remixing_keeps_phi_in_bounds() {
    for dr in ["1e-3", "1", "1e3", "1e15"] {
        let v = segflux_json(&[
            "simulate", "--flux", "cubic", "--psi-a", "0.3", "--sr", "1", "--dr", dr, "--cells",
            "100", "--xi-end", "0.5", "--json",
        ]);
        let (lo, hi) = (
            v["march_phi_min"].as_f64().unwrap(),
            v["march_phi_max"].as_f64().unwrap(),
        );
        assert!(
            (0.0..=1.0).contains(&lo) && (0.0..=1.0).contains(&hi),
            "{dr}: [{lo}, {hi}]"
        );
        assert!(
            v["mass_drift"].as_f64().unwrap() < MASS_DRIFT_MAX,
            "{dr}: {v}"
        );
        if dr == "1e15" {
            for p in v["profile"]["phi"].as_array().unwrap() {
                assert!((p.as_f64().unwrap() - 0.7).abs() < MIXED_TOL, "{p}");
            }
        }
    }
}

/// Every capped loop names the count it reached: the subdivision budget of the proofs, the
/// steps of a march, the fronts of a tracking.
#[test]
fn loop_caps_name_the_count() {
    let osc = family("osc", "phi*(1-phi)*(2+sin(1e6*phi))");
    let e = segflux_err(&["analyse", "--flux", &osc]);
    assert!(e.contains("subdivision budget of 50000 boxes"), "{e}");
    let e = segflux_err(&[
        "simulate",
        "--flux",
        "cubic",
        "--phi0",
        "0.5",
        "--sr",
        "1",
        "--cells",
        "100",
        "--xi-end",
        "10",
        "--max-steps",
        "10",
    ]);
    assert!(
        e.contains("more than the limit of 10")
            && e.contains("a shorter --xi-end, or raise the step limit (--max-steps)"),
        "{e}"
    );
}

/// Class 8: an inflow far below the flush threshold of the upwind tail (phi0 = 1e-300)
/// keeps its mass: the threshold is relative to the inflow (it set everything to zero in
/// the first step, a mass drift of 1, that the fixed-decimal summary printed as
/// `mass 0.000000000000000 (inflow 0.000000000000000)`).
#[test]
fn tiny_inflow_keeps_its_mass() {
    for order in ["1", "2"] {
        let v = segflux_json(&[
            "simulate", "--flux", "cubic", "--phi0", "1e-300", "--sr", "0.5", "--cells", "50",
            "--xi-end", "0.5", "--order", order, "--json",
        ]);
        let drift = v["mass_drift"].as_f64().unwrap();
        assert!(drift < 1e-12, "order {order}: drift {drift}");
    }
    let out = segflux(&[
        "simulate", "--flux", "cubic", "--phi0", "1e-300", "--sr", "0.5", "--cells", "50",
        "--xi-end", "0.5",
    ]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("(inflow 1.0000000000000002e-300)"), "{text}");
}
