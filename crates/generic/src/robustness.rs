//! Deterministic fuzzing that stays in `cargo test`: a grammar-based formula fuzzer and an
//! arbitrary-bytes RON fuzzer. Every input must give a typed error or an analysis whose
//! numbers are finite, inside [0, 1] where they are concentrations, and whose phi_max is
//! the maximum of a dense, independent search.

use crate::family::{FamilySpec, FluxFamily};
use crate::flux::Flux;

/// xorshift64*: a fixed, dependency-free stream, so every run tries the same inputs.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A random number literal: ordinary, tiny, huge, integer or with an exponent.
fn number(r: &mut Rng) -> String {
    match r.below(6) {
        0 => format!("{}", r.below(10)),
        1 => format!("{:.3}", r.unit() * 4.0),
        2 => format!("{:e}", r.unit() * 10f64.powi(r.below(40) as i32 - 20)),
        3 => "0.5".into(),
        4 => format!("1e{}", r.below(640) as i64 - 320),
        _ => format!("{}", r.below(300)),
    }
}

/// A random expression in `phi` from the formula grammar, at most `depth` deep.
fn expr(r: &mut Rng, depth: u32) -> String {
    if depth == 0 || r.below(4) == 0 {
        return match r.below(3) {
            0 => number(r),
            1 => "phi".into(),
            _ => ["pi", "e", "(1 - phi)", "phi^2"][r.below(4) as usize].into(),
        };
    }
    let a = expr(r, depth - 1);
    match r.below(9) {
        0 => format!("{a} + {}", expr(r, depth - 1)),
        1 => format!("{a} - {}", expr(r, depth - 1)),
        2 => format!("{a} * {}", expr(r, depth - 1)),
        3 => format!("{a} / ({})", expr(r, depth - 1)),
        4 => format!(
            "({a})^{}",
            ["2", "3", "0.5", "-1", "phi", "1.5"][r.below(6) as usize]
        ),
        5 => format!("-({a})"),
        6 => {
            let f = [
                "ln", "exp", "sqrt", "sin", "cos", "tanh", "abs", "sign", "log",
            ];
            format!("{}({a})", f[r.below(f.len() as u64) as usize])
        }
        7 => format!("pow({a}, {})", expr(r, depth - 1)),
        _ => format!("({a})"),
    }
}

/// A candidate flux: often phi (1 - phi) times a positive factor (valid, with features),
/// sometimes an arbitrary formula (mostly invalid).
fn flux_formula(r: &mut Rng) -> String {
    match r.below(4) {
        0 => expr(r, 4),
        1 => format!("phi * (1 - phi) * exp({})", expr(r, 3)),
        2 => format!("phi * (1 - phi) * (1 + 0.9 * tanh({}))", expr(r, 3)),
        _ => format!(
            "phi * (1 - phi) * (1 + {:.3} / (1 + {} * (phi - {:.4})^2))",
            r.unit() * 3.0,
            number(r),
            r.unit()
        ),
    }
}

fn spec(formula: String) -> FamilySpec {
    FamilySpec {
        name: "fuzz".into(),
        formula,
        parameters: Default::default(),
        normalise: true,
        citation: None,
        description: None,
    }
}

/// Dense-search points for the independent check of phi_max.
const DENSE: usize = 4000;
/// F(phi_max) may fall short of the dense maximum by rounding only: ~100 ulps.
const DENSE_RTOL: f64 = 1e-13;

/// Check one formula; returns whether it was accepted.
fn check_formula(formula: &str) -> bool {
    let Ok(family) = FluxFamily::from_spec(spec(formula.to_string())) else {
        return false;
    };
    let _ = family.formulas();
    let flux = match family.instantiate(&[]) {
        Ok(f) => f,
        Err(e) => {
            assert!(!e.to_string().is_empty());
            return false;
        }
    };
    let a = match crate::analyse(&flux) {
        Ok(a) => a,
        Err(e) => {
            assert!(!e.to_string().is_empty());
            return false;
        }
    };
    assert!(
        (0.0..=1.0).contains(&a.phi_max),
        "{formula}: phi_max {}",
        a.phi_max
    );
    assert!(
        a.f_max.is_finite() && a.f_max > 0.0,
        "{formula}: f_max {}",
        a.f_max
    );
    assert!(
        a.scale.is_finite() || flux.log10_scale().is_finite(),
        "{formula}: scale {}",
        a.scale
    );
    for w in a.inflections.windows(2) {
        assert!(w[0] < w[1], "{formula}: inflections {:?}", a.inflections);
    }
    for x in a.inflections.iter().chain(&a.phi_c).chain(&a.phi_d) {
        assert!((0.0..=1.0).contains(x), "{formula}: {x} outside [0, 1]");
    }
    let dense = (0..=DENSE)
        .map(|i| flux.f(i as f64 / DENSE as f64))
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(
        a.f_max >= dense * (1.0 - DENSE_RTOL),
        "{formula}: F(phi_max = {}) = {} below the dense maximum {dense}",
        a.phi_max,
        a.f_max
    );
    true
}

#[test]
fn grammar_fuzzed_formulas_give_typed_errors_or_sound_analyses() {
    let mut r = Rng(0x0005_e9f1_0000_0015);
    let mut accepted = 0;
    let cases = 2000;
    for _ in 0..cases {
        let f = flux_formula(&mut r);
        let ok = std::panic::catch_unwind(|| check_formula(&f))
            .unwrap_or_else(|_| panic!("panic on formula {f:?}"));
        accepted += ok as usize;
    }
    // The generator must exercise the analysis, not only the error paths.
    assert!(accepted > cases / 10, "only {accepted} of {cases} accepted");
}

#[test]
fn arbitrary_ron_bytes_give_typed_errors() {
    let seeds: Vec<&[u8]> = crate::family::BUILTIN
        .iter()
        .map(|(_, t)| t.as_bytes())
        .collect();
    let mut r = Rng(0xdead_beef_cafe_f00d);
    for case in 0..3000 {
        let mut bytes: Vec<u8> = if case % 5 == 0 {
            (0..r.below(200)).map(|_| r.below(256) as u8).collect()
        } else {
            seeds[r.below(seeds.len() as u64) as usize].to_vec()
        };
        for _ in 0..=r.below(8) {
            if bytes.is_empty() {
                break;
            }
            let i = r.below(bytes.len() as u64) as usize;
            match r.below(4) {
                0 => bytes[i] = r.below(256) as u8,
                1 => bytes.truncate(i),
                2 => bytes.insert(i, b"(),:\"{}[]-e0.9phi"[r.below(17) as usize]),
                _ => {
                    // Duplicate a span (duplicate keys, repeated fields).
                    let j = (i + r.below(40) as usize).min(bytes.len());
                    let span = bytes[i..j].to_vec();
                    bytes.splice(i..i, span);
                }
            }
        }
        let text = String::from_utf8_lossy(&bytes).into_owned();
        let result = std::panic::catch_unwind(|| {
            if let Ok(f) = FluxFamily::from_ron(&text, "fuzz") {
                let _ = f.formulas();
                if let Ok(flux) = f.instantiate(&[]) {
                    let _ = crate::analyse(&flux);
                }
            }
        });
        assert!(result.is_ok(), "panic on RON {text:?}");
    }
}
