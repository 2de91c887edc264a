//! segflux-expr: formulas of one or more variables, with no knowledge of segregation.
//!
//! - parsing ([`parse`], errors with their column), exact symbolic derivatives
//!   ([`Expr::diff`]), compiled evaluation ([`Tape`]) and Taylor jets ([`TaylorTape`]);
//! - [`interval`]: outward-rounded interval arithmetic, so that a tape evaluated on an
//!   [`Interval`] encloses every value of the formula there;
//! - [`enclosure`]: rigorous searches on [0, 1] built on those enclosures (the global
//!   maximum, every sign change of the second derivative), for any function that can
//!   enclose itself and its first three derivatives ([`Enclose`]).
//!
//! Formula expressions: parsing, exact symbolic derivatives, compiled evaluation.
//!
//! Flux functions are written by users as text, e.g. `"phi * (1 - phi) * (1 - gamma * phi)"`.
//! [`parse`] turns such a formula into an [`Expr`] tree, [`Expr::diff`] differentiates it
//! exactly, [`Expr::substitute`] fixes the parameters, and [`Tape::compile`] turns one or
//! more single-variable expressions (typically F, F', F'') into a flat program that is fast
//! to evaluate millions of times.
//!
//! Language: decimal numbers (`2`, `0.5`, `1e-3`, `.5`), identifiers
//! `[A-Za-z_][A-Za-z0-9_]*`, binary `+ - * / ^` (`^` is right-associative and binds tighter
//! than unary minus, so `-x^2 = -(x^2)`; `2^-1` is allowed), unary `-` and `+`, parentheses,
//! the functions `ln`, `log` (natural logarithm, same as `ln`), `exp`, `sqrt`, `pow(a, b)`,
//! `sin`, `cos`, `tanh`, `abs`, `sign`, and the constants `pi` and `e` (a name listed in
//! `known` shadows a constant). Whitespace is ignored.
//!
//! ```
//! use segflux_expr::{parse, Tape};
//! let f = parse("phi * (1 - phi) * (1 - gamma * phi)", &["phi", "gamma"]).unwrap();
//! let df = f.diff("phi");
//! let g = [("gamma", 0.9)];
//! let tape = Tape::compile(&[f.substitute(&g), df.substitute(&g)], "phi").unwrap();
//! let mut out = [0.0; 2];
//! tape.eval(0.5, &mut out);
//! assert!((out[0] - 0.5 * 0.5 * 0.55).abs() < 1e-15);
//! ```

#![warn(missing_docs)]
#![deny(clippy::float_cmp)]

mod collect;
mod diff;
mod display;
pub mod enclosure;
pub mod interval;
mod jet;
mod parse;
mod poly;
mod simplify;
mod tape;
#[cfg(test)]
mod tests;

use std::collections::BTreeSet;

pub use diff::MAX_DERIVATIVE_NODES;
pub use enclosure::Enclose;
pub use interval::Interval;
pub use jet::{Jet, Scalar};
pub use parse::{
    clip, excerpt, parse, ParseError, ELLIPSIS, MAX_DEPTH, MAX_FORMULA_CHARS, MAX_NESTING,
    QUOTE_CHARS,
};
pub use tape::{Tape, TapeError, TaylorTape};

/// Whether `name` is a built-in function of the formula language (`pow` included).
pub fn is_function_name(name: &str) -> bool {
    name == "pow" || Func::ALL.iter().any(|(n, _)| *n == name)
}

/// The ascending coefficients of `e` as a polynomial in `var`, or `None` if it is not one
/// (exact symbolic expansion).
pub fn polynomial_coefficients(e: &Expr, var: &str) -> Option<Vec<f64>> {
    poly::to_poly(e, var)
}

/// An expression tree over `f64`: numbers, identifiers, arithmetic, powers and the
/// built-in functions. Build one with [`parse`] (or the constructors and operator impls).
#[derive(Clone, Debug, PartialEq)]
pub struct Expr {
    node: Node,
}

#[derive(Clone, Debug, PartialEq)]
enum Node {
    Num(f64),
    Var(String),
    Neg(Box<Expr>),
    Bin(BinOp, Box<Expr>, Box<Expr>),
    Call(Func, Box<Expr>),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
    Pow,
}

/// Built-in one-argument functions (`pow` is a binary operator internally).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Func {
    Ln,
    Exp,
    Sqrt,
    Sin,
    Cos,
    Tanh,
    Abs,
    Sign,
}

impl Func {
    const ALL: [(&'static str, Func); 9] = [
        ("ln", Func::Ln),
        ("log", Func::Ln),
        ("exp", Func::Exp),
        ("sqrt", Func::Sqrt),
        ("sin", Func::Sin),
        ("cos", Func::Cos),
        ("tanh", Func::Tanh),
        ("abs", Func::Abs),
        ("sign", Func::Sign),
    ];

    fn name(self) -> &'static str {
        match self {
            Func::Ln => "ln",
            Func::Exp => "exp",
            Func::Sqrt => "sqrt",
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Tanh => "tanh",
            Func::Abs => "abs",
            Func::Sign => "sign",
        }
    }

    #[inline]
    fn apply(self, x: f64) -> f64 {
        match self {
            Func::Ln => x.ln(),
            Func::Exp => x.exp(),
            Func::Sqrt => x.sqrt(),
            Func::Sin => x.sin(),
            Func::Cos => x.cos(),
            Func::Tanh => x.tanh(),
            Func::Abs => x.abs(),
            Func::Sign => sign(x),
        }
    }
}

/// Sign function with `sign(0) = 0` (unlike [`f64::signum`]); NaN stays NaN.
#[inline]
fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        x // ±0 or NaN
    }
}

/// Largest integer exponent evaluated by repeated multiplication (`powi`).
const MAX_POWI: f64 = 64.0;

/// `a^b` exactly as the tree walk and the tape both evaluate it: small integer exponents
/// by `powi`, everything else by `powf`.
#[inline]
fn pow_num(a: f64, b: f64) -> f64 {
    if let Some(n) = small_int(b) {
        a.powi(n)
    } else {
        a.powf(b)
    }
}

/// `Some(n)` when `b` is an integer with `|b| <= MAX_POWI`.
#[inline]
fn small_int(b: f64) -> Option<i32> {
    if b.abs() <= MAX_POWI && b.fract() == 0.0 {
        Some(b as i32)
    } else {
        None
    }
}

/// Float equality for the simplifier's exact rules (name contains `eq`, see clippy docs).
#[inline]
fn num_eq(a: f64, b: f64) -> bool {
    a == b
}

impl Expr {
    fn new(node: Node) -> Expr {
        Expr { node }
    }

    /// A numeric constant.
    pub fn num(value: f64) -> Expr {
        Expr::new(Node::Num(value))
    }

    /// An identifier (variable or parameter).
    pub fn var(name: &str) -> Expr {
        Expr::new(Node::Var(name.to_string()))
    }

    /// `self ^ exponent`.
    pub fn pow(self, exponent: Expr) -> Expr {
        Expr::bin(BinOp::Pow, self, exponent)
    }

    fn bin(op: BinOp, a: Expr, b: Expr) -> Expr {
        Expr::new(Node::Bin(op, Box::new(a), Box::new(b)))
    }

    fn call(f: Func, a: Expr) -> Expr {
        Expr::new(Node::Call(f, Box::new(a)))
    }

    fn neg_of(a: Expr) -> Expr {
        Expr::new(Node::Neg(Box::new(a)))
    }

    /// The value if this expression is a plain number.
    pub fn as_number(&self) -> Option<f64> {
        match self.node {
            Node::Num(v) => Some(v),
            _ => None,
        }
    }

    /// Whether `name` occurs in the expression.
    pub fn depends_on(&self, name: &str) -> bool {
        match &self.node {
            Node::Num(_) => false,
            Node::Var(v) => v == name,
            Node::Neg(a) | Node::Call(_, a) => a.depends_on(name),
            Node::Bin(_, a, b) => a.depends_on(name) || b.depends_on(name),
        }
    }

    /// All identifiers occurring in the expression (constants `pi`, `e` are numbers, not
    /// identifiers).
    pub fn identifiers(&self) -> BTreeSet<String> {
        let mut set = BTreeSet::new();
        self.collect_identifiers(&mut set);
        set
    }

    fn collect_identifiers(&self, set: &mut BTreeSet<String>) {
        match &self.node {
            Node::Num(_) => {}
            Node::Var(v) => {
                set.insert(v.clone());
            }
            Node::Neg(a) | Node::Call(_, a) => a.collect_identifiers(set),
            Node::Bin(_, a, b) => {
                a.collect_identifiers(set);
                b.collect_identifiers(set);
            }
        }
    }

    /// Slow reference evaluation by walking the tree. Identifiers are looked up in `vars`;
    /// an identifier that is not there evaluates to NaN.
    pub fn eval(&self, vars: &[(&str, f64)]) -> f64 {
        match &self.node {
            Node::Num(v) => *v,
            Node::Var(name) => vars
                .iter()
                .find(|(n, _)| n == name)
                .map_or(f64::NAN, |&(_, v)| v),
            Node::Neg(a) => -a.eval(vars),
            Node::Bin(op, a, b) => {
                let (a, b) = (a.eval(vars), b.eval(vars));
                match op {
                    BinOp::Add => a + b,
                    BinOp::Sub => a - b,
                    BinOp::Mul => a * b,
                    BinOp::Div => a / b,
                    BinOp::Pow => pow_num(a, b),
                }
            }
            Node::Call(f, a) => f.apply(a.eval(vars)),
        }
    }

    /// Replace the named identifiers by constants, then [`simplify`](Expr::simplify).
    pub fn substitute(&self, values: &[(&str, f64)]) -> Expr {
        self.replace(values).simplify()
    }

    fn replace(&self, values: &[(&str, f64)]) -> Expr {
        match &self.node {
            Node::Num(_) => self.clone(),
            Node::Var(name) => match values.iter().find(|(n, _)| n == name) {
                Some(&(_, v)) => Expr::num(v),
                None => self.clone(),
            },
            Node::Neg(a) => Expr::neg_of(a.replace(values)),
            Node::Bin(op, a, b) => Expr::bin(*op, a.replace(values), b.replace(values)),
            Node::Call(f, a) => Expr::call(*f, a.replace(values)),
        }
    }

    /// Number of nodes in the tree (a rough size measure). Iterative: any depth is fine.
    pub fn size(&self) -> usize {
        let mut n = 0;
        let mut stack = vec![self];
        while let Some(e) = stack.pop() {
            n += 1;
            match &e.node {
                Node::Num(_) | Node::Var(_) => {}
                Node::Neg(a) | Node::Call(_, a) => stack.push(a),
                Node::Bin(_, a, b) => {
                    stack.push(a);
                    stack.push(b);
                }
            }
        }
        n
    }

    /// Depth of the tree (1 for a number or identifier). Iterative: any depth is fine.
    pub fn depth(&self) -> usize {
        let mut deepest = 0;
        let mut stack = vec![(self, 1usize)];
        while let Some((e, k)) = stack.pop() {
            deepest = deepest.max(k);
            match &e.node {
                Node::Num(_) | Node::Var(_) => {}
                Node::Neg(a) | Node::Call(_, a) => stack.push((a, k + 1)),
                Node::Bin(_, a, b) => {
                    stack.push((a, k + 1));
                    stack.push((b, k + 1));
                }
            }
        }
        deepest
    }
}

macro_rules! impl_binop {
    ($trait:ident, $method:ident, $op:expr) => {
        impl std::ops::$trait for Expr {
            type Output = Expr;
            fn $method(self, rhs: Expr) -> Expr {
                Expr::bin($op, self, rhs)
            }
        }
    };
}
impl_binop!(Add, add, BinOp::Add);
impl_binop!(Sub, sub, BinOp::Sub);
impl_binop!(Mul, mul, BinOp::Mul);
impl_binop!(Div, div, BinOp::Div);

impl std::ops::Neg for Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        Expr::neg_of(self)
    }
}
