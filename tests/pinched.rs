//! The pinched graded structure below psi_A* (issue: every corner of the parameter space):
//! every command that answers for the paper's regimes answers here too.

use crate::{segflux, segflux_json};

fn graded(set: &str, psi_a: &str, extra: &[&str]) -> serde_json::Value {
    let mut args = vec![
        "graded", "--flux", "cubic", "--set", set, "--psi-a", psi_a, "--sr", "0.5", "--json",
    ];
    args.extend_from_slice(extra);
    segflux_json(&args)
}

#[test]
fn graded_below_the_lower_limit_is_the_pinched_structure() {
    for path in ["generic", "closed-form"] {
        let v = graded("gamma=0.9", "0.03", &["--path", path, "--waves"]);
        assert_eq!(v["regime"], "non-convex-pinched");
        let pts = &v["points"];
        // C is where the first large particle reaches the surface: H.
        assert_eq!(pts["C"], pts["H"]);
        let f_psi = pts["F"]["psi"].as_f64().unwrap();
        assert!((f_psi - 0.97).abs() < 1e-12, "{f_psi}");
        // G near xi = 2.39, as the finite-volume picture shows.
        let xi_g = pts["G"]["xi"].as_f64().unwrap();
        assert!((xi_g - 2.3856).abs() < 1e-3, "{xi_g}");
        let names: Vec<&str> = v["waves"]
            .as_array()
            .unwrap()
            .iter()
            .map(|w| w["name"].as_str().unwrap())
            .collect();
        assert_eq!(names, ["AB", "AC", "BD", "DE", "GH", "HF", "DF", "FG"]);
        assert!(v["phi_e"].is_null());
    }
}

#[test]
fn pinched_gamma_one_has_f_at_infinity_and_answers_at_points() {
    let v = graded(
        "gamma=1",
        "0.05",
        &["--at", "1,0.3", "--at", "4,0.9", "--at", "50,0.5"],
    );
    assert_eq!(v["regime"], "non-convex-pinched");
    assert_eq!(v["points"]["F"]["xi"], "infinity");
    for a in v["at"].as_array().unwrap() {
        let phi = a["phi"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&phi), "{a}");
    }
}

#[test]
fn pinched_profile_field_and_plot_work() {
    let p = segflux_json(&[
        "profile",
        "--flux",
        "cubic",
        "--set",
        "gamma=0.9",
        "--psi-a",
        "0.03",
        "--sr",
        "0.5",
        "--xi",
        "4",
        "--json",
    ]);
    assert!(p["pieces"].as_array().unwrap().len() >= 3);
    let dir = std::env::temp_dir().join(format!("segflux-pinched-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("f.csv");
    let out = segflux(&[
        "field",
        "--flux",
        "cubic",
        "--set",
        "gamma=0.9",
        "--psi-a",
        "0.03",
        "--sr",
        "0.5",
        "--nx",
        "12",
        "--nz",
        "8",
        "--velocity",
        "bagnold",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(!text.contains("NaN") && text.lines().count() > 12 * 8);
    let svg = dir.join("p.svg");
    let out = segflux(&[
        "plot",
        "graded",
        "--flux",
        "cubic",
        "--set",
        "gamma=0.9",
        "--psi-a",
        "0.03",
        "--sr",
        "0.5",
        "--out",
        svg.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::remove_dir_all(&dir).ok();
}
