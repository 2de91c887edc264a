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
