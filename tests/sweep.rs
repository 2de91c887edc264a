//! `segflux sweep`: every case is the single solve of `graded` or `homogeneous` (checked
//! against those commands, an independent path through the CLI), failures stay per case,
//! and the thread count does not change a bit of the answer.

use crate::{segflux, segflux_err, segflux_json};

#[test]
fn every_case_is_the_single_solve() {
    let v = segflux_json(&[
        "sweep",
        "--flux",
        "quartic",
        "--grid",
        "gamma=0.2:1:3",
        "--grid",
        "psi_a=0.03:0.7:3",
        "--sr",
        "0.7",
        "--json",
    ]);
    let cases = v["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 9);
    for c in cases {
        let g = c["values"]["gamma"].as_f64().unwrap();
        let p = c["values"]["psi_a"].as_f64().unwrap();
        let one = segflux_json(&[
            "graded",
            "--flux",
            "quartic",
            "--set",
            &format!("gamma={g:?}"),
            "--psi-a",
            &format!("{p:?}"),
            "--sr",
            "0.7",
            "--json",
        ]);
        assert_eq!(c["regime"], one["regime"], "{c}");
        assert_eq!(c["points"], one["points"], "{c}");
        assert_eq!(c["points"]["F"]["xi"], c["xi_f"], "{c}");
        assert_eq!(c["phi_f"], one["phi_f"], "{c}");
        assert!(c["error"].is_null());
    }
    // The first axis varies slowest.
    assert_eq!(cases[1]["values"]["gamma"], cases[0]["values"]["gamma"]);
    assert_ne!(cases[1]["values"]["psi_a"], cases[0]["values"]["psi_a"]);
}

#[test]
fn threads_do_not_change_the_answer_and_failures_stay_per_case() {
    let run = |threads: &str| {
        let o = segflux(&[
            "sweep",
            "--flux",
            "cubic",
            "--grid",
            "gamma=0:1:4",
            "--grid",
            "sr=0:2:3",
            "--phi0",
            "0.4",
            "--csv",
            "--threads",
            threads,
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8(o.stdout).unwrap()
    };
    let one = run("1");
    assert_eq!(one, run("3"));
    let lines: Vec<&str> = one.lines().collect();
    assert!(
        lines[0].starts_with("gamma,sr,regime,xi_f,phi_f,phi_e,A.xi,A.psi,"),
        "{}",
        lines[0]
    );
    assert!(lines[0].ends_with(",error"));
    assert_eq!(lines.len(), 1 + 12);
    // sr = 0 fails in every gamma; the others solve, and gamma = 1 has xi_f = inf.
    for l in &lines[1..] {
        let sr: f64 = l.split(',').nth(1).unwrap().parse().unwrap();
        let err = l.rsplit(',').next().unwrap();
        assert_eq!(sr == 0.0, !err.is_empty(), "{l}");
    }
    assert!(
        lines
            .iter()
            .any(|l| l.starts_with("1,1,") && l.contains(",inf,")),
        "{one}"
    );
}

#[test]
fn bad_sweeps_say_why() {
    let e = segflux_err(&[
        "sweep",
        "--flux",
        "cubic",
        "--grid",
        "gama=0:1:3",
        "--phi0",
        "0.5",
        "--sr",
        "1",
    ]);
    assert!(e.contains("`gama` is not a parameter of `cubic`"), "{e}");
    let e = segflux_err(&[
        "sweep",
        "--flux",
        "cubic",
        "--grid",
        "gamma=0:1",
        "--phi0",
        "0.5",
        "--sr",
        "1",
    ]);
    assert!(e.contains("NAME=LO:HI:N"), "{e}");
    let e = segflux_err(&[
        "sweep",
        "--flux",
        "cubic",
        "--grid",
        "gamma=0:1:3",
        "--sr",
        "1",
    ]);
    assert!(e.contains("give phi0"), "{e}");
    let e = segflux_err(&[
        "sweep",
        "--flux",
        "cubic",
        "--grid",
        "gamma=0:1:3",
        "--phi0",
        "0.5",
    ]);
    assert!(e.contains("S_r is needed"), "{e}");
}
