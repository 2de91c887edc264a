//! `segflux fit` end to end: the paper's section 6.3, data files, bad input.

use crate::{segflux, segflux_err, segflux_json};

/// Section 6.3 with psi_A = 0.374: (6.28) by hand gives gamma = 1 - ((1 - psi_A)/psi_A) /
/// (xi_C/xi_B) = 0.4631; the paper prints 0.46 (6.32).
#[test]
fn section_6_3_as_printed() {
    let v = segflux_json(&[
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
    let gamma = v["parameters"]["gamma"]["value"].as_f64().unwrap();
    let by_hand = 1.0 - (1.0 - 0.374) / 0.374 / (0.53 / 0.17);
    assert!((gamma - by_hand).abs() < 1e-9, "{gamma} vs {by_hand}");
    assert!((gamma - 0.463).abs() < 5e-4, "{gamma}");
    assert_eq!(v["dof"], 0);
    assert_eq!(v["regime"], "convex");
    // No sigma and no residual: no errors, and a warning that says so.
    assert!(v["parameters"]["gamma"]["stderr"].is_null());
    assert!(
        v["warnings"][0].as_str().unwrap().contains("dof = 0"),
        "{}",
        v["warnings"]
    );
}

/// With the interface given physically, psi_A = (e^(3.3 x 0.7) - 1)/(e^3.3 - 1) = 0.3475
/// (README note 2) and (6.28) gives gamma = 0.398.
#[test]
fn section_6_3_from_z_a() {
    let v = segflux_json(&[
        "fit",
        "--flux",
        "cubic",
        "--free",
        "gamma,sr",
        "--observables",
        "data/section63_observables_sigma.csv",
        "--z-a",
        "0.7",
        "--velocity",
        "exponential:3.3",
        "--json",
    ]);
    let psi_a = ((3.3f64 * 0.7).exp() - 1.0) / (3.3f64.exp() - 1.0);
    assert!((v["values"]["psi_a"].as_f64().unwrap() - psi_a).abs() < 1e-12);
    let gamma = v["parameters"]["gamma"]["value"].as_f64().unwrap();
    let by_hand = 1.0 - (1.0 - psi_a) / psi_a / (0.53 / 0.17);
    assert!((gamma - by_hand).abs() < 1e-9, "{gamma} vs {by_hand}");
    let iv = v["parameters"]["gamma"]["interval"].as_array().unwrap();
    let (lo, hi) = (iv[0].as_f64().unwrap(), iv[1].as_f64().unwrap());
    assert!(lo < gamma && gamma < hi, "{lo} {gamma} {hi}");
    assert!(v["parameters"]["gamma"]["stderr"].as_f64().unwrap() > 0.0);
}

/// The synthetic cubic file (gamma = 0.8, S_r = 0.5): recovered within its intervals,
/// ranked above the quartic and the quadratic, and a plot written.
#[test]
fn profiles_compare_and_plot() {
    let dir = std::env::temp_dir().join(format!("segflux-fit-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let svg = dir.join("fit.svg");
    let v = segflux_json(&[
        "fit",
        "--flux",
        "cubic",
        "--free",
        "gamma,sr",
        "--profiles",
        "data/cubic_profiles.csv",
        "--psi-a",
        "0.5",
        "--sr",
        "1",
        "--compare",
        "quartic,quadratic",
        "--plot",
        svg.to_str().unwrap(),
        "--json",
    ]);
    for (name, truth) in [("gamma", 0.8), ("sr", 0.5)] {
        let iv = v["parameters"][name]["interval"].as_array().unwrap();
        let (lo, hi) = (iv[0].as_f64().unwrap(), iv[1].as_f64().unwrap());
        assert!(
            lo <= truth && truth <= hi,
            "{name}: [{lo}, {hi}] misses {truth}"
        );
    }
    let ranking = v["ranking"].as_array().unwrap();
    let order: Vec<&str> = ranking
        .iter()
        .map(|r| r["flux"]["family"].as_str().unwrap())
        .collect();
    assert_eq!(order, ["cubic", "quartic", "quadratic"]);
    // The flux identity holds the fitted member: the best gamma, in the top level and in
    // the ranking.
    let gamma = v["parameters"]["gamma"]["value"].as_f64().unwrap();
    assert_eq!(v["flux"]["family"], "cubic");
    assert_eq!(v["flux"]["parameters"]["gamma"].as_f64(), Some(gamma));
    assert_eq!(ranking[0]["flux"], v["flux"]);
    assert!(ranking[0]["aic"].as_f64() < ranking[1]["aic"].as_f64());
    // The figure of segflux-plot: a data panel and a residual panel per station.
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg"), "an SVG");
    assert_eq!(text.matches("<g class=\"panel\"").count(), 10, "5 stations");
    for xi in ["0.5", "1", "1.5", "2", "2.5"] {
        assert!(
            text.contains(&format!("data-text=\"ξ = {xi}\"")),
            "station {xi}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// `--plot` takes the format from the extension: a PNG is a PNG, a PDF a PDF; an unknown
/// extension is refused before the fit runs, and nothing is written.
#[test]
fn plot_format_comes_from_the_extension() {
    let dir = std::env::temp_dir().join(format!("segflux-fit-ext-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let args = |plot: &str| {
        vec![
            "fit".to_string(),
            "--flux".into(),
            "cubic".into(),
            "--free".into(),
            "gamma,sr".into(),
            "--observables".into(),
            "data/section63_observables_sigma.csv".into(),
            "--psi-a".into(),
            "0.374".into(),
            "--plot".into(),
            dir.join(plot).to_str().unwrap().into(),
            "--json".into(),
        ]
    };
    for (name, magic) in [("fit.png", &b"\x89PNG\r\n"[..]), ("fit.pdf", b"%PDF-")] {
        let a = args(name);
        let v = segflux_json(&a.iter().map(String::as_str).collect::<Vec<_>>());
        assert!(v["parameters"]["gamma"]["value"].as_f64().is_some());
        let bytes = std::fs::read(dir.join(name)).unwrap();
        assert!(bytes.starts_with(magic), "{name}");
    }
    let a = args("fit.jpg");
    let e = segflux_err(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(
        e.contains("cannot tell the format of") && e.contains("fit.jpg") && e.contains(".png"),
        "{e}"
    );
    assert!(!dir.join("fit.jpg").exists());
    std::fs::remove_dir_all(&dir).ok();
}

/// `--model track` on the synthetic binned cubic file (exact solution, gamma = 0.8,
/// S_r = 0.5, sigma = 0.02): the same answer as the exact model to well within the
/// standard errors (the tracking error at the default delta = 1/1024 is far below the
/// noise), and the JSON names the model.
#[test]
fn track_model_agrees_with_exact() {
    let fit = |model: &str| {
        segflux_json(&[
            "fit",
            "--flux",
            "cubic",
            "--free",
            "gamma,sr",
            "--profiles",
            "data/cubic_binned.csv",
            "--psi-a",
            "0.5",
            "--sr",
            "1",
            "--model",
            model,
            "--json",
        ])
    };
    let (e, t) = (fit("exact"), fit("track"));
    assert_eq!(t["model"], "track");
    for name in ["gamma", "sr"] {
        let (ve, vt) = (
            e["parameters"][name]["value"].as_f64().unwrap(),
            t["parameters"][name]["value"].as_f64().unwrap(),
        );
        let se = e["parameters"][name]["stderr"].as_f64().unwrap();
        assert!(
            (ve - vt).abs() < 0.1 * se,
            "{name}: exact {ve}, track {vt}, stderr {se}"
        );
    }
}

/// Points are points: `--point-window 0` (the default) fits the synthetic point file, whose
/// values are the exact solution's at each depth plus noise, with intervals that hold the
/// truth (it once failed with "no descent succeeded": a window of width zero).
#[test]
fn point_window_zero() {
    let v = segflux_json(&[
        "fit",
        "--flux",
        "cubic",
        "--free",
        "gamma,sr",
        "--profiles",
        "data/cubic_profiles.csv",
        "--psi-a",
        "0.5",
        "--sr",
        "1",
        "--point-window",
        "0",
        "--json",
    ]);
    for (name, truth) in [("gamma", 0.8), ("sr", 0.5)] {
        let iv = v["parameters"][name]["interval"].as_array().unwrap();
        let (lo, hi) = (iv[0].as_f64().unwrap(), iv[1].as_f64().unwrap());
        assert!(
            lo <= truth && truth <= hi,
            "{name}: [{lo}, {hi}] misses {truth}"
        );
    }
}

/// `--compare` frees each family's own shape: with `--free k,sr` for the exponential
/// family the cubic frees `gamma` (it once fitted only sr, silently); `cubic:` fixes it;
/// a name the family does not declare is refused before any fit runs.
#[test]
fn compare_frees_each_familys_shape() {
    let ron = write(
        "exponential.ron",
        r#"(name: "exponential", formula: "phi * (1 - phi) * exp(-k * phi)",
            parameters: { "k": (default: 1.5, min: 0.0, max: 4.0) }, normalise: true)"#,
    );
    let base = [
        "fit",
        "--flux",
        ron.to_str().unwrap(),
        "--free",
        "k,sr",
        "--profiles",
        "data/cubic_binned.csv",
        "--psi-a",
        "0.5",
        "--sr",
        "0.5",
        "--json",
    ];
    let ranked = |compare: &str| {
        let mut a = base.to_vec();
        a.extend(["--compare", compare]);
        let v = segflux_json(&a);
        let entry = v["ranking"]
            .as_array()
            .unwrap()
            .iter()
            .find(|r| r["flux"]["family"] == "cubic")
            .cloned()
            .unwrap();
        let mut names: Vec<String> = entry["parameters"]
            .as_object()
            .unwrap()
            .keys()
            .cloned()
            .collect();
        names.sort();
        names
    };
    assert_eq!(ranked("cubic"), ["gamma", "sr"]);
    assert_eq!(ranked("cubic:"), ["sr"]);
    let mut a = base.to_vec();
    a.extend(["--compare", "cubic:k"]);
    let e = segflux_err(&a);
    assert!(
        e.contains("--compare cubic:k") && e.contains("`k` is not a parameter of family `cubic`"),
        "{e}"
    );
}

/// Noise past the pure layers is data: values a little outside [0, 1] are fitted as they
/// are, and one far outside its sigma gets a warning (with its line), not a refusal.
#[test]
fn noisy_data_outside_the_unit_interval() {
    let text = std::fs::read_to_string("data/cubic_binned.csv").unwrap();
    assert!(
        text.lines()
            .any(|l| l.split(',').nth(3).is_some_and(|v| v.starts_with('-'))),
        "the synthetic bins have noise below 0"
    );
    let fit = |path: &str| {
        segflux_json(&[
            "fit",
            "--flux",
            "cubic",
            "--free",
            "gamma,sr",
            "--profiles",
            path,
            "--psi-a",
            "0.5",
            "--sr",
            "1",
            "--json",
        ])
    };
    let v = fit("data/cubic_binned.csv");
    assert!(
        !v["warnings"].to_string().contains("outside [0, 1]"),
        "{}",
        v["warnings"]
    );
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let last = lines.len() - 1;
    let mut cells: Vec<String> = lines[last].split(',').map(String::from).collect();
    cells[3] = "1.3".into();
    lines[last] = cells.join(",");
    let f = write("outlier.csv", &(lines.join("\n") + "\n"));
    let v = fit(f.to_str().unwrap());
    let w = v["warnings"].to_string();
    assert!(
        w.contains("more than 4 standard deviations outside [0, 1]")
            && w.contains(&format!("line {}", last + 1)),
        "{w}"
    );
}

/// An interval end the profile likelihood does not reach is `null` in the JSON (DESIGN:
/// `[lo, null]`), with a warning: here a parameter the flux does not depend on.
#[test]
fn open_interval_ends_are_null() {
    let ron = write(
        "flat.ron",
        r#"(name: "flat", formula: "phi * (1 - phi) * (1 - 0.5 * phi) * (1 + 0 * a)",
            parameters: { "a": (default: 1.0) }, normalise: true)"#,
    );
    let v = segflux_json(&[
        "fit",
        "--flux",
        ron.to_str().unwrap(),
        "--free",
        "a,sr",
        "--profiles",
        "data/cubic_binned.csv",
        "--psi-a",
        "0.5",
        "--sr",
        "0.5",
        "--json",
    ]);
    assert_eq!(
        v["parameters"]["a"]["interval"],
        serde_json::json!([null, null])
    );
    assert!(v["parameters"]["sr"]["interval"][0].is_number());
    assert!(
        v["warnings"]
            .to_string()
            .contains("the 95 % interval of `a` is open below"),
        "{}",
        v["warnings"]
    );
}

fn write(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("segflux-fit-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn bad_input_is_a_clear_error() {
    let base = [
        "fit", "--flux", "cubic", "--free", "gamma", "--psi-a", "0.5", "--sr", "0.5",
    ];
    let run = |file: &std::path::Path, kind: &str| {
        let mut a: Vec<&str> = base.to_vec();
        a.extend([kind, file.to_str().unwrap()]);
        segflux_err(&a)
    };
    let f = write("phi.csv", "xi,psi,phi\n0.5,0.2,0.1\n0.5,0.3,1.6\n");
    let e = run(&f, "--profiles");
    assert!(
        e.contains("phi.csv:3:3") && e.contains("far outside [0, 1]"),
        "{e}"
    );
    // Degenerate sigmas are typed errors, never chi2 = infinity with stderr 0.
    for (bad, name) in [
        ("1e-300", "tiny.csv"),
        ("0", "zero.csv"),
        ("inf", "inf.csv"),
    ] {
        let f = write(
            name,
            &format!("xi,psi,phi,sigma\n0.5,0.2,0.1,0.02\n1,0.5,0.3,{bad}\n"),
        );
        let e = run(&f, "--profiles");
        assert!(
            e.contains(&format!("{name}:3:4")) && e.contains("`sigma`"),
            "{bad}: {e}"
        );
    }
    let f = write("nan.csv", "xi,psi,phi\n0.5,0.2,nan\n");
    assert!(run(&f, "--profiles").contains("nan.csv:2:3"));
    let f = write("col.csv", "xi,phi\n0.5,0.2\n");
    assert!(run(&f, "--profiles").contains("missing column `psi`"));
    let f = write("obs.csv", "name,value\nB.xi,0.17\nK.xi,0.5\n");
    let e = run(&f, "--observables");
    assert!(
        e.contains("obs.csv:3:1") && e.contains("unknown observable `K.xi`"),
        "{e}"
    );
    let f = write("depth.csv", "xi,psi,phi\n0.5,1.2,0.1\n");
    assert!(run(&f, "--profiles").contains("depth.csv:2:2"));
    // Physical data need a velocity profile.
    let f = write("phys.csv", "x,z,phi\n0.5,0.2,0.1\n");
    assert!(run(&f, "--profiles").contains("--velocity"));
    // Free names, models.
    let ok = write("ok.csv", "xi,psi,phi\n0.5,0.2,0.1\n1,0.5,0.3\n");
    let mut a: Vec<&str> = vec![
        "fit", "--flux", "cubic", "--free", "delta", "--psi-a", "0.5",
    ];
    a.extend(["--sr", "0.5", "--profiles", ok.to_str().unwrap()]);
    assert!(segflux_err(&a).contains("`delta` is not a parameter"));
    let mut a: Vec<&str> = base.to_vec();
    a.extend(["--profiles", ok.to_str().unwrap(), "--model", "track"]);
    let bad_delta = [a.clone(), vec!["--delta", "0.5"]].concat();
    assert!(segflux_err(&bad_delta).contains("--delta = 0.5 must lie in (0, 0.1]"));
    let tiny_delta = [a.clone(), vec!["--delta", "1e-9"]].concat();
    assert!(segflux_err(&tiny_delta).contains("[1/65536, 0.1]"));
    let diffuse = [a.clone(), vec!["--dr", "0.1"]].concat();
    assert!(segflux_err(&diffuse).contains("non-diffuse"));
    let mut a: Vec<&str> = base.to_vec();
    a.extend(["--profiles", ok.to_str().unwrap(), "--delta", "0.01"]);
    assert!(segflux_err(&a).contains("--delta is the node spacing of front tracking"));
    let obs = write("obs_ok.csv", "name,value\nB.xi,0.17\n");
    let mut a: Vec<&str> = base.to_vec();
    a.extend(["--observables", obs.to_str().unwrap(), "--model", "track"]);
    assert!(segflux_err(&a).contains("profiles only"));
    let mut a: Vec<&str> = vec!["fit", "--flux", "cubic", "--free", "dr", "--psi-a", "0.5"];
    a.extend([
        "--sr",
        "0.5",
        "--profiles",
        ok.to_str().unwrap(),
        "--model",
        "exact",
    ]);
    assert!(segflux_err(&a).contains("non-diffuse"));
    let mut a: Vec<&str> = vec!["fit", "--flux", "cubic", "--free", "phi0", "--psi-a", "0.5"];
    a.extend(["--sr", "0.5", "--profiles", ok.to_str().unwrap()]);
    assert!(segflux_err(&a).contains("`phi0` cannot be free"));
    let out = segflux(&[
        "fit", "--flux", "cubic", "--free", "gamma", "--psi-a", "0.5",
    ]);
    assert!(!out.status.success());
}

/// A measured inflow, fines-rich at the base (inversely graded), read linearly between
/// its samples: the inflow of the fits below.
const MEASURED_INFLOW: &str = "psi,phi\n0,0.9\n0.3,0.7\n0.6,0.3\n1,0.1\n";

/// The 95 % interval of `name` in a fit's JSON, both ends closed.
fn interval(v: &serde_json::Value, name: &str) -> (f64, f64) {
    let iv = v["parameters"][name]["interval"].as_array().unwrap();
    (iv[0].as_f64().unwrap(), iv[1].as_f64().unwrap())
}

/// `--inflow TABLE.csv` with the default model, front tracking (D_r = 0, not free), fitted
/// to profiles that another engine made: the finite-volume march of `simulate` (second
/// order, 50 cells) from the same tabulated inflow at gamma = 0.7, S_r = 0.6. Both
/// generating values lie inside the fit's 95 % intervals.
#[test]
fn tabulated_inflow_fit_to_simulated_profiles() {
    let inflow = write("measured_inflow.csv", MEASURED_INFLOW);
    let data = inflow.with_file_name("simulated.csv");
    let (i, d) = (inflow.to_str().unwrap(), data.to_str().unwrap());
    let sim = segflux(&[
        "simulate",
        "--flux",
        "cubic",
        "--set",
        "gamma=0.7",
        "--sr",
        "0.6",
        "--inflow",
        i,
        "--cells",
        "50",
        "--xi-end",
        "1",
        "--csv",
        d,
    ]);
    assert!(
        sim.status.success(),
        "{}",
        String::from_utf8_lossy(&sim.stderr)
    );
    let v = segflux_json(&[
        "fit",
        "--flux",
        "cubic",
        "--set",
        "gamma=0.5",
        "--free",
        "gamma,sr",
        "--sr",
        "1",
        "--profiles",
        d,
        "--inflow",
        i,
        "--delta",
        "0.00390625",
        "--json",
    ]);
    assert_eq!(v["model"], "track");
    assert!(v["values"].get("psi_a").is_none(), "{}", v["values"]);
    for (name, truth) in [("gamma", 0.7), ("sr", 0.6)] {
        let (lo, hi) = interval(&v, name);
        assert!(
            lo < truth && truth < hi,
            "{name}: {truth} outside [{lo}, {hi}]"
        );
    }
}

/// The fv model with `--inflow TABLE.csv`, fitted to profiles from the other engine: the
/// tracked solution (`track --csv`, delta = 1/256) at gamma = 0.7, S_r = 0.6, read at 40
/// depths at xi = 0.5, with seeded noise of sigma 0.02. S_r = 0.6 lies inside
/// the 95 % interval. At D_r = 0 the march needs its cells: the noise-free fit gives
/// S_r = 0.5994 at 200 cells but 0.6082 at 100 (smeared shocks and fan corners), outside
/// the interval; front tracking is the default non-diffuse model for this reason.
#[test]
fn tabulated_inflow_fv_fit_to_tracked_profiles() {
    let inflow = write("measured_inflow_fv.csv", MEASURED_INFLOW);
    let pieces = inflow.with_file_name("tracked_pieces.csv");
    let (i, p) = (inflow.to_str().unwrap(), pieces.to_str().unwrap());
    let tr = segflux(&[
        "track",
        "--flux",
        "cubic",
        "--set",
        "gamma=0.7",
        "--sr",
        "0.6",
        "--inflow",
        i,
        "--delta",
        "0.00390625",
        "--xi-end",
        "0.5",
        "--csv",
        p,
    ]);
    assert!(
        tr.status.success(),
        "{}",
        String::from_utf8_lossy(&tr.stderr)
    );
    let text = std::fs::read_to_string(&pieces).unwrap();
    let rows: Vec<[f64; 4]> = text
        .lines()
        .skip(1)
        .map(|l| {
            let c: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            [c[0], c[1], c[2], c[3]]
        })
        .collect();
    let mut noise = segflux_fit::testing::Noise::new(22);
    let mut csv = String::from("xi,psi,phi,sigma\n");
    for xi in [0.5] {
        for k in 0..40 {
            let psi = (k as f64 + 0.5) / 40.0;
            let piece = rows
                .iter()
                .find(|r| r[0] == xi && r[1] <= psi && psi < r[2])
                .expect("the pieces cover the depth");
            let phi = piece[3] + 0.02 * noise.normal();
            csv.push_str(&format!("{xi},{psi},{phi},0.02\n"));
        }
    }
    let data = write("tracked_points.csv", &csv);
    let v = segflux_json(&[
        "fit",
        "--flux",
        "cubic",
        "--set",
        "gamma=0.7",
        "--free",
        "sr",
        "--sr",
        "1",
        "--profiles",
        data.to_str().unwrap(),
        "--inflow",
        i,
        "--model",
        "fv",
        "--cells",
        "200",
        "--json",
    ]);
    assert_eq!(v["model"], "fv");
    let (lo, hi) = interval(&v, "sr");
    assert!(lo < 0.6 && 0.6 < hi, "sr: 0.6 outside [{lo}, {hi}]");
}

/// The errors of a fixed inflow, each in the command line's words.
#[test]
fn tabulated_inflow_errors() {
    let inflow = write("measured_inflow_err.csv", MEASURED_INFLOW);
    let layers = write(
        "layers.ron",
        "Layers([(top: 0.5, phi: 1.0), (top: 1.0, phi: 0.0)])",
    );
    let ok = write("ok_inflow.csv", "xi,psi,phi\n0.5,0.2,0.1\n1,0.5,0.3\n");
    let (i, l, d) = (
        inflow.to_str().unwrap(),
        layers.to_str().unwrap(),
        ok.to_str().unwrap(),
    );
    let base = [
        "fit",
        "--flux",
        "cubic",
        "--free",
        "gamma",
        "--sr",
        "0.5",
        "--profiles",
        d,
    ];
    let run = |extra: &[&str]| segflux_err(&[&base[..], extra].concat());
    let e = run(&["--inflow", i, "--model", "exact"]);
    assert!(
        e.contains("the exact model solves the homogeneous (--phi0) and graded (--psi-a)")
            && e.contains("`--model fv` or `--model track`"),
        "{e}"
    );
    let e = segflux_err(&[
        "fit",
        "--flux",
        "cubic",
        "--free",
        "psi_a",
        "--sr",
        "0.5",
        "--profiles",
        d,
        "--inflow",
        i,
    ]);
    assert!(
        e.contains("`psi_a` cannot be free: the inflow is the fixed profile of --inflow"),
        "{e}"
    );
    let e = run(&["--inflow", l, "--interpolation", "constant"]);
    assert!(
        e.contains("--interpolation reads a tabulated inflow"),
        "{e}"
    );
    let e = run(&["--psi-a", "0.5", "--interpolation", "constant"]);
    assert!(
        e.contains("--interpolation reads a tabulated inflow"),
        "{e}"
    );
    let depth = write("depth_inflow.csv", "z,phi\n0,1\n1,0\n");
    let e = run(&["--inflow", depth.to_str().unwrap()]);
    assert!(e.contains("velocity"), "{e}");
    let bad = write("bad_inflow.csv", "psi,phi\n0,0.5\n0.6,0.2\n0.5,0.1\n1,0\n");
    let e = run(&["--inflow", bad.to_str().unwrap()]);
    assert!(e.contains("psi must ascend"), "{e}");
    // clap refuses two inflows before the library sees them.
    let e = run(&["--inflow", i, "--psi-a", "0.5"]);
    assert!(e.contains("cannot be used with"), "{e}");
}
