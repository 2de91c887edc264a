//! Criterion benchmarks of the mixture march (filled in with the solver).
fn main() {}
