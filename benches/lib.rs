//! Criterion benchmarks: generic vs closed form on identical inputs. See benches/README.md.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use segflux_generic::{load_flux, Flux};

/// F, F', F'' of the cubic (3.4) from a RON formula (compiled tape) against a hand-written
/// closure of the same cubic.
fn flux_evaluation(c: &mut Criterion) {
    let gamma = 0.9;
    let ron = load_flux("cubic", &[format!("gamma={gamma}")]).expect("built-in cubic");
    let a = ron.scale();
    let hand = move |p: f64| {
        let f = a * p * (1.0 - p) * (1.0 - gamma * p);
        let d1 = a * (1.0 - 2.0 * (1.0 + gamma) * p + 3.0 * gamma * p * p);
        let d2 = a * (-2.0 * (1.0 + gamma) + 6.0 * gamma * p);
        [f, d1, d2]
    };
    let phis: Vec<f64> = (0..1000).map(|i| (i as f64 + 0.5) / 1000.0).collect();
    let mut g = c.benchmark_group("flux_eval_f_df_d2f");
    g.bench_function("ron_tape", |b| {
        b.iter(|| {
            let mut s = 0.0;
            for &p in black_box(&phis) {
                let [f, d1, d2] = ron.eval2(p);
                s += f + d1 + d2;
            }
            s
        })
    });
    g.bench_function("hand_closure", |b| {
        b.iter(|| {
            let mut s = 0.0;
            for &p in black_box(&phis) {
                let [f, d1, d2] = hand(black_box(p));
                s += f + d1 + d2;
            }
            s
        })
    });
    g.finish();
}

criterion_group!(benches, flux_evaluation);
criterion_main!(benches);
