use super::tape::{compile_regs, Prog};
use super::*;
use approx::{assert_abs_diff_eq, assert_relative_eq};
use proptest::prelude::*;

fn p(src: &str, known: &[&str]) -> Expr {
    parse(src, known).unwrap_or_else(|e| panic!("{src}: {e}"))
}

fn perr(src: &str, known: &[&str]) -> ParseError {
    match parse(src, known) {
        Ok(e) => panic!("{src:?} parsed as {e}"),
        Err(e) => e,
    }
}

const KNOWN: &[&str] = &["phi", "gamma", "a", "b", "k", "x"];

// ------------------------------------------------------------------ parsing

#[test]
fn parses_numbers_and_precedence() {
    let v = |s: &str| p(s, &["x"]).eval(&[("x", 3.0)]);
    assert_relative_eq!(v("2"), 2.0);
    assert_relative_eq!(v(".5"), 0.5);
    assert_relative_eq!(v("1e-3"), 1e-3);
    assert_relative_eq!(v("2.5E2"), 250.0);
    assert_relative_eq!(v("1 + 2 * 3"), 7.0);
    assert_relative_eq!(v("2 ^ 3 ^ 2"), 512.0);
    assert_relative_eq!(v("-x^2"), -9.0);
    assert_relative_eq!(v("(-x)^2"), 9.0);
    assert_relative_eq!(v("2^-1"), 0.5);
    assert_relative_eq!(v("-2^-x"), -0.125);
    assert_relative_eq!(v("8 / 2 / 2"), 2.0);
    assert_relative_eq!(v("10 - 3 - 2"), 5.0);
    assert_relative_eq!(v("+x * -x"), -9.0);
    assert_relative_eq!(v("pow(x, 2) + log(e) + ln(1)"), 10.0);
    assert_relative_eq!(v("cos(pi)"), -1.0);
    assert_relative_eq!(v("sign(-x) * abs(-x)"), -3.0);
    assert_relative_eq!(v("sqrt(x*x) + exp(0) + tanh(0) + sin(0)"), 4.0);
    assert_relative_eq!(v("  x\t*\n2  "), 6.0);
}

#[test]
fn known_names_shadow_constants() {
    let e = p("e * 2", &["e"]);
    assert_relative_eq!(e.eval(&[("e", 1.0)]), 2.0);
    assert!(e.identifiers().contains("e"));
    let c = p("e * pi", &["x"]);
    assert!(c.identifiers().is_empty());
}

#[test]
fn parse_error_unexpected_end() {
    let e = perr("phi * (1 - ", KNOWN);
    assert_eq!(e.column, 12);
    assert!(
        e.message.contains("unexpected end of formula"),
        "{}",
        e.message
    );
    assert!(
        e.message.contains("expected an expression"),
        "{}",
        e.message
    );
}

#[test]
fn parse_error_double_star() {
    let e = perr("phi ** 2", KNOWN);
    assert_eq!(e.column, 6);
    assert!(e.message.contains("unexpected `*`"), "{}", e.message);
    assert!(
        e.message.contains("expected an expression"),
        "{}",
        e.message
    );
}

#[test]
fn parse_error_unbalanced_paren() {
    let e = perr("phi + 2)", KNOWN);
    assert_eq!(e.column, 8);
    assert!(e.message.contains("unexpected `)`"), "{}", e.message);
    let e = perr("(phi + 2", KNOWN);
    assert_eq!(e.column, 9);
    assert!(e.message.contains("expected `)`"), "{}", e.message);
}

#[test]
fn parse_error_unknown_function() {
    let e = perr("foo(phi)", KNOWN);
    assert_eq!(e.column, 1);
    assert!(
        e.message.contains("unknown function `foo`"),
        "{}",
        e.message
    );
    let e = perr("2 * pow(phi)", KNOWN);
    assert_eq!(e.column, 12);
    assert!(e.message.contains("expected `,`"), "{}", e.message);
    let e = perr("ln(phi, 2)", KNOWN);
    assert_eq!(e.column, 7);
    let e = perr("ln + 1", KNOWN);
    assert_eq!(e.column, 1);
    assert!(e.message.contains("followed by `(`"), "{}", e.message);
}

#[test]
fn parse_error_unknown_identifier() {
    let e = perr("gama*phi", &["phi", "gamma"]);
    assert_eq!(e.column, 1);
    assert_eq!(e.message, "unknown identifier `gama`; known: phi, gamma");
    assert_eq!(
        e.to_string(),
        "column 1: unknown identifier `gama`; known: phi, gamma"
    );
    let e = perr("phi * (1 - gama*phi)", &["phi", "gamma"]);
    assert_eq!(e.column, 12);
}

#[test]
fn parse_error_malformed_number() {
    let e = perr("1.2.3", KNOWN);
    assert_eq!(e.column, 1);
    assert!(
        e.message.contains("malformed number `1.2.3`"),
        "{}",
        e.message
    );
    let e = perr("phi * 2phi", KNOWN);
    assert_eq!(e.column, 7);
    assert!(e.message.contains("malformed number"), "{}", e.message);
}

#[test]
fn parse_error_empty_and_junk() {
    for src in ["", "   "] {
        let e = perr(src, KNOWN);
        assert_eq!(e.column, src.len() + 1);
        assert!(
            e.message.contains("expected an expression"),
            "{}",
            e.message
        );
    }
    let e = perr("phi # 2", KNOWN);
    assert_eq!(e.column, 5);
    assert!(
        e.message.contains("unexpected character `#`"),
        "{}",
        e.message
    );
    let e = perr("phi phi", KNOWN);
    assert_eq!(e.column, 5);
    // Columns count characters, not bytes.
    let e = perr("é", KNOWN);
    assert_eq!(e.column, 1);
    let e = perr("\"é\" + gama", KNOWN);
    assert_eq!(e.column, 1);
}

// ------------------------------------------------------------------ display

#[test]
fn display_is_readable() {
    let show = |s: &str| p(s, KNOWN).to_string();
    assert_eq!(
        show("phi * (1 - phi) * (1 - gamma * phi)"),
        "phi * (1 - phi) * (1 - gamma * phi)"
    );
    assert_eq!(show("phi*ln(1+k*(1-phi))"), "phi * ln(1 + k * (1 - phi))");
    assert_eq!(show("(a - b) - (a - b)"), "a - b - (a - b)");
    assert_eq!(show("a / (b * a)"), "a / (b * a)");
    assert_eq!(show("-a^2"), "-a^2");
    assert_eq!(show("(-a)^2"), "(-a)^2");
    assert_eq!(show("(a^b)^2"), "(a^b)^2");
    assert_eq!(show("a^b^2"), "a^b^2");
    assert_eq!(show("a^(b*2)"), "a^(b * 2)");
    assert_eq!(show("2^-1"), "2^-1");
    assert_eq!(show("-(-a)"), "-(-a)");
    assert_eq!(show("pi * e"), "pi * e");
    assert_eq!(show("pow(a, 0.5)"), "a^0.5");
    assert_eq!(show("1e-30 + 1e30"), "1e-30 + 1e30");
}

/// Sample expressions covering every construct.
const SAMPLES: &[&str] = &[
    "phi * (1 - phi)",
    "phi * (1 - phi) * (1 - gamma * phi)",
    "phi * (1 - phi) * (1 - a * phi)^2",
    "phi * ln(1 + k * (1 - phi))",
    "phi * (1 - phi) * (1 + a * phi + b * phi^2)",
    "phi^1.5 * (1 - phi)",
    "phi * exp(-k * phi) * (1 - phi)",
    "tanh(k * phi) * (1 - phi)",
    "sqrt(phi) * (1 - phi) / (1 + a * phi)",
    "abs(phi - 0.5) * phi * (1 - phi)",
    "pow(phi, a) * (1 - phi)",
    "pow(1 + phi, phi) - 1",
    "sin(pi * phi) * cos(a * phi) - -phi / --k",
    "a - (b - phi) - (phi - (a - b)) * 2^-phi",
    "sign(phi - 0.5) * phi^-2 / (phi / (a * b))",
    "1e-3 * phi / (1 + 2.5e7 * phi)",
];

const POLYNOMIAL_SAMPLES: &[&str] = &[
    "phi * (1 - phi)",
    "phi * (1 - phi) * (1 - gamma * phi)",
    "phi * (1 - phi) * (1 - a * phi)^2",
    "phi * (1 - phi) * (1 + a * phi + b * phi^2)",
];

fn vals(phi: f64, gamma: f64, a: f64, b: f64, k: f64) -> [(&'static str, f64); 5] {
    [("phi", phi), ("gamma", gamma), ("a", a), ("b", b), ("k", k)]
}

/// Proptest configuration that writes no regression files (the source tree is shared).
fn cfg(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

fn same(x: f64, y: f64) -> bool {
    x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan())
}

proptest! {
    #![proptest_config(cfg(128))]

    #[test]
    fn display_round_trips(phi in 0.05f64..0.95, gamma in -1.0f64..1.0, a in 0.1f64..2.0,
                           b in -1.0f64..1.0, k in 0.1f64..5.0) {
        let v = vals(phi, gamma, a, b, k);
        for src in SAMPLES {
            let e = p(src, KNOWN);
            for e in [e.clone(), e.simplify(), e.diff("phi"), e.diff("phi").diff("phi")] {
                let shown = e.to_string();
                let back = p(&shown, KNOWN);
                prop_assert!(same(e.eval(&v), back.eval(&v)), "{src} -> {shown}");
                prop_assert_eq!(back.to_string(), shown);
            }
        }
    }

    #[test]
    fn simplify_keeps_value(phi in 0.05f64..0.95, gamma in -1.0f64..1.0, a in 0.1f64..2.0,
                            b in -1.0f64..1.0, k in 0.1f64..5.0) {
        let v = vals(phi, gamma, a, b, k);
        for src in SAMPLES {
            let e = p(src, KNOWN);
            let (x, y) = (e.eval(&v), e.simplify().eval(&v));
            prop_assert!((x - y).abs() <= 1e-12 * (1.0 + x.abs()), "{src}: {x} vs {y}");
        }
    }
}

// ------------------------------------------------------------------ derivatives

/// Central differences of order 4 (error O(h^4)).
fn fd(f: &dyn Fn(f64) -> f64, x: f64, h: f64) -> f64 {
    (-f(x + 2.0 * h) + 8.0 * f(x + h) - 8.0 * f(x - h) + f(x - 2.0 * h)) / (12.0 * h)
}

/// Check e', e'', e''' against finite differences of e, e', e''.
fn check_derivatives(src: &str, v: &[(&str, f64)]) -> Result<(), TestCaseError> {
    let mut e = p(src, KNOWN);
    let phi = v[0].1;
    // abs/sign are not smooth at 0.5: keep away from the kink.
    if src.contains("0.5") && (phi - 0.5).abs() < 0.01 {
        return Ok(());
    }
    for order in 1..=3 {
        let de = e.diff("phi");
        let f = |x: f64| {
            let mut w = v.to_vec();
            w[0].1 = x;
            e.eval(&w)
        };
        let numeric = fd(&f, phi, 2e-3 * phi.min(1.0 - phi));
        let exact = de.eval(v);
        let tol = 1e-6 * (1.0 + exact.abs() + numeric.abs());
        prop_assert!(
            (numeric - exact).abs() <= tol,
            "{src}: order {order} at phi = {phi}: exact {exact} ({de}) vs fd {numeric}"
        );
        e = de;
    }
    Ok(())
}

proptest! {
    #![proptest_config(cfg(96))]

    #[test]
    fn derivatives_match_finite_differences(phi in 0.05f64..0.95, gamma in -1.0f64..1.0,
                                            a in 0.1f64..2.0, b in -1.0f64..1.0,
                                            k in 0.1f64..5.0) {
        let v = vals(phi, gamma, a, b, k);
        for src in SAMPLES {
            check_derivatives(src, &v)?;
        }
        // Each built-in function on its own.
        for src in ["ln(1 + phi)", "log(phi)", "exp(k*phi)", "sqrt(phi + a)", "sin(k*phi)",
                    "cos(k*phi)", "tanh(k*phi)", "abs(phi - 0.5)", "abs(0.5 - phi)^3",
                    "pow(phi, k)", "pow(k, phi)", "phi^phi", "phi^-2.5", "1 / phi",
                    "sign(phi - 0.5) * phi^2"] {
            check_derivatives(src, &v)?;
        }
    }
}

#[test]
fn derivative_of_kinked_function_sign() {
    let e = p("abs(phi - 0.5)", KNOWN);
    let d = e.diff("phi");
    assert_eq!(d.to_string(), "sign(phi - 0.5)");
    assert_relative_eq!(d.eval(&[("phi", 0.2)]), -1.0);
    assert_relative_eq!(d.eval(&[("phi", 0.7)]), 1.0);
    assert_abs_diff_eq!(d.eval(&[("phi", 0.5)]), 0.0);
    assert_eq!(d.diff("phi").to_string(), "0");
}

// ------------------------------------------------------------------ simplification

#[test]
fn simplified_derivatives_are_short() {
    let d = |s: &str| p(s, KNOWN).diff("phi").to_string();
    assert_eq!(d("phi*(1-phi)"), "1 - 2 * phi");
    assert_eq!(
        p("phi*(1-phi)", KNOWN).diff("phi").diff("phi").to_string(),
        "-2"
    );
    assert_eq!(d("phi^3"), "3 * phi^2");
    assert_eq!(d("ln(phi)"), "1 / phi");
    assert_eq!(d("k * phi^2 / 2"), "k * phi");
    assert_eq!(d("exp(-k * phi)"), "-k * exp(-k * phi)");
    assert_eq!(d("sqrt(phi)"), "0.5 / sqrt(phi)");
    assert_eq!(d("gamma"), "0");
    let cubic = p("phi*(1-phi)*(1-gamma*phi)", KNOWN);
    let d1 = cubic.diff("phi").to_string();
    let d2 = cubic.diff("phi").diff("phi").to_string();
    let d3 = cubic.diff("phi").diff("phi").diff("phi").to_string();
    assert!(d1.len() < 80, "{d1}");
    assert!(d2.len() < 120, "{d2}");
    assert!(d3.len() < 120, "{d3}");
    // With gamma substituted, F''' is the constant 6*gamma.
    let g = cubic.substitute(&[("gamma", 0.5)]);
    let g3 = g.diff("phi").diff("phi").diff("phi");
    assert_relative_eq!(
        g3.as_number().unwrap_or_else(|| panic!("{g3}")),
        3.0,
        epsilon = 1e-14
    );
}

#[test]
fn simplify_basic_rules() {
    let s = |src: &str| p(src, KNOWN).simplify().to_string();
    assert_eq!(s("x*0"), "0");
    assert_eq!(s("0*x"), "0");
    assert_eq!(s("0+x"), "x");
    assert_eq!(s("x+0"), "x");
    assert_eq!(s("1*x"), "x");
    assert_eq!(s("x/1"), "x");
    assert_eq!(s("x^1"), "x");
    assert_eq!(s("x^0"), "1");
    assert_eq!(s("-(-x)"), "x");
    assert_eq!(s("2*(3*x)"), "6 * x");
    assert_eq!(s("x + x"), "2 * x");
    assert_eq!(s("x - x"), "0");
    assert_eq!(s("x * x"), "x^2");
    assert_eq!(s("x * x / x"), "x");
    assert_eq!(s("(x^2)^3"), "x^6");
    assert_eq!(s("(a*x)^2"), "a^2 * x^2");
    assert_eq!(s("2 + 3 * 4 - 2^3"), "6");
    assert_eq!(s("-x + 1"), "1 - x");
    assert_eq!(s("a - (b - x)"), "a - b + x");
    assert_eq!(s("2*(a - x) + x"), "2 * a - x");
    assert_eq!(s("x / (2 * a)"), "0.5 * x / a");
    assert_eq!(s("-(a*b)"), "-a * b");
    assert_eq!(s("ln(exp(x))"), "x");
    assert_eq!(s("e^x"), "exp(x)");
    assert_eq!(s("sqrt(4) * x"), "2 * x");
    // Not valid for negative x, so must not fire:
    assert_eq!(s("(x^2)^0.5"), "(x^2)^0.5");
}

#[test]
fn substitute_replaces_and_simplifies() {
    let e = p("phi * (1 - phi) * (1 - gamma * phi)", KNOWN);
    let s = e.substitute(&[("gamma", 0.0)]);
    assert_eq!(s.to_string(), "phi * (1 - phi)");
    assert_eq!(s.identifiers().into_iter().collect::<Vec<_>>(), ["phi"]);
    assert_eq!(
        e.identifiers().into_iter().collect::<Vec<_>>(),
        ["gamma", "phi"]
    );
}

// ------------------------------------------------------------------ tapes

/// A bound on the rounding error scale of `e`: the tree evaluated with every subtraction
/// turned into addition of absolute values.
fn abs_scale(e: &Expr, v: &[(&str, f64)]) -> f64 {
    match &e.node {
        Node::Num(c) => c.abs(),
        Node::Var(_) => e.eval(v).abs(),
        Node::Neg(a) => abs_scale(a, v),
        Node::Bin(op, a, b) => {
            let (x, y) = (abs_scale(a, v), abs_scale(b, v));
            match op {
                BinOp::Add | BinOp::Sub => x + y,
                BinOp::Mul => x * y,
                _ => e.eval(v).abs().max(x / b.eval(v).abs()),
            }
        }
        Node::Call(..) => e.eval(v).abs(),
    }
}

fn check_tape(outputs: &[Expr], xs: &[f64], expect_poly: Option<bool>) {
    let tape = Tape::compile(outputs, "phi").unwrap();
    if let Some(poly) = expect_poly {
        assert_eq!(tape.is_polynomial(), poly, "{outputs:?}");
    }
    assert_eq!(tape.outputs(), outputs.len());
    let mut out = vec![0.0; outputs.len()];
    for &x in xs {
        tape.eval(x, &mut out);
        for (e, &got) in outputs.iter().zip(&out) {
            let v = [("phi", x)];
            let want = e.eval(&v);
            let scale = abs_scale(e, &v).max(want.abs());
            assert!(
                (got - want).abs() <= 1e-14 * scale,
                "{e} at {x}: tape {got} vs tree {want} (scale {scale})"
            );
        }
    }
}

proptest! {
    #![proptest_config(cfg(64))]

    #[test]
    fn tape_matches_tree(gamma in -1.0f64..1.0, a in 0.1f64..2.0, b in -1.0f64..1.0,
                         k in 0.1f64..5.0,
                         xs in proptest::collection::vec(0.0f64..1.0, 8)) {
        let params = [("gamma", gamma), ("a", a), ("b", b), ("k", k)];
        for src in SAMPLES {
            let f = p(src, KNOWN);
            let f1 = f.diff("phi");
            let f2 = f1.diff("phi");
            let outs: Vec<Expr> = [f, f1, f2].iter().map(|e| e.substitute(&params)).collect();
            let poly = POLYNOMIAL_SAMPLES.contains(src);
            check_tape(&outs, &xs, Some(poly));
            // More outputs than the packed layout holds: the general polynomial layout.
            let mut five = outs.clone();
            five.push(outs[0].clone() * outs[0].clone() * outs[1].clone());
            five.push(outs[1].clone());
            check_tape(&five, &xs, Some(poly));
            // The register back end on the same outputs (forced by an extra non-polynomial one).
            let mut mixed = outs.clone();
            mixed.push(p("ln(phi)", KNOWN));
            check_tape(&mixed, &xs, Some(false));
        }
    }
}

#[test]
fn tape_polynomial_keeps_exact_zeros() {
    let f = p("3 * phi * (1 - phi) * (1 - 0.9 * phi)", KNOWN);
    let tape = Tape::compile(
        &[f.clone(), f.diff("phi"), f.diff("phi").diff("phi")],
        "phi",
    )
    .unwrap();
    assert!(matches!(tape.prog, Prog::Packed(_)));
    let mut out = [0.0; 3];
    tape.eval(1.0, &mut out);
    assert_eq!(out[0].to_bits(), 0.0f64.to_bits());
    tape.eval(0.0, &mut out);
    assert_abs_diff_eq!(out[0], 0.0);
    assert_relative_eq!(out[1], 3.0, max_relative = 1e-15);
    assert_relative_eq!(out[2], -3.0 * 3.8, max_relative = 1e-15);
    assert_eq!(tape.outputs(), 3);
    assert_abs_diff_eq!(Tape::compile(&[f], "phi").unwrap().eval1(1.0), 0.0);
}

#[test]
fn tape_rejects_unsubstituted_identifiers() {
    let f = p("phi * (1 - gamma * phi) + k", KNOWN);
    let err = Tape::compile(&[f], "phi").unwrap_err();
    assert_eq!(
        err,
        TapeError::Unbound {
            var: "phi".into(),
            names: vec!["gamma".into(), "k".into()]
        }
    );
    assert!(err.to_string().contains("gamma, k"));
}

#[test]
fn tape_shares_subexpressions_and_handles_long_programs() {
    // A long non-polynomial chain exercises the Vec fallback.
    let mut src = String::from("phi");
    for i in 0..150 {
        src = format!("ln(2 + {src} * {i}.5)");
    }
    let e = p(&src, KNOWN);
    check_tape(&[e.clone(), e.diff("phi")], &[0.1, 0.5, 0.9], Some(false));
    let t = Tape::compile(&[e.clone(), e.clone()], "phi").unwrap();
    let Prog::Regs(r) = &t.prog else {
        panic!("expected the register back end")
    };
    let single = Tape::compile(&[e], "phi").unwrap();
    let Prog::Regs(r1) = &single.prog else {
        panic!("expected the register back end")
    };
    assert_eq!(r.ops.len(), r1.ops.len());
}

fn assert_send_sync<T: Send + Sync>() {}

#[test]
fn tape_is_send_sync() {
    assert_send_sync::<Tape>();
    assert_send_sync::<Expr>();
}

/// Timing check (not an assertion): `cargo test --release -p segflux-generic --lib
/// expr::tests::timing -- --ignored --nocapture`.
#[test]
#[ignore]
fn timing() {
    use std::hint::black_box;
    use std::time::Instant;
    let f = p("A*phi*(1-phi)*(1-0.9*phi)", &["A", "phi"]).substitute(&[("A", 2.0)]);
    let outs = [f.clone(), f.diff("phi"), f.diff("phi").diff("phi")];
    for o in &outs {
        println!("  {o}");
    }
    let tape = Tape::compile(&outs, "phi").unwrap();
    let regs = compile_regs(&outs, "phi");
    let n = 20_000_000;
    let xs: Vec<f64> = (0..1024).map(|i| i as f64 / 1024.0).collect();
    let time = |name: &str, g: &dyn Fn(f64, &mut [f64; 3])| {
        let mut out = [0.0; 3];
        let mut sum = 0.0;
        let t0 = Instant::now();
        for i in 0..n {
            g(black_box(xs[i & 1023]), &mut out);
            sum += out[0] + out[1] + out[2];
        }
        let dt = t0.elapsed().as_secs_f64() / n as f64 * 1e9;
        println!("{name}: {dt:.2} ns/eval (checksum {sum})");
    };
    let a = 2.0;
    time("hand closure", &|x, out| {
        out[0] = a * x * (1.0 - x) * (1.0 - 0.9 * x);
        out[1] = a * (1.0 - 3.8 * x + 2.7 * x * x);
        out[2] = a * (-3.8 + 5.4 * x);
    });
    time("tape (polynomial)", &|x, out| tape.eval(x, out));
    let rt = Tape {
        n_out: 3,
        prog: Prog::Regs(regs.clone()),
    };
    println!("register tape: {} ops", regs.ops.len());
    time("tape (registers)", &|x, out| rt.eval(x, out));
    let g = p("phi*ln(1+2*(1-phi))", KNOWN);
    let gt = Tape::compile(
        &[g.clone(), g.diff("phi"), g.diff("phi").diff("phi")],
        "phi",
    )
    .unwrap();
    time("tape (log flux, registers)", &|x, out| gt.eval(x, out));
    time("tree walk", &|x, out| {
        for (o, e) in out.iter_mut().zip(&outs) {
            *o = e.eval(&[("phi", x)]);
        }
    });
}

// ------------------------------------------------------------------ resource limits

/// Run `f` on a thread with the default 2 MB test stack, as the limits are sized for.
fn on_small_stack<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
    std::thread::Builder::new()
        .stack_size(2 << 20)
        .spawn(f)
        .unwrap()
        .join()
        .unwrap()
}

#[test]
fn deep_nesting_is_a_clear_error_not_a_stack_overflow() {
    let n = 10_000;
    let cases = [
        format!("{}phi{}", "(".repeat(n), ")".repeat(n)),
        format!("{}phi{}", "exp(".repeat(n), ")".repeat(n)),
        // A Horner chain 1 + phi*(1 + phi*(...)).
        format!("{}1{}", "1 + phi * (".repeat(n), ")".repeat(n)),
        format!("{}phi", "-".repeat(n)),
        format!("{}phi", "+".repeat(n)),
        format!("phi^{}", "-phi^".repeat(n) + "2"),
    ];
    for src in cases {
        let e = on_small_stack(move || parse(&src, &["phi"]).unwrap_err());
        assert!(
            e.message
                .contains(&format!("limit of {MAX_NESTING} levels")),
            "{}",
            e.message
        );
    }
    // Exactly at the limit is fine.
    let ok = format!("{}phi{}", "(".repeat(MAX_NESTING), ")".repeat(MAX_NESTING));
    assert!(parse(&ok, &["phi"]).is_ok());
}

#[test]
fn long_sums_and_products_are_a_clear_error() {
    let sum = vec!["phi"; 40_000].join("+");
    let e = on_small_stack(move || parse(&sum, &["phi"]).unwrap_err());
    assert!(
        e.message.contains(&format!("limit of {MAX_DEPTH} levels")),
        "{}",
        e.message
    );
    let prod = vec!["(1 + phi)"; MAX_DEPTH + 1].join(" * ");
    let e = on_small_stack(move || parse(&prod, &["phi"]).unwrap_err());
    assert!(e.message.contains("tree is deeper"), "{}", e.message);
    let long = "phi + ".repeat(MAX_FORMULA_CHARS / 6 + 1) + "phi";
    let e = parse(&long, &["phi"]).unwrap_err();
    assert!(e.message.contains("longer than the limit"), "{}", e.message);
    // 10^5 unary minus signs: over the length limit too.
    let e = parse(&format!("{}phi", "-".repeat(100_000)), &["phi"]).unwrap_err();
    assert!(e.message.contains("limit"), "{}", e.message);
}

#[test]
fn trees_at_the_depth_limit_survive_every_walk_on_a_small_stack() {
    // The deepest accepted product, through differentiation, simplification, printing,
    // compilation and evaluation, on a 2 MB stack.
    let src = vec!["(1 + 0.001 * phi)"; MAX_DEPTH - 4].join(" * ");
    let (v, text_len) = on_small_stack(move || {
        let e = parse(&src, &["phi"]).unwrap();
        let s = e.simplify();
        let text = s.to_string();
        let again = parse(&text, &["phi"]).unwrap();
        let t = Tape::compile(&[e.clone(), again], "phi").unwrap();
        let mut out = [0.0; 2];
        t.eval(0.5, &mut out);
        let r = compile_regs(std::slice::from_ref(&e), "phi");
        assert!(!r.ops.is_empty());
        (out, text.len())
    });
    let exact = 1.0005f64.powi((MAX_DEPTH - 4) as i32);
    assert_relative_eq!(v[0], exact, max_relative = 1e-12);
    assert_relative_eq!(v[1], exact, max_relative = 1e-12);
    assert!(text_len > 0);
}

// ------------------------------------------------------------------ Taylor propagation

/// Taylor propagation and the symbolic derivatives are two independent constructions of
/// F', F'', F''': they must agree to rounding.
fn check_taylor(src: &str, v: &[(&str, f64)]) -> Result<(), TestCaseError> {
    let phi = v[0].1;
    if src.contains("0.5") && (phi - 0.5).abs() < 0.01 {
        return Ok(());
    }
    let params: Vec<(&str, f64)> = v[1..].to_vec();
    let e = p(src, KNOWN).substitute(&params);
    let taylor = TaylorTape::compile(&e, "phi").unwrap().eval(phi);
    let mut d = e.clone();
    for (order, got) in taylor.iter().enumerate() {
        let exact = d.eval(&[("phi", phi)]);
        // Both sides round differently: ~100 ulps of the size of the terms.
        let tol = 1e-12 * (1.0 + exact.abs());
        prop_assert!(
            (got - exact).abs() <= tol,
            "{src}: order {order} at phi = {phi}: taylor {got} vs symbolic {exact} ({d})"
        );
        d = d.diff("phi");
    }
    Ok(())
}

proptest! {
    #![proptest_config(cfg(64))]

    #[test]
    fn taylor_matches_symbolic_derivatives(phi in 0.05f64..0.95, gamma in -1.0f64..1.0,
                                           a in 0.1f64..2.0, b in -1.0f64..1.0,
                                           k in 0.1f64..5.0) {
        let v = vals(phi, gamma, a, b, k);
        for src in SAMPLES {
            check_taylor(src, &v)?;
        }
        for src in ["ln(1 + phi)", "log(phi)", "exp(k*phi)", "sqrt(phi + a)", "sin(k*phi)",
                    "cos(k*phi)", "tanh(k*phi)", "abs(phi - 0.5)", "abs(0.5 - phi)^3",
                    "pow(phi, k)", "pow(k, phi)", "phi^phi", "phi^-2.5", "1 / phi",
                    "sign(phi - 0.5) * phi^2", "phi^7 - 3 * phi^5", "(phi - a)^-3"] {
            check_taylor(src, &v)?;
        }
    }
}

#[test]
fn taylor_of_a_long_product_matches_its_logarithmic_derivative() {
    // F = phi (1 - phi) prod (1 + c_k phi) with 998 distinct c_k: its symbolic derivatives
    // are beyond the cap, and (ln F)' = 1/phi - 1/(1 - phi) + sum c_k / (1 + c_k phi) is an
    // independent closed form for F'/F.
    let cs: Vec<f64> = (0..998).map(|k| 1e-3 + k as f64 * 1e-6).collect();
    let src = String::from("phi * (1 - phi) * ")
        + &cs
            .iter()
            .map(|c| format!("(1 + {c} * phi)"))
            .collect::<Vec<_>>()
            .join(" * ");
    let e = p(&src, &["phi"]);
    assert!(e
        .simplify()
        .diff_capped("phi", MAX_DERIVATIVE_NODES)
        .is_none());
    let t = TaylorTape::compile(&e, "phi").unwrap();
    for phi in [0.1, 0.37, 0.9] {
        let [f, d1, d2, _] = t.eval(phi);
        let g: f64 =
            1.0 / phi - 1.0 / (1.0 - phi) + cs.iter().map(|c| c / (1.0 + c * phi)).sum::<f64>();
        // (ln F)'' = -1/phi^2 - 1/(1-phi)^2 - sum c^2/(1 + c phi)^2 and F''/F = g' + g^2.
        let gp: f64 = -1.0 / (phi * phi)
            - 1.0 / ((1.0 - phi) * (1.0 - phi))
            - cs.iter()
                .map(|c| (c / (1.0 + c * phi)).powi(2))
                .sum::<f64>();
        assert_relative_eq!(d1 / f, g, max_relative = 1e-12);
        assert_relative_eq!(d2 / f, gp + g * g, max_relative = 1e-11);
    }
}

#[test]
fn capped_derivative_gives_up_early() {
    let src = ["(1 + phi)"; 10].join(" * ");
    let e = p(&src, &["phi"]);
    // Unsimplified, the product rule makes 10 terms of 10 factors: beyond a cap of 50.
    assert!(e.diff_capped("phi", 50).is_none());
    assert!(e.diff_capped("phi", 100_000).is_some());
    // Simplified first it is one power: small.
    let d = e.simplify().diff_capped("phi", 50).unwrap();
    assert_eq!(d.to_string(), "10 * (1 + phi)^9");
}

#[test]
fn errors_quote_a_window_around_the_column() {
    use super::{excerpt, ELLIPSIS, QUOTE_CHARS};
    // Short formulas are quoted whole, the caret under the column.
    let (line, caret) = excerpt("phi * (1 - phi", 15);
    assert_eq!(
        (line.as_str(), caret.as_str()),
        ("phi * (1 - phi", "              ^")
    );
    let (line, caret) = excerpt("a\tb", 3);
    assert_eq!((line.as_str(), caret.as_str()), ("a b", "  ^"));
    // Long ones: QUOTE_CHARS each side, an ellipsis where cut, the caret on the column's
    // character.
    let text: String = (0..10_000)
        .map(|i| char::from(b'a' + (i % 26) as u8))
        .collect();
    for column in [1, 30, 61, 62, 5000, 9_990, 10_000, 10_001] {
        let (line, caret) = excerpt(&text, column);
        let at = caret.len() - 1;
        let chars: Vec<char> = line.chars().collect();
        assert!(
            chars.len() <= 2 * QUOTE_CHARS + 1 + 2 * ELLIPSIS.len(),
            "{column}"
        );
        assert_eq!(
            line.starts_with(ELLIPSIS),
            column > QUOTE_CHARS + 1,
            "{column}"
        );
        assert_eq!(
            line.ends_with(ELLIPSIS),
            column + QUOTE_CHARS < 10_000,
            "{column}"
        );
        if column <= 10_000 {
            assert_eq!(chars[at], text.chars().nth(column - 1).unwrap(), "{column}");
        } else {
            assert_eq!(at, chars.len(), "one past the end");
        }
    }
    // The parse errors themselves quote clipped names and numbers.
    let long = "x".repeat(10_000);
    let e = perr(&format!("phi * {long}"), &["phi"]);
    assert!(e.message.len() < 200, "{}", e.message);
    let e = perr(&format!("phi * 1{long}"), &["phi"]);
    assert!(e.message.len() < 250, "{}", e.message);
}
