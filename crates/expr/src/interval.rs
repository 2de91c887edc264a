//! Outward-rounded interval arithmetic for rigorous enclosures of a formula and its
//! derivatives over a whole interval of phi (through [`crate::Jet`] on a
//! [`crate::TaylorTape`]).
//!
//! Own implementation rather than a crate: the validation needs only the operations of the
//! tape (about twenty), with a policy a general crate does not have (an undefined value, e.g.
//! ln of a negative number or division by an interval containing 0, becomes the whole line,
//! which the validation reads as "not proven here" and subdivides); and the maintained
//! interval crates either need a C library (MPFR) or set the FPU rounding mode, which is not
//! portable Rust. Every arithmetic result is rounded outward by one ulp with
//! [`f64::next_down`]/[`f64::next_up`], which encloses the exact result since IEEE
//! arithmetic rounds to nearest (error at most half an ulp). The elementary functions of the
//! platform library are not correctly rounded but are accurate to about one ulp (glibc
//! documents at most 1-2 ulps for exp, ln, sin, cos, tanh, pow); their results are widened
//! by [`LIBM_ULPS`] ulps on each side.

use std::ops::{Add, Div, Mul, Neg, Sub};

use crate::Scalar;

/// Ulps by which a result of the platform's exp, ln, sin, cos, tanh, sqrt or pow is widened
/// on each side: twice the documented worst case of glibc's libm (2 ulps) for these.
pub const LIBM_ULPS: u32 = 4;

/// A closed interval `[lo, hi]` of reals, possibly unbounded; never NaN (an undefined
/// result is [`Interval::ENTIRE`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
}

#[inline]
fn dn(x: f64) -> f64 {
    x.next_down()
}

#[inline]
fn up(x: f64) -> f64 {
    x.next_up()
}

/// Round a sum down: a sum that is exactly 0 is exact (x + y = 0 only for y = -x, and
/// gradual underflow makes every other sum of floats non-zero), anything else one ulp.
#[inline]
#[allow(clippy::float_cmp)] // exact zero
fn sum_dn(x: f64) -> f64 {
    if x == 0.0 {
        0.0
    } else {
        x.next_down()
    }
}

#[inline]
#[allow(clippy::float_cmp)] // exact zero
fn sum_up(x: f64) -> f64 {
    if x == 0.0 {
        0.0
    } else {
        x.next_up()
    }
}

fn dn_k(mut x: f64, k: u32) -> f64 {
    for _ in 0..k {
        x = x.next_down();
    }
    x
}

fn up_k(mut x: f64, k: u32) -> f64 {
    for _ in 0..k {
        x = x.next_up();
    }
    x
}

impl Interval {
    /// The whole real line: the enclosure of anything, and of an undefined value.
    pub const ENTIRE: Interval = Interval {
        lo: f64::NEG_INFINITY,
        hi: f64::INFINITY,
    };

    /// `[lo, hi]`; [`Interval::ENTIRE`] if either is NaN or `lo > hi`.
    #[inline]
    pub fn new(lo: f64, hi: f64) -> Interval {
        if lo <= hi {
            Interval { lo, hi }
        } else {
            Interval::ENTIRE
        }
    }

    /// The single point `x`.
    #[inline]
    pub fn point(x: f64) -> Interval {
        Interval::new(x, x)
    }

    /// Both bounds finite.
    #[inline]
    pub fn is_bounded(self) -> bool {
        self.lo.is_finite() && self.hi.is_finite()
    }

    /// Whether `x` lies in the interval.
    #[inline]
    pub fn contains(self, x: f64) -> bool {
        self.lo <= x && x <= self.hi
    }

    /// Midpoint (finite intervals).
    #[inline]
    pub fn mid(self) -> f64 {
        0.5 * (self.lo + self.hi)
    }

    /// Width.
    #[inline]
    pub fn width(self) -> f64 {
        self.hi - self.lo
    }

    /// Smallest interval containing both.
    #[inline]
    pub fn hull(self, o: Interval) -> Interval {
        Interval::new(self.lo.min(o.lo), self.hi.max(o.hi))
    }

    /// Intersection, or `None` when disjoint.
    #[inline]
    pub fn intersect(self, o: Interval) -> Option<Interval> {
        let (lo, hi) = (self.lo.max(o.lo), self.hi.min(o.hi));
        (lo <= hi).then_some(Interval { lo, hi })
    }

    /// Outward rounding of a computed `[lo, hi]` by `k` ulps (NaN gives ENTIRE).
    #[inline]
    fn widen(lo: f64, hi: f64, k: u32) -> Interval {
        Interval::new(dn_k(lo, k), up_k(hi, k))
    }

    /// Hull of four endpoint products (or quotients) `(value, exact)`, each rounded outward
    /// unless exact (a zero from a zero operand is exact, any other zero may be an
    /// underflow).
    #[allow(clippy::float_cmp)] // exact zeros
    fn from_products(p: [(f64, bool); 4]) -> Interval {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for (v, exact) in p {
            // 0 * inf = 0 here: a bound 0 times an unbounded factor contributes 0.
            let (v, exact) = if v.is_nan() { (0.0, true) } else { (v, exact) };
            let (l, h) = if exact && v == 0.0 {
                (v, v)
            } else {
                (dn(v), up(v))
            };
            lo = lo.min(l);
            hi = hi.max(h);
        }
        Interval::new(lo, hi)
    }

    /// Monotone increasing function `f` of the platform library, widened.
    fn increasing(self, f: fn(f64) -> f64) -> Interval {
        Interval::widen(f(self.lo), f(self.hi), LIBM_ULPS)
    }
}

impl Add for Interval {
    type Output = Interval;
    #[inline]
    fn add(self, o: Interval) -> Interval {
        Interval::new(sum_dn(self.lo + o.lo), sum_up(self.hi + o.hi))
    }
}

impl Sub for Interval {
    type Output = Interval;
    #[inline]
    fn sub(self, o: Interval) -> Interval {
        Interval::new(sum_dn(self.lo - o.hi), sum_up(self.hi - o.lo))
    }
}

impl Neg for Interval {
    type Output = Interval;
    #[inline]
    fn neg(self) -> Interval {
        Interval {
            lo: -self.hi,
            hi: -self.lo,
        }
    }
}

impl Mul for Interval {
    type Output = Interval;
    #[inline]
    #[allow(clippy::float_cmp)] // exact zeros
    fn mul(self, o: Interval) -> Interval {
        let m = |a: f64, b: f64| (a * b, a == 0.0 || b == 0.0);
        Interval::from_products([
            m(self.lo, o.lo),
            m(self.lo, o.hi),
            m(self.hi, o.lo),
            m(self.hi, o.hi),
        ])
    }
}

impl Div for Interval {
    type Output = Interval;
    #[inline]
    #[allow(clippy::float_cmp)] // exact zeros
    fn div(self, o: Interval) -> Interval {
        if o.contains(0.0) {
            return Interval::ENTIRE;
        }
        let q = |a: f64, b: f64| (a / b, a == 0.0);
        Interval::from_products([
            q(self.lo, o.lo),
            q(self.lo, o.hi),
            q(self.hi, o.lo),
            q(self.hi, o.hi),
        ])
    }
}

/// Does `[lo, hi]` contain a point `c + 2 pi k` for an integer k? Decided with a margin, so
/// that rounding in the division can only add a point, never miss one.
fn contains_periodic(x: Interval, c: f64) -> bool {
    let tau = std::f64::consts::TAU;
    let margin = 1e-9;
    let k_lo = ((x.lo - c) / tau - margin).ceil();
    let k_hi = ((x.hi - c) / tau + margin).floor();
    k_lo <= k_hi
}

impl Scalar for Interval {
    #[inline]
    fn cst(c: f64) -> Interval {
        Interval::point(c)
    }

    fn ln(self) -> Interval {
        if self.lo <= 0.0 {
            return Interval::ENTIRE;
        }
        self.increasing(f64::ln)
    }

    fn exp(self) -> Interval {
        let r = self.increasing(f64::exp);
        Interval::new(r.lo.max(0.0), r.hi)
    }

    fn sqrt(self) -> Interval {
        if self.lo < 0.0 {
            return Interval::ENTIRE;
        }
        let r = self.increasing(f64::sqrt);
        Interval::new(r.lo.max(0.0), r.hi)
    }

    fn sin(self) -> Interval {
        if !self.is_bounded() || self.width() >= std::f64::consts::TAU {
            return Interval::new(-1.0, 1.0);
        }
        let h = std::f64::consts::FRAC_PI_2;
        let (a, b) = (self.lo.sin(), self.hi.sin());
        let r = Interval::widen(a.min(b), a.max(b), LIBM_ULPS);
        let hi = if contains_periodic(self, h) {
            1.0
        } else {
            r.hi.min(1.0)
        };
        let lo = if contains_periodic(self, -h) {
            -1.0
        } else {
            r.lo.max(-1.0)
        };
        Interval::new(lo, hi)
    }

    fn cos(self) -> Interval {
        if !self.is_bounded() || self.width() >= std::f64::consts::TAU {
            return Interval::new(-1.0, 1.0);
        }
        let (a, b) = (self.lo.cos(), self.hi.cos());
        let r = Interval::widen(a.min(b), a.max(b), LIBM_ULPS);
        let hi = if contains_periodic(self, 0.0) {
            1.0
        } else {
            r.hi.min(1.0)
        };
        let lo = if contains_periodic(self, std::f64::consts::PI) {
            -1.0
        } else {
            r.lo.max(-1.0)
        };
        Interval::new(lo, hi)
    }

    fn tanh(self) -> Interval {
        let r = self.increasing(f64::tanh);
        Interval::new(r.lo.max(-1.0), r.hi.min(1.0))
    }

    fn abs(self) -> Interval {
        if self.lo >= 0.0 {
            self
        } else if self.hi <= 0.0 {
            -self
        } else {
            Interval::new(0.0, (-self.lo).max(self.hi))
        }
    }

    fn sign(self) -> Interval {
        let s = |x: f64| crate::Scalar::sign(x);
        Interval::new(s(self.lo), s(self.hi))
    }

    fn may_vanish(self) -> bool {
        self.contains(0.0)
    }

    fn unbounded() -> Interval {
        Interval::ENTIRE
    }

    fn powi(self, n: i32) -> Interval {
        if n == 0 {
            return Interval::point(1.0);
        }
        // Repeated squaring in interval arithmetic: exact enclosure, and x^2 of an
        // interval around 0 stays non-negative.
        let mut base = self;
        let mut k = n.unsigned_abs();
        let mut acc: Option<Interval> = None;
        while k > 0 {
            if k & 1 == 1 {
                acc = Some(match acc {
                    None => base,
                    Some(a) => a * base,
                });
            }
            k >>= 1;
            if k > 0 {
                base = sqr(base);
            }
        }
        let acc = acc.expect("n != 0 has a set bit");
        if n < 0 {
            Interval::point(1.0) / acc
        } else {
            acc
        }
    }

    // A point exponent is one whose bounds are the same number, exactly.
    #[allow(clippy::float_cmp)]
    fn powf(self, b: Interval) -> Interval {
        // Real exponent with a point exponent (the tape's constant powers): x^b monotone on
        // x >= 0; anything else through exp(b ln x).
        if b.lo == b.hi && self.lo >= 0.0 {
            let e = b.lo;
            let (a, c) = (self.lo.powf(e), self.hi.powf(e));
            let (lo, hi) = if e >= 0.0 { (a, c) } else { (c, a) };
            let r = Interval::widen(lo, hi, LIBM_ULPS);
            return Interval::new(r.lo.max(0.0), r.hi);
        }
        (b * self.ln()).exp()
    }
}

/// x^2 without the dependency problem of x * x.
fn sqr(x: Interval) -> Interval {
    let a = x.abs();
    Interval::new(dn(a.lo * a.lo).max(0.0), up(a.hi * a.hi))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{parse, TaylorTape};

    /// Every enclosure must contain the f64 values at sample points of the box (which are
    /// within an ulp or so of the exact values; the enclosure is widened by at least that).
    fn check(src: &str, boxes: &[(f64, f64)]) {
        let e = parse(src, &["phi"]).unwrap().simplify();
        let t = TaylorTape::compile(&e, "phi").unwrap();
        for &(a, b) in boxes {
            let enc = t.eval_jet(Interval::new(a, b)).derivatives();
            for i in 0..=64 {
                let x = a + (b - a) * i as f64 / 64.0;
                let v = t.eval(x);
                for k in 0..4 {
                    if v[k].is_finite() {
                        assert!(
                            enc[k].contains(v[k]),
                            "{src} on [{a}, {b}]: order {k} at {x}: {} not in {:?}",
                            v[k],
                            enc[k]
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn enclosures_contain_the_values() {
        let boxes = [
            (0.0, 1.0),
            (0.0, 1e-3),
            (0.3, 0.31),
            (0.999, 1.0),
            (0.5, 0.5),
        ];
        for src in [
            "phi * (1 - phi) * (1 - 0.9 * phi)",
            "phi * (1 - phi) * exp(-300 * phi)",
            "sin(pi * phi)",
            "cos(7 * phi) * phi",
            "phi * (1 - phi) * tanh(5 * (phi - 0.4))",
            "sqrt(phi + 0.01) * (1 - phi)",
            "phi * (1 - phi) / (1 + phi^2)",
            "abs(phi - 0.5) * phi",
            "pow(phi + 1, 2.5) - 1",
            "ln(1 + phi) * (1 - phi)",
            "phi^7 - 3 * phi^4",
            "(phi + 1)^phi",
        ] {
            check(src, &boxes);
        }
    }

    #[test]
    fn undefined_and_unbounded_values_are_entire() {
        let e = parse("1 / (phi - 0.3)", &["phi"]).unwrap();
        let t = TaylorTape::compile(&e, "phi").unwrap();
        let enc = t.eval_jet(Interval::new(0.25, 0.35)).derivatives();
        assert!(!enc[0].is_bounded());
        let enc = t.eval_jet(Interval::new(0.4, 0.5)).derivatives();
        assert!(enc.iter().all(|v| v.is_bounded()));
        assert!(!Interval::new(-1.0, 1.0).ln().is_bounded());
        assert!(!Interval::new(-1.0, 1.0).sqrt().is_bounded());
        assert_eq!(Interval::new(f64::NAN, 1.0), Interval::ENTIRE);
    }

    #[test]
    #[allow(clippy::float_cmp)] // exact bounds are the point of the test
    fn rounding_is_outward() {
        let x = Interval::point(0.1) + Interval::point(0.2);
        assert!(x.lo < 0.30000000000000004 && x.hi >= 0.30000000000000004);
        // 1e-200 * 1e-200 underflows to 0 in f64; the enclosure keeps the positive value.
        let p = Interval::point(1e-200) * Interval::point(1e-200);
        assert!(p.hi > 0.0);
        let s = Interval::new(-2.0, 3.0).powi(2);
        assert_eq!(s.lo, 0.0);
        assert!(s.hi >= 9.0);
        let s = Interval::new(1.0, 2.0).sin();
        assert!(s.hi == 1.0 && s.lo <= 1f64.sin());
    }
}
