//! segflux-verify: the generic engine of segflux-generic, which uses only F, F', F'' of a
//! flux (root finding, ODE integration), must reproduce every closed-form result of
//! segflux-cubic for the cubic family (3.4) of Gajjar & Gray (2014).
//!
//! Both generic inputs of the cubic are checked: the RON family `fluxes/cubic.ron`
//! (symbolic derivatives, compiled tapes) and the hand-coded [`segflux_cubic::Cubic`] type.
//! [`run`] compares them with the closed forms over a [`Grid`] of gamma, phi0, psi_A and
//! S_r, with extra points on both sides of every regime boundary, and returns a [`Report`]:
//! per quantity, the cases compared, the worst absolute and relative difference, where it
//! occurs, and pass/fail against a named tolerance.
//!
//! # Coverage
//!
//! Every public closed-form function of segflux-cubic and the check that covers it
//! ([`COVERAGE`]; a test fails when segflux-cubic gains a public function missing here):
//!
//! | closed form | check |
//! |---|---|
//! | `Cubic::new`, `Cubic` (Flux impl) | every check runs the generic engine on `Cubic` too |
//! | `scale`, `phi_max`, `analyse` | `scale A_g`, `phi_max`, `convexity` |
//! | `phi_inf` | `phi_inf (3.5)` |
//! | `phi_c` | `phi_C (3.8)` |
//! | `phi_d` | `phi_D (3.9)` |
//! | `image_point` | `image point (3.7)` |
//! | `segregation_velocities` | `velocities (3.1)` |
//! | `homogeneous_regime` | `homogeneous regime (fig. 8)` |
//! | `solve_homogeneous` | `homogeneous key points`, `homogeneous xi_F (5.14)`, `homogeneous waves`, `homogeneous phi_at`, `homogeneous continuity` |
//! | `graded_regime`, `graded_boundary` | `graded regime (fig. 11)`, `graded boundary (6.26)` |
//! | `graded_lower_limit` | `graded lower limit`, `graded continuity across psi_A*` |
//! | `phi_f` | `phi_F (6.9)` |
//! | `solve_graded` | `graded key points`, `graded phi_E`, `graded DE (6.18)`, `graded EF (6.24)`, `graded pinched G, H`, `graded GH (closed form)`, `graded waves`, `graded phi_at` |
//! | `ratio_xi_c_xi_b`, `gamma_from_ratio` | `ratio xi_C/xi_B (6.28)-(6.29)`, `gamma from ratio (6.32)` |
//! | `bagnold_u`, `bagnold_psi`, `bagnold_z`, `exponential_psi`, `exponential_z` | `velocity profiles (6.30), (6.35)` |
#![warn(missing_docs)]
#![deny(clippy::float_cmp)]

use serde::{Deserialize, Serialize};

use segflux_generic::solution::WaveName;
use segflux_generic::{
    analyse, image_point, load_flux, segregation_velocities, solve_graded, solve_homogeneous,
    Field, Flux, FluxAnalysis, GradedSolution, HomogeneousSolution, Point, VelocityProfile,
};

/// Algebraic and root-found quantities: closed forms are exact to rounding and the generic
/// roots converge to a few ulps, so 1e-12 (relative, or absolute below 1) leaves room only
/// for the conditioning of the roots.
pub const ALGEBRAIC_TOL: f64 = 1e-12;
/// Quantities that come from the DOP853 integration of (6.15) and (6.22) at rtol 1e-13,
/// then a root (E) and interpolation: 1e-10 relative.
pub const ODE_TOL: f64 = 1e-10;
/// Near-degenerate roots: the image point within 1e-2 of phi_inf and regime-boundary
/// neighbours, where the generic root is conditioned like a double root: 1e-9.
pub const CONDITIONED_TOL: f64 = 1e-9;
/// Two sides of a regime boundary: each side's value is extrapolated linearly to the
/// boundary from 1e-7 and 2e-7 away, leaving an O(1e-14) curvature term times a second
/// derivative that grows like 1/(1 - gamma)^2: 1e-6 relative.
pub const CONTINUITY_TOL: f64 = 1e-6;
/// A parameter this close to a regime boundary counts as on it: the generic boundary
/// values (phi_D, phi_inf) come from root finding to a few ulps.
pub const BOUNDARY_EPS: f64 = 1e-12;
/// Conditioning allowance, in units of the unit roundoff u divided by the smallness of the
/// quantity the generic path must compute from F and F' by cancellation: F'(1) = A(gamma - 1)
/// near gamma = 1 (an O(1) sum of terms, so relative error ~8u/(1 - gamma)), and
/// F + (1 - phi) F' at phi_D ~ (2 gamma - 1)^3 near gamma = 1/2 in regime (c). A factor 100
/// covers the amplification through the construction (ODE, roots).
pub const CONDITIONING_FACTOR: f64 = 100.0;

/// The conditioning allowance of a case: [`CONDITIONING_FACTOR`] u / (1 - gamma).
pub fn conditioning(gamma: f64) -> f64 {
    if gamma < 1.0 {
        CONDITIONING_FACTOR * f64::EPSILON / (1.0 - gamma)
    } else {
        0.0
    }
}

/// Every public closed-form function of segflux-cubic and the check that covers it.
pub const COVERAGE: &[(&str, &str)] = &[
    ("new", "every check (generic engine on the Cubic type)"),
    ("scale", "scale A_g"),
    ("phi_max", "phi_max"),
    ("analyse", "convexity"),
    ("phi_inf", "phi_inf (3.5)"),
    ("phi_c", "phi_C (3.8)"),
    ("phi_d", "phi_D (3.9)"),
    ("image_point", "image point (3.7)"),
    ("segregation_velocities", "velocities (3.1)"),
    ("homogeneous_regime", "homogeneous regime (fig. 8)"),
    ("solve_homogeneous", "homogeneous key points"),
    ("graded_regime", "graded regime (fig. 11)"),
    ("graded_boundary", "graded boundary (6.26)"),
    ("graded_lower_limit", "graded lower limit"),
    ("phi_f", "phi_F (6.9)"),
    ("solve_graded", "graded key points"),
    ("ratio_xi_c_xi_b", "ratio xi_C/xi_B (6.28)-(6.29)"),
    ("gamma_from_ratio", "gamma from ratio (6.32)"),
    ("bagnold_u", "velocity profiles (6.30), (6.35)"),
    ("bagnold_psi", "velocity profiles (6.30), (6.35)"),
    ("bagnold_z", "velocity profiles (6.30), (6.35)"),
    ("exponential_psi", "velocity profiles (6.30), (6.35)"),
    ("exponential_z", "velocity profiles (6.30), (6.35)"),
];

/// The parameter grid of a verification run.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Grid {
    /// gamma values, in (0, 1].
    pub gammas: Vec<f64>,
    /// Inflow concentrations of the homogeneous problem (regime-boundary neighbours are
    /// added per gamma).
    pub phi0s: Vec<f64>,
    /// Discontinuity heights of the graded problem (boundary neighbours added per gamma).
    pub psi_as: Vec<f64>,
    /// Segregation numbers.
    pub srs: Vec<f64>,
    /// Points per direction of the phi_at grids (run for the first S_r only).
    pub field_points: usize,
}

impl Grid {
    /// The full grid: gamma densely over (0, 1] with extra points near 1/2 and 1.
    pub fn full() -> Grid {
        let mut gammas: Vec<f64> = (1..=40).map(|i| i as f64 / 40.0).collect();
        gammas.extend([
            1e-6, 1e-3, 0.49, 0.499, 0.4999999, 0.5000001, 0.501, 0.51, 0.99, 0.999, 0.999999,
        ]);
        gammas.sort_by(f64::total_cmp);
        Grid {
            gammas,
            phi0s: (1..=19)
                .map(|i| i as f64 / 20.0)
                .chain([0.01, 0.99])
                .collect(),
            psi_as: (1..=19)
                .map(|i| i as f64 / 20.0)
                .chain([0.01, 0.99])
                .collect(),
            srs: vec![0.5, 1.0, 3.7],
            field_points: 24,
        }
    }

    /// A smaller grid with the same structure, for the workspace tests.
    pub fn ci() -> Grid {
        let mut gammas: Vec<f64> = (1..=20).map(|i| i as f64 / 20.0).collect();
        gammas.extend([
            1e-6, 0.49, 0.4999999, 0.5000001, 0.51, 0.99, 0.999999, 0.33, 0.77, 0.9,
        ]);
        gammas.sort_by(f64::total_cmp);
        Grid {
            gammas,
            phi0s: vec![0.01, 0.08, 0.2, 0.35, 0.5, 0.65, 0.8, 0.95, 0.99],
            psi_as: vec![0.05, 0.2, 0.35, 0.5, 0.65, 0.8, 0.97, 0.99],
            srs: vec![0.5, 3.7],
            field_points: 16,
        }
    }
}

/// One compared quantity.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Check {
    /// What is compared.
    pub quantity: String,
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
    /// The largest conditioning allowance added to the tolerance (see [`conditioning`]).
    pub max_allowance: f64,
    #[serde(skip)]
    allowance: f64,
}

impl Check {
    fn new(quantity: &str, equation: &str, tolerance: f64) -> Check {
        Check {
            quantity: quantity.into(),
            equation: equation.into(),
            cases: 0,
            worst_abs: 0.0,
            worst_rel: 0.0,
            worst_at: String::new(),
            tolerance,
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

    fn fail(&mut self, at: &str, what: String) {
        self.cases += 1;
        self.failures += 1;
        if self.first_failure.is_none() {
            self.first_failure = Some(format!("{at}: {what}"));
        }
    }

    /// Compare a generic value with a closed-form one; infinities must agree exactly.
    fn num(&mut self, at: &str, generic: f64, closed: f64) {
        self.num_tol(at, generic, closed, self.tolerance);
    }

    fn num_tol(&mut self, at: &str, generic: f64, closed: f64, tol: f64) {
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

    fn opt(&mut self, at: &str, generic: Option<f64>, closed: Option<f64>) {
        match (generic, closed) {
            (Some(g), Some(c)) => self.num(at, g, c),
            (None, None) => self.cases += 1,
            _ => self.fail(at, format!("generic {generic:?}, closed form {closed:?}")),
        }
    }

    fn same<T: PartialEq + std::fmt::Debug>(&mut self, at: &str, generic: T, closed: T) {
        if generic == closed {
            self.cases += 1;
        } else {
            self.fail(at, format!("generic {generic:?}, closed form {closed:?}"));
        }
    }

    fn point(&mut self, at: &str, g: Option<Point>, c: Option<Point>) {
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

    /// A check by name.
    pub fn check(&self, quantity: &str) -> Option<&Check> {
        self.checks.iter().find(|c| c.quantity == quantity)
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
                c.quantity,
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

/// The two generic inputs of the cubic: the RON family and the `Cubic` type.
pub fn inputs(gamma: f64) -> Vec<Input> {
    let ron = load_flux("cubic", &[format!("gamma={gamma}")])
        .expect("the built-in cubic loads for gamma in [0, 1]");
    let rust = segflux_cubic::Cubic::new(gamma).expect("gamma in [0, 1]");
    vec![("ron", Box::new(ron)), ("Cubic", Box::new(rust))]
}

/// Named checks, created on first use in a stable order, and the conditioning allowance
/// of the current case.
struct Checks(Vec<Check>, f64);

impl Checks {
    fn get(&mut self, quantity: &str, equation: &str, tol: f64) -> &mut Check {
        let i = match self.0.iter().position(|c| c.quantity == quantity) {
            Some(i) => i,
            None => {
                self.0.push(Check::new(quantity, equation, tol));
                self.0.len() - 1
            }
        };
        self.0[i].allowance = self.1;
        &mut self.0[i]
    }
}

/// Run the verification over a grid.
pub fn run(grid: &Grid) -> Report {
    run_with(grid, inputs)
}

/// A generic input: a name and the flux for a given gamma.
pub type Input = (&'static str, Box<dyn Flux>);

/// [`run`] with other generic inputs (used to show that a wrong flux is caught).
pub fn run_with(grid: &Grid, make_inputs: impl Fn(f64) -> Vec<Input>) -> Report {
    let mut ck = Checks(Vec::new(), 0.0);
    for &g in &grid.gammas {
        for (input, flux) in make_inputs(g) {
            ck.1 = conditioning(g);
            let at = format!("gamma={g} [{input}]");
            let ga = match analyse(&flux) {
                Ok(a) => a,
                Err(e) => {
                    ck.get("convexity", "(3.4)-(3.5)", ALGEBRAIC_TOL)
                        .fail(&at, format!("generic analysis failed: {e}"));
                    continue;
                }
            };
            let ca = segflux_cubic::analyse(g).expect("closed-form analysis");
            compare_analysis(&mut ck, &at, g, &flux, &ga, &ca);
            for (k, &sr) in grid.srs.iter().enumerate() {
                compare_homogeneous_case(&mut ck, grid, g, sr, &at, &flux, &ga, k == 0);
                compare_graded_case(&mut ck, grid, g, sr, &at, &flux, &ga, k == 0);
            }
            compare_ratio(&mut ck, &at, g, &flux, &ga);
        }
    }
    compare_gamma_from_ratio(&mut ck);
    compare_velocity_profiles(&mut ck);
    Report { checks: ck.0 }
}

fn compare_analysis(
    ck: &mut Checks,
    at: &str,
    g: f64,
    flux: &dyn Flux,
    ga: &FluxAnalysis,
    ca: &FluxAnalysis,
) {
    ck.get("scale A_g", "(3.4)", ALGEBRAIC_TOL)
        .num(at, ga.scale, segflux_cubic::scale(g));
    ck.get("phi_max", "F'(phi_max) = 0", ALGEBRAIC_TOL).num(
        at,
        ga.phi_max,
        segflux_cubic::phi_max(g),
    );
    ck.get("convexity", "(3.4)-(3.5)", ALGEBRAIC_TOL)
        .same(at, ga.convex, ca.convex);
    ck.get("phi_inf (3.5)", "(3.5)", ALGEBRAIC_TOL).opt(
        at,
        ga.phi_inf(),
        segflux_cubic::phi_inf(g),
    );
    ck.get("phi_C (3.8)", "(3.8)", ALGEBRAIC_TOL)
        .opt(at, ga.phi_c, segflux_cubic::phi_c(g));
    ck.get("phi_D (3.9)", "(3.9)", ALGEBRAIC_TOL)
        .opt(at, ga.phi_d, segflux_cubic::phi_d(g));
    for i in 0..=40 {
        let phi = i as f64 / 40.0;
        let gi = image_point(flux, ga, phi).ok().flatten();
        let c = segflux_cubic::image_point(g, phi).ok().flatten();
        let near = ga.phi_inf().is_some_and(|x| (x - phi).abs() < 2e-2);
        let tol = if near { CONDITIONED_TOL } else { ALGEBRAIC_TOL };
        let chk = ck.get("image point (3.7)", "(3.6)-(3.7)", ALGEBRAIC_TOL);
        match (gi, c) {
            (Some(a), Some(b)) => chk.num_tol(&format!("{at} phi={phi}"), a, b, tol),
            _ => chk.opt(&format!("{at} phi={phi}"), gi, c),
        }
        for sr in [0.5, 2.0] {
            let gv = segregation_velocities(flux, sr, phi);
            let cv = segflux_cubic::segregation_velocities(g, sr, phi);
            let chk = ck.get("velocities (3.1)", "(3.1)", ALGEBRAIC_TOL);
            chk.num(&format!("{at} phi={phi} large"), gv.large, cv.large);
            chk.num(&format!("{at} phi={phi} small"), gv.small, cv.small);
        }
    }
    // Figure 8's regime boundaries are phi_D and phi_inf (compared above); (6.26):
    if let (Some(pd), false) = (ga.phi_d, ga.convex) {
        let [f, d1] = flux.eval1(pd);
        let generic_boundary = (f + (1.0 - pd) * d1) / ((f - pd * d1) + (f + (1.0 - pd) * d1));
        ck.get("graded boundary (6.26)", "(6.26)", CONDITIONED_TOL)
            .num(at, generic_boundary, segflux_cubic::graded_boundary(g));
    }
}

#[allow(clippy::too_many_arguments)]
fn compare_homogeneous_case(
    ck: &mut Checks,
    grid: &Grid,
    g: f64,
    sr: f64,
    at: &str,
    flux: &dyn Flux,
    ga: &FluxAnalysis,
    with_field: bool,
) {
    let mut phi0s = grid.phi0s.clone();
    // Both sides of the figure 8 boundaries.
    let mut boundaries = Vec::new();
    if let (Some(pd), Some(pi)) = (segflux_cubic::phi_d(g), segflux_cubic::phi_inf(g)) {
        for b in [pd, pi] {
            if b > 2e-7 && b < 1.0 - 2e-7 {
                phi0s.extend([b - 1e-7, b + 1e-7]);
                boundaries.push(b);
            }
        }
    }
    for &phi0 in &phi0s {
        let at = format!("{at} phi0={phi0} S_r={sr}");
        let gs = solve_homogeneous(flux, ga, phi0, sr);
        let cs = segflux_cubic::solve_homogeneous(g, phi0, sr);
        let (gs, cs) = match (gs, cs) {
            (Ok(a), Ok(b)) => (a, b),
            (a, b) => {
                ck.get("homogeneous key points", "(5.2)-(5.13)", ALGEBRAIC_TOL)
                    .fail(
                        &at,
                        format!("generic {:?}, closed form {:?}", a.err(), b.err()),
                    );
                continue;
            }
        };
        // Exactly on a figure 8 boundary (phi0 = phi_D or phi_inf to rounding, e.g.
        // gamma = 0.625, phi0 = 0.6 = phi_D) the two structures coincide and rounding picks
        // the label: there the same solution is required, not the same name.
        let on_boundary = [segflux_cubic::phi_d(g), segflux_cubic::phi_inf(g)]
            .iter()
            .flatten()
            .any(|b| (b - phi0).abs() <= BOUNDARY_EPS);
        if gs.regime != cs.regime && on_boundary {
            ck.get("homogeneous regime (fig. 8)", "fig. 8", ALGEBRAIC_TOL)
                .cases += 1;
            ck.get(
                "homogeneous continuity",
                "fig. 8 boundaries",
                CONTINUITY_TOL,
            )
            .num(&format!("{at} on the boundary, xi_F"), gs.xi_f, cs.xi_f);
            continue;
        }
        ck.get("homogeneous regime (fig. 8)", "fig. 8", ALGEBRAIC_TOL)
            .same(&at, gs.regime, segflux_cubic::homogeneous_regime(g, phi0));
        if gs.regime != cs.regime {
            continue;
        }
        compare_homogeneous(
            ck,
            &at,
            flux,
            &gs,
            &cs,
            with_field && grid.phi0s.contains(&phi0),
            grid.field_points,
        );
    }
    for b in boundaries {
        // Linear extrapolation to the boundary from each side: generic from below, closed
        // form from above.
        let g_at = |p: f64| solve_homogeneous(flux, ga, p, sr).ok().map(|s| s.xi_f);
        let c_at = |p: f64| {
            segflux_cubic::solve_homogeneous(g, p, sr)
                .ok()
                .map(|s| s.xi_f)
        };
        let chk = ck.get(
            "homogeneous continuity",
            "fig. 8 boundaries",
            CONTINUITY_TOL,
        );
        let label = format!("{at} boundary phi0={b} S_r={sr} xi_F");
        match (
            g_at(b - 1e-7),
            g_at(b - 2e-7),
            c_at(b + 1e-7),
            c_at(b + 2e-7),
        ) {
            (Some(l1), Some(l2), Some(r1), Some(r2)) => {
                // Infinite on a side (gamma = 1): compared as such.
                let extrapolate = |a: f64, b: f64| if a.is_finite() { 2.0 * a - b } else { a };
                chk.num(&label, extrapolate(l1, l2), extrapolate(r1, r2))
            }
            other => chk.fail(&label, format!("a side failed to solve: {other:?}")),
        }
    }
}

fn compare_homogeneous(
    ck: &mut Checks,
    at: &str,
    flux: &dyn Flux,
    gs: &HomogeneousSolution,
    cs: &HomogeneousSolution,
    field: bool,
    n: usize,
) {
    let chk = ck.get("homogeneous key points", "(5.2)-(5.13)", ALGEBRAIC_TOL);
    chk.point(&format!("{at} A"), Some(gs.a), Some(cs.a));
    chk.point(&format!("{at} B"), Some(gs.b), Some(cs.b));
    chk.point(&format!("{at} E"), gs.e, cs.e);
    chk.point(&format!("{at} F"), Some(gs.f), Some(cs.f));
    chk.opt(&format!("{at} phi_fan"), gs.phi_fan, cs.phi_fan);
    chk.opt(&format!("{at} phi0°"), gs.phi0_image, cs.phi0_image);
    ck.get(
        "homogeneous xi_F (5.14)",
        "(5.4), (5.13), (5.14)",
        ALGEBRAIC_TOL,
    )
    .num(at, gs.xi_f, cs.xi_f);
    compare_waves(
        ck,
        "homogeneous waves",
        "(5.2)-(5.12)",
        ALGEBRAIC_TOL,
        at,
        &gs.waves,
        &cs.waves,
    );
    if field {
        let cubic = segflux_cubic::Cubic::new(gamma_of(at)).expect("gamma");
        let xi_end = if gs.xi_f.is_finite() {
            1.3 * gs.xi_f
        } else {
            4.0 * gs.e.map_or(1.0, |e| e.xi)
        };
        compare_field(
            ck,
            "homogeneous phi_at",
            at,
            n,
            xi_end,
            ALGEBRAIC_TOL,
            |xi, psi| {
                (
                    gs.phi_at(flux, xi, psi).ok(),
                    cs.phi_at(&cubic, xi, psi).ok(),
                )
            },
        );
    }
}

fn gamma_of(at: &str) -> f64 {
    at.strip_prefix("gamma=")
        .and_then(|s| s.split_whitespace().next())
        .and_then(|s| s.parse().ok())
        .expect("labels start with gamma=")
}

/// phi_at over an n x n grid with irrational offsets (no grid point on a wave).
fn compare_field<G: Fn(f64, f64) -> (Option<f64>, Option<f64>)>(
    ck: &mut Checks,
    name: &str,
    at: &str,
    n: usize,
    xi_end: f64,
    tol: f64,
    eval: G,
) {
    let chk = ck.get(name, "phi(xi, psi)", ALGEBRAIC_TOL);
    for i in 0..n {
        let xi = xi_end * (i as f64 + 0.5 * std::f64::consts::FRAC_1_SQRT_2) / n as f64;
        for j in 0..n {
            let psi = (j as f64 + 0.5 * std::f64::consts::FRAC_1_SQRT_2 + 0.1) / (n as f64 + 0.2);
            let (g, c) = eval(xi, psi);
            let label = format!("{at} at ({xi:.6}, {psi:.6})");
            match (g, c) {
                (Some(a), Some(b)) => chk.num_tol(&label, a, b, tol),
                _ => chk.opt(&label, g, c),
            }
        }
    }
}

fn compare_waves(
    ck: &mut Checks,
    name: &str,
    eq: &str,
    tol: f64,
    at: &str,
    gw: &[segflux_generic::Wave],
    cw: &[segflux_generic::Wave],
) {
    let names = |w: &[segflux_generic::Wave]| w.iter().map(|w| w.name.clone()).collect::<Vec<_>>();
    ck.get(name, eq, tol)
        .same(&format!("{at} wave list"), names(gw), names(cw));
    for (a, b) in gw.iter().zip(cw) {
        if a.name != b.name || a.path.len() != b.path.len() {
            ck.get(name, eq, tol).fail(
                &format!("{at} {}", a.name),
                format!("{} points vs {}", a.path.len(), b.path.len()),
            );
            continue;
        }
        ck.get(name, eq, tol)
            .same(&format!("{at} {} kind", a.name), a.kind, b.kind);
        // The waves the generic engine integrates (DE, and the lens shocks EF, GH, HF), and
        // AC, which ends at G on DE in the pinched structure.
        let pinched = gw.iter().any(|w| w.is(WaveName::GH));
        let integrated = [WaveName::DE, WaveName::EF, WaveName::GH, WaveName::HF]
            .into_iter()
            .any(|n| a.is(n))
            || (pinched && a.is(WaveName::AC));
        let t = if integrated && name.starts_with("graded") {
            ODE_TOL
        } else {
            tol
        };
        for (k, (p, q)) in a.path.iter().zip(&b.path).enumerate() {
            let chk = ck.get(name, eq, tol);
            chk.num_tol(&format!("{at} {}[{k}] xi", a.name), p.xi, q.xi, t);
            chk.num_tol(&format!("{at} {}[{k}] psi", a.name), p.psi, q.psi, t);
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn compare_graded_case(
    ck: &mut Checks,
    grid: &Grid,
    g: f64,
    sr: f64,
    at: &str,
    flux: &dyn Flux,
    ga: &FluxAnalysis,
    with_field: bool,
) {
    let mut psi_as = grid.psi_as.clone();
    let b = segflux_cubic::graded_boundary(g);
    let lower = segflux_cubic::graded_lower_limit(g);
    // Boundary neighbours where psi_A is physically meaningful (above 1e-6).
    if b > 1e-6 && b < 1.0 - 2e-7 {
        psi_as.extend([b - 1e-7, b + 1e-7]);
    }
    if lower > 1e-6 {
        psi_as.extend([lower * 1.01, lower * 0.99]);
    }
    for &psi_a in &psi_as {
        let at = format!("{at} psi_A={psi_a} S_r={sr}");
        let gs = solve_graded(flux, ga, psi_a, sr);
        let cs = segflux_cubic::solve_graded(g, psi_a, sr);
        let (gs, cs) = match (gs, cs) {
            (Ok(a), Ok(b)) => (a, b),
            (
                Err(segflux_generic::Error::NotCovered {
                    structure: segflux_generic::error::Structure::DeMeetsAcBelowC,
                    ..
                }),
                Err(segflux_cubic::Error::GradedNotCovered { .. }),
            ) => {
                // The same kind of answer: both say the structure is not covered.
                ck.get("graded lower limit", "DE meets AC", ALGEBRAIC_TOL)
                    .cases += 1;
                continue;
            }
            (a, b) => {
                ck.get("graded key points", "(6.3)-(6.25)", ALGEBRAIC_TOL)
                    .fail(
                        &at,
                        format!("generic {:?}, closed form {:?}", a.err(), b.err()),
                    );
                continue;
            }
        };
        if (psi_a > lower * 1.005 && psi_a < lower * 1.02)
            || (psi_a < lower * 0.995 && psi_a > lower * 0.98)
        {
            ck.get("graded lower limit", "DE meets AC", ALGEBRAIC_TOL)
                .cases += 1;
        }
        ck.get("graded regime (fig. 11)", "fig. 11, (6.26)", ALGEBRAIC_TOL)
            .same(&at, gs.regime, segflux_cubic::graded_regime(g, psi_a));
        if gs.regime != cs.regime {
            continue;
        }
        compare_graded(
            ck,
            &at,
            flux,
            &gs,
            &cs,
            with_field && grid.psi_as.contains(&psi_a),
            grid.field_points,
        );
        if let (Some(a), Ok(b)) = (gs.phi_f, segflux_cubic::phi_f(g, psi_a)) {
            ck.get("phi_F (6.9)", "(6.9)", ALGEBRAIC_TOL).num(&at, a, b);
        }
    }
    if lower > 1e-6 {
        // Across psi_A*: the pinched structure (below) joins regime (c) (above). Each side
        // is extrapolated linearly to psi_A* from 1e-7 and 2e-7 (relative) away, generic
        // below against closed form above and the other way round. G tends to E, and H, C
        // and F are continuous.
        type Keys = [f64; 4];
        let keys = |s: &GradedSolution| -> Keys {
            let g_or_e = s.g().or(s.e).map_or(f64::NAN, |p| p.xi);
            [g_or_e, s.c.xi, s.f.xi, s.f.psi]
        };
        let gen = |p: f64| solve_graded(flux, ga, p, sr).ok().map(|s| keys(&s));
        let clo = |p: f64| segflux_cubic::solve_graded(g, p, sr).ok().map(|s| keys(&s));
        let label = format!("{at} psi_A*={lower} S_r={sr}");
        let chk = ck.get(
            "graded continuity across psi_A*",
            "DE meets AC, (GH)",
            CONTINUITY_TOL,
        );
        let (dn1, dn2, up1, up2) = (
            lower * (1.0 - 1e-7),
            lower * (1.0 - 2e-7),
            lower * (1.0 + 1e-7),
            lower * (1.0 + 2e-7),
        );
        for (below, above, what) in [
            ((gen(dn1), gen(dn2)), (clo(up1), clo(up2)), "generic below"),
            (
                (clo(dn1), clo(dn2)),
                (gen(up1), gen(up2)),
                "closed form below",
            ),
        ] {
            match (below, above) {
                ((Some(l1), Some(l2)), (Some(r1), Some(r2))) => {
                    let ex = |a: f64, b: f64| if a.is_finite() { 2.0 * a - b } else { a };
                    for (i, name) in ["G/E xi", "C xi", "F xi", "F psi"].iter().enumerate() {
                        chk.num(
                            &format!("{label} {what} {name}"),
                            ex(l1[i], l2[i]),
                            ex(r1[i], r2[i]),
                        );
                    }
                }
                other => chk.fail(&label, format!("a side failed to solve: {other:?}")),
            }
        }
    }
}

fn compare_graded(
    ck: &mut Checks,
    at: &str,
    flux: &dyn Flux,
    gs: &GradedSolution,
    cs: &GradedSolution,
    field: bool,
    n: usize,
) {
    let base = ck.1;
    if gs.regime.has_non_centred_fan() {
        let m = (2.0 * gamma_of(at) - 1.0).abs();
        ck.1 = base + CONDITIONING_FACTOR * f64::EPSILON / (m * m * m);
    }
    let c_tol = if gs.regime.has_non_centred_fan() {
        ODE_TOL
    } else {
        ALGEBRAIC_TOL
    };
    let chk = ck.get("graded key points", "(6.3)-(6.25)", ALGEBRAIC_TOL);
    chk.point(&format!("{at} A"), Some(gs.a), Some(cs.a));
    chk.point(&format!("{at} B"), Some(gs.b), Some(cs.b));
    chk.point(&format!("{at} C"), Some(gs.c), Some(cs.c));
    chk.point(&format!("{at} D"), gs.d, cs.d);
    chk.opt(&format!("{at} phi_top"), Some(gs.phi_top), Some(cs.phi_top));
    chk.opt(&format!("{at} phi_f"), gs.phi_f, cs.phi_f);
    let ode = ck.get("graded E, F (ODE)", "(6.15), (6.22)-(6.24)", ODE_TOL);
    ode.point(&format!("{at} E"), gs.e, cs.e);
    ode.num_tol(&format!("{at} F xi"), gs.f.xi, cs.f.xi, c_tol);
    ode.num_tol(&format!("{at} F psi"), gs.f.psi, cs.f.psi, c_tol);
    ck.get("graded phi_E", "DE meets CE", ODE_TOL)
        .opt(at, gs.phi_e, cs.phi_e);
    if gs.regime == segflux_generic::GradedRegime::NonConvexPinched
        || cs.regime == segflux_generic::GradedRegime::NonConvexPinched
    {
        let pin = ck.get("graded pinched G, H", "DE meets AC, (GH)", ODE_TOL);
        pin.point(&format!("{at} G"), gs.g(), cs.g());
        pin.point(&format!("{at} H"), gs.h(), cs.h());
        pin.opt(&format!("{at} phi_H"), gs.phi_h(), cs.phi_h());
        if let (Some(ga), Some(ca)) = (gs.gh(), cs.gh()) {
            let gh = ck.get("graded GH (closed form)", "(GH)", ODE_TOL);
            for k in 0..=32 {
                let p = ca.lo + (ca.hi - ca.lo) * k as f64 / 32.0;
                gh.num(&format!("{at} phi={p}"), ga.eval(p), ca.eval(p));
            }
        } else {
            pin.fail(at, "GH curve missing on one side".into());
        }
    }
    if let (Some(gd), Some(cd), Some(ge), Some(ce)) = (&gs.de, &cs.de, &gs.ef, &cs.ef) {
        for k in 0..=32 {
            let p = cd.lo + (cd.hi - cd.lo) * k as f64 / 32.0;
            ck.get("graded DE (6.18)", "(6.15), (6.18)", ODE_TOL).num(
                &format!("{at} phi={p}"),
                gd.eval(p),
                cd.eval(p),
            );
        }
        for k in 0..=32 {
            let p = ce.lo + (ce.hi - ce.lo) * k as f64 / 32.0;
            ck.get("graded EF (6.24)", "(6.22), (6.24)", ODE_TOL).num(
                &format!("{at} phi={p}"),
                ge.eval(p),
                ce.eval(p),
            );
        }
    }
    compare_waves(
        ck,
        "graded waves",
        "(6.2)-(6.24)",
        ALGEBRAIC_TOL,
        at,
        &gs.waves,
        &cs.waves,
    );
    if field {
        let cubic = segflux_cubic::Cubic::new(gamma_of(at)).expect("gamma");
        // In regime (c) the non-centred fan's values come through the integrated DE.
        let tol = if gs.regime.has_non_centred_fan() {
            ODE_TOL
        } else {
            ALGEBRAIC_TOL
        };
        compare_field(ck, "graded phi_at", at, n, 1.3 * gs.f.xi, tol, |xi, psi| {
            (
                gs.phi_at(flux, xi, psi).ok(),
                cs.phi_at(&cubic, xi, psi).ok(),
            )
        });
    }
    ck.1 = base;
}

fn compare_ratio(ck: &mut Checks, at: &str, g: f64, flux: &dyn Flux, ga: &FluxAnalysis) {
    for psi_a in [0.3, 0.5, 0.7, 0.95] {
        if let Ok(s) = solve_graded(flux, ga, psi_a, 1.0) {
            ck.get(
                "ratio xi_C/xi_B (6.28)-(6.29)",
                "(6.28), (6.29)",
                ALGEBRAIC_TOL,
            )
            .num(
                &format!("{at} psi_A={psi_a}"),
                s.c.xi / s.b.xi,
                segflux_cubic::ratio_xi_c_xi_b(g, psi_a),
            );
        }
    }
}

/// The inverse of (6.28)-(6.29), section 6.3: gamma from a measured normalised ratio, by
/// bisection of the generic ratio over gamma (the ratio increases with gamma).
fn compare_gamma_from_ratio(ck: &mut Checks) {
    let psi_a = 0.5;
    let generic_ratio = |g: f64| -> Option<f64> {
        let f = load_flux("cubic", &[format!("gamma={g}")]).ok()?;
        let a = analyse(&f).ok()?;
        let s = solve_graded(&f, &a, psi_a, 1.0).ok()?;
        Some(s.c.xi / s.b.xi / ((1.0 - psi_a) / psi_a))
    };
    for target in [1.2, 1.5, 1.86, 2.5, 3.3, 3.9] {
        let chk = ck.get("gamma from ratio (6.32)", "section 6.3", CONDITIONED_TOL);
        let (mut lo, mut hi) = (1e-9, 1.0);
        let mut failed = None;
        for _ in 0..60 {
            let m = 0.5 * (lo + hi);
            match generic_ratio(m) {
                Some(r) if r < target => lo = m,
                Some(_) => hi = m,
                None => {
                    failed = Some(m);
                    break;
                }
            }
        }
        if let Some(m) = failed {
            chk.fail(
                &format!("ratio={target}"),
                format!("generic graded solve failed at gamma={m}"),
            );
            continue;
        }
        match segflux_cubic::gamma_from_ratio(target) {
            Ok(c) => chk.num(&format!("ratio={target}"), 0.5 * (lo + hi), c),
            Err(e) => chk.fail(&format!("ratio={target}"), e.to_string()),
        }
    }
}

fn compare_velocity_profiles(ck: &mut Checks) {
    let chk = ck.get(
        "velocity profiles (6.30), (6.35)",
        "(4.2), (6.30), (6.34)-(6.35)",
        ALGEBRAIC_TOL,
    );
    let bag = VelocityProfile::Bagnold;
    for i in 0..=50 {
        let z = i as f64 / 50.0;
        chk.num(
            &format!("bagnold u z={z}"),
            bag.u(z),
            segflux_cubic::bagnold_u(z),
        );
        chk.num(
            &format!("bagnold psi z={z}"),
            bag.psi(z),
            segflux_cubic::bagnold_psi(z),
        );
        let psi = z;
        match bag.z(psi) {
            Ok(v) => chk.num(
                &format!("bagnold z psi={psi}"),
                v,
                segflux_cubic::bagnold_z(psi),
            ),
            Err(e) => chk.fail(&format!("bagnold z psi={psi}"), e.to_string()),
        }
        for beta in [-2.0, 0.5, 3.3] {
            let ex = VelocityProfile::Exponential { beta };
            chk.num(
                &format!("exp({beta}) psi z={z}"),
                ex.psi(z),
                segflux_cubic::exponential_psi(z, beta),
            );
            match ex.z(psi) {
                Ok(v) => chk.num(
                    &format!("exp({beta}) z psi={psi}"),
                    v,
                    segflux_cubic::exponential_z(psi, beta),
                ),
                Err(e) => chk.fail(&format!("exp({beta}) z psi={psi}"), e.to_string()),
            }
        }
    }
    // The user-profile path (quadrature + Newton) against the closed-form Bagnold map.
    let user =
        VelocityProfile::parse_user("bagnold-formula", "1 - (1 - z)^1.5").expect("valid formula");
    for i in 0..=20 {
        let z = i as f64 / 20.0;
        chk.num(
            &format!("user bagnold psi z={z}"),
            user.psi(z),
            segflux_cubic::bagnold_psi(z),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coverage_lists_every_public_closed_form_function() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../cubic/src");
        let mut missing = Vec::new();
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.file_name().is_some_and(|n| n == "testing.rs") {
                continue;
            }
            let text = std::fs::read_to_string(&path).unwrap();
            for line in text.lines() {
                let l = line.trim_start();
                if let Some(rest) = l.strip_prefix("pub fn ") {
                    let name: String = rest
                        .chars()
                        .take_while(|c| c.is_alphanumeric() || *c == '_')
                        .collect();
                    if !COVERAGE.iter().any(|(f, _)| *f == name) {
                        missing.push(format!("{}: {name}", path.display()));
                    }
                }
            }
        }
        assert!(
            missing.is_empty(),
            "closed-form functions without a check: {missing:?}"
        );
    }

    #[test]
    fn every_covering_check_is_in_the_report() {
        let r = run(&Grid {
            gammas: vec![0.35, 0.9],
            phi0s: vec![0.08, 0.5, 0.8],
            psi_as: vec![0.2, 0.5, 0.99],
            srs: vec![0.5],
            field_points: 4,
        });
        for (_, check) in COVERAGE.iter().filter(|(f, _)| *f != "new") {
            assert!(
                r.check(check).is_some_and(|c| c.cases > 0),
                "check `{check}` missing from the report:\n{}",
                r.table()
            );
        }
    }

    #[test]
    fn a_wrong_generic_flux_is_caught() {
        // The cubic with gamma off by one part in 1e7: every downstream check must notice.
        let grid = Grid {
            gammas: vec![0.35, 0.9],
            phi0s: vec![0.3, 0.6],
            psi_as: vec![0.3, 0.6],
            srs: vec![1.0],
            field_points: 0,
        };
        let r = run_with(&grid, |g| {
            let wrong = segflux_cubic::Cubic::new(g * (1.0 - 1e-7)).unwrap();
            vec![("perturbed", Box::new(wrong) as Box<dyn Flux>)]
        });
        assert!(!r.passed());
        for q in [
            "phi_max",
            "homogeneous key points",
            "graded key points",
            "graded E, F (ODE)",
        ] {
            assert!(
                !r.check(q).unwrap().passed(),
                "{q} should fail:\n{}",
                r.table()
            );
        }
    }
}
