//! Truncated Taylor series ("jets") for forward-mode differentiation on a tape.
//!
//! A [`Jet`] holds the Taylor coefficients `c_k = f^(k)(x) / k!`, k = 0..=3, of a quantity
//! computed from the variable; every tape operation maps jets to jets by the standard
//! recurrences (Griewank & Walther, *Evaluating Derivatives*, 2nd ed., ch. 13), so F, F',
//! F'' and F''' of a formula cost a fixed multiple of evaluating F alone, however large the
//! symbolic derivatives would be.
//!
//! The recurrences are generic over a [`Scalar`]: `f64` for values, and the outward-rounded
//! intervals of [`crate::interval`] for rigorous enclosures of the derivatives over a whole
//! interval of the variable.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// Arithmetic the jet recurrences need.
pub trait Scalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// A constant.
    fn cst(c: f64) -> Self;
    /// Natural logarithm.
    fn ln(self) -> Self;
    /// Exponential.
    fn exp(self) -> Self;
    /// Square root.
    fn sqrt(self) -> Self;
    /// Sine.
    fn sin(self) -> Self;
    /// Cosine.
    fn cos(self) -> Self;
    /// Hyperbolic tangent.
    fn tanh(self) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// Sign with sign(0) = 0 (for intervals: the set of signs taken).
    fn sign(self) -> Self;
    /// Integer power.
    fn powi(self, n: i32) -> Self;
    /// Real power with a real exponent.
    fn powf(self, b: Self) -> Self;
    /// Whether the set of values may contain 0, where `abs` has a kink and `sign` a jump.
    /// A point value never does: at a single point the symbolic rules `(abs u)' = sign(u) u'`
    /// and `sign' = 0` are what is evaluated. An interval containing 0 does.
    fn may_vanish(self) -> bool {
        false
    }
    /// The value that bounds nothing (for a derivative with a Dirac part, an enclosure has
    /// no finite bound). Only enclosures ([`Scalar::may_vanish`] true) ask for it.
    fn unbounded() -> Self {
        Self::cst(f64::NAN)
    }
}

impl Scalar for f64 {
    #[inline]
    fn cst(c: f64) -> f64 {
        c
    }
    #[inline]
    fn ln(self) -> f64 {
        f64::ln(self)
    }
    #[inline]
    fn exp(self) -> f64 {
        f64::exp(self)
    }
    #[inline]
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    #[inline]
    fn sin(self) -> f64 {
        f64::sin(self)
    }
    #[inline]
    fn cos(self) -> f64 {
        f64::cos(self)
    }
    #[inline]
    fn tanh(self) -> f64 {
        f64::tanh(self)
    }
    #[inline]
    fn abs(self) -> f64 {
        f64::abs(self)
    }
    #[inline]
    fn sign(self) -> f64 {
        super::sign(self)
    }
    #[inline]
    fn powi(self, n: i32) -> f64 {
        f64::powi(self, n)
    }
    #[inline]
    fn powf(self, b: f64) -> f64 {
        f64::powf(self, b)
    }
}

/// Order of the jets: coefficients 0..=3, for F, F', F'', F'''.
pub const JET_LEN: usize = 4;

/// Taylor coefficients `c[k] = f^(k) / k!` of one quantity, k = 0..=3.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jet<S> {
    /// The coefficients.
    pub c: [S; JET_LEN],
}

impl<S: Scalar> Jet<S> {
    /// A constant.
    #[inline]
    pub fn constant(v: S) -> Self {
        let z = S::cst(0.0);
        Jet { c: [v, z, z, z] }
    }

    /// The independent variable at `x`.
    #[inline]
    pub fn variable(x: S) -> Self {
        let z = S::cst(0.0);
        Jet {
            c: [x, S::cst(1.0), z, z],
        }
    }

    /// The derivatives `f, f', f'', f'''` (coefficients times k!).
    #[inline]
    pub fn derivatives(&self) -> [S; JET_LEN] {
        [
            self.c[0],
            self.c[1],
            self.c[2] * S::cst(2.0),
            self.c[3] * S::cst(6.0),
        ]
    }

    #[inline]
    fn map2(self, o: Self, f: impl Fn(S, S) -> S) -> Self {
        Jet {
            c: [
                f(self.c[0], o.c[0]),
                f(self.c[1], o.c[1]),
                f(self.c[2], o.c[2]),
                f(self.c[3], o.c[3]),
            ],
        }
    }

    /// Sum.
    #[inline]
    pub fn plus(self, o: Self) -> Self {
        self.map2(o, |a, b| a + b)
    }

    /// Difference.
    #[inline]
    pub fn minus(self, o: Self) -> Self {
        self.map2(o, |a, b| a - b)
    }

    /// Negation.
    #[inline]
    pub fn negate(self) -> Self {
        Jet {
            c: self.c.map(|a| -a),
        }
    }

    /// Times a scalar.
    #[inline]
    pub fn scale(self, s: S) -> Self {
        Jet {
            c: self.c.map(|a| a * s),
        }
    }

    /// Product: the Cauchy product, truncated.
    #[inline]
    pub fn times(self, o: Self) -> Self {
        let (a, b) = (self.c, o.c);
        Jet {
            c: [
                a[0] * b[0],
                a[0] * b[1] + a[1] * b[0],
                a[0] * b[2] + a[1] * b[1] + a[2] * b[0],
                a[0] * b[3] + a[1] * b[2] + a[2] * b[1] + a[3] * b[0],
            ],
        }
    }

    /// Quotient: c_k = (a_k - sum_{j=1..k} b_j c_{k-j}) / b_0.
    #[inline]
    pub fn over(self, o: Self) -> Self {
        let (a, b) = (self.c, o.c);
        let c0 = a[0] / b[0];
        let c1 = (a[1] - b[1] * c0) / b[0];
        let c2 = (a[2] - b[1] * c1 - b[2] * c0) / b[0];
        let c3 = (a[3] - b[1] * c2 - b[2] * c1 - b[3] * c0) / b[0];
        Jet {
            c: [c0, c1, c2, c3],
        }
    }

    /// The composition g(self) given the derivatives g(a0), g'(a0), g''(a0), g'''(a0) of an
    /// outer function: Faà di Bruno to third order.
    #[inline]
    fn compose(self, g: [S; JET_LEN]) -> Self {
        let a = self.c;
        let half = S::cst(0.5);
        let sixth = S::cst(1.0 / 6.0);
        Jet {
            c: [
                g[0],
                g[1] * a[1],
                g[1] * a[2] + half * g[2] * a[1] * a[1],
                g[1] * a[3] + g[2] * a[1] * a[2] + sixth * g[3] * a[1] * a[1] * a[1],
            ],
        }
    }

    /// e^self.
    #[inline]
    pub fn exp(self) -> Self {
        let e = self.c[0].exp();
        self.compose([e, e, e, e])
    }

    /// ln(self).
    #[inline]
    pub fn ln(self) -> Self {
        let x = self.c[0];
        let r = S::cst(1.0) / x;
        let r2 = r * r;
        self.compose([x.ln(), r, -r2, S::cst(2.0) * r2 * r])
    }

    /// sqrt(self).
    #[inline]
    pub fn sqrt(self) -> Self {
        let x = self.c[0];
        let s = x.sqrt();
        // s' = 1/(2 s), s'' = -1/(4 s^3), s''' = 3/(8 s^5)
        let r = S::cst(1.0) / s;
        let r3 = r * r * r;
        self.compose([
            s,
            S::cst(0.5) * r,
            S::cst(-0.25) * r3,
            S::cst(0.375) * r3 * r * r,
        ])
    }

    /// sin(self).
    #[inline]
    pub fn sin(self) -> Self {
        let (s, c) = (self.c[0].sin(), self.c[0].cos());
        self.compose([s, c, -s, -c])
    }

    /// cos(self).
    #[inline]
    pub fn cos(self) -> Self {
        let (s, c) = (self.c[0].sin(), self.c[0].cos());
        self.compose([c, -s, -c, s])
    }

    /// tanh(self): t' = 1 - t^2, t'' = -2 t t', t''' = -2 (t'^2 + t t'').
    #[inline]
    pub fn tanh(self) -> Self {
        let t = self.c[0].tanh();
        let d1 = S::cst(1.0) - t * t;
        let d2 = S::cst(-2.0) * t * d1;
        let d3 = S::cst(-2.0) * (d1 * d1 + t * d2);
        self.compose([t, d1, d2, d3])
    }

    /// |self|: sign(a0) times the jet, as the symbolic rule `(abs u)' = sign(u) u'`. For an
    /// enclosure over a set where u may vanish, the first derivative's enclosure (the sign
    /// is [-1, 1]) holds both one-sided values, but F'' carries a Dirac part at the kink: the
    /// second and third coefficients are unbounded, so no proof of (2.13) passes a kink.
    #[inline]
    pub fn abs(self) -> Self {
        let s = self.c[0].sign();
        let (c2, c3) = if self.c[0].may_vanish() {
            (S::unbounded(), S::unbounded())
        } else {
            (s * self.c[2], s * self.c[3])
        };
        Jet {
            c: [self.c[0].abs(), s * self.c[1], c2, c3],
        }
    }

    /// sign(self): piecewise constant, derivatives zero (as the symbolic `sign' = 0`). For an
    /// enclosure over a set where the argument may vanish, sign jumps there: every derivative
    /// coefficient is unbounded, so no proof of (2.13) passes a jump.
    #[inline]
    pub fn sign(self) -> Self {
        let v = self.c[0].sign();
        if self.c[0].may_vanish() {
            Jet {
                c: [v, S::unbounded(), S::unbounded(), S::unbounded()],
            }
        } else {
            Jet::constant(v)
        }
    }

    /// self^n for an integer n, by repeated multiplication (exact at a0 = 0, unlike the
    /// logarithmic form).
    #[inline]
    pub fn powi(self, n: i32) -> Self {
        let mut base = self;
        let mut k = n.unsigned_abs();
        let mut acc = Jet::constant(S::cst(1.0));
        while k > 0 {
            if k & 1 == 1 {
                acc = acc.times(base);
            }
            k >>= 1;
            if k > 0 {
                base = base.times(base);
            }
        }
        if n < 0 {
            Jet::constant(S::cst(1.0)).over(acc)
        } else {
            acc
        }
    }

    /// self^b for a constant real b: g = x^b, g' = b x^(b-1), ...
    #[inline]
    pub fn powf_const(self, b: f64) -> Self {
        let x = self.c[0];
        let bs = S::cst(b);
        self.compose([
            x.powf(bs),
            bs * x.powf(S::cst(b - 1.0)),
            S::cst(b * (b - 1.0)) * x.powf(S::cst(b - 2.0)),
            S::cst(b * (b - 1.0) * (b - 2.0)) * x.powf(S::cst(b - 3.0)),
        ])
    }

    /// self^b for a jet exponent: exp(b ln self).
    #[inline]
    pub fn powf(self, b: Self) -> Self {
        b.times(self.ln()).exp()
    }

    /// A polynomial with ascending coefficients `p` evaluated at this jet (Horner).
    #[inline]
    pub fn horner(self, p: &[f64]) -> Self {
        let Some((&last, rest)) = p.split_last() else {
            return Jet::constant(S::cst(0.0));
        };
        let mut acc = Jet::constant(S::cst(last));
        for &k in rest.iter().rev() {
            acc = acc.times(self);
            acc.c[0] = acc.c[0] + S::cst(k);
        }
        acc
    }
}
