//! What a verification run reports: the identity of each check ([`Quantity`]), the
//! comparison of generic values with closed-form ones ([`Check`]), the registry that keeps
//! the checks in first-use order with the current case's conditioning allowance, the case
//! labels, and the [`Report`].

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use segflux_generic::Point;

use crate::{ALGEBRAIC_TOL, CONDITIONED_TOL, CONTINUITY_TOL, ODE_TOL};

/// The identity of a check: what is compared, with the paper's equation and the named
/// tolerance it is held to. Serialised as its [`name`](Quantity::name), which is the
/// report's `quantity` key.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Quantity {
    /// The normalising factor A_g of (3.4).
    ScaleAg,
    /// phi_max, where F' = 0.
    PhiMax,
    /// Convex or not, (3.4)-(3.5).
    Convexity,
    /// The inflection phi_inf, (3.5).
    PhiInf,
    /// phi_C = 1°, (3.8).
    PhiC,
    /// phi_D, whose image point is 1, (3.9).
    PhiD,
    /// The image point phi°, (3.6)-(3.7).
    ImagePoint,
    /// The segregation velocities, (3.1).
    Velocities,
    /// The structure of figure 8.
    HomogeneousRegime,
    /// Key points of section 5, (5.2)-(5.13).
    HomogeneousKeyPoints,
    /// The segregation distance, (5.14).
    HomogeneousXiF,
    /// The wave paths of section 5.
    HomogeneousWaves,
    /// phi(xi, psi) of the homogeneous problem.
    HomogeneousPhiAt,
    /// xi_F extrapolated to the figure 8 boundaries from both sides.
    HomogeneousContinuity,
    /// The structure of figure 11.
    GradedRegime,
    /// Key points of section 6 that are algebraic or root-found, (6.3)-(6.25).
    GradedKeyPoints,
    /// E and F, which come through the integration of (6.15) and (6.22).
    GradedOde,
    /// phi_E, where DE meets CE.
    GradedPhiE,
    /// The wave paths of section 6.
    GradedWaves,
    /// phi(xi, psi) of the graded problem.
    GradedPhiAt,
    /// phi_F of (6.9).
    PhiF,
    /// The ratio xi_C/xi_B, (6.28)-(6.29).
    Ratio,
    /// The figure 11 boundary between regimes (b) and (c), (6.26).
    GradedBoundary,
    /// The semi-shock DE as a curve, (6.15) and (6.18).
    GradedDe,
    /// The shock EF as a curve, (6.22) and (6.24).
    GradedEf,
    /// The same kind of answer on both sides of the lower limit psi_A*.
    GradedLowerLimit,
    /// G and H of the pinched structure.
    GradedPinched,
    /// The shock GH as a curve.
    GradedGh,
    /// G/E, C and F extrapolated to psi_A* from both sides.
    GradedContinuity,
    /// gamma from a measured ratio, section 6.3.
    GammaFromRatio,
    /// The velocity profiles and their psi maps, (6.30), (6.35).
    VelocityProfiles,
}

impl Quantity {
    /// Every check, in the order of the variants.
    pub const ALL: [Quantity; 31] = [
        Quantity::ScaleAg,
        Quantity::PhiMax,
        Quantity::Convexity,
        Quantity::PhiInf,
        Quantity::PhiC,
        Quantity::PhiD,
        Quantity::ImagePoint,
        Quantity::Velocities,
        Quantity::HomogeneousRegime,
        Quantity::HomogeneousKeyPoints,
        Quantity::HomogeneousXiF,
        Quantity::HomogeneousWaves,
        Quantity::HomogeneousPhiAt,
        Quantity::HomogeneousContinuity,
        Quantity::GradedRegime,
        Quantity::GradedKeyPoints,
        Quantity::GradedOde,
        Quantity::GradedPhiE,
        Quantity::GradedWaves,
        Quantity::GradedPhiAt,
        Quantity::PhiF,
        Quantity::Ratio,
        Quantity::GradedBoundary,
        Quantity::GradedDe,
        Quantity::GradedEf,
        Quantity::GradedLowerLimit,
        Quantity::GradedPinched,
        Quantity::GradedGh,
        Quantity::GradedContinuity,
        Quantity::GammaFromRatio,
        Quantity::VelocityProfiles,
    ];

    /// The report's name of the check (its `quantity` key).
    pub fn name(self) -> &'static str {
        self.spec().0
    }

    /// The paper's equation or figure (the report's `equation` key).
    pub fn equation(self) -> &'static str {
        self.spec().1
    }

    /// The named tolerance of the check (individual values may be held to another named
    /// tolerance, e.g. near-degenerate roots to [`CONDITIONED_TOL`]).
    pub fn tolerance(self) -> f64 {
        self.spec().2
    }

    /// The check of a given name.
    pub fn from_name(name: &str) -> Option<Quantity> {
        Quantity::ALL.into_iter().find(|q| q.name() == name)
    }

    fn spec(self) -> (&'static str, &'static str, f64) {
        use Quantity::*;
        match self {
            ScaleAg => ("scale A_g", "(3.4)", ALGEBRAIC_TOL),
            PhiMax => ("phi_max", "F'(phi_max) = 0", ALGEBRAIC_TOL),
            Convexity => ("convexity", "(3.4)-(3.5)", ALGEBRAIC_TOL),
            PhiInf => ("phi_inf (3.5)", "(3.5)", ALGEBRAIC_TOL),
            PhiC => ("phi_C (3.8)", "(3.8)", ALGEBRAIC_TOL),
            PhiD => ("phi_D (3.9)", "(3.9)", ALGEBRAIC_TOL),
            ImagePoint => ("image point (3.7)", "(3.6)-(3.7)", ALGEBRAIC_TOL),
            Velocities => ("velocities (3.1)", "(3.1)", ALGEBRAIC_TOL),
            HomogeneousRegime => ("homogeneous regime (fig. 8)", "fig. 8", ALGEBRAIC_TOL),
            HomogeneousKeyPoints => ("homogeneous key points", "(5.2)-(5.13)", ALGEBRAIC_TOL),
            HomogeneousXiF => (
                "homogeneous xi_F (5.14)",
                "(5.4), (5.13), (5.14)",
                ALGEBRAIC_TOL,
            ),
            HomogeneousWaves => ("homogeneous waves", "(5.2)-(5.12)", ALGEBRAIC_TOL),
            HomogeneousPhiAt => ("homogeneous phi_at", "phi(xi, psi)", ALGEBRAIC_TOL),
            HomogeneousContinuity => (
                "homogeneous continuity",
                "fig. 8 boundaries",
                CONTINUITY_TOL,
            ),
            GradedRegime => ("graded regime (fig. 11)", "fig. 11, (6.26)", ALGEBRAIC_TOL),
            GradedKeyPoints => ("graded key points", "(6.3)-(6.25)", ALGEBRAIC_TOL),
            GradedOde => ("graded E, F (ODE)", "(6.15), (6.22)-(6.24)", ODE_TOL),
            GradedPhiE => ("graded phi_E", "DE meets CE", ODE_TOL),
            GradedWaves => ("graded waves", "(6.2)-(6.24)", ALGEBRAIC_TOL),
            GradedPhiAt => ("graded phi_at", "phi(xi, psi)", ALGEBRAIC_TOL),
            PhiF => ("phi_F (6.9)", "(6.9)", ALGEBRAIC_TOL),
            Ratio => (
                "ratio xi_C/xi_B (6.28)-(6.29)",
                "(6.28), (6.29)",
                ALGEBRAIC_TOL,
            ),
            GradedBoundary => ("graded boundary (6.26)", "(6.26)", CONDITIONED_TOL),
            GradedDe => ("graded DE (6.18)", "(6.15), (6.18)", ODE_TOL),
            GradedEf => ("graded EF (6.24)", "(6.22), (6.24)", ODE_TOL),
            GradedLowerLimit => ("graded lower limit", "DE meets AC", ALGEBRAIC_TOL),
            GradedPinched => ("graded pinched G, H", "DE meets AC, (GH)", ODE_TOL),
            GradedGh => ("graded GH (closed form)", "(GH)", ODE_TOL),
            GradedContinuity => (
                "graded continuity across psi_A*",
                "DE meets AC, (GH)",
                CONTINUITY_TOL,
            ),
            GammaFromRatio => ("gamma from ratio (6.32)", "section 6.3", CONDITIONED_TOL),
            VelocityProfiles => (
                "velocity profiles (6.30), (6.35)",
                "(4.2), (6.30), (6.34)-(6.35)",
                ALGEBRAIC_TOL,
            ),
        }
    }
}

impl std::fmt::Display for Quantity {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl Serialize for Quantity {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl<'de> Deserialize<'de> for Quantity {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = String::deserialize(d)?;
        Quantity::from_name(&name)
            .ok_or_else(|| serde::de::Error::custom(format!("unknown check `{name}`")))
    }
}

/// Where a value is compared: the case's gamma as a number (for the closed forms the
/// comparison needs) and its label for the report.
#[derive(Debug, Clone)]
pub(crate) struct Case {
    /// gamma of the cubic (3.4).
    pub gamma: f64,
    /// The label written into `worst_at` and `first_failure`, e.g.
    /// `gamma=0.9 [ron] psi_A=0.5 S_r=0.5`.
    pub label: String,
}

impl Case {
    /// The case of one generic input (`ron` or `Cubic`) at gamma.
    pub fn new(gamma: f64, input: &str) -> Case {
        Case {
            gamma,
            label: format!("gamma={gamma} [{input}]"),
        }
    }

    /// The same gamma with more of the label (a space, then `more`).
    pub fn with(&self, more: impl std::fmt::Display) -> Case {
        Case {
            gamma: self.gamma,
            label: format!("{} {more}", self.label),
        }
    }

    /// The label with `more` appended after a space, for one value of the case.
    pub fn at(&self, more: impl std::fmt::Display) -> String {
        format!("{} {more}", self.label)
    }
}

/// One compared quantity.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Check {
    /// What is compared.
    pub quantity: Quantity,
    /// The paper's equation or figure.
    pub equation: String,
    /// Number of values compared.
    pub cases: usize,
    /// Largest |generic - closed form|.
    pub worst_abs: f64,
    /// Largest |generic - closed form| / max(|closed form|, 1e-300).
    pub worst_rel: f64,
    /// Where the worst difference occurs.
    pub worst_at: String,
    /// The tolerance: |difference| <= tol * max(|closed form|, 1).
    pub tolerance: f64,
    /// Cases outside the tolerance or of a different kind (finite vs infinite, Some vs None,
    /// another regime).
    pub failures: usize,
    /// The first failure, described.
    pub first_failure: Option<String>,
    /// The largest conditioning allowance added to the tolerance (see
    /// [`conditioning`](crate::conditioning)).
    pub max_allowance: f64,
    /// The conditioning allowance of the case being compared (set by the registry).
    #[serde(skip)]
    allowance: f64,
}

impl Check {
    fn new(quantity: Quantity) -> Check {
        Check {
            quantity,
            equation: quantity.equation().into(),
            cases: 0,
            worst_abs: 0.0,
            worst_rel: 0.0,
            worst_at: String::new(),
            tolerance: quantity.tolerance(),
            failures: 0,
            first_failure: None,
            max_allowance: 0.0,
            allowance: 0.0,
        }
    }

    /// All cases within tolerance and of the same kind.
    pub fn passed(&self) -> bool {
        self.failures == 0 && self.cases > 0
    }

    /// Count one value that agrees without a numerical comparison (the same kind of
    /// answer on both sides).
    pub(crate) fn agree(&mut self) {
        self.cases += 1;
    }

    pub(crate) fn fail(&mut self, at: &str, what: String) {
        self.cases += 1;
        self.failures += 1;
        if self.first_failure.is_none() {
            self.first_failure = Some(format!("{at}: {what}"));
        }
    }

    /// Compare a generic value with a closed-form one; infinities must agree exactly.
    pub(crate) fn num(&mut self, at: &str, generic: f64, closed: f64) {
        self.num_tol(at, generic, closed, self.tolerance);
    }

    pub(crate) fn num_tol(&mut self, at: &str, generic: f64, closed: f64, tol: f64) {
        let tol = tol + self.allowance;
        self.max_allowance = self.max_allowance.max(self.allowance);
        if !generic.is_finite() || !closed.is_finite() {
            if generic.is_nan() || closed.is_nan() {
                return self.fail(at, format!("NaN: generic {generic}, closed form {closed}"));
            }
            #[allow(clippy::float_cmp)] // both infinite: the same kind of answer
            let same = generic == closed;
            if same {
                self.cases += 1;
            } else {
                self.fail(at, format!("generic {generic}, closed form {closed}"));
            }
            return;
        }
        self.cases += 1;
        let d = (generic - closed).abs();
        let rel = d / closed.abs().max(1e-300);
        if d > self.worst_abs || self.worst_at.is_empty() {
            self.worst_abs = self.worst_abs.max(d);
            self.worst_at = at.to_string();
        }
        self.worst_rel = self
            .worst_rel
            .max(if closed.abs() >= 1.0 { rel } else { d });
        if d > tol * closed.abs().max(1.0) {
            self.cases -= 1;
            self.fail(
                at,
                format!("generic {generic:.17e}, closed form {closed:.17e}, |diff| {d:.3e}"),
            );
        }
    }

    pub(crate) fn opt(&mut self, at: &str, generic: Option<f64>, closed: Option<f64>) {
        match (generic, closed) {
            (Some(g), Some(c)) => self.num(at, g, c),
            (None, None) => self.cases += 1,
            _ => self.fail(at, format!("generic {generic:?}, closed form {closed:?}")),
        }
    }

    pub(crate) fn same<T: PartialEq + std::fmt::Debug>(&mut self, at: &str, generic: T, closed: T) {
        if generic == closed {
            self.cases += 1;
        } else {
            self.fail(at, format!("generic {generic:?}, closed form {closed:?}"));
        }
    }

    pub(crate) fn point(&mut self, at: &str, g: Option<Point>, c: Option<Point>) {
        match (g, c) {
            (Some(g), Some(c)) => {
                self.num(&format!("{at} xi"), g.xi, c.xi);
                self.num(&format!("{at} psi"), g.psi, c.psi);
            }
            (None, None) => self.cases += 1,
            _ => self.fail(at, format!("generic {g:?}, closed form {c:?}")),
        }
    }
}

/// The checks of a run, created on first use (so the report's order is the order in which
/// the run reaches them), and the conditioning allowance of the current case.
pub(crate) struct Checks {
    checks: Vec<Check>,
    /// Added to every tolerance of the values compared until it is changed (see
    /// [`conditioning`](crate::conditioning)).
    pub allowance: f64,
}

impl Checks {
    pub fn new() -> Checks {
        Checks {
            checks: Vec::new(),
            allowance: 0.0,
        }
    }

    /// The check `q`, with the current allowance.
    pub fn get(&mut self, q: Quantity) -> &mut Check {
        let i = match self.checks.iter().position(|c| c.quantity == q) {
            Some(i) => i,
            None => {
                self.checks.push(Check::new(q));
                self.checks.len() - 1
            }
        };
        self.checks[i].allowance = self.allowance;
        &mut self.checks[i]
    }

    pub fn into_report(self) -> Report {
        Report {
            checks: self.checks,
        }
    }
}

/// The outcome of a verification run.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Report {
    /// The checks, in a stable order.
    pub checks: Vec<Check>,
}

impl Report {
    /// Every check passed.
    pub fn passed(&self) -> bool {
        self.checks.iter().all(Check::passed)
    }

    /// A check by its identity.
    pub fn get(&self, quantity: Quantity) -> Option<&Check> {
        self.checks.iter().find(|c| c.quantity == quantity)
    }

    /// A check by its name (the `quantity` key of the report).
    pub fn check(&self, name: &str) -> Option<&Check> {
        Quantity::from_name(name).and_then(|q| self.get(q))
    }

    /// The report as a text table.
    pub fn table(&self) -> String {
        let mut s = format!(
            "{:<34} {:<16} {:>7} {:>10} {:>10} {:>8}  {:<6} {}\n",
            "quantity", "equation", "cases", "worst abs", "worst rel", "tol", "result", "worst at"
        );
        for c in &self.checks {
            s += &format!(
                "{:<34} {:<16} {:>7} {:>10.2e} {:>10.2e} {:>8.0e}  {:<6} {}\n",
                c.quantity.name(),
                c.equation,
                c.cases,
                c.worst_abs,
                c.worst_rel,
                c.tolerance,
                if c.passed() { "pass" } else { "FAIL" },
                c.worst_at
            );
            if let Some(f) = &c.first_failure {
                s += &format!("    first failure ({} in all): {f}\n", c.failures);
            }
        }
        let failed = self.checks.iter().filter(|c| !c.passed()).count();
        s += &format!(
            "{} checks, {} values compared: {}\n",
            self.checks.len(),
            self.checks.iter().map(|c| c.cases).sum::<usize>(),
            if failed == 0 {
                "all pass".to_string()
            } else {
                format!("{failed} FAILED")
            }
        );
        s
    }
}
