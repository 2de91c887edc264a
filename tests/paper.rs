//! The paper's quoted numbers and formulas, through the command line.

use crate::segflux_json;
use approx::assert_relative_eq;

/// Closed forms are compared to 1e-12 relative: the generic values come from root finding
/// to a few ulps, so 1e-12 leaves room for the conditioning of each root.
const PAPER_RTOL: f64 = 1e-12;

#[test]
fn analyse_cubic_gamma_0_9_matches_3_5_3_8_3_9() {
    let g = 0.9;
    let v = segflux_json(&["analyse", "--flux", "cubic", "--set", "gamma=0.9", "--json"]);
    // (3.5): phi_inf = (1 + gamma) / (3 gamma) = 0.7037...; the paper quotes 0.704.
    let infl = v["inflections"].as_array().unwrap();
    assert_eq!(infl.len(), 1);
    assert_relative_eq!(
        infl[0].as_f64().unwrap(),
        (1.0 + g) / (3.0 * g),
        max_relative = PAPER_RTOL
    );
    assert!((infl[0].as_f64().unwrap() - 0.704).abs() < 5e-4);
    // (3.8) phi_c = 1/(2 gamma); (3.9) phi_d = (1 - gamma)/gamma.
    assert_relative_eq!(
        v["phi_c"].as_f64().unwrap(),
        1.0 / (2.0 * g),
        max_relative = PAPER_RTOL
    );
    assert_relative_eq!(
        v["phi_d"].as_f64().unwrap(),
        (1.0 - g) / g,
        max_relative = PAPER_RTOL
    );
    assert_eq!(v["convex"], false);
    // phi_max: the root of F' = 1 - 2(1+g) phi + 3 g phi^2 below 1/2, and A = 1/(4 F(phi_max)).
    let pm = ((1.0 + g) - ((1.0 + g) * (1.0 + g) - 3.0 * g).sqrt()) / (3.0 * g);
    assert_relative_eq!(
        v["phi_max"].as_f64().unwrap(),
        pm,
        max_relative = PAPER_RTOL
    );
    let a = 0.25 / (pm * (1.0 - pm) * (1.0 - g * pm));
    assert_relative_eq!(v["scale"].as_f64().unwrap(), a, max_relative = PAPER_RTOL);
}

#[test]
fn image_point_matches_3_7() {
    for (g, phi) in [(0.9, 0.3), (0.9, 0.95), (0.65, 0.6), (0.75, 1.0)] {
        let gs = format!("gamma={g}");
        let ps = format!("{phi}");
        let v = segflux_json(&[
            "image", "--flux", "cubic", "--set", &gs, "--phi", &ps, "--json",
        ]);
        let exact = 0.5 * ((1.0 + g) / g - phi);
        assert_relative_eq!(
            v["image"].as_f64().unwrap(),
            exact,
            max_relative = PAPER_RTOL
        );
    }
}

#[test]
fn convex_cubic_has_no_image_points() {
    let v = segflux_json(&[
        "analyse",
        "--flux",
        "cubic",
        "--set",
        "gamma=0.35",
        "--json",
    ]);
    assert_eq!(v["convex"], true);
    assert!(v["phi_c"].is_null() && v["phi_d"].is_null());
    let v = segflux_json(&[
        "image",
        "--flux",
        "cubic",
        "--set",
        "gamma=0.35",
        "--phi",
        "0.5",
        "--json",
    ]);
    assert!(v["image"].is_null());
}
