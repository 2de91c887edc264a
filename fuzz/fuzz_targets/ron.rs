//! The RON family loader on arbitrary bytes: no panic, a typed error or a family whose
//! instantiation either fails with a typed error or validates.
#![no_main]

use libfuzzer_sys::fuzz_target;
use segflux_generic::FluxFamily;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(family) = FluxFamily::from_ron(text, "fuzz") {
        let _ = family.formulas();
        let _ = family.instantiate(&[]);
    }
});
