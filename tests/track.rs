//! `segflux track` end to end.

use crate::{segflux_err, segflux_json};

fn write_temp(name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("segflux-track-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

#[test]
fn track_json_has_the_contract_keys_and_conserves_mass() {
    let csv = write_temp("fronts.csv", "");
    let v = segflux_json(&[
        "track",
        "--flux",
        "cubic",
        "--set",
        "gamma=0.9",
        "--sr",
        "0.5",
        "--psi-a",
        "0.5",
        "--delta",
        "0.015625",
        "--xi-end",
        "3",
        "--json",
        "--at",
        "0,0.2",
        "--at",
        "0,0.8",
        "--at",
        "3,0.999",
        "--fronts",
        &csv,
    ]);
    for key in [
        "fronts",
        "interactions",
        "mass_drift",
        "at",
        "groups",
        "nodes",
    ] {
        assert!(v.get(key).is_some(), "key {key}");
    }
    assert_eq!(v["nodes"], 65);
    assert!(v["mass_drift"].as_f64().unwrap() < 1e-12);
    assert!(v["interactions"].as_u64().unwrap() > 0);
    let at = v["at"].as_array().unwrap();
    assert_eq!(at[0]["phi"], 0.0);
    assert_eq!(at[1]["phi"], 1.0);
    // The fronts CSV: a header and one row per front.
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert!(lines
        .next()
        .unwrap()
        .starts_with("id,xi0,psi0,xi1,psi1,speed,below,above,kind"));
    assert_eq!(lines.count() as u64, v["fronts"].as_u64().unwrap());
}

#[test]
fn track_reads_the_simulate_inflow_files() {
    let p = write_temp(
        "layers.ron",
        "Layers([(top: 0.3, phi: 1.0), (top: 0.7, phi: 0.2), (top: 1.0, phi: 0.0)])",
    );
    let v = segflux_json(&[
        "track",
        "--flux",
        "two-inflection",
        "--sr",
        "1",
        "--inflow",
        &p,
        "--delta",
        "0.01",
        "--xi-end",
        "2",
        "--json",
    ]);
    assert!(v["mass_drift"].as_f64().unwrap() < 1e-12);
    let p = write_temp("formula.ron", "Formula(\"0.5 + 0.4 * cos(pi * psi)\")");
    let v = segflux_json(&[
        "track", "--flux", "cubic", "--sr", "1", "--inflow", &p, "--delta", "0.01", "--xi-end",
        "2", "--json",
    ]);
    assert!(v["mass_drift"].as_f64().unwrap() < 1e-12);
}

#[test]
fn track_bad_input_names_the_flag() {
    let base = ["track", "--flux", "cubic", "--sr", "0.5", "--xi-end", "1"];
    let run = |extra: &[&str]| {
        let mut a: Vec<&str> = base.to_vec();
        a.extend_from_slice(extra);
        segflux_err(&a)
    };
    let e = run(&["--psi-a", "0.5", "--delta", "0.2"]);
    assert!(e.contains("--delta = 0.2 must lie in (0, 0.1]"), "{e}");
    let e = run(&["--psi-a", "0.5", "--delta", "0"]);
    assert!(e.contains("--delta = 0 must lie in (0, 0.1]"), "{e}");
    let e = run(&["--phi0", "1.5", "--delta", "0.05"]);
    assert!(e.contains("--phi0: phi0 = 1.5 must lie in [0, 1]"), "{e}");
    let p = write_temp(
        "order.ron",
        "Layers([(top: 0.7, phi: 1.0), (top: 0.3, phi: 0.2), (top: 1.0, phi: 0.0)])",
    );
    let e = run(&["--inflow", &p, "--delta", "0.05"]);
    assert!(
        e.contains(&format!("--inflow {p}: layer 1: top = 0.3")),
        "{e}"
    );
    let p = write_temp(
        "conc.ron",
        "Layers([(top: 0.5, phi: 1.0), (top: 1.0, phi: -0.2)])",
    );
    let e = run(&["--inflow", &p, "--delta", "0.05"]);
    assert!(e.contains("layer 1: phi = -0.2 must lie in [0, 1]"), "{e}");
    let p = write_temp(
        "outside.ron",
        "Layers([(top: 0.5, phi: 1.0), (top: 1.5, phi: 0.2)])",
    );
    let e = run(&["--inflow", &p, "--delta", "0.05"]);
    assert!(e.contains("top = 1.5 must lie in (0.5, 1]"), "{e}");
}
