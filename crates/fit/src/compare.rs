//! Model choice across flux families: which parameters each compared family frees.
//!
//! A comparison fits every family to the same data and ranks them by AIC and BIC. Each
//! family is fitted with its own shape: the parameters of one family (the cubic's `gamma`)
//! mean nothing to another (the exponential's `k`), so the free names of the main fit are
//! translated family by family:
//! - the problem's parameters among them (`sr`, `dr`, `psi_a`, `phi0`) are free in every
//!   family;
//! - if they include a shape parameter of the main family, every parameter a compared
//!   family declares is free in it (its whole shape, as the main family's may be); if they
//!   include none, no compared family frees its shape either (a comparison at fixed
//!   shapes);
//! - an explicit list, [`CompareSpec`] `FAMILY:NAME+NAME` (`FAMILY:` for none), frees
//!   exactly those shape parameters of that family, and a name the family does not declare
//!   is an error.
//!
//! ```
//! use segflux_fit::compare::{free_names, CompareSpec};
//! use segflux_generic::FluxFamily;
//! let main = FluxFamily::load("quartic").unwrap();
//! let cubic = FluxFamily::load("cubic").unwrap();
//! let free = ["gamma".to_string(), "sr".to_string()];
//! assert_eq!(free_names(&main, &cubic, &free, None).unwrap(), ["gamma", "sr"]);
//! let spec = CompareSpec::parse("cubic:").unwrap();
//! assert_eq!(free_names(&main, &cubic, &free, spec.shape.as_deref()).unwrap(), ["sr"]);
//! assert!(free_names(&main, &cubic, &free, Some(&["k".to_string()])).is_err());
//! ```

use segflux_generic::FluxFamily;

use crate::error::{Error, Result};
use crate::model::PROBLEM_PARAMETERS;

/// One compared family, with the shape parameters to free in it where they are given.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CompareSpec {
    /// The family: a built-in name or a RON file.
    pub family: String,
    /// The shape parameters to free (`None`: by the rule of the [module](self)).
    pub shape: Option<Vec<String>>,
}

impl CompareSpec {
    /// Parse `FAMILY` or `FAMILY:NAME+NAME` (`FAMILY:` frees no shape parameter). A name
    /// that loads as a family whole (a RON path with a colon) is taken whole.
    pub fn parse(s: &str) -> Result<CompareSpec> {
        let s = s.trim();
        let is_name = |n: &str| {
            let mut c = n.chars();
            c.next()
                .is_some_and(|f| f.is_ascii_alphabetic() || f == '_')
                && c.all(|x| x.is_ascii_alphanumeric() || x == '_')
        };
        if let Some((family, list)) = s.rsplit_once(':') {
            let names: Vec<String> = list
                .split('+')
                .map(str::trim)
                .filter(|n| !n.is_empty())
                .map(String::from)
                .collect();
            if !family.is_empty()
                && names.iter().all(|n| is_name(n))
                && FluxFamily::load(s).is_err()
            {
                return Ok(CompareSpec {
                    family: family.trim().to_string(),
                    shape: Some(names),
                });
            }
        }
        if s.is_empty() {
            return Err(Error::Setup("an empty family name to compare".into()));
        }
        Ok(CompareSpec {
            family: s.to_string(),
            shape: None,
        })
    }
}

/// The free names of `family` in a comparison with the main fit of `main` freeing
/// `main_free`, by the rule of the [module](self); `shape` the explicit list, if any.
pub fn free_names(
    main: &FluxFamily,
    family: &FluxFamily,
    main_free: &[String],
    shape: Option<&[String]>,
) -> Result<Vec<String>> {
    let declared: Vec<&String> = family.spec().parameters.keys().collect();
    let mut out: Vec<String> = Vec::new();
    let shapes: Vec<String> = match shape {
        Some(list) => {
            for n in list {
                if !declared.contains(&n) {
                    return Err(Error::Setup(format!(
                        "`{n}` is not a parameter of family `{}` (its parameters: {})",
                        family.spec().name,
                        if declared.is_empty() {
                            "none".to_string()
                        } else {
                            declared
                                .iter()
                                .map(|s| s.as_str())
                                .collect::<Vec<_>>()
                                .join(", ")
                        }
                    )));
                }
            }
            list.to_vec()
        }
        None => {
            let frees_shape = main_free
                .iter()
                .any(|n| main.spec().parameters.contains_key(n));
            if frees_shape {
                declared.iter().map(|s| s.to_string()).collect()
            } else {
                Vec::new()
            }
        }
    };
    for n in shapes {
        if !out.contains(&n) {
            out.push(n);
        }
    }
    for n in main_free {
        if PROBLEM_PARAMETERS.contains(&n.as_str()) && !out.contains(n) {
            out.push(n.clone());
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs_parse() {
        assert_eq!(
            CompareSpec::parse(" cubic ").unwrap(),
            CompareSpec {
                family: "cubic".into(),
                shape: None
            }
        );
        assert_eq!(
            CompareSpec::parse("cubic:gamma").unwrap().shape,
            Some(vec!["gamma".to_string()])
        );
        assert_eq!(
            CompareSpec::parse("two-inflection:c+gamma").unwrap().shape,
            Some(vec!["c".to_string(), "gamma".to_string()])
        );
        assert_eq!(CompareSpec::parse("quartic:").unwrap().shape, Some(vec![]));
        assert!(CompareSpec::parse("").is_err());
    }

    /// The rule: shape parameters follow the main fit's, translated; problem parameters
    /// carry over; an explicit list is checked.
    #[test]
    fn free_names_follow_the_rule() {
        let cubic = FluxFamily::load("cubic").unwrap();
        let quadratic = FluxFamily::load("quadratic").unwrap();
        let two = FluxFamily::load("two-inflection").unwrap();
        let free = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        assert_eq!(
            free_names(&cubic, &two, &free(&["gamma", "sr"]), None).unwrap(),
            ["c", "gamma", "sr"]
        );
        assert_eq!(
            free_names(&cubic, &quadratic, &free(&["gamma", "sr"]), None).unwrap(),
            ["sr"]
        );
        assert_eq!(
            free_names(&cubic, &two, &free(&["sr", "psi_a"]), None).unwrap(),
            ["sr", "psi_a"]
        );
        assert_eq!(
            free_names(&cubic, &two, &free(&["sr"]), Some(&free(&["c"]))).unwrap(),
            ["c", "sr"]
        );
        let e = free_names(&cubic, &quadratic, &free(&["sr"]), Some(&free(&["k"])))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("`k` is not a parameter of family `quadratic` (its parameters: none)"),
            "{e}"
        );
    }
}
