//! Tabulated inflows (`--inflow FILE.csv`): read, interpolated, mapped from z, and checked
//! against the equivalent RON inflows, in `simulate` and `track`.

use crate::{segflux_err, segflux_json};

fn write_temp(name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("segflux-inflow-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

fn profile(v: &serde_json::Value) -> Vec<f64> {
    v["profile"]["phi"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn a_constant_table_is_the_layered_inflow() {
    // The same profile twice: samples at the layer bottoms read piecewise constant, and
    // the layers themselves. The cell averages are exact for both, so the runs agree to
    // the last bit.
    let csv = write_temp("layers.csv", "psi,phi\n0,0.9\n0.35,0.2\n0.8,0.6\n1,0.6\n");
    let ron = write_temp(
        "layers.ron",
        "Layers([(top: 0.35, phi: 0.9), (top: 0.8, phi: 0.2), (top: 1.0, phi: 0.6)])",
    );
    let run = |inflow: &str, extra: &[&str]| {
        let mut a = vec![
            "simulate", "--flux", "cubic", "--sr", "0.5", "--cells", "64", "--xi-end", "0.5",
            "--json", "--inflow", inflow,
        ];
        a.extend_from_slice(extra);
        segflux_json(&a)
    };
    let t = run(&csv, &["--interpolation", "constant"]);
    let l = run(&ron, &[]);
    assert_eq!(profile(&t), profile(&l));
    assert_eq!(t["mass_inflow"], l["mass_inflow"]);
    // Linear reading of the same samples is another profile, with the trapezoid mass.
    let lin = run(&csv, &[]);
    let want = 0.35 * (0.9 + 0.2) / 2.0 + 0.45 * (0.2 + 0.6) / 2.0 + 0.2 * 0.6;
    let m = lin["mass_inflow"].as_f64().unwrap();
    assert!((m - want).abs() < 1e-14, "{m} vs {want}");
}

#[test]
fn a_z_table_maps_through_the_velocity_profile() {
    // Bagnold: psi(z) = 5/3 z - 2/3 (1 - (1 - z)^(5/2)); z = 0.5 is psi = 0.6178.
    let zc = write_temp("z.csv", "z,phi\n0,1\n0.5,0\n1,0\n");
    let psi_a = 5.0 / 3.0 * 0.5 - 2.0 / 3.0 * (1.0 - 0.5f64.powf(2.5));
    let ron = write_temp(
        "graded.ron",
        &format!("Layers([(top: {psi_a:?}, phi: 1.0), (top: 1.0, phi: 0.0)])"),
    );
    let t = segflux_json(&[
        "track",
        "--flux",
        "cubic",
        "--sr",
        "0.5",
        "--delta",
        "0.01",
        "--xi-end",
        "0.5",
        "--json",
        "--inflow",
        &zc,
        "--interpolation",
        "constant",
        "--velocity",
        "bagnold",
    ]);
    let l = segflux_json(&[
        "track", "--flux", "cubic", "--sr", "0.5", "--delta", "0.01", "--xi-end", "0.5", "--json",
        "--inflow", &ron,
    ]);
    let (mt, ml) = (
        t["mass_inflow"].as_f64().unwrap(),
        l["mass_inflow"].as_f64().unwrap(),
    );
    assert!(
        (mt - psi_a).abs() < 1e-14 && (ml - psi_a).abs() < 1e-14,
        "{mt} {ml}"
    );
    assert_eq!(t["fronts"], l["fronts"]);
    // Without the profile, a z column is an error that says what is missing.
    let e = segflux_err(&[
        "track", "--flux", "cubic", "--sr", "0.5", "--delta", "0.01", "--xi-end", "0.5",
        "--inflow", &zc,
    ]);
    assert!(e.contains("needs a velocity profile"), "{e}");
}

#[test]
fn bad_tables_say_where() {
    let run = |text: &str| {
        let p = write_temp("bad.csv", text);
        segflux_err(&[
            "simulate", "--flux", "cubic", "--sr", "0.5", "--cells", "10", "--xi-end", "0.1",
            "--inflow", &p,
        ])
    };
    let e = run("psi,phi\n0,0.5\n0.5,abc\n1,0\n");
    assert!(
        e.contains("bad.csv:3") && e.contains("`abc` is not a number"),
        "{e}"
    );
    let e = run("psi,phi\n0,0.5\n0.5,1.2\n1,0\n");
    assert!(e.contains("phi = 1.2 must lie in [0, 1]"), "{e}");
    let e = run("psi,phi\n0,0.5\n0.5,0.2\n");
    assert!(e.contains("from psi = 0 to psi = 1"), "{e}");
    let e = run("depth,phi\n0,0.5\n1,0.2\n");
    assert!(e.contains("no `psi` or `z` column"), "{e}");
    // --interpolation reads a table; with any other inflow it would do nothing.
    let e = segflux_err(&[
        "simulate",
        "--flux",
        "cubic",
        "--sr",
        "0.5",
        "--cells",
        "10",
        "--xi-end",
        "0.1",
        "--phi0",
        "0.5",
        "--interpolation",
        "linear",
    ]);
    assert!(e.contains("`--interpolation` has no effect here"), "{e}");
}

/// A message quotes a window around the error column, never a whole long formula.
const MAX_MESSAGE_CHARS: usize = 600;

#[test]
fn long_inflow_and_diffusivity_formulas_give_short_messages() {
    let deep = format!("{}psi{}", "(".repeat(10_000), ")".repeat(9_999));
    let p = write_temp("deep.ron", &format!("Formula(\"{deep}\")"));
    let base = [
        "simulate", "--flux", "cubic", "--sr", "1", "--cells", "10", "--xi-end", "0.1",
    ];
    let mut a = base.to_vec();
    a.extend_from_slice(&["--inflow", &p]);
    let e = segflux_err(&a);
    assert!(
        e.len() < MAX_MESSAGE_CHARS && e.contains("column"),
        "{} chars: {e}",
        e.len()
    );
    let deep_phi = deep.replace("psi", "phi");
    let mut a = base.to_vec();
    a.extend_from_slice(&["--phi0", "0.5", "--dr", &deep_phi]);
    let e = segflux_err(&a);
    assert!(
        e.len() < MAX_MESSAGE_CHARS && e.contains("column"),
        "{} chars: {e}",
        e.len()
    );
    // A formula that parses but leaves [0, 1] is named by an excerpt too.
    let long = format!("2 + {}", vec!["0 * psi"; 500].join(" + "));
    let p = write_temp("long.ron", &format!("Formula(\"{long}\")"));
    let mut a = base.to_vec();
    a.extend_from_slice(&["--inflow", &p]);
    let e = segflux_err(&a);
    assert!(
        e.len() < MAX_MESSAGE_CHARS && e.contains("not a concentration"),
        "{} chars: {e}",
        e.len()
    );
}

#[test]
fn csv_depths_are_the_grid_s_own_numbers() {
    // (i + 1/2) / 400 is a decimal with at most five digits after the point; the CSV must
    // print it as such (the midpoint of two rounded edges printed 0.49124999999999996).
    let p = write_temp("grid.csv", "");
    let o = crate::segflux(&[
        "simulate", "--flux", "cubic", "--phi0", "0.4", "--sr", "1", "--cells", "400", "--xi-end",
        "0.1", "--csv", &p,
    ]);
    assert!(o.status.success());
    let text = std::fs::read_to_string(&p).unwrap();
    for line in text.lines().skip(1) {
        let psi = line.split(',').nth(1).unwrap();
        assert!(psi.len() <= 7, "{line}");
    }
}
