//! The verification of the generic engine against every cubic closed form, as CI runs it.

#[test]
fn generic_engine_reproduces_every_cubic_closed_form() {
    let report = segflux_verify::run(&segflux_verify::Grid::ci());
    println!("{}", report.table());
    assert!(report.passed(), "verification failed:\n{}", report.table());
}
