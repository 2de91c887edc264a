//! Flux families from RON: a formula in `phi` with named parameters, differentiated exactly
//! by the symbolic engine in [`crate::expr`] and evaluated through compiled tapes.
//!
//! ```ron
//! (
//!     name: "cubic",
//!     formula: "phi * (1 - phi) * (1 - gamma * phi)",
//!     parameters: { "gamma": (default: 0.9, min: 0.0, max: 1.0) },
//!     normalise: true,
//!     citation: "Gajjar & Gray (2014), eq. (3.4)",
//! )
//! ```

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::expr::{self, Expr, Tape, TaylorTape};
use crate::flux::Flux;

/// The variable of every flux formula.
pub const VARIABLE: &str = "phi";

/// One declared parameter of a family.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParameterSpec {
    /// Value used when the user sets none.
    pub default: f64,
    /// Smallest admissible value (unbounded if absent).
    #[serde(default)]
    pub min: Option<f64>,
    /// Largest admissible value (unbounded if absent).
    #[serde(default)]
    pub max: Option<f64>,
    /// What the parameter means.
    #[serde(default)]
    pub description: Option<String>,
}

/// A family as written in a RON file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FamilySpec {
    /// Short name, used in messages and output.
    pub name: String,
    /// F(phi) as a formula in `phi` and the parameters.
    pub formula: String,
    /// Declared parameters, by name.
    #[serde(default)]
    pub parameters: BTreeMap<String, ParameterSpec>,
    /// Scale F so that its maximum over [0, 1] is 1/4, as the paper does for (3.4).
    #[serde(default = "default_true")]
    pub normalise: bool,
    /// Where the family comes from.
    #[serde(default)]
    pub citation: Option<String>,
    /// A sentence on what the family models.
    #[serde(default)]
    pub description: Option<String>,
}

fn default_true() -> bool {
    true
}

/// The built-in families, embedded so that `--flux cubic` works from any directory.
pub const BUILTIN: &[(&str, &str)] = &[
    ("quadratic", include_str!("../../../fluxes/quadratic.ron")),
    ("cubic", include_str!("../../../fluxes/cubic.ron")),
    ("quartic", include_str!("../../../fluxes/quartic.ron")),
    (
        "logarithmic",
        include_str!("../../../fluxes/logarithmic.ron"),
    ),
    (
        "two-inflection",
        include_str!("../../../fluxes/two-inflection.ron"),
    ),
];

/// A parsed family: the formula and its exact symbolic derivatives.
#[derive(Debug, Clone)]
pub struct FluxFamily {
    spec: FamilySpec,
    /// F with parameters still symbolic.
    formula: Expr,
    /// F', F'', F''' with parameters still symbolic; `None` from the first that is larger
    /// than [`expr::MAX_DERIVATIVE_NODES`] (the numerics then use Taylor propagation).
    derivatives: [Option<Expr>; 3],
}

impl FluxFamily {
    /// Parse a family from RON text; `source_name` is used in error messages.
    pub fn from_ron(text: &str, source_name: &str) -> Result<Self> {
        // Optional fields are written bare (`min: 0.0`, not `min: Some(0.0)`).
        let options = ron::Options::default()
            .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME);
        let spec: FamilySpec = options
            .from_str(crate::input::strip_bom(text))
            .map_err(|e| Error::Ron {
                source_name: source_name.to_string(),
                line: e.span.start.line,
                column: e.span.start.col,
                message: e.code.to_string(),
            })?;
        Self::from_spec(spec)
    }

    /// Build a family from its specification.
    pub fn from_spec(spec: FamilySpec) -> Result<Self> {
        for (name, p) in &spec.parameters {
            let bad = |message: String| Error::BadFamily {
                family: spec.name.clone(),
                message,
            };
            if name == VARIABLE || !is_identifier(name) {
                return Err(bad(format!("`{name}` cannot be a parameter name")));
            }
            let (lo, hi) = (
                p.min.unwrap_or(f64::NEG_INFINITY),
                p.max.unwrap_or(f64::INFINITY),
            );
            if !p.default.is_finite() || p.default < lo || p.default > hi {
                return Err(bad(format!(
                    "default {} of `{name}` is outside its range [{lo}, {hi}]",
                    p.default
                )));
            }
        }
        let mut known: Vec<&str> = vec![VARIABLE];
        known.extend(spec.parameters.keys().map(String::as_str));
        let f = expr::parse(&spec.formula, &known).map_err(|e| Error::Formula {
            family: spec.name.clone(),
            formula: spec.formula.clone(),
            column: e.column,
            message: e.message.clone(),
            caret: format!("{}^", " ".repeat(e.column.saturating_sub(1))),
        })?;
        let cap = expr::MAX_DERIVATIVE_NODES;
        // Differentiate the simplified formula: repeated factors are collected into powers
        // first, so a product of n equal factors has a 3-term derivative, not n terms.
        let d1 = f.simplify().diff_capped(VARIABLE, cap);
        let d2 = d1.as_ref().and_then(|d| d.diff_capped(VARIABLE, cap));
        let d3 = d2.as_ref().and_then(|d| d.diff_capped(VARIABLE, cap));
        Ok(FluxFamily {
            spec,
            formula: f,
            derivatives: [d1, d2, d3],
        })
    }

    /// Load a family by built-in name or from a RON file path.
    pub fn load(name_or_path: &str) -> Result<Self> {
        if let Some((name, text)) = BUILTIN.iter().find(|(n, _)| *n == name_or_path) {
            return Self::from_ron(text, &format!("built-in `{name}`"));
        }
        let path = std::path::Path::new(name_or_path);
        if path.exists() {
            let text = crate::input::read_text_file(name_or_path)?;
            return Self::from_ron(&text, name_or_path);
        }
        Err(Error::UnknownFlux {
            name: name_or_path.to_string(),
            known: BUILTIN
                .iter()
                .map(|(n, _)| *n)
                .collect::<Vec<_>>()
                .join(", "),
        })
    }

    /// The specification as read.
    pub fn spec(&self) -> &FamilySpec {
        &self.spec
    }

    /// The family name.
    pub fn name(&self) -> &str {
        &self.spec.name
    }

    /// F, F', F'' and F''' as simplified formulas with the parameters still symbolic. A
    /// derivative larger than [`expr::MAX_DERIVATIVE_NODES`] nodes is not written out; its
    /// text says so.
    pub fn formulas(&self) -> [String; 4] {
        let [d1, d2, d3] = self.derivatives.clone().map(|d| match d {
            Some(e) => e.to_string(),
            None => format!(
                "(not shown: more than {} terms and factors; evaluated by Taylor propagation)",
                expr::MAX_DERIVATIVE_NODES
            ),
        });
        [self.formula.to_string(), d1, d2, d3]
    }

    /// Parse `name=value` settings (the CLI's `--set`).
    pub fn parse_settings(&self, settings: &[String]) -> Result<Vec<(String, f64)>> {
        settings
            .iter()
            .map(|s| {
                let (name, value) = s.split_once('=').ok_or_else(|| Error::BadSetting {
                    text: s.clone(),
                    reason: "expected NAME=VALUE".to_string(),
                })?;
                let value: f64 = value.trim().parse().map_err(|_| Error::BadSetting {
                    text: s.clone(),
                    reason: format!("`{}` is not a number", value.trim()),
                })?;
                if !value.is_finite() {
                    return Err(Error::BadSetting {
                        text: s.clone(),
                        reason: "the value must be finite".to_string(),
                    });
                }
                Ok((name.trim().to_string(), value))
            })
            .collect()
    }

    /// The full parameter set: defaults overridden by `settings`, each checked.
    pub fn resolve(&self, settings: &[(String, f64)]) -> Result<BTreeMap<String, f64>> {
        let mut values: BTreeMap<String, f64> = self
            .spec
            .parameters
            .iter()
            .map(|(k, p)| (k.clone(), p.default))
            .collect();
        for (name, value) in settings {
            let Some(p) = self.spec.parameters.get(name) else {
                return Err(Error::UnknownParameter {
                    family: self.spec.name.clone(),
                    name: name.clone(),
                    known: if self.spec.parameters.is_empty() {
                        "none".to_string()
                    } else {
                        self.spec
                            .parameters
                            .keys()
                            .cloned()
                            .collect::<Vec<_>>()
                            .join(", ")
                    },
                });
            };
            let (lo, hi) = (
                p.min.unwrap_or(f64::NEG_INFINITY),
                p.max.unwrap_or(f64::INFINITY),
            );
            if !(lo..=hi).contains(value) {
                return Err(Error::ParameterOutOfRange {
                    family: self.spec.name.clone(),
                    name: name.clone(),
                    value: *value,
                    min: lo,
                    max: hi,
                });
            }
            values.insert(name.clone(), *value);
        }
        Ok(values)
    }

    /// Instantiate with parameter values (defaults for those not set), normalise if the
    /// family asks for it, and validate the result against (2.13).
    pub fn instantiate(&self, settings: &[(String, f64)]) -> Result<ExprFlux> {
        let values = self.resolve(settings)?;
        let subs: Vec<(&str, f64)> = values.iter().map(|(k, v)| (k.as_str(), *v)).collect();
        let f = self.formula.substitute(&subs);
        let compile = |outs: &[Expr]| {
            Tape::compile(outs, VARIABLE).map_err(|e| Error::BadFamily {
                family: self.spec.name.clone(),
                message: format!("cannot compile: {e}"),
            })
        };
        let label = if values.is_empty() {
            self.spec.name.clone()
        } else {
            let p: Vec<String> = values.iter().map(|(k, v)| format!("{k}={v}")).collect();
            format!("{}({})", self.spec.name, p.join(", "))
        };
        let symbolic = match &self.derivatives {
            [Some(d1), Some(d2), Some(d3)] => {
                let [d1, d2, d3] = [d1, d2, d3].map(|e| e.substitute(&subs));
                Some(Box::new(SymbolicTapes {
                    tape_df: compile(std::slice::from_ref(&d1))?,
                    tape_d2f: compile(std::slice::from_ref(&d2))?,
                    tape_d3f: compile(std::slice::from_ref(&d3))?,
                    tape_01: compile(&[f.clone(), d1.clone()])?,
                    tape_012: compile(&[f.clone(), d1, d2])?,
                }))
            }
            _ => None,
        };
        let taylor = TaylorTape::compile(&f, VARIABLE).map_err(|e| Error::BadFamily {
            family: self.spec.name.clone(),
            message: format!("cannot compile: {e}"),
        })?;
        let mut flux = ExprFlux {
            label,
            scale: 1.0,
            tape_f: compile(std::slice::from_ref(&f))?,
            symbolic,
            taylor,
            polynomial: crate::expr::polynomial_coefficients(&f, VARIABLE),
            parameters: values,
        };
        crate::analysis::validate(&flux)?;
        if self.spec.normalise {
            let (_, fmax) = crate::analysis::maximum(&flux)?;
            flux.scale = 0.25 / fmax;
        }
        Ok(flux)
    }
}

fn is_identifier(s: &str) -> bool {
    let mut c = s.chars();
    matches!(c.next(), Some(ch) if ch.is_ascii_alphabetic() || ch == '_')
        && c.all(|ch| ch.is_ascii_alphanumeric() || ch == '_')
}

/// A family member: compiled tapes of F, F', F'', F''' times the normalisation scale.
#[derive(Debug, Clone)]
pub struct ExprFlux {
    label: String,
    scale: f64,
    tape_f: Tape,
    /// Tapes of the symbolic derivatives, when they are small enough to exist.
    symbolic: Option<Box<SymbolicTapes>>,
    /// F compiled for forward-mode Taylor propagation: the derivatives when `symbolic` is
    /// `None`, and the interval enclosures of the validation in any case.
    taylor: TaylorTape,
    parameters: BTreeMap<String, f64>,
    /// The formula's polynomial coefficients, when it is a polynomial in phi.
    polynomial: Option<Vec<f64>>,
}

/// Compiled symbolic derivatives: faster than Taylor propagation for small formulas
/// (polynomials get the factored Horner back ends).
#[derive(Debug, Clone)]
struct SymbolicTapes {
    tape_df: Tape,
    tape_d2f: Tape,
    tape_d3f: Tape,
    tape_01: Tape,
    tape_012: Tape,
}

impl ExprFlux {
    /// The ascending coefficients of the formula (before the normalisation scale) when it
    /// is a polynomial in phi, found by exact symbolic expansion; `None` otherwise. This is
    /// the family's structure that engines with closed forms recognise their flux by.
    pub fn polynomial(&self) -> Option<&[f64]> {
        self.polynomial.as_deref()
    }
    /// The parameter values this member was built with.
    pub fn parameters(&self) -> &BTreeMap<String, f64> {
        &self.parameters
    }
    /// The normalisation factor applied (1 when the family does not normalise).
    pub fn scale(&self) -> f64 {
        self.scale
    }
    /// F compiled for Taylor propagation (unscaled: multiply by [`ExprFlux::scale`]).
    pub fn taylor_tape(&self) -> &TaylorTape {
        &self.taylor
    }
    /// Whether F', F'', F''' come from symbolic derivatives (else from Taylor propagation).
    pub fn has_symbolic_derivatives(&self) -> bool {
        self.symbolic.is_some()
    }
    #[inline]
    fn jet(&self, phi: f64) -> [f64; 4] {
        self.taylor.eval(phi).map(|v| v * self.scale)
    }
}

#[inline]
fn one(t: &Tape, x: f64) -> f64 {
    let mut o = [0.0];
    t.eval(x, &mut o);
    o[0]
}

impl Flux for ExprFlux {
    #[inline]
    fn f(&self, phi: f64) -> f64 {
        self.scale * one(&self.tape_f, phi)
    }
    #[inline]
    fn df(&self, phi: f64) -> f64 {
        match &self.symbolic {
            Some(s) => self.scale * one(&s.tape_df, phi),
            None => self.jet(phi)[1],
        }
    }
    #[inline]
    fn d2f(&self, phi: f64) -> f64 {
        match &self.symbolic {
            Some(s) => self.scale * one(&s.tape_d2f, phi),
            None => self.jet(phi)[2],
        }
    }
    fn d3f(&self, phi: f64) -> Option<f64> {
        Some(match &self.symbolic {
            Some(s) => self.scale * one(&s.tape_d3f, phi),
            None => self.jet(phi)[3],
        })
    }
    #[inline]
    fn eval2(&self, phi: f64) -> [f64; 3] {
        match &self.symbolic {
            Some(s) => {
                let mut o = [0.0; 3];
                s.tape_012.eval(phi, &mut o);
                o.map(|v| v * self.scale)
            }
            None => {
                let [f, d1, d2, _] = self.jet(phi);
                [f, d1, d2]
            }
        }
    }
    #[inline]
    fn eval1(&self, phi: f64) -> [f64; 2] {
        match &self.symbolic {
            Some(s) => {
                let mut o = [0.0; 2];
                s.tape_01.eval(phi, &mut o);
                o.map(|v| v * self.scale)
            }
            None => {
                let [f, d1, _, _] = self.jet(phi);
                [f, d1]
            }
        }
    }
    fn name(&self) -> String {
        self.label.clone()
    }
    fn applied_scale(&self) -> f64 {
        self.scale
    }
}

/// Load a family and instantiate it with `--set`-style settings in one step.
pub fn load_flux(name_or_path: &str, settings: &[String]) -> Result<ExprFlux> {
    let family = FluxFamily::load(name_or_path)?;
    let parsed = family.parse_settings(settings)?;
    family.instantiate(&parsed)
}
