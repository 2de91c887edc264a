//! The flux analysis on arbitrary formulas: no panic, and on success finite key points
//! inside [0, 1] with F(phi_max) the largest value on a dense grid.
#![no_main]

use libfuzzer_sys::fuzz_target;
use segflux_generic::family::{FamilySpec, FluxFamily};
use segflux_generic::{analyse, Flux};

fuzz_target!(|data: &[u8]| {
    let Ok(src) = std::str::from_utf8(data) else {
        return;
    };
    let spec = FamilySpec {
        name: "fuzz".into(),
        formula: src.into(),
        parameters: Default::default(),
        normalise: true,
        citation: None,
        description: None,
    };
    let Ok(family) = FluxFamily::from_spec(spec) else {
        return;
    };
    let Ok(flux) = family.instantiate(&[]) else {
        return;
    };
    let Ok(a) = analyse(&flux) else {
        return;
    };
    // The scale is positive; it may be infinite (or 0) only where the factor is beyond the
    // f64 range (a formula of size 1e-320), and then log10_scale is finite (family.rs).
    assert!(a.scale > 0.0, "{src}: scale {}", a.scale);
    let log10 = flux.log10_scale();
    assert!(log10.is_finite(), "{src}: log10_scale {log10}");
    if !a.scale.is_finite() {
        assert!(log10.abs() > 300.0, "{src}: scale {} with log10_scale {log10}", a.scale);
    }
    assert!((0.0..=1.0).contains(&a.phi_max), "{src}: phi_max {}", a.phi_max);
    for x in a.inflections.iter().chain(a.phi_c.iter()).chain(a.phi_d.iter()) {
        assert!((0.0..=1.0).contains(x), "{src}: {x}");
    }
    let n = 4096;
    let dense = (0..=n)
        .map(|i| flux.f(i as f64 / n as f64))
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(
        flux.f(a.phi_max) >= dense * (1.0 - 1e-9),
        "{src}: F(phi_max) = {} below the dense maximum {dense}",
        flux.f(a.phi_max)
    );
});
