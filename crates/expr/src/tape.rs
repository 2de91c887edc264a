//! Compiled evaluation of several single-variable expressions at once.
//!
//! Two back ends, chosen at compile time:
//! * **polynomial**: every output is `scale * Π pᵢ(x)^kᵢ` with each `pᵢ` a polynomial
//!   (found by exact symbolic expansion of the sums in the formula). Products are kept
//!   factored, so `phi * (1 - phi)` still vanishes exactly at `phi = 1`; each factor is
//!   evaluated by Horner's rule. No registers, no dispatch on opcodes.
//! * **register tape**: a flat list of operations in static single assignment form,
//!   common subexpressions shared across outputs (hash-consing), sums that are polynomials
//!   in the variable fused into one Horner operation, integer powers by `powi`. Registers
//!   live in a fixed-size stack buffer (a `Vec` only for very long tapes).

use std::collections::HashMap;

use super::jet::{Jet, Scalar};
use super::poly::{horner, to_poly, well_conditioned};
use super::{pow_num, small_int, BinOp, Expr, Func, Node};

/// Why a [`Tape`] could not be compiled.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TapeError {
    /// The outputs still contain identifiers other than the tape variable.
    #[error("identifiers other than `{var}` must be substituted before compiling: {}", names.join(", "))]
    Unbound {
        /// The tape variable.
        var: String,
        /// The offending identifiers, sorted.
        names: Vec<String>,
    },
}

/// A compiled program computing several outputs of one variable; see the
/// [module docs](super). Cheap to clone, `Send + Sync`, no allocation in [`Tape::eval`].
#[derive(Clone, Debug)]
pub struct Tape {
    pub(super) n_out: usize,
    pub(super) prog: Prog,
}

#[derive(Clone, Debug)]
pub(super) enum Prog {
    Packed(Box<Packed>),
    Poly(PolyProg),
    Regs(RegProg),
}

#[derive(Clone, Debug)]
pub(super) struct PolyProg {
    /// All factors, output after output.
    factors: Vec<PolyFactor>,
    /// `(scale, number of factors)` per output.
    outs: Vec<(f64, u32)>,
    /// Coefficients of factors of degree above [`INLINE`] - 1.
    long: Vec<f64>,
}

/// Small polynomial program: up to [`PACK_OUT`] outputs, each `scale * h[..]` a product of
/// cubic (or lower) factors, all factors in one flat array of at most [`PACK_LANES`]
/// lanes, output after output. Only the lanes in use are evaluated (for the cubic's F, F',
/// F'': 3 + 1 + 1 = 5 Horner evaluations instead of a padded 4 x 3 block).
#[derive(Clone, Debug)]
pub(super) struct Packed {
    c: [[f64; INLINE]; PACK_LANES],
    scale: [f64; PACK_OUT],
    /// Lanes in use.
    lanes: usize,
    /// `[start, end)` lanes of each output.
    ranges: [(u8, u8); PACK_OUT],
    /// `Some(k)` when there are three outputs shaped like F, F', F'' of a polynomial in
    /// factored form: the first a product of lanes 0..k, the others one lane each. That
    /// shape gets a fully unrolled evaluation.
    k11: Option<usize>,
}

const PACK_OUT: usize = 4;
const PACK_LANES: usize = 12;
/// Largest factor count of the unrolled F, F', F'' shape.
const K11_MAX: usize = 6;

impl Packed {
    fn new(prog: &PolyProg) -> Option<Packed> {
        if prog.outs.len() > PACK_OUT {
            return None;
        }
        let mut c = [[0.0; INLINE]; PACK_LANES];
        let mut scale = [0.0; PACK_OUT];
        let mut ranges = [(0u8, 0u8); PACK_OUT];
        let mut lane = 0usize;
        let mut fs = prog.factors.iter();
        for (o, &(sc, count)) in prog.outs.iter().enumerate() {
            scale[o] = sc;
            let start = lane;
            for f in fs.by_ref().take(count as usize) {
                if f.len as usize > INLINE {
                    return None;
                }
                for _ in 0..f.pow {
                    if lane == PACK_LANES {
                        return None;
                    }
                    c[lane] = f.c;
                    lane += 1;
                }
            }
            ranges[o] = (start as u8, lane as u8);
        }
        let n_out = prog.outs.len();
        let k = ranges[0].1 as usize;
        let k11 = (n_out == 3
            && ranges[0].0 == 0
            && (1..=K11_MAX).contains(&k)
            && ranges[1] == (k as u8, k as u8 + 1)
            && ranges[2] == (k as u8 + 1, k as u8 + 2))
            .then_some(k);
        Some(Packed {
            c,
            scale,
            lanes: lane,
            ranges,
            k11,
        })
    }

    /// F, F', F'' shape: `out[0] = s0 h_0 .. h_{K-1}`, `out[1] = s1 h_K`, `out[2] = s2 h_{K+1}`.
    #[inline(always)]
    fn eval_k11<const K: usize>(&self, x: f64, out: &mut [f64]) {
        let horner = |c: &[f64; INLINE]| ((c[3] * x + c[2]) * x + c[1]) * x + c[0];
        let mut p = self.scale[0];
        for c in &self.c[..K] {
            p *= horner(c);
        }
        out[0] = p;
        out[1] = self.scale[1] * horner(&self.c[K]);
        out[2] = self.scale[2] * horner(&self.c[K + 1]);
    }

    #[inline]
    fn eval(&self, x: f64, out: &mut [f64]) {
        match self.k11 {
            Some(1) => return self.eval_k11::<1>(x, out),
            Some(2) => return self.eval_k11::<2>(x, out),
            Some(3) => return self.eval_k11::<3>(x, out),
            Some(4) => return self.eval_k11::<4>(x, out),
            Some(5) => return self.eval_k11::<5>(x, out),
            Some(6) => return self.eval_k11::<6>(x, out),
            _ => {}
        }
        // One monomorphised body per lane count, so the Horner loop is unrolled.
        match self.lanes {
            0 => self.eval_lanes::<0>(x, out),
            1 => self.eval_lanes::<1>(x, out),
            2 => self.eval_lanes::<2>(x, out),
            3 => self.eval_lanes::<3>(x, out),
            4 => self.eval_lanes::<4>(x, out),
            5 => self.eval_lanes::<5>(x, out),
            6 => self.eval_lanes::<6>(x, out),
            7 => self.eval_lanes::<7>(x, out),
            8 => self.eval_lanes::<8>(x, out),
            9 => self.eval_lanes::<9>(x, out),
            10 => self.eval_lanes::<10>(x, out),
            11 => self.eval_lanes::<11>(x, out),
            _ => self.eval_lanes::<PACK_LANES>(x, out),
        }
    }

    // The loops of the evaluations below index instead of zipping iterators: this is
    // the innermost code of every finite-volume step and fit, and in the unoptimised and
    // opt-level-1 builds that run the tests, `zip` and its length arithmetic stay
    // out-of-line calls (they were 28 % of a finite-volume refinement study's time).
    #[inline(always)]
    fn eval_lanes<const L: usize>(&self, x: f64, out: &mut [f64]) {
        let mut h = [1.0; L];
        let mut l = 0;
        while l < L {
            let c = &self.c[l];
            // Zero-padded coefficients: for finite x the padded Horner steps are exact.
            h[l] = ((c[3] * x + c[2]) * x + c[1]) * x + c[0];
            l += 1;
        }
        let n_out = least(out.len(), PACK_OUT);
        let mut o = 0;
        while o < n_out {
            let (a, b) = self.ranges[o];
            let mut acc = self.scale[o];
            let mut l = a as usize;
            while l < b as usize {
                acc *= h[l];
                l += 1;
            }
            out[o] = acc;
            o += 1;
        }
    }
}

/// The smaller of two lengths; `usize::min` is an out-of-line call at opt-level 1.
#[inline(always)]
fn least(a: usize, b: usize) -> usize {
    if a < b {
        a
    } else {
        b
    }
}

/// Coefficients stored inline up to this count (degree 3).
const INLINE: usize = 4;

/// One factor `p(x)^pow`.
#[derive(Clone, Copy, Debug)]
struct PolyFactor {
    /// Ascending coefficients when `len <= INLINE`, else `[start, ..]` into `long`.
    c: [f64; INLINE],
    len: u32,
    pow: u32,
}

impl PolyFactor {
    #[inline(always)]
    fn eval(&self, x: f64, long: &[f64]) -> f64 {
        let c = &self.c;
        // Inline coefficients are zero-padded: for finite x, `0 * x + c = c` exactly, so
        // the padded Horner steps change nothing.
        let h = if self.len as usize <= INLINE {
            ((c[3] * x + c[2]) * x + c[1]) * x + c[0]
        } else {
            let start = c[0] as usize;
            horner(&long[start..start + self.len as usize], x)
        };
        match self.pow {
            1 => h,
            2 => h * h,
            n => h.powi(n as i32),
        }
    }
}

#[derive(Clone, Copy, Debug)]
pub(super) enum Op {
    Const(f64),
    Var,
    Add(u32, u32),
    Sub(u32, u32),
    Mul(u32, u32),
    Div(u32, u32),
    Neg(u32),
    Sqr(u32),
    Powi(u32, i32),
    Powf(u32, u32),
    Ln(u32),
    Exp(u32),
    Sqrt(u32),
    Sin(u32),
    Cos(u32),
    Tanh(u32),
    Abs(u32),
    Sign(u32),
    /// Polynomial in the variable: `coeffs[start..start + len]`.
    Horner(u32, u32),
}

#[derive(Clone, Debug)]
pub(super) struct RegProg {
    pub(super) ops: Vec<Op>,
    coeffs: Vec<f64>,
    outs: Vec<u32>,
}

impl Tape {
    /// Compile `outputs`, all functions of `var` alone (substitute parameters first with
    /// [`Expr::substitute`]). Fails naming any other identifier still present.
    pub fn compile(outputs: &[Expr], var: &str) -> Result<Tape, TapeError> {
        let mut names: Vec<String> = outputs
            .iter()
            .flat_map(|e| e.identifiers())
            .filter(|n| n != var)
            .collect();
        names.sort();
        names.dedup();
        if !names.is_empty() {
            return Err(TapeError::Unbound {
                var: var.to_string(),
                names,
            });
        }
        let prog = match compile_poly(outputs, var) {
            Some(p) => match Packed::new(&p) {
                Some(packed) => Prog::Packed(Box::new(packed)),
                None => Prog::Poly(p),
            },
            None => Prog::Regs(compile_regs(outputs, var)),
        };
        Ok(Tape {
            n_out: outputs.len(),
            prog,
        })
    }

    /// Number of outputs.
    pub fn outputs(&self) -> usize {
        self.n_out
    }

    /// Whether the polynomial back end was chosen (every output a polynomial in the
    /// variable).
    pub fn is_polynomial(&self) -> bool {
        matches!(self.prog, Prog::Poly(_) | Prog::Packed(_))
    }

    /// Evaluate all outputs at `x` into `out`. Meant for finite `x` (the polynomial back
    /// end pads factors with zero coefficients, which turn into NaN at infinite `x`).
    ///
    /// # Panics
    /// If `out.len() != self.outputs()`.
    #[inline]
    pub fn eval(&self, x: f64, out: &mut [f64]) {
        assert_eq!(out.len(), self.n_out, "Tape::eval: wrong output length");
        match &self.prog {
            Prog::Packed(p) => p.eval(x, out),
            Prog::Poly(p) => p.eval(x, out),
            Prog::Regs(r) => match r.ops.len() {
                0..=16 => r.run_fixed::<16>(x, out),
                17..=64 => r.run_fixed::<64>(x, out),
                65..=256 => r.run_fixed::<256>(x, out),
                n => {
                    let mut regs = vec![0.0; n];
                    r.exec(&mut regs, x, out);
                }
            },
        }
    }

    /// Evaluate the single output of a one-output tape.
    ///
    /// # Panics
    /// If the tape does not have exactly one output.
    #[inline]
    pub fn eval1(&self, x: f64) -> f64 {
        let mut out = [0.0];
        self.eval(x, &mut out);
        out[0]
    }
}

impl PolyProg {
    #[inline]
    fn eval(&self, x: f64, out: &mut [f64]) {
        const SMALL: usize = 12;
        // Index loops, as in `Packed::eval_lanes` (and for the same reason).
        let (factors, outs) = (&self.factors, &self.outs);
        let n_out = least(out.len(), outs.len());
        if factors.len() <= SMALL {
            // All factors first (independent, so they pipeline), then the products.
            let mut h = [0.0; SMALL];
            let mut k = 0;
            while k < factors.len() {
                h[k] = factors[k].eval(x, &self.long);
                k += 1;
            }
            let (mut o, mut k) = (0, 0);
            while o < n_out {
                let (scale, count) = outs[o];
                let end = least(k + count as usize, factors.len());
                let mut acc = scale;
                while k < end {
                    acc *= h[k];
                    k += 1;
                }
                out[o] = acc;
                o += 1;
            }
        } else {
            let (mut o, mut k) = (0, 0);
            while o < n_out {
                let (scale, count) = outs[o];
                let end = least(k + count as usize, factors.len());
                let mut acc = scale;
                while k < end {
                    acc *= factors[k].eval(x, &self.long);
                    k += 1;
                }
                out[o] = acc;
                o += 1;
            }
        }
    }
}

impl RegProg {
    #[inline(never)]
    fn run_fixed<const N: usize>(&self, x: f64, out: &mut [f64]) {
        let mut regs = [0.0; N];
        self.exec(&mut regs[..self.ops.len()], x, out);
    }

    #[inline]
    fn exec(&self, regs: &mut [f64], x: f64, out: &mut [f64]) {
        // Index loops, as in `Packed::eval_lanes` (and for the same reason).
        let ops = &self.ops;
        let mut i = 0;
        while i < ops.len() {
            let r = |k: u32| regs[k as usize];
            let v = match ops[i] {
                Op::Const(c) => c,
                Op::Var => x,
                Op::Add(a, b) => r(a) + r(b),
                Op::Sub(a, b) => r(a) - r(b),
                Op::Mul(a, b) => r(a) * r(b),
                Op::Div(a, b) => r(a) / r(b),
                Op::Neg(a) => -r(a),
                Op::Sqr(a) => r(a) * r(a),
                Op::Powi(a, n) => r(a).powi(n),
                Op::Powf(a, b) => r(a).powf(r(b)),
                Op::Ln(a) => r(a).ln(),
                Op::Exp(a) => r(a).exp(),
                Op::Sqrt(a) => r(a).sqrt(),
                Op::Sin(a) => r(a).sin(),
                Op::Cos(a) => r(a).cos(),
                Op::Tanh(a) => r(a).tanh(),
                Op::Abs(a) => r(a).abs(),
                Op::Sign(a) => super::sign(r(a)),
                Op::Horner(s, l) => horner(&self.coeffs[s as usize..(s + l) as usize], x),
            };
            regs[i] = v;
            i += 1;
        }
        let mut o = 0;
        while o < least(out.len(), self.outs.len()) {
            out[o] = regs[self.outs[o] as usize];
            o += 1;
        }
    }
}

/// One formula compiled for forward-mode Taylor propagation: [`TaylorTape::eval`] gives F,
/// F', F'', F''' at a point for a fixed multiple (about ten) of the cost of F alone, so
/// its cost is linear in the size of the formula whatever the size of its symbolic
/// derivatives. The same program evaluates over intervals ([`TaylorTape::eval_jet`]).
#[derive(Clone, Debug)]
pub struct TaylorTape {
    prog: RegProg,
}

impl TaylorTape {
    /// Compile `e`, a function of `var` alone.
    pub fn compile(e: &Expr, var: &str) -> Result<TaylorTape, TapeError> {
        let mut names: Vec<String> = e.identifiers().into_iter().filter(|n| n != var).collect();
        if !names.is_empty() {
            names.sort();
            return Err(TapeError::Unbound {
                var: var.to_string(),
                names,
            });
        }
        // No fusion of polynomial sums into Horner form here: over an interval, Horner's
        // rule on expanded coefficients overestimates badly (1 + 1e12 (phi - 0.3)^2 expands
        // into coefficients of 1e11 that cancel to 1), while the formula as written keeps
        // the square of a difference, which interval arithmetic encloses tightly.
        Ok(TaylorTape {
            prog: compile_regs_with(std::slice::from_ref(e), var, false),
        })
    }

    /// Number of operations of the program.
    pub fn len(&self) -> usize {
        self.prog.ops.len()
    }

    /// Whether the program is empty (never: a formula has at least one operation).
    pub fn is_empty(&self) -> bool {
        self.prog.ops.is_empty()
    }

    /// `[F, F', F'', F''']` at `x`.
    pub fn eval(&self, x: f64) -> [f64; 4] {
        self.eval_jet(x).derivatives()
    }

    /// The jet of the output at the point (or interval) `x`.
    pub fn eval_jet<S: Scalar>(&self, x: S) -> Jet<S> {
        let xj = Jet::variable(x);
        let ops = &self.prog.ops;
        let mut regs: Vec<Jet<S>> = Vec::with_capacity(ops.len());
        for op in ops {
            let r = |k: u32| regs[k as usize];
            let v = match *op {
                Op::Const(c) => Jet::constant(S::cst(c)),
                Op::Var => xj,
                Op::Add(a, b) => r(a).plus(r(b)),
                Op::Sub(a, b) => r(a).minus(r(b)),
                Op::Mul(a, b) => r(a).times(r(b)),
                Op::Div(a, b) => r(a).over(r(b)),
                Op::Neg(a) => r(a).negate(),
                Op::Sqr(a) => r(a).times(r(a)),
                Op::Powi(a, n) => r(a).powi(n),
                Op::Powf(a, b) => match ops[b as usize] {
                    Op::Const(c) => r(a).powf_const(c),
                    _ => r(a).powf(r(b)),
                },
                Op::Ln(a) => r(a).ln(),
                Op::Exp(a) => r(a).exp(),
                Op::Sqrt(a) => r(a).sqrt(),
                Op::Sin(a) => r(a).sin(),
                Op::Cos(a) => r(a).cos(),
                Op::Tanh(a) => r(a).tanh(),
                Op::Abs(a) => r(a).abs(),
                Op::Sign(a) => r(a).sign(),
                Op::Horner(s, l) => xj.horner(&self.prog.coeffs[s as usize..(s + l) as usize]),
            };
            regs.push(v);
        }
        regs[self.prog.outs[0] as usize]
    }
}

// ---------------------------------------------------------------------------------------
// Polynomial back end

fn compile_poly(outputs: &[Expr], var: &str) -> Option<PolyProg> {
    let mut prog = PolyProg {
        factors: Vec::new(),
        outs: Vec::new(),
        long: Vec::new(),
    };
    for e in outputs {
        let mut fs = Vec::new();
        let scale = factorize(e, var, 1, &mut fs)?;
        for (p, pow) in &fs {
            let mut c = [0.0; INLINE];
            if p.len() <= INLINE {
                c[..p.len()].copy_from_slice(p);
            } else {
                c[0] = prog.long.len() as f64;
                prog.long.extend_from_slice(p);
            }
            prog.factors.push(PolyFactor {
                c,
                len: p.len() as u32,
                pow: *pow,
            });
        }
        prog.outs.push((scale, fs.len() as u32));
    }
    Some(prog)
}

/// Write `e^pow` as `scale * Π p(x)^k`, pushing the factors; returns the scale.
fn factorize(e: &Expr, var: &str, pow: u32, fs: &mut Vec<(Vec<f64>, u32)>) -> Option<f64> {
    match &e.node {
        Node::Bin(BinOp::Mul, a, b) => {
            let sa = factorize(a, var, pow, fs)?;
            Some(sa * factorize(b, var, pow, fs)?)
        }
        Node::Neg(a) => Some(pow_num(-1.0, pow as f64) * factorize(a, var, pow, fs)?),
        Node::Bin(BinOp::Pow, a, b)
            if b.as_number().and_then(small_int).is_some_and(|n| n >= 0) =>
        {
            let n = small_int(b.as_number()?)? as u32;
            if n == 0 {
                // x^0 = 1 even where x is not finite: same as pow_num.
                return Some(1.0);
            }
            factorize(a, var, pow.checked_mul(n)?, fs)
        }
        Node::Bin(BinOp::Div, a, b) if !b.depends_on(var) => {
            let d = b.eval(&[]);
            Some(factorize(a, var, pow, fs)? / pow_num(d, pow as f64))
        }
        _ => {
            let p = to_poly(e, var).filter(|p| p.len() <= 2 || well_conditioned(p))?;
            if p.len() == 1 {
                Some(pow_num(p[0], pow as f64))
            } else {
                fs.push((p, pow));
                Some(1.0)
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// Register back end

struct Compiler<'a> {
    var: &'a str,
    /// Fuse sums that are polynomials in the variable into one Horner operation.
    fuse_polys: bool,
    ops: Vec<Op>,
    coeffs: Vec<f64>,
    seen: HashMap<(u8, u64, u64), u32>,
    polys: HashMap<Vec<u64>, (u32, u32)>,
}

pub(super) fn compile_regs(outputs: &[Expr], var: &str) -> RegProg {
    compile_regs_with(outputs, var, true)
}

fn compile_regs_with(outputs: &[Expr], var: &str, fuse_polys: bool) -> RegProg {
    let mut c = Compiler {
        var,
        fuse_polys,
        ops: Vec::new(),
        coeffs: Vec::new(),
        seen: HashMap::new(),
        polys: HashMap::new(),
    };
    let outs = outputs.iter().map(|e| c.node(e)).collect();
    RegProg {
        ops: c.ops,
        coeffs: c.coeffs,
        outs,
    }
}

impl Compiler<'_> {
    /// Emit `op` unless an identical operation exists already; returns its register.
    fn emit(&mut self, op: Op) -> u32 {
        let key = op_key(op);
        if let Some(&r) = self.seen.get(&key) {
            return r;
        }
        let r = self.ops.len() as u32;
        self.ops.push(op);
        self.seen.insert(key, r);
        r
    }

    fn node(&mut self, e: &Expr) -> u32 {
        if !e.depends_on(self.var) {
            return self.emit(Op::Const(e.eval(&[])));
        }
        match &e.node {
            Node::Num(v) => self.emit(Op::Const(*v)),
            Node::Var(_) => self.emit(Op::Var),
            Node::Neg(a) => {
                let a = self.node(a);
                self.emit(Op::Neg(a))
            }
            Node::Bin(op, a, b) => {
                if self.fuse_polys && matches!(op, BinOp::Add | BinOp::Sub) {
                    if let Some(p) = to_poly(e, self.var).filter(|p| well_conditioned(p)) {
                        return self.horner(p);
                    }
                }
                if *op == BinOp::Pow && !b.depends_on(self.var) {
                    let n = b.eval(&[]);
                    let ra = self.node(a);
                    return match small_int(n) {
                        Some(2) => self.emit(Op::Sqr(ra)),
                        Some(k) => self.emit(Op::Powi(ra, k)),
                        None => {
                            let rb = self.emit(Op::Const(n));
                            self.emit(Op::Powf(ra, rb))
                        }
                    };
                }
                let ra = self.node(a);
                let rb = self.node(b);
                self.emit(match op {
                    BinOp::Add => Op::Add(ra, rb),
                    BinOp::Sub => Op::Sub(ra, rb),
                    BinOp::Mul => Op::Mul(ra, rb),
                    BinOp::Div => Op::Div(ra, rb),
                    BinOp::Pow => Op::Powf(ra, rb),
                })
            }
            Node::Call(f, a) => {
                let a = self.node(a);
                self.emit(match f {
                    Func::Ln => Op::Ln(a),
                    Func::Exp => Op::Exp(a),
                    Func::Sqrt => Op::Sqrt(a),
                    Func::Sin => Op::Sin(a),
                    Func::Cos => Op::Cos(a),
                    Func::Tanh => Op::Tanh(a),
                    Func::Abs => Op::Abs(a),
                    Func::Sign => Op::Sign(a),
                })
            }
        }
    }

    fn horner(&mut self, p: Vec<f64>) -> u32 {
        match p.len() {
            1 => return self.emit(Op::Const(p[0])),
            // 0 + 1*x is exactly x.
            2 if p[0] == 0.0 && p[1].to_bits() == 1f64.to_bits() => return self.emit(Op::Var),
            _ => {}
        }
        let key: Vec<u64> = p.iter().map(|c| c.to_bits()).collect();
        let (s, l) = match self.polys.get(&key) {
            Some(&sl) => sl,
            None => {
                let sl = (self.coeffs.len() as u32, p.len() as u32);
                self.coeffs.extend_from_slice(&p);
                self.polys.insert(key, sl);
                sl
            }
        };
        self.emit(Op::Horner(s, l))
    }
}

/// Structural key of an operation for hash-consing.
fn op_key(op: Op) -> (u8, u64, u64) {
    let u = |a: u32| a as u64;
    match op {
        Op::Const(c) => (0, c.to_bits(), 0),
        Op::Var => (1, 0, 0),
        Op::Add(a, b) => (2, u(a), u(b)),
        Op::Sub(a, b) => (3, u(a), u(b)),
        Op::Mul(a, b) => (4, u(a), u(b)),
        Op::Div(a, b) => (5, u(a), u(b)),
        Op::Neg(a) => (6, u(a), 0),
        Op::Sqr(a) => (7, u(a), 0),
        Op::Powi(a, n) => (8, u(a), n as u32 as u64),
        Op::Powf(a, b) => (9, u(a), u(b)),
        Op::Ln(a) => (10, u(a), 0),
        Op::Exp(a) => (11, u(a), 0),
        Op::Sqrt(a) => (12, u(a), 0),
        Op::Sin(a) => (13, u(a), 0),
        Op::Cos(a) => (14, u(a), 0),
        Op::Tanh(a) => (15, u(a), 0),
        Op::Abs(a) => (16, u(a), 0),
        Op::Sign(a) => (17, u(a), 0),
        Op::Horner(s, l) => (18, u(s), u(l)),
    }
}
