//! Criterion benchmarks of the trust machinery: loading a flux (parse, symbolic derivatives,
//! tapes, the interval proofs of validity, the maximum and the inflections) for the cubic and
//! for the narrow features of the robustness review, and printing the collected
//! derivatives.
//!
//! Run with `cargo bench -p segflux-generic --bench harden`.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use segflux_generic::{load_flux, FluxFamily};

/// The fluxes timed: the paper's cubic and three narrow or steep features.
const FLUXES: [(&str, &str); 4] = [
    ("cubic", "phi*(1-phi)*(1-0.9*phi)"),
    ("bump_1e-6", "phi*(1-phi)*(1+1/(1+1e12*(phi-0.3001)^2))"),
    ("gauss_0.002", "phi*(1-phi)*(1+exp(-((phi-0.3)/0.002)^2))"),
    ("exp_-300", "phi*(1-phi)*exp(-300*phi)"),
];

fn ron_file(name: &str, formula: &str) -> String {
    let dir = std::env::temp_dir().join(format!("segflux-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(format!("{name}.ron"));
    std::fs::write(&p, format!("(name: \"{name}\", formula: \"{formula}\")")).unwrap();
    p.to_str().unwrap().to_string()
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("harden");
    for (name, formula) in FLUXES {
        let path = ron_file(name, formula);
        g.bench_function(format!("load_and_prove/{name}"), |b| {
            b.iter(|| load_flux(black_box(&path), &[]).unwrap())
        });
    }
    let quartic = FluxFamily::load("quartic").unwrap();
    g.bench_function("printed_derivatives/quartic", |b| {
        b.iter(|| black_box(&quartic).formulas())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
