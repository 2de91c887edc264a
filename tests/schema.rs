//! Every command's `--json` output against its schema in `schema/`: here the top level (the
//! required keys are present, no key is outside the schema, the flux identity has its
//! shape), with no JSON Schema dependency in the Rust build; the full validation of the same
//! outputs with a JSON Schema validator is in `python/tests/test_schema.py`, which `.ci/run`
//! runs.

use serde_json::{json, Value};

use crate::segflux_json;

fn schema(command: &str) -> Value {
    let path = format!(
        "{}/schema/{command}.schema.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// What is wrong with the top level of `value` for the schema of `command`.
fn errors(command: &str, value: &Value) -> Vec<String> {
    let schema = schema(command);
    let mut e = Vec::new();
    let Some(obj) = value.as_object() else {
        return vec!["not an object".into()];
    };
    let props = schema["properties"].as_object().expect("properties");
    for k in schema["required"].as_array().expect("required") {
        let k = k.as_str().unwrap();
        if !obj.contains_key(k) {
            e.push(format!("missing required key `{k}`"));
        }
    }
    for (k, v) in obj {
        match props.get(k) {
            None => e.push(format!("key `{k}` is not in the schema")),
            Some(p) => {
                if let Some(allowed) = p.get("enum").and_then(Value::as_array) {
                    if !allowed.contains(v) {
                        e.push(format!("`{k}` = {v} is not one of {allowed:?}"));
                    }
                }
            }
        }
    }
    if let Some(f) = obj.get("flux") {
        let ok = f["family"].is_string()
            && f["parameters"]
                .as_object()
                .is_some_and(|m| m.values().all(Value::is_number));
        if !ok || f.as_object().map_or(0, |m| m.len()) != 2 {
            e.push(format!("flux {f} is not {{family, parameters}}"));
        }
    }
    e
}

fn assert_valid(command: &str, args: &[&str]) {
    let v = segflux_json(args);
    let e = errors(command, &v);
    assert!(e.is_empty(), "segflux {args:?}:\n{}\n{v}", e.join("\n"));
}

#[test]
fn every_json_output_validates_against_its_schema() {
    let cubic = ["--flux", "cubic", "--set", "gamma=0.9"];
    let with = |cmd: &str, rest: &[&str]| -> Vec<String> {
        let mut a = vec![cmd.to_string()];
        a.extend(cubic.iter().map(|s| s.to_string()));
        a.extend(rest.iter().map(|s| s.to_string()));
        a.push("--json".into());
        a
    };
    let cases: Vec<(&str, Vec<String>)> = vec![
        ("analyse", with("analyse", &[])),
        ("analyse", with("analyse", &["--path", "closed-form"])),
        (
            "analyse",
            vec![
                "analyse".into(),
                "--flux".into(),
                "quadratic".into(),
                "--json".into(),
            ],
        ),
        ("image", with("image", &["--phi", "0.3"])),
        ("image", with("image", &["--phi", "0.05"])),
        (
            "homogeneous",
            with(
                "homogeneous",
                &["--phi0", "0.5", "--sr", "0.5", "--waves", "--at", "1,0.5"],
            ),
        ),
        (
            "homogeneous",
            with("homogeneous", &["--phi0", "0.05", "--sr", "0.5"]),
        ),
        (
            "homogeneous",
            with(
                "homogeneous",
                &["--phi0", "0.9", "--sr", "0.5", "--path", "closed-form"],
            ),
        ),
        (
            "graded",
            with(
                "graded",
                &["--psi-a", "0.5", "--sr", "0.5", "--waves", "--at", "2,0.3"],
            ),
        ),
        (
            "graded",
            with(
                "graded",
                &["--psi-a", "0.9", "--sr", "0.5", "--path", "closed-form"],
            ),
        ),
        (
            "profile",
            with(
                "profile",
                &[
                    "--psi-a", "0.5", "--sr", "0.5", "--xi", "1", "--points", "5",
                ],
            ),
        ),
        (
            "profile",
            with(
                "profile",
                &[
                    "--phi0",
                    "0.5",
                    "--sr",
                    "0.5",
                    "--xi",
                    "1",
                    "--velocity",
                    "bagnold",
                ],
            ),
        ),
        (
            "riemann",
            with(
                "riemann",
                &[
                    "--left", "0.2", "--right", "0.8", "--sr", "0.5", "--at", "1,0.1",
                ],
            ),
        ),
        (
            "track",
            with(
                "track",
                &[
                    "--psi-a", "0.5", "--sr", "0.5", "--delta", "0.02", "--xi-end", "3", "--at",
                    "1,0.5",
                ],
            ),
        ),
        (
            "track",
            with(
                "track",
                &[
                    "--phi0", "0.4", "--sr", "0.5", "--delta", "0.05", "--xi-end", "1",
                ],
            ),
        ),
        (
            "simulate",
            with(
                "simulate",
                &[
                    "--psi-a", "0.5", "--sr", "0.5", "--cells", "40", "--xi-end", "1",
                ],
            ),
        ),
        (
            "simulate",
            with(
                "simulate",
                &[
                    "--phi0",
                    "0.5",
                    "--sr",
                    "0.5",
                    "--dr",
                    "0.05",
                    "--cells",
                    "40",
                    "--xi-end",
                    "1",
                    "--velocity",
                    "bagnold",
                    "--limiter",
                    "mc",
                ],
            ),
        ),
        (
            "fit",
            with(
                "fit",
                &[
                    "--free",
                    "gamma,sr",
                    "--observables",
                    "data/section63_observables.csv",
                    "--psi-a",
                    "0.374",
                ],
            ),
        ),
        (
            "fit",
            with(
                "fit",
                &[
                    "--free",
                    "sr",
                    "--profiles",
                    "data/cubic_binned.csv",
                    "--psi-a",
                    "0.5",
                    "--sr",
                    "1",
                    "--compare",
                    "quartic",
                ],
            ),
        ),
        (
            "verify",
            vec![
                "verify".into(),
                "--grid".into(),
                "ci".into(),
                "--json".into(),
            ],
        ),
    ];
    for (command, args) in &cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        assert_valid(command, &args);
    }
    // Every schema file is exercised, and every command with --json has one.
    let mut files: Vec<String> =
        std::fs::read_dir(format!("{}/schema", env!("CARGO_MANIFEST_DIR")))
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".schema.json"))
            .map(|n| n.trim_end_matches(".schema.json").to_string())
            .collect();
    files.sort();
    let mut tested: Vec<String> = cases.iter().map(|c| c.0.to_string()).collect();
    tested.sort();
    tested.dedup();
    assert_eq!(files, tested);
}

/// The check is not vacuous: the DESIGN.md keys are required, renamed keys, values outside
/// an enumeration and an old-style flux name are rejected.
#[test]
fn schemas_reject_what_they_must() {
    let v = segflux_json(&[
        "graded", "--flux", "cubic", "--psi-a", "0.5", "--sr", "0.5", "--json",
    ]);
    assert!(errors("graded", &v).is_empty());
    let mut missing = v.clone();
    missing.as_object_mut().unwrap().remove("phi_f");
    assert!(!errors("graded", &missing).is_empty(), "phi_f is required");
    let mut renamed = v.clone();
    let r = renamed.as_object_mut().unwrap().remove("regime").unwrap();
    renamed["structure"] = r;
    assert!(!errors("graded", &renamed).is_empty(), "no unknown keys");
    let mut bad = v.clone();
    bad["regime"] = json!("concave");
    assert!(
        !errors("graded", &bad).is_empty(),
        "regime is one of the three names"
    );
    let mut flux = v;
    flux["flux"] = json!("cubic(gamma=0.9)");
    assert!(
        !errors("graded", &flux).is_empty(),
        "flux is {{family, parameters}}"
    );
    // The DESIGN.md keys are required by the schemas.
    for (command, keys) in [
        (
            "analyse",
            &[
                "scale",
                "phi_max",
                "convex",
                "inflections",
                "phi_c",
                "phi_d",
            ][..],
        ),
        ("image", &["phi", "image"][..]),
        ("homogeneous", &["regime", "points", "xi_f"][..]),
        ("graded", &["regime", "points", "phi_f", "phi_e"][..]),
        ("simulate", &["mass_drift", "l1_error"][..]),
        (
            "fit",
            &[
                "parameters",
                "chi2",
                "dof",
                "regime",
                "warnings",
                "aic",
                "bic",
            ][..],
        ),
        (
            "track",
            &[
                "fronts",
                "interactions",
                "mass_drift",
                "fronts_at_end",
                "groups",
            ][..],
        ),
    ] {
        let s = schema(command);
        let req: Vec<&str> = s["required"]
            .as_array()
            .unwrap()
            .iter()
            .map(|k| k.as_str().unwrap())
            .collect();
        for k in keys {
            assert!(req.contains(k), "{command}: {k}");
        }
    }
}
