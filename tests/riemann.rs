//! `segflux riemann` end to end, and the two-inflection family of `fluxes/`.

use crate::{segflux_err, segflux_json};

#[test]
fn riemann_json_has_the_waves_in_order_of_speed() {
    // Section 4, figure 6(c,d): cubic gamma = 0.9, 0 below and 1 above: a fan over
    // [0, 1°] and a semi-shock from 1° = 1/(2 gamma) (3.8) to 1.
    let v = segflux_json(&[
        "riemann",
        "--flux",
        "cubic",
        "--set",
        "gamma=0.9",
        "--left",
        "0",
        "--right",
        "1",
        "--sr",
        "1",
        "--json",
        "--at",
        "1,-10",
        "--at",
        "1,10",
        "--at",
        "0,0.5",
    ]);
    for key in ["flux", "left", "right", "sr", "waves", "at"] {
        assert!(v.get(key).is_some(), "key {key}");
    }
    let w = v["waves"].as_array().unwrap();
    assert_eq!(w.len(), 2);
    assert_eq!(w[0]["kind"], "fan");
    assert_eq!(w[1]["kind"], "semi-shock");
    assert_eq!(w[1]["tangent"], "below");
    let img = w[1]["below"].as_f64().unwrap();
    assert!((img - 1.0 / 1.8).abs() < 1e-12, "{img}");
    // The semi-shock's speed is the characteristic speed of its tangent state (3.6), and
    // the fan's fastest characteristic.
    let s = w[1]["speed"].as_f64().unwrap();
    assert!((s - w[0]["speed_hi"].as_f64().unwrap()).abs() < 1e-12);
    let at = v["at"].as_array().unwrap();
    assert_eq!(at[0]["phi"], 0.0);
    assert_eq!(at[1]["phi"], 1.0);
    assert_eq!(at[2]["phi"], 1.0);
}

#[test]
fn riemann_with_two_inflections() {
    // 0.02 below, 0.98 above, A < B: the lower convex envelope of -S_r F, which is convex
    // only between the two inflection points: a semi-shock, a fan, a semi-shock.
    let v = segflux_json(&[
        "riemann",
        "--flux",
        "two-inflection",
        "--left",
        "0.02",
        "--right",
        "0.98",
        "--sr",
        "1",
        "--json",
    ]);
    let kinds: Vec<&str> = v["waves"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w["kind"].as_str().unwrap())
        .collect();
    assert_eq!(kinds, ["semi-shock", "fan", "semi-shock"]);
}

#[test]
fn riemann_bad_input() {
    let e = segflux_err(&[
        "riemann", "--flux", "cubic", "--left", "1.5", "--right", "0", "--sr", "1",
    ]);
    assert!(
        e.contains("--left = 1.5 is not a concentration in [0, 1]"),
        "{e}"
    );
    let e = segflux_err(&[
        "riemann", "--flux", "cubic", "--left", "0.5", "--right", "0", "--sr", "-1",
    ]);
    assert!(e.contains("--sr = -1 must be positive"), "{e}");
    let e = segflux_err(&[
        "riemann", "--flux", "cubic", "--left", "0.5", "--right", "0", "--sr", "1", "--at", "-1,0",
    ]);
    assert!(e.contains("XI must be finite and >= 0"), "{e}");
}

#[test]
fn two_inflection_family_has_two_inflections_in_its_whole_range() {
    use segflux_generic::{analyse, load_flux};
    for gamma in [0.7, 0.8, 0.9, 1.0] {
        for c in [0.0, 0.1, 0.2, 0.3, 0.45] {
            let f = load_flux(
                "two-inflection",
                &[format!("gamma={gamma}"), format!("c={c}")],
            )
            .unwrap();
            let a = analyse(&f).unwrap();
            assert_eq!(
                a.inflections.len(),
                2,
                "gamma {gamma}, c {c}: {:?}",
                a.inflections
            );
            // c moves the lower inflection down, gamma the upper one.
            assert!(a.inflections[0] < a.phi_max && a.inflections[1] > a.phi_max);
        }
    }
    let lower = |c: f64| {
        let f = load_flux("two-inflection", &[format!("c={c}")]).unwrap();
        analyse(&f).unwrap().inflections[0]
    };
    assert!(lower(0.0) > lower(0.2) && lower(0.2) > lower(0.45));
}

#[test]
fn riemann_tiny_jumps_end_to_end() {
    // The quadratic's g = -S_r F is convex: A < B fans out, A > B is one shock, however
    // small the jump (these failed with "no sign change of the tangency condition").
    for (l, r, kind) in [
        ("0.5", "0.500001", "fan"),
        ("0.500001", "0.5", "shock"),
        ("0.3", "0.30000000000000004", "fan"),
        ("0.30000000000000004", "0.3", "shock"),
    ] {
        let v = segflux_json(&[
            "riemann",
            "--flux",
            "quadratic",
            "--left",
            l,
            "--right",
            r,
            "--sr",
            "1",
            "--json",
        ]);
        let w = v["waves"].as_array().unwrap();
        assert_eq!(w.len(), 1, "{l} -> {r}: {v}");
        assert_eq!(w[0]["kind"], kind, "{l} -> {r}: {v}");
        // Speeds: g' = 2 phi - 1 at the states; a shock's is the chord slope 2 m - 1 at
        // the midpoint m, exactly, so near 0.5 they are within 1e-5 of 0.
        let s = w[0]["speed_lo"].as_f64().unwrap();
        let m = 0.5 * (l.parse::<f64>().unwrap() + r.parse::<f64>().unwrap());
        if kind == "shock" {
            assert!((s - (2.0 * m - 1.0)).abs() < 1e-15, "{v}");
        }
    }
}
