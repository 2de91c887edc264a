//! The command line contract (DESIGN.md): flags, JSON keys, errors on stderr.

use crate::{segflux_err, segflux_json};

#[test]
fn analyse_json_has_the_contract_keys() {
    let v = segflux_json(&["analyse", "--flux", "quadratic", "--json"]);
    for key in [
        "scale",
        "phi_max",
        "convex",
        "inflections",
        "phi_c",
        "phi_d",
    ] {
        assert!(v.get(key).is_some(), "key {key}");
    }
    assert!(v["phi_c"].is_null());
}

#[test]
fn bad_inputs_give_clear_errors() {
    let e = segflux_err(&["analyse", "--flux", "nope"]);
    assert!(
        e.contains("unknown flux `nope`") && e.contains("cubic"),
        "{e}"
    );
    let e = segflux_err(&["analyse", "--flux", "cubic", "--set", "beta=1"]);
    assert!(
        e.contains("no parameter `beta`") && e.contains("gamma"),
        "{e}"
    );
    let e = segflux_err(&["analyse", "--flux", "cubic", "--set", "gamma=1.5"]);
    assert!(e.contains("outside its range [0, 1]"), "{e}");
    let e = segflux_err(&["analyse", "--flux", "cubic", "--set", "gamma"]);
    assert!(
        e.contains("cannot read `--set gamma`: expected NAME=VALUE"),
        "{e}"
    );
    let e = segflux_err(&["analyse", "--flux", "cubic", "--set", "gamma=abc"]);
    assert!(e.contains("`abc` is not a number"), "{e}");
    let e = segflux_err(&["image", "--flux", "cubic", "--phi", "1.5"]);
    assert!(e.contains("--phi = 1.5 is outside [0, 1]"), "{e}");
}

fn write_temp(name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("segflux-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

#[test]
fn bad_flux_files_give_located_errors() {
    let p = write_temp("malformed.ron", "(\n  name: \"x\",\n  formula: phi,\n)\n");
    let e = segflux_err(&["analyse", "--flux", &p]);
    assert!(e.contains(":3:"), "line 3 is named: {e}");
    let p = write_temp(
        "unknown.ron",
        "(name: \"x\", formula: \"phi*(1-phi)\", colour: 1)",
    );
    let e = segflux_err(&["analyse", "--flux", &p]);
    assert!(e.contains("colour"), "{e}");
    let p = write_temp("parse.ron", "(name: \"x\", formula: \"phi * (1 - \")");
    let e = segflux_err(&["analyse", "--flux", &p]);
    assert!(e.contains("column"), "{e}");
    let p = write_temp(
        "ident.ron",
        "(name: \"x\", formula: \"phi * (1 - gama * phi)\")",
    );
    let e = segflux_err(&["analyse", "--flux", &p]);
    assert!(e.contains("gama") && e.contains("column 12"), "{e}");
    let p = write_temp(
        "nonzero.ron",
        "(name: \"x\", formula: \"phi * (1 - phi) + 0.1\")",
    );
    let e = segflux_err(&["analyse", "--flux", &p]);
    assert!(e.contains("F(0) = 1e-1"), "{e}");
    let p = write_temp(
        "negative.ron",
        "(name: \"x\", formula: \"phi * (1 - phi) * (0.5 - phi)\")",
    );
    let e = segflux_err(&["analyse", "--flux", &p]);
    assert!(e.contains("must be positive inside (0, 1)"), "{e}");
    let p = write_temp(
        "greenberg.ron",
        "(name: \"g\", formula: \"phi * ln(1 / phi)\")",
    );
    let e = segflux_err(&["analyse", "--flux", &p]);
    assert!(e.contains("F(0) = NaN") && e.contains("pure phase"), "{e}");
    let p = write_temp(
        "slope.ron",
        "(name: \"s\", formula: \"sqrt(phi) * (1 - phi)\")",
    );
    let e = segflux_err(&["analyse", "--flux", &p]);
    assert!(e.contains("F'(0) = inf is not finite"), "{e}");
    let p = write_temp("range.ron", "(name: \"r\", formula: \"phi*(1-phi)\", parameters: {\"k\": (default: 2.0, min: 0.0, max: 1.0)})");
    let e = segflux_err(&["analyse", "--flux", &p]);
    assert!(e.contains("default 2 of `k` is outside"), "{e}");
}

/// `field --format npy` holds the CSV's numbers bit for bit, as an array of shape
/// (nx, nz, columns) that NumPy reads (the header is parsed here as `np.load` parses it).
#[test]
fn field_npy_is_the_csv_with_its_shape() {
    let dir = std::env::temp_dir().join(format!("segflux-npy-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for velocity in [None, Some("bagnold")] {
        let mut a = vec![
            "field", "--flux", "cubic", "--psi-a", "0.3", "--sr", "1", "--nx", "4", "--nz", "5",
        ];
        if let Some(v) = velocity {
            a.extend(["--velocity", v]);
        }
        let csv = crate::segflux(&[a.clone(), vec!["--out", "-"]].concat());
        assert!(csv.status.success());
        let csv = String::from_utf8(csv.stdout).unwrap();
        let rows: Vec<Vec<f64>> = csv
            .lines()
            .skip(1)
            .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
            .collect();
        let out = dir.join("f.npy");
        let o =
            crate::segflux(&[a, vec!["--out", out.to_str().unwrap(), "--format", "npy"]].concat());
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let bytes = std::fs::read(&out).unwrap();
        assert_eq!(&bytes[..8], b"\x93NUMPY\x01\x00");
        let hlen = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
        assert_eq!((10 + hlen) % 64, 0, "the data start 64-byte aligned");
        let header = std::str::from_utf8(&bytes[10..10 + hlen]).unwrap();
        let cols = rows[0].len();
        assert!(
            header.contains(&format!("'shape': (4, 5, {cols})"))
                && header.contains("'descr': '<f8'")
                && header.contains("'fortran_order': False")
                && header.ends_with('\n'),
            "{header}"
        );
        let values: Vec<f64> = bytes[10 + hlen..]
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
            .collect();
        let flat: Vec<f64> = rows.concat();
        assert_eq!(values.len(), flat.len());
        assert!(values
            .iter()
            .zip(&flat)
            .all(|(a, b)| a.to_bits() == b.to_bits()));
    }
    let e = segflux_err(&[
        "field", "--flux", "cubic", "--psi-a", "0.3", "--sr", "1", "--out", "-", "--format", "npy",
    ]);
    assert!(e.contains("--out -") && e.contains("binary"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Every subcommand that takes `--flux` names every built-in family (the files of
/// `fluxes/`) in its help.
#[test]
fn flux_help_names_every_built_in_family() {
    let mut families: Vec<String> = std::fs::read_dir("fluxes")
        .unwrap()
        .filter_map(|e| {
            let p = e.unwrap().path();
            (p.extension()? == "ron").then(|| p.file_stem().unwrap().to_string_lossy().into_owned())
        })
        .collect();
    families.sort();
    assert!(families.len() >= 5, "{families:?}");
    for sub in [
        "analyse",
        "image",
        "homogeneous",
        "graded",
        "profile",
        "field",
        "simulate",
        "riemann",
        "track",
        "fit",
        "sweep",
    ] {
        let o = crate::segflux(&[sub, "--help"]);
        let help = String::from_utf8_lossy(&o.stdout);
        // The flag's line and its help, which clap writes on the same line or the next.
        let line: String = help
            .lines()
            .skip_while(|l| !l.trim_start().starts_with("--flux <"))
            .take(2)
            .collect();
        for f in &families {
            assert!(
                line.contains(f.as_str()),
                "{sub} --help: {f} missing in `{line}`"
            );
        }
    }
}

/// The subcommands `segflux PATH --help` lists under "Commands:" (without `help`).
fn listed_subcommands(help: &str) -> Vec<String> {
    help.lines()
        .skip_while(|l| l.trim() != "Commands:")
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|c| *c != "help")
        .map(str::to_string)
        .collect()
}

/// `segflux X --help` and `segflux X Y --help` print the help of X and of X Y themselves,
/// for every subcommand at every level (walked from the listings), with the usage line
/// naming the whole path; `plot homogeneous|graded|flux` are subcommands of their own
/// (`plot homogeneous --help` printed `plot --help`), each with its own about line.
#[test]
fn every_subcommand_and_plot_kind_prints_its_own_help() {
    let help = |path: &[String]| {
        let mut args: Vec<&str> = path.iter().map(String::as_str).collect();
        args.push("--help");
        let out = crate::segflux(&args);
        assert!(out.status.success(), "{path:?} --help");
        String::from_utf8(out.stdout).unwrap()
    };
    let top = help(&[]);
    let mut stack: Vec<Vec<String>> = listed_subcommands(&top)
        .into_iter()
        .map(|c| vec![c])
        .collect();
    assert!(stack.len() >= 15, "{top}");
    let mut seen = 0;
    while let Some(path) = stack.pop() {
        let text = help(&path);
        let usage = format!("Usage: segflux {}", path.join(" "));
        assert!(
            text.lines()
                .any(|l| l == usage || l.starts_with(&format!("{usage} "))),
            "{path:?}: {text}"
        );
        for sub in listed_subcommands(&text) {
            let mut p = path.clone();
            p.push(sub);
            stack.push(p);
        }
        seen += 1;
    }
    let plot = help(&["plot".into()]);
    assert_eq!(listed_subcommands(&plot), ["homogeneous", "graded", "flux"]);
    for (kind, about, flag) in [
        ("homogeneous", "homogeneous inflow solution", "--phi0"),
        ("graded", "normally graded inflow solution", "--psi-a"),
        ("flux", "Draw a flux", "--flux"),
    ] {
        let text = help(&["plot".into(), kind.into()]);
        assert!(text.starts_with("Draw "), "{kind}: {text}");
        assert!(
            text.contains(about) && text.contains(flag),
            "{kind}: {text}"
        );
        assert_ne!(text, plot, "{kind}");
    }
    assert!(seen >= 20, "{seen} help pages");
}

/// `--formula EXPR --set NAME=VALUE` is the family a RON file with that formula and those
/// defaults would be: the same numbers, with `formula` as its family name.
#[test]
fn inline_formula_is_the_family_it_writes() {
    let dir = std::env::temp_dir().join(format!("segflux-formula-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let ron = dir.join("g.ron");
    std::fs::write(
        &ron,
        r#"(name: "g", formula: "phi*(1-phi)*(1-g*phi)^2", parameters: { "g": (default: 0.6) })"#,
    )
    .unwrap();
    let inline = ["--formula", "phi*(1-phi)*(1-g*phi)^2", "--set", "g=0.6"];
    let file = ["--flux", ron.to_str().unwrap()];
    for sub in [
        vec!["graded", "--psi-a", "0.3", "--sr", "1", "--json"],
        vec!["analyse", "--json"],
        vec![
            "riemann", "--left", "0.2", "--right", "0.9", "--sr", "1", "--json",
        ],
    ] {
        let a = segflux_json(&[sub.clone(), inline.to_vec()].concat());
        let b = segflux_json(&[sub.clone(), file.to_vec()].concat());
        assert_eq!(a["flux"]["family"], "formula", "{sub:?}");
        let strip = |mut v: serde_json::Value| {
            v.as_object_mut().unwrap().remove("flux");
            v
        };
        assert_eq!(strip(a), strip(b), "{sub:?}");
    }
    let e = segflux_err(&["analyse", "--formula", "phi*(1-phi)*(1-g*phi)"]);
    assert!(e.contains('g'), "{e}");
    let e = segflux_err(&["analyse", "--formula", "phi*(1-phi)", "--set", "g=1"]);
    assert!(e.contains("`g` names no identifier"), "{e}");
    let e = segflux_err(&["analyse", "--formula", "phi*(1-phi)", "--flux", "cubic"]);
    assert!(e.contains("cannot be used with"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}
