//! Exact symbolic differentiation.

use super::{BinOp, Expr, Func, Node};

impl Expr {
    /// Exact symbolic derivative with respect to `var`, simplified.
    ///
    /// Rules: `(ln u)' = u'/u`, `(sqrt u)' = u'/(2 sqrt u)`, `(u^c)' = c u^(c-1) u'` for
    /// `c` independent of `var`, `(u^v)' = u^v (v' ln u + v u'/u)` in general,
    /// `(abs u)' = sign(u) u'`, `(tanh u)' = (1 - tanh(u)^2) u'`, `sign' = 0`.
    pub fn diff(&self, var: &str) -> Expr {
        d(self, var).simplify()
    }
}

fn num(v: f64) -> Expr {
    Expr::num(v)
}

fn d(e: &Expr, x: &str) -> Expr {
    if !e.depends_on(x) {
        return num(0.0);
    }
    match &e.node {
        Node::Num(_) => num(0.0),
        Node::Var(v) => num(if v == x { 1.0 } else { 0.0 }),
        Node::Neg(a) => -d(a, x),
        Node::Bin(op, a, b) => {
            let (a, b) = (&**a, &**b);
            match op {
                BinOp::Add => d(a, x) + d(b, x),
                BinOp::Sub => d(a, x) - d(b, x),
                BinOp::Mul => d(a, x) * b.clone() + a.clone() * d(b, x),
                BinOp::Div => d(a, x) / b.clone() - a.clone() * d(b, x) / b.clone().pow(num(2.0)),
                BinOp::Pow => {
                    if !b.depends_on(x) {
                        // c u^(c-1) u'
                        let c1 = match b.as_number() {
                            Some(c) => num(c - 1.0),
                            None => b.clone() - num(1.0),
                        };
                        b.clone() * a.clone().pow(c1) * d(a, x)
                    } else if !a.depends_on(x) {
                        // a^v ln(a) v'
                        e.clone() * Expr::call(Func::Ln, a.clone()) * d(b, x)
                    } else {
                        e.clone()
                            * (d(b, x) * Expr::call(Func::Ln, a.clone())
                                + b.clone() * d(a, x) / a.clone())
                    }
                }
            }
        }
        Node::Call(f, a) => {
            let u = (**a).clone();
            let du = d(a, x);
            match f {
                Func::Ln => du / u,
                Func::Exp => e.clone() * du,
                Func::Sqrt => du / (num(2.0) * e.clone()),
                Func::Sin => Expr::call(Func::Cos, u) * du,
                Func::Cos => -(Expr::call(Func::Sin, u) * du),
                Func::Tanh => (num(1.0) - e.clone().pow(num(2.0))) * du,
                Func::Abs => Expr::call(Func::Sign, u) * du,
                Func::Sign => num(0.0),
            }
        }
    }
}
