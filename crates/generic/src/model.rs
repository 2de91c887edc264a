//! The owned model API: a flux travels with its analysis ([`Model`]), problems are validated
//! values ([`Homogeneous`], [`Graded`]), and a [`Solution`] holds (borrows or shares) the
//! model it was solved with, so evaluating phi(xi, psi) needs no flux argument and cannot be
//! given the wrong one.
//!
//! Which engine answers is the flux type's choice ([`Engine`]): every flux of this crate
//! uses the generic constructions of sections 5-6; segflux-cubic implements [`Engine`] for
//! its `Cubic` with the paper's closed forms. The free functions ([`crate::analyse`],
//! [`crate::solve_homogeneous`], [`crate::solve_graded`]) stay the engine's building blocks.

use std::ops::Deref;
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::analysis::FluxAnalysis;
use crate::error::{check_positive, Error, Result, Structure};
use crate::family::ExprFlux;
use crate::field::{Field, Profile};
use crate::flux::{Flux, FnFlux, Quadratic};
use crate::solution::{
    GradedRegime, GradedSolution, HomogeneousRegime, HomogeneousSolution, Point, Wave,
};
use crate::velocity::VelocityProfile;

/// How a flux is analysed and its problems solved. The provided methods are the generic
/// constructions (any flux of the paper's class); a flux with closed forms overrides them
/// (segflux-cubic's `Cubic`), and must return the same quantities.
pub trait Engine: Flux {
    /// The analysis of section 3.
    fn analyse(&self) -> Result<FluxAnalysis> {
        crate::analysis::analyse(self)
    }
    /// The image point phi° of `phi` (3.6), given this flux's analysis.
    fn image_point(&self, a: &FluxAnalysis, phi: f64) -> Result<Option<f64>> {
        crate::analysis::image_point(self, a, phi)
    }
    /// The homogeneous inflow problem, section 5, given this flux's analysis.
    fn solve_homogeneous(
        &self,
        a: &FluxAnalysis,
        phi0: f64,
        sr: f64,
    ) -> Result<HomogeneousSolution> {
        crate::homogeneous::solve_homogeneous(self, a, phi0, sr)
    }
    /// The normally graded inflow problem, section 6, given this flux's analysis.
    fn solve_graded(&self, a: &FluxAnalysis, psi_a: f64, sr: f64) -> Result<GradedSolution> {
        crate::graded::solve_graded(self, a, psi_a, sr)
    }
    /// Which engine this is: `"generic"` or `"closed-form"` (the names a front end chooses an
    /// engine by).
    fn engine_name(&self) -> &'static str {
        "generic"
    }
}

impl Engine for ExprFlux {}
impl Engine for Quadratic {}
impl<F, D, D2> Engine for FnFlux<F, D, D2>
where
    F: Fn(f64) -> f64,
    D: Fn(f64) -> f64,
    D2: Fn(f64) -> f64,
{
}

/// Forward every engine method to the pointee.
macro_rules! forward_engine {
    ($($ty:ty),*) => {$(
        impl<T: Engine + ?Sized> Engine for $ty {
            fn analyse(&self) -> Result<FluxAnalysis> {
                (**self).analyse()
            }
            fn image_point(&self, a: &FluxAnalysis, phi: f64) -> Result<Option<f64>> {
                (**self).image_point(a, phi)
            }
            fn solve_homogeneous(
                &self,
                a: &FluxAnalysis,
                phi0: f64,
                sr: f64,
            ) -> Result<HomogeneousSolution> {
                (**self).solve_homogeneous(a, phi0, sr)
            }
            fn solve_graded(&self, a: &FluxAnalysis, psi_a: f64, sr: f64) -> Result<GradedSolution> {
                (**self).solve_graded(a, psi_a, sr)
            }
            fn engine_name(&self) -> &'static str {
                (**self).engine_name()
            }
        }
    )*};
}
forward_engine!(&T, Box<T>);

/// Accepted range of S_r: the solution's distances scale as 1/S_r and are multiplied by
/// F' and by each other in the constructions, so S_r far outside it overflows or underflows
/// f64 (S_r = 1e-308 gave an overflow that read as "at infinity").
pub const SR_RANGE: (f64, f64) = (1e-100, 1e100);

/// S_r positive, finite and inside [`SR_RANGE`].
fn check_sr(sr: f64) -> Result<f64> {
    let sr = check_positive("sr", sr)?;
    if !(SR_RANGE.0..=SR_RANGE.1).contains(&sr) {
        return Err(Error::Unsolvable {
            name: "sr".into(),
            value: sr,
            reason: format!(
                "S_r must lie in [{:e}, {:e}]: the solution's distances scale as 1/S_r and \
                 would overflow or underflow",
                SR_RANGE.0, SR_RANGE.1
            ),
        });
    }
    Ok(sr)
}

/// A concentration or height strictly inside (0, 1) and not subnormal.
fn check_inflow_value(name: &str, v: f64) -> Result<f64> {
    let v = crate::homogeneous::check_open_unit(name, v)?;
    if v < f64::MIN_POSITIVE {
        return Err(Error::Unsolvable {
            name: name.into(),
            value: v,
            reason: "a subnormal value carries too few digits to solve with; use at least \
                     2.2250738585072014e-308"
                .into(),
        });
    }
    Ok(v)
}

/// The homogeneous inflow problem of section 5, phi(0, psi) = phi0 (5.1), validated.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Homogeneous {
    phi0: f64,
    sr: f64,
}

impl Homogeneous {
    /// phi0 strictly inside (0, 1) (at 0 or 1 nothing segregates) and not subnormal, S_r
    /// in [`SR_RANGE`].
    pub fn new(phi0: f64, sr: f64) -> Result<Self> {
        Ok(Homogeneous {
            phi0: check_inflow_value("phi0", phi0)?,
            sr: check_sr(sr)?,
        })
    }
    /// The inflow concentration.
    pub fn phi0(&self) -> f64 {
        self.phi0
    }
    /// The segregation number S_r (2.19).
    pub fn sr(&self) -> f64 {
        self.sr
    }
}

/// The normally graded inflow problem of section 6: phi = 1 above psi_A, 0 below (6.1),
/// validated.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Graded {
    psi_a: f64,
    sr: f64,
}

impl Graded {
    /// psi_A strictly inside (0, 1) and not subnormal, S_r in [`SR_RANGE`].
    pub fn new(psi_a: f64, sr: f64) -> Result<Self> {
        Ok(Graded {
            psi_a: check_inflow_value("psi_a", psi_a)?,
            sr: check_sr(sr)?,
        })
    }
    /// The height of the initial discontinuity.
    pub fn psi_a(&self) -> f64 {
        self.psi_a
    }
    /// The segregation number S_r (2.19).
    pub fn sr(&self) -> f64 {
        self.sr
    }
}

/// Either inflow problem.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Problem {
    /// Section 5.
    Homogeneous(Homogeneous),
    /// Section 6.
    Graded(Graded),
}

impl From<Homogeneous> for Problem {
    fn from(p: Homogeneous) -> Self {
        Problem::Homogeneous(p)
    }
}

impl From<Graded> for Problem {
    fn from(p: Graded) -> Self {
        Problem::Graded(p)
    }
}

/// A flux with its analysis: the two cannot be separated or mismatched.
#[derive(Debug, Clone)]
pub struct Model<F = ExprFlux> {
    flux: F,
    analysis: FluxAnalysis,
}

/// Bisection tolerance of psi_A*, the smallest psi_A a graded construction covers (filled
/// into [`Error::NotCovered`] by [`Model::solve`]): 1e-12, far below any
/// inflow height a measurement resolves, in ~40 graded solves.
pub(crate) const PSI_A_MIN_TOL: f64 = 1e-12;

impl<F: Engine> Model<F> {
    /// Validate and analyse `flux` (section 3).
    pub fn new(flux: F) -> Result<Self> {
        let analysis = flux.analyse()?;
        Ok(Model { flux, analysis })
    }
    /// The flux.
    pub fn flux(&self) -> &F {
        &self.flux
    }
    /// Its analysis.
    pub fn analysis(&self) -> &FluxAnalysis {
        &self.analysis
    }
    /// The flux back.
    pub fn into_flux(self) -> F {
        self.flux
    }
    /// The image point phi° of `phi` (3.6): `None` where none exists in [0, 1].
    pub fn image_point(&self, phi: f64) -> Result<Option<f64>> {
        self.flux.image_point(&self.analysis, phi)
    }
    /// Solve a problem; the solution borrows this model.
    pub fn solve(&self, problem: impl Into<Problem>) -> Result<Solution<'_, F>> {
        let exact = self.exact(problem.into())?;
        Ok(Solution {
            model: ModelRef::Borrowed(self),
            exact,
        })
    }
    /// Solve a problem; the solution shares ownership of the model (for solutions that
    /// outlive the scope they were made in, or cross threads).
    pub fn solve_shared(
        self: &Arc<Self>,
        problem: impl Into<Problem>,
    ) -> Result<Solution<'static, F>> {
        let exact = self.exact(problem.into())?;
        Ok(Solution {
            model: ModelRef::Shared(Arc::clone(self)),
            exact,
        })
    }

    fn exact(&self, problem: Problem) -> Result<Exact> {
        match problem {
            Problem::Homogeneous(p) => self
                .flux
                .solve_homogeneous(&self.analysis, p.phi0, p.sr)
                .map(Exact::Homogeneous),
            Problem::Graded(p) => match self.flux.solve_graded(&self.analysis, p.psi_a, p.sr) {
                Err(Error::NotCovered {
                    flux,
                    structure,
                    psi_a,
                    psi_a_min: None,
                }) => Err(Error::NotCovered {
                    flux,
                    structure,
                    psi_a,
                    // A probe that fails otherwise (near the limit the construction is at
                    // its most delicate) leaves the limit unknown rather than hide the
                    // answer that matters, "not covered".
                    psi_a_min: self.graded_lower_limit(structure, psi_a).unwrap_or(None),
                }),
                r => r.map(Exact::Graded),
            },
        }
    }

    /// psi_A*, the smallest psi_A whose graded solution the construction covers, by
    /// bisection between `uncovered` (a psi_A the engine rejected with `structure`) and 1.
    /// The structure does not depend on S_r (xi scales as 1/S_r), so S_r = 1 is used.
    /// `None` if no psi_A in (uncovered, 1) is covered; an error if a probe fails otherwise.
    fn graded_lower_limit(&self, structure: Structure, uncovered: f64) -> Result<Option<f64>> {
        let covered = |psi_a: f64| -> Result<bool> {
            match self.flux.solve_graded(&self.analysis, psi_a, 1.0) {
                Ok(_) => Ok(true),
                Err(Error::NotCovered { structure: s, .. }) if s == structure => Ok(false),
                Err(e) => Err(e),
            }
        };
        let (mut lo, mut hi) = (uncovered, 1.0 - PSI_A_MIN_TOL);
        if !covered(hi)? {
            return Ok(None);
        }
        while hi - lo > PSI_A_MIN_TOL {
            let mid = 0.5 * (lo + hi);
            if covered(mid)? {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        Ok(Some(hi))
    }
}

/// The model of a solution: borrowed, or shared.
#[derive(Debug)]
pub enum ModelRef<'m, F> {
    /// Borrowed from the caller.
    Borrowed(&'m Model<F>),
    /// Shared ownership.
    Shared(Arc<Model<F>>),
}

impl<F> Clone for ModelRef<'_, F> {
    fn clone(&self) -> Self {
        match self {
            ModelRef::Borrowed(m) => ModelRef::Borrowed(m),
            ModelRef::Shared(m) => ModelRef::Shared(Arc::clone(m)),
        }
    }
}

impl<F> Deref for ModelRef<'_, F> {
    type Target = Model<F>;
    fn deref(&self) -> &Model<F> {
        match self {
            ModelRef::Borrowed(m) => m,
            ModelRef::Shared(m) => m,
        }
    }
}

/// The exact solution of either problem, as plain data (serde).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Exact {
    /// Section 5.
    Homogeneous(HomogeneousSolution),
    /// Section 6.
    Graded(GradedSolution),
}

/// The structure of a solution: figure 8 (homogeneous) or figure 10 (graded).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Regime {
    /// Section 5.
    Homogeneous(HomogeneousRegime),
    /// Section 6.
    Graded(GradedRegime),
}

impl Regime {
    /// The JSON name (`three-shock`, `semi-shock`, `fan`, `convex`, `non-convex`,
    /// `non-convex-semi-shock`).
    pub fn as_str(self) -> &'static str {
        match self {
            Regime::Homogeneous(r) => r.as_str(),
            Regime::Graded(r) => r.as_str(),
        }
    }
}

impl std::fmt::Display for Regime {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// An exact solution together with the model it was solved with.
#[derive(Debug, Clone)]
pub struct Solution<'m, F = ExprFlux> {
    model: ModelRef<'m, F>,
    exact: Exact,
}

/// Evaluate `$body` with `$s` bound to the problem's solution (both implement [`Field`]).
macro_rules! with_field {
    ($self:expr, $s:ident => $body:expr) => {
        match &$self.exact {
            Exact::Homogeneous($s) => $body,
            Exact::Graded($s) => $body,
        }
    };
}

impl<F: Engine> Solution<'_, F> {
    /// The model.
    pub fn model(&self) -> &Model<F> {
        &self.model
    }
    /// The plain solution data.
    pub fn exact(&self) -> &Exact {
        &self.exact
    }
    /// The solution data, without the model.
    pub fn into_exact(self) -> Exact {
        self.exact
    }
    /// The problem solved.
    pub fn problem(&self) -> Problem {
        match &self.exact {
            Exact::Homogeneous(s) => Problem::Homogeneous(Homogeneous {
                phi0: s.phi0,
                sr: s.sr,
            }),
            Exact::Graded(s) => Problem::Graded(Graded {
                psi_a: s.psi_a,
                sr: s.sr,
            }),
        }
    }
    /// Which structure.
    pub fn regime(&self) -> Regime {
        match &self.exact {
            Exact::Homogeneous(s) => Regime::Homogeneous(s.regime),
            Exact::Graded(s) => Regime::Graded(s.regime),
        }
    }
    /// The key points that exist, by name, in alphabetical order: A, B, F always and E
    /// where it exists (section 5); A, B, C, F always and D, E, G, H where they exist
    /// (section 6; G and H in the pinched structure below psi_A*).
    pub fn points(&self) -> Vec<(&'static str, Point)> {
        let all: Vec<(&'static str, Option<Point>)> = match &self.exact {
            Exact::Homogeneous(s) => vec![
                ("A", Some(s.a)),
                ("B", Some(s.b)),
                ("E", s.e),
                ("F", Some(s.f)),
            ],
            Exact::Graded(s) => vec![
                ("A", Some(s.a)),
                ("B", Some(s.b)),
                ("C", Some(s.c)),
                ("D", s.d),
                ("E", s.e),
                ("F", Some(s.f)),
                ("G", s.g()),
                ("H", s.h()),
            ],
        };
        all.into_iter()
            .filter_map(|(n, p)| p.map(|p| (n, p)))
            .collect()
    }
    /// The waves (shocks, semi-shocks, fans) with their geometry.
    pub fn waves(&self) -> &[Wave] {
        with_field!(self, s => &s.waves)
    }
    /// The exact concentration phi(xi, psi), xi >= 0, psi in [0, 1]. On a wave either
    /// side's value may be returned.
    pub fn phi_at(&self, xi: f64, psi: f64) -> Result<f64> {
        let flux = self.model.flux();
        with_field!(self, s => s.phi_at(flux, xi, psi))
    }
    /// The exact profile phi(psi) across the depth at station `xi`.
    pub fn profile_at(&self, xi: f64) -> Result<Profile> {
        let flux = self.model.flux();
        with_field!(self, s => s.profile_at(flux, xi))
    }
    /// The concentration at `psi` in a profile of this solution already computed.
    pub fn phi_in_profile(&self, profile: &Profile, psi: f64) -> Result<f64> {
        let flux = self.model.flux();
        with_field!(self, s => s.phi_in_profile(flux, profile, psi))
    }
    /// The mass in mapped coordinates at `xi`, the integral of phi over psi in [0, 1]: the
    /// same at every xi (it equals phi0, or 1 - psi_A).
    pub fn mass_at(&self, xi: f64) -> Result<f64> {
        let flux = self.model.flux();
        with_field!(self, s => s.mass_at(flux, xi))
    }
    /// A downstream extent that shows the whole structure: 1.25 xi_F, or 3 xi_E (3 max(xi_B,
    /// xi_C) without E) when F is at infinity.
    pub fn xi_extent(&self) -> f64 {
        let (f, e) = match &self.exact {
            Exact::Homogeneous(s) => (s.f.xi, s.e.map(|p| p.xi)),
            Exact::Graded(s) => (s.f.xi, s.e.map(|p| p.xi).or(Some(s.c.xi.max(s.b.xi)))),
        };
        if f.is_finite() {
            1.25 * f
        } else {
            3.0 * e.filter(|x| x.is_finite() && *x > 0.0).unwrap_or(1.0)
        }
    }
    /// The concentration on every node of `grid` (one profile per station).
    pub fn field(&self, grid: &Grid) -> Result<FieldValues> {
        self.field_with_progress(grid, |_| {})
    }
    /// [`Solution::field`], calling `done(i)` after station `i` (for progress reports).
    pub fn field_with_progress(
        &self,
        grid: &Grid,
        mut done: impl FnMut(usize),
    ) -> Result<FieldValues> {
        let mut phi = Vec::with_capacity(grid.xi.len() * grid.psi.len());
        for (i, &xi) in grid.xi.iter().enumerate() {
            let prof = self.profile_at(xi)?;
            for &psi in &grid.psi {
                phi.push(self.phi_in_profile(&prof, psi)?);
            }
            done(i);
        }
        Ok(FieldValues {
            xi: grid.xi.clone(),
            psi: grid.psi.clone(),
            z: grid.z.clone(),
            phi,
        })
    }
}

/// A tensor grid of stations xi (ascending or not) and depths psi in [0, 1]; with a velocity
/// profile, the depths come from heights z uniform in [0, 1] through psi(z) (4.2), and
/// x = xi.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    xi: Vec<f64>,
    psi: Vec<f64>,
    z: Option<Vec<f64>>,
}

impl Grid {
    /// Any stations xi >= 0 (finite) and depths psi in [0, 1].
    pub fn new(xi: Vec<f64>, psi: Vec<f64>) -> Result<Grid> {
        for &x in &xi {
            check_station(x)?;
        }
        for &p in &psi {
            crate::error::check_unit("psi", p)?;
        }
        Ok(Grid { xi, psi, z: None })
    }
    /// `nx` stations uniform in [0, xi_max] and `nz` depths uniform in psi in [0, 1].
    pub fn uniform(xi_max: f64, nx: usize, nz: usize) -> Result<Grid> {
        let (xi, t) = uniform_axes(xi_max, nx, nz)?;
        Ok(Grid {
            xi,
            psi: t,
            z: None,
        })
    }
    /// `nx` stations uniform in [0, xi_max] and `nz` heights uniform in z in [0, 1], mapped
    /// to psi(z) through the velocity profile (4.2).
    pub fn physical(xi_max: f64, nx: usize, nz: usize, velocity: &VelocityProfile) -> Result<Grid> {
        let (xi, z) = uniform_axes(xi_max, nx, nz)?;
        let psi = z.iter().map(|&z| velocity.psi(z).clamp(0.0, 1.0)).collect();
        Ok(Grid {
            xi,
            psi,
            z: Some(z),
        })
    }
    /// The stations.
    pub fn xi(&self) -> &[f64] {
        &self.xi
    }
    /// The depths in mapped coordinates.
    pub fn psi(&self) -> &[f64] {
        &self.psi
    }
    /// The physical heights, for a grid built from a velocity profile.
    pub fn z(&self) -> Option<&[f64]> {
        self.z.as_deref()
    }
}

fn check_station(x: f64) -> Result<f64> {
    crate::error::check_non_negative("xi", x)
}

fn uniform_axes(xi_max: f64, nx: usize, nz: usize) -> Result<(Vec<f64>, Vec<f64>)> {
    check_positive("xi_max", xi_max)?;
    for (name, n) in [("nx", nx), ("nz", nz)] {
        if n < 2 {
            return Err(Error::NotPositiveFinite {
                name: format!("{name} - 1"),
                value: n as f64 - 1.0,
            });
        }
    }
    let xi = (0..nx)
        .map(|i| xi_max * i as f64 / (nx - 1) as f64)
        .collect();
    let t = (0..nz).map(|j| j as f64 / (nz - 1) as f64).collect();
    Ok((xi, t))
}

/// The concentration on a [`Grid`]: `phi[i * psi.len() + j]` at `(xi[i], psi[j])`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FieldValues {
    /// The stations (x = xi in physical coordinates).
    pub xi: Vec<f64>,
    /// The depths in mapped coordinates.
    pub psi: Vec<f64>,
    /// The physical heights, for a grid built from a velocity profile.
    pub z: Option<Vec<f64>>,
    /// The concentrations, station-major.
    pub phi: Vec<f64>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::family::load_flux;

    fn model(name: &str, set: &[&str]) -> Model {
        let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
        Model::new(load_flux(name, &set).unwrap()).unwrap()
    }

    /// The seam the review found: the k = 0.1 analysis with the k = 0.9 flux gave regime
    /// Convex (truly NonConvexSemiShock). A model cannot be given another flux's analysis,
    /// and its answer agrees with the free function called consistently.
    #[test]
    fn problems_refuse_values_the_solvers_cannot_work_with() {
        for sr in [1e-101, 1e101] {
            assert!(matches!(
                Graded::new(0.5, sr),
                Err(Error::Unsolvable { ref name, .. }) if name == "sr"
            ));
            assert!(Homogeneous::new(0.5, sr).is_err());
        }
        assert!(Graded::new(0.5, 1e-100).is_ok() && Graded::new(0.5, 1e100).is_ok());
        assert!(matches!(
            Homogeneous::new(5e-324, 1.0),
            Err(Error::Unsolvable { ref name, .. }) if name == "phi0"
        ));
        assert!(matches!(
            Graded::new(1e-310, 1.0),
            Err(Error::Unsolvable { ref name, .. }) if name == "psi_a"
        ));
        assert!(Graded::new(f64::MIN_POSITIVE, 1.0).is_ok());
    }

    #[test]
    fn a_model_answers_for_its_own_flux() {
        let m = model("cubic", &["gamma=0.9"]);
        let sol = m.solve(Graded::new(0.2, 0.5).unwrap()).unwrap();
        assert_eq!(
            sol.regime(),
            Regime::Graded(GradedRegime::NonConvexSemiShock)
        );
        let direct = crate::solve_graded(m.flux(), m.analysis(), 0.2, 0.5).unwrap();
        assert_eq!(sol.exact(), &Exact::Graded(direct));
        let names: Vec<&str> = sol.points().iter().map(|p| p.0).collect();
        assert_eq!(names, ["A", "B", "C", "D", "E", "F"]);
    }

    /// Mass in mapped coordinates is the inflow's at every station (a conservation law the
    /// construction does not impose), through the model's own evaluation.
    #[test]
    fn mass_is_conserved_through_the_model() {
        let m = model("quartic", &[]);
        let h = m.solve(Homogeneous::new(0.4, 0.7).unwrap()).unwrap();
        let g = m.solve(Graded::new(0.3, 0.7).unwrap()).unwrap();
        for t in [0.0, 0.2, 0.5, 1.0, 2.0] {
            assert!((h.mass_at(t * h.xi_extent()).unwrap() - 0.4).abs() < 1e-9);
            assert!((g.mass_at(t * g.xi_extent()).unwrap() - 0.7).abs() < 1e-9);
        }
    }

    #[test]
    fn problems_are_validated() {
        assert!(matches!(
            Graded::new(1.2, 0.5),
            Err(Error::NotInOpenUnit { ref name, .. }) if name == "psi_a"
        ));
        assert!(matches!(
            Homogeneous::new(0.5, f64::NAN),
            Err(Error::NotPositiveFinite { ref name, .. }) if name == "sr"
        ));
        assert!(matches!(
            Homogeneous::new(f64::NAN, 0.5),
            Err(Error::NotInOpenUnit { .. })
        ));
        assert!(Grid::uniform(1.0, 1, 5).is_err());
        assert!(Grid::uniform(f64::INFINITY, 3, 5).is_err());
        assert!(Grid::new(vec![0.0, -1.0], vec![0.5]).is_err());
        assert!(Grid::new(vec![0.0], vec![1.5]).is_err());
    }

    /// A station below the inflow is refused with what is allowed: xi = 0 (the inflow) is a
    /// station, so the message says ">= 0", not "positive".
    #[test]
    fn a_negative_station_says_what_is_allowed() {
        let m = model("cubic", &["gamma=0.9"]);
        let sol = m.solve(Graded::new(0.5, 0.5).unwrap()).unwrap();
        assert!(sol.phi_at(0.0, 0.25).is_ok());
        for e in [
            sol.phi_at(-1.0, 0.5).unwrap_err(),
            sol.mass_at(f64::INFINITY).unwrap_err(),
            Grid::new(vec![-0.5], vec![0.5]).unwrap_err(),
        ] {
            assert!(matches!(e, Error::NotFiniteNonNegative { ref name, .. } if name == "xi"));
        }
        assert_eq!(
            sol.phi_at(-1.0, 0.5).unwrap_err().to_string(),
            "xi = -1 must be finite and >= 0"
        );
    }

    /// The grid evaluation agrees with pointwise evaluation, node by node.
    #[test]
    fn field_matches_pointwise_phi() {
        let m = model("cubic", &["gamma=0.9"]);
        let s = m.solve(Graded::new(0.5, 0.5).unwrap()).unwrap();
        let grid = Grid::uniform(s.xi_extent(), 7, 9).unwrap();
        let f = s.field(&grid).unwrap();
        for (i, &xi) in f.xi.iter().enumerate() {
            for (j, &psi) in f.psi.iter().enumerate() {
                let p = s.phi_at(xi, psi).unwrap();
                assert!(
                    (f.phi[i * f.psi.len() + j] - p).abs() < 1e-14,
                    "({xi}, {psi})"
                );
            }
        }
    }

    /// Typed errors carry their data: a two-inflection flux is outside the class, with its
    /// inflections; a graded inflow below psi_A* is not covered, with the limit.
    #[test]
    fn errors_carry_their_data() {
        let two = crate::FluxFamily::from_ron(
            r#"(name: "wavy", formula: "phi * (1 - phi) * (1 + 0.9 * sin(6 * phi))")"#,
            "wavy",
        )
        .unwrap()
        .instantiate(&[])
        .unwrap();
        let m = Model::new(two).unwrap();
        match m.solve(Homogeneous::new(0.5, 1.0).unwrap()) {
            Err(Error::OutsideClass { inflections, .. }) => assert!(inflections.len() >= 2),
            other => panic!("{:?}", other.map(|s| s.regime())),
        }
        // Below psi_A* the pinched structure, with its points G and H.
        let m = model("cubic", &["gamma=0.95"]);
        let s = m.solve(Graded::new(0.01, 0.5).unwrap()).unwrap();
        assert_eq!(s.regime(), Regime::Graded(GradedRegime::NonConvexPinched));
        let names: Vec<&str> = s.points().iter().map(|p| p.0).collect();
        assert_eq!(names, ["A", "B", "C", "D", "F", "G", "H"]);
    }
}
