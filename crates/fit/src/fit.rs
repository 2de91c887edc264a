//! The fit: weighted least squares over the free parameters, from several starts, with
//! standard errors, correlations, profile-likelihood intervals, information criteria and
//! identifiability warnings.
//!
//! The objective is chi^2 = sum_i ((m_i(p) - d_i) / sigma_i)^2 over the data d_i with
//! model values m_i ([`crate::model`]). Without sigmas in the data every sigma_i is 1 and
//! the noise level is estimated from the fit, s^2 = chi^2 / dof; errors and intervals are
//! then scaled by s^2 (the usual practice when the measurement error is unknown).
//!
//! **Coordinates.** The optimiser works in internal coordinates of order one: a parameter
//! with finite bounds [lo, hi] (the RON range of a family parameter, (0, 1) for psi_a and
//! phi0) as u = (p - lo)/(hi - lo); `sr` and `dr`, in (0, inf), as u = ln p; a family
//! parameter with an open side as p itself over max(|default|, 1).
//!
//! **Search.** The regime changes of the exact solutions (figure 11) make the objective
//! piecewise smooth, with flat valleys where the data cannot tell parameters apart (three
//! shocks of a homogeneous inflow depend on S_r F(phi0) only) and, for point data and
//! bins, a kink or a step wherever a shock crosses a datum or a bin edge; one local
//! descent stops in the wrong piece. The search has three parts:
//! - a global stage: the given values and `GLOBAL_BASE + GLOBAL_PER_FREE * k` points of a
//!   Halton sequence over the parameter box (the bounds, or a decade either way of the
//!   given S_r, D_r), each evaluated on the data's own objective and, for profiles, on the
//!   coarsened data of [`crate::path`] (wide bins compared with the model's averages over
//!   the same bins, smooth where the data's objective is rugged);
//! - descents: Levenberg-Marquardt ([`crate::lm`]) on the data's own objective from the
//!   given values, from the [`GLOBAL_DESCENTS`] best minima of the sample on it, and from
//!   the [`SMOOTHED_DESCENTS`] best on the coarsened data after descents through its levels
//!   (coarsest first);
//! - a polish: descents from the best minimum kicked along the principal axes of its
//!   Jacobian ([`KICK`]), repeated while they find a lower one.
//!
//! The coarsened data only guide the path: they never judge (wide windows on the thin
//! layers of the pinched structure prefer a wrong one). Every evaluation of the data's own
//! objective is recorded, and the result is never worse than the lowest of them
//! ([`Fit::run`]). With the FV model the coarsened data are marched on a coarse grid
//! ([`FV_COARSE_CELLS`]).
//!
//! **Uncertainty.** With J the Jacobian of the weighted residuals at the optimum (in the
//! parameters themselves), the covariance is (J^T J)^-1 = V S^-2 V^T from the SVD of J,
//! times s^2 when sigma is estimated; standard errors are the square roots of its
//! diagonal, correlations its normalised entries. (Point values step where a shock passes
//! a datum: a difference across such a step is no derivative, and the Jacobian takes the
//! side without it, [`crate::lm::jacobian_model`].) The 95 % interval of each parameter is
//! the profile-likelihood interval {p_k : min over the others of chi^2 <= chi^2_min + Delta}
//! with Delta = 3.841 (the 95 % point of chi^2 with one degree of freedom; times s^2 when
//! sigma is estimated), found by re-minimising over the other free parameters at trial
//! values p_k scanned outward from the optimum in steps of half a standard error
//! ([`SCAN_STEP`]) until well past the threshold, then refined (`Fit::profile_end`). An end
//! is open ([`IntervalEnd`]) where the profile stays within the threshold to the end of the
//! range, across a flat valley, or to where the model fails; the JSON shows it as `null`
//! and a warning says which. Intervals are computed for up to [`MAX_PROFILED`] free
//! parameters.
//!
//! **Model choice.** AIC = chi^2 + 2k and BIC = chi^2 + k ln n for known sigma (minus twice
//! the Gaussian log-likelihood up to a constant common to all models fitted to the same
//! data); with sigma estimated, n ln(chi^2/n) + 2k and n ln(chi^2/n) + k ln n (undefined,
//! None, when n <= k).

use std::cell::{Cell, RefCell};
use std::collections::BTreeMap;

use faer::Mat;

use crate::data::Data;
use crate::error::{Error, Result};
use crate::lm::{jacobian_model, minimise_model, svd, Evaluation, Stop};
use crate::model::{ModelKind, Problem, PROBLEM_PARAMETERS};
use crate::path::{coarsen, Coarse, PATH_SPANS};

/// Points of the global stage for k free parameters: `GLOBAL_BASE + GLOBAL_PER_FREE * k`
/// (48 for two), a Halton set over the parameter box. Each point costs one evaluation of
/// the data's objective and one of the smoothed one, together about a quarter of one
/// descent's evaluations per point set of this size; the count grows linearly with k,
/// because the descents, not the sampling, have to resolve each basin.
pub const GLOBAL_BASE: usize = 16;
/// See [`GLOBAL_BASE`].
pub const GLOBAL_PER_FREE: usize = 16;
/// Half-width of the global box in a log coordinate (`sr`, `dr`) around the given value:
/// ln 10, a decade either way, covers a starting guess wrong by an order of magnitude.
const GLOBAL_LOG_HALF: f64 = std::f64::consts::LN_10;
/// Half-width of the global box of a family parameter with an open side, in its scale
/// (max(|default|, 1)): the order of the default either way.
const GLOBAL_OPEN_HALF: f64 = 1.0;
/// Levenberg-Marquardt descents on the data's own objective from the best points of the
/// global stage (besides the one from the given values).
pub const GLOBAL_DESCENTS: usize = 3;
/// Descents through the smoothed objective (a coarse descent there, then a fine one)
/// from its best points of the global stage.
pub const SMOOTHED_DESCENTS: usize = 2;
/// Points chosen for descents are at least this many spacings of the global set
/// (N^(-1/k) of the box in each coordinate, Chebyshev distance) from each other: the best
/// points crowd into the deepest basin, and two neighbours there would descend to the
/// same minimum, while a point two spacings away lies in another cell of the sampling and
/// may lie in another basin.
const SPREAD: f64 = 1.0;
/// Iterations of one Levenberg-Marquardt run.
const LM_MAX_ITER: usize = 100;
/// The FV model's first stage (the starts and the coarse descents) marches on this many
/// cells when the fit's own grid is finer. A march costs cells x steps, and the stable
/// step is proportional to the cell width, so 50 cells cost 1/64 of 400. The first stage
/// only has to find the basin: the second-order scheme's error at 50 cells (a numerical
/// diffusion of order 1e-3 on these profiles, below the D_r of any measured avalanche) moves
/// the coarse optimum a little, and the fine stage descends from there on the fit's grid.
pub const FV_COARSE_CELLS: usize = 50;
/// Iterations of a coarse-stage run: it only has to land in the right basin.
const COARSE_MAX_ITER: usize = 50;
/// A coarse-stage run stops when a step lowers the smoothed cost by less than this
/// fraction. The smoothed optimum is not the answer (the fine stage descends from it with
/// the data's own windows), so it need not be found to the fine stage's 1e-12: 1e-3 of the
/// cost is a step of about 3 % of a standard error near a quadratic minimum, far inside the
/// basin the fine stage needs.
const COARSE_COST_TOL: f64 = 1e-6;
/// Iterations of each re-minimisation along a profile: it starts from the optimum at a
/// neighbouring profile point, half a standard error away, and converges in a few; on
/// point values a descent that has not converged in 20 is crawling along a step, which
/// the profile's scan of the others handles instead.
const PROFILE_MAX_ITER: usize = 20;
/// Profile-likelihood intervals for at most this many free parameters.
pub const MAX_PROFILED: usize = 3;
/// The 95 % point of the chi^2 distribution with one degree of freedom.
pub const CHI2_1_95: f64 = 3.841_458_820_694_124;
/// Margin kept from an open bound (psi_a, phi0 in (0, 1)): the solvers reject the ends.
const OPEN_MARGIN: f64 = 1e-6;
/// Range of ln p for the (0, inf) parameters sr and dr: 1e-8 to 1e8 is beyond any physical
/// segregation or diffusion number, and keeps the march and the solutions finite.
const LOG_RANGE: (f64, f64) = (-18.420_680_743_952_367, 18.420_680_743_952_367);
/// A Jacobian whose smallest singular value is below this fraction of the largest is
/// near-singular: 1e-6 means a parameter combination 10^6 times less determined than the
/// best one, which in double precision with difference Jacobians (~1e-8 relative error)
/// is still resolved, but whose standard error is no longer meaningful.
const SINGULAR_RATIO: f64 = 1e-6;
/// Interval ends are found to this fraction of the standard error (in internal
/// coordinates): far below the interval's own statistical uncertainty (a 95 % end is
/// itself uncertain by ~1/sqrt(2n) of its distance from the estimate, a few per cent for
/// the tens of data of a profile set), and reached in ~10 bisections of a step.
const INTERVAL_TOL: f64 = 1e-3;
/// Steps of the profile scan, in standard errors: a quadratic profile crosses the 95 %
/// threshold at 1.96, the fourth step, and half a standard error is finer than the
/// plateaus of a rugged profile (a shock between two data) that the scan must not jump.
pub const SCAN_STEP: f64 = 0.5;
/// The scan step (internal coordinates) where the standard error is unknown (a singular
/// Jacobian): a hundredth of an order-one coordinate.
const SCAN_STEP_UNKNOWN: f64 = 0.01;
/// The scan goes on this many steps (two standard errors) past the last point inside the
/// threshold: a rugged profile that steps out when a shock crosses a datum and back in
/// when it crosses the next comes back within a step or two; one that comes back further
/// out is another minimum, which has its own warning.
pub const SCAN_PAST: usize = 4;
/// ... or until the profile exceeds this many thresholds (4 x 3.84 = 15.4, a p-value of
/// 1e-4 with one degree of freedom): beyond, a return within the threshold is not a
/// plateau of the same minimum.
pub const PROFILE_FAR: f64 = 4.0;
/// After this many steps (six standard errors; a quadratic profile would be at 36 there)
/// still inside the threshold, the profile is flat and the steps double.
pub const SCAN_FINE: usize = 12;
/// Steps of the scan in all: with doubling after [`SCAN_FINE`], 2^48 steps reach any
/// bound of an order-one coordinate and the log range of sr and dr.
const SCAN_MAX: usize = 60;
/// A profile point outside the threshold is tried again from the others scanned about
/// its start in steps of this many standard errors (of each other parameter), up to
/// [`OTHERS_SCAN`] steps either way: a descent on point data or bins cannot cross the step
/// a shock crossing a datum makes in the cost, and the profile's minimum over the others
/// often lies just across one (the others' plateau moves with the parameter profiled).
const OTHERS_STEP: f64 = 0.25;
/// See [`OTHERS_STEP`]: 8 steps reach two standard errors either way, where the
/// others' optimum moves with the parameter profiled across one scan step of half a
/// standard error even when the two are correlated at 0.99 (the others move by at most
/// 0.5 / sqrt(1 - 0.99^2) = 3.5 of their conditional standard errors, less than 2 of
/// their marginal ones).
const OTHERS_SCAN: usize = 8;
/// Above this many thresholds at the outer end of the bracket, the end is found by
/// bisection: a quadratic profile one step (half a standard error) past its crossing at
/// 1.96 is at 2.46^2 / 1.96^2 = 1.6 thresholds, so 2 marks a steeper rise, a step.
const STEP_LIKE: f64 = 2.0;
/// Iterations of the end's regula falsi: from a bracket of one step, INTERVAL_TOL needs
/// ~13 bisections, and regula falsi on sqrt(g) converges in a few.
const REFINE_MAX: usize = 60;
/// Coarse minima closer than this in every internal coordinate are the same, and need one
/// fine descent. The coarse runs stop at [`COARSE_COST_TOL`], a few per cent of a standard
/// error short of the smoothed optimum, so runs into one basin end up to that far apart;
/// 1e-3 of an order-one range is more than that for any parameter the data determine to
/// better than a few per cent of its range, and far less than the distance between the
/// regimes' distinct minima. (Runs that end further apart in one basin only cost a second
/// fine descent to the same minimum.)
const SAME_MINIMUM: f64 = 1e-3;
/// The result may be higher than the lowest point the fit evaluated by at most this, in
/// units of s^2 (1 for given sigmas): a minimum 1e-3 s^2 too high moves the ends of the
/// profile-likelihood intervals (where the profile rises by 3.84 s^2 with slope
/// 2 x 1.96 s^2 per standard error) by 1e-3 / 3.9 = 3e-4 standard errors, far inside
/// every reported uncertainty, while a point lower by more is a better answer the fit
/// must return. (The rugged objective of point data, kinked at every datum a shock
/// crosses, offers chains of ever so slightly lower points along a kink; chasing each
/// 1e-6 would restart the search without end.)
const BETTER_TOL: f64 = 1e-3;
/// ... and at least this fraction of the cost: the rounding of a sum of squares of model
/// values accurate to ~1e-10 (the window averages) is far below it, so noise-free data
/// (s^2 ~ 1e-25 when sigma is estimated) do not restart the search on rounding alone.
const BETTER_REL: f64 = 1e-9;
/// Restarts when a point lower than the minimum turns up after the descents (in a
/// profile, or where a descent failed). Each restart descends from the lower point and
/// makes the statistics again; one is the rule (a profile that crossed into a lower
/// basin, or on the rugged objective of point data a neighbouring plateau), six bound the
/// work of a pathological objective (a report stops at the first lower point its
/// profiles find, so a restart costs little more than its descent).
pub const MAX_RESTARTS: usize = 6;
/// The polish kicks the best minimum by these many standard errors either way along each
/// principal axis of its Jacobian: one standard error reaches the neighbouring pieces of
/// a kinked or stepped objective (a shock moved past the next bin edge or datum), where a
/// descent stops short of the lower minimum of the next piece, and stays in the basin the
/// global stage found. (Measured on 48 fits from far starts, point and binned data: with
/// kicks of 1, and with kicks of 0.5 and 2 together at a quarter more evaluations, 2 of
/// the 48 ended on a neighbouring plateau 0.8 above the fit from the truth.)
pub const KICK: [f64; 1] = [1.0];
/// ... but at most this fraction of the global box in any coordinate (a near-singular
/// direction has an unbounded standard error).
const KICK_MAX: f64 = 0.25;
/// Doublings of the search along the direction to a lower point (see `Fit::descend_along`):
/// 30 take a difference step of 1e-4 to 1e5, past any range.
const ALONG_DOUBLINGS: usize = 30;
/// The compass search (`Fit::compass`) starts with steps of 1e-2 of the order-one
/// internal coordinates, about the distance a restart's lower point lies from the
/// descent's minimum on a kink...
const COMPASS_START: f64 = 1e-2;
/// ... and ends at steps of 1e-6, where the cost changes by ~1e-12 of its value near a
/// smooth minimum, below every tolerance of the fit.
const COMPASS_END: f64 = 1e-6;
/// At most this many evaluations per compass search: 15 halvings of 2k directions with a
/// few doublings each, for k up to 3, with room to spare.
const COMPASS_MAX: usize = 600;
/// Rounds of kicks: another round only after a kick found a lower minimum.
const POLISH_ROUNDS: usize = 3;
/// Concentrations further than this many standard deviations outside [0, 1] get a
/// warning: noise on a pure layer (phi = 0 or 1) puts a datum 4 sigma out once in 31,000
/// (one-sided Gaussian tail), so a data set of thousands triggers it by chance rarely,
/// while a unit error or a wrong sigma trips it at once.
pub const OUTSIDE_SIGMAS: f64 = 4.0;
/// The discretisation error of the FV or track model is small when it moves every
/// parameter by at most this fraction of its standard error: a bias of 0.3 standard
/// errors lowers the coverage of a 95 % interval to 94 % (Phi(1.66) - Phi(-2.26)), one of
/// 0.5 to 92 %.
pub const DISCRETISATION_FRACTION: f64 = 0.3;
/// The order in the cell width assumed for the FV model's error in the fitted parameters:
/// the semi-shocks and fans' corners of these problems converge at 1/2 to 2/3 in L1
/// (Harten 1989; segflux-fv's refinement tests measure at least 0.65 at second order),
/// shocks at 1; the lowest errs on the side of warning (measured on the graded cubic at 40
/// cells: the estimate 0.94 times the bias against the exact model).
pub const FV_ORDER: f64 = 0.5;
/// The order in delta of the track model's error: O(delta) in L1 (Lucier 1986).
pub const TRACK_ORDER: f64 = 1.0;
/// The FV model's check runs at half the cells only from this many cells up (a coarser
/// march does not resolve a profile at all).
const DISCRETISATION_MIN_CELLS: usize = 10;
/// Two minima are distinct when some parameter differs by more than this many standard
/// errors.
const DISTINCT_MINIMA: f64 = 3.0;

/// How a parameter maps to internal coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Scale {
    /// u = (p - offset) / width.
    Affine {
        /// Offset.
        offset: f64,
        /// Width.
        width: f64,
    },
    /// u = ln p.
    Log,
}

/// A free parameter: name, bounds and scaling.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeParameter {
    /// Name (a family parameter, `sr`, `dr`, `psi_a` or `phi0`).
    pub name: String,
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
    /// Internal coordinate.
    pub scale: Scale,
}

impl FreeParameter {
    fn to_u(&self, p: f64) -> f64 {
        match self.scale {
            Scale::Affine { offset, width } => (p - offset) / width,
            Scale::Log => p.ln(),
        }
    }
    fn to_p(&self, u: f64) -> f64 {
        match self.scale {
            Scale::Affine { offset, width } => offset + width * u,
            Scale::Log => u.exp(),
        }
    }
    /// dp/du.
    fn dp_du(&self, u: f64) -> f64 {
        match self.scale {
            Scale::Affine { width, .. } => width,
            Scale::Log => u.exp(),
        }
    }
    fn u_bounds(&self) -> (f64, f64) {
        match self.scale {
            Scale::Affine { .. } => (self.to_u(self.lo), self.to_u(self.hi)),
            Scale::Log => LOG_RANGE,
        }
    }
}

/// The free parameter `name` of `problem`, with its bounds; `default` scales an unbounded
/// family parameter.
pub fn free_parameter(problem: &Problem, name: &str, default: f64) -> Result<FreeParameter> {
    let (lo, hi, scale) = match name {
        "sr" | "dr" => (0.0, f64::INFINITY, Scale::Log),
        "psi_a" | "phi0" => {
            match problem.inflow.parameter() {
                Some(p) if p == name => {}
                Some(p) => {
                    return Err(Error::InflowNotFree {
                        name: name.to_string(),
                        inflow: p,
                    })
                }
                None => {
                    return Err(Error::GivenInflowNotFree {
                        name: name.to_string(),
                    })
                }
            }
            (
                OPEN_MARGIN,
                1.0 - OPEN_MARGIN,
                Scale::Affine {
                    offset: 0.0,
                    width: 1.0,
                },
            )
        }
        _ => {
            let spec = problem.family.spec();
            let p = spec.parameters.get(name).ok_or_else(|| {
                let mut known: Vec<String> = spec.parameters.keys().cloned().collect();
                known.extend(["sr", "dr"].map(String::from));
                known.extend(problem.inflow.parameter().map(String::from));
                Error::Setup(format!(
                    "`{name}` is not a parameter of family `{}` nor of the problem (free names: {})",
                    spec.name,
                    known.join(", ")
                ))
            })?;
            let lo = p.min.unwrap_or(f64::NEG_INFINITY);
            let hi = p.max.unwrap_or(f64::INFINITY);
            let scale = if lo.is_finite() && hi.is_finite() {
                Scale::Affine {
                    offset: lo,
                    width: hi - lo,
                }
            } else {
                Scale::Affine {
                    offset: 0.0,
                    width: default.abs().max(1.0),
                }
            };
            (lo, hi, scale)
        }
    };
    Ok(FreeParameter {
        name: name.to_string(),
        lo,
        hi,
        scale,
    })
}

/// One fitted parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    /// Name.
    pub name: String,
    /// Best value.
    pub value: f64,
    /// Standard error from the Jacobian (None where it is not defined: a singular
    /// Jacobian, or sigma estimated with no degrees of freedom left).
    pub stderr: Option<f64>,
    /// 95 % profile-likelihood interval (None where not computed).
    pub interval: Option<Interval>,
}

/// One end of a profile-likelihood interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IntervalEnd {
    /// The profile likelihood crosses the threshold at this value.
    Closed(f64),
    /// The profile stays within the threshold up to the end of the parameter's range,
    /// this value (0 or infinity for sr, dr): the interval is open on this side.
    Bound(f64),
    /// The profile stays within the threshold as far as the scan went, to this value,
    /// rising by less than the threshold over many standard errors (a flat valley): open.
    Flat(f64),
    /// The model cannot be evaluated beyond this value, where the profile is still within
    /// the threshold: open.
    ModelFails(f64),
}

impl IntervalEnd {
    /// The value where the interval closes; None for an open end.
    pub fn closed(self) -> Option<f64> {
        match self {
            IntervalEnd::Closed(x) => Some(x),
            _ => None,
        }
    }
}

/// A 95 % profile-likelihood interval, each end closed or open.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// The lower end.
    pub lo: IntervalEnd,
    /// The upper end.
    pub hi: IntervalEnd,
}

impl Interval {
    /// The closed ends, None for an open one (the JSON's `[lo, null]`).
    pub fn ends(&self) -> (Option<f64>, Option<f64>) {
        (self.lo.closed(), self.hi.closed())
    }

    /// Whether `x` lies in the interval (an open end bounds nothing).
    pub fn contains(&self, x: f64) -> bool {
        let (lo, hi) = self.ends();
        lo.is_none_or(|l| l <= x) && hi.is_none_or(|h| x <= h)
    }
}

/// The outcome of a fit.
#[derive(Debug, Clone)]
pub struct FitResult {
    /// The free parameters, in the order asked.
    pub parameters: Vec<Estimate>,
    /// Every parameter value at the optimum (free and fixed).
    pub values: BTreeMap<String, f64>,
    /// Correlation matrix of the free parameters (None where the covariance is undefined).
    pub correlation: Option<Vec<Vec<f64>>>,
    /// chi^2 at the optimum.
    pub chi2: f64,
    /// Degrees of freedom: data minus free parameters.
    pub dof: i64,
    /// Whether the data gave sigmas.
    pub sigma_known: bool,
    /// Number of data.
    pub n: usize,
    /// AIC (None if undefined: sigma estimated from a perfect fit).
    pub aic: Option<f64>,
    /// BIC.
    pub bic: Option<f64>,
    /// Regime of the exact solution at the optimum.
    pub regime: Option<String>,
    /// Identifiability and quality warnings.
    pub warnings: Vec<String>,
    /// The model values at the optimum, one per datum.
    pub model: Vec<f64>,
    /// Starts evaluated and fine Levenberg-Marquardt descents made.
    pub starts: (usize, usize),
    /// Evaluations of the data's own objective (every start, descent step, difference and
    /// profile point), up to the report.
    pub evaluations: usize,
    /// For the FV and track models: the estimated discretisation error of each free
    /// parameter, from its change when the fit is repeated at half the resolution
    /// ([`DISCRETISATION_FRACTION`]); None for the exact model.
    pub discretisation: Option<Vec<f64>>,
}

impl FitResult {
    /// chi^2 / dof (None for dof <= 0).
    pub fn reduced_chi2(&self) -> Option<f64> {
        (self.dof > 0).then(|| self.chi2 / self.dof as f64)
    }
}

/// What to fit: the problem, the data, the starting (and fixed) values of every parameter,
/// and the names of the free ones.
pub struct Fit<'a> {
    problem: &'a Problem,
    data: &'a Data,
    values: BTreeMap<String, f64>,
    free: Vec<FreeParameter>,
    obs: Vec<f64>,
    sigma: Vec<f64>,
    sigma_known: bool,
    /// The first stage's problem where it differs from `problem` (the FV model on a
    /// coarser grid, [`FV_COARSE_CELLS`]).
    coarse: Option<Problem>,
    /// The first stage's coarsened data, coarsest first (profiles; [`crate::path`]).
    paths: Vec<Coarse>,
    /// Whether some datum is a point value (no window): the model, and so the objective,
    /// then steps wherever a shock crosses a datum, and the profile likelihood takes the
    /// extra care of [`OTHERS_STEP`].
    rugged: bool,
    /// Compute profile-likelihood intervals.
    pub intervals: bool,
    /// The lowest point of the data's own objective evaluated in this run.
    seen: RefCell<Option<Seen>>,
    /// Evaluations of the data's own objective in this run.
    evaluations: Cell<usize>,
}

/// What every profile of one report shares: the minimum, its chi^2, the threshold Delta
/// and the standard errors in internal coordinates.
struct Profiled<'m> {
    best: &'m crate::lm::Minimum,
    chi2: f64,
    delta: f64,
    se: &'m [Option<f64>],
}

/// A point of the data's own objective: its cost and internal coordinates.
#[derive(Debug, Clone)]
struct Seen {
    cost: f64,
    u: Vec<f64>,
}

impl<'a> Fit<'a> {
    /// Set up a fit. `values` must hold every family parameter, `sr`, `dr` and the inflow
    /// parameter; the free ones start from these values.
    pub fn new(
        problem: &'a Problem,
        data: &'a Data,
        values: BTreeMap<String, f64>,
        free: &[String],
    ) -> Result<Fit<'a>> {
        if data.is_empty() {
            return Err(Error::Setup("no data".into()));
        }
        // Data the model cannot read at all (physical columns without a velocity profile)
        // are a set-up error, not a model that fails at every start.
        problem.check_data(data)?;
        let mut params = Vec::new();
        for name in free {
            if params.iter().any(|p: &FreeParameter| &p.name == name) {
                return Err(Error::ListedTwice { name: name.clone() });
            }
            // The name first (a clear message for a misspelt parameter), then its start.
            free_parameter(problem, name, 1.0)?;
            let v = values
                .get(name)
                .copied()
                .ok_or_else(|| Error::Setup(format!("no starting value for `{name}`")))?;
            let p = free_parameter(problem, name, v)?;
            let inside = match p.scale {
                Scale::Log => v > 0.0 && v.is_finite(),
                Scale::Affine { .. } => (p.lo..=p.hi).contains(&v),
            };
            if !inside {
                return Err(Error::Setup(format!(
                    "the starting value {name} = {v} is outside its range [{}, {}]",
                    p.lo, p.hi
                )));
            }
            params.push(p);
        }
        if free.iter().any(|f| f == "dr") && problem.model.non_diffuse() {
            return Err(Error::DrNotFree {
                model: problem.model.name(),
            });
        }
        for k in PROBLEM_PARAMETERS {
            if k != "phi0" && k != "psi_a" && !values.contains_key(k) {
                return Err(Error::Setup(format!("no value for `{k}`")));
            }
        }
        let obs = data.values();
        if let Some(i) = obs.iter().position(|v| !v.is_finite()) {
            return Err(Error::Setup(format!(
                "datum {}: the value {} is not finite",
                i + 1,
                obs[i]
            )));
        }
        let (sigma, sigma_known) = match data.sigmas() {
            Some(s) => (s, true),
            None => (vec![1.0; obs.len()], false),
        };
        // The data's own sigmas, by the readers' rule (data built in code skip the readers).
        let scale = |i: usize| match data {
            Data::Profiles(_) => 1.0,
            Data::Observables(_) => obs[i],
        };
        for (i, &s) in sigma.iter().enumerate().filter(|_| sigma_known) {
            if let Some(m) = crate::data::sigma_problem(s, scale(i)) {
                return Err(Error::Setup(format!("datum {}: {m}", i + 1)));
            }
        }
        let paths = match data {
            Data::Profiles(p) => PATH_SPANS
                .iter()
                .filter_map(|&span| coarsen(p, &sigma, span))
                .collect(),
            Data::Observables(_) => Vec::new(),
        };
        let rugged = problem.point_half_width == 0.0
            && matches!(data, Data::Profiles(p) if p.rows.iter().any(|r| matches!(r.sample, crate::data::Sample::Point(_))));
        Ok(Fit {
            problem,
            data,
            paths,
            rugged,
            values,
            free: params,
            obs,
            sigma,
            sigma_known,
            coarse: match problem.model {
                ModelKind::Fv { cells } if cells > FV_COARSE_CELLS => {
                    Some(problem.with_model(ModelKind::Fv {
                        cells: FV_COARSE_CELLS,
                    }))
                }
                _ => None,
            },
            intervals: true,
            seen: RefCell::new(None),
            evaluations: Cell::new(0),
        })
    }

    fn values_at(&self, u: &[f64], fixed: Option<(usize, f64)>) -> BTreeMap<String, f64> {
        let mut v = self.values.clone();
        let mut k = 0;
        for (i, p) in self.free.iter().enumerate() {
            let ui = match fixed {
                Some((j, x)) if j == i => x,
                _ => {
                    let x = u[k];
                    k += 1;
                    x
                }
            };
            v.insert(p.name.clone(), p.to_p(ui));
        }
        v
    }

    fn residuals(&self, values: &BTreeMap<String, f64>) -> Option<Vec<f64>> {
        self.evaluate(values, None, None).map(|e| e.r)
    }

    /// The weighted residuals at `values`, with the closed-form Jacobian columns the
    /// model has (in the internal coordinates of the free parameters other than `fixed`),
    /// on the data's own objective (`level` None) or on the first stage's coarsened data
    /// of that level ([`crate::path`]), with the coarse problem where there is one.
    fn evaluate(
        &self,
        values: &BTreeMap<String, f64>,
        fixed: Option<usize>,
        level: Option<usize>,
    ) -> Option<Evaluation> {
        let (problem, data, obs, sigma) = match level {
            Some(l) => {
                let c = self.paths.get(l)?;
                (
                    self.coarse.as_ref().unwrap_or(self.problem),
                    &c.data,
                    &c.obs,
                    &c.sigma,
                )
            }
            None => (self.problem, self.data, &self.obs, &self.sigma),
        };
        let pred = problem.predict(values, data).ok()?;
        let r: Vec<f64> = pred
            .values
            .iter()
            .zip(obs)
            .zip(sigma)
            .map(|((m, d), s)| (m - d) / s)
            .collect();
        if !r.iter().all(|x| x.is_finite()) {
            return None;
        }
        if level.is_none() {
            self.record(values, &r);
        }
        let columns = self
            .free
            .iter()
            .enumerate()
            .filter(|(i, _)| Some(*i) != fixed)
            .map(|(_, p)| match (&pred.d_sr, p.name.as_str()) {
                (Some(d), "sr") => {
                    // u = ln S_r: dr/du = S_r dm/dS_r / sigma.
                    let sr = values["sr"];
                    let col: Vec<f64> = d.iter().zip(sigma).map(|(d, s)| sr * d / s).collect();
                    col.iter().all(|x| x.is_finite()).then_some(col)
                }
                _ => None,
            })
            .collect();
        Some(Evaluation { r, columns })
    }

    fn bounds(&self, skip: Option<usize>) -> (Vec<f64>, Vec<f64>) {
        self.free
            .iter()
            .enumerate()
            .filter(|(i, _)| Some(*i) != skip)
            .map(|(_, p)| p.u_bounds())
            .unzip()
    }

    /// The given values in internal coordinates, clamped to the bounds.
    fn start(&self) -> Vec<f64> {
        self.free
            .iter()
            .map(|p| {
                let (lo, hi) = p.u_bounds();
                p.to_u(self.values[&p.name]).clamp(lo, hi)
            })
            .collect()
    }

    /// The box of the global stage in internal coordinates: the bounds where they are
    /// finite (family ranges, psi_a, phi0), [`GLOBAL_LOG_HALF`] around the given value for
    /// sr and dr, [`GLOBAL_OPEN_HALF`] for a family parameter with an open side.
    fn global_box(&self, u0: &[f64]) -> Vec<(f64, f64)> {
        self.free
            .iter()
            .zip(u0)
            .map(|(p, &u)| {
                let (lo, hi) = p.u_bounds();
                let half = match p.scale {
                    Scale::Log => GLOBAL_LOG_HALF,
                    Scale::Affine { .. } if lo.is_finite() && hi.is_finite() => {
                        return (lo, hi);
                    }
                    Scale::Affine { .. } => GLOBAL_OPEN_HALF,
                };
                ((u - half).max(lo), (u + half).min(hi))
            })
            .collect()
    }

    /// The starts: the given values first, then the global stage's
    /// `GLOBAL_BASE + GLOBAL_PER_FREE * k` points of the Halton sequence (Halton 1960;
    /// radical inverses in the first k primes, from index 1) over [`Fit::global_box`];
    /// each with its position in the box scaled to [0, 1]^k.
    fn starts(&self) -> Vec<(Vec<f64>, Vec<f64>)> {
        const PRIMES: [u64; 12] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37];
        let k = self.free.len();
        let u0 = self.start();
        let bx = self.global_box(&u0);
        let scaled = |u: &[f64]| -> Vec<f64> {
            u.iter()
                .zip(&bx)
                .map(|(&x, &(lo, hi))| if hi > lo { (x - lo) / (hi - lo) } else { 0.5 })
                .collect()
        };
        let mut out = vec![(u0.clone(), scaled(&u0))];
        if k == 0 {
            return out;
        }
        let n = GLOBAL_BASE + GLOBAL_PER_FREE * k;
        for m in 1..=n as u64 {
            let t: Vec<f64> = (0..k)
                .map(|i| {
                    let b = PRIMES[i % PRIMES.len()];
                    let (mut f, mut x, mut j) = (1.0, 0.0, m);
                    while j > 0 {
                        f /= b as f64;
                        x += f * (j % b) as f64;
                        j /= b;
                    }
                    x
                })
                .collect();
            let u: Vec<f64> = t
                .iter()
                .zip(&bx)
                .map(|(&t, &(lo, hi))| lo + t * (hi - lo))
                .collect();
            out.push((u, t));
        }
        out
    }

    /// Up to `take` of `ranked` (cost, index into `starts`, best first) that are minima of
    /// the sample: no lower point of `ranked` within `radius` (Chebyshev, in the scaled
    /// box), none within `radius` of `taken` (multi-level single linkage, Rinnooy Kan &
    /// Timmer 1987: one descent per apparent basin of the sample).
    fn spread(
        ranked: &[(f64, usize)],
        starts: &[(Vec<f64>, Vec<f64>)],
        take: usize,
        radius: f64,
        taken: &[usize],
    ) -> Vec<usize> {
        let near = |i: usize, j: usize| {
            starts[i]
                .1
                .iter()
                .zip(&starts[j].1)
                .all(|(a, b)| (a - b).abs() < radius)
        };
        let mut chosen: Vec<usize> = Vec::new();
        for (rank, &(_, i)) in ranked.iter().enumerate() {
            if chosen.len() >= take {
                break;
            }
            let lower_near = ranked[..rank].iter().any(|&(_, j)| near(i, j));
            if !lower_near && !taken.iter().any(|&j| near(i, j)) {
                chosen.push(i);
            }
        }
        chosen
    }

    /// Minimise over the free parameters other than `fixed` (index, internal value).
    fn descend(
        &self,
        u0: &[f64],
        fixed: Option<(usize, f64)>,
        max_iter: usize,
    ) -> Result<crate::lm::Minimum> {
        self.descend_until(u0, fixed, Stop::iterations(max_iter), None)
    }

    /// Minimise over the free parameters other than `fixed`, on the data's own objective
    /// (`level` None) or on the first stage's coarsened data of that level.
    fn descend_until(
        &self,
        u0: &[f64],
        fixed: Option<(usize, f64)>,
        stop: Stop,
        level: Option<usize>,
    ) -> Result<crate::lm::Minimum> {
        let (lo, hi) = self.bounds(fixed.map(|f| f.0));
        let mut f = |u: &[f64]| self.evaluate(&self.values_at(u, fixed), fixed.map(|f| f.0), level);
        minimise_model(&mut f, u0, &lo, &hi, stop)
    }

    /// The cost |r|^2 at `u` on the data's own objective (`level` None) or on the
    /// coarsened data of that level.
    fn cost(&self, u: &[f64], level: Option<usize>) -> Option<f64> {
        self.evaluate(&self.values_at(u, None), None, level)
            .map(|e| e.r.iter().map(|x| x * x).sum())
    }

    /// Forget the lowest point seen (a new run).
    fn reset_seen(&self) {
        *self.seen.borrow_mut() = None;
        self.evaluations.set(0);
    }

    /// Record an evaluation of the data's own objective at `values` (residuals `r`).
    fn record(&self, values: &BTreeMap<String, f64>, r: &[f64]) {
        self.evaluations.set(self.evaluations.get() + 1);
        let cost: f64 = r.iter().map(|x| x * x).sum();
        let mut seen = self.seen.borrow_mut();
        if seen.as_ref().is_none_or(|s| cost < s.cost) {
            let u = self.free.iter().map(|p| p.to_u(values[&p.name])).collect();
            *seen = Some(Seen { cost, u });
        }
    }

    /// The lowest point of the data's own objective evaluated so far.
    fn seen(&self) -> Option<Seen> {
        self.seen.borrow().clone()
    }

    /// How much lower than the reported minimum a point must be to count as better: see
    /// [`BETTER_TOL`] and [`BETTER_REL`].
    fn better_tol(&self, cost: f64, n_data: usize) -> f64 {
        let dof = (n_data as i64 - self.free.len() as i64).max(1) as f64;
        let s2 = if self.sigma_known { 1.0 } else { cost / dof };
        (BETTER_TOL * s2).max(BETTER_REL * cost)
    }

    /// The global stage and the local descents: every start is evaluated on the data's own
    /// objective (and on the smoothed one for profiles); Levenberg-Marquardt runs from the
    /// given values, from the [`GLOBAL_DESCENTS`] best starts on the data's own objective,
    /// and, through a coarse descent of the smoothed objective, from the
    /// [`SMOOTHED_DESCENTS`] best on that, the chosen starts [`SPREAD`] apart. Returns the
    /// minima, the number of starts and of fine descents.
    fn search(&self) -> Result<(Vec<crate::lm::Minimum>, usize, usize)> {
        let starts = self.starts();
        let smoothed = !self.paths.is_empty();
        let mut on_data = Vec::new();
        let mut on_smoothed = Vec::new();
        for (i, (u, _)) in starts.iter().enumerate() {
            if let Some(c) = self.cost(u, None) {
                on_data.push((c, i));
            }
            if smoothed {
                if let Some(c) = self.cost(u, Some(0)) {
                    on_smoothed.push((c, i));
                }
            }
        }
        if on_data.is_empty() && on_smoothed.is_empty() {
            // Report why the model fails at the given values.
            let why = match self.problem.predict(&self.values, self.data) {
                Err(e) => e.to_string(),
                Ok(_) => "non-finite model values".into(),
            };
            return Err(Error::Failed(format!(
                "the model cannot be evaluated at any start ({} tried); at the given values: {why}",
                starts.len()
            )));
        }
        on_data.sort_by(|a, b| a.0.total_cmp(&b.0));
        on_smoothed.sort_by(|a, b| a.0.total_cmp(&b.0));
        // (start, through the smoothed objective first). The given values (index 0) first.
        let k = self.free.len().max(1);
        let radius = SPREAD * ((starts.len() - 1).max(1) as f64).powf(-1.0 / k as f64);
        let mut plan: Vec<(usize, bool)> = Vec::new();
        let given: Vec<usize> = if on_data.iter().any(|&(_, i)| i == 0) {
            plan.push((0, false));
            vec![0]
        } else {
            Vec::new()
        };
        let best_data = Self::spread(&on_data, &starts, GLOBAL_DESCENTS, radius, &given);
        plan.extend(best_data.into_iter().map(|i| (i, false)));
        let best_smoothed = Self::spread(&on_smoothed, &starts, SMOOTHED_DESCENTS, radius, &[]);
        plan.extend(best_smoothed.into_iter().map(|i| (i, true)));
        let coarse = Stop {
            max_iter: COARSE_MAX_ITER,
            cost_tol: COARSE_COST_TOL,
        };
        let mut descended: Vec<Vec<f64>> = Vec::new();
        let mut minima = Vec::new();
        for (i, through_smoothed) in plan {
            // Through the coarsened data, coarsest first (a continuation: each level's
            // minimum starts the next finer one).
            let mut from = starts[i].0.clone();
            if through_smoothed {
                for level in 0..self.paths.len() {
                    if let Ok(c) = self.descend_until(&from, None, coarse, Some(level)) {
                        from = c.u;
                    }
                }
            }
            // Points that lead to the same place need one fine descent.
            if descended.iter().any(|v: &Vec<f64>| {
                v.iter()
                    .zip(&from)
                    .all(|(a, b)| (a - b).abs() < SAME_MINIMUM)
            }) {
                continue;
            }
            descended.push(from.clone());
            if let Ok(m) = self.descend(&from, None, LM_MAX_ITER) {
                minima.push(m);
            }
        }
        Ok((minima, starts.len(), descended.len()))
    }

    /// A descent from the point `lower` found below the minimum `from`, after a search
    /// along their difference d: the cost at from + 2^j d, j = 1, 2, ..., while it falls
    /// (at most [`ALONG_DOUBLINGS`] doublings). A descent on a kinked objective can stop
    /// where a small step (a difference of the Jacobian, a profile point) still goes down;
    /// a descent from that point then stops a step further on, and the restarts would
    /// crawl down the kink a difference step at a time.
    fn descend_along(&self, from: &[f64], lower: &[f64]) -> Result<crate::lm::Minimum> {
        let (lo, hi) = self.bounds(None);
        let d: Vec<f64> = lower.iter().zip(from).map(|(a, b)| a - b).collect();
        let mut best = lower.to_vec();
        let mut best_cost = self.cost(lower, None).unwrap_or(f64::INFINITY);
        let mut scale = 2.0;
        for _ in 0..ALONG_DOUBLINGS {
            let trial: Vec<f64> = (0..from.len())
                .map(|i| (from[i] + scale * d[i]).clamp(lo[i], hi[i]))
                .collect();
            match self.cost(&trial, None) {
                Some(c) if c < best_cost => {
                    best = trial;
                    best_cost = c;
                    scale *= 2.0;
                }
                _ => break,
            }
        }
        let m = match self.descend(&best, None, LM_MAX_ITER) {
            Ok(m) => m,
            Err(_) => self.descend(&best, None, 0)?,
        };
        self.compass(m)
    }

    /// A compass search from the minimum `m` of a descent: steps along each coordinate
    /// and each principal axis of its Jacobian, both ways, each step taken while it
    /// lowers the cost and doubled after a success, halved after a round without one,
    /// from [`COMPASS_START`] down to [`COMPASS_END`] (internal coordinates). A descent's
    /// quadratic model cannot follow the V-shaped valley along a kink (a shock on a datum,
    /// or on a bin edge), so it stops on the kink short of the valley's lowest point; a
    /// compass search walks down the kink (Kolda, Lewis & Torczon 2003).
    fn compass(&self, m: crate::lm::Minimum) -> Result<crate::lm::Minimum> {
        let n = m.u.len();
        if n == 0 {
            return Ok(m);
        }
        let (lo, hi) = self.bounds(None);
        let mut dirs: Vec<Vec<f64>> = (0..n)
            .map(|i| (0..n).map(|j| if i == j { 1.0 } else { 0.0 }).collect())
            .collect();
        if let Ok(d) = svd(&m.jacobian) {
            dirs.extend((0..d.v.ncols()).map(|k| (0..n).map(|i| d.v[(i, k)]).collect()));
        }
        let mut u = m.u.clone();
        let mut cost = m.cost;
        let mut step = COMPASS_START;
        let mut evaluations = 0;
        let mut moved = false;
        while step > COMPASS_END && evaluations < COMPASS_MAX {
            let mut success = false;
            for d in &dirs {
                for sign in [1.0, -1.0] {
                    let mut s = step;
                    loop {
                        let trial: Vec<f64> = (0..n)
                            .map(|i| (u[i] + sign * s * d[i]).clamp(lo[i], hi[i]))
                            .collect();
                        evaluations += 1;
                        match self.cost(&trial, None) {
                            Some(c) if c < cost => {
                                u = trial;
                                cost = c;
                                success = true;
                                moved = true;
                                s *= 2.0;
                            }
                            _ => break,
                        }
                    }
                }
            }
            if !success {
                step *= 0.5;
            }
        }
        if !moved {
            return Ok(m);
        }
        self.descend(&u, None, 0)
    }

    /// Kicks from the best of `minima`: descents from it displaced by each of [`KICK`]
    /// standard errors either way along each principal axis of its Jacobian (at most
    /// [`KICK_MAX`] of the global box in any coordinate), repeated from a lower minimum
    /// when one is found, at most [`POLISH_ROUNDS`] times. Bins and points make the
    /// objective piecewise smooth, with a kink wherever a shock crosses a bin edge or a
    /// datum, and a descent can stop at a kink a standard error or so from the minimum of
    /// the next piece. Returns the number of descents made.
    fn polish(&self, minima: &mut Vec<crate::lm::Minimum>, n_data: usize) -> usize {
        let k = self.free.len();
        let mut made = 0;
        if k == 0 {
            return made;
        }
        let u0 = self.start();
        let bx = self.global_box(&u0);
        let (lo, hi) = self.bounds(None);
        for _ in 0..POLISH_ROUNDS {
            minima.sort_by(|a, b| a.cost.total_cmp(&b.cost));
            let Some(best) = minima.first().cloned() else {
                return made;
            };
            let Ok(d) = svd(&best.jacobian) else {
                return made;
            };
            let dof = (n_data as i64 - k as i64).max(1) as f64;
            let s = if self.sigma_known {
                1.0
            } else {
                (best.cost / dof).sqrt()
            };
            let tol = self.better_tol(best.cost, n_data);
            let mut improved = false;
            for (axis, &sv) in d.s.iter().enumerate() {
                for sign in KICK.iter().flat_map(|&x| [-x, x]) {
                    let from: Vec<f64> = (0..k)
                        .map(|c| {
                            let width = bx[c].1 - bx[c].0;
                            let step = if sv > 0.0 {
                                s * d.v[(c, axis)] / sv
                            } else {
                                f64::INFINITY
                            };
                            let step = (sign * step).clamp(-KICK_MAX * width, KICK_MAX * width);
                            (best.u[c] + step).clamp(lo[c], hi[c])
                        })
                        .collect();
                    made += 1;
                    if let Ok(m) = self.descend(&from, None, LM_MAX_ITER) {
                        improved |= m.cost < best.cost - tol;
                        minima.push(m);
                    }
                }
            }
            if !improved {
                break;
            }
        }
        made
    }

    /// Run the fit. The result is never worse, on the data's own objective, than any
    /// point the fit evaluated on it (the user's start, every start, every point of every
    /// descent and of the profile likelihood): a lower point found after the descents
    /// (by a profile, or where a descent failed) is descended from and the statistics are
    /// made again there, up to [`MAX_RESTARTS`] times.
    pub fn run(&self) -> Result<FitResult> {
        self.reset_seen();
        let n_data = self.obs.len();
        let (mut minima, n_starts, mut descents) = self.search()?;
        descents += self.polish(&mut minima, n_data);
        // The best minimum walked down its kink, if it sits on one.
        minima.sort_by(|a, b| a.cost.total_cmp(&b.cost));
        if let Some(best) = minima.first().cloned() {
            minima.push(self.compass(best)?);
        }
        let mut restarts = 0;
        loop {
            minima.sort_by(|a, b| a.cost.total_cmp(&b.cost));
            // The lowest point seen, read afresh (a report evaluates new points).
            let lower = |cost: f64| {
                self.seen()
                    .filter(|s| s.cost < cost - self.better_tol(cost, n_data))
            };
            // A lower point than every minimum (a descent that failed): descend from it.
            let below = match minima.first() {
                Some(b) => lower(b.cost),
                None => self.seen(),
            };
            if let (Some(s), true) = (below, restarts < MAX_RESTARTS) {
                restarts += 1;
                descents += 1;
                minima.push(match self.descend(&s.u, None, LM_MAX_ITER) {
                    Ok(m) => m,
                    Err(_) => self.descend(&s.u, None, 0)?,
                });
                continue;
            }
            let best = minima
                .first()
                .cloned()
                .ok_or_else(|| Error::Failed("no descent succeeded".into()))?;
            let last = restarts >= MAX_RESTARTS;
            let mut r = self.report(
                &best,
                &minima,
                !last && self.intervals,
                (n_starts, descents),
            )?;
            match lower(r.chi2) {
                Some(s) if !last => {
                    // A profile (or a difference of the Jacobian) found a lower point:
                    // descend from it and start the report again.
                    restarts += 1;
                    descents += 1;
                    minima.push(self.descend_along(&best.u, &s.u)?);
                }
                Some(s) => {
                    // Out of restarts: report the lowest point itself, without intervals.
                    let at = self.descend(&s.u, None, 0)?;
                    r = self.report(&at, &minima, false, (n_starts, descents))?;
                    r.warnings.push(format!(
                        "the search kept finding lower points after {MAX_RESTARTS} restarts: \
                         the result is the lowest point seen (chi2 = {:.6}), without intervals",
                        r.chi2
                    ));
                    self.check_discretisation(&at.u, &mut r);
                    return Ok(r);
                }
                None => {
                    if last && self.intervals {
                        r.warnings.push(format!(
                            "the profile likelihood found lower points {MAX_RESTARTS} times: \
                             the result is the lowest, without intervals"
                        ));
                    }
                    self.check_discretisation(&best.u, &mut r);
                    return Ok(r);
                }
            }
        }
    }

    /// The statistics at the minimum `best` (the lowest of `minima`): standard errors,
    /// correlations, profile-likelihood intervals when `profile`, warnings and information
    /// criteria.
    fn report(
        &self,
        best: &crate::lm::Minimum,
        minima: &[crate::lm::Minimum],
        profile: bool,
        work: (usize, usize),
    ) -> Result<FitResult> {
        let n_data = self.obs.len();
        let k = self.free.len();
        let mut warnings = Vec::new();
        let chi2 = best.cost;
        if !chi2.is_finite() {
            return Err(Error::Failed(format!("chi2 = {chi2} at the minimum")));
        }
        let dof = n_data as i64 - k as i64;
        let values = self.values_at(&best.u, None);
        let pred = self.problem.predict(&values, self.data)?;
        let s2 = if self.sigma_known {
            Some(1.0)
        } else if dof > 0 {
            Some(chi2 / dof as f64)
        } else {
            None
        };
        if !self.sigma_known && dof <= 0 {
            warnings.push(format!(
                "{n_data} data for {k} free parameters (dof = {dof}) and no sigma in the data: \
                 the noise cannot be estimated, so there are no standard errors or intervals; \
                 give a sigma column"
            ));
        }
        // The Jacobian in the parameters themselves: J_p = J_u / (dp/du).
        let jp = if k > 0 {
            let (lo, hi) = self.bounds(None);
            let mut f = |u: &[f64]| self.evaluate(&self.values_at(u, None), None, None);
            let at = Evaluation {
                r: best.r.clone(),
                columns: best.columns.clone(),
            };
            let ju = jacobian_model(&mut f, &best.u, &at, &lo, &hi)
                .unwrap_or_else(|| best.jacobian.clone());
            Mat::<f64>::from_fn(ju.nrows(), k, |i, c| {
                ju[(i, c)] / self.free[c].dp_du(best.u[c])
            })
        } else {
            Mat::<f64>::zeros(n_data, 0)
        };
        let mut cov: Option<Vec<Vec<f64>>> = None;
        if k > 0 {
            let d = svd(&jp)?;
            let smax = d.s.first().copied().unwrap_or(0.0);
            let smin = d.s.last().copied().unwrap_or(0.0);
            for (c, p) in self.free.iter().enumerate() {
                let col: f64 = (0..n_data).map(|i| jp[(i, c)].powi(2)).sum::<f64>().sqrt();
                if col * p.dp_du(best.u[c]) < SINGULAR_RATIO * smax.max(f64::MIN_POSITIVE)
                    || col == 0.0
                {
                    warnings.push(format!(
                        "the data do not constrain `{}`: the model does not change with it here",
                        p.name
                    ));
                }
            }
            if smax > 0.0 && smin < SINGULAR_RATIO * smax && k > 1 {
                let v = &d.v;
                let last = d.s.len() - 1;
                let names: Vec<String> = (0..k)
                    .filter(|&c| v[(c, last)].abs() > 0.3)
                    .map(|c| format!("`{}`", self.free[c].name))
                    .collect();
                warnings.push(format!(
                    "near-singular Jacobian (condition number {:.2e}): the data cannot \
                     separate {}",
                    smax / smin.max(f64::MIN_POSITIVE),
                    names.join(" and ")
                ));
            }
            if let (Some(s2), true) = (s2, smin > 0.0) {
                let mut c = vec![vec![0.0; k]; k];
                for (i, row) in c.iter_mut().enumerate() {
                    for (j, x) in row.iter_mut().enumerate() {
                        *x = s2
                            * d.s
                                .iter()
                                .enumerate()
                                .map(|(q, sq)| d.v[(i, q)] * d.v[(j, q)] / (sq * sq))
                                .sum::<f64>();
                    }
                }
                cov = Some(c);
            }
        }
        let stderr: Vec<Option<f64>> = (0..k)
            .map(|i| {
                cov.as_ref()
                    .map(|c| c[i][i].sqrt())
                    .filter(|s| s.is_finite() && *s > 0.0)
            })
            .collect();
        let correlation = cov.as_ref().map(|c| {
            (0..k)
                .map(|i| {
                    (0..k)
                        .map(|j| c[i][j] / (c[i][i] * c[j][j]).sqrt())
                        .collect()
                })
                .collect()
        });
        // Parameters at a bound.
        for (c, p) in self.free.iter().enumerate() {
            let (lo, hi) = p.u_bounds();
            if best.u[c] <= lo || best.u[c] >= hi {
                warnings.push(format!(
                    "`{}` = {} is at the end of its range: the best fit may lie outside it",
                    p.name,
                    p.to_p(best.u[c])
                ));
            }
        }
        // Other minima nearly as good but elsewhere.
        if let Some(s2) = s2 {
            // (The best itself, and descents that ended there, are not far from it.)
            for m in minima {
                if m.cost - chi2 < CHI2_1_95 * s2 {
                    let far = (0..k).any(|c| {
                        let se = stderr[c].unwrap_or(f64::INFINITY);
                        let dp = (self.free[c].to_p(m.u[c]) - self.free[c].to_p(best.u[c])).abs();
                        dp > DISTINCT_MINIMA * se
                    });
                    if far {
                        let at: Vec<String> = (0..k)
                            .map(|c| {
                                format!("{} = {:.6}", self.free[c].name, self.free[c].to_p(m.u[c]))
                            })
                            .collect();
                        warnings.push(format!(
                            "another minimum at {} has chi2 = {:.6} (best {:.6}): the data \
                             do not single out one solution",
                            at.join(", "),
                            m.cost,
                            chi2
                        ));
                        break;
                    }
                }
            }
        }
        let mut estimates: Vec<Estimate> = (0..k)
            .map(|c| Estimate {
                name: self.free[c].name.clone(),
                value: self.free[c].to_p(best.u[c]),
                stderr: stderr[c],
                interval: None,
            })
            .collect();
        if profile && k > 0 && k <= MAX_PROFILED {
            if let Some(s2) = s2 {
                let delta = CHI2_1_95 * s2;
                // Standard errors in internal coordinates.
                let se_all: Vec<Option<f64>> = (0..k)
                    .map(|c| {
                        stderr[c]
                            .map(|s| s / self.free[c].dp_du(best.u[c]))
                            .filter(|s| s.is_finite() && *s > 0.0)
                    })
                    .collect();
                let tol = self.better_tol(chi2, n_data);
                let lower = || self.seen().is_some_and(|s| s.cost < chi2 - tol);
                let at = Profiled {
                    best,
                    chi2,
                    delta,
                    se: &se_all,
                };
                for (c, estimate) in estimates.iter_mut().enumerate() {
                    // A profile that found a lower point ends the report: the fit descends
                    // from there and makes it again ([`Fit::run`]).
                    if lower() {
                        break;
                    }
                    let slope = conditional_slope(&best.jacobian, c);
                    let lo = self.profile_end(&at, c, -1.0, &slope);
                    if lower() {
                        break;
                    }
                    let hi = self.profile_end(&at, c, 1.0, &slope);
                    let name = &self.free[c].name;
                    if matches!((lo, hi), (IntervalEnd::Bound(_), IntervalEnd::Bound(_))) {
                        warnings.push(format!(
                            "the 95 % interval of `{name}` spans its whole range: the data do \
                             not constrain it"
                        ));
                    } else {
                        for (end, side) in [(lo, "below"), (hi, "above")] {
                            if let Some(w) = open_end_warning(name, end, side) {
                                warnings.push(w);
                            }
                        }
                    }
                    estimate.interval = Some(Interval { lo, hi });
                }
            }
        }
        if let Some(w) = self.outside_warning(s2) {
            warnings.push(w);
        }
        if self.sigma_known && dof > 0 {
            // chi^2 beyond mean + 4 standard deviations: the model or the sigmas are wrong.
            let limit = dof as f64 + 4.0 * (2.0 * dof as f64).sqrt();
            if chi2 > limit {
                warnings.push(format!(
                    "poor fit: chi2 = {chi2:.4} for {dof} degrees of freedom (reduced {:.3}): \
                     the model or the sigmas do not describe the data",
                    chi2 / dof as f64
                ));
            }
        }
        let (aic, bic) = information(chi2, n_data, k, self.sigma_known);
        Ok(FitResult {
            parameters: estimates,
            values,
            correlation,
            chi2,
            dof,
            sigma_known: self.sigma_known,
            n: n_data,
            aic,
            bic,
            regime: pred.regime,
            warnings,
            model: pred.values,
            starts: work,
            evaluations: self.evaluations.get(),
            discretisation: None,
        })
    }

    /// The warning when the discretisation error of the FV or track model is not small
    /// against the standard errors: the fit is repeated (one descent from the optimum `u`)
    /// with the model at half the resolution (half the cells, twice the node spacing), and
    /// the change of each parameter, divided by 2^p - 1 for the model's order p
    /// ([`FV_ORDER`], [`TRACK_ORDER`]), estimates the error at the fit's own resolution.
    /// Warned when a change exceeds [`DISCRETISATION_FRACTION`] of the standard error; the
    /// changes go to [`FitResult::discretisation`].
    fn check_discretisation(&self, u: &[f64], r: &mut FitResult) {
        let (coarser, what) = match self.problem.model {
            ModelKind::Fv { cells } if cells / 2 >= DISCRETISATION_MIN_CELLS => (
                ModelKind::Fv { cells: cells / 2 },
                format!("{cells} cells against {}", cells / 2),
            ),
            ModelKind::Track { delta } if 2.0 * delta <= segflux_track::DELTA_MAX => (
                ModelKind::Track { delta: 2.0 * delta },
                format!("delta = {delta} against {}", 2.0 * delta),
            ),
            _ => return,
        };
        let problem = self.problem.with_model(coarser);
        let Ok(fit) = Fit::new(&problem, self.data, r.values.clone(), &self.names()) else {
            return;
        };
        let Ok(m) = fit.descend(u, None, LM_MAX_ITER) else {
            r.warnings.push(format!(
                "the discretisation error of the {} model could not be estimated: the fit at \
                 half its resolution failed",
                self.problem.model.name()
            ));
            return;
        };
        // e(h) = C h^p: the change e(2h) - e(h) is e(h) (2^p - 1).
        let order = match self.problem.model {
            ModelKind::Fv { .. } => FV_ORDER,
            _ => TRACK_ORDER,
        };
        let changes: Vec<f64> = r
            .parameters
            .iter()
            .enumerate()
            .map(|(c, e)| (self.free[c].to_p(m.u[c]) - e.value).abs() / (2f64.powf(order) - 1.0))
            .collect();
        let mut worst: Option<(f64, String, f64)> = None;
        for (e, &change) in r.parameters.iter().zip(&changes) {
            let Some(se) = e.stderr else { continue };
            let ratio = change / se;
            if ratio > DISCRETISATION_FRACTION && worst.as_ref().is_none_or(|w| ratio > w.0) {
                worst = Some((ratio, e.name.clone(), change));
            }
        }
        r.discretisation = Some(changes);
        if let Some((ratio, name, change)) = worst {
            r.warnings.push(format!(
                "the {} model's discretisation error is not small against the standard \
                 errors: {what} moves `{name}` by {change:.3e}, {ratio:.2} standard errors; \
                 refine the model ({})",
                self.problem.model.name(),
                match self.problem.model {
                    ModelKind::Fv { .. } => "more cells",
                    _ => "a smaller delta",
                }
            ));
        }
    }

    /// The names of the free parameters.
    fn names(&self) -> Vec<String> {
        self.free.iter().map(|p| p.name.clone()).collect()
    }

    /// The warning for concentrations more than [`OUTSIDE_SIGMAS`] standard deviations
    /// outside [0, 1] (s^2 scales the sigmas when they are estimated), if any.
    fn outside_warning(&self, s2: Option<f64>) -> Option<String> {
        let Data::Profiles(p) = self.data else {
            return None;
        };
        let s = s2?.sqrt();
        let mut worst: Option<(f64, usize)> = None;
        let mut count = 0;
        for (i, r) in p.rows.iter().enumerate() {
            let excess = (-r.phi).max(r.phi - 1.0).max(0.0) / (self.sigma[i] * s);
            if excess > OUTSIDE_SIGMAS {
                count += 1;
                if worst.is_none_or(|w| excess > w.0) {
                    worst = Some((excess, i));
                }
            }
        }
        let (excess, i) = worst?;
        let r = &p.rows[i];
        Some(format!(
            "{count} concentration(s) lie more than {OUTSIDE_SIGMAS} standard deviations \
             outside [0, 1], the furthest `phi` = {} ({excess:.1} sigma{}): more than noise \
             on a pure layer; check the data or their sigmas",
            r.phi,
            if r.line > 0 {
                format!(", {} line {}", p.file, r.line)
            } else {
                String::new()
            }
        ))
    }

    /// chi^2 minimised over the other free parameters with parameter `c` held at internal
    /// value `x`, from `start` (values of the other parameters, clamped to their bounds):
    /// the cost and the minimiser.
    fn profile_cost(&self, c: usize, x: f64, start: &[f64]) -> Option<(f64, Vec<f64>)> {
        if self.free.len() == 1 {
            return self
                .residuals(&self.values_at(&[], Some((0, x))))
                .map(|r| (r.iter().map(|v| v * v).sum(), Vec::new()));
        }
        let (lo, hi) = self.bounds(Some(c));
        let from: Vec<f64> = start
            .iter()
            .zip(lo.iter().zip(&hi))
            .map(|(v, (l, h))| v.clamp(*l, *h))
            .collect();
        let m = self.descend(&from, Some((c, x)), PROFILE_MAX_ITER).ok()?;
        Some((m.cost, m.u))
    }

    /// One end of the profile-likelihood interval of parameter `c` in direction `dir`.
    ///
    /// The profile g(x) = min over the others of chi^2 - chi^2_min is scanned outward in
    /// steps of [`SCAN_STEP`] standard errors, each re-minimisation starting from the
    /// optimum of the others at the outermost point inside so far (a start extrapolated
    /// along the correlation lands in other local minima of rugged objectives). Point data
    /// and bins make g rugged: a shock crossing a datum raises it in a step, and it may
    /// come back within the threshold beyond, so the scan goes on [`SCAN_PAST`] steps past
    /// the last point inside (or until g exceeds [`PROFILE_FAR`] thresholds); the end is
    /// then found between the outermost point inside and the next one outside, by regula
    /// falsi on sqrt(g) (nearly linear in the parameter for a quadratic cost) with
    /// bisection. A profile still inside after [`SCAN_FINE`] steps doubles its steps: it
    /// either crosses far out (closed there), reaches the end of the range (open: a
    /// bound), or never rises (open: a flat valley). Where the model fails the profile is
    /// outside; an end set by a failure with the profile still inside is open.
    fn profile_end(&self, at: &Profiled, c: usize, dir: f64, slope: &[f64]) -> IntervalEnd {
        let (best, chi2, delta, se_all) = (at.best, at.chi2, at.delta, at.se);
        let se_u = se_all[c];
        let p = &self.free[c];
        let (lo, hi) = p.u_bounds();
        let bound = if dir > 0.0 { hi } else { lo };
        let bound_p = match (p.scale, dir > 0.0) {
            (Scale::Log, true) => f64::INFINITY,
            (Scale::Log, false) => 0.0,
            _ => p.to_p(bound),
        };
        let u_hat = best.u[c];
        if (bound - u_hat) * dir <= 0.0 {
            return IntervalEnd::Bound(bound_p);
        }
        let others: Vec<f64> = (0..best.u.len())
            .filter(|&i| i != c)
            .map(|i| best.u[i])
            .collect();
        // Starts for the others at x: the optimum at the outermost point inside, and the
        // optimum at the minimum moved along the correlation (the conditional mean of the
        // others given parameter c, from the Jacobian at the minimum).
        let along = |x: f64| -> Vec<f64> {
            others
                .iter()
                .zip(slope)
                .map(|(o, s)| o + s * (x - u_hat))
                .collect()
        };
        // The others' scan steps (internal coordinates) for a profile point outside.
        let steps: Vec<f64> = (0..best.u.len())
            .filter(|&i| i != c)
            .map(|i| OTHERS_STEP * se_all[i].unwrap_or(SCAN_STEP_UNKNOWN / SCAN_STEP))
            .collect();
        let outside = |o: &Option<(f64, Vec<f64>)>| o.as_ref().is_none_or(|o| o.0 - chi2 > delta);
        let g = |x: f64, warm: &[f64], hard: bool| -> Option<(f64, Vec<f64>)> {
            let mut out = self.profile_cost(c, x, warm);
            // Outside: try harder before believing it.
            if outside(&out) {
                let other = self.profile_cost(c, x, &along(x));
                if other
                    .as_ref()
                    .is_some_and(|o| out.as_ref().is_none_or(|b| o.0 < b.0))
                {
                    out = other;
                }
            }
            if hard && outside(&out) && self.rugged && !steps.is_empty() {
                // A descent on point values cannot cross the step a shock crossing a datum
                // makes in the cost: descend from the lowest point of a scan of each other
                // parameter about the start.
                let mut lowest: Option<(f64, Vec<f64>)> = None;
                for q in 0..steps.len() {
                    for j in 1..=OTHERS_SCAN {
                        for sign in [-1.0, 1.0] {
                            let mut o = warm.to_vec();
                            o[q] += sign * steps[q] * j as f64;
                            let full = self.values_at(&o, Some((c, x)));
                            if let Some(r) = self.residuals(&full) {
                                let cost: f64 = r.iter().map(|v| v * v).sum();
                                if lowest.as_ref().is_none_or(|l| cost < l.0) {
                                    lowest = Some((cost, o));
                                }
                            }
                        }
                    }
                }
                if let Some((cost, o)) = lowest {
                    if out.as_ref().is_none_or(|b| cost < b.0) {
                        out = match self.profile_cost(c, x, &o) {
                            Some(m) if m.0 <= cost => Some(m),
                            _ => Some((cost, o)),
                        };
                    }
                }
            }
            out.map(|(v, u)| ((v - chi2).max(0.0), u))
        };
        // The outermost point inside (x, g, optimum of the others there), and the first
        // point outside beyond it (x, g; infinite where the model fails).
        let mut inside = (u_hat, 0.0, others.clone());
        let mut outside: Option<(f64, f64)> = None;
        let se = se_u.unwrap_or(SCAN_STEP_UNKNOWN / SCAN_STEP);
        let mut step = (SCAN_STEP * se).min((bound - u_hat).abs());
        let mut x = u_hat;
        let mut since_inside = 0;
        let mut reached_bound = false;
        for k in 0..SCAN_MAX {
            x += dir * step;
            if (x - bound) * dir >= 0.0 {
                x = bound;
                reached_bound = true;
            }
            match g(x, &inside.2, true) {
                Some((v, u)) if v <= delta => {
                    inside = (x, v, u);
                    outside = None;
                    since_inside = 0;
                }
                other => {
                    let v = other.map_or(f64::INFINITY, |o| o.0);
                    if outside.is_none() {
                        outside = Some((x, v));
                    }
                    since_inside += 1;
                    if v >= PROFILE_FAR * delta || since_inside >= SCAN_PAST {
                        break;
                    }
                }
            }
            if reached_bound {
                break;
            }
            if outside.is_none() && k + 1 >= SCAN_FINE {
                step *= 2.0;
            }
        }
        let Some((xo, go)) = outside else {
            return if reached_bound {
                IntervalEnd::Bound(bound_p)
            } else {
                IntervalEnd::Flat(p.to_p(inside.0))
            };
        };
        // Between the outermost point inside and the first outside beyond it.
        let (mut a, mut ga, mut warm) = (inside.0, inside.1, inside.2);
        let (mut b, mut gb) = (xo, go);
        let target = delta.sqrt();
        let tol = INTERVAL_TOL * se_u.unwrap_or(SCAN_STEP_UNKNOWN);
        // Accept a trial whose cost is this close to the target: for a cost quadratic in
        // the parameter, |g - delta| < 2 sqrt(delta s^2) INTERVAL_TOL puts the end within
        // INTERVAL_TOL standard errors (s^2 = delta / CHI2_1_95).
        let close = 2.0 * delta / CHI2_1_95.sqrt() * INTERVAL_TOL;
        for _ in 0..REFINE_MAX {
            if (b - a).abs() < tol {
                break;
            }
            let (sa, sb) = (ga.sqrt(), gb.sqrt());
            // Regula falsi where sqrt(g) is nearly linear; bisection across a step (a
            // shock crossing a datum), where the secant would crawl from the inside end.
            let mut x = if sb.is_finite() && sb > sa && gb < STEP_LIKE * delta {
                a + (b - a) * (target - sa) / (sb - sa)
            } else {
                0.5 * (a + b)
            };
            // Keep away from the ends so the bracket shrinks from both sides.
            let lo_x = a.min(b) + 0.05 * (b - a).abs();
            let hi_x = a.max(b) - 0.05 * (b - a).abs();
            x = x.clamp(lo_x, hi_x);
            match g(x, &warm, true) {
                Some((gx, _)) if (gx - delta).abs() < close => {
                    return IntervalEnd::Closed(p.to_p(x));
                }
                Some((gx, u)) if gx < delta => {
                    a = x;
                    ga = gx;
                    warm = u;
                }
                Some((gx, _)) => {
                    b = x;
                    gb = gx;
                }
                None => {
                    b = x;
                    gb = f64::INFINITY;
                }
            }
        }
        if gb.is_infinite() {
            // The model fails just beyond the last point inside.
            return IntervalEnd::ModelFails(p.to_p(a));
        }
        let x = if gb > ga {
            a + (b - a) * (target - ga.sqrt()) / (gb.sqrt() - ga.sqrt())
        } else {
            0.5 * (a + b)
        };
        IntervalEnd::Closed(p.to_p(x))
    }
}

/// d(others)/d(parameter c) along the conditional mean of the others given parameter c,
/// -H_oo^-1 H_oc with H = J^T J (internal coordinates); zeros where H_oo is singular.
fn conditional_slope(j: &Mat<f64>, c: usize) -> Vec<f64> {
    let n = j.ncols();
    let others: Vec<usize> = (0..n).filter(|&i| i != c).collect();
    let jo = Mat::<f64>::from_fn(j.nrows(), others.len(), |i, q| j[(i, others[q])]);
    let jc: Vec<f64> = (0..j.nrows()).map(|i| j[(i, c)]).collect();
    // Least squares jo s = -jc through the SVD (the minimiser of |jo s + jc|).
    let Ok(d) = svd(&jo) else {
        return vec![0.0; others.len()];
    };
    let smax = d.s.first().copied().unwrap_or(0.0);
    let mut s = vec![0.0; others.len()];
    for (k, &sk) in d.s.iter().enumerate() {
        if sk <= SINGULAR_RATIO * smax || sk == 0.0 {
            continue;
        }
        let ur: f64 = (0..jc.len()).map(|i| d.u[(i, k)] * jc[i]).sum();
        for (q, v) in s.iter_mut().enumerate() {
            *v -= d.v[(q, k)] * ur / sk;
        }
    }
    s
}

/// The warning for an open end of the interval of `name` (`side`: "below" or "above").
fn open_end_warning(name: &str, end: IntervalEnd, side: &str) -> Option<String> {
    let fmt = |x: f64| {
        if x.is_finite() {
            format!("{x}")
        } else {
            "infinity".into()
        }
    };
    match end {
        IntervalEnd::Closed(_) => None,
        IntervalEnd::Bound(x) => Some(format!(
            "the 95 % interval of `{name}` is open {side}: the profile likelihood stays within \
             its threshold to the end of the range, {name} = {}",
            fmt(x)
        )),
        IntervalEnd::Flat(x) => Some(format!(
            "the 95 % interval of `{name}` is open {side}: the profile likelihood stays within \
             its threshold as far as {name} = {} (a flat valley)",
            fmt(x)
        )),
        IntervalEnd::ModelFails(x) => Some(format!(
            "the 95 % interval of `{name}` is open {side}: the model cannot be evaluated beyond \
             {name} = {}, where the profile likelihood is still within its threshold",
            fmt(x)
        )),
    }
}

/// AIC and BIC; see the [module documentation](self).
pub fn information(chi2: f64, n: usize, k: usize, sigma_known: bool) -> (Option<f64>, Option<f64>) {
    let nf = n as f64;
    let base = if sigma_known {
        Some(chi2)
    } else if chi2 > 0.0 && n > k {
        // With sigma estimated, a fit with no residual degrees of freedom has no
        // likelihood to compare (chi^2 is zero up to rounding).
        Some(nf * (chi2 / nf).ln())
    } else {
        None
    };
    (
        base.map(|b| b + 2.0 * k as f64),
        base.map(|b| b + k as f64 * nf.ln()),
    )
}
