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
//!
//! # Layout
//!
//! One module per quantity: [`check`] (the identity of each check, [`Quantity`], with its
//! equation and named tolerance; the comparison; the [`Report`]), `analysis` (section 3),
//! `homogeneous` (section 5), `graded` (section 6), `pinched` (below psi_A*), `fields`
//! (phi(xi, psi) and wave paths, shared by both problems) and `velocity` (section 6.3).
#![warn(missing_docs)]
#![deny(clippy::float_cmp)]

use serde::{Deserialize, Serialize};

use segflux_generic::{analyse, load_flux, Flux};

mod analysis;
pub mod check;
mod fields;
mod graded;
mod homogeneous;
mod pinched;
#[cfg(test)]
mod tests;
mod velocity;

use check::{Case, Checks};
pub use check::{Check, Quantity, Report};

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

/// A public closed-form function of segflux-cubic and the check that covers it.
#[derive(Debug, Clone, Copy)]
pub struct Coverage {
    /// The function's name in segflux-cubic.
    pub function: &'static str,
    /// The check; `None` where every check covers it (the generic engine runs on the
    /// `Cubic` type in each).
    pub check: Option<Quantity>,
}

const fn covered(function: &'static str, check: Quantity) -> Coverage {
    Coverage {
        function,
        check: Some(check),
    }
}

/// Every public closed-form function of segflux-cubic and the check that covers it.
pub const COVERAGE: &[Coverage] = &[
    Coverage {
        function: "new",
        check: None,
    },
    covered("scale", Quantity::ScaleAg),
    covered("phi_max", Quantity::PhiMax),
    covered("analyse", Quantity::Convexity),
    covered("phi_inf", Quantity::PhiInf),
    covered("phi_c", Quantity::PhiC),
    covered("phi_d", Quantity::PhiD),
    covered("image_point", Quantity::ImagePoint),
    covered("segregation_velocities", Quantity::Velocities),
    covered("homogeneous_regime", Quantity::HomogeneousRegime),
    covered("solve_homogeneous", Quantity::HomogeneousKeyPoints),
    covered("graded_regime", Quantity::GradedRegime),
    covered("graded_boundary", Quantity::GradedBoundary),
    covered("graded_lower_limit", Quantity::GradedLowerLimit),
    covered("phi_f", Quantity::PhiF),
    covered("solve_graded", Quantity::GradedKeyPoints),
    covered("ratio_xi_c_xi_b", Quantity::Ratio),
    covered("gamma_from_ratio", Quantity::GammaFromRatio),
    covered("bagnold_u", Quantity::VelocityProfiles),
    covered("bagnold_psi", Quantity::VelocityProfiles),
    covered("bagnold_z", Quantity::VelocityProfiles),
    covered("exponential_psi", Quantity::VelocityProfiles),
    covered("exponential_z", Quantity::VelocityProfiles),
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
    /// The grid of a name: `full` ([`Grid::full`]) or `ci` ([`Grid::ci`]); `None` for any
    /// other name.
    pub fn named(name: &str) -> Option<Grid> {
        match name {
            "full" => Some(Grid::full()),
            "ci" => Some(Grid::ci()),
            _ => None,
        }
    }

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

/// The two generic inputs of the cubic: the RON family and the `Cubic` type.
pub fn inputs(gamma: f64) -> Vec<Input> {
    let ron = load_flux("cubic", &[format!("gamma={gamma}")])
        .expect("the built-in cubic loads for gamma in [0, 1]");
    let rust = segflux_cubic::Cubic::new(gamma).expect("gamma in [0, 1]");
    vec![("ron", Box::new(ron)), ("Cubic", Box::new(rust))]
}

/// Run the verification over a grid.
pub fn run(grid: &Grid) -> Report {
    run_with(grid, inputs)
}

/// A generic input: a name and the flux for a given gamma.
pub type Input = (&'static str, Box<dyn Flux>);

/// [`run`] with other generic inputs (used to show that a wrong flux is caught).
pub fn run_with(grid: &Grid, make_inputs: impl Fn(f64) -> Vec<Input>) -> Report {
    let mut ck = Checks::new();
    for &g in &grid.gammas {
        for (input, flux) in make_inputs(g) {
            ck.allowance = conditioning(g);
            let case = Case::new(g, input);
            let ga = match analyse(&flux) {
                Ok(a) => a,
                Err(e) => {
                    ck.get(Quantity::Convexity)
                        .fail(&case.label, format!("generic analysis failed: {e}"));
                    continue;
                }
            };
            let ca = segflux_cubic::analyse(g).expect("closed-form analysis");
            analysis::compare_analysis(&mut ck, &case, &flux, &ga, &ca);
            for (k, &sr) in grid.srs.iter().enumerate() {
                homogeneous::compare_homogeneous_case(&mut ck, grid, &case, sr, &flux, &ga, k == 0);
                graded::compare_graded_case(&mut ck, grid, &case, sr, &flux, &ga, k == 0);
            }
            graded::compare_ratio(&mut ck, &case, &flux, &ga);
        }
    }
    graded::compare_gamma_from_ratio(&mut ck);
    velocity::compare_velocity_profiles(&mut ck);
    ck.into_report()
}
