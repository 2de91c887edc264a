//! Criterion benchmarks: the generic engine against the cubic closed forms on identical
//! inputs, and the RON expression engine against the hand-coded `Cubic` flux. See
//! benches/README.md for the commands and the latest figures.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use segflux_cubic::Cubic;
use segflux_generic::{
    analyse, image_point, load_flux, solve_graded, solve_homogeneous, ExprFlux, Field, Flux,
};

fn ron(gamma: f64) -> ExprFlux {
    load_flux("cubic", &[format!("gamma={gamma}")]).expect("built-in cubic")
}

/// F, F', F'' of the cubic (3.4) from a RON formula (compiled tape), the `Cubic` type, and
/// a hand-written closure of the same cubic.
fn flux_evaluation(c: &mut Criterion) {
    let gamma = 0.9;
    let ron = ron(gamma);
    let cubic = Cubic::new(gamma).unwrap();
    let a = ron.scale();
    let hand = move |p: f64| {
        let f = a * p * (1.0 - p) * (1.0 - gamma * p);
        let d1 = a * (1.0 - 2.0 * (1.0 + gamma) * p + 3.0 * gamma * p * p);
        let d2 = a * (-2.0 * (1.0 + gamma) + 6.0 * gamma * p);
        [f, d1, d2]
    };
    let phis: Vec<f64> = (0..1000).map(|i| (i as f64 + 0.5) / 1000.0).collect();
    let mut g = c.benchmark_group("flux_eval_f_df_d2f_x1000");
    g.bench_function("ron_tape", |b| {
        b.iter(|| {
            black_box(&phis)
                .iter()
                .map(|&p| ron.eval2(p).iter().sum::<f64>())
                .sum::<f64>()
        })
    });
    g.bench_function("cubic_type", |b| {
        b.iter(|| {
            black_box(&phis)
                .iter()
                .map(|&p| cubic.eval2(p).iter().sum::<f64>())
                .sum::<f64>()
        })
    });
    g.bench_function("hand_closure", |b| {
        b.iter(|| {
            black_box(&phis)
                .iter()
                .map(|&p| hand(p).iter().sum::<f64>())
                .sum::<f64>()
        })
    });
    g.finish();
    // As inside a root finder: each evaluation point depends on the previous result, so
    // nothing is vectorised across calls and the latency of one call is what counts.
    let chain = |eval: &dyn Fn(f64) -> [f64; 3]| {
        let mut p = 0.3;
        for _ in 0..1000 {
            let [f, d1, d2] = eval(black_box(p));
            p = 0.05 + 0.9 * (f + 0.1 * d1 + 0.01 * d2).abs().fract();
        }
        p
    };
    let mut g = c.benchmark_group("flux_eval_dependent_chain_x1000");
    g.bench_function("ron_tape", |b| b.iter(|| chain(&|p| ron.eval2(p))));
    g.bench_function("cubic_type", |b| b.iter(|| chain(&|p| cubic.eval2(p))));
    g.bench_function("hand_closure", |b| b.iter(|| chain(&hand)));
    g.finish();
}

fn flux_analysis(c: &mut Criterion) {
    let gamma = 0.9;
    let ron = ron(gamma);
    let cubic = Cubic::new(gamma).unwrap();
    let mut g = c.benchmark_group("analysis");
    g.bench_function("generic_ron", |b| {
        b.iter(|| analyse(black_box(&ron)).unwrap())
    });
    g.bench_function("generic_cubic_type", |b| {
        b.iter(|| analyse(black_box(&cubic)).unwrap())
    });
    g.bench_function("closed_form", |b| {
        b.iter(|| segflux_cubic::analyse(black_box(gamma)).unwrap())
    });
    g.finish();
}

fn image_points(c: &mut Criterion) {
    let gamma = 0.9;
    let ron = ron(gamma);
    let cubic = Cubic::new(gamma).unwrap();
    let a = analyse(&ron).unwrap();
    let phi = 0.3;
    let mut g = c.benchmark_group("image_point");
    g.bench_function("generic_ron", |b| {
        b.iter(|| image_point(&ron, &a, black_box(phi)).unwrap())
    });
    g.bench_function("generic_cubic_type", |b| {
        b.iter(|| image_point(&cubic, &a, black_box(phi)).unwrap())
    });
    g.bench_function("closed_form", |b| {
        b.iter(|| segflux_cubic::image_point(gamma, black_box(phi)).unwrap())
    });
    g.finish();
}

fn homogeneous(c: &mut Criterion) {
    let gamma = 0.9;
    let ron = ron(gamma);
    let cubic = Cubic::new(gamma).unwrap();
    let a = analyse(&ron).unwrap();
    let mut g = c.benchmark_group("solve_homogeneous");
    for (regime, phi0) in [("three-shock", 0.08), ("semi-shock", 0.5), ("fan", 0.8)] {
        g.bench_with_input(BenchmarkId::new("generic_ron", regime), &phi0, |b, &p| {
            b.iter(|| solve_homogeneous(&ron, &a, black_box(p), 0.5).unwrap())
        });
        g.bench_with_input(
            BenchmarkId::new("generic_cubic_type", regime),
            &phi0,
            |b, &p| b.iter(|| solve_homogeneous(&cubic, &a, black_box(p), 0.5).unwrap()),
        );
        g.bench_with_input(BenchmarkId::new("closed_form", regime), &phi0, |b, &p| {
            b.iter(|| segflux_cubic::solve_homogeneous(gamma, black_box(p), 0.5).unwrap())
        });
    }
    g.finish();
}

fn graded(c: &mut Criterion) {
    let mut g = c.benchmark_group("solve_graded");
    for (regime, gamma, psi_a) in [
        ("convex", 0.35, 0.5),
        ("non-convex", 0.65, 0.5),
        ("non-convex-semi-shock", 0.9, 0.5),
        ("non-convex-pinched", 0.9, 0.03),
    ] {
        let ron = ron(gamma);
        let cubic = Cubic::new(gamma).unwrap();
        let a = analyse(&ron).unwrap();
        g.bench_function(BenchmarkId::new("generic_ron", regime), |b| {
            b.iter(|| solve_graded(&ron, &a, black_box(psi_a), 0.5).unwrap())
        });
        g.bench_function(BenchmarkId::new("generic_cubic_type", regime), |b| {
            b.iter(|| solve_graded(&cubic, &a, black_box(psi_a), 0.5).unwrap())
        });
        g.bench_function(BenchmarkId::new("closed_form", regime), |b| {
            b.iter(|| segflux_cubic::solve_graded(gamma, black_box(psi_a), 0.5).unwrap())
        });
    }
    g.finish();
}

/// phi_at over a 1000 x 1000 grid of the graded regime (c) solution (gamma = 0.9), through
/// one profile per column: generic solution with the RON flux vs closed-form solution with
/// the `Cubic` flux.
fn field(c: &mut Criterion) {
    let gamma = 0.9;
    let ron = ron(gamma);
    let cubic = Cubic::new(gamma).unwrap();
    let a = analyse(&ron).unwrap();
    let gs = solve_graded(&ron, &a, 0.5, 0.5).unwrap();
    let cs = segflux_cubic::solve_graded(gamma, 0.5, 0.5).unwrap();
    let n = 1000;
    let xi_end = 1.2 * gs.f.xi;
    fn grid<S: Field, F: Flux>(s: &S, f: &F, n: usize, xi_end: f64) -> f64 {
        let mut sum = 0.0;
        for i in 0..n {
            let xi = xi_end * i as f64 / n as f64;
            let p = s.profile_at(f, xi).unwrap();
            for j in 0..n {
                sum += s.phi_in_profile(f, &p, j as f64 / (n - 1) as f64).unwrap();
            }
        }
        sum
    }
    // Straight waves only: the homogeneous three-shock solution (constant states).
    let hs = solve_homogeneous(&ron, &a, 0.08, 0.5).unwrap();
    let hc = segflux_cubic::solve_homogeneous(gamma, 0.08, 0.5).unwrap();
    let mut g = c.benchmark_group("phi_at_1000x1000");
    g.sample_size(10);
    g.bench_function("three_shock_generic_ron", |b| {
        b.iter(|| grid(&hs, &ron, n, black_box(1.2 * hs.xi_f)))
    });
    g.bench_function("three_shock_closed_form_cubic_type", |b| {
        b.iter(|| grid(&hc, &cubic, n, black_box(1.2 * hc.xi_f)))
    });
    g.bench_function("graded_c_generic_ron", |b| {
        b.iter(|| grid(&gs, &ron, n, black_box(xi_end)))
    });
    g.bench_function("graded_c_closed_form_cubic_type", |b| {
        b.iter(|| grid(&cs, &cubic, n, black_box(xi_end)))
    });
    g.finish();
}

/// The segregation distance xi_F over 10^4 inflow concentrations, as for figure 9.
fn sweep(c: &mut Criterion) {
    let gamma = 0.9;
    let ron = ron(gamma);
    let a = analyse(&ron).unwrap();
    let phis: Vec<f64> = (1..=10_000).map(|i| i as f64 / 10_001.0).collect();
    let mut g = c.benchmark_group("xi_f_sweep_10k");
    g.sample_size(10);
    g.bench_function("generic_ron", |b| {
        b.iter(|| {
            phis.iter()
                .map(|&p| solve_homogeneous(&ron, &a, p, 0.5).unwrap().xi_f)
                .sum::<f64>()
        })
    });
    g.bench_function("closed_form", |b| {
        b.iter(|| {
            phis.iter()
                .map(|&p| {
                    segflux_cubic::solve_homogeneous(gamma, p, 0.5)
                        .unwrap()
                        .xi_f
                })
                .sum::<f64>()
        })
    });
    g.finish();
}

/// `segflux fit`'s workload: a 2-parameter fit (gamma, S_r) of the cubic to 5 profiles of
/// 50 points with the exact model; and (S_r, D_r) with the FV model and diffusion at 400
/// cells (3 profiles of 20 bins). Data: the models themselves at gamma = 0.65, S_r = 0.5,
/// psi_A = 0.5 (D_r = 0.02 for FV), with seeded noise of sigma = 0.02.
fn fit(c: &mut Criterion) {
    use segflux_fit::testing::{synthetic, values, Layout};
    use segflux_fit::{Fit, InflowKind, ModelKind, Problem};
    let family = || segflux_generic::FluxFamily::load("cubic").expect("built-in cubic");
    let mut g = c.benchmark_group("fit");
    let exact = Problem::new(family(), InflowKind::Graded, None, ModelKind::Exact);
    let truth = values(&[("gamma", 0.65), ("sr", 0.5), ("dr", 0.0), ("psi_a", 0.5)]);
    let layout = Layout {
        stations: vec![0.5, 1.0, 1.5, 2.0, 2.5],
        bins: 50,
        points: true,
        sigma: 0.02,
    };
    let data = synthetic(&exact, &truth, &layout, 1.0, 1).expect("synthetic data");
    let start = values(&[("gamma", 0.5), ("sr", 1.0), ("dr", 0.0), ("psi_a", 0.5)]);
    let free = ["gamma".to_string(), "sr".to_string()];
    // A new problem per iteration: its cache of family members starts empty, as in one
    // `segflux fit` run.
    let cubic = family();
    let fresh = || Problem::new(cubic.clone(), InflowKind::Graded, None, ModelKind::Exact);
    g.bench_function("exact_cubic_2_parameters_5x50_points", |b| {
        b.iter(|| {
            let exact = fresh();
            let mut f = Fit::new(&exact, black_box(&data), start.clone(), &free).expect("fit");
            f.intervals = false;
            f.run().expect("fit runs").chi2
        })
    });
    g.bench_function("exact_cubic_2_parameters_5x50_points_with_intervals", |b| {
        b.iter(|| {
            let exact = fresh();
            let f = Fit::new(&exact, black_box(&data), start.clone(), &free).expect("fit");
            f.run().expect("fit runs").chi2
        })
    });
    g.sample_size(10);
    let truth = values(&[("gamma", 0.65), ("sr", 0.5), ("dr", 0.02), ("psi_a", 0.5)]);
    let layout = Layout {
        stations: vec![0.5, 1.0, 1.5],
        bins: 20,
        points: false,
        sigma: 0.02,
    };
    let fv = Problem::new(
        family(),
        InflowKind::Graded,
        None,
        ModelKind::Fv { cells: 400 },
    );
    let data = synthetic(&fv, &truth, &layout, 1.0, 1).expect("synthetic data");
    let start = values(&[("gamma", 0.65), ("sr", 0.8), ("dr", 0.05), ("psi_a", 0.5)]);
    let free = ["sr".to_string(), "dr".to_string()];
    g.bench_function("fv_400_cells_sr_dr_3x20_bins", |b| {
        b.iter(|| {
            let problem = Problem::new(
                family(),
                InflowKind::Graded,
                None,
                ModelKind::Fv { cells: 400 },
            );
            let mut f = Fit::new(&problem, black_box(&data), start.clone(), &free).expect("fit");
            f.intervals = false;
            f.run().expect("fit runs").chi2
        })
    });
    g.finish();
}

/// Front tracking (segflux-track): the graded problem with gamma = 0.9 to xi_F at
/// delta = 1/1024, the two-inflection family with a three-layer inflow, and interactions per
/// second (criterion's throughput in elements = interactions of the run).
fn track(c: &mut Criterion) {
    use segflux_fv::{Inflow, Layer};
    let mut g = c.benchmark_group("track");
    let cubic = ron(0.9);
    let a = analyse(&cubic).unwrap();
    let sr = 0.5;
    let xi_f = solve_graded(&cubic, &a, 0.5, sr).unwrap().f.xi;
    let graded = Inflow::Graded { psi_a: 0.5 };
    let delta = 1.0 / 1024.0;
    let n = segflux_track::solve(&cubic, sr, &graded, delta, xi_f)
        .unwrap()
        .interactions;
    g.throughput(criterion::Throughput::Elements(n as u64));
    g.bench_function("graded gamma=0.9 to xi_F, delta=1/1024", |b| {
        b.iter(|| {
            segflux_track::solve(&cubic, black_box(sr), &graded, black_box(delta), xi_f).unwrap()
        })
    });
    let two = load_flux("two-inflection", &[]).unwrap();
    let layers = Inflow::Layers(vec![
        Layer { top: 0.3, phi: 0.8 },
        Layer { top: 0.6, phi: 0.1 },
        Layer { top: 1.0, phi: 0.5 },
    ]);
    let xi_end = 3.0;
    let n = segflux_track::solve(&two, 1.0, &layers, delta, xi_end)
        .unwrap()
        .interactions;
    g.throughput(criterion::Throughput::Elements(n as u64));
    g.bench_function("two-inflection, three layers, to xi=3, delta=1/1024", |b| {
        b.iter(|| {
            segflux_track::solve(&two, black_box(1.0), &layers, black_box(delta), xi_end).unwrap()
        })
    });
    g.finish();
}

criterion_group!(
    benches,
    flux_evaluation,
    flux_analysis,
    image_points,
    homogeneous,
    graded,
    field,
    sweep,
    fit,
    track
);
criterion_main!(benches);
