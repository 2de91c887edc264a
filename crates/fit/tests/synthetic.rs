//! The fit on synthetic data with known parameters: exact recovery from noise-free data,
//! coverage of the reported intervals over seeded noise, identifiability warnings, and
//! model choice between the cubic and the quartic.

use segflux_fit::fit::DISCRETISATION_FRACTION;
use segflux_fit::testing::{synthetic, values, Layout};
use segflux_fit::{Data, Fit, FitResult, InflowKind, ModelKind, Problem};
use segflux_generic::FluxFamily;

/// Noise-free data must give back the parameters to this (the issue's 1e-8).
const RECOVERY_TOL: f64 = 1e-8;
/// Seeds of the coverage test.
const SEEDS: u64 = 50;
/// Intervals must contain the truth for at least this many of the 50 seeds (90 %). For
/// 95 % intervals the count is Binomial(50, 0.95): P(< 45) = 3.8 %, and the seeds are
/// fixed, so the test is deterministic.
const MIN_COVERED: usize = 45;

fn problem(family: &str, model: ModelKind) -> Problem {
    Problem::new(
        FluxFamily::load(family).unwrap(),
        InflowKind::Graded,
        None,
        model,
    )
}

fn run(p: &Problem, data: &Data, start: &[(&str, f64)], free: &[&str]) -> FitResult {
    let free: Vec<String> = free.iter().map(|s| s.to_string()).collect();
    Fit::new(p, data, values(start), &free)
        .unwrap()
        .run()
        .unwrap()
}

/// The fit without profile-likelihood intervals (model choice needs only the minimum).
fn run_minimum(p: &Problem, data: &Data, start: &[(&str, f64)], free: &[&str]) -> FitResult {
    let free: Vec<String> = free.iter().map(|s| s.to_string()).collect();
    let mut f = Fit::new(p, data, values(start), &free).unwrap();
    f.intervals = false;
    f.run().unwrap()
}

/// Stations at fractions of xi_F of the exact solution, where the profiles still change.
fn stations(p: &Problem, truth: &[(&str, f64)], fractions: &[f64]) -> Vec<f64> {
    let v = values(truth);
    let flux = p.flux(&v).unwrap();
    let xi_f = match p.exact(&flux, &v).unwrap() {
        segflux_fit::model::Exact::Graded(s) => s.f.xi,
        segflux_fit::model::Exact::Homogeneous(s) => s.xi_f,
    };
    fractions.iter().map(|f| f * xi_f).collect()
}

#[test]
fn noise_free_data_recover_the_parameters() {
    // Convex (figure 10a), non-convex (10b) and non-convex with semi-shock (10c) structures.
    for (gamma, psi_a) in [(0.35, 0.5), (0.65, 0.5), (0.9, 0.5)] {
        let p = problem("cubic", ModelKind::Exact);
        let truth = [("gamma", gamma), ("sr", 0.5), ("dr", 0.0), ("psi_a", psi_a)];
        let layout = Layout {
            stations: stations(&p, &truth, &[0.25, 0.5, 0.75]),
            bins: 20,
            points: false,
            sigma: 0.02,
        };
        let data = synthetic(&p, &values(&truth), &layout, 0.0, 0).unwrap();
        let r = run_minimum(
            &p,
            &data,
            &[("gamma", 0.5), ("sr", 1.0), ("dr", 0.0), ("psi_a", 0.4)],
            &["gamma", "sr", "psi_a"],
        );
        for (e, want) in r.parameters.iter().zip([gamma, 0.5, psi_a]) {
            assert!(
                (e.value - want).abs() < RECOVERY_TOL,
                "gamma {gamma}: {} = {} (want {want}), chi2 {}",
                e.name,
                e.value,
                r.chi2
            );
        }
    }
}

/// Coverage of the 95 % profile-likelihood intervals: 50 seeds of noise on data from the
/// exact solution (3 stations x 12 bins, sigma = 0.03); gamma and S_r free.
#[test]
fn intervals_cover_the_truth() {
    let p = problem("cubic", ModelKind::Exact);
    let truth = [("gamma", 0.35), ("sr", 0.5), ("dr", 0.0), ("psi_a", 0.5)];
    let layout = Layout {
        stations: stations(&p, &truth, &[0.3, 0.6, 0.9]),
        bins: 12,
        points: false,
        sigma: 0.03,
    };
    let mut covered = [0usize; 2];
    for seed in 0..SEEDS {
        let data = synthetic(&p, &values(&truth), &layout, 1.0, seed).unwrap();
        let r = run(&p, &data, &truth, &["gamma", "sr"]);
        for (k, want) in [0.35, 0.5].into_iter().enumerate() {
            if r.parameters[k]
                .interval
                .expect("an interval")
                .contains(want)
            {
                covered[k] += 1;
            }
        }
    }
    eprintln!(
        "coverage over {SEEDS} seeds: gamma {}, sr {}",
        covered[0], covered[1]
    );
    assert!(
        covered.iter().all(|&c| c >= MIN_COVERED),
        "coverage {covered:?} of {SEEDS}"
    );
    // Intervals that always contain the truth would be too wide to be honest.
    assert!(
        covered.iter().all(|&c| c < SEEDS as usize),
        "coverage {covered:?}: too wide"
    );
}

/// Data past full segregation (xi > xi_F) are the same for every gamma whose xi_F lies
/// below the first station (here every gamma up to past the truth, 0.35): the profile
/// likelihood of gamma is flat down to its bound 0, and the best fit is wherever the noise
/// happens to favour (a gamma whose profiles are still segregating).
#[test]
fn unidentifiable_parameters_warn() {
    let p = problem("cubic", ModelKind::Exact);
    let truth = [("gamma", 0.35), ("sr", 0.5), ("dr", 0.0), ("psi_a", 0.5)];
    let layout = Layout {
        stations: stations(&p, &truth, &[1.5, 2.0]),
        bins: 10,
        points: false,
        sigma: 0.02,
    };
    let data = synthetic(&p, &values(&truth), &layout, 1.0, 7).unwrap();
    let r = run(&p, &data, &truth, &["gamma"]);
    let iv = r.parameters[0].interval.expect("an interval");
    assert_eq!(iv.lo, segflux_fit::IntervalEnd::Bound(0.0), "{iv:?}");
    assert!(iv.contains(0.35), "{iv:?}");
    assert!(
        r.warnings.iter().any(|w| w.contains(
            "the 95 % interval of `gamma` is open below: the profile likelihood stays within \
             its threshold to the end of the range, gamma = 0"
        )),
        "{:?}",
        r.warnings
    );
    // The ratio C.xi/B.xi does not depend on S_r, (6.28).
    let obs =
        segflux_fit::data::parse_observables("ratio", "name,value,sigma\nC.xi/B.xi,3.1,0.1\n")
            .unwrap();
    let data = Data::Observables(obs);
    let r = run(
        &p,
        &data,
        &[("gamma", 0.4), ("sr", 1.0), ("dr", 0.0), ("psi_a", 0.374)],
        &["gamma", "sr"],
    );
    assert!(
        r.warnings.iter().any(|w| w.contains("`sr`")),
        "{:?}",
        r.warnings
    );
}

/// Noisy data generated from one family are fitted better (lower AIC) by that family.
#[test]
fn cubic_and_quartic_are_distinguished() {
    for (gen, other) in [("cubic", "quartic"), ("quartic", "cubic")] {
        let pg = problem(gen, ModelKind::Exact);
        let po = problem(other, ModelKind::Exact);
        let truth = [("gamma", 0.8), ("sr", 0.5), ("dr", 0.0), ("psi_a", 0.5)];
        let layout = Layout {
            stations: stations(&pg, &truth, &[0.3, 0.6, 0.9]),
            bins: 20,
            points: true,
            sigma: 0.01,
        };
        let data = synthetic(&pg, &values(&truth), &layout, 1.0, 3).unwrap();
        let start = [("gamma", 0.5), ("sr", 1.0), ("dr", 0.0), ("psi_a", 0.5)];
        let rg = run_minimum(&pg, &data, &start, &["gamma", "sr"]);
        let ro = run_minimum(&po, &data, &start, &["gamma", "sr"]);
        eprintln!(
            "data from {gen}: AIC {gen} {:?}, {other} {:?} {:?}",
            rg.aic, ro.aic, rg.parameters
        );
        assert!(
            rg.aic.unwrap() + 10.0 < ro.aic.unwrap(),
            "data from {gen}: AIC {gen} {:?} vs {other} {:?}",
            rg.aic,
            ro.aic
        );
    }
}

/// Section 6.3: gamma from xi_C / xi_B by (6.28) in closed form, against the fit.
#[test]
fn section_6_3_closed_form() {
    let p = problem("cubic", ModelKind::Exact);
    let obs =
        segflux_fit::data::parse_observables("6.3", "name,value\nB.xi,0.17\nC.xi,0.53\n").unwrap();
    let data = Data::Observables(obs);
    for psi_a in [0.374, 0.3475] {
        // (6.28): xi_C/xi_B = (1 - psi_A)/psi_A / (1 - gamma).
        let gamma = 1.0 - (1.0 - psi_a) / psi_a / (0.53 / 0.17);
        let r = run(
            &p,
            &data,
            &[("gamma", 0.2), ("sr", 1.0), ("dr", 0.0), ("psi_a", psi_a)],
            &["gamma", "sr"],
        );
        assert!(
            (r.parameters[0].value - gamma).abs() < 1e-9,
            "{} vs {gamma}",
            r.parameters[0].value
        );
    }
}

/// The FV model with diffusion: noise-free data from the same model (same grid, same fixed
/// step sequence) give back S_r and D_r.
#[test]
fn fv_noise_free_recovers_sr_and_dr() {
    let p = problem("cubic", ModelKind::Fv { cells: 100 });
    let truth = [("gamma", 0.8), ("sr", 0.5), ("dr", 0.02), ("psi_a", 0.5)];
    let layout = Layout {
        stations: vec![0.5, 1.0, 1.5],
        bins: 20,
        points: false,
        sigma: 0.02,
    };
    let data = synthetic(&p, &values(&truth), &layout, 0.0, 0).unwrap();
    let r = run_minimum(
        &p,
        &data,
        &[("gamma", 0.8), ("sr", 0.8), ("dr", 0.05), ("psi_a", 0.5)],
        &["sr", "dr"],
    );
    for (e, want) in r.parameters.iter().zip([0.5, 0.02]) {
        assert!(
            (e.value - want).abs() < RECOVERY_TOL,
            "{} = {} (want {want}), chi2 {}",
            e.name,
            e.value,
            r.chi2
        );
    }
}

/// FV against exact: noise-free data from the exact non-diffuse solution, fitted with the
/// FV model at D_r = 0 (100 cells), recover gamma and S_r to within the scheme's
/// discretisation error. Slow (about 20 s: thousands of FV solves), so in the long mode
/// (`cargo test -p segflux-fit --test synthetic -- --ignored`); the default run fits the
/// fv model in `fv_noise_free_recovers_sr_and_dr` and in the CLI's fit to tracked profiles
/// (tests/fit.rs).
#[test]
#[ignore]
fn fv_model_fits_exact_data() {
    let pe = problem("cubic", ModelKind::Exact);
    let truth = [("gamma", 0.65), ("sr", 0.5), ("dr", 0.0), ("psi_a", 0.5)];
    let layout = Layout {
        stations: stations(&pe, &truth, &[0.3, 0.6, 0.9]),
        bins: 10,
        points: false,
        sigma: 0.02,
    };
    let data = synthetic(&pe, &values(&truth), &layout, 0.0, 0).unwrap();
    let pf = problem("cubic", ModelKind::Fv { cells: 100 });
    let r = run_minimum(&pf, &data, &truth, &["gamma", "sr"]);
    eprintln!("FV (100 cells) fit to exact data: {:?}", r.parameters);
    // Second-order FV smears each shock over ~2-3 cells and, through its entropy guard,
    // keeps the cells of the semi-shock-fan junction at first order; that shifts the bin
    // averages next to them and the fitted gamma by 2.1 % at 100 cells and 1.0 % at 200
    // (halving with the cell width, as a discretisation error does): 3 % holds the 100-cell
    // error with a margin of 1.4 and would fail a model off by a first-order mistake.
    const FV_EXACT_TOL: f64 = 0.03;
    for (e, want) in r.parameters.iter().zip([0.65, 0.5]) {
        assert!(
            (e.value - want).abs() < FV_EXACT_TOL * want,
            "{} = {} (want {want})",
            e.name,
            e.value
        );
    }
}

/// Coverage of the intervals with the FV model and diffusion (S_r, D_r free), over 20
/// seeds. Slow (minutes): run with `cargo test -p segflux-fit --test synthetic -- --ignored`.
#[test]
#[ignore]
fn fv_intervals_cover_the_truth() {
    const FV_SEEDS: u64 = 20;
    let p = problem("cubic", ModelKind::Fv { cells: 100 });
    let truth = [("gamma", 0.8), ("sr", 0.5), ("dr", 0.02), ("psi_a", 0.5)];
    let layout = Layout {
        stations: vec![0.5, 1.0, 1.5],
        bins: 12,
        points: false,
        sigma: 0.03,
    };
    let mut covered = [0usize; 2];
    for seed in 0..FV_SEEDS {
        let data = synthetic(&p, &values(&truth), &layout, 1.0, seed).unwrap();
        let r = run(&p, &data, &truth, &["sr", "dr"]);
        for (k, want) in [0.5, 0.02].into_iter().enumerate() {
            if r.parameters[k]
                .interval
                .expect("an interval")
                .contains(want)
            {
                covered[k] += 1;
            }
        }
    }
    eprintln!(
        "FV coverage over {FV_SEEDS} seeds: sr {}, dr {}",
        covered[0], covered[1]
    );
    // 95 % intervals over 20 seeds: Binomial(20, 0.95) < 17 has probability 1.6 %.
    assert!(
        covered.iter().all(|&c| c >= 17),
        "coverage {covered:?} of {FV_SEEDS}"
    );
}

/// Front tracking as the forward model: noise-free data from the exact solution (sections
/// 6.1-6.2, bins), fitted with the tracked solution for F_delta. The tracked model differs
/// from the exact one only by the tracking error, O(delta) in L1, so the fitted parameters
/// must converge to the truth as delta shrinks, and at the default delta lie within the
/// standard errors the data's sigma implies (the tracking error is below what the data
/// resolve). Measured: see the eprintln.
#[test]
fn track_model_recovers_exact_data() {
    for (gamma, psi_a) in [(0.65, 0.5), (0.9, 0.5)] {
        let pe = problem("cubic", ModelKind::Exact);
        let truth = [("gamma", gamma), ("sr", 0.5), ("dr", 0.0), ("psi_a", psi_a)];
        let layout = Layout {
            stations: stations(&pe, &truth, &[0.2, 0.4, 0.6, 0.8]),
            bins: 25,
            points: false,
            sigma: 0.02,
        };
        let data = synthetic(&pe, &values(&truth), &layout, 0.0, 0).unwrap();
        let start = [("gamma", 0.5), ("sr", 1.0), ("dr", 0.0), ("psi_a", psi_a)];
        let mut errors = Vec::new();
        for delta in [1.0 / 64.0, segflux_fit::model::TRACK_DEFAULT_DELTA] {
            let pt = problem("cubic", ModelKind::Track { delta });
            let r = run_minimum(&pt, &data, &start, &["gamma", "sr"]);
            let err: Vec<f64> = r
                .parameters
                .iter()
                .zip([gamma, 0.5])
                .map(|(e, t)| (e.value - t).abs())
                .collect();
            eprintln!(
                "gamma {gamma}: track delta = 1/{:.0}: |gamma - truth| = {:.2e}, |S_r - truth| \
                 = {:.2e} (stderr {:.2e}, {:.2e}), chi2 {:.3e}, regime {:?}",
                1.0 / delta,
                err[0],
                err[1],
                r.parameters[0].stderr.unwrap(),
                r.parameters[1].stderr.unwrap(),
                r.chi2,
                r.regime
            );
            errors.push((err, r));
        }
        let (coarse, fine) = (&errors[0], &errors[1]);
        for k in 0..2 {
            assert!(
                fine.0[k] < coarse.0[k].max(1e-6),
                "gamma {gamma}: parameter {k} did not converge with delta: {:?} vs {:?}",
                fine.0,
                coarse.0
            );
            let se = fine.1.parameters[k].stderr.unwrap();
            assert!(
                fine.0[k] < se,
                "gamma {gamma}: the tracking error moves parameter {k} by {} > stderr {se}",
                fine.0[k]
            );
        }
    }
}

/// Degenerate sigmas in data built in code (the readers refuse them in files) are a
/// setup error, never chi2 = infinity with a standard error of 0.
#[test]
fn degenerate_sigmas_are_refused() {
    let p = problem("cubic", ModelKind::Exact);
    let truth = [("gamma", 0.8), ("sr", 0.5), ("dr", 0.0), ("psi_a", 0.5)];
    for sigma in [1e-300, 0.0, f64::INFINITY, 1e300] {
        let layout = Layout {
            stations: vec![0.5, 1.0],
            bins: 5,
            points: false,
            sigma,
        };
        let data = layout.skeleton();
        let free = ["sr".to_string()];
        match Fit::new(&p, &data, values(&truth), &free) {
            Err(segflux_fit::Error::Setup(m)) => {
                assert!(m.starts_with("datum 1: `sigma`"), "{sigma}: {m}")
            }
            Err(e) => panic!("{sigma}: {e}"),
            Ok(_) => panic!("sigma = {sigma} accepted"),
        }
    }
}

/// The discretisation error of the FV and track models, estimated by a fit at half the
/// resolution, against the actual bias (the fit of the same data with the exact model,
/// the limit of both): exact bins of the graded cubic (gamma = 0.65) with sigma = 0.005,
/// S_r free. FV on 40 cells moves S_r by more than a standard error and warns, with an
/// estimate within a factor 3 of the bias (measured: 0.94 of it); track at delta = 1/64 is
/// exact enough and does not warn.
#[test]
fn discretisation_error_is_estimated() {
    let truth = [("gamma", 0.65), ("sr", 0.5), ("dr", 0.0), ("psi_a", 0.5)];
    let layout = Layout {
        stations: vec![0.3, 0.6, 0.9],
        bins: 20,
        points: false,
        sigma: 0.005,
    };
    let data = synthetic(
        &problem("cubic", ModelKind::Exact),
        &values(&truth),
        &layout,
        1.0,
        1,
    )
    .unwrap();
    let fit = |model| run_minimum(&problem("cubic", model), &data, &truth, &["sr"]);
    let exact = fit(ModelKind::Exact);
    assert!(exact.discretisation.is_none());
    let fv = fit(ModelKind::Fv { cells: 40 });
    let track = fit(ModelKind::Track { delta: 1.0 / 64.0 });
    let reference = exact.parameters[0].value;
    for (name, r, warns) in [("fv", &fv, true), ("track", &track, false)] {
        let estimate = r.discretisation.as_ref().expect("an estimate")[0];
        let bias = (r.parameters[0].value - reference).abs();
        let se = r.parameters[0].stderr.unwrap();
        eprintln!(
            "{name}: S_r = {:.6} (exact model {reference:.6}), bias {bias:.2e}, estimate \
             {estimate:.2e}, stderr {se:.2e}",
            r.parameters[0].value
        );
        let warned = r
            .warnings
            .iter()
            .any(|w| w.contains("discretisation error is not small"));
        assert_eq!(warned, warns, "{name}: {:?}", r.warnings);
        if warns {
            assert!(bias > se, "{name}: bias {bias} within stderr {se}");
            assert!(
                bias / 3.0 < estimate && estimate < 3.0 * bias,
                "{name}: estimate {estimate} against bias {bias}"
            );
        } else {
            assert!(bias < DISCRETISATION_FRACTION * se && estimate < DISCRETISATION_FRACTION * se);
        }
    }
}

/// A parameter the model does not depend on has a flat profile likelihood: with an open
/// range its interval is open on both sides (a flat valley), never closed at some value.
#[test]
fn flat_valleys_leave_intervals_open() {
    let dir = std::env::temp_dir().join(format!("segflux-fit-flat-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("flat.ron");
    std::fs::write(
        &path,
        r#"(name: "flat", formula: "phi * (1 - phi) * (1 - 0.5 * phi) * (1 + 0 * a)",
            parameters: { "a": (default: 1.0) }, normalise: true)"#,
    )
    .unwrap();
    let p = Problem::new(
        FluxFamily::load(path.to_str().unwrap()).unwrap(),
        InflowKind::Graded,
        None,
        ModelKind::Exact,
    );
    let truth = [("a", 1.0), ("sr", 0.5), ("dr", 0.0), ("psi_a", 0.5)];
    let layout = Layout {
        stations: vec![0.3, 0.6],
        bins: 10,
        points: false,
        sigma: 0.02,
    };
    let data = synthetic(&p, &values(&truth), &layout, 1.0, 2).unwrap();
    let r = run(&p, &data, &truth, &["a", "sr"]);
    let iv = r.parameters[0].interval.expect("an interval");
    assert!(
        matches!(
            (iv.lo, iv.hi),
            (
                segflux_fit::IntervalEnd::Flat(_),
                segflux_fit::IntervalEnd::Flat(_)
            )
        ),
        "{iv:?}"
    );
    assert_eq!(iv.ends(), (None, None));
    for side in ["below", "above"] {
        assert!(
            r.warnings.iter().any(|w| w
                .contains(&format!("the 95 % interval of `a` is open {side}"))
                && w.contains("(a flat valley)")),
            "{:?}",
            r.warnings
        );
    }
    // S_r is determined, and its interval closed on both sides around the truth.
    let sr = r.parameters[1].interval.expect("an interval");
    assert!(
        sr.lo.closed().is_some() && sr.hi.closed().is_some() && sr.contains(0.5),
        "{sr:?}"
    );
}
