//! Criterion benchmarks of the mixture march: cell-species-steps per second for the ternary
//! mixture with constant additive rates (the exact-solution case), first and second order,
//! 1000 cells, homogeneous inflow (0.3, 0.3, 0.4), S_r = 1; and the same mixture with the
//! asymmetric law g = 1 - gamma phi_s on every pair (one-variable compiled tapes).
//!
//! Run with `cargo bench -p segflux-mix --bench march`. Each measured iteration marches a
//! fresh solver over the same stretch of xi, a fixed number of steps (counted once before
//! the measurement), so the throughput is cells x species x steps per iteration.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use segflux_mix::{Grid, MixConfig, MixInflow, MixSolver, Mixture, Order};

/// The stretch of xi marched per iteration: a few hundred steps at 1000 cells.
const XI: f64 = 0.05;
const CELLS: usize = 1000;

fn mixtures() -> Vec<(&'static str, Mixture)> {
    let linear = Mixture::from_pairs(
        "ternary-linear",
        &["fine", "medium", "coarse"],
        &[
            ("medium", "fine", 1.0, "1"),
            ("coarse", "fine", 2.5, "1"),
            ("coarse", "medium", 1.5, "1"),
        ],
        &[],
    )
    .unwrap();
    let asymmetric = Mixture::from_pairs(
        "ternary-asymmetric",
        &["fine", "medium", "coarse"],
        &[
            ("medium", "fine", 1.0, "1 - gamma * phi_s"),
            ("coarse", "fine", 2.0, "1 - gamma * phi_s"),
            ("coarse", "medium", 1.0, "1 - gamma * phi_s"),
        ],
        &[("gamma", 0.5)],
    )
    .unwrap();
    vec![("constant", linear), ("asymmetric", asymmetric)]
}

fn bench(c: &mut Criterion) {
    let inflow = MixInflow::Uniform(vec![0.3, 0.3, 0.4]);
    let mut group = c.benchmark_group("mix");
    group.sample_size(20);
    for (label, mix) in mixtures() {
        for (order, olabel) in [(Order::First, "first"), (Order::Second, "second")] {
            let make = || {
                MixSolver::new(
                    &mix,
                    Grid::uniform(CELLS).unwrap(),
                    &inflow,
                    MixConfig::new(1.0).order(order),
                )
                .unwrap()
            };
            let mut probe = make();
            probe.advance_to(XI, &mut |_| {}).unwrap();
            let steps = probe.stats().steps;
            group.throughput(Throughput::Elements((CELLS * 3 * steps) as u64));
            group.bench_function(
                format!("{label}/{olabel}/{CELLS} cells/{steps} steps"),
                |b| {
                    b.iter_batched_ref(
                        make,
                        |s| s.advance_to(black_box(XI), &mut |_| {}).unwrap(),
                        BatchSize::LargeInput,
                    )
                },
            );
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
