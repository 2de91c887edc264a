//! Rigorous searches on [0, 1] by interval arithmetic: the global maximum and every sign
//! change of the second derivative of a function g that can enclose g, g', g'', g''' over
//! a whole interval ([`Enclose`]; a [`crate::TaylorTape`] evaluated on
//! [`Interval`] jets is one), so that features much narrower than any sampling grid
//! (widths of 1e-6 and below) are neither missed nor reported twice.
//!
//! Enclosures on a box X with midpoint m are the intersection of the natural interval
//! extension with the second-order Taylor form g(m) + g'(m)(X - m) + g''(X)(X - m)^2 / 2
//! (and likewise for g', g''), which converges quadratically as boxes shrink ([`tight`]).
//! Boxes that may hold a root of g' (or g'') are pruned by the interval Newton operator.

use crate::interval::Interval;
use crate::Scalar;

/// Most boxes examined by each search. A smooth function needs a few hundred; each narrow
/// feature adds about 2 log2(1/width) ~ 100 boxes per decade of narrowness. At ~1 us a box
/// this bounds each search to ~50 ms.
pub const MAX_BOXES: usize = 50_000;
/// Boxes narrower than this are not split: below it, rounding in the enclosures (relative
/// ~1e-16 of values that vary by |g'| * width) stops the bisection from making progress.
pub const MIN_BOX_WIDTH: f64 = 1e-13;
/// Ulp steps of the final hill climb of [`maximum`] in each direction.
const MAX_ULP_STEPS: usize = 64;

/// A function g of one variable on [0, 1] that evaluates itself and its first two
/// derivatives at a point and encloses itself and its first three derivatives on an
/// interval.
pub trait Enclose {
    /// g(x).
    fn value(&self, x: f64) -> f64;
    /// g'(x).
    fn d1(&self, x: f64) -> f64;
    /// g''(x).
    fn d2(&self, x: f64) -> f64;
    /// Rigorous enclosures of `[g, g', g'', g''']` over every x in `x`, or `None` where the
    /// function has none.
    fn enclose(&self, x: Interval) -> Option<[Interval; 4]>;
}

/// Enclosures of g, g', g'', g''' on `[a, b]`, tightened by the Taylor forms at the midpoint.
pub fn tight<G: Enclose + ?Sized>(g: &G, a: f64, b: f64) -> Option<[Interval; 4]> {
    tight_and_mid(g, a, b).map(|(e, _)| e)
}

/// [`tight`], and the enclosures at the midpoint it used (for the interval Newton step).
#[allow(clippy::float_cmp)] // a box of one point is exactly that
fn tight_and_mid<G: Enclose + ?Sized>(
    g: &G,
    a: f64,
    b: f64,
) -> Option<([Interval; 4], [Interval; 4])> {
    let x = Interval::new(a, b);
    let j = g.enclose(x)?;
    if a == b {
        return Some((j, j));
    }
    let m = 0.5 * (a + b);
    let p = g.enclose(Interval::point(m))?;
    let r = x - Interval::point(m);
    let r2 = Scalar::powi(r, 2);
    let half = Interval::point(0.5);
    let meet = |nat: Interval, taylor: Interval| nat.intersect(taylor).unwrap_or(nat);
    Some((
        [
            meet(j[0], p[0] + p[1] * r + half * j[2] * r2),
            meet(j[1], p[1] + p[2] * r + half * j[3] * r2),
            meet(j[2], p[2] + j[3] * r),
            j[3],
        ],
        p,
    ))
}

/// The parts of `[a, b]` that can hold a root of g, by the interval Newton operator
/// N = m - g(m) / g'(X) (Moore 1966; Hansen's extended division when 0 is in g'(X)):
/// by the mean value theorem every root x of g in X satisfies x = m - g(m) / g'(xi) for
/// some xi in X, so it lies in X ∩ N. `gm` encloses g at the midpoint m, `dg` encloses
/// g' on X. Returns at most two boxes; a piece wider than half of X is bisected, so the
/// boxes shrink geometrically whatever the contraction. Also returns whether X is proven
/// to hold exactly one root: 0 not in g'(X) and N inside the interior of X (then g is
/// monotone on X and N ⊂ X gives existence).
fn newton_pieces(a: f64, b: f64, m: f64, gm: Interval, dg: Interval) -> (Vec<(f64, f64)>, bool) {
    let x = Interval::new(a, b);
    let mut kept: Vec<Interval> = Vec::with_capacity(2);
    let mut unique = false;
    if !(gm.is_bounded() && dg.is_bounded()) {
        kept.push(x);
    } else if !dg.contains(0.0) {
        let n = Interval::point(m) - gm / dg;
        unique = n.lo > a && n.hi < b;
        kept.extend(x.intersect(n));
    } else if gm.contains(0.0) {
        kept.push(x); // no information: 0 in both
    } else {
        // g(m) != 0 and 0 in g'(X): g(m) / g'(X) = (-inf, u] ∪ [l, inf) with u < 0 < l
        // (a piece is absent when g'(X) ends at 0), so the roots lie in
        // [a, m - l] ∪ [m - u, b]: the gap around m is free of roots.
        let g = if gm.lo > 0.0 { gm.lo } else { gm.hi };
        let (u, l) = if g > 0.0 {
            (
                (dg.lo < 0.0).then(|| (g / dg.lo).next_up()),
                (dg.hi > 0.0).then(|| (g / dg.hi).next_down()),
            )
        } else {
            (
                (dg.hi > 0.0).then(|| (g / dg.hi).next_up()),
                (dg.lo < 0.0).then(|| (g / dg.lo).next_down()),
            )
        };
        if let Some(l) = l {
            kept.extend(x.intersect(Interval::new(f64::NEG_INFINITY, (m - l).next_up())));
        }
        if let Some(u) = u {
            kept.extend(x.intersect(Interval::new((m - u).next_down(), f64::INFINITY)));
        }
    }
    let mut out = Vec::with_capacity(4);
    for k in kept {
        if k.width() > 0.5 * (b - a) {
            let c = k.mid();
            out.push((k.lo, c));
            out.push((c, k.hi));
        } else {
            out.push((k.lo, k.hi));
        }
    }
    (out, unique)
}

/// The global maximum on [0, 1] of a function that vanishes at both ends and is positive
/// inside, by branch and bound: `(x_max, boxes)`, or `None` if the function has no
/// enclosures or the budget [`MAX_BOXES`] ran out.
pub fn maximum<G: Enclose + ?Sized>(g: &G) -> Option<(f64, usize)> {
    g.enclose(Interval::point(0.5))?;
    let mut best_x = 0.5;
    let mut best = g.value(0.5);
    let mut stack = vec![(0.0f64, 1.0f64)];
    let mut boxes = 0;
    let consider = |x: f64, best: &mut f64, best_x: &mut f64| {
        let v = g.value(x);
        if v > *best {
            *best = v;
            *best_x = x;
        }
    };
    while let Some((a, b)) = stack.pop() {
        boxes += 1;
        if boxes > MAX_BOXES {
            return None;
        }
        let m = 0.5 * (a + b);
        consider(m, &mut best, &mut best_x);
        let (e, at_m) = tight_and_mid(g, a, b)?;
        if e[0].hi < best {
            continue; // cannot hold the maximum
        }
        if e[1].lo > 0.0 || e[1].hi < 0.0 {
            continue; // monotone: its maximum is at an end, examined by a neighbour
        }
        if e[2].hi < 0.0 {
            // Strictly concave: at most one critical point, the box's maximum.
            let (ga, gb) = (g.d1(a), g.d1(b));
            if ga >= 0.0 && gb <= 0.0 {
                let x = segflux_numerics::brent("g' (maximum)", a, b, |x| g.d1(x)).unwrap_or(m);
                consider(x, &mut best, &mut best_x);
            }
            continue;
        }
        if e[2].lo > 0.0 {
            // Strictly convex: a critical point here is a minimum, and the maximum of g on
            // [0, 1] (g = 0 at the ends, > 0 inside) is an interior critical point.
            continue;
        }
        if b - a < MIN_BOX_WIDTH {
            continue; // the midpoint was considered
        }
        // The global maximum is a root of g': keep the parts of the box that can hold one.
        let (pieces, _) = newton_pieces(a, b, m, at_m[1], e[2]);
        for (lo, hi) in pieces.into_iter().rev() {
            stack.push((lo, hi));
        }
    }
    // Root finding on g' locates the peak to a few ulps; on a feature of width 1e-10 one
    // ulp of x is 1e-12 of g. Step ulp by ulp while g grows.
    for step in [f64::next_up, f64::next_down] {
        for _ in 0..MAX_ULP_STEPS {
            let x = step(best_x);
            if !(0.0..=1.0).contains(&x) || g.value(x) <= best {
                break;
            }
            best_x = x;
            best = g.value(x);
        }
    }
    Some((best_x, boxes))
}

/// Every sign change of g'' in (0, 1) (the inflection points), ascending, each once, with
/// the boxes used; `None` if the function has no enclosures or the budget ran out.
pub fn inflections<G: Enclose + ?Sized>(g: &G) -> Option<(Vec<f64>, usize)> {
    inflections_checked(g).map(|(r, b, _)| (r, b))
}

/// [`inflections`], and whether each root was isolated alone in a box where g''' has one
/// sign (so it is the only root of g'' there, and simple); false when one was only located
/// to a box of width [`MIN_BOX_WIDTH`].
pub fn inflections_checked<G: Enclose + ?Sized>(g: &G) -> Option<(Vec<f64>, usize, bool)> {
    g.enclose(Interval::point(0.5))?;
    let mut unique = true;
    let mut roots: Vec<f64> = Vec::new();
    let mut stack = vec![(0.0f64, 1.0f64)];
    let mut boxes = 0;
    while let Some((a, b)) = stack.pop() {
        boxes += 1;
        if boxes > MAX_BOXES {
            return None;
        }
        let (e, at_m) = tight_and_mid(g, a, b)?;
        if e[2].lo > 0.0 || e[2].hi < 0.0 {
            continue; // g'' of one sign
        }
        let (ga, gb) = (g.d2(a), g.d2(b));
        // A zero exactly at the left end (the dyadic splits hit x = 1/2 exactly, the
        // inflection of x (1 - x)^3) counts for this box when g'' changes sign there.
        let left = if ga == 0.0 && a > 0.0 {
            g.d2((a - MIN_BOX_WIDTH).max(0.0))
        } else {
            ga
        };
        let changes = (left < 0.0 && gb > 0.0) || (left > 0.0 && gb < 0.0);
        if changes && ga == 0.0 {
            roots.push(a); // found again from the sub-boxes at a: removed by the dedup
        }
        if e[3].lo > 0.0 || e[3].hi < 0.0 {
            // g'' monotone on the box: one root if the ends differ in sign.
            if changes && ga != 0.0 {
                if let Ok(x) = segflux_numerics::brent("g'' (inflection)", a, b, |x| g.d2(x)) {
                    roots.push(x);
                }
            }
            continue;
        }
        let m = 0.5 * (a + b);
        if b - a < MIN_BOX_WIDTH {
            if changes {
                roots.push(m);
                unique = false;
            }
            continue;
        }
        // g'' is not monotone here: keep the parts of the box that can hold a root of g''.
        let (pieces, _) = newton_pieces(a, b, m, at_m[2], e[3]);
        for (lo, hi) in pieces.into_iter().rev() {
            stack.push((lo, hi));
        }
    }
    roots.retain(|&x| x > 0.0 && x < 1.0);
    roots.sort_by(f64::total_cmp);
    // A root on the border of two boxes is found from both: keep one.
    roots.dedup_by(|x, y| (*x - *y).abs() <= 4.0 * MIN_BOX_WIDTH);
    Some((roots, boxes, unique))
}
