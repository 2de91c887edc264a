//! The formula parser, differentiation, printing and compilation on arbitrary text: no
//! panic, errors typed, printed formulas parse back to the same value.
#![no_main]

use libfuzzer_sys::fuzz_target;
use segflux_generic::expr::{parse, Tape, TaylorTape, MAX_DERIVATIVE_NODES};

fuzz_target!(|data: &[u8]| {
    let Ok(src) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(e) = parse(src, &["phi", "gamma"]) else {
        return;
    };
    let e = e.substitute(&[("gamma", 0.5)]);
    let text = e.to_string();
    let back = parse(&text, &["phi"]).expect("printed formulas parse");
    for x in [0.0, 0.25, 0.5, 1.0] {
        let (a, b) = (e.eval(&[("phi", x)]), back.eval(&[("phi", x)]));
        assert!(a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()), "{text}: {a} vs {b}");
    }
    let d = e.diff_capped("phi", MAX_DERIVATIVE_NODES);
    let tape = Tape::compile(std::slice::from_ref(&e), "phi").expect("no free identifiers");
    let taylor = TaylorTape::compile(&e, "phi").expect("no free identifiers");
    for x in [0.1, 0.7] {
        let v = tape.eval1(x);
        let j = taylor.eval(x);
        let t = e.eval(&[("phi", x)]);
        if t.is_finite() && v.is_finite() && j[0].is_finite() {
            let tol = 1e-9 * (1.0 + t.abs());
            assert!((v - t).abs() <= tol || (j[0] - t).abs() <= tol, "{text} at {x}");
        }
        if let Some(d) = &d {
            let _ = d.eval(&[("phi", x)]);
        }
    }
});
