//! The mirrored class (one inflection in (0, phi_max)): solved as the reflection of the
//! problem of F(1 - phi), checked against the finite-volume march of F itself (which knows
//! nothing of the reflection), and answered by every command.

use segflux_fv::{l1_error, simulate, Config, Grid, Inflow, Limiter, Order};
use segflux_generic::{analyse, solve_graded, solve_homogeneous, ExprFlux, Field, FluxFamily};

use crate::{segflux, segflux_err, segflux_json};

/// The mirrored cubic F = A (1 - phi) phi (1 - k (1 - phi)): the cubic (3.4) reflected.
const MIRRORED_CUBIC: &str = r#"(
    name: "mirrored-cubic",
    formula: "phi * (1 - phi) * (1 - k * (1 - phi))",
    parameters: { "k": (default: 0.9, min: 0.0, max: 1.0) },
    normalise: true,
    citation: "the cubic (3.4) of Gajjar & Gray (2014) with phi -> 1 - phi",
)"#;

/// The segregation number of the paper's figures.
const SR: f64 = 0.5;
/// Refinement levels of the convergence checks.
const CELLS: [usize; 3] = [200, 400, 800];
/// Lower bounds on the observed L1 order, as in segflux-fv's own checks of the paper's
/// structures: at most 1 with shocks; a semi-shock smears like a contact, 1/2 at first
/// order and 2/3 at second (Harten 1989), less a margin for three levels.
const MIN_ORDER_FIRST: f64 = 0.5;
/// See [`MIN_ORDER_FIRST`].
const MIN_ORDER_SECOND: f64 = 0.65;
/// Exact mass conservation of the mirrored field, in mapped coordinates (as for the
/// paper's structures in segflux-generic).
const MASS_TOL: f64 = 1e-10;

fn flux_file() -> String {
    let dir = std::env::temp_dir().join(format!("segflux-mirror-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("mirrored-cubic.ron");
    std::fs::write(&path, MIRRORED_CUBIC).unwrap();
    path.to_str().unwrap().to_string()
}

fn mirrored_cubic(k: f64) -> ExprFlux {
    FluxFamily::from_ron(MIRRORED_CUBIC, "test")
        .unwrap()
        .instantiate(&[("k".into(), k)])
        .unwrap()
}

/// Least-squares slope of log2(error) against log2(cells).
fn observed_order(errors: &[f64]) -> f64 {
    let xs: Vec<f64> = CELLS.iter().map(|&n| (n as f64).log2()).collect();
    let ys: Vec<f64> = errors.iter().map(|e| e.log2()).collect();
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    -sxy / sxx
}

/// L1 errors of the FV march of F at `stations` against the exact (reflected) field, for
/// each refinement level; and the exact field's mass at every station.
fn fv_errors<S: Field>(
    flux: &ExprFlux,
    sol: &S,
    inflow: &Inflow,
    order: Order,
    stations: &[f64],
    mass: f64,
) -> Vec<Vec<f64>> {
    for &xi in stations {
        let m = sol.mass_at(flux, xi).unwrap();
        assert!((m - mass).abs() < MASS_TOL, "mass {m} at {xi}");
    }
    CELLS
        .iter()
        .map(|&n| {
            let cfg = Config::new(SR).order(order).limiter(Limiter::VanLeer);
            let end = *stations.last().unwrap();
            let run = simulate(
                flux,
                Grid::uniform(n).unwrap(),
                inflow,
                cfg,
                end,
                stations,
                &mut |_| {},
            )
            .unwrap();
            stations
                .iter()
                .enumerate()
                .map(|(j, &xi)| l1_error(sol, flux, &run.grid, xi, &run.stations[j].phi).unwrap())
                .collect()
        })
        .collect()
}

fn check_convergence(errs: &[Vec<f64>], min_order: f64, what: &str) {
    for j in 0..errs[0].len() {
        let e: Vec<f64> = errs.iter().map(|e| e[j]).collect();
        assert!(
            e.windows(2).all(|w| w[1] < w[0]),
            "{what} station {j}: not decreasing {e:?}"
        );
        let p = observed_order(&e);
        eprintln!("{what} station {j}: L1 {e:?} at {CELLS:?} cells, order {p:.2}");
        assert!(p >= min_order, "{what} station {j}: {e:?}, order {p}");
    }
}

/// Homogeneous inflow, the semi-shock regime of the reflected problem (phi0 = 0.5): the
/// semi-shock, the fan centred at B (0, 1) and the shock EF, upside down.
#[test]
fn fv_converges_to_the_mirrored_homogeneous_semi_shock() {
    let flux = mirrored_cubic(0.9);
    let a = analyse(&flux).unwrap();
    let sol = solve_homogeneous(&flux, &a, 0.5, SR).unwrap();
    assert_eq!(sol.regime.as_str(), "semi-shock");
    let e = sol.e.unwrap();
    let stations = [0.6 * e.xi, 0.5 * (e.xi + sol.xi_f)];
    let inflow = Inflow::Homogeneous { phi0: 0.5 };
    for (order, min) in [
        (Order::First, MIN_ORDER_FIRST),
        (Order::Second, MIN_ORDER_SECOND),
    ] {
        let errs = fv_errors(&flux, &sol, &inflow, order, &stations, 0.5);
        check_convergence(&errs, min, &format!("homogeneous {order:?}"));
    }
}

/// Graded inflow, regime (c) of the reflected problem (psi_A = 0.8, 1 - psi_A = 0.2 as in
/// figure 10(c)), at stations before and after E; and the pinched structure (psi_A = 0.97)
/// between G and H and between H and F.
#[test]
fn fv_converges_to_the_mirrored_graded_structures() {
    let flux = mirrored_cubic(0.9);
    let a = analyse(&flux).unwrap();
    let sol = solve_graded(&flux, &a, 0.8, SR).unwrap();
    assert_eq!(sol.regime.as_str(), "non-convex-semi-shock");
    let (d, e) = (sol.d.unwrap(), sol.e.unwrap());
    let stations = [0.5 * (d.xi + e.xi), 0.5 * (e.xi + sol.f.xi)];
    let inflow = Inflow::Graded { psi_a: 0.8 };
    let errs = fv_errors(&flux, &sol, &inflow, Order::Second, &stations, 0.2);
    check_convergence(&errs, MIN_ORDER_SECOND, "graded (c)");

    let sol = solve_graded(&flux, &a, 0.97, SR).unwrap();
    assert_eq!(sol.regime.as_str(), "non-convex-pinched");
    let (g, h) = (sol.g().unwrap(), sol.h().unwrap());
    // The lens reaches the base at H, where the first small particle arrives: H = B.
    assert_eq!(h, sol.b);
    let stations = [0.5 * (g.xi + h.xi), 0.5 * (h.xi + sol.f.xi)];
    let inflow = Inflow::Graded { psi_a: 0.97 };
    let errs = fv_errors(&flux, &sol, &inflow, Order::Second, &stations, 0.03);
    check_convergence(&errs, MIN_ORDER_SECOND, "graded pinched");
}

#[test]
fn analyse_says_which_side_the_inflection_is_on() {
    let f = flux_file();
    let v = segflux_json(&["analyse", "--flux", &f, "--json"]);
    assert_eq!(v["inflection_side"], "below-max");
    assert!(v["phi_max"].as_f64().unwrap() > 0.5);
    let v = segflux_json(&["analyse", "--flux", "cubic", "--json"]);
    assert_eq!(v["inflection_side"], "above-max");
    let v = segflux_json(&["analyse", "--flux", "cubic", "--set", "gamma=0.3", "--json"]);
    assert!(v["inflection_side"].is_null());
    let v = segflux_json(&["analyse", "--flux", "two-inflection", "--json"]);
    assert!(v["inflection_side"].is_null());
    let out = segflux(&["analyse", "--flux", &f]);
    assert!(String::from_utf8_lossy(&out.stdout).contains("below-max"));
}

/// The graded JSON of the mirrored cubic at psi_A is that of the cubic at 1 - psi_A
/// reflected, with B and C exchanged (B on the base, C on the surface); `--at` answers
/// 1 - phi~(xi, 1 - psi).
#[test]
fn graded_json_is_the_reflection_with_b_on_the_base() {
    let f = flux_file();
    let at = ["--at", "1,0.5", "--at", "4,0.9", "--at", "8,0.1"];
    let mut args = vec![
        "graded", "--flux", &f, "--psi-a", "0.8", "--sr", "0.5", "--json", "--waves",
    ];
    args.extend_from_slice(&at);
    let m = segflux_json(&args);
    let at_r = ["--at", "1,0.5", "--at", "4,0.1", "--at", "8,0.9"];
    let mut args = vec![
        "graded", "--flux", "cubic", "--psi-a", "0.2", "--sr", "0.5", "--json", "--waves",
    ];
    args.extend_from_slice(&at_r);
    let c = segflux_json(&args);
    assert_eq!(m["mirrored"], true);
    assert_eq!(c["mirrored"], false);
    assert_eq!(m["regime"], c["regime"]);
    let close = |x: &serde_json::Value, y: f64| (x.as_f64().unwrap() - y).abs() < 1e-9;
    for (p, q) in [
        ("A", "A"),
        ("B", "C"),
        ("C", "B"),
        ("D", "D"),
        ("E", "E"),
        ("F", "F"),
    ] {
        let (pm, pc) = (&m["points"][p], &c["points"][q]);
        assert!(
            close(&pm["xi"], pc["xi"].as_f64().unwrap())
                && close(&pm["psi"], 1.0 - pc["psi"].as_f64().unwrap()),
            "{p}: {pm} against {q} = {pc} reflected"
        );
    }
    assert_eq!(m["points"]["B"]["psi"], 0.0);
    assert_eq!(m["points"]["C"]["psi"], 1.0);
    assert!(close(&m["phi_e"], 1.0 - c["phi_e"].as_f64().unwrap()));
    for (a, b) in m["at"]
        .as_array()
        .unwrap()
        .iter()
        .zip(c["at"].as_array().unwrap())
    {
        assert!(
            close(&a["phi"], 1.0 - b["phi"].as_f64().unwrap()),
            "{a} {b}"
        );
    }
    let names: Vec<&str> = m["waves"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["AC", "AB", "CD", "BE", "DE", "EF", "DF", "FG"]);
}

#[test]
fn homogeneous_json_keeps_a_on_the_base() {
    let f = flux_file();
    let m = segflux_json(&[
        "homogeneous",
        "--flux",
        &f,
        "--phi0",
        "0.5",
        "--sr",
        "1",
        "--json",
        "--at",
        "0.5,0.2",
    ]);
    assert_eq!(m["mirrored"], true);
    assert_eq!(m["regime"], "semi-shock");
    assert_eq!(m["points"]["A"]["psi"], 0.0);
    assert_eq!(m["points"]["B"]["psi"], 1.0);
    // The fan (centred at B) spans [0, phi_fan], phi_fan = 1 - (1 - phi0)° of F~.
    let fan = m["phi_fan"].as_f64().unwrap();
    let c = segflux_json(&[
        "homogeneous",
        "--flux",
        "cubic",
        "--phi0",
        "0.5",
        "--sr",
        "1",
        "--json",
        "--at",
        "0.5,0.8",
    ]);
    assert!((fan - (1.0 - c["phi_fan"].as_f64().unwrap())).abs() < 1e-12);
    let (a, b) = (&m["at"][0]["phi"], &c["at"][0]["phi"]);
    assert!((a.as_f64().unwrap() - (1.0 - b.as_f64().unwrap())).abs() < 1e-9);
    let text = String::from_utf8_lossy(
        &segflux(&["homogeneous", "--flux", &f, "--phi0", "0.5", "--sr", "1"]).stdout,
    )
    .into_owned();
    assert!(text.contains("mirrored"), "{text}");
}

/// profile, field (mapped and physical coordinates) and plot answer for the mirrored class.
#[test]
fn profile_field_and_plot_work() {
    let f = flux_file();
    let p = segflux_json(&[
        "profile", "--flux", &f, "--psi-a", "0.8", "--sr", "0.5", "--xi", "5", "--json",
    ]);
    let pieces = p["pieces"].as_array().unwrap();
    assert!(pieces.len() >= 3, "{p}");
    assert_eq!(pieces[0]["psi_lo"], 0.0);
    let dir = std::env::temp_dir().join(format!("segflux-mirror-field-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for velocity in [None, Some("bagnold")] {
        let csv = dir.join("f.csv");
        let mut args = vec![
            "field",
            "--flux",
            &f,
            "--psi-a",
            "0.8",
            "--sr",
            "0.5",
            "--nx",
            "30",
            "--nz",
            "20",
            "--out",
            csv.to_str().unwrap(),
        ];
        if let Some(v) = velocity {
            args.extend_from_slice(&["--velocity", v]);
        }
        let out = segflux(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = std::fs::read_to_string(&csv).unwrap();
        let rows = text.lines().skip(1).count();
        assert_eq!(rows, 30 * 20, "{velocity:?}");
        for line in text.lines().skip(1) {
            let phi: f64 = line.rsplit(',').next().unwrap().parse().unwrap();
            assert!((0.0..=1.0).contains(&phi), "{line}");
        }
    }
    let out = segflux(&[
        "plot",
        "graded",
        "--flux",
        &f,
        "--psi-a",
        "0.8",
        "--sr",
        "0.5",
        "--out",
        dir.join("g.svg").to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn two_inflections_name_simulate_and_track() {
    for args in [
        [
            "graded",
            "--flux",
            "two-inflection",
            "--psi-a",
            "0.5",
            "--sr",
            "0.5",
        ],
        [
            "homogeneous",
            "--flux",
            "two-inflection",
            "--phi0",
            "0.5",
            "--sr",
            "0.5",
        ],
    ] {
        let e = segflux_err(&args);
        assert!(
            e.contains("segflux simulate") && e.contains("segflux track"),
            "{e}"
        );
    }
}
