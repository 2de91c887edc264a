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
use segflux_expr::enclosure::{self, Enclose};
use segflux_expr::Interval;

/// The box budget and the narrowest box of the searches, shared with segflux-expr's
/// enclosure searches (the validation of (2.13) here uses the same).
pub use segflux_expr::enclosure::{MAX_BOXES, MIN_BOX_WIDTH};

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

/// A flux as a function segflux-expr's enclosure searches run on.
struct AsEnclosed<'a, F: ?Sized>(&'a F);

impl<F: Flux + ?Sized> Enclose for AsEnclosed<'_, F> {
    fn value(&self, x: f64) -> f64 {
        self.0.f(x)
    }
    fn d1(&self, x: f64) -> f64 {
        self.0.df(x)
    }
    fn d2(&self, x: f64) -> f64 {
        self.0.d2f(x)
    }
    fn enclose(&self, x: Interval) -> Option<[Interval; 4]> {
        self.0.enclose(x)
    }
}

/// Enclosures of F, F', F'', F''' on `[a, b]`, tightened by the Taylor forms at the midpoint.
fn tight<F: Flux + ?Sized>(flux: &F, a: f64, b: f64) -> Option<[Interval; 4]> {
    enclosure::tight(&AsEnclosed(flux), a, b)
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

/// The global maximum of a validated flux by branch and bound: `(phi_max, boxes)`, or
/// `None` if the flux has no enclosures or the budget ran out ([`enclosure::maximum`]).
pub fn maximum<F: Flux + ?Sized>(flux: &F) -> Option<(f64, usize)> {
    enclosure::maximum(&AsEnclosed(flux))
}

/// Every sign change of F'' in (0, 1), ascending, each once, with the boxes used; `None`
/// if the flux has no enclosures or the budget ran out ([`enclosure::inflections`]).
pub fn inflections<F: Flux + ?Sized>(flux: &F) -> Option<(Vec<f64>, usize)> {
    enclosure::inflections(&AsEnclosed(flux))
}

/// [`inflections`], and whether each root was isolated alone in a box where F''' has one
/// sign ([`Certificate::inflections_unique`]).
pub fn inflections_checked<F: Flux + ?Sized>(flux: &F) -> Option<(Vec<f64>, usize, bool)> {
    enclosure::inflections_checked(&AsEnclosed(flux))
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
pub fn prove_profile(name: &str, tape: &segflux_expr::TaylorTape, u_size: f64) -> Result<usize> {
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
