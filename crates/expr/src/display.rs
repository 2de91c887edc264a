//! Printing with minimal parentheses. The output parses back to a tree with the same
//! evaluation order, hence the same value (bit for bit).

use std::fmt;

use super::{BinOp, Expr, Node};

const P_ADD: u8 = 1;
const P_MUL: u8 = 2;
const P_UNARY: u8 = 3;
const P_POW: u8 = 4;
const P_ATOM: u8 = 5;

fn prec(e: &Expr) -> u8 {
    match &e.node {
        Node::Num(v) => {
            if v.is_sign_negative() && !v.is_nan() {
                P_UNARY
            } else {
                P_ATOM
            }
        }
        Node::Var(_) | Node::Call(..) => P_ATOM,
        Node::Neg(_) => P_UNARY,
        Node::Bin(op, ..) => match op {
            BinOp::Add | BinOp::Sub => P_ADD,
            BinOp::Mul | BinOp::Div => P_MUL,
            BinOp::Pow => P_POW,
        },
    }
}

fn fmt_num(v: f64, f: &mut fmt::Formatter<'_>) -> fmt::Result {
    if v.is_nan() {
        return f.write_str("(0 / 0)");
    }
    if v.is_infinite() {
        return f.write_str(if v > 0.0 { "(1 / 0)" } else { "(-1 / 0)" });
    }
    if v < 0.0 {
        f.write_str("-")?;
    }
    let a = v.abs();
    if a.to_bits() == std::f64::consts::PI.to_bits() {
        f.write_str("pi")
    } else if a.to_bits() == std::f64::consts::E.to_bits() {
        f.write_str("e")
    } else if a == 0.0 || (1e-5..1e16).contains(&a) {
        write!(f, "{a}")
    } else {
        write!(f, "{a:e}")
    }
}

fn child(e: &Expr, parens: bool, f: &mut fmt::Formatter<'_>) -> fmt::Result {
    if parens {
        write!(f, "({e})")
    } else {
        write!(f, "{e}")
    }
}

impl fmt::Display for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.node {
            Node::Num(v) => fmt_num(*v, f),
            Node::Var(name) => f.write_str(name),
            Node::Neg(a) => {
                f.write_str("-")?;
                // `--x` would parse, but `-(-x)` reads better.
                child(a, prec(a) <= P_UNARY, f)
            }
            Node::Call(func, a) => write!(f, "{}({a})", func.name()),
            Node::Bin(op, a, b) => {
                let (sym, p) = match op {
                    BinOp::Add => (" + ", P_ADD),
                    BinOp::Sub => (" - ", P_ADD),
                    BinOp::Mul => (" * ", P_MUL),
                    BinOp::Div => (" / ", P_MUL),
                    BinOp::Pow => ("^", P_POW),
                };
                if *op == BinOp::Pow {
                    // Base: anything below an atom needs parentheses ((a^b)^c, (-a)^b).
                    child(a, prec(a) < P_ATOM, f)?;
                    f.write_str(sym)?;
                    // Exponent is parsed as a unary expression: `a^-b`, `a^b^c` are fine.
                    child(b, prec(b) < P_UNARY, f)
                } else {
                    // Left-associative: left operand may have equal precedence, right not
                    // (floating point is not associative). A unary right operand is fine.
                    child(a, prec(a) < p, f)?;
                    f.write_str(sym)?;
                    child(b, prec(b) <= p, f)
                }
            }
        }
    }
}
