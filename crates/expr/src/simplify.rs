//! Algebraic simplification.
//!
//! Sums are flattened into `constant + Σ cᵢ·termᵢ` with like terms collected; products into
//! `c · Π baseᵢ^nᵢ` with numeric exponents merged. Every rule keeps the value wherever the
//! original expression is defined (it may extend the domain: `x/x → 1`, `x*0 → 0`), up to
//! floating-point rounding.

use super::{num_eq, pow_num, small_int, BinOp, Expr, Func, Node};

impl Expr {
    /// Simplify: constant folding, `x*1`, `x+0`, `x*0`, `x^1`, `x^0`, `-(-x)`,
    /// `c1*(c2*x)`, collecting like terms (`x + x → 2 * x`) and like factors
    /// (`x * x → x^2`, `x / x → 1`). Never changes the value where the original is defined.
    pub fn simplify(&self) -> Expr {
        simp(self)
    }
}

pub(super) fn simp(e: &Expr) -> Expr {
    match &e.node {
        Node::Num(_) | Node::Var(_) => e.clone(),
        Node::Neg(_) | Node::Bin(BinOp::Add | BinOp::Sub, ..) => {
            let mut s = Sum::default();
            s.add_raw(e, 1.0);
            s.build()
        }
        Node::Bin(BinOp::Mul | BinOp::Div, ..) => {
            let mut p = Prod::new();
            p.add_raw(e, 1.0);
            p.build()
        }
        Node::Bin(BinOp::Pow, a, b) => simp_pow(simp(a), simp(b)),
        Node::Call(f, a) => simp_call(*f, simp(a)),
    }
}

/// A linear combination; `None` stands for the constant term.
#[derive(Default)]
struct Sum {
    terms: Vec<(Option<Expr>, f64)>,
}

impl Sum {
    fn add_raw(&mut self, e: &Expr, s: f64) {
        match &e.node {
            Node::Neg(a) => self.add_raw(a, -s),
            Node::Bin(BinOp::Add, a, b) => {
                self.add_raw(a, s);
                self.add_raw(b, s);
            }
            Node::Bin(BinOp::Sub, a, b) => {
                self.add_raw(a, s);
                self.add_raw(b, -s);
            }
            _ => self.add_simplified(simp(e), s),
        }
    }

    fn add_simplified(&mut self, e: Expr, s: f64) {
        match e.node {
            Node::Neg(a) => self.add_simplified(*a, -s),
            Node::Bin(BinOp::Add, a, b) => {
                self.add_simplified(*a, s);
                self.add_simplified(*b, s);
            }
            Node::Bin(BinOp::Sub, a, b) => {
                self.add_simplified(*a, s);
                self.add_simplified(*b, -s);
            }
            node => {
                let (c, core) = split_coef(Expr::new(node));
                match core {
                    // Distribute a numeric coefficient over a sum: 2*(a - b) + a → 3*a - 2*b.
                    Some(k) if is_sum(&k) => self.add_simplified(k, c * s),
                    core => self.push(core, c * s),
                }
            }
        }
    }

    fn push(&mut self, core: Option<Expr>, c: f64) {
        if let Some(t) = self.terms.iter_mut().find(|(k, _)| *k == core) {
            t.1 += c;
        } else {
            self.terms.push((core, c));
        }
    }

    fn build(self) -> Expr {
        build_sum(self.terms)
    }
}

/// `Σ c · core` (`None` core: the constant), zero terms dropped, led by a positive term.
pub(super) fn build_sum(terms: Vec<(Option<Expr>, f64)>) -> Expr {
    {
        let mut terms: Vec<_> = terms.into_iter().filter(|(_, c)| *c != 0.0).collect();
        if terms.is_empty() {
            return Expr::num(0.0);
        }
        // Lead with a positive term when there is one: `1 - x` rather than `-x + 1`.
        if terms[0].1 < 0.0 {
            if let Some(i) = terms.iter().position(|t| t.1 > 0.0) {
                let t = terms.remove(i);
                terms.insert(0, t);
            }
        }
        let mut it = terms.into_iter();
        let (core, c) = it.next().expect("non-empty");
        let mut acc = term_expr(core, c);
        for (core, c) in it {
            acc = if c < 0.0 {
                Expr::bin(BinOp::Sub, acc, term_expr(core, -c))
            } else {
                Expr::bin(BinOp::Add, acc, term_expr(core, c))
            };
        }
        acc
    }
}

fn is_sum(e: &Expr) -> bool {
    matches!(
        e.node,
        Node::Bin(BinOp::Add | BinOp::Sub, ..) | Node::Neg(_)
    )
}

fn term_expr(core: Option<Expr>, c: f64) -> Expr {
    match core {
        None => Expr::num(c),
        Some(k) if num_eq(c, 1.0) => k,
        Some(k) if num_eq(c, -1.0) => neg_front(k),
        Some(k) => mul_front(c, k),
    }
}

/// `c * k`, with `c` written as the leftmost factor of a product chain.
fn mul_front(c: f64, k: Expr) -> Expr {
    match k.node {
        Node::Bin(op @ (BinOp::Mul | BinOp::Div), l, r) => Expr::bin(op, mul_front(c, *l), *r),
        Node::Num(v) => Expr::num(c * v),
        node => Expr::bin(BinOp::Mul, Expr::num(c), Expr::new(node)),
    }
}

/// `-k`, negating the leftmost factor of a product chain (`-a * b` rather than `-(a * b)`).
fn neg_front(k: Expr) -> Expr {
    match k.node {
        Node::Bin(op @ (BinOp::Mul | BinOp::Div), l, r) => Expr::bin(op, neg_front(*l), *r),
        Node::Num(v) => Expr::num(-v),
        node => Expr::neg_of(Expr::new(node)),
    }
}

/// Split a simplified expression into numeric coefficient and the rest (`None` = 1).
fn split_coef(e: Expr) -> (f64, Option<Expr>) {
    match e.node {
        Node::Num(v) => (v, None),
        Node::Neg(a) => {
            let (c, k) = split_coef(*a);
            (-c, k)
        }
        Node::Bin(BinOp::Mul, a, b) => {
            let (ca, ka) = split_coef(*a);
            let (cb, kb) = split_coef(*b);
            let k = match (ka, kb) {
                (None, k) | (k, None) => k,
                (Some(a), Some(b)) => Some(Expr::bin(BinOp::Mul, a, b)),
            };
            (ca * cb, k)
        }
        Node::Bin(BinOp::Div, a, b) => {
            let (ca, ka) = split_coef(*a);
            let (cb, kb) = split_coef(*b);
            let k = match kb {
                None => ka,
                Some(kb) => Some(Expr::bin(
                    BinOp::Div,
                    ka.unwrap_or_else(|| Expr::num(1.0)),
                    kb,
                )),
            };
            (ca / cb, k)
        }
        node => (1.0, Some(Expr::new(node))),
    }
}

/// A product `coef * Π base^exponent` with numeric exponents.
struct Prod {
    coef: f64,
    factors: Vec<(Expr, f64)>,
}

impl Prod {
    fn new() -> Prod {
        Prod {
            coef: 1.0,
            factors: Vec::new(),
        }
    }

    fn add_raw(&mut self, e: &Expr, p: f64) {
        match &e.node {
            Node::Bin(BinOp::Mul, a, b) => {
                self.add_raw(a, p);
                self.add_raw(b, p);
            }
            Node::Bin(BinOp::Div, a, b) => {
                self.add_raw(a, p);
                self.add_raw(b, -p);
            }
            _ => self.add_simplified(simp(e), p),
        }
    }

    /// Multiply by `e^p` for an integer `p` (so `(a*b)^p = a^p b^p` and
    /// `(a^n)^p = a^(n p)` hold wherever the left side is defined).
    fn add_simplified(&mut self, e: Expr, p: f64) {
        match e.node {
            Node::Num(v) => self.coef *= pow_num(v, p),
            Node::Neg(a) => {
                self.coef *= pow_num(-1.0, p);
                self.add_simplified(*a, p);
            }
            Node::Bin(BinOp::Mul, a, b) => {
                self.add_simplified(*a, p);
                self.add_simplified(*b, p);
            }
            Node::Bin(BinOp::Div, a, b) => {
                self.add_simplified(*a, p);
                self.add_simplified(*b, -p);
            }
            Node::Bin(BinOp::Pow, a, b) if b.as_number().is_some() => {
                let n = b.as_number().expect("checked");
                self.push(*a, n * p);
            }
            node => self.push(Expr::new(node), p),
        }
    }

    fn push(&mut self, base: Expr, q: f64) {
        if let Some(f) = self.factors.iter_mut().find(|(b, _)| *b == base) {
            f.1 += q;
        } else {
            self.factors.push((base, q));
        }
    }

    fn build(self) -> Expr {
        if self.coef == 0.0 {
            return Expr::num(0.0);
        }
        let coef = self.coef;
        let mut factors: Vec<_> = self
            .factors
            .into_iter()
            .filter(|(_, q)| *q != 0.0)
            .collect();
        // Plain identifiers first, alphabetically (`k * phi * exp(x)`); the rest in order.
        factors.sort_by(|(a, _), (b, _)| match (&a.node, &b.node) {
            (Node::Var(x), Node::Var(y)) => x.cmp(y),
            (Node::Var(_), _) => std::cmp::Ordering::Less,
            (_, Node::Var(_)) => std::cmp::Ordering::Greater,
            _ => std::cmp::Ordering::Equal,
        });
        let mut num = None;
        let mut den = None;
        for (base, q) in factors {
            if q > 0.0 {
                num = Some(chain(num, power_expr(base, q)));
            } else {
                den = Some(chain(den, power_expr(base, -q)));
            }
        }
        let n = match num {
            None => Expr::num(coef),
            Some(n) => term_expr(Some(n), coef),
        };
        match den {
            None => n,
            Some(d) => Expr::bin(BinOp::Div, n, d),
        }
    }
}

fn chain(acc: Option<Expr>, f: Expr) -> Expr {
    match acc {
        None => f,
        Some(a) => Expr::bin(BinOp::Mul, a, f),
    }
}

pub(super) fn power_expr(base: Expr, q: f64) -> Expr {
    if num_eq(q, 1.0) {
        base
    } else {
        Expr::bin(BinOp::Pow, base, Expr::num(q))
    }
}

fn simp_pow(a: Expr, b: Expr) -> Expr {
    match (a.as_number(), b.as_number()) {
        (Some(x), Some(y)) => Expr::num(pow_num(x, y)),
        (_, Some(y)) if num_eq(y, 0.0) => Expr::num(1.0),
        (_, Some(y)) if num_eq(y, 1.0) => a,
        (Some(x), _) if num_eq(x, 1.0) => Expr::num(1.0),
        (_, Some(y)) if small_int(y).is_some() => {
            let mut p = Prod::new();
            p.add_simplified(a, y);
            p.build()
        }
        (Some(x), None) if x.to_bits() == std::f64::consts::E.to_bits() => Expr::call(Func::Exp, b),
        _ => Expr::bin(BinOp::Pow, a, b),
    }
}

fn simp_call(f: Func, a: Expr) -> Expr {
    if let Some(v) = a.as_number() {
        return Expr::num(f.apply(v));
    }
    match (f, &a.node) {
        (Func::Ln, Node::Call(Func::Exp, u)) | (Func::Exp, Node::Call(Func::Ln, u)) => {
            (**u).clone()
        }
        (Func::Abs | Func::Sign, Node::Call(g, _)) if *g == f => a,
        _ => Expr::call(f, a),
    }
}

impl Expr {
    /// Multiply by the product of `factors`, folded into the numeric coefficient of every
    /// term of a top-level sum (or of the expression itself), one factor at a time: with
    /// powers of two as factors the result is exact, even where the whole product of the
    /// factors or an intermediate value would overflow or be subnormal (a coefficient
    /// 1e-320 times 2^531 times 2^531).
    pub fn scale_terms(&self, factors: &[f64]) -> Expr {
        match &self.node {
            Node::Neg(a) => Expr::neg_of(a.scale_terms(factors)),
            Node::Bin(op @ (BinOp::Add | BinOp::Sub), a, b) => {
                Expr::bin(*op, a.scale_terms(factors), b.scale_terms(factors))
            }
            _ => {
                let (c, core) = split_coef(self.clone());
                let scaled = factors.iter().fold(c, |acc, f| acc * f);
                if !(scaled.is_normal() || c == 0.0) {
                    // The coefficient cannot take the factors (1 * 2^1062 overflows): put
                    // them into a sum among the factors, (1e-320 - 2e-320 phi) * exp(phi).
                    if let Some(k) = core.as_ref().and_then(|k| scale_sum_factor(k, factors)) {
                        return term_expr(Some(k), c);
                    }
                }
                term_expr(core, scaled)
            }
        }
    }
}

/// `e` (a product) with the first factor that is a sum scaled by [`Expr::scale_terms`].
fn scale_sum_factor(e: &Expr, factors: &[f64]) -> Option<Expr> {
    match &e.node {
        Node::Bin(BinOp::Mul, a, b) => match scale_sum_factor(a, factors) {
            Some(a) => Some(Expr::bin(BinOp::Mul, a, (**b).clone())),
            None => scale_sum_factor(b, factors).map(|b| Expr::bin(BinOp::Mul, (**a).clone(), b)),
        },
        Node::Bin(BinOp::Div, a, b) => {
            scale_sum_factor(a, factors).map(|a| Expr::bin(BinOp::Div, a, (**b).clone()))
        }
        _ if is_sum(e) => Some(e.scale_terms(factors)),
        _ => None,
    }
}
