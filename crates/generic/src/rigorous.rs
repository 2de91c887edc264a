//! Rigorous flux validation and feature search by interval arithmetic.
//!
//! For a flux that can enclose F, F', F'', F''' over an interval of phi
//! ([`Flux::enclose`], implemented by fluxes compiled from formulas), adaptive bisection of
//! [0, 1] proves the conditions (2.13) box by box, then finds the global maximum by branch
//! and bound and every sign change of F'' (the inflection points), so that features much
//! narrower than any sampling grid (widths of 1e-6 and below) are neither missed nor
//! reported twice.
//!
//! Enclosures on a box X with midpoint m are the intersection of the natural interval
//! extension with the second-order Taylor form F(m) + F'(m)(X - m) + F''(X)(X - m)^2 / 2
//! (and likewise for F', F''), which converges quadratically as boxes shrink.
//!
//! Near the pure phases F vanishes, so positivity on a box [0, b] is proven from the first
//! derivative that does not vanish at 0: F' > 0 on [0, b]; or F'(0) = 0 and F'' > 0; or
//! F'(0) = F''(0) = 0 and F''' > 0 (mirrored at phi = 1), with "= 0" meaning within
//! [`crate::analysis::END_ZERO_RTOL`] of the flux's size, as for F(0) and F(1).

use crate::analysis::END_ZERO_RTOL;
use crate::error::{Error, Result};
use crate::flux::Flux;
use crate::interval::Interval;

/// Most boxes examined by each of the three searches (validation, maximum, inflections).
/// A smooth flux needs a few hundred; each narrow feature adds about 2 log2(1/width) ~ 100
/// boxes per decade of narrowness. At ~1 us a box this bounds each search to ~50 ms.
pub const MAX_BOXES: usize = 50_000;
/// Boxes narrower than this are not split: below it, rounding in the enclosures (relative
/// ~1e-16 of values that vary by |F'| * width) stops the bisection from making progress.
pub const MIN_BOX_WIDTH: f64 = 1e-13;

/// What the interval search proved about a flux.
#[derive(Debug, Clone, PartialEq)]
pub struct Certificate {
    /// The global maximum's location.
    pub phi_max: f64,
    /// Every sign change of F'' in (0, 1), ascending, each once; `None` when the search
    /// ran out of its budget (the sampled search is used instead).
    pub inflections: Option<Vec<f64>>,
    /// Boxes examined by the validation, the maximum search and the inflection search.
    pub boxes: [usize; 3],
    /// Whether every inflection was isolated in a box where F''' has one sign (so it is the
    /// only root of F'' there, and simple); false when one was only located to a box of
    /// width [`MIN_BOX_WIDTH`] (or the search ran out of budget).
    pub inflections_unique: bool,
}

/// Which part of (2.13) could not be proven on a box.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unproven {
    /// F, F' or F'' has no finite enclosure there: a pole, or a value not defined.
    Unbounded,
    /// F > 0 could not be shown (F touches zero, or rounding hides its sign).
    Positivity,
    /// The subdivision budget [`MAX_BOXES`] ran out.
    Budget,
}

impl Unproven {
    /// The reason in the words of a velocity profile.
    pub fn for_profile(&self) -> String {
        match self {
            Unproven::Unbounded => {
                "u has no finite bound there (a pole, or a value that is not defined)".into()
            }
            Unproven::Positivity => "u > 0 could not be proven there (u may touch zero)".into(),
            Unproven::Budget => budget_text(),
        }
    }
}

/// The words of [`Unproven::Budget`], with the count reached.
fn budget_text() -> String {
    format!("the subdivision budget of {MAX_BOXES} boxes ran out there")
}

impl std::fmt::Display for Unproven {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Unproven::Unbounded => f.write_str(
                "F, F' or F'' has no finite bound there (a pole, a kink of abs or a jump of sign, \
                 or a value that is not defined)",
            ),
            Unproven::Positivity => {
                f.write_str("F > 0 could not be proven there (F may touch zero)")
            }
            Unproven::Budget => f.write_str(&budget_text()),
        }
    }
}

/// Enclosures of F, F', F'', F''' on `[a, b]`, tightened by the Taylor forms at the midpoint.
#[allow(clippy::float_cmp)] // a box of one point is exactly that
fn tight<F: Flux + ?Sized>(flux: &F, a: f64, b: f64) -> Option<[Interval; 4]> {
    let x = Interval::new(a, b);
    let j = flux.enclose(x)?;
    if a == b {
        return Some(j);
    }
    let m = 0.5 * (a + b);
    let p = flux.enclose(Interval::point(m))?;
    let r = x - Interval::point(m);
    let r2 = crate::expr::Scalar::powi(r, 2);
    let half = Interval::point(0.5);
    let meet = |nat: Interval, taylor: Interval| nat.intersect(taylor).unwrap_or(nat);
    Some([
        meet(j[0], p[0] + p[1] * r + half * j[2] * r2),
        meet(j[1], p[1] + p[2] * r + half * j[3] * r2),
        meet(j[2], p[2] + j[3] * r),
        j[3],
    ])
}

/// Prove (2.13) on [0, 1] by bisection: F, F', F'' bounded and F > 0 inside. `f_size` is
/// the size of F (its largest sampled value), for the tolerance of "zero at the ends".
/// Returns the number of boxes used; `Ok(None)` if the flux has no enclosures.
#[allow(clippy::float_cmp)] // boxes touch the ends 0 and 1 exactly (bisection of [0, 1])
pub fn prove_valid<F: Flux + ?Sized>(flux: &F, f_size: f64) -> Result<Option<usize>> {
    if flux.enclose(Interval::new(0.0, 1.0)).is_none() {
        return Ok(None);
    }
    let name = flux.name();
    let tol = END_ZERO_RTOL * f_size;
    let at0 = flux.enclose(Interval::point(0.0)).expect("checked");
    let at1 = flux.enclose(Interval::point(1.0)).expect("checked");
    let small = |v: Interval| v.lo >= -tol && v.hi <= tol;
    let mut stack = vec![(0.0f64, 1.0f64)];
    let mut boxes = 0;
    while let Some((a, b)) = stack.pop() {
        boxes += 1;
        let m = 0.5 * (a + b);
        if boxes > MAX_BOXES {
            return Err(not_proven(&name, a, b, Unproven::Budget));
        }
        // Definite failures at the midpoint.
        let [f, d1, d2] = flux.eval2(m);
        for (what, v) in [("F", f), ("F'", d1), ("F''", d2)] {
            if !v.is_finite() {
                return Err(Error::NonFinite {
                    flux: name,
                    what: what.to_string(),
                    phi: m,
                    value: v,
                });
            }
        }
        if f <= 0.0 {
            return Err(Error::NotPositive {
                flux: name,
                phi: m,
                value: f,
            });
        }
        let Some(e) = tight(flux, a, b) else {
            return Ok(None);
        };
        let bounded = e[..3].iter().all(|v| v.is_bounded());
        let positive = bounded
            && if a == 0.0 {
                e[1].lo > 0.0
                    || (small(at0[1]) && e[2].lo > 0.0)
                    || (small(at0[1]) && small(at0[2]) && e[3].lo > 0.0)
            } else if b == 1.0 {
                e[1].hi < 0.0
                    || (small(at1[1]) && e[2].lo > 0.0)
                    || (small(at1[1]) && small(at1[2]) && e[3].hi < 0.0)
            } else {
                e[0].lo > 0.0
            };
        if positive {
            continue;
        }
        if b - a < MIN_BOX_WIDTH {
            let why = if bounded {
                Unproven::Positivity
            } else {
                Unproven::Unbounded
            };
            return Err(not_proven(&name, a, b, why));
        }
        stack.push((m, b));
        stack.push((a, m));
    }
    Ok(Some(boxes))
}

fn not_proven(flux: &str, lo: f64, hi: f64, why: Unproven) -> Error {
    Error::NotProven {
        flux: flux.to_string(),
        lo,
        hi,
        reason: why,
    }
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

/// The global maximum of a validated flux by branch and bound: `(phi_max, boxes)`, or
/// `None` if the flux has no enclosures or the budget ran out.
pub fn maximum<F: Flux + ?Sized>(flux: &F) -> Option<(f64, usize)> {
    flux.enclose(Interval::point(0.5))?;
    let mut best_x = 0.5;
    let mut best = flux.f(0.5);
    let mut stack = vec![(0.0f64, 1.0f64)];
    let mut boxes = 0;
    let consider = |x: f64, best: &mut f64, best_x: &mut f64| {
        let v = flux.f(x);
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
        let e = tight(flux, a, b)?;
        if e[0].hi < best {
            continue; // cannot hold the maximum
        }
        if e[1].lo > 0.0 || e[1].hi < 0.0 {
            continue; // monotone: its maximum is at an end, examined by a neighbour
        }
        if e[2].hi < 0.0 {
            // Strictly concave: at most one critical point, the box's maximum.
            let (ga, gb) = (flux.df(a), flux.df(b));
            if ga >= 0.0 && gb <= 0.0 {
                let x = crate::numerics::brent("F' (maximum)", a, b, |x| flux.df(x)).unwrap_or(m);
                consider(x, &mut best, &mut best_x);
            }
            continue;
        }
        if e[2].lo > 0.0 {
            // Strictly convex: a critical point here is a minimum, and the maximum of F on
            // [0, 1] (F = 0 at the ends, > 0 inside) is an interior critical point.
            continue;
        }
        if b - a < MIN_BOX_WIDTH {
            continue; // the midpoint was considered
        }
        // The global maximum is a root of F': keep the parts of the box that can hold one.
        let at_m = tight(flux, m, m)?;
        let (pieces, _) = newton_pieces(a, b, m, at_m[1], e[2]);
        for (lo, hi) in pieces.into_iter().rev() {
            stack.push((lo, hi));
        }
    }
    // Root finding on F' locates the peak to a few ulps; on a feature of width 1e-10 one
    // ulp of phi is 1e-12 of F. Step ulp by ulp while F grows.
    for step in [f64::next_up, f64::next_down] {
        for _ in 0..MAX_ULP_STEPS {
            let x = step(best_x);
            if !(0.0..=1.0).contains(&x) || flux.f(x) <= best {
                break;
            }
            best_x = x;
            best = flux.f(x);
        }
    }
    Some((best_x, boxes))
}

/// Ulp steps of the final hill climb of [`maximum`] in each direction.
const MAX_ULP_STEPS: usize = 64;

/// Every sign change of F'' in (0, 1), ascending, each once, with the boxes used; `None`
/// if the flux has no enclosures or the budget ran out.
pub fn inflections<F: Flux + ?Sized>(flux: &F) -> Option<(Vec<f64>, usize)> {
    inflections_checked(flux).map(|(r, b, _)| (r, b))
}

/// [`inflections`], and whether each root was isolated alone in a box where F''' has one
/// sign ([`Certificate::inflections_unique`]).
pub fn inflections_checked<F: Flux + ?Sized>(flux: &F) -> Option<(Vec<f64>, usize, bool)> {
    flux.enclose(Interval::point(0.5))?;
    let mut unique = true;
    let mut roots: Vec<f64> = Vec::new();
    let mut stack = vec![(0.0f64, 1.0f64)];
    let mut boxes = 0;
    while let Some((a, b)) = stack.pop() {
        boxes += 1;
        if boxes > MAX_BOXES {
            return None;
        }
        let e = tight(flux, a, b)?;
        if e[2].lo > 0.0 || e[2].hi < 0.0 {
            continue; // F'' of one sign
        }
        let (ga, gb) = (flux.d2f(a), flux.d2f(b));
        // A zero exactly at the left end (the dyadic splits hit phi = 1/2 exactly, the
        // inflection of phi (1 - phi)^3) counts for this box when F'' changes sign there.
        let left = if ga == 0.0 && a > 0.0 {
            flux.d2f((a - MIN_BOX_WIDTH).max(0.0))
        } else {
            ga
        };
        let changes = (left < 0.0 && gb > 0.0) || (left > 0.0 && gb < 0.0);
        if changes && ga == 0.0 {
            roots.push(a); // found again from the sub-boxes at a: removed by the dedup
        }
        if e[3].lo > 0.0 || e[3].hi < 0.0 {
            // F'' monotone on the box: one root if the ends differ in sign.
            if changes && ga != 0.0 {
                if let Ok(x) = crate::numerics::brent("F'' (inflection)", a, b, |x| flux.d2f(x)) {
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
        // F'' is not monotone here: keep the parts of the box that can hold a root of F''.
        let at_m = tight(flux, m, m)?;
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

/// Validate, find the maximum and the inflections: the certificate of a flux with
/// enclosures, `Ok(None)` for one without.
pub fn certify<F: Flux + ?Sized>(flux: &F, f_size: f64) -> Result<Option<Certificate>> {
    let Some(b0) = prove_valid(flux, f_size)? else {
        return Ok(None);
    };
    let Some((phi_max, b1)) = maximum(flux) else {
        return Err(not_proven(&flux.name(), 0.0, 1.0, Unproven::Budget));
    };
    let (inflections, b2, unique) = match inflections_checked(flux) {
        Some((v, b, u)) => (Some(v), b, u),
        None => (None, MAX_BOXES, false),
    };
    Ok(Some(Certificate {
        phi_max,
        inflections,
        boxes: [b0, b1, b2],
        inflections_unique: unique,
    }))
}

/// Prove a velocity profile finite on [0, 1] and positive inside, by bisection on the
/// interval enclosures of u from its Taylor tape: interior boxes need an enclosure above 0;
/// the boxes at the ends are split down to [`MIN_BOX_WIDTH`], where u >= 0 within
/// [`END_ZERO_RTOL`] of `u_size` suffices (no slip, u = 0 at a wall, is allowed, and its
/// enclosure may straddle 0 by rounding). Returns the number of boxes used.
#[allow(clippy::float_cmp)] // boxes touch the ends 0 and 1 exactly (bisection of [0, 1])
pub fn prove_profile(name: &str, tape: &crate::expr::TaylorTape, u_size: f64) -> Result<usize> {
    let tol = END_ZERO_RTOL * u_size;
    let bad = |message: String| Error::BadFamily {
        family: name.to_string(),
        message,
    };
    let mut stack = vec![(0.0f64, 1.0f64)];
    let mut boxes = 0;
    while let Some((a, b)) = stack.pop() {
        boxes += 1;
        if boxes > MAX_BOXES {
            return Err(Error::ProfileNotProven {
                profile: name.to_string(),
                lo: a,
                hi: b,
                reason: Unproven::Budget,
            });
        }
        let m = 0.5 * (a + b);
        let um = tape.eval_jet(m).c[0];
        if !um.is_finite() || um <= 0.0 {
            return Err(bad(format!(
                "u({m}) = {um}: a velocity profile must be finite on [0, 1] and positive inside"
            )));
        }
        let u = tape.eval_jet(Interval::new(a, b)).c[0];
        let at_end = a == 0.0 || b == 1.0;
        if u.is_bounded() && (u.lo > 0.0 || (at_end && b - a < MIN_BOX_WIDTH && u.lo >= -tol)) {
            continue;
        }
        if b - a < MIN_BOX_WIDTH {
            let why = if u.is_bounded() {
                Unproven::Positivity
            } else {
                Unproven::Unbounded
            };
            return Err(Error::ProfileNotProven {
                profile: name.to_string(),
                lo: a,
                hi: b,
                reason: why,
            });
        }
        stack.push((m, b));
        stack.push((a, m));
    }
    Ok(boxes)
}

#[cfg(test)]
mod tests {
    use crate::flux::Flux;

    /// The narrow features of the robustness review (widths 1e-6 and 2e-3) and smooth
    /// families: the formula, its number of inflections, and the boxes the maximum and the
    /// inflection searches took by bisection alone (measured before the Newton pruning).
    const CASES: [(&str, usize, [usize; 2]); 5] = [
        ("phi*(1-phi)*(1+1/(1+1e12*(phi-0.3001)^2))", 4, [43, 187]),
        ("phi*(1-phi)*(1+exp(-((phi-0.3)/0.002)^2))", 4, [21, 81]),
        ("phi*(1-phi)*(1-0.9*phi)", 1, [3, 1]),
        ("phi*(1-phi)*(1-0.8*phi)^2", 1, [5, 5]),
        ("phi*(1-phi)*exp(-300*phi)", 1, [23, 211]),
    ];

    fn member(formula: &str) -> crate::ExprFlux {
        let text = format!("(name: \"t\", formula: \"{formula}\")");
        crate::FluxFamily::from_ron(&text, "t")
            .unwrap()
            .instantiate(&[])
            .unwrap()
    }

    /// Sign changes of F'' on a uniform grid of `[lo, hi]` with `n` steps.
    fn sign_changes(f: &crate::ExprFlux, lo: f64, hi: f64, n: usize) -> usize {
        let mut prev = f.d2f(lo);
        let mut count = 0;
        for i in 1..=n {
            let v = f.d2f(lo + (hi - lo) * i as f64 / n as f64);
            if v != 0.0 {
                if prev != 0.0 && v.signum() != prev.signum() {
                    count += 1;
                }
                prev = v;
            }
        }
        count
    }

    /// Interval Newton pruning: the narrow features are isolated with no more boxes than by
    /// bisection alone (fewer where they are narrow), each inflection is proven the only
    /// root in its box, and the answers agree with dense sampling (independent of the
    /// interval code).
    #[test]
    fn newton_isolates_narrow_features_with_fewer_boxes() {
        for (f, count, [max_before, infl_before]) in CASES {
            let m = member(f);
            let c = m.certificate().unwrap().clone();
            let roots = c.inflections.clone().unwrap();
            assert_eq!(roots.len(), count, "{f}: {roots:?}");
            assert!(c.inflections_unique, "{f}");
            assert!(
                c.boxes[1] <= max_before && c.boxes[2] <= infl_before,
                "{f}: {:?}",
                c.boxes
            );
            // Each root is a sign change of F'', and a grid sees no others: a coarse grid
            // of [0, 1] plus a fine one over the 1e-6 bump.
            for &x in &roots {
                let h = 1e-9 * x.max(1e-3);
                assert!(m.d2f(x - h).signum() != m.d2f(x + h).signum(), "{f} at {x}");
            }
            let dense = if f.contains("1e12") {
                sign_changes(&m, 0.0, 0.3, 30_000)
                    + sign_changes(&m, 0.3, 0.3002, 20_000)
                    + sign_changes(&m, 0.3002, 1.0, 70_000)
            } else {
                sign_changes(&m, 0.0, 1.0, 100_000)
            };
            assert_eq!(dense, count, "{f}");
            // phi_max against the best of a dense grid refined around it.
            let (mut best, mut at) = (0.0, 0.0);
            for i in 1..100_000 {
                let x = i as f64 / 100_000.0;
                if m.f(x) > best {
                    (best, at) = (m.f(x), x);
                }
            }
            for i in 0..=20_000 {
                let x = at - 1e-5 + 1e-9 * i as f64;
                if m.f(x) > best {
                    (best, at) = (m.f(x), x);
                }
            }
            assert!(m.f(c.phi_max) >= best, "{f}: {} vs {at}", c.phi_max);
        }
        // The pruning pays where features are narrow.
        let c = member(CASES[0].0).certificate().unwrap().clone();
        assert!(c.boxes[2] < CASES[0].2[1], "{:?}", c.boxes);
    }
}
