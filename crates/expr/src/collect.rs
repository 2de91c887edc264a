//! Collected forms for printing: an expression expanded into a polynomial over its
//! identifiers and its opaque sub-expressions (`exp(-300 * phi)`, `(phi + eps)^-2`,
//! `(1 + 0.001 * phi)^997`), the factor common to every term taken out, and the rest
//! grouped by powers of the variable:
//!
//! ```text
//! (1 - 2 * phi) * (1 - gamma * phi) - gamma * phi * (1 - phi)
//!     → 1 - 2 * (1 + gamma) * phi + 3 * gamma * phi^2
//! ```
//!
//! Only for printing: the numerics keep the forms they were compiled from (an expanded
//! polynomial can be worse conditioned than the product it came from, see
//! `poly::EXPANSION_COND_MAX`), and the caller checks the collected form against the
//! original before showing it ([`crate::FluxFamily::formulas`]).

use std::collections::BTreeMap;

use super::simplify::{build_sum, power_expr};
use super::{num_eq, BinOp, Expr, Node};

/// Most terms an expansion may have; beyond, the expression is not collected (a printed
/// sum of hundreds of terms is no easier to read than the product it came from).
const MAX_TERMS: usize = 256;
/// Highest integer power of a sum expanded by multiplication; higher powers stay factors.
const MAX_EXPAND_POWER: i32 = 8;
/// A coefficient is a sum of products of the input's numbers; its rounding error is at most
/// a few ulps per operation of the magnitude of those products (`Coef::m`). 64 ulps bounds
/// the expansions allowed here (at most [`MAX_TERMS`] terms, powers up to
/// [`MAX_EXPAND_POWER`]); a coefficient within this of zero is a cancellation (dropped),
/// and the shortest decimal within it is printed (`-1.001`, not `-1.0010000000000001`).
const COEF_RTOL: f64 = 64.0 * f64::EPSILON;
/// Largest ratio of coefficients taken out as a common integer factor (`6 * gamma * (2 + gamma)`).
const MAX_CONTENT_RATIO: f64 = 1e6;

/// Largest integer exponent kept as an exponent of an atom (`(1 + 0.001 * phi)^998`).
const MAX_ATOM_EXPONENT: f64 = 1e6;

/// `Some(n)` for an integer exponent of at most [`MAX_ATOM_EXPONENT`] in magnitude.
fn int_exponent(b: f64) -> Option<i32> {
    (b.fract() == 0.0 && b.abs() <= MAX_ATOM_EXPONENT).then_some(b as i32)
}

/// A coefficient and the magnitude of the products it was summed from (for its rounding).
#[derive(Clone, Copy, Debug)]
struct Coef {
    v: f64,
    m: f64,
}

/// A monomial: (atom index, exponent), sorted by index, no zero exponents.
type Mono = Vec<(usize, i32)>;
/// A polynomial over the atoms (Laurent: exponents may be negative).
type Poly = BTreeMap<Mono, Coef>;

/// The atoms met so far: identifiers and opaque sub-expressions, compared structurally.
struct Atoms {
    list: Vec<Expr>,
    /// The expansion of an atom that is a sum raised to a power too high to expand
    /// (`1 + 0.001 * phi` of `(1 + 0.001 * phi)^998`), for when the common factor has taken
    /// most of the power out.
    expansion: Vec<Option<Poly>>,
}

impl Atoms {
    fn index(&mut self, e: Expr) -> usize {
        match self.list.iter().position(|a| *a == e) {
            Some(i) => i,
            None => {
                self.list.push(e);
                self.expansion.push(None);
                self.list.len() - 1
            }
        }
    }

    /// `e^k` as a polynomial with one term: `u^n` (n a small integer) counts as `u` to the
    /// power `n k`, so `(phi + eps)^-2` and `(phi + eps)^-1` share their atom.
    fn opaque(&mut self, e: &Expr, k: i32) -> Option<Poly> {
        let s = e.simplify();
        let (base, n) = match &s.node {
            Node::Bin(BinOp::Pow, u, b) => match b.as_number().and_then(int_exponent) {
                Some(n) => ((**u).clone(), n),
                None => (s, 1),
            },
            _ => (s, 1),
        };
        if let Some(v) = base.as_number() {
            return Some(constant(super::pow_num(v, f64::from(n * k))));
        }
        // Only a sum has an expansion (and expanding it cannot come back here for itself).
        let expansion = match base.node {
            Node::Bin(BinOp::Add | BinOp::Sub, ..) => self.poly(&base).filter(|p| p.len() > 1),
            _ => None,
        };
        let i = self.index(base);
        if self.expansion[i].is_none() {
            self.expansion[i] = expansion;
        }
        Some(single(vec![(i, n.checked_mul(k)?)], 1.0))
    }

    fn poly(&mut self, e: &Expr) -> Option<Poly> {
        Some(match &e.node {
            Node::Num(v) => constant(*v),
            Node::Var(_) => {
                let i = self.index(e.clone());
                single(vec![(i, 1)], 1.0)
            }
            Node::Neg(a) => scale(self.poly(a)?, -1.0),
            Node::Bin(BinOp::Add, a, b) => add(self.poly(a)?, self.poly(b)?, 1.0),
            Node::Bin(BinOp::Sub, a, b) => add(self.poly(a)?, self.poly(b)?, -1.0),
            Node::Bin(BinOp::Mul, a, b) => mul(&self.poly(a)?, &self.poly(b)?)?,
            Node::Bin(BinOp::Div, a, b) => {
                let pa = self.poly(a)?;
                let pb = self.poly(b)?;
                let inverse = match monomial(&pb) {
                    Some((m, c)) if c.v != 0.0 => {
                        single(m.iter().map(|&(i, n)| (i, -n)).collect(), 1.0 / c.v)
                    }
                    _ => self.opaque(b, -1)?,
                };
                mul(&pa, &inverse)?
            }
            Node::Bin(BinOp::Pow, a, b) => match b.as_number().and_then(int_exponent) {
                Some(n) => {
                    let pa = self.poly(a)?;
                    match monomial(&pa) {
                        Some((m, c)) => single(
                            m.iter()
                                .map(|&(i, k)| Some((i, k.checked_mul(n)?)))
                                .collect::<Option<_>>()?,
                            super::pow_num(c.v, f64::from(n)),
                        ),
                        None if (0..=MAX_EXPAND_POWER).contains(&n) => {
                            let mut acc = constant(1.0);
                            for _ in 0..n {
                                acc = mul(&acc, &pa)?;
                            }
                            acc
                        }
                        None => self.opaque(a, n)?,
                    }
                }
                None => self.opaque(e, 1)?,
            },
            Node::Call(..) => self.opaque(e, 1)?,
        })
    }
}

fn constant(v: f64) -> Poly {
    single(Vec::new(), v)
}

fn single(m: Mono, v: f64) -> Poly {
    let mut p = Poly::new();
    if v != 0.0 {
        p.insert(m, Coef { v, m: v.abs() });
    }
    p
}

fn monomial(p: &Poly) -> Option<(&Mono, Coef)> {
    match p.len() {
        1 => p.iter().next().map(|(m, c)| (m, *c)),
        _ => None,
    }
}

fn scale(mut p: Poly, s: f64) -> Poly {
    for c in p.values_mut() {
        c.v *= s;
        c.m *= s.abs();
    }
    p
}

fn add(mut p: Poly, q: Poly, s: f64) -> Poly {
    for (m, c) in q {
        let e = p.entry(m).or_insert(Coef { v: 0.0, m: 0.0 });
        e.v += s * c.v;
        e.m += c.m;
    }
    p
}

fn mul(p: &Poly, q: &Poly) -> Option<Poly> {
    if p.len().saturating_mul(q.len()) > MAX_TERMS * MAX_TERMS {
        return None;
    }
    let mut r = Poly::new();
    for (ma, ca) in p {
        for (mb, cb) in q {
            let e = r.entry(mono_mul(ma, mb)).or_insert(Coef { v: 0.0, m: 0.0 });
            e.v += ca.v * cb.v;
            e.m += ca.m * cb.m;
        }
    }
    (r.len() <= MAX_TERMS).then_some(r)
}

fn mono_mul(a: &Mono, b: &Mono) -> Mono {
    let mut r: Mono = Vec::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    while i < a.len() || j < b.len() {
        if j == b.len() || (i < a.len() && a[i].0 < b[j].0) {
            r.push(a[i]);
            i += 1;
        } else if i == a.len() || b[j].0 < a[i].0 {
            r.push(b[j]);
            j += 1;
        } else {
            let n = a[i].1 + b[j].1;
            if n != 0 {
                r.push((a[i].0, n));
            }
            i += 1;
            j += 1;
        }
    }
    r
}

/// The shortest decimal within the rounding bound of a coefficient.
fn tidy(c: Coef) -> f64 {
    let bound = COEF_RTOL * c.m;
    for digits in 1..17 {
        if let Ok(v) = format!("{:.*e}", digits - 1, c.v).parse::<f64>() {
            if (v - c.v).abs() <= bound {
                return v;
            }
        }
    }
    c.v
}

impl Expr {
    /// The collected form of `self` for printing (see the module notes), or `None` when the
    /// expansion would exceed `MAX_TERMS` (256) terms. Equal to `self` up to the rounding of
    /// the expanded coefficients, wherever `self` is defined.
    pub fn collected(&self, var: &str) -> Option<Expr> {
        let mut atoms = Atoms {
            list: Vec::new(),
            expansion: Vec::new(),
        };
        let p = atoms.poly(self)?;
        let group = atoms.list.iter().position(|a| *a == Expr::var(var));
        Some(render(clean(p), &atoms, group))
    }
}

/// Drop the coefficients that are cancellations, and tidy the rest.
fn clean(p: Poly) -> Poly {
    p.into_iter()
        .filter(|(_, c)| c.v.is_finite() && c.v.abs() > COEF_RTOL * c.m)
        .map(|(m, c)| (m, Coef { v: tidy(c), m: c.m }))
        .collect()
}

/// Multiply out the atoms with an expansion whose remaining power is small; `None` when
/// that would exceed [`MAX_TERMS`].
fn expand_low_powers(p: &Poly, atoms: &Atoms) -> Option<Poly> {
    let mut out = Poly::new();
    for (m, c) in p {
        let mut keep: Mono = Vec::new();
        let mut acc = Poly::new();
        acc.insert(Vec::new(), *c);
        for &(i, n) in m {
            match &atoms.expansion[i] {
                Some(e) if (1..=MAX_EXPAND_POWER).contains(&n) => {
                    for _ in 0..n {
                        acc = mul(&acc, e)?;
                    }
                }
                _ => keep.push((i, n)),
            }
        }
        let mut k = Poly::new();
        k.insert(keep, Coef { v: 1.0, m: 1.0 });
        out = add(out, mul(&acc, &k)?, 1.0);
        if out.len() > MAX_TERMS {
            return None;
        }
    }
    Some(out)
}

/// A polynomial as an expression: the common monomial factor, then the terms grouped by
/// the powers of atom `group` (each group's coefficient rendered the same way).
fn render(mut p: Poly, all: &Atoms, group: Option<usize>) -> Expr {
    let atoms = &all.list[..];
    if p.is_empty() {
        return Expr::num(0.0);
    }
    // The common factor: each atom's least exponent when all terms have it positively.
    let mut common: Mono = Vec::new();
    for i in 0..atoms.len() {
        let exps: Vec<i32> = p
            .keys()
            .map(|m| m.iter().find(|(a, _)| *a == i).map_or(0, |&(_, n)| n))
            .collect();
        // Denominators stay with their terms: `phi / (phi + eps)^2 - 2 / (phi + eps)` reads
        // better than `(phi / (phi + eps) - 2) / (phi + eps)`.
        let g = if exps.iter().all(|&n| n > 0) {
            *exps.iter().min().expect("non-empty")
        } else {
            0
        };
        if g != 0 && p.len() > 1 {
            common.push((i, g));
        }
    }
    if !common.is_empty() {
        let inverse: Mono = common.iter().map(|&(i, n)| (i, -n)).collect();
        p = p
            .into_iter()
            .map(|(m, c)| (mono_mul(&m, &inverse), c))
            .collect();
        if let Some(q) = expand_low_powers(&p, all) {
            p = clean(q);
        }
    }
    let body = match group {
        Some(g) if p.keys().any(|m| m.iter().any(|(a, _)| *a == g)) => {
            let mut groups: BTreeMap<i32, Poly> = BTreeMap::new();
            for (m, c) in p {
                let k = m.iter().find(|(a, _)| *a == g).map_or(0, |&(_, n)| n);
                let rest: Mono = m.into_iter().filter(|(a, _)| *a != g).collect();
                groups.entry(k).or_default().insert(rest, c);
            }
            let terms = groups
                .into_iter()
                .map(|(k, c)| {
                    let power: Mono = if k == 0 { Vec::new() } else { vec![(g, k)] };
                    match monomial(&c) {
                        Some((m, c)) => (mono_expr(&mono_mul(m, &power), atoms), c.v),
                        None => {
                            let (content, inner) = content(c);
                            let inner = render(inner, all, None);
                            let core = match mono_expr(&power, atoms) {
                                Some(p) => times(inner, p),
                                None => inner,
                            };
                            (Some(core), content)
                        }
                    }
                })
                .collect();
            build_sum(terms)
        }
        _ => {
            let mut terms: Vec<(Mono, Coef)> = p.into_iter().collect();
            // Constants first, then by total degree: `1 + gamma`, `2 * gamma + gamma^2`.
            terms.sort_by_key(|(m, _)| m.iter().map(|(_, n)| n.abs()).sum::<i32>());
            build_sum(
                terms
                    .into_iter()
                    .map(|(m, c)| (mono_expr(&m, atoms), c.v))
                    .collect(),
            )
        }
    };
    match mono_expr(&common, atoms) {
        None => body,
        Some(n) => times(n, body),
    }
}

/// `a * b`, with a product on the right kept as a chain (`a * b * c`, not `a * (b * c)`).
fn times(a: Expr, b: Expr) -> Expr {
    match b.node {
        Node::Bin(BinOp::Mul, l, r) => Expr::bin(BinOp::Mul, times(a, *l), *r),
        node => Expr::bin(BinOp::Mul, a, Expr::new(node)),
    }
}

/// A common integer factor of the coefficients (`-2 - 2 gamma` → `-2`, `1 + gamma`): the
/// smallest magnitude when every coefficient is an integer multiple of it, signed like the
/// lowest-degree term; and the polynomial divided by it.
fn content(p: Poly) -> (f64, Poly) {
    let lead = p
        .iter()
        .min_by_key(|(m, _)| m.iter().map(|(_, n)| n.abs()).sum::<i32>())
        .map_or(1.0, |(_, c)| c.v.signum());
    let min = p.values().map(|c| c.v.abs()).fold(f64::INFINITY, f64::min);
    let integer = p.values().all(|c| {
        let r = c.v.abs() / min;
        r <= MAX_CONTENT_RATIO && r.fract() == 0.0
    });
    let g = if integer { lead * min } else { lead };
    if num_eq(g, 1.0) {
        return (1.0, p);
    }
    (g, scale(p, 1.0 / g))
}

/// The monomial's numerator and denominator as products (`None` for 1).
fn mono_parts(m: &Mono, atoms: &[Expr]) -> (Option<Expr>, Option<Expr>) {
    let mut factors: Vec<(usize, i32)> = m.clone();
    // Plain identifiers first, alphabetically (`gamma * phi * exp(x)`); the rest in order.
    factors.sort_by(|&(a, _), &(b, _)| match (&atoms[a].node, &atoms[b].node) {
        (Node::Var(x), Node::Var(y)) => x.cmp(y),
        (Node::Var(_), _) => std::cmp::Ordering::Less,
        (_, Node::Var(_)) => std::cmp::Ordering::Greater,
        _ => a.cmp(&b),
    });
    let (mut num, mut den): (Option<Expr>, Option<Expr>) = (None, None);
    for (i, n) in factors {
        let slot = if n > 0 { &mut num } else { &mut den };
        let f = power_expr(atoms[i].clone(), f64::from(n.abs()));
        *slot = Some(match slot.take() {
            None => f,
            Some(acc) => Expr::bin(BinOp::Mul, acc, f),
        });
    }
    (num, den)
}

/// The monomial as an expression (`None` for 1).
fn mono_expr(m: &Mono, atoms: &[Expr]) -> Option<Expr> {
    match mono_parts(m, atoms) {
        (n, None) => n,
        (n, Some(d)) => Some(Expr::bin(
            BinOp::Div,
            n.unwrap_or_else(|| Expr::num(1.0)),
            d,
        )),
    }
}
