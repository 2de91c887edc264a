//! `segflux mixture analyse|simulate` end to end: the JSON contract of DESIGN.md, errors in
//! flag terms, the CSV, and every file in `mixtures/`.

use crate::{segflux, segflux_err, segflux_json};

fn path(rel: &str) -> String {
    format!("{}/{rel}", env!("CARGO_MANIFEST_DIR"))
}

fn temp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("segflux-mixture-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// Largest mass drift of a CLI run: rounding over a few hundred steps.
const MASS_DRIFT_TOL: f64 = 1e-13;
/// L1 distance between the bidisperse mixture's fines and `segflux simulate` at 200 cells:
/// both are within ~5e-3 of the exact solution there (the mixture crate's tests), so 1e-2.
const BIDISPERSE_AGREEMENT: f64 = 1e-2;
/// Rounding of a location found by bisection to the end (the umbilic point) or of a sum of
/// three concentrations (the CSV rows).
const ROUNDING: f64 = 1e-12;
/// L1 distance of the ternary march at 200 cells to the exact solution after the final
/// layers formed: the stationary interfaces are sharp, measured 2.4e-4.
const TERNARY_FINAL_L1: f64 = 2e-3;

#[test]
fn analyse_json_keeps_the_contract() {
    let v = segflux_json(&[
        "mixture",
        "analyse",
        "--mixture",
        &path("mixtures/ternary-linear.ron"),
        "--json",
    ]);
    for key in [
        "mixture",
        "hyperbolic",
        "elliptic_fraction",
        "most_elliptic",
        "umbilic",
    ] {
        assert!(v.get(key).is_some(), "key {key}");
    }
    assert_eq!(v["mixture"]["name"], "ternary-linear");
    assert_eq!(v["mixture"]["species"][2], "coarse");
    assert_eq!(v["hyperbolic"], true);
    assert_eq!(v["elliptic_fraction"], 0.0);
    assert!(v["most_elliptic"].is_null());
    // Additive rates (0, 1, 2.5): the speeds coincide at fine = 1 / 2.5 on the medium-free
    // edge.
    let u = &v["umbilic"][0];
    assert!((u["composition"][0].as_f64().unwrap() - 0.4).abs() < ROUNDING);
    assert_eq!(u["diagonalisable"], false);

    let v = segflux_json(&[
        "mixture",
        "analyse",
        "--mixture",
        &path("mixtures/ternary-nonmonotone.ron"),
        "--json",
        "--divisions",
        "100",
    ]);
    assert_eq!(v["hyperbolic"], false);
    assert!(v["elliptic_fraction"].as_f64().unwrap() > 0.3);
    assert_eq!(v["most_elliptic"].as_array().unwrap().len(), 3);
    assert!(v["most_elliptic_imaginary"].as_f64().unwrap() > 0.1);

    let samples = temp("samples.csv");
    segflux_json(&[
        "mixture",
        "analyse",
        "--mixture",
        &path("mixtures/ternary-nonmonotone.ron"),
        "--json",
        "--divisions",
        "10",
        "--samples",
        samples.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&samples).unwrap();
    assert!(text.starts_with("class,phi_fine,phi_medium,phi_coarse,re_1,im_1,re_2,im_2\n"));
    assert_eq!(text.lines().count(), 1 + 66);
    assert!(text.contains("\nelliptic,"));
}

#[test]
fn simulate_json_keeps_the_contract_and_matches_the_exact_solution() {
    let v = segflux_json(&[
        "mixture",
        "simulate",
        "--mixture",
        &path("mixtures/ternary-linear.ron"),
        "--inflow",
        &path("mixtures/uniform-ternary.ron"),
        "--sr",
        "1",
        "--cells",
        "200",
        "--xi-end",
        "1",
        "--json",
    ]);
    for key in [
        "mixture",
        "species",
        "xi",
        "profile",
        "mass",
        "mass_inflow",
        "mass_drift",
        "elliptic",
    ] {
        assert!(v.get(key).is_some(), "key {key}");
    }
    assert_eq!(v["species"].as_array().unwrap().len(), 3);
    assert_eq!(v["xi"], 1.0);
    let phi = v["profile"]["phi"].as_array().unwrap();
    assert_eq!(phi.len(), 3);
    assert!(phi.iter().all(|p| p.as_array().unwrap().len() == 200));
    assert_eq!(v["profile"]["psi"].as_array().unwrap().len(), 200);
    assert!(v["mass_drift"].as_f64().unwrap() < MASS_DRIFT_TOL);
    assert!(v["elliptic"].is_null());
    for k in 0..3 {
        let (m, m0) = (
            v["mass"][k].as_f64().unwrap(),
            v["mass_inflow"][k].as_f64().unwrap(),
        );
        assert!((m - m0).abs() < MASS_DRIFT_TOL);
    }
    assert!(v["exact"]["l1"].as_f64().unwrap() < TERNARY_FINAL_L1);
    assert_eq!(
        v["observables"]["order"],
        serde_json::json!(["fine", "medium", "coarse"])
    );
    assert!(v["observables"]["purity_distance"][0].as_f64().is_some());
}

#[test]
fn elliptic_states_are_refused_in_flag_terms() {
    let base = [
        "mixture",
        "simulate",
        "--mixture",
        &path("mixtures/ternary-nonmonotone.ron"),
        "--inflow",
        &path("mixtures/uniform-ternary.ron"),
        "--sr",
        "1",
        "--cells",
        "50",
        "--xi-end",
        "0.5",
    ]
    .map(String::from);
    let args: Vec<&str> = base.iter().map(String::as_str).collect();
    let e = segflux_err(&args);
    assert!(
        e.contains("elliptic state at xi = 0")
            && e.contains("--allow-elliptic")
            && e.contains("--dr"),
        "{e}"
    );
    let mut with = args.clone();
    with.push("--allow-elliptic");
    let e = segflux_err(&with);
    assert!(
        e.contains("--allow-elliptic") && e.contains("needs --dr > 0"),
        "{e}"
    );
    with.extend(["--dr", "0.02", "--json"]);
    let v = segflux_json(&with);
    assert_eq!(v["elliptic"]["xi"], 0.0);
    assert_eq!(v["elliptic"]["composition"].as_array().unwrap().len(), 3);
    assert!(v["elliptic_steps"].as_u64().unwrap() > 0);
}

#[test]
fn bad_mixture_inputs_give_clear_errors() {
    let bad = temp("bad.ron");
    std::fs::write(
        &bad,
        r#"(name: "m", species: ["fine", "coarse"], pairs: [(large: "coarse", small: "fine", rate: 1.0, formula: "1 - g * phi_s")])"#,
    )
    .unwrap();
    let e = segflux_err(&["mixture", "analyse", "--mixture", bad.to_str().unwrap()]);
    assert!(
        e.contains("unknown identifier `g`") && e.contains("column 5"),
        "{e}"
    );
    let e = segflux_err(&[
        "mixture",
        "analyse",
        "--mixture",
        &path("mixtures/ternary-asymmetric.ron"),
        "--set",
        "gamma=2",
    ]);
    assert!(e.contains("outside its range [0, 1]"), "{e}");
    let inflow = temp("inflow.ron");
    std::fs::write(&inflow, "Uniform([0.5, 0.6, 0.1])").unwrap();
    let e = segflux_err(&[
        "mixture",
        "simulate",
        "--mixture",
        &path("mixtures/ternary-linear.ron"),
        "--inflow",
        inflow.to_str().unwrap(),
        "--sr",
        "1",
        "--cells",
        "20",
        "--xi-end",
        "0.1",
    ]);
    assert!(e.contains("sum to 1.2"), "{e}");
    let e = segflux_err(&[
        "mixture",
        "simulate",
        "--mixture",
        &path("mixtures/ternary-linear.ron"),
        "--inflow",
        &path("mixtures/uniform-ternary.ron"),
        "--sr",
        "1",
        "--cells",
        "20",
        "--xi-end",
        "0.1",
        "--stations",
        "0.05",
    ]);
    assert!(e.contains("--stations"), "{e}");
}

#[test]
fn csv_has_one_column_per_species() {
    let csv = temp("field.csv");
    let out = segflux(&[
        "mixture",
        "simulate",
        "--mixture",
        &path("mixtures/ternary-asymmetric.ron"),
        "--inflow",
        &path("mixtures/layers-ternary.ron"),
        "--sr",
        "1",
        "--cells",
        "40",
        "--xi-end",
        "0.5",
        "--csv",
        csv.to_str().unwrap(),
        "--stations",
        "0.1,0.25",
        "--velocity",
        "bagnold",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("x,z,psi,phi_fine,phi_medium,phi_coarse"));
    assert_eq!(text.lines().count(), 1 + 3 * 40);
    for line in lines {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let sum: f64 = v[3..].iter().sum();
        assert!((sum - 1.0).abs() < ROUNDING && v[3..].iter().all(|&p| p >= 0.0));
    }
}

/// The bidisperse file reproduces the paper's flux: its rate is the cubic's normalisation
/// at the default gamma, and its march agrees with `segflux simulate`.
#[test]
fn bidisperse_file_is_the_paper_problem() {
    let a = segflux_json(&["analyse", "--flux", "cubic", "--json"]);
    let text = std::fs::read_to_string(path("mixtures/bidisperse-cubic.ron")).unwrap();
    let rate = format!("rate: {}", a["scale"].as_f64().unwrap());
    assert!(text.contains(&rate), "the file's rate is not {rate}");
    let inflow = temp("uniform2.ron");
    std::fs::write(&inflow, "Uniform([0.5, 0.5])").unwrap();
    let common = ["--sr", "0.5", "--cells", "200", "--xi-end", "1", "--json"];
    let mixture = path("mixtures/bidisperse-cubic.ron");
    let mut margs = vec![
        "mixture",
        "simulate",
        "--mixture",
        &mixture,
        "--inflow",
        inflow.to_str().unwrap(),
    ];
    margs.extend(common);
    let m = segflux_json(&margs);
    let mut sargs = vec!["simulate", "--flux", "cubic", "--phi0", "0.5"];
    sargs.extend(common);
    let s = segflux_json(&sargs);
    let fines = m["profile"]["phi"][0].as_array().unwrap();
    let phi = s["profile"]["phi"].as_array().unwrap();
    let l1: f64 = fines
        .iter()
        .zip(phi)
        .map(|(a, b)| (a.as_f64().unwrap() - b.as_f64().unwrap()).abs() / 200.0)
        .sum();
    assert!(l1 < BIDISPERSE_AGREEMENT, "{l1}");
}

/// Every file in `mixtures/` loads: mixtures are analysed, inflows marched with a mixture of
/// their species count.
#[test]
fn every_mixture_file_loads() {
    let dir = path("mixtures");
    let mut seen = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let p = entry.unwrap().path();
        if p.extension().and_then(|e| e.to_str()) != Some("ron") {
            continue;
        }
        let text = std::fs::read_to_string(&p).unwrap();
        let body: String = text
            .lines()
            .filter(|l| !l.trim_start().starts_with("//"))
            .collect();
        let p = p.to_str().unwrap().to_string();
        if body.trim_start().starts_with('(') {
            segflux_json(&[
                "mixture",
                "analyse",
                "--mixture",
                &p,
                "--json",
                "--divisions",
                "20",
            ]);
        } else {
            let mixture = if body.matches(',').count() <= 1 && body.contains("Uniform") {
                path("mixtures/bidisperse-cubic.ron")
            } else {
                path("mixtures/ternary-linear.ron")
            };
            segflux_json(&[
                "mixture",
                "simulate",
                "--mixture",
                &mixture,
                "--inflow",
                &p,
                "--sr",
                "1",
                "--cells",
                "20",
                "--xi-end",
                "0.1",
                "--json",
            ]);
        }
        seen += 1;
    }
    assert!(seen >= 6, "{seen} files");
}
