//! Pair laws g(phi): compiled evaluation with exact partial derivatives, and their
//! validation on the simplex.
//!
//! A pair law is a formula in `phi_s`, `phi_l` (the pair's small and large species),
//! `phi_NAME` (any species) and the mixture's parameters. Once the parameters are set it is
//! one of three kinds, chosen for speed and for the strength of its validation:
//!
//! * **constant** (`g = 1`, Gray & Ancey's linear theory, or any formula without a
//!   concentration): no evaluation at all; validated by its value (finite, > 0);
//! * **one variable** (a single identifier, e.g. the cubic's `1 - gamma * phi_s`): g and
//!   dg/dphi compiled together into a [`Tape`]; validated by **interval arithmetic**
//!   ([`segflux_expr::interval`] through a [`TaylorTape`]): adaptive bisection of [0, 1]
//!   proves g finite everywhere and > 0 inside, with g >= 0 within
//!   [`END_ZERO_RTOL`] of its size on the end boxes (a law such as `1 - phi_s` may vanish
//!   where its variable is 1, where the pair flux vanishes anyway). Every value of the
//!   variable is a concentration on the simplex, and every concentration in [0, 1] occurs,
//!   so this is a proof over the whole simplex;
//! * **general** (several identifiers): the expression engine's tape compiles one variable
//!   only, so g and its exact symbolic partial derivatives are evaluated by the tree walk
//!   of [`Expr::eval`], and validated by **dense sampling** of the simplex: every point of
//!   the lattice `phi = k / M` (k in N^N, sum k = M) with the largest M for which the
//!   lattice has at most [`LAW_SAMPLE_POINTS`] points (M = 198 for three species, 61 for
//!   four, 30 for five), where g must be finite and >= 0, > 0 where both species of the pair
//!   are present, and every partial derivative finite there. Interval enclosures in several
//!   variables are not available from the expression engine, so this is a sampled check,
//!   not a proof: a feature narrower than 1/M (a spike of width 1e-3) can pass it.

use segflux_expr::enclosure::{MAX_BOXES, MIN_BOX_WIDTH};
use segflux_expr::Interval;
use segflux_expr::{Expr, Tape, TaylorTape};
use segflux_generic::analysis::END_ZERO_RTOL;

use crate::error::{composition_text, Error, Result};

/// Largest number of lattice points at which a general (several-variable) pair law is
/// sampled: ~20 000 tree-walk evaluations of g and its partials take a few milliseconds
/// per pair in a debug build, and give a lattice spacing of 1/198 for three species and 1/47 for four.
pub const LAW_SAMPLE_POINTS: usize = 20_000;

/// Points of [0, 1] at which a one-variable law's size (its largest |value|) is sampled for
/// the end-box tolerance of the interval proof.
const SIZE_SAMPLES: usize = 64;

/// Identifiers of a general law up to this many are passed to the tree walk from a stack
/// buffer (more use a heap vector).
const STACK_VARS: usize = 16;

/// How a pair law is evaluated.
#[derive(Debug, Clone)]
pub(crate) enum LawKind {
    /// g is this number.
    Constant(f64),
    /// g depends on one species' concentration; the tape computes [g, dg/dphi].
    Single {
        /// The species.
        species: usize,
        /// Outputs g and its derivative.
        tape: Tape,
    },
    /// g depends on several identifiers (possibly several naming one species).
    General {
        /// g.
        expr: Expr,
        /// Identifier names and the species each stands for.
        vars: Vec<(String, usize)>,
        /// Per species with a non-zero partial: d g / d phi_j (sum over the identifiers of
        /// that species).
        partials: Vec<(usize, Expr)>,
    },
}

/// A pair law with parameters set.
#[derive(Debug, Clone)]
pub(crate) struct Law {
    pub(crate) kind: LawKind,
    /// The formula after substitution, for messages and output.
    pub(crate) text: String,
}

/// The gradient of g returned by [`Law::eval_grad`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Grad {
    /// All partials are zero.
    Zero,
    /// Only d g / d phi_j is non-zero: (j, value).
    One(usize, f64),
    /// The partials were written into the caller's buffer (zero where not listed).
    Dense,
}

impl Law {
    /// Classify and compile `g` (parameters substituted); `vars` maps each identifier that
    /// may occur to its species.
    pub(crate) fn compile(g: Expr, vars: &[(String, usize)]) -> std::result::Result<Law, String> {
        let text = g.to_string();
        if let Some(c) = g.as_number() {
            return Ok(Law {
                kind: LawKind::Constant(c),
                text,
            });
        }
        let used: Vec<(String, usize)> = vars
            .iter()
            .filter(|(n, _)| g.depends_on(n))
            .cloned()
            .collect();
        if used.len() == 1 {
            let (name, species) = &used[0];
            let dg = g.diff(name);
            let tape = Tape::compile(&[g.clone(), dg], name).map_err(|e| e.to_string())?;
            return Ok(Law {
                kind: LawKind::Single {
                    species: *species,
                    tape,
                },
                text,
            });
        }
        let mut partials: Vec<(usize, Expr)> = Vec::new();
        for (name, species) in &used {
            let d = g.diff(name);
            match partials.iter_mut().find(|(j, _)| j == species) {
                Some((_, sum)) => *sum = (sum.clone() + d).simplify(),
                None => partials.push((*species, d)),
            }
        }
        partials.retain(|(_, d)| d.as_number().is_none_or(|v| v != 0.0));
        Ok(Law {
            kind: LawKind::General {
                expr: g,
                vars: used,
                partials,
            },
            text,
        })
    }

    /// Whether g is a constant, and which.
    pub(crate) fn constant(&self) -> Option<f64> {
        match self.kind {
            LawKind::Constant(c) => Some(c),
            _ => None,
        }
    }

    /// g at the composition `phi` (concentrations clamped to [0, 1] first, so that a
    /// reconstruction's rounding never takes a formula outside its domain).
    #[inline]
    pub(crate) fn eval(&self, phi: &[f64]) -> f64 {
        match &self.kind {
            LawKind::Constant(c) => *c,
            LawKind::Single { species, tape } => {
                let mut out = [0.0; 2];
                tape.eval(phi[*species].clamp(0.0, 1.0), &mut out);
                out[0]
            }
            LawKind::General { expr, vars, .. } => with_vars(vars, phi, |v| expr.eval(v)),
        }
    }

    /// g and its partial derivatives in the concentrations at `phi`. For [`Grad::Dense`]
    /// the partials are written into `grad` (length N, zeroed here first).
    #[inline]
    pub(crate) fn eval_grad(&self, phi: &[f64], grad: &mut [f64]) -> (f64, Grad) {
        match &self.kind {
            LawKind::Constant(c) => (*c, Grad::Zero),
            LawKind::Single { species, tape } => {
                let mut out = [0.0; 2];
                tape.eval(phi[*species].clamp(0.0, 1.0), &mut out);
                (out[0], Grad::One(*species, out[1]))
            }
            LawKind::General {
                expr,
                vars,
                partials,
            } => with_vars(vars, phi, |v| {
                grad.iter_mut().for_each(|g| *g = 0.0);
                for (j, d) in partials {
                    grad[*j] = d.eval(v);
                }
                (expr.eval(v), Grad::Dense)
            }),
        }
    }
}

/// Call `f` with the identifier values of a general law at `phi` (clamped to [0, 1]).
#[inline]
fn with_vars<T>(vars: &[(String, usize)], phi: &[f64], f: impl FnOnce(&[(&str, f64)]) -> T) -> T {
    if vars.len() <= STACK_VARS {
        let mut buf: [(&str, f64); STACK_VARS] = [("", 0.0); STACK_VARS];
        for (b, (n, j)) in buf.iter_mut().zip(vars) {
            *b = (n.as_str(), phi[*j].clamp(0.0, 1.0));
        }
        f(&buf[..vars.len()])
    } else {
        let v: Vec<(&str, f64)> = vars
            .iter()
            .map(|(n, j)| (n.as_str(), phi[*j].clamp(0.0, 1.0)))
            .collect();
        f(&v)
    }
}

/// The pair being validated, for messages.
pub(crate) struct PairContext<'a> {
    pub(crate) mixture: &'a str,
    pub(crate) pair: String,
    pub(crate) species: &'a [String],
    pub(crate) large: usize,
    pub(crate) small: usize,
}

impl PairContext<'_> {
    fn not_positive(&self, law: &Law, phi: &[f64], value: f64) -> Error {
        Error::PairLawNotPositive {
            pair: self.pair.clone(),
            formula: law.text.clone(),
            composition: composition_text(self.species, phi),
            value,
        }
    }
}

/// Validate a law on the simplex (see the [module docs](self) for what is proven and what
/// is sampled).
pub(crate) fn validate(law: &Law, g_expr: &Expr, ctx: &PairContext) -> Result<()> {
    let n = ctx.species.len();
    match &law.kind {
        LawKind::Constant(c) => {
            if !(c.is_finite() && *c > 0.0) {
                let mut phi = vec![0.0; n];
                phi[ctx.large] = 0.5;
                phi[ctx.small] = 0.5;
                return Err(ctx.not_positive(law, &phi, *c));
            }
            Ok(())
        }
        LawKind::Single { species, .. } => {
            let name = single_name(g_expr, ctx, *species);
            let taylor = TaylorTape::compile(g_expr, &name).map_err(|e| Error::BadMixture {
                mixture: ctx.mixture.to_string(),
                message: format!("cannot compile the pair law `{}`: {e}", law.text),
            })?;
            prove_single(law, &taylor, &name, *species, ctx)
        }
        LawKind::General { .. } => sample_general(law, ctx),
    }
}

/// The identifier a one-variable law is written in.
fn single_name(g: &Expr, ctx: &PairContext, species: usize) -> String {
    for cand in [
        "phi_s".to_string(),
        "phi_l".to_string(),
        format!("phi_{}", ctx.species[species]),
    ] {
        if g.depends_on(&cand) {
            return cand;
        }
    }
    format!("phi_{}", ctx.species[species])
}

/// A composition that has concentration `x` of `species` and is otherwise as mixed as the
/// pair allows (for messages about a one-variable law): the rest shared equally by the
/// pair's other member, or by all other species.
fn composition_with(ctx: &PairContext, species: usize, x: f64) -> Vec<f64> {
    let n = ctx.species.len();
    let mut phi = vec![0.0; n];
    phi[species] = x;
    let others: Vec<usize> = if species == ctx.large || species == ctx.small {
        vec![if species == ctx.large {
            ctx.small
        } else {
            ctx.large
        }]
    } else {
        vec![ctx.large, ctx.small]
    };
    for &o in &others {
        phi[o] = (1.0 - x) / others.len() as f64;
    }
    phi
}

/// Interval proof for a one-variable law: g finite on [0, 1] and > 0 inside, >= 0 within
/// [`END_ZERO_RTOL`] of its size on end boxes narrower than [`MIN_BOX_WIDTH`]; the
/// derivative finite at the midpoint of every box examined (where it is not, the Jacobian
/// has no finite value there).
#[allow(clippy::float_cmp)] // boxes touch the ends 0 and 1 exactly (bisection of [0, 1])
fn prove_single(
    law: &Law,
    taylor: &TaylorTape,
    name: &str,
    species: usize,
    ctx: &PairContext,
) -> Result<()> {
    let size = (0..=SIZE_SAMPLES)
        .map(|i| taylor.eval(i as f64 / SIZE_SAMPLES as f64)[0].abs())
        .filter(|v| v.is_finite())
        .fold(0.0f64, f64::max);
    let tol = END_ZERO_RTOL * size;
    let unproven = |lo: f64, hi: f64, reason: &str| Error::PairLawNotProven {
        pair: ctx.pair.clone(),
        formula: law.text.clone(),
        variable: name.to_string(),
        lo,
        hi,
        reason: reason.to_string(),
    };
    let mut stack = vec![(0.0f64, 1.0f64)];
    let mut boxes = 0usize;
    while let Some((a, b)) = stack.pop() {
        boxes += 1;
        if boxes > MAX_BOXES {
            return Err(unproven(
                a,
                b,
                &format!("the subdivision budget of {MAX_BOXES} boxes ran out"),
            ));
        }
        let m = 0.5 * (a + b);
        let [gm, dgm, ..] = taylor.eval(m);
        if !(gm.is_finite() && gm > 0.0) {
            return Err(ctx.not_positive(law, &composition_with(ctx, species, m), gm));
        }
        if !dgm.is_finite() {
            return Err(Error::PairLawDerivative {
                pair: ctx.pair.clone(),
                formula: law.text.clone(),
                variable: name.to_string(),
                composition: composition_text(ctx.species, &composition_with(ctx, species, m)),
                value: dgm,
            });
        }
        let g = taylor.eval_jet(Interval::new(a, b)).c[0];
        let at_end = a == 0.0 || b == 1.0;
        if g.is_bounded() && (g.lo > 0.0 || (at_end && b - a < MIN_BOX_WIDTH && g.lo >= -tol)) {
            continue;
        }
        if b - a < MIN_BOX_WIDTH {
            let reason = if g.is_bounded() {
                "g > 0 could not be shown there (g may touch zero)"
            } else {
                "g has no finite bound there (a pole, or a value that is not defined)"
            };
            return Err(unproven(a, b, reason));
        }
        stack.push((m, b));
        stack.push((a, m));
    }
    // The ends themselves: finite (the boxes above enclose them, but a value that is not
    // defined at an end is reported by its value here).
    for x in [0.0, 1.0] {
        let v = taylor.eval(x)[0];
        if !(v.is_finite() && v >= -tol) {
            return Err(ctx.not_positive(law, &composition_with(ctx, species, x), v));
        }
    }
    Ok(())
}

/// The simplex lattice spacing 1/M used for `n` species: the largest M with at most
/// [`LAW_SAMPLE_POINTS`] points (C(M + n - 1, n - 1) of them).
pub fn lattice_divisions(n: usize, max_points: usize) -> usize {
    let mut m = 1usize;
    while lattice_points(n, m + 1) <= max_points as u128 {
        m += 1;
        if m > 1_000_000 {
            break;
        }
    }
    m
}

/// C(m + n - 1, n - 1): the number of compositions k / m of n species.
pub fn lattice_points(n: usize, m: usize) -> u128 {
    let k = n.saturating_sub(1) as u128;
    let mut c: u128 = 1;
    for i in 1..=k {
        c = c * (m as u128 + i) / i;
        if c > u64::MAX as u128 {
            return c;
        }
    }
    c
}

/// Call `f` for every lattice composition k / m of `n` species (k >= 0, sum k = m).
pub fn for_each_lattice_point(n: usize, m: usize, mut f: impl FnMut(&[f64])) {
    let mut k = vec![0usize; n];
    let mut phi = vec![0.0; n];
    if n == 0 {
        return;
    }
    if n == 1 {
        f(&[1.0]);
        return;
    }
    // Enumerate k_0..k_{n-2} with partial sums <= m; k_{n-1} = m - sum.
    fn rec(
        depth: usize,
        n: usize,
        left: usize,
        m: usize,
        k: &mut [usize],
        phi: &mut [f64],
        f: &mut dyn FnMut(&[f64]),
    ) {
        if depth == n - 1 {
            k[depth] = left;
            for (p, &ki) in phi.iter_mut().zip(k.iter()) {
                *p = ki as f64 / m as f64;
            }
            f(phi);
            return;
        }
        for v in 0..=left {
            k[depth] = v;
            rec(depth + 1, n, left - v, m, k, phi, f);
        }
    }
    rec(0, n, m, m, &mut k, &mut phi, &mut f);
}

/// Sampled check of a general law on the lattice.
fn sample_general(law: &Law, ctx: &PairContext) -> Result<()> {
    let n = ctx.species.len();
    let m = lattice_divisions(n, LAW_SAMPLE_POINTS);
    let mut grad = vec![0.0; n];
    let mut err: Option<Error> = None;
    for_each_lattice_point(n, m, |phi| {
        if err.is_some() {
            return;
        }
        let (g, _) = law.eval_grad(phi, &mut grad);
        let both = phi[ctx.large] > 0.0 && phi[ctx.small] > 0.0;
        if !(g.is_finite() && (g > 0.0 || (!both && g >= 0.0))) {
            err = Some(ctx.not_positive(law, phi, g));
            return;
        }
        if both {
            if let Some(j) = grad.iter().position(|d| !d.is_finite()) {
                err = Some(Error::PairLawDerivative {
                    pair: ctx.pair.clone(),
                    formula: law.text.clone(),
                    variable: format!("phi_{}", ctx.species[j]),
                    composition: composition_text(ctx.species, phi),
                    value: grad[j],
                });
            }
        }
    });
    err.map_or(Ok(()), Err)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lattice_counts_and_divisions() {
        assert_eq!(lattice_points(3, 2), 6);
        assert_eq!(lattice_points(2, 10), 11);
        assert_eq!(lattice_divisions(3, LAW_SAMPLE_POINTS), 198);
        assert_eq!(lattice_divisions(4, LAW_SAMPLE_POINTS), 47);
        assert_eq!(lattice_divisions(5, LAW_SAMPLE_POINTS), 23);
        let mut count = 0;
        let mut worst = 0.0f64;
        for_each_lattice_point(4, 7, |phi| {
            count += 1;
            worst = worst.max((phi.iter().sum::<f64>() - 1.0).abs());
            assert!(phi.iter().all(|&p| (0.0..=1.0).contains(&p)));
        });
        assert_eq!(count as u128, lattice_points(4, 7));
        assert!(worst < 1e-15);
    }
}
