//! Every command's `--json` output in every regime against its schema in `schema/`, with a
//! validator for the part of JSON Schema 2020-12 that the schemas use (`type`, `enum`,
//! `const`, `oneOf`, `properties`, `required`, `additionalProperties`, `items`, bounds,
//! local `$ref`): a keyword outside that part fails the test instead of being ignored, so a
//! schema cannot grow a rule this check silently skips. No JSON Schema dependency in the
//! Rust build; `python/tests/test_schema.py` validates a subset of the same outputs with the
//! maintained `jsonschema` package, which `.ci/run` runs.
//!
//! Each case also states what makes it the regime it stands for (the `regime` name, `null`
//! or `"infinity"` where they belong, `mirrored`), so the coverage cannot drift away from
//! the regimes while the outputs still validate.

use std::path::PathBuf;
use std::sync::OnceLock;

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

/// Keywords that carry no rule (annotations, and `$defs`, which holds the targets of `$ref`).
const ANNOTATIONS: [&str; 5] = ["$schema", "$id", "title", "description", "$defs"];

/// JSON Schema equality: numbers by value (1 and 1.0 are equal), everything else as JSON.
fn json_eq(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => x.as_f64() == y.as_f64(),
        (Value::Array(x), Value::Array(y)) => {
            x.len() == y.len() && x.iter().zip(y).all(|(a, b)| json_eq(a, b))
        }
        (Value::Object(x), Value::Object(y)) => {
            x.len() == y.len()
                && x.iter()
                    .all(|(k, a)| y.get(k).is_some_and(|b| json_eq(a, b)))
        }
        _ => a == b,
    }
}

fn has_type(v: &Value, t: &str) -> bool {
    match t {
        "object" => v.is_object(),
        "array" => v.is_array(),
        "string" => v.is_string(),
        "boolean" => v.is_boolean(),
        "null" => v.is_null(),
        "number" => v.is_number(),
        // 2020-12: a number with a zero fractional part is an integer.
        "integer" => v.as_f64().is_some_and(|x| x.fract() == 0.0),
        other => panic!("unknown type `{other}` in a schema"),
    }
}

/// Append to `out` what is wrong with `v` at `path` for the subschema `s` of `root`.
fn validate(root: &Value, s: &Value, v: &Value, path: &str, out: &mut Vec<String>) {
    let s = match s {
        Value::Bool(true) => return,
        Value::Bool(false) => {
            out.push(format!("{path}: not allowed"));
            return;
        }
        Value::Object(m) => m,
        other => panic!("{path}: a schema must be an object or a boolean, not {other}"),
    };
    for (k, rule) in s {
        let k = k.as_str();
        match k {
            k if ANNOTATIONS.contains(&k) => {}
            "$ref" => {
                let r = rule.as_str().expect("$ref is a string");
                let pointer = r
                    .strip_prefix('#')
                    .unwrap_or_else(|| panic!("only local $ref: {r}"));
                let target = root
                    .pointer(pointer)
                    .unwrap_or_else(|| panic!("$ref {r} does not resolve"));
                validate(root, target, v, path, out);
            }
            "type" => {
                let ok = match rule {
                    Value::String(t) => has_type(v, t),
                    Value::Array(ts) => ts.iter().any(|t| has_type(v, t.as_str().unwrap())),
                    _ => panic!("{path}: bad type {rule}"),
                };
                if !ok {
                    out.push(format!("{path}: {v} is not of type {rule}"));
                }
            }
            "enum" => {
                let allowed = rule.as_array().expect("enum is an array");
                if !allowed.iter().any(|a| json_eq(a, v)) {
                    out.push(format!("{path}: {v} is not one of {rule}"));
                }
            }
            "const" => {
                if !json_eq(rule, v) {
                    out.push(format!("{path}: {v} is not {rule}"));
                }
            }
            "oneOf" | "anyOf" => {
                let branches = rule.as_array().expect("oneOf is an array");
                let mut inner = Vec::new();
                let valid = branches
                    .iter()
                    .filter(|b| {
                        let mut e = Vec::new();
                        validate(root, b, v, path, &mut e);
                        let ok = e.is_empty();
                        inner.extend(e);
                        ok
                    })
                    .count();
                let ok = if k == "oneOf" { valid == 1 } else { valid >= 1 };
                if !ok {
                    out.push(format!(
                        "{path}: {v} matches {valid} branches of {k} (wants {}): {}",
                        if k == "oneOf" { "1" } else { ">= 1" },
                        inner.join("; ")
                    ));
                }
            }
            "minimum" | "maximum" | "exclusiveMinimum" | "exclusiveMaximum" => {
                let bound = rule.as_f64().expect("a bound is a number");
                if let Some(x) = v.as_f64() {
                    let ok = match k {
                        "minimum" => x >= bound,
                        "maximum" => x <= bound,
                        "exclusiveMinimum" => x > bound,
                        _ => x < bound,
                    };
                    if !ok {
                        out.push(format!("{path}: {x} violates {k} {bound}"));
                    }
                }
            }
            "minItems" | "maxItems" => {
                let n = rule.as_u64().expect("an item count") as usize;
                if let Some(a) = v.as_array() {
                    if (k == "minItems" && a.len() < n) || (k == "maxItems" && a.len() > n) {
                        out.push(format!("{path}: {} items violates {k} {n}", a.len()));
                    }
                }
            }
            "items" => {
                if let Some(a) = v.as_array() {
                    for (i, x) in a.iter().enumerate() {
                        validate(root, rule, x, &format!("{path}/{i}"), out);
                    }
                }
            }
            "required" => {
                if let Some(o) = v.as_object() {
                    for key in rule.as_array().expect("required is an array") {
                        let key = key.as_str().unwrap();
                        if !o.contains_key(key) {
                            out.push(format!("{path}: missing required key `{key}`"));
                        }
                    }
                }
            }
            "properties" => {
                if let Some(o) = v.as_object() {
                    for (key, sub) in rule.as_object().expect("properties is an object") {
                        if let Some(x) = o.get(key) {
                            validate(root, sub, x, &format!("{path}/{key}"), out);
                        }
                    }
                }
            }
            "additionalProperties" => {
                if let Some(o) = v.as_object() {
                    let known = s.get("properties").and_then(Value::as_object);
                    for (key, x) in o {
                        if known.is_some_and(|p| p.contains_key(key)) {
                            continue;
                        }
                        let mut e = Vec::new();
                        validate(root, rule, x, &format!("{path}/{key}"), &mut e);
                        if rule == &Value::Bool(false) {
                            e = vec![format!("{path}: key `{key}` is not in the schema")];
                        }
                        out.extend(e);
                    }
                }
            }
            other => panic!("{path}: keyword `{other}` is not handled by this validator"),
        }
    }
}

/// What is wrong with `value` for the schema of `command` (empty when it is valid).
fn errors(command: &str, value: &Value) -> Vec<String> {
    let s = schema(command);
    let mut out = Vec::new();
    validate(&s, &s, value, "", &mut out);
    out
}

/// The mirrored cubic (the cubic (3.4) with phi -> 1 - phi), as in `tests/mirror.rs`.
const MIRRORED_CUBIC: &str = r#"(
    name: "mirrored-cubic",
    formula: "phi * (1 - phi) * (1 - k * (1 - phi))",
    parameters: { "k": (default: 0.9, min: 0.0, max: 1.0) },
    normalise: true,
)"#;

/// Three inflection points (near 0.08, 0.57, 0.79): two convex stretches of -S_r F whose
/// slopes overlap, so a Riemann jump can be tangent at both ends.
const THREE_INFLECTION: &str = r#"(
    name: "three-inflection",
    formula: "phi * (1 - phi) * (1 + a * sin(k * phi))",
    parameters: { "a": (default: 0.3), "k": (default: 6.283185307179586) },
)"#;

/// Three layers for `track` and `simulate`.
const LAYERS: &str = "Layers([(top: 0.3, phi: 0.9), (top: 0.7, phi: 0.2), (top: 1.0, phi: 0.6)])";

/// The input files of the cases, written once per test process.
struct Inputs {
    mirrored: String,
    three: String,
    layers: String,
    /// Exact point values of the pinched structure (cubic gamma = 0.9, psi_A = 0.03).
    pinched_points: String,
    /// The same for the mirrored cubic at psi_A = 0.97 (the mirrored pinched structure).
    mirrored_pinched_points: String,
}

/// Point data `xi,psi,phi,sigma` from the exact solution (`graded --at`) at three stations
/// through the pinched structure, 15 depths each, sigma 0.02 and no noise.
fn exact_points(flux: &[&str], psi_a: &str) -> String {
    let mut args = vec!["graded"];
    args.extend_from_slice(flux);
    args.extend_from_slice(&["--psi-a", psi_a, "--sr", "0.5", "--json"]);
    let at: Vec<String> = [1.0, 2.5, 4.0]
        .iter()
        .flat_map(|xi| (0..15).map(move |k| format!("{xi},{}", (k as f64 + 0.5) / 15.0)))
        .collect();
    for a in &at {
        args.extend_from_slice(&["--at", a]);
    }
    let v = segflux_json(&args);
    let mut csv = String::from("xi,psi,phi,sigma\n");
    for p in v["at"].as_array().unwrap() {
        csv += &format!("{},{},{},0.02\n", p["xi"], p["psi"], p["phi"]);
    }
    csv
}

fn inputs() -> &'static Inputs {
    static INPUTS: OnceLock<Inputs> = OnceLock::new();
    INPUTS.get_or_init(|| {
        let dir: PathBuf =
            std::env::temp_dir().join(format!("segflux-schema-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let write = |name: &str, text: &str| {
            let p = dir.join(name);
            std::fs::write(&p, text).unwrap();
            p.to_str().unwrap().to_string()
        };
        let mirrored = write("mirrored-cubic.ron", MIRRORED_CUBIC);
        let pinched = exact_points(&["--flux", "cubic", "--set", "gamma=0.9"], "0.03");
        let mirrored_pinched = exact_points(&["--flux", &mirrored], "0.97");
        Inputs {
            three: write("three-inflection.ron", THREE_INFLECTION),
            layers: write("layers.ron", LAYERS),
            pinched_points: write("pinched.csv", &pinched),
            mirrored_pinched_points: write("mirrored-pinched.csv", &mirrored_pinched),
            mirrored,
        }
    })
}

/// One output to validate: the command (its schema), the arguments (`--json` is added),
/// and what must hold besides the schema: (JSON pointer, value), where the value `"*"`
/// only asks for the key to exist.
struct Case {
    command: &'static str,
    args: Vec<String>,
    expect: Vec<(&'static str, Value)>,
}

fn case(command: &'static str, args: &[&str], expect: &[(&'static str, Value)]) -> Case {
    let mut a = vec![command.to_string()];
    a.extend(args.iter().map(|s| s.to_string()));
    Case {
        command,
        args: a,
        expect: expect.to_vec(),
    }
}

/// Run the cases; every failure (schema or expectation) is reported, all at once.
fn check(cases: &[Case]) {
    // The cases are independent runs of the binary: spread over the cores, so that the
    // longest test of the suite does not hold its end alone.
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let chunk = cases.len().div_ceil(threads).max(1);
    let mut failures: Vec<String> = std::thread::scope(|scope| {
        let handles: Vec<_> = cases
            .chunks(chunk)
            .map(|part| scope.spawn(move || part.iter().filter_map(check_one).collect::<Vec<_>>()))
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().expect("a schema case panicked"))
            .collect()
    });
    failures.sort();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// One case: its JSON against its schema and its expected values; `Some` with what failed.
fn check_one(c: &Case) -> Option<String> {
    let mut args: Vec<&str> = c.args.iter().map(String::as_str).collect();
    args.push("--json");
    let v = segflux_json(&args);
    let mut e = errors(c.command, &v);
    for (pointer, want) in &c.expect {
        match v.pointer(pointer) {
            None => e.push(format!("{pointer} is missing")),
            Some(_) if want == "*" => {}
            Some(got) if json_eq(got, want) => {}
            Some(got) => e.push(format!("{pointer} = {got}, expected {want}")),
        }
    }
    (!e.is_empty()).then(|| format!("segflux {}:\n  {}", args.join(" "), e.join("\n  ")))
}

const C9: [&str; 4] = ["--flux", "cubic", "--set", "gamma=0.9"];
const C1: [&str; 4] = ["--flux", "cubic", "--set", "gamma=1"];
const Q1: [&str; 4] = ["--flux", "quartic", "--set", "gamma=1"];

/// `args` after the flux arguments `flux`.
fn with(flux: &[&str], args: &[&str]) -> Vec<String> {
    flux.iter().chain(args).map(|s| s.to_string()).collect()
}

fn case_with(
    command: &'static str,
    flux: &[&str],
    args: &[&str],
    expect: &[(&'static str, Value)],
) -> Case {
    let a = with(flux, args);
    let a: Vec<&str> = a.iter().map(String::as_str).collect();
    case(command, &a, expect)
}

fn graded_cases() -> Vec<Case> {
    let m = ["--flux", inputs().mirrored.as_str()];
    let sr = ["--sr", "0.5"];
    let g = |flux: &[&str], psi_a: &str, extra: &[&str], expect: &[(&'static str, Value)]| {
        let mut a = vec!["--psi-a", psi_a];
        a.extend_from_slice(&sr);
        a.extend_from_slice(extra);
        case_with("graded", flux, &a, expect)
    };
    let waves = ["--waves", "--at", "2,0.3", "--at", "0.5,0.9"];
    let pinched = json!("non-convex-pinched");
    vec![
        // (a) convex, (b) non-convex, (c) non-convex-semi-shock: figure 10.
        g(
            &["--flux", "cubic", "--set", "gamma=0.3"],
            "0.5",
            &waves,
            &[("/regime", json!("convex")), ("/phi_e", Value::Null)],
        ),
        g(
            &["--flux", "cubic", "--set", "gamma=0.3"],
            "0.5",
            &["--path", "closed-form"],
            &[("/regime", json!("convex"))],
        ),
        g(
            &["--flux", "quadratic"],
            "0.2",
            &waves,
            &[("/regime", json!("convex"))],
        ),
        g(&C9, "0.97", &waves, &[("/regime", json!("non-convex"))]),
        g(
            &C9,
            "0.2",
            &waves,
            &[
                ("/regime", json!("non-convex-semi-shock")),
                ("/points/E", json!("*")),
            ],
        ),
        g(
            &C9,
            "0.5",
            &["--path", "closed-form", "--waves"],
            &[("/regime", json!("non-convex-semi-shock"))],
        ),
        // Pinched (below psi_A*): G and H, no E.
        g(
            &C9,
            "0.03",
            &waves,
            &[
                ("/regime", pinched.clone()),
                ("/points/G", json!("*")),
                ("/points/H", json!("*")),
                ("/phi_e", Value::Null),
            ],
        ),
        g(
            &C9,
            "0.03",
            &["--path", "closed-form", "--waves"],
            &[("/regime", pinched.clone()), ("/points/H", json!("*"))],
        ),
        // gamma = 1: F at infinity, in regime (c) and pinched; the quartic too.
        g(
            &C1,
            "0.5",
            &waves,
            &[
                ("/regime", json!("non-convex-semi-shock")),
                ("/points/F/xi", json!("infinity")),
            ],
        ),
        g(
            &C1,
            "0.05",
            &waves,
            &[
                ("/regime", pinched.clone()),
                ("/points/F/xi", json!("infinity")),
            ],
        ),
        g(
            &Q1,
            "0.2",
            &waves,
            &[
                ("/regime", pinched.clone()),
                ("/points/F/xi", json!("infinity")),
            ],
        ),
        g(
            &Q1,
            "0.5",
            &waves,
            &[
                ("/regime", json!("non-convex-semi-shock")),
                ("/points/F/xi", json!("infinity")),
            ],
        ),
        // Mirrored: (b), (c) and pinched.
        g(
            &m,
            "0.03",
            &waves,
            &[("/regime", json!("non-convex")), ("/mirrored", json!(true))],
        ),
        g(
            &m,
            "0.8",
            &waves,
            &[
                ("/regime", json!("non-convex-semi-shock")),
                ("/mirrored", json!(true)),
            ],
        ),
        g(
            &m,
            "0.97",
            &waves,
            &[
                ("/regime", pinched),
                ("/mirrored", json!(true)),
                ("/points/G", json!("*")),
            ],
        ),
    ]
}

fn homogeneous_cases() -> Vec<Case> {
    let m = ["--flux", inputs().mirrored.as_str()];
    let h = |flux: &[&str], phi0: &str, extra: &[&str], expect: &[(&'static str, Value)]| {
        let mut a = vec!["--phi0", phi0, "--sr", "0.5"];
        a.extend_from_slice(extra);
        case_with("homogeneous", flux, &a, expect)
    };
    let waves = ["--waves", "--at", "1,0.5", "--at", "20,0.1"];
    vec![
        h(&C9, "0.05", &waves, &[("/regime", json!("three-shock"))]),
        h(
            &C9,
            "0.05",
            &["--path", "closed-form"],
            &[("/regime", json!("three-shock"))],
        ),
        h(
            &C9,
            "0.5",
            &waves,
            &[("/regime", json!("semi-shock")), ("/points/E", json!("*"))],
        ),
        h(&C9, "0.95", &waves, &[("/regime", json!("fan"))]),
        h(
            &C9,
            "0.95",
            &["--path", "closed-form", "--waves"],
            &[("/regime", json!("fan"))],
        ),
        h(
            &["--flux", "quadratic"],
            "0.5",
            &waves,
            &[("/regime", json!("three-shock"))],
        ),
        // Mirrored: the three regimes appear in the reverse order of phi0.
        h(
            &m,
            "0.05",
            &waves,
            &[("/regime", json!("fan")), ("/mirrored", json!(true))],
        ),
        h(
            &m,
            "0.5",
            &waves,
            &[("/regime", json!("semi-shock")), ("/mirrored", json!(true))],
        ),
        h(
            &m,
            "0.95",
            &waves,
            &[
                ("/regime", json!("three-shock")),
                ("/mirrored", json!(true)),
            ],
        ),
        // Infinite distances: gamma = 1, the segregation distance and F at infinity.
        h(
            &C1,
            "0.5",
            &waves,
            &[
                ("/regime", json!("semi-shock")),
                ("/xi_f", json!("infinity")),
                ("/points/F/xi", json!("infinity")),
            ],
        ),
        h(
            &C1,
            "0.95",
            &["--waves"],
            &[("/regime", json!("fan")), ("/xi_f", json!("infinity"))],
        ),
        h(
            &Q1,
            "0.5",
            &waves,
            &[("/regime", json!("fan")), ("/xi_f", json!("infinity"))],
        ),
    ]
}

fn profile_cases() -> Vec<Case> {
    let m = ["--flux", inputs().mirrored.as_str()];
    let p = |flux: &[&str], args: &[&str]| case_with("profile", flux, args, &[]);
    vec![
        p(
            &C9,
            &[
                "--psi-a", "0.2", "--sr", "0.5", "--xi", "1", "--points", "5",
            ],
        ),
        p(
            &C9,
            &[
                "--psi-a", "0.03", "--sr", "0.5", "--xi", "3", "--points", "7",
            ],
        ),
        p(
            &C1,
            &[
                "--psi-a", "0.5", "--sr", "0.5", "--xi", "40", "--points", "5",
            ],
        ),
        p(
            &m,
            &[
                "--psi-a", "0.97", "--sr", "0.5", "--xi", "3", "--points", "5",
            ],
        ),
        p(
            &C9,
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
        p(
            &m,
            &[
                "--phi0", "0.05", "--sr", "0.5", "--xi", "2", "--points", "5",
            ],
        ),
        p(
            &Q1,
            &["--phi0", "0.5", "--sr", "0.5", "--xi", "5", "--points", "5"],
        ),
    ]
}

fn other_cases() -> Vec<Case> {
    let inp = inputs();
    let m = ["--flux", inp.mirrored.as_str()];
    let three = ["--flux", inp.three.as_str()];
    let quad = ["--flux", "quadratic"];
    let layers = inp.layers.as_str();
    let r = |flux: &[&str], l: &str, rr: &str, expect: &[(&'static str, Value)]| {
        case_with(
            "riemann",
            flux,
            &[
                "--left", l, "--right", rr, "--sr", "0.5", "--at", "1,0.1", "--at", "0,0",
            ],
            expect,
        )
    };
    vec![
        case_with("analyse", &C9, &[], &[("/convex", json!(false))]),
        case_with("analyse", &C9, &["--path", "closed-form"], &[]),
        case_with(
            "analyse",
            &quad,
            &[],
            &[("/convex", json!(true)), ("/phi_c", Value::Null)],
        ),
        case_with("analyse", &["--flux", "logarithmic"], &[], &[]),
        case_with("analyse", &["--flux", "two-inflection"], &[], &[]),
        case_with(
            "analyse",
            &m,
            &[],
            &[("/inflection_side", json!("below-max"))],
        ),
        case_with("analyse", &C1, &[], &[]),
        case_with("image", &C9, &["--phi", "0.3"], &[]),
        case_with("image", &C9, &["--phi", "0.05"], &[("/image", Value::Null)]),
        case_with("image", &m, &["--phi", "0.7"], &[]),
        case_with(
            "image",
            &quad,
            &["--phi", "0.3"],
            &[("/image", Value::Null)],
        ),
        r(&quad, "0", "1", &[("/waves/0/kind", json!("fan"))]),
        r(&quad, "1", "0", &[("/waves/0/kind", json!("shock"))]),
        r(
            &quad,
            "0.3",
            "0.30000000000000004",
            &[("/waves/0/kind", json!("fan"))],
        ),
        r(&quad, "0.4", "0.4", &[("/waves", json!([]))]),
        r(&C9, "0", "1", &[("/waves/1/tangent", json!("below"))]),
        r(&three, "0", "1", &[("/waves/2/tangent", json!("both"))]),
        r(&["--flux", "two-inflection"], "0.02", "0.98", &[]),
        r(&m, "0.9", "0.1", &[]),
        case_with(
            "track",
            &C9,
            &[
                "--psi-a", "0.5", "--sr", "0.5", "--delta", "0.02", "--xi-end", "3", "--at",
                "1,0.5",
            ],
            &[],
        ),
        case_with(
            "track",
            &C9,
            &[
                "--psi-a", "0.03", "--sr", "0.5", "--delta", "0.02", "--xi-end", "3",
            ],
            &[],
        ),
        case_with(
            "track",
            &["--flux", "two-inflection"],
            &[
                "--phi0", "0.4", "--sr", "0.5", "--delta", "0.05", "--xi-end", "1",
            ],
            &[],
        ),
        case_with(
            "track",
            &m,
            &[
                "--inflow", layers, "--sr", "0.5", "--delta", "0.05", "--xi-end", "2",
            ],
            &[],
        ),
        case_with(
            "track",
            &C1,
            &[
                "--psi-a", "0.05", "--sr", "0.5", "--delta", "0.05", "--xi-end", "2",
            ],
            &[],
        ),
        case_with(
            "simulate",
            &C9,
            &[
                "--psi-a", "0.5", "--sr", "0.5", "--cells", "40", "--xi-end", "1",
            ],
            &[],
        ),
        case_with(
            "simulate",
            &C9,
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
            &[],
        ),
        case_with(
            "simulate",
            &["--flux", "two-inflection"],
            &[
                "--inflow", layers, "--sr", "0.5", "--cells", "40", "--xi-end", "1", "--order", "1",
            ],
            &[],
        ),
        case_with(
            "simulate",
            &m,
            &[
                "--psi-a", "0.97", "--sr", "0.5", "--cells", "40", "--xi-end", "2",
            ],
            &[],
        ),
        case_with(
            "fit",
            &C9,
            &[
                "--free",
                "gamma,sr",
                "--observables",
                "data/section63_observables.csv",
                "--psi-a",
                "0.374",
            ],
            &[],
        ),
        case_with(
            "fit",
            &C9,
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
            &[("/ranking", json!("*"))],
        ),
        case_with(
            "fit",
            &["--flux", "cubic", "--set", "gamma=0.8"],
            &[
                "--free",
                "sr",
                "--profiles",
                "data/cubic_binned.csv",
                "--psi-a",
                "0.5",
                "--sr",
                "0.6",
                "--model",
                "track",
                "--delta",
                "0.01",
            ],
            &[("/model", json!("track"))],
        ),
        case_with(
            "fit",
            &["--flux", "cubic", "--set", "gamma=0.8"],
            &[
                "--free",
                "sr",
                "--profiles",
                "data/cubic_binned.csv",
                "--psi-a",
                "0.5",
                "--sr",
                "0.6",
                "--model",
                "fv",
                // The schema needs an fv fit's output, not its accuracy: 30 cells fit in
                // about a second (100 took 12 s).
                "--cells",
                "30",
            ],
            &[("/model", json!("fv"))],
        ),
        case_with(
            "fit",
            &C9,
            &[
                "--free",
                "sr",
                "--profiles",
                &inp.pinched_points,
                "--psi-a",
                "0.03",
                "--sr",
                "0.45",
            ],
            &[("/regime", json!("non-convex-pinched"))],
        ),
        case_with(
            "fit",
            &m,
            &[
                "--free",
                "sr",
                "--profiles",
                &inp.mirrored_pinched_points,
                "--psi-a",
                "0.97",
                "--sr",
                "0.45",
            ],
            &[("/regime", json!("non-convex-pinched"))],
        ),
        case("verify", &["--grid", "ci"], &[]),
        // Every graded regime, gamma = 1 (infinite distances) and failing cases (sr = 0).
        case_with(
            "sweep",
            &["--flux", "cubic"],
            &[
                "--grid",
                "gamma=0:1:5",
                "--grid",
                "psi_a=0.02:0.9:4",
                "--sr",
                "0.5",
            ],
            &[("/problem", json!("graded"))],
        ),
        case_with(
            "sweep",
            &["--flux", "cubic"],
            &[
                "--grid",
                "gamma=0:1:3",
                "--grid",
                "sr=0:1:3",
                "--phi0",
                "0.5",
            ],
            &[("/problem", json!("homogeneous"))],
        ),
    ]
}

#[test]
fn graded_json_validates_in_every_regime() {
    check(&graded_cases());
}

#[test]
fn homogeneous_json_validates_in_every_regime() {
    check(&homogeneous_cases());
}

#[test]
fn profile_json_validates_in_every_regime() {
    check(&profile_cases());
}

#[test]
fn every_other_json_output_validates_against_its_schema() {
    check(&other_cases());
}

#[test]
fn every_schema_is_exercised_and_every_regime_named() {
    let mut files: Vec<String> =
        std::fs::read_dir(format!("{}/schema", env!("CARGO_MANIFEST_DIR")))
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".schema.json"))
            .map(|n| n.trim_end_matches(".schema.json").to_string())
            .collect();
    files.sort();
    let all: Vec<Case> = [
        graded_cases(),
        homogeneous_cases(),
        profile_cases(),
        other_cases(),
    ]
    .into_iter()
    .flatten()
    .collect();
    let mut tested: Vec<String> = all.iter().map(|c| c.command.to_string()).collect();
    tested.sort();
    tested.dedup();
    assert_eq!(files, tested);
    // Every regime name of the graded and homogeneous schemas is the stated regime of some
    // case (so each has been validated).
    for command in ["graded", "homogeneous"] {
        let names = schema(command)["properties"]["regime"]["enum"].clone();
        for name in names.as_array().unwrap() {
            assert!(
                all.iter().any(|c| c.command == command
                    && c.expect.iter().any(|(p, v)| *p == "/regime" && v == name)),
                "{command}: no case in regime {name}"
            );
        }
    }
}

/// The check is not vacuous: the DESIGN.md keys are required; renamed keys, unknown keys
/// deep inside, values outside an enumeration or a range, a wrong type, an old-style flux
/// name and a non-finite distance spelled other than `"infinity"` are rejected.
#[test]
fn schemas_reject_what_they_must() {
    let v = segflux_json(&[
        "graded", "--flux", "cubic", "--psi-a", "0.5", "--sr", "0.5", "--json", "--at", "1,0.5",
        "--waves",
    ]);
    assert!(
        errors("graded", &v).is_empty(),
        "{:?}",
        errors("graded", &v)
    );
    let rejected = |what: &str, mutate: &dyn Fn(&mut Value)| {
        let mut w = v.clone();
        mutate(&mut w);
        assert!(!errors("graded", &w).is_empty(), "{what} must be rejected");
    };
    rejected("a missing phi_f", &|w| {
        w.as_object_mut().unwrap().remove("phi_f");
    });
    rejected("a renamed key", &|w| {
        let r = w.as_object_mut().unwrap().remove("regime").unwrap();
        w["structure"] = r;
    });
    rejected("an unknown regime", &|w| w["regime"] = json!("concave"));
    rejected("an old-style flux name", &|w| {
        w["flux"] = json!("cubic(gamma=0.9)")
    });
    rejected("an unknown point", &|w| {
        w["points"]["Z"] = json!({"xi": 1.0, "psi": 0.5})
    });
    rejected("a point without psi", &|w| {
        w["points"]["B"].as_object_mut().unwrap().remove("psi");
    });
    rejected("an infinite distance not spelled infinity", &|w| {
        w["points"]["F"]["xi"] = json!("inf")
    });
    rejected("phi above 1 in `at`", &|w| w["at"][0]["phi"] = json!(1.5));
    rejected("a string for a number", &|w| w["sr"] = json!("0.5"));
    rejected("an unknown wave kind", &|w| {
        w["waves"][0]["kind"] = json!("contact")
    });
    rejected("a key inside a wave", &|w| {
        w["waves"][0]["colour"] = json!("red")
    });
    // And for a `$ref`-built schema: an interval of three ends, a negative stderr.
    let f = segflux_json(&[
        "fit",
        "--flux",
        "cubic",
        "--free",
        "gamma,sr",
        "--observables",
        "data/section63_observables.csv",
        "--psi-a",
        "0.374",
        "--json",
    ]);
    assert!(errors("fit", &f).is_empty(), "{:?}", errors("fit", &f));
    let mut w = f.clone();
    w["parameters"]["sr"]["interval"] = json!([1.0, 2.0, 3.0]);
    assert!(!errors("fit", &w).is_empty(), "three ends");
    let mut w = f;
    w["parameters"]["gamma"]["stderr"] = json!(-1.0);
    assert!(!errors("fit", &w).is_empty(), "a negative stderr");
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

/// The validator itself on small schemas: oneOf wants exactly one branch, a `$ref`
/// resolves, and a keyword it does not know stops the test instead of passing silently.
#[test]
fn the_validator_follows_json_schema() {
    let s = json!({
        "$defs": {"p": {"type": "number", "minimum": 0}},
        "type": "object",
        "required": ["a"],
        "additionalProperties": {"$ref": "#/$defs/p"},
        "properties": {"a": {"oneOf": [{"type": "number"}, {"type": "integer"}]}}
    });
    let run = |v: Value| {
        let mut e = Vec::new();
        validate(&s, &s, &v, "", &mut e);
        e
    };
    assert!(run(json!({"a": 0.5, "b": 2})).is_empty());
    assert!(
        !run(json!({"a": 1})).is_empty(),
        "1 is a number and an integer"
    );
    assert!(
        !run(json!({"a": 0.5, "b": -1})).is_empty(),
        "additional b >= 0"
    );
    assert!(!run(json!({"b": 1})).is_empty(), "a is required");
    let unknown = std::panic::catch_unwind(|| {
        let s = json!({"pattern": "^a"});
        validate(&s, &s, &json!("a"), "", &mut Vec::new());
    });
    assert!(unknown.is_err(), "an unknown keyword must not pass");
}
