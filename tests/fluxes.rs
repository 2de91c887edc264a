//! Every file in `fluxes/` loads, validates and is analysed; the built-ins are embedded.

use segflux_generic::{analyse, FluxFamily};

#[test]
fn every_flux_file_loads_and_is_analysed() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/fluxes");
    let mut count = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("ron") {
            continue;
        }
        let family = FluxFamily::load(path.to_str().unwrap()).unwrap();
        assert!(family.spec().citation.is_some(), "{path:?} has a citation");
        let flux = family.instantiate(&[]).unwrap();
        let a = analyse(&flux).unwrap();
        // Every built-in is normalised: max F = 1/4 to rounding.
        approx::assert_relative_eq!(a.f_max, 0.25, max_relative = 1e-13);
        // Skewed to low phi (or symmetric, for the quadratic).
        assert!(a.phi_max <= 0.5 + 1e-12, "{path:?}: phi_max {}", a.phi_max);
        count += 1;
    }
    assert_eq!(
        count,
        segflux_generic::family::BUILTIN.len(),
        "one file per built-in"
    );
}

#[test]
fn builtins_are_the_files() {
    for (name, text) in segflux_generic::family::BUILTIN {
        let path = format!("{}/fluxes/{name}.ron", env!("CARGO_MANIFEST_DIR"));
        assert_eq!(std::fs::read_to_string(path).unwrap(), *text);
    }
}
