//! Mixtures: species, pair laws and parameters, read from RON and instantiated into a
//! [`Mixture`] whose fluxes and Jacobian are evaluated exactly.
//!
//! ```ron
//! (
//!     name: "ternary",
//!     species: ["fine", "medium", "coarse"],      // smallest first
//!     pairs: [
//!         (large: "medium", small: "fine", rate: 1.0, formula: "1 - g * phi_s"),
//!         (large: "coarse", small: "fine", rate: 2.0),          // formula "1": constant
//!         (large: "coarse", small: "medium", rate: 1.0),
//!     ],
//!     parameters: { "g": (default: 0.8, min: 0.0, max: 1.0) },
//! )
//! ```
//!
//! For the pair (large L, small s) the pair flux is P = rate g(phi) phi_L phi_s; the flux of
//! species k is
//!
//! ```text
//! Phi_k = sum of P over the pairs where k is large - sum of P over the pairs where k is small,
//! ```
//!
//! so the fluxes sum to zero and, with d phi_k / d xi + S_r d Phi_k / d psi = 0, the large
//! species of a pair rises (towards psi = 1) and the small one sinks. A pair not listed has
//! rate 0. With two species and g = A (1 - gamma phi_s) this is the paper's (4.3) with the
//! cubic (3.4) for phi = phi_s: the small species' flux is -P = -F(phi).

use std::collections::BTreeMap;

use segflux_expr::{self as expr, Expr};
use segflux_generic::family::ParameterSpec;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::law::{self, Grad, Law, PairContext};

/// One pair as written in a mixture file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PairSpec {
    /// The larger species of the pair (it rises through the smaller one).
    pub large: String,
    /// The smaller species.
    pub small: String,
    /// The pair's rate, finite and >= 0 (0: the pair does not segregate).
    pub rate: f64,
    /// The pair law g, a formula in `phi_s`, `phi_l`, `phi_NAME` and the parameters;
    /// `"1"` (the linear theory of Gray & Ancey 2011) if absent.
    #[serde(default = "default_formula")]
    pub formula: String,
}

fn default_formula() -> String {
    "1".to_string()
}

/// A mixture as written in a RON file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MixtureSpec {
    /// Short name, used in messages and output.
    pub name: String,
    /// Species names, smallest first; each is a name of letters, digits and `_` (so that
    /// `phi_NAME` is an identifier), and neither `s` nor `l`.
    pub species: Vec<String>,
    /// The pairs that segregate.
    #[serde(default)]
    pub pairs: Vec<PairSpec>,
    /// Declared parameters, by name, each once.
    #[serde(default, deserialize_with = "unique_parameters")]
    pub parameters: BTreeMap<String, ParameterSpec>,
    /// Where the mixture comes from.
    #[serde(default)]
    pub citation: Option<String>,
    /// What it models.
    #[serde(default)]
    pub description: Option<String>,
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

/// `(large: L, small: S)`, the way messages name a pair.
fn pair_label(large: &str, small: &str) -> String {
    format!("(large: {large}, small: {small})")
}

/// ``mixture `m`, pair (large: L, small: S)``, the context of a pair's messages.
fn pair_context(mixture: &str, label: &str) -> String {
    format!("mixture `{mixture}`, pair {label}")
}

fn is_identifier(s: &str) -> bool {
    let mut c = s.chars();
    matches!(c.next(), Some(ch) if ch.is_ascii_alphabetic() || ch == '_')
        && c.all(|ch| ch.is_ascii_alphanumeric() || ch == '_')
}

/// A parsed mixture: its specification and the pair laws as formulas with the parameters
/// still symbolic. [`MixtureFamily::instantiate`] sets the parameters.
#[derive(Debug, Clone)]
pub struct MixtureFamily {
    spec: MixtureSpec,
    /// Per pair: (large index, small index, parsed formula).
    pairs: Vec<(usize, usize, Expr)>,
}

impl MixtureFamily {
    /// Parse a mixture from RON text; `source_name` is used in messages.
    pub fn from_ron(text: &str, source_name: &str) -> Result<Self> {
        let options = ron::Options::default()
            .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME);
        let spec: MixtureSpec = options
            .from_str(segflux_generic::input::strip_bom(text))
            .map_err(|e| Error::Ron {
                source_name: source_name.to_string(),
                line: e.span.start.line,
                column: e.span.start.col,
                message: e.code.to_string(),
            })?;
        Self::from_spec(spec)
    }

    /// Read a mixture file.
    pub fn load(path: &str) -> Result<Self> {
        let text = segflux_generic::input::read_text_file(path)?;
        Self::from_ron(&text, path)
    }

    /// Check a specification: species names, pairs, parameters, and parse every formula.
    pub fn from_spec(spec: MixtureSpec) -> Result<Self> {
        let bad = |message: String| Error::BadMixture {
            mixture: spec.name.clone(),
            message,
        };
        if spec.species.len() < 2 {
            return Err(bad(format!(
                "a mixture needs at least two species, {} given",
                spec.species.len()
            )));
        }
        for (i, s) in spec.species.iter().enumerate() {
            if s.is_empty() || !s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                return Err(bad(format!(
                    "species {i} `{s}`: a species name is letters, digits and `_` (it is used as `phi_{s}` in formulas)"
                )));
            }
            if s == "s" || s == "l" {
                return Err(bad(format!(
                    "species {i} `{s}`: `phi_{s}` already means the {} species of a pair",
                    if s == "s" { "small" } else { "large" }
                )));
            }
            if spec.species[..i].contains(s) {
                return Err(bad(format!("species `{s}` is listed twice")));
            }
        }
        let mut concentration_names: Vec<String> = vec!["phi_s".into(), "phi_l".into()];
        concentration_names.extend(spec.species.iter().map(|s| format!("phi_{s}")));
        for (name, p) in &spec.parameters {
            if !is_identifier(name) || concentration_names.contains(name) || name == "phi" {
                return Err(bad(format!("`{name}` cannot be a parameter name")));
            }
            if name == "pi" || name == "e" || expr::is_function_name(name) {
                return Err(bad(format!(
                    "`{name}` cannot be a parameter name: it is a constant or function in formulas"
                )));
            }
            let (lo, hi) = (
                p.min.unwrap_or(f64::NEG_INFINITY),
                p.max.unwrap_or(f64::INFINITY),
            );
            if !p.default.is_finite() || p.default < lo || p.default > hi {
                return Err(bad(format!(
                    "default {} of parameter `{name}` is outside its range [{lo}, {hi}]",
                    p.default
                )));
            }
        }
        let mut known: Vec<&str> = concentration_names.iter().map(String::as_str).collect();
        known.extend(spec.parameters.keys().map(String::as_str));
        let index = |name: &str, role: &str, pair: &str| -> Result<usize> {
            spec.species.iter().position(|s| s == name).ok_or_else(|| {
                bad(format!(
                    "pair {pair}: {role} species `{name}` is not one of the species ({})",
                    spec.species.join(", ")
                ))
            })
        };
        let mut pairs = Vec::with_capacity(spec.pairs.len());
        for p in &spec.pairs {
            let label = pair_label(&p.large, &p.small);
            let (l, s) = (
                index(&p.large, "large", &label)?,
                index(&p.small, "small", &label)?,
            );
            if l == s {
                return Err(bad(format!(
                    "pair {label}: a pair needs two different species"
                )));
            }
            if l < s {
                return Err(bad(format!(
                    "pair {label}: `{}` is listed before `{}` in species (smallest first), so it cannot be the large one",
                    p.large, p.small
                )));
            }
            if pairs
                .iter()
                .any(|&(l2, s2, _): &(usize, usize, Expr)| l2 == l && s2 == s)
            {
                return Err(bad(format!("pair {label} is listed twice")));
            }
            if !(p.rate.is_finite() && p.rate >= 0.0) {
                return Err(Error::BadRate {
                    pair: pair_context(&spec.name, &label),
                    rate: p.rate,
                });
            }
            let e = expr::parse(&p.formula, &known).map_err(|e| Error::Formula {
                pair: pair_context(&spec.name, &label),
                formula: p.formula.clone(),
                column: e.column,
                message: e.message.clone(),
                caret: format!("{}^", " ".repeat(e.column.saturating_sub(1))),
            })?;
            pairs.push((l, s, e));
        }
        Ok(MixtureFamily { spec, pairs })
    }

    /// The specification as read.
    pub fn spec(&self) -> &MixtureSpec {
        &self.spec
    }

    /// Parse `name=value` settings (the command line's `--set`), by the rule of flux
    /// families ([`segflux_generic::family::parse_assignments`]).
    pub fn parse_settings(&self, settings: &[String]) -> Result<Vec<(String, f64)>> {
        segflux_generic::family::parse_assignments(settings).map_err(|e| match e {
            segflux_generic::Error::BadSetting { text, reason } => {
                Error::BadSetting { text, reason }
            }
            other => Error::Generic(other),
        })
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
                    mixture: self.spec.name.clone(),
                    name: name.clone(),
                    known: if self.spec.parameters.is_empty() {
                        "none".into()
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
                    mixture: self.spec.name.clone(),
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

    /// Set the parameters (defaults for those not set), compile every pair law and validate
    /// it on the simplex (see [`crate::law`] for what is proven and what is sampled).
    pub fn instantiate(&self, settings: &[(String, f64)]) -> Result<Mixture> {
        let values = self.resolve(settings)?;
        let subs: Vec<(&str, f64)> = values.iter().map(|(k, v)| (k.as_str(), *v)).collect();
        let species = &self.spec.species;
        let mut pairs = Vec::new();
        for (p, (l, s, e)) in self.spec.pairs.iter().zip(&self.pairs) {
            if p.rate == 0.0 {
                continue; // contributes nothing anywhere
            }
            let label = pair_label(&p.large, &p.small);
            let g = e.substitute(&subs);
            let mut vars: Vec<(String, usize)> =
                vec![("phi_s".to_string(), *s), ("phi_l".to_string(), *l)];
            vars.extend(
                species
                    .iter()
                    .enumerate()
                    .map(|(k, n)| (format!("phi_{n}"), k)),
            );
            let law = Law::compile(g.clone(), &vars).map_err(|message| Error::BadMixture {
                mixture: self.spec.name.clone(),
                message: format!("pair {label}: cannot compile `{g}`: {message}"),
            })?;
            let ctx = PairContext {
                mixture: &self.spec.name,
                pair: pair_context(&self.spec.name, &label),
                species,
                large: *l,
                small: *s,
            };
            law::validate(&law, &g, &ctx)?;
            pairs.push(Pair {
                large: *l,
                small: *s,
                rate: p.rate,
                law,
            });
        }
        Ok(Mixture {
            name: self.spec.name.clone(),
            species: species.clone(),
            parameters: values,
            pairs,
        })
    }
}

/// Read a mixture file and instantiate it with `NAME=VALUE` settings.
pub fn load_mixture(path: &str, settings: &[String]) -> Result<Mixture> {
    let family = MixtureFamily::load(path)?;
    let s = family.parse_settings(settings)?;
    family.instantiate(&s)
}

/// One segregating pair of an instantiated mixture.
#[derive(Debug, Clone)]
pub struct Pair {
    /// Index of the large species.
    pub large: usize,
    /// Index of the small species.
    pub small: usize,
    /// The rate (> 0: pairs of rate 0 are dropped at instantiation).
    pub rate: f64,
    law: Law,
}

impl Pair {
    /// The pair law g as a formula with the parameters set.
    pub fn formula(&self) -> &str {
        &self.law.text
    }
    /// g if it is a constant.
    pub fn constant_law(&self) -> Option<f64> {
        self.law.constant()
    }
    /// The pair flux P = rate g phi_l phi_s at `phi`.
    pub fn flux(&self, phi: &[f64]) -> f64 {
        self.rate * self.law.eval(phi) * phi[self.large] * phi[self.small]
    }
}

/// An instantiated, validated mixture: the fluxes Phi_k(phi), the species velocities and
/// the Jacobian, exactly (symbolic derivatives of the pair laws, no finite differences).
#[derive(Debug, Clone)]
pub struct Mixture {
    name: String,
    species: Vec<String>,
    parameters: BTreeMap<String, f64>,
    pairs: Vec<Pair>,
}

impl Mixture {
    /// A mixture from its parts, without a file: `pairs` as (large, small, rate, formula),
    /// parameters with their values (they become the defaults, with no range).
    pub fn from_pairs(
        name: &str,
        species: &[&str],
        pairs: &[(&str, &str, f64, &str)],
        parameters: &[(&str, f64)],
    ) -> Result<Mixture> {
        let spec = MixtureSpec {
            name: name.to_string(),
            species: species.iter().map(|s| s.to_string()).collect(),
            pairs: pairs
                .iter()
                .map(|&(l, s, rate, f)| PairSpec {
                    large: l.into(),
                    small: s.into(),
                    rate,
                    formula: f.into(),
                })
                .collect(),
            parameters: parameters
                .iter()
                .map(|&(k, v)| {
                    (
                        k.to_string(),
                        ParameterSpec {
                            default: v,
                            min: None,
                            max: None,
                            description: None,
                        },
                    )
                })
                .collect(),
            citation: None,
            description: None,
        };
        MixtureFamily::from_spec(spec)?.instantiate(&[])
    }

    /// The mixture's name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Species names, smallest first.
    pub fn species(&self) -> &[String] {
        &self.species
    }
    /// Number of species N.
    pub fn len(&self) -> usize {
        self.species.len()
    }
    /// Never true: a mixture has at least two species.
    pub fn is_empty(&self) -> bool {
        self.species.is_empty()
    }
    /// The parameter values in use.
    pub fn parameters(&self) -> &BTreeMap<String, f64> {
        &self.parameters
    }
    /// The segregating pairs (rate > 0).
    pub fn pairs(&self) -> &[Pair] {
        &self.pairs
    }

    /// The antisymmetric matrix of constant effective rates R (row-major N x N, `R[l][s]` =
    /// rate g, `R[s][l]` = -rate g) when every pair law is a constant; `None` otherwise. Then
    /// Phi_k = phi_k (R phi)_k.
    pub fn constant_rates(&self) -> Option<Vec<f64>> {
        let n = self.len();
        let mut r = vec![0.0; n * n];
        for p in &self.pairs {
            let c = p.law.constant()? * p.rate;
            r[p.large * n + p.small] += c;
            r[p.small * n + p.large] -= c;
        }
        Some(r)
    }

    /// The fluxes Phi_k at `phi` into `flux` and the species velocities h_k (Phi_k =
    /// phi_k h_k: h_k is the sum over the pairs where k is large of rate g phi_s minus the
    /// sum over those where k is small of rate g phi_l) into `vel`, and, with `jac`, the
    /// full Jacobian d Phi_k / d phi_j (row-major N x N, every phi_j treated as
    /// independent). `grad` is scratch of length N.
    #[inline]
    pub fn eval_into(
        &self,
        phi: &[f64],
        flux: &mut [f64],
        vel: &mut [f64],
        mut jac: Option<&mut [f64]>,
        grad: &mut [f64],
    ) {
        let n = self.len();
        flux.iter_mut().for_each(|f| *f = 0.0);
        vel.iter_mut().for_each(|v| *v = 0.0);
        if let Some(j) = jac.as_deref_mut() {
            j.iter_mut().for_each(|v| *v = 0.0);
        }
        for p in &self.pairs {
            let (l, s) = (p.large, p.small);
            let (pl, ps) = (phi[l], phi[s]);
            let (g, dg) = match jac {
                Some(_) => p.law.eval_grad(phi, grad),
                None => (p.law.eval(phi), Grad::Zero),
            };
            let rg = p.rate * g;
            let pf = rg * pl * ps;
            flux[l] += pf;
            flux[s] -= pf;
            vel[l] += rg * ps;
            vel[s] -= rg * pl;
            if let Some(j) = jac.as_deref_mut() {
                // d P / d phi_j = rate (dg/dphi_j phi_l phi_s + g (delta_jl phi_s + delta_js phi_l));
                // the first term is dropped where phi_l phi_s = 0 (its limit there: a law
                // whose derivative is unbounded at a pure phase, sqrt(phi_s), still gives a
                // finite flux derivative).
                let w = pl * ps;
                let mut add = |col: usize, d: f64| {
                    j[l * n + col] += d;
                    j[s * n + col] -= d;
                };
                add(l, rg * ps);
                add(s, rg * pl);
                if w != 0.0 {
                    match dg {
                        Grad::Zero => {}
                        Grad::One(k, d) => add(k, p.rate * d * w),
                        Grad::Dense => {
                            for (k, &d) in grad.iter().enumerate() {
                                if d != 0.0 {
                                    add(k, p.rate * d * w);
                                }
                            }
                        }
                    }
                }
            }
        }
    }

    /// The fluxes Phi_k at `phi`.
    pub fn flux(&self, phi: &[f64]) -> Vec<f64> {
        let n = self.len();
        let (mut f, mut v, mut g) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        self.eval_into(phi, &mut f, &mut v, None, &mut g);
        f
    }

    /// The species velocities h_k = Phi_k / phi_k (defined also where phi_k = 0).
    pub fn velocities(&self, phi: &[f64]) -> Vec<f64> {
        let n = self.len();
        let (mut f, mut v, mut g) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        self.eval_into(phi, &mut f, &mut v, None, &mut g);
        v
    }

    /// The full N x N Jacobian d Phi_k / d phi_j, row-major.
    pub fn jacobian(&self, phi: &[f64]) -> Vec<f64> {
        let n = self.len();
        let (mut f, mut v, mut g) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut j = vec![0.0; n * n];
        self.eval_into(phi, &mut f, &mut v, Some(&mut j), &mut g);
        j
    }

    /// The (N-1) x (N-1) Jacobian of the independent fluxes Phi_0..Phi_{N-2} in the
    /// independent concentrations phi_0..phi_{N-2}, with the largest species eliminated
    /// (phi_{N-1} = 1 - sum of the others): J_ij = dPhi_i/dphi_j - dPhi_i/dphi_{N-1}.
    /// Its eigenvalues times S_r are the wave speeds d psi / d xi; they do not depend on
    /// which species is eliminated (the fluxes sum to zero, so the full Jacobian maps into
    /// the tangent space of the simplex and has the extra eigenvalue 0).
    pub fn reduced_jacobian(&self, phi: &[f64]) -> Vec<f64> {
        let n = self.len();
        let full = self.jacobian(phi);
        reduce(&full, n)
    }
}

/// The reduced Jacobian from the full one (see [`Mixture::reduced_jacobian`]).
pub fn reduce(full: &[f64], n: usize) -> Vec<f64> {
    let m = n - 1;
    let mut out = vec![0.0; m * m];
    for i in 0..m {
        for j in 0..m {
            out[i * m + j] = full[i * n + j] - full[i * n + m];
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const TERNARY: &str = r#"(
        name: "ternary",
        species: ["fine", "medium", "coarse"],
        pairs: [
            (large: "medium", small: "fine", rate: 1.0, formula: "1 - g * phi_s"),
            (large: "coarse", small: "fine", rate: 2.0),
            (large: "coarse", small: "medium", rate: 1.5, formula: "1 + 0.5 * phi_fine * phi_l"),
        ],
        parameters: { "g": (default: 0.8, min: 0.0, max: 1.0) },
    )"#;

    fn ternary() -> Mixture {
        MixtureFamily::from_ron(TERNARY, "t")
            .unwrap()
            .instantiate(&[])
            .unwrap()
    }

    /// Central differences of the fluxes against the exact Jacobian: the step 1e-6 gives a
    /// truncation error ~1e-12 for these polynomials and a rounding error ~1e-10; 1e-8
    /// leaves a margin and fails for any wrong term (all terms are O(1)).
    const JACOBIAN_FD_TOL: f64 = 1e-8;

    #[test]
    fn fluxes_sum_to_zero_and_the_jacobian_is_exact() {
        let m = ternary();
        for phi in [
            [0.2, 0.3, 0.5],
            [0.6, 0.1, 0.3],
            [1e-3, 0.5, 0.499],
            [0.998, 1e-3, 1e-3],
        ] {
            let f = m.flux(&phi);
            assert!(f.iter().sum::<f64>().abs() < 1e-16, "{f:?}");
            let v = m.velocities(&phi);
            for k in 0..3 {
                assert!((f[k] - phi[k] * v[k]).abs() < 1e-15);
            }
            let j = m.jacobian(&phi);
            let h = 1e-6;
            for col in 0..3 {
                let (mut a, mut b) = (phi, phi);
                a[col] += h;
                b[col] -= h;
                let (fa, fb) = (m.flux(&a), m.flux(&b));
                for row in 0..3 {
                    let fd = (fa[row] - fb[row]) / (2.0 * h);
                    assert!(
                        (fd - j[row * 3 + col]).abs() < JACOBIAN_FD_TOL,
                        "{phi:?} J[{row}][{col}] = {} vs {fd}",
                        j[row * 3 + col]
                    );
                }
            }
        }
        // The fine species sinks, the coarse one rises.
        let v = m.velocities(&[0.3, 0.3, 0.4]);
        assert!(v[0] < 0.0 && v[2] > 0.0);
    }

    #[test]
    fn laws_are_classified() {
        let m = ternary();
        let kinds: Vec<&str> = m
            .pairs()
            .iter()
            .map(|p| match p.law.kind {
                crate::law::LawKind::Constant(_) => "constant",
                crate::law::LawKind::Single { .. } => "single",
                crate::law::LawKind::General { .. } => "general",
            })
            .collect();
        assert_eq!(kinds, ["single", "constant", "general"]);
        assert_eq!(m.pairs()[0].formula(), "1 - 0.8 * phi_s");
        let r = ternary().constant_rates();
        assert!(r.is_none());
    }

    fn err(text: &str) -> String {
        match MixtureFamily::from_ron(text, "m.ron").and_then(|f| f.instantiate(&[])) {
            Ok(_) => panic!("accepted: {text}"),
            Err(e) => e.to_string(),
        }
    }

    fn with_pairs(pairs: &str) -> String {
        format!(
            r#"(name: "m", species: ["fine", "medium", "coarse"], pairs: [{pairs}], parameters: {{ "g": (default: 0.5) }})"#
        )
    }

    #[test]
    fn bad_mixtures_are_refused_with_their_reason() {
        let e = err(&with_pairs(
            r#"(large: "medium", small: "fine", rate: 1.0, formula: "1 - gg * phi_s")"#,
        ));
        assert!(
            e.contains(
                "pair (large: medium, small: fine): formula, column 5: unknown identifier `gg`"
            ),
            "{e}"
        );
        assert!(e.contains("\n  1 - gg * phi_s\n      ^"), "{e}");
        let e = err(&with_pairs(
            r#"(large: "medium", small: "fine", rate: -1.0)"#,
        ));
        assert!(e.contains("rate = -1 must be finite and >= 0"), "{e}");
        let e = err(&with_pairs(
            r#"(large: "fine", small: "medium", rate: 1.0)"#,
        ));
        assert!(e.contains("cannot be the large one"), "{e}");
        let e = err(&with_pairs(
            r#"(large: "medium", small: "fine", rate: 1.0), (large: "medium", small: "fine", rate: 2.0)"#,
        ));
        assert!(e.contains("listed twice"), "{e}");
        let e = err(&with_pairs(r#"(large: "big", small: "fine", rate: 1.0)"#));
        assert!(
            e.contains("large species `big` is not one of the species"),
            "{e}"
        );
        let e = err(r#"(name: "m", species: ["a", "a"])"#);
        assert!(e.contains("species `a` is listed twice"), "{e}");
        let e = err(r#"(name: "m", species: ["a"])"#);
        assert!(e.contains("at least two species"), "{e}");
        let e = err(r#"(name: "m", species: ["a", "s"])"#);
        assert!(e.contains("already means the small species"), "{e}");
        let e = err(r#"(name: "m", species: ["a", "b-c"])"#);
        assert!(e.contains("letters, digits and `_`"), "{e}");
        let e = err(r#"(name: "m", species: ["a", "b"], colour: 1)"#);
        assert!(e.starts_with("m.ron:1:"), "{e}");
        // Laws that are not positive on the simplex: one variable (interval proof), several
        // variables (sampling), constant.
        let e = err(&with_pairs(
            r#"(large: "medium", small: "fine", rate: 1.0, formula: "1 - 2 * phi_s")"#,
        ));
        assert!(
            e.contains("g = `1 - 2 * phi_s` is 0 at phi_fine = 0.5"),
            "{e}"
        );
        let e = err(&with_pairs(
            r#"(large: "coarse", small: "fine", rate: 1.0, formula: "0.2 - phi_medium * phi_l")"#,
        ));
        assert!(e.contains("g = `0.2 - phi_l * phi_medium` is -"), "{e}");
        let e = err(&with_pairs(
            r#"(large: "coarse", small: "fine", rate: 1.0, formula: "g - 0.5")"#,
        ));
        assert!(e.contains("is 0 at"), "{e}");
        let e = err(&with_pairs(
            r#"(large: "coarse", small: "fine", rate: 1.0, formula: "1 / (phi_s - 0.5)")"#,
        ));
        assert!(
            e.contains("g = `1 / (phi_s - 0.5)` is inf at phi_fine = 0.5"),
            "{e}"
        );
        // A dip below zero 1e-5 wide, between any two of 10^4 samples: the interval proof
        // finds it.
        let e = err(&with_pairs(
            r#"(large: "medium", small: "fine", rate: 1.0, formula: "1 - 1.001 * exp(-((phi_s - 0.30001) / 1e-5)^2)")"#,
        ));
        assert!(
            e.contains("could not be proven") || e.contains(" is -"),
            "{e}"
        );
        // A law that vanishes where its variable is 1 (the pair flux vanishes there too) is
        // accepted, as is one with an unbounded derivative at a pure phase.
        assert!(MixtureFamily::from_ron(
            &with_pairs(r#"(large: "medium", small: "fine", rate: 1.0, formula: "1 - phi_s")"#),
            "m"
        )
        .unwrap()
        .instantiate(&[])
        .is_ok());
        let ok = MixtureFamily::from_ron(
            &with_pairs(
                r#"(large: "medium", small: "fine", rate: 1.0, formula: "sqrt(phi_l) + 0.1")"#,
            ),
            "m",
        )
        .unwrap()
        .instantiate(&[])
        .unwrap();
        assert!(ok.jacobian(&[1.0, 0.0, 0.0]).iter().all(|v| v.is_finite()));
    }

    #[test]
    fn settings_and_parameters() {
        let f = MixtureFamily::from_ron(TERNARY, "t").unwrap();
        let s = f.parse_settings(&["g=0.5".into()]).unwrap();
        let m = f.instantiate(&s).unwrap();
        assert_eq!(m.pairs()[0].formula(), "1 - 0.5 * phi_s");
        let e = f
            .instantiate(&f.parse_settings(&["h=0.5".into()]).unwrap())
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "mixture `ternary` has no parameter `h` (parameters: g)"
        );
        let e = f
            .instantiate(&f.parse_settings(&["g=2".into()]).unwrap())
            .unwrap_err();
        assert!(e.to_string().contains("outside its range [0, 1]"), "{e}");
        assert!(f.parse_settings(&["g".into()]).is_err());
        assert!(f.parse_settings(&["g=x".into()]).is_err());
        assert!(f.parse_settings(&["g=inf".into()]).is_err());
    }

    #[test]
    fn reduced_jacobian_eigenvalues_do_not_depend_on_the_eliminated_species() {
        let m = ternary();
        let phi = [0.25, 0.35, 0.4];
        let j = m.jacobian(&phi);
        let r = reduce(&j, 3);
        // Eliminating species 0 instead: reorder rows and columns (1, 2, 0).
        let perm = [1usize, 2, 0];
        let jp: Vec<f64> = (0..9)
            .map(|idx| j[perm[idx / 3] * 3 + perm[idx % 3]])
            .collect();
        let rp = reduce(&jp, 3);
        let (tr, det) = (r[0] + r[3], r[0] * r[3] - r[1] * r[2]);
        let (trp, detp) = (rp[0] + rp[3], rp[0] * rp[3] - rp[1] * rp[2]);
        assert!((tr - trp).abs() < 1e-14 && (det - detp).abs() < 1e-14);
    }
}
