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
    /// Declared parameters, by name (each once: a repeated name is an error, not "the last
    /// one wins").
    #[serde(default, deserialize_with = "unique_parameters")]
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

/// A map of parameters that refuses a repeated name.
fn unique_parameters<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> std::result::Result<BTreeMap<String, ParameterSpec>, D::Error> {
    struct Unique;
    impl<'de> serde::de::Visitor<'de> for Unique {
        type Value = BTreeMap<String, ParameterSpec>;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str("a map of parameter names to (default: ..) specifications")
        }
        fn visit_map<A: serde::de::MapAccess<'de>>(
            self,
            mut map: A,
        ) -> std::result::Result<Self::Value, A::Error> {
            let mut out = BTreeMap::new();
            while let Some((k, v)) = map.next_entry::<String, ParameterSpec>()? {
                if out.contains_key(&k) {
                    return Err(serde::de::Error::custom(format!(
                        "parameter `{k}` is declared twice"
                    )));
                }
                out.insert(k, v);
            }
            Ok(out)
        }
    }
    d.deserialize_map(Unique)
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

/// A collected derivative is printed only if at most this many times the size of the
/// simplified one: expanding products of sums can multiply the terms.
const PRINT_GROWTH_MAX: usize = 2;
/// Grid of [0, 1] on which a collected derivative is checked against the simplified one.
const PRINT_CHECK_POINTS: usize = 256;
/// Largest difference between the collected and the simplified derivative on the grid,
/// relative to the largest |value| there: the expanded coefficients carry a few ulps each
/// (`collect::COEF_RTOL`), and an expansion that cancels worse than this (a narrow bump
/// `1 + 1e12 (phi - 0.3)^2`) is not shown expanded.
const PRINT_CHECK_RTOL: f64 = 1e-10;

/// `d` collected for printing, or as it is when collecting does not pay or does not agree.
fn printed(d: &Expr, defaults: &[(&str, f64)]) -> Expr {
    match d.collected(VARIABLE) {
        Some(c) if c.size() <= PRINT_GROWTH_MAX * d.size() && agrees(&c, d, defaults) => c,
        _ => d.clone(),
    }
}

/// Whether `c` equals `d` on the grid of [0, 1] (where `d` is finite) at `defaults`.
fn agrees(c: &Expr, d: &Expr, defaults: &[(&str, f64)]) -> bool {
    let mut vars: Vec<(&str, f64)> = defaults.to_vec();
    vars.push((VARIABLE, 0.0));
    let at = |e: &Expr, x: f64, vars: &mut Vec<(&str, f64)>| {
        vars.last_mut().expect("phi was pushed").1 = x;
        e.eval(vars)
    };
    let (mut diff, mut size) = (0.0f64, 0.0f64);
    for i in 0..=PRINT_CHECK_POINTS {
        let x = i as f64 / PRINT_CHECK_POINTS as f64;
        let (a, b) = (at(d, x, &mut vars), at(c, x, &mut vars));
        if !a.is_finite() {
            continue;
        }
        if !b.is_finite() {
            return false;
        }
        diff = diff.max((a - b).abs());
        size = size.max(a.abs());
    }
    diff <= PRINT_CHECK_RTOL * size
}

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

    /// A family from a formula alone, as a user types it inline (`segflux --formula`,
    /// Python's `Flux.from_formula`): each of `parameters` is declared with its value as
    /// the default and no bounds, and `name` names it in messages and output.
    ///
    /// ```
    /// use segflux_generic::FluxFamily;
    /// let f = FluxFamily::from_formula("phi*(1-phi)*(1-g*phi)^2", &[("g".into(), 0.6)], true, "formula")?;
    /// assert_eq!(f.spec().parameters["g"].default, 0.6);
    /// # Ok::<(), segflux_generic::Error>(())
    /// ```
    pub fn from_formula(
        formula: &str,
        parameters: &[(String, f64)],
        normalise: bool,
        name: &str,
    ) -> Result<Self> {
        let mut spec = FamilySpec {
            name: name.to_string(),
            formula: formula.to_string(),
            parameters: BTreeMap::new(),
            normalise,
            citation: None,
            description: None,
        };
        for (k, v) in parameters {
            let p = ParameterSpec {
                default: *v,
                min: None,
                max: None,
                description: None,
            };
            if spec.parameters.insert(k.clone(), p).is_some() {
                return Err(Error::BadFamily {
                    family: name.to_string(),
                    message: format!("the parameter `{k}` is given twice"),
                });
            }
        }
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
            if name == "pi" || name == "e" {
                return Err(bad(format!(
                    "`{name}` cannot be a parameter name: it is the constant {name} in formulas"
                )));
            }
            if expr::is_function_name(name) {
                return Err(bad(format!(
                    "`{name}` cannot be a parameter name: it is a function in formulas"
                )));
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
        let f = expr::parse(&spec.formula, &known)
            .map_err(|e| Error::formula(&spec.name, &spec.formula, &e))?;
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
    ///
    /// Each derivative is printed in its collected form ([`Expr::collected`]: expanded,
    /// common factors out, grouped by powers of phi) when that is not much larger than the
    /// simplified one and agrees with it at the parameters' defaults on a grid of [0, 1];
    /// otherwise as simplified.
    pub fn formulas(&self) -> [String; 4] {
        let defaults: Vec<(&str, f64)> = self
            .spec
            .parameters
            .iter()
            .map(|(k, p)| (k.as_str(), p.default))
            .collect();
        let [d1, d2, d3] = self.derivatives.clone().map(|d| match d {
            Some(e) => printed(&e, &defaults).to_string(),
            None => format!(
                "(not shown: more than {} terms and factors; evaluated by Taylor propagation)",
                expr::MAX_DERIVATIVE_NODES
            ),
        });
        [self.formula.to_string(), d1, d2, d3]
    }

    /// Parse `name=value` parameter settings ([`parse_assignments`]).
    pub fn parse_settings(&self, settings: &[String]) -> Result<Vec<(String, f64)>> {
        parse_assignments(settings)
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
        // Scale-robust numerics: a formula whose values are far from 1 (a factor 1e-320 or
        // 1e200, exp(547 + phi)) is multiplied by a power of two first, exactly, so that
        // every later step works with values of order one.
        let prescale = prescale_exponent(&f);
        let pre = |e: Expr| prescaled(e, prescale);
        let f = pre(f);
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
                let [d1, d2, d3] = [d1, d2, d3].map(|e| pre(e.substitute(&subs)));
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
            prescale,
            certificate: None,
            tape_f: compile(std::slice::from_ref(&f))?,
            symbolic,
            taylor,
            polynomial: crate::expr::polynomial_coefficients(&f, VARIABLE),
            family: self.spec.name.clone(),
            parameters: values,
        };
        crate::analysis::validate(&flux)?;
        let f_size = crate::analysis::sampled_size(&flux);
        flux.certificate = crate::rigorous::certify(&flux, f_size)?;
        let fmax = match &flux.certificate {
            Some(c) => flux.f(c.phi_max),
            None => crate::analysis::maximum(&flux)?.1,
        };
        flux.scale = if self.spec.normalise {
            0.25 / fmax
        } else if prescale.abs() <= 1022 {
            // Undo the prescaling exactly.
            pow2(-prescale)
        } else {
            f64::INFINITY // an unnormalised F below 1e-307 or above 1e307: reported below
        };
        if !(flux.scale.is_finite() && flux.scale > 0.0) {
            return Err(Error::ScaleOverflow {
                flux: flux.label.clone(),
                max_f: fmax,
                prescale,
            });
        }
        Ok(flux)
    }
}

/// |F| sampled below 2^-LIMIT or above 2^LIMIT triggers the prescaling: values there are
/// far from both ends of the f64 range, so ordinary fluxes are never touched (their
/// results stay bit for bit as before).
const PRESCALE_LIMIT: i32 = 100;

/// The power of two k such that 2^k F has a largest sampled |value| near 1/4; 0 when F is
/// already within 2^+-PRESCALE_LIMIT of that, or has no finite non-zero sample.
fn prescale_exponent(f: &Expr) -> i32 {
    let n = 64;
    let m = (1..n)
        .map(|i| f.eval(&[(VARIABLE, i as f64 / n as f64)]).abs())
        .filter(|v| v.is_finite())
        .fold(0.0f64, f64::max);
    if m == 0.0 || !m.is_finite() {
        return 0;
    }
    let k = -(m.log2().round() as i32) - 2;
    if k.abs() <= PRESCALE_LIMIT {
        0
    } else {
        k
    }
}

/// 2^k for |k| <= 1022, exactly.
fn pow2(k: i32) -> f64 {
    f64::from_bits(((k.clamp(-1022, 1023) + 1023) as u64) << 52)
}

/// `2^k * e`: the factor is split in two halves (each a normal f64) and folded into the
/// coefficient of every term, exactly.
fn prescaled(e: Expr, k: i32) -> Expr {
    if k == 0 {
        return e;
    }
    let k1 = k / 2;
    e.scale_terms(&[pow2(k1), pow2(k - k1)])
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
    /// The factor applied to the tapes' outputs (which compute 2^prescale F).
    scale: f64,
    /// The tapes compute 2^prescale times the formula.
    prescale: i32,
    /// What the interval search proved at construction.
    certificate: Option<crate::rigorous::Certificate>,
    tape_f: Tape,
    /// Tapes of the symbolic derivatives, when they are small enough to exist.
    symbolic: Option<Box<SymbolicTapes>>,
    /// F compiled for forward-mode Taylor propagation: the derivatives when `symbolic` is
    /// `None`, and the interval enclosures of the validation in any case.
    taylor: TaylorTape,
    parameters: BTreeMap<String, f64>,
    /// The formula's polynomial coefficients, when it is a polynomial in phi.
    polynomial: Option<Vec<f64>>,
    /// The family's name.
    family: String,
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
    /// The name of the family this member belongs to (`cubic` for `cubic(gamma=0.9)`).
    pub fn family(&self) -> &str {
        &self.family
    }
    /// The parameter values this member was built with.
    pub fn parameters(&self) -> &BTreeMap<String, f64> {
        &self.parameters
    }
    /// The normalisation factor applied to the formula (1 when the family does not
    /// normalise); infinite or zero when it is beyond the f64 range (see
    /// [`ExprFlux::log10_scale`]).
    pub fn scale(&self) -> f64 {
        self.scale * pow2(self.prescale / 2) * pow2(self.prescale - self.prescale / 2)
    }
    /// log10 of the normalisation factor, finite even where the factor itself is not
    /// representable (a formula of size 1e-320 needs a factor near 1e320).
    pub fn log10_scale(&self) -> f64 {
        self.scale.log10() + self.prescale as f64 * std::f64::consts::LOG10_2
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
        self.scale()
    }
    fn enclose(&self, x: crate::interval::Interval) -> Option<[crate::interval::Interval; 4]> {
        let s = crate::interval::Interval::point(self.scale);
        Some(self.taylor.eval_jet(x).derivatives().map(|v| v * s))
    }
    fn certificate(&self) -> Option<&crate::rigorous::Certificate> {
        self.certificate.as_ref()
    }
}

/// Load a family and instantiate it with `name=value` settings in one step.
pub fn load_flux(name_or_path: &str, settings: &[String]) -> Result<ExprFlux> {
    let family = FluxFamily::load(name_or_path)?;
    let parsed = family.parse_settings(settings)?;
    family.instantiate(&parsed)
}

/// Parse `name=value` settings (whitespace around either side is dropped; the value must be
/// a finite number), with no family to check the names against: [`FluxFamily::from_formula`]
/// declares its parameters from them.
pub fn parse_assignments(settings: &[String]) -> Result<Vec<(String, f64)>> {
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

#[cfg(test)]
mod tests {
    use super::*;

    fn fam(formula: &str) -> FluxFamily {
        FluxFamily::from_spec(FamilySpec {
            name: "t".into(),
            formula: formula.into(),
            parameters: BTreeMap::new(),
            normalise: true,
            citation: None,
            description: None,
        })
        .unwrap()
    }

    fn member(formula: &str) -> Result<ExprFlux> {
        fam(formula).instantiate(&[])
    }

    /// Printed derivatives against forward-mode Taylor propagation of F (which does not use
    /// the symbolic derivatives): the expanded coefficients carry a few ulps each, so the
    /// two agree to well below 1e-9 of the largest |F^(k)| on the grid.
    const PRINTED_RTOL: f64 = 1e-9;

    #[test]
    fn printed_derivatives_are_collected_and_parse_back_to_the_tape_values() {
        let cubic = FluxFamily::load("cubic").unwrap();
        let [_, d1, d2, _] = cubic.formulas();
        assert_eq!(d1, "1 - 2 * (1 + gamma) * phi + 3 * gamma * phi^2");
        assert_eq!(d2, "6 * gamma * phi - 2 * (1 + gamma)");
        let quartic = FluxFamily::load("quartic").unwrap();
        assert_eq!(
            quartic.formulas()[2],
            "6 * gamma * (2 + gamma) * phi - 2 * (1 + 2 * gamma) - 12 * gamma^2 * phi^2"
        );
        let equal = String::from("phi*(1-phi)*") + &vec!["(1+0.001*phi)"; 998].join("*");
        assert_eq!(
            fam(&equal).formulas()[1],
            "(1 + 0.001 * phi)^997 * (1 - 1.001 * phi - phi^2)"
        );
        assert_eq!(
            fam("phi*(1-phi)*exp(-300*phi)").formulas()[1],
            "exp(-300 * phi) * (1 - 302 * phi + 300 * phi^2)"
        );
        let spec = |formula: &str, params: &[(&str, f64)]| FamilySpec {
            name: "t".into(),
            formula: formula.into(),
            parameters: params
                .iter()
                .map(|&(k, v)| {
                    let p = ParameterSpec {
                        default: v,
                        min: None,
                        max: None,
                        description: None,
                    };
                    (k.to_string(), p)
                })
                .collect(),
            normalise: true,
            citation: None,
            description: None,
        };
        type Settings<'a> = Vec<Vec<(&'a str, f64)>>;
        let cases: Vec<(FluxFamily, Settings)> = vec![
            (
                cubic,
                vec![
                    vec![("gamma", 0.9)],
                    vec![("gamma", 0.3)],
                    vec![("gamma", 1.0)],
                ],
            ),
            (quartic, vec![vec![("gamma", 0.8)], vec![("gamma", 0.2)]]),
            (
                FluxFamily::load("logarithmic").unwrap(),
                vec![vec![("eps", 0.1)], vec![("eps", 2.0)]],
            ),
            (
                FluxFamily::from_spec(spec("phi*(1-phi)*(1+k*phi)^3", &[("k", 0.5)])).unwrap(),
                vec![vec![("k", 0.5)], vec![("k", -0.7)]],
            ),
            (
                FluxFamily::from_spec(spec(
                    "phi*(1-phi)*(1-gamma*phi)*(phi+c)",
                    &[("gamma", 0.9), ("c", 0.1)],
                ))
                .unwrap(),
                vec![
                    vec![("gamma", 0.9), ("c", 0.1)],
                    vec![("gamma", 0.4), ("c", 2.0)],
                ],
            ),
            (fam(&equal), vec![vec![]]),
            (fam("phi*(1-phi)*exp(-300*phi)"), vec![vec![]]),
            (
                fam("phi*(1-phi)*(1+1/(1+1e12*(phi-0.3001)^2))"),
                vec![vec![]],
            ),
            (
                fam("phi^2*(1-phi)/(phi+0.2)^2 + sqrt(phi)*(1-phi)*(2+phi)^2"),
                vec![vec![]],
            ),
        ];
        for (family, settings) in cases {
            let mut known: Vec<&str> = vec![VARIABLE];
            known.extend(family.spec().parameters.keys().map(String::as_str));
            let texts = family.formulas();
            let printed: Vec<Expr> = texts[1..3]
                .iter()
                .map(|t| expr::parse(t, &known).unwrap_or_else(|e| panic!("{t}: {e:?}")))
                .collect();
            for values in settings {
                let f = family.formula.substitute(&values);
                let taylor = TaylorTape::compile(&f, VARIABLE).unwrap();
                let grid: Vec<f64> = (1..200).map(|i| i as f64 / 200.0).collect();
                for (k, p) in printed.iter().enumerate() {
                    let want: Vec<f64> = grid.iter().map(|&x| taylor.eval(x)[k + 1]).collect();
                    let size = want.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                    for (&x, w) in grid.iter().zip(&want) {
                        let mut vars = values.clone();
                        vars.push((VARIABLE, x));
                        let got = p.eval(&vars);
                        assert!(
                            (got - w).abs() <= PRINTED_RTOL * size,
                            "{} at {values:?}, phi {x}: {got} vs {w}",
                            texts[k + 1]
                        );
                    }
                }
            }
        }
    }

    /// The largest F on a dense grid, and where: an independent check of phi_max.
    fn dense_max(f: &ExprFlux, n: usize) -> (f64, f64) {
        (0..=n)
            .map(|i| i as f64 / n as f64)
            .map(|x| (x, f.f(x)))
            .fold(
                (0.0, f64::NEG_INFINITY),
                |a, b| if b.1 > a.1 { b } else { a },
            )
    }

    #[test]
    fn duplicate_and_shadowing_parameters_are_rejected() {
        let dup = r#"(name: "d", formula: "phi*(1-phi)*(1-g*phi)",
            parameters: {"g": (default: 0.1), "g": (default: 0.9)})"#;
        let e = FluxFamily::from_ron(dup, "dup.ron").unwrap_err();
        assert!(
            e.to_string().contains("parameter `g` is declared twice"),
            "{e}"
        );
        assert!(matches!(e, Error::Ron { line: 2, .. }), "{e:?}");
        for name in ["pi", "e", "exp"] {
            let text = format!(
                r#"(name: "s", formula: "phi*(1-phi)", parameters: {{"{name}": (default: 1.0)}})"#
            );
            let e = FluxFamily::from_ron(&text, "s.ron").unwrap_err();
            assert!(e.to_string().contains("cannot be a parameter name"), "{e}");
        }
    }

    /// A kink of abs or a jump of sign inside [0, 1] (or at an end, where the symbolic
    /// one-sided derivative is wrong) makes F'' unbounded in every enclosure of the kink:
    /// the proof of (2.13) fails there with the box that holds it. (The fuzzer's input
    /// `sign(9*phi)*exp(-131*phi)` was analysed with a maximum below its supremum.)
    #[test]
    fn kinks_and_jumps_are_rejected_where_they_are() {
        for (formula, at) in [
            ("sign(9*phi)*exp(-131*phi)", 0.0),
            ("phi*(1-phi)*(1+abs(phi-0.3))", 0.3),
            ("phi*(1-phi)*(2+sign(phi-0.7))", 0.7),
            ("abs(phi)*(1-phi)", 0.0),
        ] {
            match member(formula) {
                Err(Error::NotProven { lo, hi, reason, .. }) => {
                    assert!(
                        lo <= at && at <= hi && hi - lo < 1e-6,
                        "{formula}: {lo} {hi}"
                    );
                    assert_eq!(reason, crate::rigorous::Unproven::Unbounded, "{formula}");
                }
                r => panic!("{formula}: {r:?}"),
            }
        }
        // abs and sign of quantities that keep their sign on [0, 1] are smooth there.
        for formula in ["phi*(1-phi)*abs(2-phi)", "phi*(1-phi)*(2+sign(phi+0.5))"] {
            member(formula).unwrap_or_else(|e| panic!("{formula}: {e}"));
        }
    }

    #[test]
    fn poles_and_negative_bands_are_rejected() {
        let e = member("phi*(1-phi)/((phi-0.3)^2)").unwrap_err();
        match e {
            Error::NotProven { lo, hi, reason, .. } => {
                assert!(lo <= 0.3 && 0.3 <= hi && hi - lo < 1e-9, "{lo} {hi}");
                assert_eq!(reason, crate::rigorous::Unproven::Unbounded);
            }
            e => panic!("{e}"),
        }
        let e = member("phi*(1-phi)*(1-2*exp(-((phi-0.3001)/1e-4)^2))").unwrap_err();
        assert!(
            matches!(e, Error::NotPositive { phi, value, .. } if (phi - 0.3001).abs() < 2e-4 && value < 0.0),
            "{e}"
        );
        // Narrower still: a dip of width 1e-7 that no sampling grid would see.
        let e = member("phi*(1-phi)*(1-2*exp(-((phi-0.3001)/1e-7)^2))").unwrap_err();
        assert!(matches!(e, Error::NotPositive { .. }), "{e}");
        // Touching zero inside: F = phi (1 - phi) (phi - 0.5)^2 is not positive at 0.5.
        assert!(member("phi*(1-phi)*(phi-0.5)^2").is_err());
    }

    #[test]
    fn narrow_features_are_found_once() {
        for (formula, width) in [
            ("phi*(1-phi)*(1+1/(1+1e12*(phi-0.3001)^2))", 1e-6),
            ("phi*(1-phi)*(1+exp(-((phi-0.3001)/0.002)^2))", 2e-3),
            ("phi*(1-phi)*(1+exp(-((phi-0.7001)/1e-6)^2))", 1e-6),
        ] {
            let f = member(formula).unwrap();
            let a = crate::analyse(&f).unwrap();
            // Dense search at a tenth of the feature's width, around the feature.
            let (mut bx, mut bv) = dense_max(&f, 1000);
            let c = if formula.contains("0.7001") {
                0.7001
            } else {
                0.3001
            };
            for i in 0..=2000 {
                let x = c + (i as f64 - 1000.0) * width / 100.0;
                if f.f(x) > bv {
                    (bx, bv) = (x, f.f(x));
                }
            }
            assert!(
                (a.phi_max - bx).abs() < width / 50.0,
                "{formula}: {} vs {bx}",
                a.phi_max
            );
            assert!(f.f(a.phi_max) >= bv * (1.0 - 1e-12), "{formula}");
            // A bump on a concave background has two inflections on each side.
            assert_eq!(a.inflections.len(), 4, "{formula}: {:?}", a.inflections);
            for w in a.inflections.windows(2) {
                assert!(w[1] - w[0] > width / 10.0, "{formula}: {:?}", a.inflections);
            }
            for &x in &a.inflections {
                let h = width * 1e-3;
                assert!(f.d2f(x - h) * f.d2f(x + h) < 0.0, "{formula}: {x}");
            }
        }
    }

    #[test]
    fn any_positive_scale_of_f_gives_the_same_analysis() {
        // phi (1 - phi) exp(phi): F' = 0 where 1 - phi - phi^2 = 0, phi = (sqrt 5 - 1)/2.
        let golden = (5f64.sqrt() - 1.0) / 2.0;
        for formula in [
            "phi*(1-phi)*exp(phi)",
            "phi*(1-phi)*exp(phi)*1e200",
            "phi*(1-phi)*exp(phi)*1e-300",
            "phi*(1-phi)*exp(phi)*1e-320",
            "phi*(1-phi)*exp(547+phi)",
            "phi*(1-phi)*exp(-700+phi)",
        ] {
            let f = member(formula).unwrap();
            let a = crate::analyse(&f).unwrap();
            assert!(
                (a.phi_max - golden).abs() < 1e-14,
                "{formula}: {}",
                a.phi_max
            );
            assert!((a.f_max - 0.25).abs() < 1e-15, "{formula}");
            assert!(a.inflections.is_empty(), "{formula}");
            assert!(f.log10_scale().is_finite());
        }
        let f = member("phi*(1-phi)*exp(phi)*1e-320").unwrap();
        // The raw maximum is 1e-320 golden (1 - golden) e^golden (1e-320 as parsed).
        let want = (0.25 / golden / (1.0 - golden) / golden.exp()).log10() - 1e-320f64.log10();
        assert!(
            (f.log10_scale() - want).abs() < 1e-9,
            "{} vs {want}",
            f.log10_scale()
        );
    }

    #[test]
    fn maxima_in_the_first_scan_cell_are_found() {
        // phi (1 - phi) e^(-300 phi): F' = 0 where (1 - 2 phi) - 300 phi (1 - phi) = 0.
        let f = member("phi*(1-phi)*exp(-300*phi)").unwrap();
        let a = crate::analyse(&f).unwrap();
        let (qa, qb, qc) = (300.0f64, -302.0f64, 1.0f64);
        let root = (-qb - (qb * qb - 4.0 * qa * qc).sqrt()) / (2.0 * qa);
        assert!((a.phi_max - root).abs() < 1e-15, "{} vs {root}", a.phi_max);
        // Mirrored: the maximum in the last cell.
        let f = member("phi*(1-phi)*exp(-300*(1-phi))").unwrap();
        let a = crate::analyse(&f).unwrap();
        assert!((a.phi_max - (1.0 - root)).abs() < 1e-14, "{}", a.phi_max);
    }
}
