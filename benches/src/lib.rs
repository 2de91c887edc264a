//! The benchmarks of segflux (criterion): `cargo bench -p segflux-benches --bench lib`
//! (the generic engine against the cubic closed forms, the expression engine, tracking and
//! fits), `--bench fv` (finite volumes), `--bench march` (mixtures) and `--bench harden`
//! (the flux checks). The figures and how they were measured are in `benches/README.md`.
