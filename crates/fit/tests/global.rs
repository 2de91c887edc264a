//! The fit never ends worse than a point it has seen, and its global stage finds the
//! basin of the truth across regime changes: the reproducers of the pinched structure
//! (psi_A = 0.03) and of its mirror image (psi_A = 0.97), where a first stage on widened
//! windows alone led every descent into a wrong basin (chi2 = 364 against 3e-6 at the
//! truth).

use std::collections::BTreeMap;

use segflux_fit::testing::{synthetic, values, Layout};
use segflux_fit::{Data, Fit, FitResult, InflowKind, ModelKind, Problem};
use segflux_generic::FluxFamily;

/// The mirrored cubic F = A (1 - phi) phi (1 - k (1 - phi)): the cubic (3.4) reflected.
const MIRRORED_CUBIC: &str = r#"(
    name: "mirrored-cubic",
    formula: "phi * (1 - phi) * (1 - k * (1 - phi))",
    parameters: { "k": (default: 0.9, min: 0.0, max: 1.0) },
    normalise: true,
)"#;

/// Noise-free data give back the truth to this: the descent stops at a relative cost
/// change of 1e-12 from a zero-residual optimum, far closer than 1e-6.
const RECOVERY_TOL: f64 = 1e-6;

fn family(name: &str) -> FluxFamily {
    if name == "mirrored-cubic" {
        let dir = std::env::temp_dir().join(format!("segflux-fit-global-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("mirrored-cubic.ron");
        std::fs::write(&path, MIRRORED_CUBIC).unwrap();
        FluxFamily::load(path.to_str().unwrap()).unwrap()
    } else {
        FluxFamily::load(name).unwrap()
    }
}

/// chi^2 of `problem` at `v` against `data`.
fn chi2_at(problem: &Problem, data: &Data, v: &BTreeMap<String, f64>) -> f64 {
    let m = problem.predict(v, data).unwrap().values;
    let sigma = data.sigmas().unwrap();
    m.iter()
        .zip(data.values())
        .zip(sigma)
        .map(|((m, d), s)| ((m - d) / s).powi(2))
        .sum()
}

fn fit(problem: &Problem, data: &Data, start: &BTreeMap<String, f64>, free: &[&str]) -> FitResult {
    let free: Vec<String> = free.iter().map(|s| s.to_string()).collect();
    let mut f = Fit::new(problem, data, start.clone(), &free).unwrap();
    f.intervals = false;
    f.run().unwrap()
}

/// The issue's reproducer: the exact cubic (gamma = 0.9, S_r = 0.5) with psi_A = 0.03
/// (the pinched structure), point data at 20 depths at xi = 0.5, ..., 2.5, each the
/// average over +-0.005, sigma = 0.02; and the mirrored cubic at psi_A = 0.97. From the
/// truth (the issue's command) and, for the mirrored flux, from a start far from it, the
/// fit must end at the truth.
#[test]
fn pinched_and_mirrored_end_at_the_truth() {
    for (name, shape, psi_a) in [("cubic", "gamma", 0.03), ("mirrored-cubic", "k", 0.97)] {
        let mut p = Problem::new(family(name), InflowKind::Graded, None, ModelKind::Exact);
        p.point_half_width = 0.005;
        let truth = values(&[(shape, 0.9), ("sr", 0.5), ("dr", 0.0), ("psi_a", psi_a)]);
        let layout = Layout {
            stations: vec![0.5, 1.0, 1.5, 2.0, 2.5],
            bins: 20,
            points: true,
            sigma: 0.02,
        };
        let data = synthetic(&p, &truth, &layout, 0.0, 0).unwrap();
        let far = values(&[(shape, 0.5), ("sr", 1.0), ("dr", 0.0), ("psi_a", psi_a)]);
        let start = if name == "cubic" { &truth } else { &far };
        {
            let r = fit(&p, &data, start, &[shape, "sr"]);
            eprintln!(
                "{name} psi_A = {psi_a} from {shape} = {}: {shape} = {:.8}, sr = {:.8}, chi2 = \
                 {:.3e}, regime {:?}, {} evaluations",
                start[shape],
                r.parameters[0].value,
                r.parameters[1].value,
                r.chi2,
                r.regime,
                r.evaluations
            );
            assert_eq!(r.regime.as_deref(), Some("non-convex-pinched"));
            for (e, want) in r.parameters.iter().zip([0.9, 0.5]) {
                assert!(
                    (e.value - want).abs() < RECOVERY_TOL,
                    "{name}: {} = {} (want {want}), chi2 {}",
                    e.name,
                    e.value,
                    r.chi2
                );
            }
        }
    }
}

/// Started at the truth, the fit never reports a chi2 above the truth's: noisy data in
/// the normal, pinched, homogeneous and mirrored regimes, point values and bins.
#[test]
fn never_worse_than_the_start() {
    // (family, inflow, shape parameter, its value, S_r, inflow parameter, point data)
    type Case = (&'static str, InflowKind, &'static str, f64, f64, f64, bool);
    let cases: [Case; 4] = [
        ("cubic", InflowKind::Graded, "gamma", 0.8, 0.5, 0.5, false),
        ("cubic", InflowKind::Graded, "gamma", 0.9, 0.5, 0.03, true),
        (
            "quartic",
            InflowKind::Homogeneous,
            "gamma",
            0.6,
            0.8,
            0.4,
            true,
        ),
        (
            "mirrored-cubic",
            InflowKind::Graded,
            "k",
            0.9,
            0.5,
            0.97,
            false,
        ),
    ];
    for (name, inflow, shape, value, sr, x, points) in cases {
        let p = Problem::new(family(name), inflow.clone(), None, ModelKind::Exact);
        let truth = values(&[
            (shape, value),
            ("sr", sr),
            ("dr", 0.0),
            (inflow.parameter().unwrap(), x),
        ]);
        {
            let layout = Layout {
                stations: vec![0.2, 0.4, 0.6, 0.8, 1.0],
                bins: 20,
                points,
                sigma: 0.02,
            };
            let data = synthetic(&p, &truth, &layout, 1.0, 11).unwrap();
            let at_truth = chi2_at(&p, &data, &truth);
            let r = fit(&p, &data, &truth, &[shape, "sr"]);
            eprintln!(
                "{name} {shape} = {value}, points {points}: chi2 {:.4} (truth {at_truth:.4}), \
                 {shape} = {:.4}, sr = {:.4}",
                r.chi2, r.parameters[0].value, r.parameters[1].value
            );
            assert!(
                r.chi2 <= at_truth,
                "{name} points {points}: chi2 {} above the start's {at_truth}",
                r.chi2
            );
        }
    }
}

/// The global stage from starts far from the truth, in flat valleys and across regime
/// changes: the homogeneous cubic started in the three-shock valley (gamma = 0.1, where
/// the profiles depend on S_r F(phi0) only) with the truth in the semi-shock regime; the
/// quartic of the issue (gamma = 0.6, S_r = 0.8, phi0 = 0.4) from the same valley and
/// from a start a decade off in S_r; the graded cubic (gamma = 0.65, figure 10b) from
/// gamma = 0.1 (figure 10a). Each must end at least as low as the fit started at the
/// truth.
#[test]
fn far_starts_find_the_truth() {
    // (family, inflow, gamma, S_r, inflow parameter, point data, starts (gamma, S_r))
    type Case = (
        &'static str,
        InflowKind,
        f64,
        f64,
        f64,
        bool,
        [(f64, f64); 2],
    );
    let cases: [Case; 3] = [
        (
            "cubic",
            InflowKind::Homogeneous,
            0.9,
            0.5,
            0.5,
            false,
            [(0.1, 0.8), (0.95, 0.2)],
        ),
        (
            "quartic",
            InflowKind::Homogeneous,
            0.6,
            0.8,
            0.4,
            true,
            [(0.2, 0.8), (0.3, 3.0)],
        ),
        (
            "cubic",
            InflowKind::Graded,
            0.65,
            0.5,
            0.5,
            true,
            [(0.1, 0.8), (0.95, 0.2)],
        ),
    ];
    for (name, inflow, gamma, sr, x, points, starts) in cases {
        let p = Problem::new(family(name), inflow.clone(), None, ModelKind::Exact);
        let truth = values(&[
            ("gamma", gamma),
            ("sr", sr),
            ("dr", 0.0),
            (inflow.parameter().unwrap(), x),
        ]);
        let layout = Layout {
            stations: vec![0.3, 0.6, 0.9],
            bins: 20,
            points,
            sigma: 0.02,
        };
        let data = synthetic(&p, &truth, &layout, 1.0, 3).unwrap();
        let reference = fit(&p, &data, &truth, &["gamma", "sr"]).chi2;
        for (g0, s0) in starts {
            let start = values(&[
                ("gamma", g0),
                ("sr", s0),
                ("dr", 0.0),
                (inflow.parameter().unwrap(), x),
            ]);
            let r = fit(&p, &data, &start, &["gamma", "sr"]);
            eprintln!(
                "{name} gamma = {gamma} ({inflow:?}, points {points}) from ({g0}, {s0}): chi2 \
                 {:.4} (from the truth {reference:.4}), gamma = {:.4}, sr = {:.4}, {} \
                 evaluations",
                r.chi2, r.parameters[0].value, r.parameters[1].value, r.evaluations
            );
            assert!(
                r.chi2 <= reference + 1e-6 * reference,
                "{name} from ({g0}, {s0}): chi2 {} above {reference} (gamma {})",
                r.chi2,
                r.parameters[0].value
            );
        }
    }
}

/// The flux of `phi (1 - phi) exp(-k phi)` (one inflection in (phi_max, 1)), normalised.
const EXPONENTIAL: &str = r#"(
    name: "exponential",
    formula: "phi * (1 - phi) * exp(-k * phi)",
    parameters: { "k": (default: 1.5, min: 0.0, max: 4.0) },
    normalise: true,
)"#;

/// Point data are fitted as points: exact point values of `phi (1 - phi) exp(-k phi)`
/// (k = 1.5, S_r = 0.8, psi_A = 0.4) at 20 depths of 4 stations, noise sigma = 0.03. With
/// the old default window of +-0.005 the S_r interval missed the truth in 10 of 10 draws
/// (measured); compared as points, both intervals cover it in each of the first two.
#[test]
fn point_data_are_points() {
    let dir = std::env::temp_dir().join(format!("segflux-fit-exp-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("exponential.ron");
    std::fs::write(&path, EXPONENTIAL).unwrap();
    let fam = FluxFamily::load(path.to_str().unwrap()).unwrap();
    let p = Problem::new(fam, InflowKind::Graded, None, ModelKind::Exact);
    assert_eq!(p.point_half_width, 0.0, "points are points by default");
    let truth = values(&[("k", 1.5), ("sr", 0.8), ("dr", 0.0), ("psi_a", 0.4)]);
    let layout = Layout {
        stations: vec![0.3, 0.6, 0.9, 1.2],
        bins: 20,
        points: true,
        sigma: 0.03,
    };
    for seed in 0..2 {
        let data = synthetic(&p, &truth, &layout, 1.0, seed).unwrap();
        let free = ["k".to_string(), "sr".to_string()];
        let r = Fit::new(&p, &data, truth.clone(), &free)
            .unwrap()
            .run()
            .unwrap();
        for (e, want) in r.parameters.iter().zip([1.5, 0.8]) {
            let iv = e.interval.expect("an interval");
            eprintln!(
                "seed {seed}: {} = {:.4}, interval {:?}",
                e.name,
                e.value,
                iv.ends()
            );
            assert!(
                iv.contains(want),
                "seed {seed}: {} interval {iv:?} misses {want}",
                e.name
            );
        }
    }
}

/// The pinched structure's points as observables: G and H (with F) of the graded cubic at
/// gamma = 0.9, S_r = 0.5, psi_A = 0.03, from the exact solution, give back gamma and S_r;
/// the fit starts outside the pinched structure, where G does not exist (an infinite cost
/// for the search).
#[test]
fn pinched_points_are_observables() {
    let p = Problem::new(family("cubic"), InflowKind::Graded, None, ModelKind::Exact);
    let truth = values(&[("gamma", 0.9), ("sr", 0.5), ("dr", 0.0), ("psi_a", 0.03)]);
    let flux = p.flux(&truth).unwrap();
    let segflux_fit::model::Exact::Graded(sol) = p.exact(&flux, &truth).unwrap() else {
        unreachable!("graded")
    };
    let (g, h) = (sol.g().unwrap(), sol.h().unwrap());
    let text = format!(
        "name,value,sigma\nG.xi,{},0.01\nG.psi,{},0.01\nH.xi,{},0.01\nF.xi,{},0.01\n",
        g.xi, g.psi, h.xi, sol.f.xi
    );
    let data = Data::Observables(segflux_fit::data::parse_observables("pinched", &text).unwrap());
    let start = values(&[("gamma", 0.5), ("sr", 1.0), ("dr", 0.0), ("psi_a", 0.03)]);
    let r = fit(&p, &data, &start, &["gamma", "sr"]);
    assert_eq!(r.regime.as_deref(), Some("non-convex-pinched"));
    for (e, want) in r.parameters.iter().zip([0.9, 0.5]) {
        assert!(
            (e.value - want).abs() < RECOVERY_TOL,
            "{} = {} (want {want}), chi2 {}",
            e.name,
            e.value,
            r.chi2
        );
    }
}
