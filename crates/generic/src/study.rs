//! Parameter studies: the exact solutions of sections 5 and 6 over a grid of flux
//! parameters, inflows and segregation numbers, solved on all cores.
//!
//! A study is a flux family, fixed settings, and axes `NAME = LO:HI:N` (N values from LO to
//! HI inclusive, evenly spaced) over family parameters, `sr`, and one of `phi0` (the
//! homogeneous problem, section 5) or `psi_a` (the graded problem, section 6); the cases are
//! the Cartesian product of the axes, the first axis varying slowest. Every case is solved
//! independently; a case that fails (a flux outside the class at that parameter, say) keeps
//! its typed error and the others go on.
//!
//! ```
//! use segflux_generic::study::{Axis, Study};
//! use segflux_generic::FluxFamily;
//! let family = FluxFamily::load("cubic").unwrap();
//! let study = Study::new(
//!     family,
//!     vec![],
//!     vec![Axis::parse("gamma=0:0.9:4").unwrap(), Axis::parse("psi_a=0.2:0.8:3").unwrap()],
//!     Some(0.5),
//! )
//! .unwrap();
//! let cases = study.run(1, &|_| {});
//! assert_eq!(cases.len(), 12);
//! assert!(cases.iter().all(|c| c.outcome.is_ok()));
//! ```

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use crate::error::{Error, Result};
use crate::family::FluxFamily;
use crate::model::{Exact, Graded, Homogeneous, Model, Problem, Regime};
use crate::solution::Point;

/// Most values one axis may have, and most cases a study may have: 10^6 exact solves take
/// minutes on one core, and a result of that size is the largest a CSV or JSON consumer can
/// be expected to take in one piece.
pub const MAX_CASES: usize = 1_000_000;

/// One axis of a study: `n` values from `lo` to `hi` inclusive.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// A family parameter, `sr`, `phi0` or `psi_a`.
    pub name: String,
    /// First value.
    pub lo: f64,
    /// Last value.
    pub hi: f64,
    /// Number of values (1 gives `lo` alone).
    pub n: usize,
}

impl Axis {
    /// Read `NAME=LO:HI:N`.
    pub fn parse(text: &str) -> Result<Axis> {
        let bad = |reason: &str| Error::BadAxis {
            text: text.to_string(),
            reason: reason.to_string(),
        };
        let (name, range) = text
            .split_once('=')
            .ok_or_else(|| bad("expected NAME=LO:HI:N"))?;
        let parts: Vec<&str> = range.split(':').collect();
        let [lo, hi, n] = parts.as_slice() else {
            return Err(bad("expected NAME=LO:HI:N, e.g. gamma=0:0.9:10"));
        };
        let num = |s: &str| {
            s.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| bad(&format!("`{s}` is not a finite number")))
        };
        let n: usize = n
            .trim()
            .parse()
            .map_err(|_| bad(&format!("`{n}` is not a count of values")))?;
        if n == 0 || n > MAX_CASES {
            return Err(bad(&format!("the count must lie in 1..={MAX_CASES}")));
        }
        Ok(Axis {
            name: name.trim().to_string(),
            lo: num(lo)?,
            hi: num(hi)?,
            n,
        })
    }

    /// The i-th value (the ends exactly `lo` and `hi`).
    pub fn value(&self, i: usize) -> f64 {
        if self.n == 1 {
            self.lo
        } else if i + 1 == self.n {
            self.hi
        } else {
            self.lo + (self.hi - self.lo) * i as f64 / (self.n - 1) as f64
        }
    }
}

/// Which inflow problem a study solves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Homogeneous inflow phi0, section 5.
    Homogeneous,
    /// Normally graded inflow psi_A, section 6.
    Graded,
}

/// A parameter study, checked: every axis names a parameter of the family, `sr`, `phi0`
/// or `psi_a`; the problem is homogeneous or graded, not both; S_r is given once.
#[derive(Debug, Clone)]
pub struct Study {
    family: FluxFamily,
    fixed: Vec<(String, f64)>,
    axes: Vec<Axis>,
    kind: Kind,
    sr: Option<f64>,
    inflow: Option<f64>,
    cases: usize,
}

/// What one case gave.
#[derive(Debug, Clone)]
pub struct Solved {
    /// The regime (the names of `segflux homogeneous` and `graded`).
    pub regime: Regime,
    /// The key points that exist, in the order of the solution's table.
    pub points: Vec<(&'static str, Point)>,
    /// The segregation distance: xi_F, (5.14) or the graded F; infinite for gamma = 1.
    pub xi_f: f64,
    /// phi_F (6.9) of the graded structures that have it.
    pub phi_f: Option<f64>,
    /// phi_E where it exists (graded).
    pub phi_e: Option<f64>,
}

/// One case of a study: its values on the axes and its outcome.
#[derive(Debug, Clone)]
pub struct Case {
    /// Index in the Cartesian product (first axis slowest).
    pub index: usize,
    /// The value on each axis, in axis order.
    pub values: Vec<f64>,
    /// The solution's summary, or why there is none.
    pub outcome: Result<Solved>,
}

impl Study {
    /// Check a study. `fixed` are family settings that no axis varies (`--set`), `sr`
    /// the segregation number when no axis varies it. The inflow parameter (`phi0` or
    /// `psi_a`) comes from an axis or from `fixed`.
    pub fn new(
        family: FluxFamily,
        mut fixed: Vec<(String, f64)>,
        axes: Vec<Axis>,
        sr: Option<f64>,
    ) -> Result<Study> {
        let bad = |reason: String| Error::BadStudy { reason };
        let params: Vec<String> = family.spec().parameters.keys().cloned().collect();
        let mut kind: Option<Kind> = None;
        let mut inflow = None;
        let set_kind = |kind: &mut Option<Kind>, k: Kind| -> Result<()> {
            match *kind {
                Some(prev) if prev != k => Err(Error::BadStudy {
                    reason: "both phi0 and psi_a are given: a study solves one problem".into(),
                }),
                _ => {
                    *kind = Some(k);
                    Ok(())
                }
            }
        };
        // The inflow parameter may be a fixed setting.
        for (name, _) in &fixed {
            match name.as_str() {
                "phi0" => set_kind(&mut kind, Kind::Homogeneous)?,
                "psi_a" => set_kind(&mut kind, Kind::Graded)?,
                _ => {}
            }
        }
        fixed.retain(|(name, v)| match name.as_str() {
            "phi0" | "psi_a" => {
                inflow = Some(*v);
                false
            }
            _ => true,
        });
        let mut seen: Vec<&str> = Vec::new();
        for a in &axes {
            if seen.contains(&a.name.as_str()) {
                return Err(bad(format!("the axis `{}` is given twice", a.name)));
            }
            seen.push(&a.name);
            match a.name.as_str() {
                "phi0" => set_kind(&mut kind, Kind::Homogeneous)?,
                "psi_a" => set_kind(&mut kind, Kind::Graded)?,
                "sr" => {}
                p if params.iter().any(|q| q == p) => {
                    if fixed.iter().any(|(n, _)| n == p) {
                        return Err(bad(format!(
                            "`{p}` is both set and an axis: give it one way"
                        )));
                    }
                }
                other => {
                    return Err(bad(format!(
                        "`{other}` is not a parameter of `{}` ({}), sr, phi0 or psi_a",
                        family.name(),
                        if params.is_empty() {
                            "it has none".to_string()
                        } else {
                            params.join(", ")
                        }
                    )))
                }
            }
        }
        let sr_axis = axes.iter().any(|a| a.name == "sr");
        if sr_axis && sr.is_some() {
            return Err(bad("S_r is both given and an axis: give it one way".into()));
        }
        if !sr_axis && sr.is_none() {
            return Err(bad("S_r is needed: give it, or an axis `sr`".into()));
        }
        let kind =
            match kind {
                Some(k) => k,
                None => return Err(bad(
                    "no problem: give phi0 (homogeneous) or psi_a (graded), fixed or as an axis"
                        .into(),
                )),
            };
        let cases = axes
            .iter()
            .try_fold(1usize, |acc, a| acc.checked_mul(a.n))
            .filter(|&c| c <= MAX_CASES)
            .ok_or_else(|| bad(format!("more than {MAX_CASES} cases")))?;
        // Check the fixed settings once.
        family.resolve(&fixed)?;
        Ok(Study {
            family,
            fixed,
            axes,
            kind,
            sr,
            inflow,
            cases,
        })
    }

    /// The axes, in order.
    pub fn axes(&self) -> &[Axis] {
        &self.axes
    }
    /// Which problem the study solves.
    pub fn kind(&self) -> Kind {
        self.kind
    }
    /// Number of cases.
    pub fn len(&self) -> usize {
        self.cases
    }
    /// Whether the study has no case (never: every axis has at least one value).
    pub fn is_empty(&self) -> bool {
        self.cases == 0
    }

    /// The axis values of case `index`.
    pub fn values(&self, index: usize) -> Vec<f64> {
        let mut rest = index;
        let mut out = vec![0.0; self.axes.len()];
        for (k, a) in self.axes.iter().enumerate().rev() {
            out[k] = a.value(rest % a.n);
            rest /= a.n;
        }
        out
    }

    /// Solve case `index`.
    pub fn solve(&self, index: usize) -> Case {
        let values = self.values(index);
        let outcome = self.solve_values(&values);
        Case {
            index,
            values,
            outcome,
        }
    }

    fn solve_values(&self, values: &[f64]) -> Result<Solved> {
        let mut settings = self.fixed.clone();
        let (mut sr, mut inflow) = (self.sr, self.inflow);
        for (a, &v) in self.axes.iter().zip(values) {
            match a.name.as_str() {
                "sr" => sr = Some(v),
                "phi0" | "psi_a" => inflow = Some(v),
                name => settings.push((name.to_string(), v)),
            }
        }
        let sr = sr.ok_or_else(|| Error::BadStudy {
            reason: "S_r is needed".into(),
        })?;
        let x = inflow.ok_or_else(|| Error::BadStudy {
            reason: "the inflow parameter is needed".into(),
        })?;
        let model = Model::new(self.family.instantiate(&settings)?)?;
        let problem: Problem = match self.kind {
            Kind::Homogeneous => Homogeneous::new(x, sr)?.into(),
            Kind::Graded => Graded::new(x, sr)?.into(),
        };
        let sol = model.solve(problem)?;
        let (xi_f, phi_f, phi_e) = match sol.exact() {
            Exact::Homogeneous(s) => (s.xi_f, None, None),
            Exact::Graded(s) => (s.f.xi, s.phi_f, s.phi_e),
        };
        Ok(Solved {
            regime: sol.regime(),
            points: sol.points(),
            xi_f,
            phi_f,
            phi_e,
        })
    }

    /// Solve every case on `threads` threads (at least one), calling `done(count)` as
    /// cases finish; the cases come back in index order.
    pub fn run(&self, threads: usize, done: &(dyn Fn(usize) + Sync)) -> Vec<Case> {
        let next = AtomicUsize::new(0);
        let finished = AtomicUsize::new(0);
        let out: Mutex<Vec<Option<Case>>> = Mutex::new(vec![None; self.cases]);
        std::thread::scope(|s| {
            for _ in 0..threads.max(1).min(self.cases.max(1)) {
                s.spawn(|| loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    if i >= self.cases {
                        break;
                    }
                    let case = self.solve(i);
                    if let Ok(mut o) = out.lock() {
                        o[i] = Some(case);
                    }
                    done(finished.fetch_add(1, Ordering::Relaxed) + 1);
                });
            }
        });
        out.into_inner()
            .unwrap_or_default()
            .into_iter()
            .enumerate()
            .map(|(i, c)| c.unwrap_or_else(|| self.solve(i)))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cubic() -> FluxFamily {
        FluxFamily::load("cubic").unwrap()
    }

    #[test]
    fn axes_read_and_space_their_values() {
        let a = Axis::parse("gamma=0:0.9:4").unwrap();
        assert_eq!(a.name, "gamma");
        let v: Vec<f64> = (0..4).map(|i| a.value(i)).collect();
        assert!((v[1] - 0.3).abs() < 1e-15 && (v[2] - 0.6).abs() < 1e-15);
        assert_eq!((v[0], v[3]), (0.0, 0.9));
        for bad in [
            "gamma",
            "gamma=0:1",
            "gamma=0:x:3",
            "gamma=0:1:0",
            "gamma=0:inf:3",
        ] {
            assert!(
                matches!(Axis::parse(bad), Err(Error::BadAxis { .. })),
                "{bad}"
            );
        }
    }

    #[test]
    fn the_cases_are_the_product_first_axis_slowest_and_match_single_solves() {
        let s = Study::new(
            cubic(),
            vec![],
            vec![
                Axis::parse("gamma=0.2:0.9:3").unwrap(),
                Axis::parse("psi_a=0.3:0.7:2").unwrap(),
            ],
            Some(0.5),
        )
        .unwrap();
        assert_eq!(s.len(), 6);
        let one = s.run(1, &|_| {});
        let many = s.run(3, &|_| {});
        for (a, b) in one.iter().zip(&many) {
            assert_eq!(a.values, b.values);
            let (a, b) = (a.outcome.as_ref().unwrap(), b.outcome.as_ref().unwrap());
            assert_eq!(a.xi_f.to_bits(), b.xi_f.to_bits());
        }
        assert_eq!(one[1].values, vec![0.2, 0.7]);
        assert_eq!(one[2].values, vec![0.55, 0.3]);
        // Case 5 is gamma = 0.9, psi_A = 0.7: the same as a solve by hand.
        let model = Model::new(cubic().instantiate(&[("gamma".into(), 0.9)]).unwrap()).unwrap();
        let sol = model.solve(Graded::new(0.7, 0.5).unwrap()).unwrap();
        let Exact::Graded(g) = sol.exact() else {
            unreachable!()
        };
        let c = one[5].outcome.as_ref().unwrap();
        assert_eq!(c.xi_f.to_bits(), g.f.xi.to_bits());
        assert_eq!(c.regime, sol.regime());
    }

    #[test]
    fn failing_cases_keep_their_error_and_the_rest_go_on() {
        // sr = 0 is not a segregation number; the other values solve.
        let s = Study::new(
            cubic(),
            vec![("phi0".into(), 0.5)],
            vec![Axis::parse("sr=0:1:3").unwrap()],
            None,
        )
        .unwrap();
        let cases = s.run(2, &|_| {});
        assert!(cases[0].outcome.is_err());
        assert!(cases[1].outcome.is_ok() && cases[2].outcome.is_ok());
    }

    #[test]
    fn bad_studies_say_why() {
        let e = |axes: Vec<&str>, fixed: Vec<(&str, f64)>, sr: Option<f64>| {
            Study::new(
                cubic(),
                fixed.into_iter().map(|(n, v)| (n.to_string(), v)).collect(),
                axes.into_iter().map(|a| Axis::parse(a).unwrap()).collect(),
                sr,
            )
            .unwrap_err()
            .to_string()
        };
        assert!(e(vec!["gama=0:1:3"], vec![("phi0", 0.5)], Some(1.0)).contains("`gama`"));
        assert!(e(vec!["phi0=0:1:3", "psi_a=0:1:3"], vec![], Some(1.0)).contains("both"));
        assert!(e(vec!["gamma=0:1:3"], vec![], Some(1.0)).contains("no problem"));
        assert!(e(vec!["phi0=0:1:3"], vec![], None).contains("S_r is needed"));
        assert!(e(vec!["sr=1:2:3"], vec![("phi0", 0.5)], Some(1.0)).contains("one way"));
        assert!(e(
            vec!["gamma=0:1:3"],
            vec![("gamma", 0.5), ("phi0", 0.5)],
            Some(1.0)
        )
        .contains("both set and an axis"));
        assert!(
            e(vec!["gamma=0:1:1000", "phi0=0:1:1001"], vec![], Some(1.0)).contains("more than")
        );
    }
}
