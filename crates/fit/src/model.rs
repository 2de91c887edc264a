//! The forward models a fit calls: given every parameter value, the model's value for each
//! datum.
//!
//! - [`ModelKind::Exact`]: the exact non-diffuse solution (section 5 or 6) of the generic
//!   engine, `solve_homogeneous` / `solve_graded`, for any flux family;
//! - [`ModelKind::Fv`]: the finite-volume solver of segflux-fv with diffusion D_r, marched
//!   to the data's stations;
//! - [`ModelKind::Track`]: front tracking (segflux-track), the exact entropy solution for
//!   the piecewise-linear interpolant F_delta of the flux on nodes of spacing delta; its
//!   profiles are piecewise constant, so their window averages are exact, and it converges
//!   to the exact non-diffuse solution in L1 at rate O(delta).

use std::cell::{Cell, RefCell};
use std::collections::BTreeMap;
use std::rc::Rc;

use segflux_fv::{Config, Diffusivity, Godunov, Grid, Inflow, Order, Solver};
use segflux_generic::{
    analyse, solve_graded, solve_homogeneous, ExprFlux, Field, Flux, FluxAnalysis, FluxFamily,
    GradedSolution, HomogeneousSolution, Profile, VelocityProfile,
};

use crate::average::{average_cells, interpolate_cells, point_window, Station};
use crate::data::{Data, Observable, Quantity, Sample};
use crate::error::{Error, Result};

/// What a datum is compared with.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Window {
    /// The model's value at this depth.
    At(f64),
    /// The model's average over [a, b], a < b.
    Over(f64, f64),
}

/// The inflow problem.
#[derive(Debug, Clone, PartialEq)]
pub enum InflowKind {
    /// Homogeneous inflow phi0, (5.1); parameter `phi0`.
    Homogeneous,
    /// Normally graded inflow with the jump at psi_A, (6.1); parameter `psi_a`.
    Graded,
    /// A fixed inflow profile (a measured table, layers, a formula), with no parameter to
    /// fit; built by [`InflowKind::given`], which checks it. Only the marching models
    /// ([`ModelKind::Fv`], [`ModelKind::Track`]) solve it: the exact solutions are those of
    /// the homogeneous and graded inflows.
    Given(GivenInflow),
}

/// A checked inflow profile of [`InflowKind::Given`].
#[derive(Debug, Clone, PartialEq)]
pub struct GivenInflow {
    inflow: segflux_generic::Inflow,
    source: String,
}

impl GivenInflow {
    /// The profile.
    pub fn inflow(&self) -> &segflux_generic::Inflow {
        &self.inflow
    }
    /// Where it came from (a file name, `table`), for messages.
    pub fn source(&self) -> &str {
        &self.source
    }
}

/// Cells on which [`InflowKind::given`] checks a formula's values (5 Gauss points each):
/// 1024 cells sample it at 5120 depths, finer than any grid a fit marches on by default.
const FORMULA_CHECK_CELLS: usize = 1024;

impl InflowKind {
    /// The inflow kind of the fixed profile `inflow` from `source` (a file name, `table`):
    /// the profile is checked as the marching engines check it (concentrations in [0, 1],
    /// layers ascending to the surface, a formula that parses in psi and stays in [0, 1]).
    ///
    /// # Errors
    /// [`Error::Generic`] with `segflux_generic::Error::BadInflow` (or the formula's
    /// error) naming `source`.
    pub fn given(inflow: segflux_generic::Inflow, source: &str) -> Result<InflowKind> {
        inflow.validate(source)?;
        if matches!(inflow, Inflow::Formula(_)) {
            // A formula's values are checked where it is averaged: here, once, rather than
            // in every solve of the fit.
            let edges: Vec<f64> = (0..=FORMULA_CHECK_CELLS)
                .map(|i| i as f64 / FORMULA_CHECK_CELLS as f64)
                .collect();
            inflow.cell_averages(&edges)?;
        }
        Ok(InflowKind::Given(GivenInflow {
            inflow,
            source: source.to_string(),
        }))
    }

    /// The parameter name of the inflow (`phi0`, `psi_a`); `None` for a given profile.
    pub fn parameter(&self) -> Option<&'static str> {
        match self {
            InflowKind::Homogeneous => Some("phi0"),
            InflowKind::Graded => Some("psi_a"),
            InflowKind::Given(_) => None,
        }
    }

    /// The inflow profile at these parameter values (`phi0` or `psi_a` from `values`).
    fn profile(&self, values: &BTreeMap<String, f64>) -> Result<std::borrow::Cow<'_, Inflow>> {
        use std::borrow::Cow;
        let p = match self {
            InflowKind::Homogeneous => Inflow::Homogeneous {
                phi0: Problem::get(values, "phi0")?,
            },
            InflowKind::Graded => Inflow::Graded {
                psi_a: Problem::get(values, "psi_a")?,
            },
            InflowKind::Given(g) => return Ok(Cow::Borrowed(&g.inflow)),
        };
        p.validate(self.parameter().unwrap_or("inflow"))?;
        Ok(Cow::Owned(p))
    }
}

/// Which forward model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ModelKind {
    /// The exact non-diffuse solution.
    Exact,
    /// The finite-volume solver with diffusion.
    Fv {
        /// Cells across the depth.
        cells: usize,
    },
    /// Front tracking (non-diffuse).
    Track {
        /// Node spacing of the piecewise-linear flux F_delta, in (0, 0.1].
        delta: f64,
    },
}

/// Node spacing of the front-tracking model unless told otherwise: 1/1024. Tracking
/// converges in L1 at rate O(delta) (Lucier 1986); at 1/1024 the window averages of the
/// graded problem lie within ~1e-3 of the exact solution's (measured in
/// `track_model_recovers_exact_data`), below the noise of any measured profile, and one
/// solve to xi_F costs under a millisecond (the `track` bench), so a fit of a few hundred
/// solves stays interactive.
pub const TRACK_DEFAULT_DELTA: f64 = 1.0 / 1024.0;

/// The smallest node spacing the track model accepts: 2^-16. A fit makes hundreds of
/// solves, each building F_delta on 1/delta nodes and tracking O(1/delta) fronts; at 2^-16
/// (65,537 nodes) one solve is already ~64 times the default's work, and a spacing far
/// below would ask for gigabytes (1e-9: 8 GB for the node table alone).
pub const TRACK_MIN_DELTA: f64 = 1.0 / 65536.0;

/// The range of the track model's node spacing, as the error states it: from
/// [`TRACK_MIN_DELTA`] to segflux-track's own cap of 0.1.
pub const TRACK_DELTA_RANGE: &str = "[1/65536, 0.1]";
/// Why the track model's node spacing has the floor [`TRACK_MIN_DELTA`].
pub const TRACK_DELTA_REASON: &str = "each of the fit's hundreds of solves builds 1/delta nodes";

impl ModelKind {
    /// Whether the model is non-diffuse (D_r = 0).
    pub fn non_diffuse(self) -> bool {
        matches!(self, ModelKind::Exact | ModelKind::Track { .. })
    }
}

impl ModelKind {
    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Exact => "exact",
            ModelKind::Fv { .. } => "fv",
            ModelKind::Track { .. } => "track",
        }
    }
}

/// Cells of the FV model unless told otherwise.
pub const FV_DEFAULT_CELLS: usize = 200;
/// The CFL number the FV model's fixed step count is chosen with at the first evaluation.
/// The step is then held fixed (the same step sequence for every parameter value, so the
/// model is a smooth function of the parameters and finite-difference Jacobians see no
/// jumps from a changing step count); 0.5 leaves room for the largest characteristic speed
/// to grow by 1.8x before [`FV_CFL_MAX`] is reached.
const FV_CFL_START: f64 = 0.5;
/// Above this CFL number the fixed step is split into substeps (a jump in the model, only
/// at parameters far from the first evaluation's).
const FV_CFL_MAX: f64 = 0.9;
/// At most this many substeps per fixed step: beyond, the evaluation fails (the optimiser
/// treats it as an infinite cost), which bounds the cost of a wild trial step in S_r.
const FV_MAX_SPLIT: usize = 8;

/// The parameters that are not family parameters.
pub const PROBLEM_PARAMETERS: [&str; 4] = ["sr", "dr", "psi_a", "phi0"];

/// Everything the forward model needs besides the parameter values.
#[derive(Debug)]
pub struct Problem {
    /// The flux family.
    pub family: FluxFamily,
    /// The inflow problem.
    pub inflow: InflowKind,
    /// The velocity profile for physical data (x, z), or None.
    pub velocity: Option<VelocityProfile>,
    /// The forward model.
    pub model: ModelKind,
    /// Half-width of the averaging window of point data ([`crate::average::POINT_HALF_WIDTH`]).
    pub point_half_width: f64,
    /// FV: the fixed number of steps to the last station (0 until the first evaluation).
    fv_steps: Cell<usize>,
    /// The family members instantiated last, most recent first ([`MEMBER_CACHE`]).
    members: RefCell<Vec<Rc<Member>>>,
}

/// Family members kept by a [`Problem`]. A member (its tapes compiled, its positivity
/// proven by interval arithmetic, its maximum normalised) and its analysis depend only on
/// the family parameters, and a fit asks for the same few parameter vectors again and
/// again: a difference Jacobian perturbs one parameter at a time, so every column but the
/// family parameter's own comes back to the base point, and the starts share their family
/// values along each line of the grid. Eight members hold the base point, its perturbed
/// neighbours for up to three family parameters, and a trial step.
pub const MEMBER_CACHE: usize = 8;

/// A family member with the settings it was instantiated with, and its analysis (an
/// error kept as text: a member outside the class stays outside).
#[derive(Debug)]
pub struct Member {
    settings: Vec<(String, f64)>,
    /// The flux.
    pub flux: ExprFlux,
    /// Its analysis (section 3), or why it has none.
    pub analysis: std::result::Result<FluxAnalysis, segflux_generic::Error>,
}

/// A model evaluation: the value for each datum, and the regime of the exact solution.
#[derive(Debug, Clone)]
pub struct Prediction {
    /// One per datum.
    pub values: Vec<f64>,
    /// The regime name of the exact solution (as in the solvers' JSON).
    pub regime: Option<String>,
    /// d(value)/dS_r for each datum, where it is known in closed form (the exact model on
    /// profiles in mapped coordinates, see [`Problem::predict_widened`]).
    pub d_sr: Option<Vec<f64>>,
}

/// An exact solution of either problem.
pub enum Exact {
    /// Section 5.
    Homogeneous(HomogeneousSolution),
    /// Section 6.
    Graded(GradedSolution),
}

impl Exact {
    /// The regime name.
    pub fn regime(&self) -> &'static str {
        match self {
            Exact::Homogeneous(s) => s.regime.as_str(),
            Exact::Graded(s) => s.regime.as_str(),
        }
    }

    fn quantity(&self, q: Quantity) -> Option<f64> {
        let point = |c: char| -> Option<segflux_generic::Point> {
            match self {
                Exact::Homogeneous(s) => match c {
                    'A' => Some(s.a),
                    'B' => Some(s.b),
                    'E' => s.e,
                    'F' => Some(s.f),
                    _ => None,
                },
                Exact::Graded(s) => match c {
                    'A' => Some(s.a),
                    'B' => Some(s.b),
                    'C' => Some(s.c),
                    'D' => s.d,
                    'E' => s.e,
                    'F' => Some(s.f),
                    'G' => s.g(),
                    'H' => s.h(),
                    _ => None,
                },
            }
        };
        match (q, self) {
            (Quantity::PointXi(c), _) => point(c).map(|p| p.xi),
            (Quantity::PointPsi(c), _) => point(c).map(|p| p.psi),
            (Quantity::XiF, Exact::Homogeneous(s)) => Some(s.xi_f),
            (Quantity::PhiF, Exact::Graded(s)) => s.phi_f,
            (Quantity::PhiE, Exact::Graded(s)) => s.phi_e,
            (Quantity::PhiH, Exact::Graded(s)) => s.phi_h(),
            _ => None,
        }
    }

    fn profile(&self, flux: &ExprFlux, xi: f64) -> Result<Profile> {
        Ok(match self {
            Exact::Homogeneous(s) => s.profile_at(flux, xi)?,
            Exact::Graded(s) => s.profile_at(flux, xi)?,
        })
    }

    fn phi_at(&self, flux: &ExprFlux, st: &mut Station, psi: f64) -> Result<f64> {
        Ok(match self {
            Exact::Homogeneous(s) => st.phi_at(s, flux, psi)?,
            Exact::Graded(s) => st.phi_at(s, flux, psi)?,
        })
    }

    fn average(
        &self,
        flux: &ExprFlux,
        st: &mut Station,
        v: Option<&VelocityProfile>,
        a: f64,
        b: f64,
    ) -> Result<f64> {
        Ok(match (self, v) {
            (Exact::Homogeneous(s), None) => st.average_psi(s, flux, a, b)?,
            (Exact::Graded(s), None) => st.average_psi(s, flux, a, b)?,
            (Exact::Homogeneous(s), Some(v)) => st.average_z(s, flux, v, a, b)?,
            (Exact::Graded(s), Some(v)) => st.average_z(s, flux, v, a, b)?,
        })
    }
}

fn describe(q: Quantity) -> String {
    match q {
        Quantity::PointXi(c) => format!("{c}.xi"),
        Quantity::PointPsi(c) => format!("{c}.psi"),
        Quantity::XiF => "xi_f".into(),
        Quantity::PhiF => "phi_f".into(),
        Quantity::PhiE => "phi_e".into(),
        Quantity::PhiH => "phi_h".into(),
    }
}

impl Problem {
    /// A problem; `velocity` is needed for physical data.
    pub fn new(
        family: FluxFamily,
        inflow: InflowKind,
        velocity: Option<VelocityProfile>,
        model: ModelKind,
    ) -> Self {
        Problem {
            family,
            inflow,
            velocity,
            model,
            point_half_width: crate::average::POINT_HALF_WIDTH,
            fv_steps: Cell::new(0),
            members: RefCell::new(Vec::new()),
        }
    }

    /// The same problem with another forward model (an empty cache, its own FV step).
    pub fn with_model(&self, model: ModelKind) -> Problem {
        let mut p = Problem::new(
            self.family.clone(),
            self.inflow.clone(),
            self.velocity.clone(),
            model,
        );
        p.point_half_width = self.point_half_width;
        p
    }

    /// The family member with the family parameters in `values`.
    pub fn flux(&self, values: &BTreeMap<String, f64>) -> Result<ExprFlux> {
        Ok(self.member(values)?.flux.clone())
    }

    /// The family member with the family parameters in `values`, with its analysis, from
    /// the cache of the last [`MEMBER_CACHE`] members (compared bit for bit).
    pub fn member(&self, values: &BTreeMap<String, f64>) -> Result<Rc<Member>> {
        let settings: Vec<(String, f64)> = self
            .family
            .spec()
            .parameters
            .keys()
            .filter_map(|k| values.get(k).map(|v| (k.clone(), *v)))
            .collect();
        let same = |m: &Member| {
            m.settings.len() == settings.len()
                && m.settings
                    .iter()
                    .zip(&settings)
                    .all(|(a, b)| a.0 == b.0 && a.1.to_bits() == b.1.to_bits())
        };
        let mut cache = self.members.borrow_mut();
        if let Some(i) = cache.iter().position(|m| same(m)) {
            let m = cache.remove(i);
            cache.insert(0, m.clone());
            return Ok(m);
        }
        let flux = self.family.instantiate(&settings)?;
        let analysis = analyse(&flux);
        let m = Rc::new(Member {
            settings,
            flux,
            analysis,
        });
        cache.insert(0, m.clone());
        cache.truncate(MEMBER_CACHE);
        Ok(m)
    }

    fn get(values: &BTreeMap<String, f64>, name: &str) -> Result<f64> {
        values
            .get(name)
            .copied()
            .ok_or_else(|| Error::Setup(format!("no value for `{name}`")))
    }

    /// The exact solution at these parameter values.
    pub fn exact(&self, flux: &ExprFlux, values: &BTreeMap<String, f64>) -> Result<Exact> {
        self.exact_with(flux, &analyse(flux)?, values)
    }

    /// The exact solution at these parameter values, with the flux's analysis.
    fn exact_with(
        &self,
        flux: &ExprFlux,
        a: &FluxAnalysis,
        values: &BTreeMap<String, f64>,
    ) -> Result<Exact> {
        let sr = Self::get(values, "sr")?;
        Ok(match &self.inflow {
            InflowKind::Homogeneous => {
                let phi0 = Self::get(values, "phi0")?;
                Exact::Homogeneous(solve_homogeneous(flux, a, phi0, sr)?)
            }
            InflowKind::Graded => {
                let psi_a = Self::get(values, "psi_a")?;
                Exact::Graded(solve_graded(flux, a, psi_a, sr)?)
            }
            InflowKind::Given(g) => {
                return Err(Error::ExactGivenInflow {
                    source_name: g.source.clone(),
                })
            }
        })
    }

    /// What a datum is compared with: the model's value at a depth (a point datum with no
    /// window), or its average over a depth interval (a bin, or a point's window), widened
    /// by `widen` on each side and clipped to [0, 1].
    fn window(&self, s: Sample, widen: f64) -> Window {
        let (a, b) = match s {
            Sample::Point(c) if self.point_half_width == 0.0 && widen == 0.0 => {
                return Window::At(c);
            }
            Sample::Point(c) => point_window(c, self.point_half_width),
            Sample::Bin { lo, hi } => (lo, hi),
        };
        let (a, b) = ((a - widen).max(0.0), (b + widen).min(1.0));
        if b > a {
            Window::Over(a, b)
        } else {
            // A window clipped to nothing at an end of the depth: the value there.
            Window::At(a)
        }
    }

    /// Whether the forward model solves the inflow: the exact model solves the homogeneous
    /// and graded inflows only ([`Error::ExactGivenInflow`] for a given profile).
    pub fn check_model(&self) -> Result<()> {
        match (&self.inflow, self.model) {
            (InflowKind::Given(g), ModelKind::Exact) => Err(Error::ExactGivenInflow {
                source_name: g.source.clone(),
            }),
            _ => Ok(()),
        }
    }

    /// Whether the model can read `data` at all: physical columns need a velocity profile,
    /// and observables (key points of the exact solution) need the exact model.
    pub(crate) fn check_data(&self, data: &Data) -> Result<()> {
        self.check_model()?;
        if matches!(data, Data::Observables(_)) && self.model != ModelKind::Exact {
            return Err(Error::ProfilesOnly {
                model: self.model.name(),
            });
        }
        if let Data::Profiles(p) = data {
            if p.physical && self.velocity.is_none() {
                return Err(Error::NeedsVelocity {
                    what: crate::error::VelocityNeed::PhysicalData {
                        file: p.file.clone(),
                    },
                });
            }
        }
        Ok(())
    }

    /// The model's value for every datum.
    pub fn predict(&self, values: &BTreeMap<String, f64>, data: &Data) -> Result<Prediction> {
        self.predict_widened(values, data, 0.0)
    }

    /// The model's value for every datum, averaged over each datum's window widened by
    /// `widen` on both sides (a smoother objective for the fit's first stage).
    ///
    /// For the exact model on profiles in mapped coordinates the prediction also carries
    /// the derivative of each value with respect to S_r, in closed form. The non-diffuse
    /// equation (2.18) in mapped coordinates, d phi/d xi - d(S_r F(phi))/d psi = 0 (its
    /// characteristics psi = psi_c - S_r F'(phi)(xi - xi_c), (6.2), run downward for
    /// F' > 0), depends on S_r and xi only through S_r xi, so
    /// phi(xi, psi; S_r) = Phi(S_r xi, psi) and
    /// d phi/d S_r = (xi / S_r) d phi/d xi = xi dF(phi)/d psi. Integrated over a window
    /// [a, b] (the integral form of the conservation law, which holds across shocks):
    /// d/dS_r of the average is xi [F(phi(b)) - F(phi(a))] / (b - a), with phi at the two
    /// ends only, which the average has already found. It is exact wherever no shock sits
    /// on a window end, which is where the average is differentiable at all.
    pub fn predict_widened(
        &self,
        values: &BTreeMap<String, f64>,
        data: &Data,
        widen: f64,
    ) -> Result<Prediction> {
        self.check_data(data)?;
        let m = self.member(values)?;
        let analysis = m.analysis.as_ref().map_err(Clone::clone)?;
        match self.model {
            ModelKind::Exact => self.predict_exact(&m.flux, analysis, values, data, widen),
            ModelKind::Fv { cells } => {
                self.predict_fv(&m.flux, analysis, values, data, cells, widen)
            }
            ModelKind::Track { delta } => {
                self.predict_track(&m.flux, analysis, values, data, delta, widen)
            }
        }
    }

    fn predict_exact(
        &self,
        flux: &ExprFlux,
        analysis: &FluxAnalysis,
        values: &BTreeMap<String, f64>,
        data: &Data,
        widen: f64,
    ) -> Result<Prediction> {
        let sol = self.exact_with(flux, analysis, values)?;
        let regime = Some(sol.regime().to_string());
        let mut sr_derivative = None;
        let out = match data {
            Data::Observables(o) => o
                .rows
                .iter()
                .map(|r| {
                    let get = |q: Quantity| {
                        sol.quantity(q).ok_or_else(|| {
                            Error::Failed(format!(
                                "the {} solution has no {} (regime {})",
                                match sol {
                                    Exact::Homogeneous(_) => "homogeneous",
                                    Exact::Graded(_) => "graded",
                                },
                                describe(q),
                                sol.regime()
                            ))
                        })
                    };
                    let v = match r.observable {
                        Observable::Single(q) => get(q)?,
                        Observable::Ratio(a, b) => get(a)? / get(b)?,
                    };
                    if v.is_finite() {
                        Ok(v)
                    } else {
                        Err(Error::Failed(format!("{} is not finite here", r.name)))
                    }
                })
                .collect::<Result<Vec<f64>>>()?,
            Data::Profiles(p) => {
                let v = if p.physical {
                    self.velocity.as_ref()
                } else {
                    None
                };
                let mut station: Option<Station> = None;
                let mut point_values = false;
                let mut out = Vec::with_capacity(p.rows.len());
                let mut d_sr = Vec::with_capacity(if v.is_none() { p.rows.len() } else { 0 });
                for r in &p.rows {
                    let same = station
                        .as_ref()
                        .is_some_and(|c| c.profile().xi.to_bits() == r.xi.to_bits());
                    if !same {
                        station = Some(Station::new(sol.profile(flux, r.xi)?));
                    }
                    let st = station.as_mut().expect("set above");
                    match self.window(r.sample, widen) {
                        Window::Over(a, b) => {
                            out.push(sol.average(flux, st, v, a, b)?);
                            if v.is_none() {
                                let fa = flux.f(sol.phi_at(flux, st, a)?);
                                let fb = flux.f(sol.phi_at(flux, st, b)?);
                                d_sr.push(r.xi * (fb - fa) / (b - a));
                            }
                        }
                        Window::At(c) => {
                            // A point value (its S_r derivative is left to differences).
                            let psi = match v {
                                Some(v) => v.psi(c),
                                None => c,
                            };
                            out.push(sol.phi_at(flux, st, psi)?);
                            point_values = true;
                        }
                    }
                }
                if v.is_none() && !point_values {
                    sr_derivative = Some(d_sr);
                }
                out
            }
        };
        Ok(Prediction {
            values: out,
            regime,
            d_sr: sr_derivative,
        })
    }

    fn predict_fv(
        &self,
        flux: &ExprFlux,
        analysis: &FluxAnalysis,
        values: &BTreeMap<String, f64>,
        data: &Data,
        cells: usize,
        widen: f64,
    ) -> Result<Prediction> {
        let Data::Profiles(p) = data else {
            return Err(Error::ProfilesOnly { model: "fv" });
        };
        let sr = Self::get(values, "sr")?;
        let dr = Self::get(values, "dr")?;
        let inflow = self.inflow.profile(values)?;
        let grid = match &self.velocity {
            Some(v) => Grid::physical(cells, |z| v.psi(z))?,
            None => Grid::uniform(cells)?,
        };
        let god = Godunov::new(flux, analysis, sr)?;
        // Second order: the stable step is half the first-order limit.
        let limit = 0.5 * grid.min_width() / god.max_speed();
        let mut stations: Vec<f64> = p.rows.iter().map(|r| r.xi).collect();
        stations.sort_by(f64::total_cmp);
        stations.dedup();
        let xi_end = *stations
            .last()
            .ok_or_else(|| Error::Setup("no data".into()))?;
        let mut steps = self.fv_steps.get();
        if steps == 0 {
            steps = ((xi_end / (FV_CFL_START * limit)).ceil() as usize).max(1);
            self.fv_steps.set(steps);
        }
        // Where the fixed step would exceed FV_CFL_MAX (a much larger S_r than at the
        // first evaluation), each step is split into equal substeps: the model changes
        // only there, never elsewhere.
        let dxi = xi_end / steps as f64;
        let split = (dxi / (FV_CFL_MAX * limit)).ceil().max(1.0);
        if split > FV_MAX_SPLIT as f64 {
            return Err(Error::Failed(format!(
                "S_r = {sr}: the FV step fixed at the first evaluation would need {split} \
                 substeps (at most {FV_MAX_SPLIT})"
            )));
        }
        let cfl = dxi / split / limit;
        let cfg = Config::new(sr)
            .order(Order::Second)
            .diffusivity(Diffusivity::constant(dr)?)
            .cfl(cfl.min(1.0));
        let mut solver = Solver::new(flux, grid, &inflow, cfg)?;
        let mut profiles = Vec::with_capacity(stations.len());
        for &s in &stations {
            solver.advance_to(s, &mut |_| {})?;
            profiles.push(solver.phi().to_vec());
        }
        let edges = if p.physical {
            solver.grid().z_edges()
        } else {
            solver.grid().psi_edges()
        };
        let out = p
            .rows
            .iter()
            .map(|r| {
                let k = stations.partition_point(|&s| s < r.xi);
                match self.window(r.sample, widen) {
                    Window::Over(a, b) => average_cells(edges, &profiles[k], a, b),
                    Window::At(c) => interpolate_cells(edges, &profiles[k], c),
                }
            })
            .collect();
        // The regime of the non-diffuse solution at the same parameters, for orientation.
        let regime = self
            .exact_with(flux, analysis, values)
            .ok()
            .map(|e| e.regime().to_string());
        Ok(Prediction {
            values: out,
            regime,
            d_sr: None,
        })
    }

    fn predict_track(
        &self,
        flux: &ExprFlux,
        analysis: &FluxAnalysis,
        values: &BTreeMap<String, f64>,
        data: &Data,
        delta: f64,
        widen: f64,
    ) -> Result<Prediction> {
        let Data::Profiles(p) = data else {
            return Err(Error::ProfilesOnly { model: "track" });
        };
        if delta < TRACK_MIN_DELTA {
            return Err(Error::OutOfRange {
                field: "delta",
                value: delta,
                range: TRACK_DELTA_RANGE,
                reason: TRACK_DELTA_REASON,
            });
        }
        let sr = Self::get(values, "sr")?;
        let inflow = self.inflow.profile(values)?;
        let xi_end = p
            .rows
            .iter()
            .map(|r| r.xi)
            .fold(f64::NEG_INFINITY, f64::max);
        if !xi_end.is_finite() {
            return Err(Error::Setup("no data".into()));
        }
        let sol = segflux_track::solve(flux, sr, &inflow, delta, xi_end)?;
        let v = if p.physical {
            self.velocity.as_ref()
        } else {
            None
        };
        let mut out = Vec::with_capacity(p.rows.len());
        let mut d_sr = Vec::with_capacity(p.rows.len());
        let mut point_values = false;
        let mut station: Option<(f64, Vec<f64>, Vec<f64>)> = None;
        for r in &p.rows {
            if station
                .as_ref()
                .is_none_or(|s| s.0.to_bits() != r.xi.to_bits())
            {
                // Edges and values of the piecewise-constant profile, edges in the data's
                // depth coordinate (z through the velocity profile: still piecewise
                // constant).
                let pieces = sol.profile_at(r.xi)?;
                let mut edges = Vec::with_capacity(pieces.len() + 1);
                edges.push(0.0);
                for q in &pieces {
                    edges.push(match v {
                        Some(v) => v.z(q.psi_hi)?,
                        None => q.psi_hi,
                    });
                }
                let phis = pieces.iter().map(|q| q.phi).collect();
                station = Some((r.xi, edges, phis));
            }
            let (_, edges, phis) = station.as_ref().expect("set above");
            let at = |y: f64| phis[edges.partition_point(|&e| e < y).clamp(1, phis.len()) - 1];
            match self.window(r.sample, widen) {
                Window::Over(a, b) => {
                    out.push(average_cells(edges, phis, a, b));
                    // The S_r derivative of the average, as for the exact model (the
                    // tracked solution for F_delta depends on S_r xi only, and its states
                    // are nodes, where F_delta = F): xi [F(phi(b)) - F(phi(a))] / (b - a).
                    d_sr.push(r.xi * (flux.f(at(b)) - flux.f(at(a))) / (b - a));
                }
                Window::At(c) => {
                    out.push(track_point_value(edges, phis, c, delta));
                    point_values = true;
                }
            }
        }
        let regime = self
            .exact_with(flux, analysis, values)
            .ok()
            .map(|e| e.regime().to_string());
        Ok(Prediction {
            values: out,
            regime,
            // Point values have no closed form (their column is a difference).
            d_sr: (v.is_none() && !point_values).then_some(d_sr),
        })
    }
}

/// Adjacent pieces of a tracked profile whose states differ by at most this many node
/// spacings are two stairs of one fan of F_delta (its states are consecutive nodes), not a
/// shock: a hair above one absorbs the rounding of the node values.
const STAIR_NODES: f64 = 1.000_001;

/// The track model's value at depth `c` of the piecewise-constant profile `values` on
/// `edges` (nodes of spacing `delta`). A centred fan of F_delta is a staircase of states
/// one node apart, whose value at a point errs by up to half a stair from the fan of F
/// and does not change with the parameters until a stair edge passes the point (a zero
/// derivative, then a step); through the stairs' midpoints it is linear, which errs by
/// O(stair^2) and moves with the parameters. Larger jumps are shocks and stay jumps.
pub fn track_point_value(edges: &[f64], values: &[f64], c: f64, delta: f64) -> f64 {
    let n = values.len();
    let i = edges.partition_point(|&e| e < c).clamp(1, n) - 1;
    let mid = |k: usize| 0.5 * (edges[k] + edges[k + 1]);
    let stair = |a: usize, b: usize| (values[a] - values[b]).abs() <= STAIR_NODES * delta;
    let (k, l) = if c < mid(i) {
        if i == 0 || !stair(i - 1, i) {
            return values[i];
        }
        (i - 1, i)
    } else {
        if i + 1 >= n || !stair(i, i + 1) {
            return values[i];
        }
        (i, i + 1)
    };
    let t = ((c - mid(k)) / (mid(l) - mid(k))).clamp(0.0, 1.0);
    values[k] + t * (values[l] - values[k])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{values, Layout};

    /// Stairs one node apart are interpolated through their midpoints; a shock is not.
    #[test]
    fn track_point_values() {
        let delta = 0.25;
        let edges = [0.0, 0.2, 0.4, 0.6, 1.0];
        let phis = [0.0, 0.25, 0.5, 1.0];
        // Midpoints 0.1, 0.3, 0.5, 0.8; 0.5 -> 1.0 is a shock.
        assert!((track_point_value(&edges, &phis, 0.2, delta) - 0.125).abs() < 1e-15);
        assert!((track_point_value(&edges, &phis, 0.05, delta)).abs() < 1e-15);
        assert!((track_point_value(&edges, &phis, 0.45, delta) - 0.4375).abs() < 1e-15);
        assert!((track_point_value(&edges, &phis, 0.55, delta) - 0.5).abs() < 1e-15);
        assert!((track_point_value(&edges, &phis, 0.7, delta) - 1.0).abs() < 1e-15);
    }

    /// Central differences with step [`STEP`] err by ~STEP^2 |m'''| (~1e-10 here) plus
    /// ~1e-12/STEP of rounding (~1e-7); 1e-6 leaves room for both and would still catch a
    /// wrong sign, a missing factor xi or S_r, or a wrong window end.
    const DIFFERENCE_TOL: f64 = 1e-6;
    const STEP: f64 = 1e-5;

    /// The closed-form d(average)/dS_r against central differences of the model itself,
    /// for point windows and bins, in every graded regime and the homogeneous problem; point
    /// values (no window) have none (their S_r column is a difference).
    #[test]
    fn sr_derivative_matches_differences() {
        let mut checked = 0;
        for (inflow, gamma, x) in [
            (InflowKind::Graded, 0.35, 0.5),
            (InflowKind::Graded, 0.65, 0.5),
            (InflowKind::Graded, 0.9, 0.3),
            (InflowKind::Homogeneous, 0.9, 0.5),
        ] {
            let mut problem = Problem::new(
                FluxFamily::load("cubic").unwrap(),
                inflow.clone(),
                None,
                ModelKind::Exact,
            );
            // Point data with a window of +-0.005 (a probe of finite size) are averages too.
            problem.point_half_width = 0.005;
            for points in [true, false] {
                let layout = Layout {
                    stations: vec![0.3, 0.8, 1.6],
                    bins: 23,
                    points,
                    sigma: 0.02,
                };
                let data = layout.skeleton();
                let sr = 0.5;
                let at = |s: f64| {
                    let v = values(&[
                        ("gamma", gamma),
                        ("sr", s),
                        ("dr", 0.0),
                        (inflow.parameter().unwrap(), x),
                    ]);
                    problem.predict(&v, &data).unwrap()
                };
                let d = at(sr).d_sr.expect("closed form for mapped profiles");
                let (up, down) = (at(sr + STEP).values, at(sr - STEP).values);
                for i in 0..d.len() {
                    let fd = (up[i] - down[i]) / (2.0 * STEP);
                    assert!(
                        (d[i] - fd).abs() < DIFFERENCE_TOL * (1.0 + fd.abs()),
                        "{inflow:?} gamma {gamma} datum {i}: {} vs {fd}",
                        d[i]
                    );
                    checked += usize::from(fd.abs() > 1e-3);
                }
            }
        }
        assert!(checked > 50, "only {checked} data see S_r");
        let problem = Problem::new(
            FluxFamily::load("cubic").unwrap(),
            InflowKind::Graded,
            None,
            ModelKind::Exact,
        );
        let layout = Layout {
            stations: vec![0.3, 0.8],
            bins: 10,
            points: true,
            sigma: 0.02,
        };
        let v = values(&[("gamma", 0.9), ("sr", 0.5), ("dr", 0.0), ("psi_a", 0.5)]);
        assert!(problem
            .predict(&v, &layout.skeleton())
            .unwrap()
            .d_sr
            .is_none());
    }
}
