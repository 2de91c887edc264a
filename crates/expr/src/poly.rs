//! Exact detection of polynomials in one variable by symbolic expansion into coefficients.

use super::{small_int, BinOp, Expr, Node};

/// Highest degree expanded into coefficients.
pub(super) const MAX_DEGREE: usize = 32;

/// Coefficients (ascending powers of `var`), or `None` if `e` is not a polynomial in
/// `var` with finite numeric coefficients (other identifiers make it `None` too).
pub(super) fn to_poly(e: &Expr, var: &str) -> Option<Vec<f64>> {
    let p = match &e.node {
        Node::Num(v) => vec![*v],
        Node::Var(name) => {
            if name == var {
                vec![0.0, 1.0]
            } else {
                return None;
            }
        }
        Node::Neg(a) => to_poly(a, var)?.into_iter().map(|c| -c).collect(),
        Node::Call(f, a) => {
            let a = to_poly(a, var)?;
            if a.len() != 1 {
                return None;
            }
            vec![f.apply(a[0])]
        }
        Node::Bin(op, a, b) => {
            let pa = to_poly(a, var)?;
            let pb = to_poly(b, var)?;
            match op {
                BinOp::Add => add(&pa, &pb, 1.0),
                BinOp::Sub => add(&pa, &pb, -1.0),
                BinOp::Mul => mul(&pa, &pb)?,
                BinOp::Div => {
                    if pb.len() != 1 {
                        return None;
                    }
                    pa.iter().map(|c| c / pb[0]).collect()
                }
                BinOp::Pow => {
                    if pb.len() != 1 {
                        return None;
                    }
                    if pa.len() == 1 {
                        vec![super::pow_num(pa[0], pb[0])]
                    } else {
                        let n = small_int(pb[0])?;
                        if n < 0 || (n as usize) * (pa.len() - 1) > MAX_DEGREE {
                            return None;
                        }
                        let mut acc = vec![1.0];
                        for _ in 0..n {
                            acc = mul(&acc, &pa)?;
                        }
                        acc
                    }
                }
            }
        }
    };
    if p.iter().all(|c| c.is_finite()) {
        Some(trim(p))
    } else {
        None
    }
}

fn trim(mut p: Vec<f64>) -> Vec<f64> {
    while p.len() > 1 && p.last().is_some_and(|&c| c == 0.0) {
        p.pop();
    }
    p
}

fn add(a: &[f64], b: &[f64], sb: f64) -> Vec<f64> {
    let n = a.len().max(b.len());
    (0..n)
        .map(|i| {
            let x = a.get(i).copied().unwrap_or(0.0);
            let y = b.get(i).copied().unwrap_or(0.0);
            if sb > 0.0 {
                x + y
            } else {
                x - y
            }
        })
        .collect()
}

fn mul(a: &[f64], b: &[f64]) -> Option<Vec<f64>> {
    if a.len() + b.len() - 2 > MAX_DEGREE {
        return None;
    }
    let mut r = vec![0.0; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            r[i + j] += x * y;
        }
    }
    Some(r)
}

/// Horner evaluation of ascending coefficients.
#[inline(always)]
pub(super) fn horner(c: &[f64], x: f64) -> f64 {
    let Some((&last, rest)) = c.split_last() else {
        return 0.0;
    };
    let mut acc = last;
    for &k in rest.iter().rev() {
        acc = acc * x + k;
    }
    acc
}

/// Largest tolerated ratio of sum |c_k| to the smallest |p| on a fine grid of (0, 1): the
/// relative rounding error of Horner's rule on the expanded coefficients is about eps times
/// it. Expanding 1 + 1e12 (phi - 0.3)^2 gives coefficients of 1e11 that cancel to 1 at
/// phi = 0.3 (ratio 1e12, errors of 1e-4); such sums stay as written. 1e6 keeps the error
/// of an expanded factor below 1e-10 relative.
pub(super) const EXPANSION_COND_MAX: f64 = 1e6;
/// Grid of the conditioning check: fine enough to see a cancellation region of width 1e-3.
const COND_GRID: usize = 1024;

/// Whether evaluating `p` by Horner's rule on its expanded coefficients is accurate on
/// [0, 1] (see [`EXPANSION_COND_MAX`]); a polynomial with a zero on the grid is accepted
/// (its error near the root is the root's own conditioning, the same written either way).
#[allow(clippy::float_cmp)] // signs and exact zeros
pub(super) fn well_conditioned(p: &[f64]) -> bool {
    let s: f64 = p.iter().map(|c| c.abs()).sum();
    let mut m = f64::INFINITY;
    let mut sign = 0.0;
    for i in 1..COND_GRID {
        let v = horner(p, i as f64 / COND_GRID as f64);
        if v == 0.0 || (sign != 0.0 && v.signum() != sign) {
            return true;
        }
        sign = v.signum();
        m = m.min(v.abs());
    }
    s <= EXPANSION_COND_MAX * m
}
