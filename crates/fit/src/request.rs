//! A fit as a front end asks for it: the family, its settings, the free names, the inflow
//! and the forward model as given by a user, with the defaults and the checks of every
//! front end in one place. [`Request::setup`] turns it into the [`Problem`] and the starting
//! values that [`crate::Fit::new`] takes; the command line (`segflux fit`) and Python
//! (`segflux.fit`) both build a `Request`, so they choose the model, the starts and the
//! inflow by the same rules and fail with the same errors.

use std::collections::BTreeMap;

use segflux_generic::{FluxFamily, Inflow, Interpolation, Table, VelocityProfile};

use crate::error::{Error, Result, VelocityNeed};
use crate::fit::free_parameter;
use crate::model::{
    InflowKind, ModelKind, Problem, FV_DEFAULT_CELLS, TRACK_DEFAULT_DELTA, TRACK_DELTA_RANGE,
    TRACK_DELTA_REASON, TRACK_MIN_DELTA,
};

/// Starting S_r when `sr` is free and not given: the paper's examples use 0.5-1.
pub const DEFAULT_SR_START: f64 = 1.0;
/// Starting D_r when `dr` is free and not given: a Péclet number S_r/D_r of 100, in the
/// range measured in experiments (section 2.3 quotes Pe > 10).
pub const DEFAULT_DR_START: f64 = 0.01;

/// The forward model a user names ([`Request::model`]); `None` there picks the default
/// ([`Request::model_kind`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelChoice {
    /// The exact non-diffuse solution (sections 5-6).
    Exact,
    /// The finite-volume solver with diffusion D_r.
    Fv,
    /// Front tracking.
    Track,
}

impl ModelChoice {
    /// The model's name (`exact`, `fv`, `track`), as [`ModelKind::name`] gives it.
    pub fn name(self) -> &'static str {
        match self {
            ModelChoice::Exact => "exact",
            ModelChoice::Fv => "fv",
            ModelChoice::Track => "track",
        }
    }
}

/// A fixed inflow profile as a front end gives it ([`Request::inflow`]): measured, or
/// known, and not fitted.
#[derive(Debug, Clone, PartialEq)]
pub enum InflowSource {
    /// An inflow file as `simulate` and `track` read it ([`Inflow::from_file`]): RON
    /// (`Homogeneous`, `Graded`, `Layers`, `Formula`), or for a name ending in `.csv` a
    /// table `psi,phi` or `z,phi` read with the request's `velocity` and `interpolation`.
    File(String),
    /// A table of samples phi(psi), read between them by the request's `interpolation`.
    Table {
        /// Depths psi, ascending from 0 to 1.
        psi: Vec<f64>,
        /// Concentrations in [0, 1].
        phi: Vec<f64>,
    },
    /// A table of samples phi(z) at heights z in [0, 1], mapped to psi by the request's
    /// `velocity` (4.2) and read by its `interpolation`.
    Heights {
        /// Heights z, ascending from 0 to 1.
        z: Vec<f64>,
        /// Concentrations in [0, 1].
        phi: Vec<f64>,
    },
    /// A profile built already.
    Profile(Inflow),
}

impl InflowSource {
    /// Whether the source is a table of samples (what `interpolation` applies to).
    pub fn is_table(&self) -> bool {
        match self {
            InflowSource::File(p) => p.to_ascii_lowercase().ends_with(".csv"),
            InflowSource::Table { .. } | InflowSource::Heights { .. } => true,
            InflowSource::Profile(_) => false,
        }
    }

    /// The profile and its name in messages (the file, or `table`).
    fn read(
        &self,
        velocity: Option<&VelocityProfile>,
        how: Interpolation,
    ) -> Result<(Inflow, String)> {
        Ok(match self {
            InflowSource::File(p) => (Inflow::from_file(p, velocity, how)?, p.clone()),
            InflowSource::Table { psi, phi } => (
                Inflow::Table(Table::new(psi.clone(), phi.clone(), how, "table")?),
                "table".into(),
            ),
            InflowSource::Heights { z, phi } => {
                let v = velocity.ok_or(Error::NeedsVelocity {
                    what: VelocityNeed::InflowHeights,
                })?;
                let t = Table::from_heights(z, phi.clone(), v, how, "table")?;
                (Inflow::Table(t), "table".into())
            }
            InflowSource::Profile(i) => (i.clone(), "profile".into()),
        })
    }
}

/// A fit as a user asks for it. Inputs left `None` take the documented defaults.
#[derive(Debug, Clone)]
pub struct Request {
    /// The flux family.
    pub family: FluxFamily,
    /// Family parameters set by the user (the starts of the free ones).
    pub settings: Vec<(String, f64)>,
    /// The free names: family parameters, `sr`, `dr`, `psi_a`, `phi0`.
    pub free: Vec<String>,
    /// Homogeneous inflow phi0 (5.1).
    pub phi0: Option<f64>,
    /// Normally graded inflow with the jump at psi_A (6.1).
    pub psi_a: Option<f64>,
    /// Normally graded inflow with the jump at depth z_A, mapped to psi_A by (4.2).
    pub z_a: Option<f64>,
    /// A fixed inflow profile (a table, layers, a formula), in place of `phi0`, `psi_a` or
    /// `z_a`: solved by the fv and track models only, with no inflow parameter to fit.
    pub inflow: Option<InflowSource>,
    /// How a tabulated `inflow` is read between its samples (linear if not given).
    pub interpolation: Option<Interpolation>,
    /// The velocity profile (for `z_a`, physical data and a table of heights).
    pub velocity: Option<VelocityProfile>,
    /// S_r, fixed or the start if free ([`DEFAULT_SR_START`] if free and not given).
    pub sr: Option<f64>,
    /// D_r, fixed or the start if free ([`DEFAULT_DR_START`] if free and not given; 0 if
    /// neither).
    pub dr: Option<f64>,
    /// The forward model; `None`: the default of [`Request::model_kind`].
    pub model: Option<ModelChoice>,
    /// Cells of the fv model.
    pub cells: usize,
    /// Node spacing of the track model ([`TRACK_DEFAULT_DELTA`] if not given).
    pub delta: Option<f64>,
    /// Half-width of the window a point datum averages over.
    pub point_window: f64,
}

/// What [`Request::setup`] gives: the problem, the value of every parameter (the starts of
/// the free ones) and the free names, ready for [`crate::Fit::new`].
#[derive(Debug)]
pub struct Setup {
    /// The problem.
    pub problem: Problem,
    /// Every parameter's value: family parameters, `sr`, `dr`, and the inflow's.
    pub values: BTreeMap<String, f64>,
    /// The free names, trimmed.
    pub free: Vec<String>,
}

impl Request {
    /// A request for `family` with no settings, no free names and no inflow, and the
    /// defaults for the rest.
    pub fn new(family: FluxFamily) -> Request {
        Request {
            family,
            settings: Vec::new(),
            free: Vec::new(),
            phi0: None,
            psi_a: None,
            z_a: None,
            inflow: None,
            interpolation: None,
            velocity: None,
            sr: None,
            dr: None,
            model: None,
            cells: FV_DEFAULT_CELLS,
            delta: None,
            point_window: crate::average::POINT_HALF_WIDTH,
        }
    }

    /// The same request for another `family` with the free names `free` (a compared family,
    /// [`crate::compare`]): the settings the family does not declare are dropped.
    pub fn for_family(&self, family: FluxFamily, free: Vec<String>) -> Request {
        let settings = self
            .settings
            .iter()
            .filter(|(n, _)| family.spec().parameters.contains_key(n))
            .cloned()
            .collect();
        Request {
            family,
            settings,
            free,
            ..self.clone()
        }
    }

    fn is_free(&self, name: &str) -> bool {
        self.free.iter().any(|f| f.trim() == name)
    }

    /// The forward model: the one named, or by default exact (the non-diffuse solutions
    /// of sections 5-6) when D_r is neither free nor given > 0, fv when it is, and for a
    /// fixed `inflow` profile, which the exact model does not solve, track (non-diffuse)
    /// or fv (diffuse). A non-diffuse model with D_r > 0, `delta` without the track model,
    /// or the exact model with `inflow` is an error.
    pub fn model_kind(&self) -> Result<ModelKind> {
        let dr_given = self.dr.filter(|&d| d > 0.0);
        let diffuse = self.is_free("dr") || dr_given.is_some();
        let choice = match (self.model, dr_given) {
            (Some(m @ (ModelChoice::Exact | ModelChoice::Track)), Some(dr)) => {
                return Err(Error::DiffuseNeedsFv {
                    model: m.name(),
                    dr,
                })
            }
            (Some(m), _) => m,
            (None, _) if diffuse => ModelChoice::Fv,
            (None, _) if self.inflow.is_some() => ModelChoice::Track,
            (None, _) => ModelChoice::Exact,
        };
        if self.delta.is_some() && choice != ModelChoice::Track {
            return Err(Error::DeltaNeedsTrack);
        }
        match choice {
            ModelChoice::Exact => Ok(ModelKind::Exact),
            ModelChoice::Fv => Ok(ModelKind::Fv { cells: self.cells }),
            ModelChoice::Track => {
                let delta = self.delta.unwrap_or(TRACK_DEFAULT_DELTA);
                // The fit's own floor first (far above the memory cap of a single track
                // solve), then track's check of (0, 0.1] and NaN.
                if delta < TRACK_MIN_DELTA {
                    return Err(Error::OutOfRange {
                        field: "delta",
                        value: delta,
                        range: TRACK_DELTA_RANGE,
                        reason: TRACK_DELTA_REASON,
                    });
                }
                segflux_track::node_intervals(delta)?;
                Ok(ModelKind::Track { delta })
            }
        }
    }

    /// The problem and the starting values. The checks run in the order that explains a
    /// mistake best: an unknown free name first (a misspelt `gama` can be why `sr` looks
    /// missing), then S_r, the inflow, the window and the model.
    pub fn setup(&self) -> Result<Setup> {
        let free: Vec<String> = self.free.iter().map(|s| s.trim().to_string()).collect();
        let kind = if self.phi0.is_some() {
            InflowKind::Homogeneous
        } else {
            InflowKind::Graded
        };
        let names = Problem::new(self.family.clone(), kind, None, ModelKind::Exact);
        for name in free
            .iter()
            .filter(|n| !matches!(n.as_str(), "psi_a" | "phi0"))
        {
            free_parameter(&names, name, 1.0)?;
        }
        let mut values = self.family.resolve(&self.settings)?;
        let sr = match self.sr {
            Some(s) => s,
            None if self.is_free("sr") => DEFAULT_SR_START,
            None => return Err(Error::SrRequired),
        };
        values.insert("sr".into(), sr);
        let dr = match self.dr {
            Some(d) => d,
            None if self.is_free("dr") => DEFAULT_DR_START,
            None => 0.0,
        };
        values.insert("dr".into(), dr);
        if self.interpolation.is_some() && !self.inflow.as_ref().is_some_and(|i| i.is_table()) {
            return Err(Error::InterpolationNeedsTable);
        }
        let inflow = match (self.phi0, self.psi_a, self.z_a, &self.inflow) {
            (None, None, None, Some(source)) => {
                let how = self.interpolation.unwrap_or_default();
                let (profile, name) = source.read(self.velocity.as_ref(), how)?;
                InflowKind::given(profile, &name)?
            }
            (Some(phi0), None, None, None) => {
                values.insert("phi0".into(), phi0);
                InflowKind::Homogeneous
            }
            (None, Some(psi_a), None, None) => {
                values.insert("psi_a".into(), psi_a);
                InflowKind::Graded
            }
            (None, None, Some(z_a), None) => {
                let v = self.velocity.as_ref().ok_or(Error::NeedsVelocity {
                    what: VelocityNeed::ZA,
                })?;
                if !(z_a > 0.0 && z_a < 1.0) {
                    return Err(Error::OutOfRange {
                        field: "z_a",
                        value: z_a,
                        range: "(0, 1)",
                        reason: "a depth strictly inside the flow",
                    });
                }
                values.insert("psi_a".into(), v.psi(z_a));
                InflowKind::Graded
            }
            (a, b, c, d) => {
                let given =
                    [a, b, c].iter().filter(|v| v.is_some()).count() + usize::from(d.is_some());
                return Err(Error::InflowChoice { given });
            }
        };
        if !(self.point_window >= 0.0 && self.point_window < 0.5) {
            return Err(Error::OutOfRange {
                field: "point_window",
                value: self.point_window,
                range: "[0, 0.5)",
                reason: "a half-width within the depth",
            });
        }
        let model = self.model_kind()?;
        let mut problem = Problem::new(self.family.clone(), inflow, self.velocity.clone(), model);
        problem.point_half_width = self.point_window;
        problem.check_model()?;
        // Every free name against the problem's own inflow (`psi_a` with `phi0`, or either
        // with a fixed profile).
        for name in &free {
            free_parameter(&problem, name, 1.0)?;
        }
        Ok(Setup {
            problem,
            values,
            free,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cubic() -> Request {
        let mut r = Request::new(FluxFamily::load("cubic").unwrap());
        r.free = vec!["gamma".into(), " sr".into()];
        r.psi_a = Some(0.3);
        r
    }

    #[test]
    fn defaults_and_model_rule() {
        let s = cubic().setup().unwrap();
        assert_eq!(s.free, ["gamma", "sr"]);
        assert_eq!(s.values["sr"].to_bits(), DEFAULT_SR_START.to_bits());
        assert_eq!(s.values["dr"].to_bits(), 0f64.to_bits());
        assert_eq!(s.problem.model, ModelKind::Exact);
        let mut r = cubic();
        r.free.push("dr".into());
        let s = r.setup().unwrap();
        assert_eq!(s.values["dr"].to_bits(), DEFAULT_DR_START.to_bits());
        assert_eq!(
            s.problem.model,
            ModelKind::Fv {
                cells: FV_DEFAULT_CELLS
            }
        );
        r.model = Some(ModelChoice::Track);
        r.dr = Some(0.1);
        assert_eq!(
            r.setup().unwrap_err(),
            Error::DiffuseNeedsFv {
                model: "track",
                dr: 0.1
            }
        );
    }

    #[test]
    fn errors_in_the_library_words() {
        let mut r = cubic();
        r.free = vec!["gama".into()];
        let e = r.setup().unwrap_err().to_string();
        assert!(e.contains("`gama` is not a parameter"), "{e}");
        let mut r = cubic();
        r.free = vec!["gamma".into()];
        assert_eq!(
            r.setup().unwrap_err().to_string(),
            "sr is required unless sr is free"
        );
        let mut r = cubic();
        r.phi0 = Some(0.5);
        assert_eq!(
            r.setup().unwrap_err().to_string(),
            "give exactly one inflow (2 given): phi0 (homogeneous), psi_a or z_a (graded), or \
             inflow (a fixed profile: a table, layers or a formula)"
        );
        let mut r = cubic();
        r.delta = Some(0.01);
        assert_eq!(
            r.setup().unwrap_err().to_string(),
            "delta is the node spacing of front tracking: it needs model `track`"
        );
        let mut r = cubic();
        r.model = Some(ModelChoice::Track);
        r.delta = Some(1e-6);
        let e = r.setup().unwrap_err().to_string();
        assert!(
            e.starts_with("delta = 0.000001 must lie in [1/65536, 0.1]"),
            "{e}"
        );
        let mut r = cubic();
        r.psi_a = None;
        r.z_a = Some(0.3);
        assert_eq!(
            r.setup().unwrap_err().to_string(),
            "z_a needs a velocity profile (velocity) to map z_A to psi_A by (4.2)"
        );
        // A naming of a front end writes the inputs its way.
        let flags = |f: &str| format!("<{}>", f.replace('_', "-"));
        assert_eq!(
            r.setup().unwrap_err().message_with(&flags),
            "<z-a> needs a velocity profile (<velocity>) to map z_A to psi_A by (4.2)"
        );
    }

    fn layered() -> Request {
        let mut r = Request::new(FluxFamily::load("cubic").unwrap());
        r.free = vec!["gamma".into()];
        r.sr = Some(0.5);
        r.inflow = Some(InflowSource::Profile(Inflow::Layers(vec![
            segflux_generic::Layer { top: 0.4, phi: 1.0 },
            segflux_generic::Layer { top: 1.0, phi: 0.2 },
        ])));
        r
    }

    /// A fixed profile: track by default (non-diffuse), fv when D_r is free or > 0, no
    /// inflow parameter among the values.
    #[test]
    fn given_inflow_model_rule() {
        let s = layered().setup().unwrap();
        assert_eq!(
            s.problem.model,
            ModelKind::Track {
                delta: TRACK_DEFAULT_DELTA
            }
        );
        assert!(matches!(s.problem.inflow, InflowKind::Given(_)));
        assert!(!s.values.contains_key("psi_a") && !s.values.contains_key("phi0"));
        let mut r = layered();
        r.delta = Some(1.0 / 256.0);
        assert_eq!(
            r.setup().unwrap().problem.model,
            ModelKind::Track { delta: 1.0 / 256.0 }
        );
        let mut r = layered();
        r.free.push("dr".into());
        assert_eq!(
            r.setup().unwrap().problem.model,
            ModelKind::Fv {
                cells: FV_DEFAULT_CELLS
            }
        );
        let mut r = layered();
        r.inflow = Some(InflowSource::Table {
            psi: vec![0.0, 0.5, 1.0],
            phi: vec![0.9, 0.5, 0.1],
        });
        r.interpolation = Some(Interpolation::Constant);
        let s = r.setup().unwrap();
        let InflowKind::Given(g) = &s.problem.inflow else {
            panic!("a given inflow")
        };
        assert_eq!(g.source(), "table");
        assert!(
            matches!(g.inflow(), Inflow::Table(t) if t.interpolation() == Interpolation::Constant)
        );
    }

    /// Each error of a fixed profile, in the library's words.
    #[test]
    fn given_inflow_errors() {
        let mut r = layered();
        r.model = Some(ModelChoice::Exact);
        assert_eq!(
            r.setup().unwrap_err(),
            Error::ExactGivenInflow {
                source_name: "profile".into()
            }
        );
        let e = r.setup().unwrap_err().to_string();
        assert!(
            e.starts_with("the exact model solves the homogeneous (phi0) and graded (psi_a)")
                && e.ends_with("use model `fv` or model `track`"),
            "{e}"
        );
        for name in ["psi_a", "phi0"] {
            let mut r = layered();
            r.free = vec![name.into()];
            assert_eq!(
                r.setup().unwrap_err(),
                Error::GivenInflowNotFree { name: name.into() }
            );
        }
        let mut r = layered();
        r.interpolation = Some(Interpolation::Linear);
        assert_eq!(r.setup().unwrap_err(), Error::InterpolationNeedsTable);
        let mut r = cubic();
        r.interpolation = Some(Interpolation::Linear);
        assert_eq!(r.setup().unwrap_err(), Error::InterpolationNeedsTable);
        let mut r = layered();
        r.psi_a = Some(0.5);
        assert_eq!(r.setup().unwrap_err(), Error::InflowChoice { given: 2 });
        let mut r = layered();
        r.inflow = Some(InflowSource::Heights {
            z: vec![0.0, 1.0],
            phi: vec![1.0, 0.0],
        });
        let e = r.setup().unwrap_err();
        assert_eq!(
            e,
            Error::NeedsVelocity {
                what: VelocityNeed::InflowHeights
            }
        );
        r.velocity = Some(VelocityProfile::parse("bagnold").unwrap());
        r.setup().unwrap();
        let mut r = layered();
        r.inflow = Some(InflowSource::Table {
            psi: vec![0.0, 0.6, 0.5, 1.0],
            phi: vec![0.5; 4],
        });
        let e = r.setup().unwrap_err().to_string();
        assert!(e.contains("psi must ascend"), "{e}");
        let mut r = layered();
        r.inflow = Some(InflowSource::Profile(Inflow::Formula("2 + psi".into())));
        let e = r.setup().unwrap_err().to_string();
        assert!(e.contains("[0, 1]"), "{e}");
        r.inflow = Some(InflowSource::Profile(Inflow::Formula(
            "0.5 + 0.4 * psi".into(),
        )));
        r.setup().unwrap();
        // A problem built in code with the exact model refuses the profile too.
        let s = layered().setup().unwrap();
        let exact = s.problem.with_model(ModelKind::Exact);
        assert!(matches!(
            exact.check_model(),
            Err(Error::ExactGivenInflow { .. })
        ));
    }

    #[test]
    fn compared_family_drops_undeclared_settings() {
        let mut r = cubic();
        r.settings = vec![("gamma".into(), 0.5)];
        let q = r.for_family(FluxFamily::load("quadratic").unwrap(), vec!["sr".into()]);
        assert!(q.settings.is_empty());
        assert_eq!(q.psi_a, Some(0.3));
    }
}
