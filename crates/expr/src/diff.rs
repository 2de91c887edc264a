//! Exact symbolic differentiation.

use super::{BinOp, Expr, Func, Node};

/// Largest derivative kept as a formula, in tree nodes (before and after simplification).
/// Symbolic derivatives of products grow quadratically with each order (a product of n
/// factors has an n-term F', an n^2-term F'', ...); beyond this size a derivative is not
/// readable as text anyway, and the numerics use forward-mode Taylor propagation on the
/// tape of F instead ([`super::TaylorTape`]), whose cost is linear in the size of F.
pub const MAX_DERIVATIVE_NODES: usize = 4096;

impl Expr {
    /// Exact symbolic derivative with respect to `var`, simplified.
    ///
    /// Rules: `(ln u)' = u'/u`, `(sqrt u)' = u'/(2 sqrt u)`, `(u^c)' = c u^(c-1) u'` for
    /// `c` independent of `var`, `(u^v)' = u^v (v' ln u + v u'/u)` in general,
    /// `(abs u)' = sign(u) u'`, `(tanh u)' = (1 - tanh(u)^2) u'`, `sign' = 0`.
    ///
    /// The size of the result is not bounded (it can grow quadratically per order); use
    /// [`Expr::diff_capped`] on input that is not known to be small.
    pub fn diff(&self, var: &str) -> Expr {
        let mut budget = usize::MAX;
        d(self, var, &mut budget)
            .expect("an unlimited budget never runs out")
            .simplify()
    }

    /// [`Expr::diff`], or `None` when the derivative would have more than `max_nodes` nodes
    /// before or after simplification, or be deeper than [`super::MAX_DEPTH`]. The work done
    /// is bounded by `max_nodes` (times the depth of `self`).
    pub fn diff_capped(&self, var: &str, max_nodes: usize) -> Option<Expr> {
        let mut budget = max_nodes;
        let raw = d(self, var, &mut budget)?;
        if raw.depth() > super::MAX_DEPTH {
            return None;
        }
        let s = raw.simplify();
        (s.size() <= max_nodes && s.depth() <= super::MAX_DEPTH).then_some(s)
    }
}

fn num(v: f64) -> Expr {
    Expr::num(v)
}

/// Take `n` nodes from the budget, or fail when it is spent.
fn charge(budget: &mut usize, n: usize) -> Option<()> {
    *budget = budget.checked_sub(n)?;
    Some(())
}

/// A copy of `e`, paid for by its size.
fn cl(e: &Expr, budget: &mut usize) -> Option<Expr> {
    if *budget != usize::MAX {
        charge(budget, e.size())?;
    }
    Some(e.clone())
}

fn d(e: &Expr, x: &str, budget: &mut usize) -> Option<Expr> {
    if !e.depends_on(x) {
        return Some(num(0.0));
    }
    // Every rule below builds at most a dozen new nodes besides the copies it pays for.
    charge(budget, 12)?;
    Some(match &e.node {
        Node::Num(_) => num(0.0),
        Node::Var(v) => num(if v == x { 1.0 } else { 0.0 }),
        Node::Neg(a) => -d(a, x, budget)?,
        Node::Bin(op, a, b) => {
            let (a, b) = (&**a, &**b);
            match op {
                BinOp::Add => d(a, x, budget)? + d(b, x, budget)?,
                BinOp::Sub => d(a, x, budget)? - d(b, x, budget)?,
                BinOp::Mul => d(a, x, budget)? * cl(b, budget)? + cl(a, budget)? * d(b, x, budget)?,
                BinOp::Div => {
                    d(a, x, budget)? / cl(b, budget)?
                        - cl(a, budget)? * d(b, x, budget)? / cl(b, budget)?.pow(num(2.0))
                }
                BinOp::Pow => {
                    if !b.depends_on(x) {
                        // c u^(c-1) u'
                        let c1 = match b.as_number() {
                            Some(c) => num(c - 1.0),
                            None => cl(b, budget)? - num(1.0),
                        };
                        cl(b, budget)? * cl(a, budget)?.pow(c1) * d(a, x, budget)?
                    } else if !a.depends_on(x) {
                        // a^v ln(a) v'
                        cl(e, budget)? * Expr::call(Func::Ln, cl(a, budget)?) * d(b, x, budget)?
                    } else {
                        cl(e, budget)?
                            * (d(b, x, budget)? * Expr::call(Func::Ln, cl(a, budget)?)
                                + cl(b, budget)? * d(a, x, budget)? / cl(a, budget)?)
                    }
                }
            }
        }
        Node::Call(f, a) => {
            let u = cl(a, budget)?;
            let du = d(a, x, budget)?;
            let e = &cl(e, budget)?;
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
    })
}
