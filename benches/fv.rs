//! Criterion benchmarks of the finite-volume solver: cell updates per second, first and
//! second order, 10^3 and 10^4 cells, cubic flux gamma = 0.9 (non-convex), graded inflow.
//!
//! Run with `cargo bench -p segflux-fv --bench fv`.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use segflux_fv::{Config, Diffusivity, Grid, Inflow, Order, Solver};

/// Steps per measured iteration: enough that the per-call overhead is negligible.
const STEPS: usize = 20;

fn bench(c: &mut Criterion) {
    let flux = segflux_generic::load_flux("cubic", &["gamma=0.9".to_string()]).unwrap();
    let mut group = c.benchmark_group("fv");
    for &(order, label) in &[(Order::First, "first"), (Order::Second, "second")] {
        for &(dr, dlabel) in &[(0.0, "D0"), (0.05, "D0.05")] {
            for &cells in &[1_000usize, 10_000] {
                let cfg = Config::new(0.5)
                    .order(order)
                    .diffusivity(Diffusivity::constant(dr).unwrap());
                let inflow = Inflow::Graded { psi_a: 0.5 };
                let solver =
                    Solver::new(&flux, Grid::uniform(cells).unwrap(), &inflow, cfg).unwrap();
                let dxi = solver.step_size();
                group.throughput(Throughput::Elements((cells * STEPS) as u64));
                group.bench_function(format!("{label}/{dlabel}/{cells}"), |b| {
                    b.iter_batched_ref(
                        || {
                            let cfg = Config::new(0.5)
                                .order(order)
                                .diffusivity(Diffusivity::constant(dr).unwrap());
                            Solver::new(&flux, Grid::uniform(cells).unwrap(), &inflow, cfg).unwrap()
                        },
                        |s| {
                            s.advance_to(black_box(dxi * STEPS as f64), &mut |_| {})
                                .unwrap();
                        },
                        criterion::BatchSize::LargeInput,
                    )
                });
            }
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
