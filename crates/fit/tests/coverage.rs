//! Coverage of the fit's 95 % intervals on data from an engine other than the one fitted:
//! exact-solution data fitted with the track model, track or FV data fitted with the exact
//! model; point values and bins; the normal, pinched, mirrored and homogeneous regimes;
//! seeded Gaussian noise. The truth must lie inside the intervals at about the stated
//! rate. `cargo test -p segflux-fit --test coverage` runs a few draws per case;
//! `-- --ignored --nocapture` runs more and prints the coverage table.

use std::collections::BTreeMap;

use segflux_fit::testing::{values, Layout, Noise};
use segflux_fit::{Data, Fit, InflowKind, ModelKind, Problem};
use segflux_generic::FluxFamily;

/// The mirrored cubic F = A (1 - phi) phi (1 - k (1 - phi)): the cubic (3.4) reflected.
const MIRRORED_CUBIC: &str = r#"(
    name: "mirrored-cubic",
    formula: "phi * (1 - phi) * (1 - k * (1 - phi))",
    parameters: { "k": (default: 0.9, min: 0.0, max: 1.0) },
    normalise: true,
)"#;

/// The data's engines are converged far below the noise: track at delta = 1/4096 (its
/// window averages and point values are within ~2e-4 of the exact solution's, O(delta));
/// FV (second order, no diffusion) on 1600 cells smears a shock over ~3 cells, 2e-3 of the
/// depth, a tenth of a data bin.
const DATA_TRACK: ModelKind = ModelKind::Track {
    delta: 1.0 / 4096.0,
};
/// See [`DATA_TRACK`].
const DATA_FV: ModelKind = ModelKind::Fv { cells: 1600 };
/// The track model fitted: its default node spacing.
const FIT_TRACK: ModelKind = ModelKind::Track {
    delta: segflux_fit::model::TRACK_DEFAULT_DELTA,
};

/// One case of the table.
struct Case {
    /// The regime, for the table.
    regime: &'static str,
    family: &'static str,
    inflow: InflowKind,
    /// (shape parameter, value), S_r, inflow parameter.
    shape: (&'static str, f64),
    sr: f64,
    x: f64,
    stations: &'static [f64],
    points: bool,
    data: ModelKind,
    fit: ModelKind,
}

fn family(name: &str) -> FluxFamily {
    if name == "mirrored-cubic" {
        let dir = std::env::temp_dir().join(format!("segflux-coverage-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("mirrored-cubic.ron");
        std::fs::write(&path, MIRRORED_CUBIC).unwrap();
        FluxFamily::load(path.to_str().unwrap()).unwrap()
    } else {
        FluxFamily::load(name).unwrap()
    }
}

fn engine(m: ModelKind) -> &'static str {
    match m {
        ModelKind::Exact => "exact",
        ModelKind::Fv { .. } => "fv",
        ModelKind::Track { .. } => "track",
    }
}

/// The cases: every regime with both data kinds, the data from another engine than the
/// model fitted; `full` adds FV data of the mirrored pinched structure (1600 cells marched
/// to xi = 2.5, the slowest data to make).
fn cases(full: bool) -> Vec<Case> {
    let normal: &[f64] = &[0.3, 0.6, 0.9, 1.2];
    let pinched: &[f64] = &[0.5, 1.5, 2.5];
    let homogeneous: &[f64] = &[0.2, 0.5, 0.8];
    let graded = InflowKind::Graded;
    let c = |regime, family, inflow, shape, sr, x, stations, points, data, fit| Case {
        regime,
        family,
        inflow,
        shape,
        sr,
        x,
        stations,
        points,
        data,
        fit,
    };
    let mut out = vec![
        c(
            "normal (10b)",
            "cubic",
            graded.clone(),
            ("gamma", 0.65),
            0.5,
            0.5,
            normal,
            false,
            ModelKind::Exact,
            FIT_TRACK,
        ),
        c(
            "normal (10b)",
            "cubic",
            graded.clone(),
            ("gamma", 0.65),
            0.5,
            0.5,
            normal,
            true,
            DATA_TRACK,
            ModelKind::Exact,
        ),
        c(
            "pinched",
            "cubic",
            graded.clone(),
            ("gamma", 0.9),
            0.5,
            0.03,
            pinched,
            false,
            DATA_TRACK,
            ModelKind::Exact,
        ),
        c(
            "pinched",
            "cubic",
            graded.clone(),
            ("gamma", 0.9),
            0.5,
            0.03,
            pinched,
            true,
            ModelKind::Exact,
            FIT_TRACK,
        ),
        c(
            "mirrored pinched",
            "mirrored-cubic",
            graded.clone(),
            ("k", 0.9),
            0.5,
            0.97,
            pinched,
            false,
            DATA_TRACK,
            ModelKind::Exact,
        ),
        c(
            "mirrored pinched",
            "mirrored-cubic",
            graded.clone(),
            ("k", 0.9),
            0.5,
            0.97,
            pinched,
            true,
            DATA_TRACK,
            ModelKind::Exact,
        ),
        c(
            "homogeneous semi-shock",
            "quartic",
            InflowKind::Homogeneous,
            ("gamma", 0.6),
            0.8,
            0.4,
            homogeneous,
            false,
            DATA_FV,
            ModelKind::Exact,
        ),
        c(
            "homogeneous semi-shock",
            "quartic",
            InflowKind::Homogeneous,
            ("gamma", 0.6),
            0.8,
            0.4,
            homogeneous,
            true,
            ModelKind::Exact,
            FIT_TRACK,
        ),
    ];
    if full {
        out.push(c(
            "mirrored pinched",
            "mirrored-cubic",
            graded.clone(),
            ("k", 0.9),
            0.5,
            0.97,
            pinched,
            false,
            DATA_FV,
            ModelKind::Exact,
        ));
    }
    out
}

/// Intervals containing the truth, out of those computed, for each free parameter (shape,
/// S_r), over `draws` noise draws of sigma 0.02 on 20 depths per station.
fn coverage(case: &Case, draws: u64) -> ([usize; 2], [usize; 2]) {
    let fam = family(case.family);
    let truth: BTreeMap<String, f64> = values(&[
        case.shape,
        ("sr", case.sr),
        ("dr", 0.0),
        (case.inflow.parameter().unwrap(), case.x),
    ]);
    let sigma = 0.02;
    let layout = Layout {
        stations: case.stations.to_vec(),
        bins: 20,
        points: case.points,
        sigma,
    };
    let skeleton = layout.skeleton();
    let gen = Problem::new(fam.clone(), case.inflow.clone(), None, case.data);
    let clean = gen.predict(&truth, &skeleton).unwrap().values;
    let p = Problem::new(fam, case.inflow.clone(), None, case.fit);
    let free = [case.shape.0.to_string(), "sr".to_string()];
    let want = [case.shape.1, case.sr];
    let (mut covered, mut computed) = ([0; 2], [0; 2]);
    for seed in 0..draws {
        let mut data = skeleton.clone();
        let mut rng = Noise::new(1000 + seed);
        if let Data::Profiles(pr) = &mut data {
            for (r, m) in pr.rows.iter_mut().zip(&clean) {
                r.phi = m + sigma * rng.normal();
            }
        }
        let r = Fit::new(&p, &data, truth.clone(), &free)
            .unwrap()
            .run()
            .unwrap();
        for k in 0..2 {
            if let Some(iv) = r.parameters[k].interval {
                computed[k] += 1;
                covered[k] += usize::from(iv.contains(want[k]));
            }
        }
    }
    (covered, computed)
}

/// The table, one row per case, and the totals (covered, computed) of the shape
/// parameter's intervals and of S_r's.
fn table(draws: u64, full: bool) -> [(usize, usize); 2] {
    let mut totals = [(0, 0); 2];
    eprintln!(
        "| regime | data | data engine | fitted model | shape covered | S_r covered |\n|---|---|---|---|---|---|"
    );
    // The cases are independent: spread over the cores (case k on thread k mod n), so the
    // test's wall time is about its work divided by the cores; printed in order after.
    let all = cases(full);
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut results: Vec<Option<([usize; 2], [usize; 2])>> = vec![None; all.len()];
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|t| {
                let all = &all;
                scope.spawn(move || {
                    (t..all.len())
                        .step_by(threads)
                        .map(|k| (k, coverage(&all[k], draws)))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        for h in handles {
            for (k, r) in h.join().expect("a coverage case panicked") {
                results[k] = Some(r);
            }
        }
    });
    for (case, r) in all.iter().zip(results) {
        let (cov, comp) = r.expect("every case ran");
        eprintln!(
            "| {} | {} | {} | {} | {} = {}: {}/{} | {}/{} |",
            case.regime,
            if case.points { "points" } else { "bins" },
            engine(case.data),
            engine(case.fit),
            case.shape.0,
            case.shape.1,
            cov[0],
            comp[0],
            cov[1],
            comp[1]
        );
        for k in 0..2 {
            totals[k].0 += cov[k];
            totals[k].1 += comp[k];
        }
        // Every fit reports both intervals.
        assert_eq!(
            comp, [draws as usize; 2],
            "{}: intervals missing",
            case.regime
        );
    }
    eprintln!(
        "total: shape {}/{}, S_r {}/{}",
        totals[0].0, totals[0].1, totals[1].0, totals[1].1
    );
    totals
}

/// One draw per case. The shape parameter and S_r are strongly correlated in these
/// profiles (their intervals miss together), so each is counted on its own: at a true rate
/// of 95 % its misses over the 8 cases are Binomial(8, 0.05), and at most 2 has probability
/// 99.4 %; more means the intervals are too narrow or biased (the seeds are fixed: the
/// test is deterministic).
#[test]
fn intervals_cover_across_engines() {
    for (name, (covered, computed)) in ["shape", "S_r"].into_iter().zip(table(1, false)) {
        assert!(
            computed - covered <= 2,
            "{name}: {} of {computed} intervals miss the truth",
            computed - covered
        );
    }
}

/// Twenty draws per case, with FV data of the mirrored pinched structure too: 180
/// intervals of each parameter, printed as a table. At 95 % the misses of each are
/// Binomial(180, 0.05) (mean 9, standard deviation 2.9); more than 18 (3 standard
/// deviations) fails. Slow (minutes): `cargo test -p segflux-fit --test coverage --
/// --ignored --nocapture`.
#[test]
#[ignore]
fn coverage_table() {
    for (name, (covered, computed)) in ["shape", "S_r"].into_iter().zip(table(20, true)) {
        assert!(
            computed - covered <= 18,
            "{name}: {} of {computed} intervals miss the truth",
            computed - covered
        );
    }
}
