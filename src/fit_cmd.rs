//! `segflux fit`: flux parameters, S_r, D_r and the inflow from measurements (segflux-fit).
//!
//! ```text
//! segflux fit --flux F [--set k=v]... --free NAME[,NAME]... (--profiles CSV | --observables CSV)
//!             (--phi0 X | --psi-a X | --z-a Z --velocity V | --inflow FILE
//!              [--interpolation linear|constant]) [--sr S] [--dr D]
//!             [--model exact|fv|track] [--delta D] [--compare F1,F2,...] [--plot FILE.svg]
//!             [--json]
//! ```
//! JSON keys: `parameters` {name: {`value`, `stderr`, `interval`: [lo, hi]}} (an end is
//! `null` where the profile likelihood stays within its threshold up to a bound, across a
//! flat valley or to where the model fails: the interval is one-sided; a warning says
//! which), `chi2`, `dof`,
//! `regime`, `warnings`, `aic`, `bic`; with `--compare`, `ranking` (list of {`flux`, `aic`,
//! `bic`, `parameters`}), best first by AIC. Also `reduced_chi2`, `correlation`
//! ({`names`, `matrix`}), `n_data`, `sigma` (`given` or `estimated`), `model`, `values`
//! (every parameter at the optimum, free and fixed), and `flux`, the fitted member as
//! `{"family", "parameters"}` like every other command (also in each `ranking` entry).

use clap::{ArgGroup, Args, ValueEnum};
use serde_json::{json, Map, Value};

use segflux_fit::{
    compare::{free_names, CompareSpec},
    data::{read_observables, read_profiles, Sample},
    Data, Fit, FitResult, InflowSource, ModelChoice, Problem, Request,
};
use segflux_generic::{FluxFamily, VelocityProfile};

use crate::output::{flux_json, num, opt};

/// Forward model names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ModelArg {
    /// The exact non-diffuse solution (sections 5-6).
    Exact,
    /// The finite-volume solver with diffusion D_r.
    Fv,
    /// Front tracking.
    Track,
}

/// `segflux fit ...`.
#[derive(Args)]
#[command(group(ArgGroup::new("data").required(true).args(["profiles", "observables"])))]
#[command(group(ArgGroup::new("inflow_kind").required(true).args(["phi0", "psi_a", "z_a", "inflow"])))]
pub struct FitArgs {
    #[command(flatten)]
    pub flux: crate::flux_arg::FluxSource,
    /// Set a family parameter, NAME=VALUE (repeatable); free ones start from it.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// The free parameters: family parameters, sr, dr, psi_a, phi0 (comma-separated).
    #[arg(long, value_delimiter = ',', required = true)]
    pub free: Vec<String>,
    /// Concentration profiles: CSV xi,psi,phi or x,z,phi (psi_lo,psi_hi / z_lo,z_hi for
    /// bins), optional sigma.
    #[arg(long, value_name = "CSV")]
    pub profiles: Option<String>,
    /// Observables: CSV name,value[,sigma] (B.xi, C.xi, G.xi, xi_f, phi_f, C.xi/B.xi, ...).
    #[arg(long, value_name = "CSV")]
    pub observables: Option<String>,
    /// Homogeneous inflow phi0 in (0, 1), (5.1) (the start if phi0 is free).
    #[arg(long, allow_hyphen_values = true)]
    pub phi0: Option<f64>,
    /// Normally graded inflow with the jump at psi_A in (0, 1), (6.1).
    #[arg(long = "psi-a", allow_hyphen_values = true)]
    pub psi_a: Option<f64>,
    /// Normally graded inflow with the jump at depth z_A, mapped to psi_A through
    /// --velocity by (4.2).
    #[arg(long = "z-a", allow_hyphen_values = true, requires = "velocity")]
    pub z_a: Option<f64>,
    /// A fixed, measured inflow profile, read as `simulate` and `track` read it: a RON file
    /// (Homogeneous, Graded, Layers, Formula) or a CSV table psi,phi (or z,phi with
    /// --velocity). Solved by the fv and track models (the default: track, or fv when D_r is
    /// free or > 0); psi_a and phi0 cannot be free.
    #[arg(long, value_name = "FILE")]
    pub inflow: Option<String>,
    /// How a CSV inflow table is read between its samples: linear, or constant (each value
    /// holds up to the next sample) [default: linear].
    #[arg(long, value_enum)]
    pub interpolation: Option<crate::simulate_cmd::InterpolationArg>,
    /// Velocity profile (bagnold, plug, exponential:BETA, linear:SLIP, or a RON file): maps
    /// z to psi for --z-a, a z,phi inflow table and physical (x, z) data; the FV model
    /// marches on cells uniform in z.
    #[arg(long)]
    pub velocity: Option<String>,
    /// Segregation number S_r > 0 (fixed, or the start if sr is free).
    #[arg(long, allow_hyphen_values = true)]
    pub sr: Option<f64>,
    /// Diffusive-remixing number D_r >= 0 (fixed, or the start if dr is free).
    #[arg(long, allow_hyphen_values = true)]
    pub dr: Option<f64>,
    /// Forward model (default: exact, or fv when D_r is free or given > 0; with --inflow,
    /// track, or fv when D_r is free or given > 0).
    #[arg(long, value_enum)]
    pub model: Option<ModelArg>,
    /// Node spacing of F_delta for --model track, in [1/65536, 0.1] (default 1/1024).
    #[arg(long, allow_hyphen_values = true)]
    pub delta: Option<f64>,
    /// Cells across the depth of the FV model.
    #[arg(long, default_value_t = segflux_fit::model::FV_DEFAULT_CELLS)]
    pub cells: usize,
    /// Also fit these families to the same data and rank all by AIC and BIC. Each frees
    /// the problem's names in --free (sr, dr, psi_a, phi0) and, when --free names a shape
    /// parameter of --flux, every parameter it declares itself; FAMILY:NAME+NAME frees
    /// exactly those of its parameters (FAMILY: none).
    #[arg(long, value_delimiter = ',', value_name = "FAMILY[:NAME+NAME]")]
    pub compare: Vec<String>,
    /// Draw the data with their error bars against the fitted model, with the residuals
    /// per station; the format is the file's extension: .svg, .png or .pdf.
    #[arg(long, value_name = "FILE.svg|FILE.png|FILE.pdf")]
    pub plot: Option<std::path::PathBuf>,
    /// Half-width of the window a point datum averages over (a probe of finite size); 0,
    /// the default, compares each point with the model's value at its depth.
    #[arg(long = "point-window", default_value_t = segflux_fit::average::POINT_HALF_WIDTH)]
    pub point_window: f64,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

type BoxError = Box<dyn std::error::Error>;

/// The library's request for `args` with the family `flux` (the defaults, the model rule
/// and the checks are segflux-fit's, [`segflux_fit::Request`]).
fn request(args: &FitArgs, velocity: &Option<VelocityProfile>) -> Result<Request, BoxError> {
    let family = args.flux.family(&args.set)?;
    let mut r = Request::new(family);
    r.settings = r.family.parse_settings(&args.set)?;
    r.free = args.free.clone();
    r.phi0 = args.phi0;
    r.psi_a = args.psi_a;
    r.z_a = args.z_a;
    r.inflow = args.inflow.clone().map(InflowSource::File);
    r.interpolation = args.interpolation.map(Into::into);
    r.velocity = velocity.clone();
    r.sr = args.sr;
    r.dr = args.dr;
    r.model = args.model.map(|m| match m {
        ModelArg::Exact => ModelChoice::Exact,
        ModelArg::Fv => ModelChoice::Fv,
        ModelArg::Track => ModelChoice::Track,
    });
    r.cells = args.cells;
    r.delta = args.delta;
    r.point_window = args.point_window;
    Ok(r)
}

fn read_data(args: &FitArgs) -> Result<Data, BoxError> {
    Ok(match (&args.profiles, &args.observables) {
        (Some(p), _) => Data::Profiles(read_profiles(p)?),
        (_, Some(o)) => Data::Observables(read_observables(o)?),
        _ => return Err("one of --profiles, --observables is required".into()),
    })
}

fn parameters_json(r: &FitResult) -> Value {
    let mut m = Map::new();
    for e in &r.parameters {
        m.insert(
            e.name.clone(),
            json!({
                "value": num(e.value),
                "stderr": opt(e.stderr),
                "interval": e.interval.map_or(Value::Null, |iv| {
                    let (a, b) = iv.ends();
                    json!([opt(a), opt(b)])
                }),
            }),
        );
    }
    Value::Object(m)
}

/// Run `segflux fit`.
pub fn fit(args: &FitArgs) -> Result<String, BoxError> {
    // The figure's format comes from its extension: refused before the fit runs.
    if let Some(path) = &args.plot {
        segflux_plot::Format::from_path(path)?;
    }
    let velocity = args
        .velocity
        .as_deref()
        .map(VelocityProfile::parse)
        .transpose()?;
    let data = read_data(args)?;
    let req = request(args, &velocity)?;
    let s = req.setup()?;
    // --compare: each family with its own free names (segflux_fit::compare), checked before
    // the fits run.
    let main_free: Vec<String> = args.free.iter().map(|n| n.trim().to_string()).collect();
    let mut compared: Vec<(String, Vec<String>)> = Vec::new();
    for spec in &args.compare {
        if spec.trim().is_empty() {
            continue;
        }
        let c = CompareSpec::parse(spec).map_err(|e| format!("--compare {spec}: {e}"))?;
        let family =
            FluxFamily::load(&c.family).map_err(|e| format!("--compare {}: {e}", c.family))?;
        let free = free_names(&s.problem.family, &family, &main_free, c.shape.as_deref())
            .map_err(|e| format!("--compare {spec}: {e}"))?;
        if c.family != args.flux.name() && !compared.iter().any(|(n, _)| *n == c.family) {
            compared.push((c.family, free));
        }
    }
    let f = Fit::new(&s.problem, &data, s.values.clone(), &s.free)?;
    let result = f.run()?;
    let mut warnings = result.warnings.clone();
    let identity = flux_json(&s.problem.flux(&result.values)?);
    let mut ranking: Vec<(String, FitResult, Value)> = vec![(
        args.flux.name().to_string(),
        result.clone(),
        identity.clone(),
    )];
    for (other, free) in compared {
        let run = FluxFamily::load(&other)
            .map_err(BoxError::from)
            .and_then(|family| {
                let o = req.for_family(family, free).setup()?;
                let mut f = Fit::new(&o.problem, &data, o.values.clone(), &o.free)?;
                f.intervals = false;
                let r = f.run()?;
                let id = flux_json(&o.problem.flux(&r.values)?);
                Ok((r, id))
            });
        match run {
            Ok((r, id)) => ranking.push((other, r, id)),
            Err(e) => warnings.push(format!("--compare {other}: {}", crate::flags::message(&*e))),
        }
    }
    let key = |r: &FitResult| {
        (
            r.aic.unwrap_or(f64::INFINITY),
            r.bic.unwrap_or(f64::INFINITY),
        )
    };
    ranking.sort_by(|a, b| {
        let (ka, kb) = (key(&a.1), key(&b.1));
        ka.0.total_cmp(&kb.0).then(ka.1.total_cmp(&kb.1))
    });
    if let Some(path) = &args.plot {
        let figure = fit_figure(&s.problem, &data, &result)?;
        let out = segflux_plot::Output::default();
        let scene = segflux_plot::fit_scene(&figure, &out.opts)?;
        segflux_plot::save_file(&scene, path, &out)?;
    }
    let names: Vec<String> = result.parameters.iter().map(|e| e.name.clone()).collect();
    if args.json {
        let mut out = json!({
            "flux": identity,
            "model": s.problem.model.name(),
            "parameters": parameters_json(&result),
            "chi2": num(result.chi2),
            "dof": result.dof,
            "reduced_chi2": opt(result.reduced_chi2()),
            "regime": result.regime,
            "warnings": warnings,
            "aic": opt(result.aic),
            "bic": opt(result.bic),
            "n_data": result.n,
            "sigma": if result.sigma_known { "given" } else { "estimated" },
            "correlation": result.correlation.as_ref().map_or(Value::Null, |c| json!({
                "names": names,
                "matrix": c.iter().map(|row| row.iter().map(|x| num(*x)).collect::<Vec<_>>()).collect::<Vec<_>>(),
            })),
            "values": result.values.iter().map(|(k, v)| (k.clone(), num(*v))).collect::<Map<_, _>>(),
        });
        if !args.compare.is_empty() {
            out["ranking"] = Value::Array(
                ranking
                    .iter()
                    .map(|(_, r, id)| {
                        json!({
                            "flux": id,
                            "aic": opt(r.aic),
                            "bic": opt(r.bic),
                            "chi2": num(r.chi2),
                            "parameters": parameters_json(r),
                        })
                    })
                    .collect(),
            );
        }
        return Ok(format!("{}\n", serde_json::to_string_pretty(&out)?));
    }
    let mut t = String::new();
    let what = match &data {
        Data::Profiles(p) => format!("{} profile values from {}", p.rows.len(), p.file),
        Data::Observables(o) => format!("{} observables from {}", o.rows.len(), o.file),
    };
    t.push_str(&format!(
        "fit of {} ({} model) to {what}\n",
        args.flux.name(),
        s.problem.model.name()
    ));
    if let segflux_fit::InflowKind::Given(g) = &s.problem.inflow {
        t.push_str(&format!("inflow: {} (fixed)\n", g.source()));
    }
    let w = names.iter().map(|n| n.len()).max().unwrap_or(0);
    for e in &result.parameters {
        let se = e.stderr.map_or("-".to_string(), |s| format!("{s:.4e}"));
        let iv = e.interval.map_or("-".to_string(), |iv| {
            let (a, b) = iv.ends();
            format!("[{}, {}]", fmt_end(a), fmt_end(b))
        });
        t.push_str(&format!(
            "  {:w$} = {:<12.6}  stderr {se:<11}  95 % interval {iv}\n",
            e.name, e.value
        ));
    }
    let fixed: Vec<String> = result
        .values
        .iter()
        .filter(|(k, _)| !names.contains(k))
        .map(|(k, v)| format!("{k} = {v}"))
        .collect();
    t.push_str(&format!("fixed: {}\n", fixed.join(", ")));
    t.push_str(&format!(
        "chi2 = {:.6}, dof = {}, reduced chi2 = {}  (sigma {})\n",
        result.chi2,
        result.dof,
        result
            .reduced_chi2()
            .map_or("-".into(), |x| format!("{x:.4}")),
        if result.sigma_known {
            "given"
        } else {
            "estimated from the residuals"
        }
    ));
    t.push_str(&format!(
        "AIC = {}, BIC = {}\n",
        result.aic.map_or("-".into(), |x| format!("{x:.4}")),
        result.bic.map_or("-".into(), |x| format!("{x:.4}"))
    ));
    t.push_str(&format!(
        "regime: {}\n",
        result.regime.as_deref().unwrap_or("-")
    ));
    if let Some(c) = &result.correlation {
        if c.len() > 1 {
            t.push_str("correlation:\n");
            for (i, row) in c.iter().enumerate() {
                let cells: Vec<String> = row.iter().map(|x| format!("{x:+.3}")).collect();
                t.push_str(&format!("  {:w$}  {}\n", names[i], cells.join("  ")));
            }
        }
    }
    if !args.compare.is_empty() {
        t.push_str("ranking (best first by AIC):\n");
        for (i, (n, r, _)) in ranking.iter().enumerate() {
            let ps: Vec<String> = r
                .parameters
                .iter()
                .map(|e| format!("{} = {:.6}", e.name, e.value))
                .collect();
            t.push_str(&format!(
                "  {}. {n}: AIC = {}, BIC = {}, chi2 = {:.4}; {}\n",
                i + 1,
                r.aic.map_or("-".into(), |x| format!("{x:.4}")),
                r.bic.map_or("-".into(), |x| format!("{x:.4}")),
                r.chi2,
                ps.join(", ")
            ));
        }
    }
    for wn in &warnings {
        t.push_str(&format!("warning: {wn}\n"));
    }
    Ok(t)
}

/// An interval end for the text output: "open" where the profile likelihood does not
/// close (a warning says why).
fn fmt_end(x: Option<f64>) -> String {
    x.map_or("open".into(), |x| format!("{x:.6}"))
}

/// Points of each model curve in the plot.
pub const PLOT_SAMPLES: usize = 101;

/// The data of the `--plot` figure: each datum with the fitted model's value for it, the
/// model's profile at each station, and the fitted values.
fn fit_figure(
    problem: &Problem,
    data: &Data,
    fit: &FitResult,
) -> Result<segflux_plot::FitPlot, BoxError> {
    use segflux_plot::fit::{FitData, ObservableDatum, ProfileDatum, Station};
    let data = match data {
        Data::Profiles(p) => {
            let (xis, curves) = curve_data(data).ok_or("no profiles")?;
            let model = problem.predict(&fit.values, &curves)?.values;
            let stations = xis
                .iter()
                .enumerate()
                .map(|(k, &xi)| Station {
                    xi,
                    data: p
                        .rows
                        .iter()
                        .zip(&fit.model)
                        .filter(|(r, _)| r.xi.to_bits() == xi.to_bits())
                        .map(|(r, &m)| ProfileDatum {
                            depth: match r.sample {
                                Sample::Point(d) => (d, d),
                                Sample::Bin { lo, hi } => (lo, hi),
                            },
                            phi: r.phi,
                            sigma: r.sigma,
                            model: m,
                        })
                        .collect(),
                    curve: (0..PLOT_SAMPLES)
                        .map(|i| {
                            (
                                i as f64 / (PLOT_SAMPLES - 1) as f64,
                                model[k * PLOT_SAMPLES + i],
                            )
                        })
                        .collect(),
                })
                .collect();
            FitData::Profiles {
                physical: p.physical,
                stations,
            }
        }
        Data::Observables(o) => FitData::Observables(
            o.rows
                .iter()
                .zip(&fit.model)
                .map(|(r, &m)| ObservableDatum {
                    name: r.name.clone(),
                    value: r.value,
                    sigma: r.sigma,
                    model: m,
                })
                .collect(),
        ),
    };
    // Without sigmas the fit estimates the noise as sqrt(chi2 / dof).
    let noise = (!fit.sigma_known && fit.dof > 0)
        .then(|| (fit.chi2 / fit.dof as f64).sqrt())
        .filter(|s| s.is_finite() && *s > 0.0);
    Ok(segflux_plot::FitPlot {
        family: problem.family.name().to_string(),
        parameters: fit
            .parameters
            .iter()
            .map(|e| (e.name.clone(), e.value))
            .collect(),
        chi2: fit.chi2,
        dof: fit.dof,
        noise,
        data,
    })
}

/// Data for the plotted model curves: `PLOT_SAMPLES` points per station of `data`.
fn curve_data(data: &Data) -> Option<(Vec<f64>, Data)> {
    let Data::Profiles(p) = data else {
        return None;
    };
    let mut xis: Vec<f64> = p.rows.iter().map(|r| r.xi).collect();
    xis.sort_by(f64::total_cmp);
    xis.dedup();
    let rows = xis
        .iter()
        .flat_map(|&xi| {
            (0..PLOT_SAMPLES).map(move |i| segflux_fit::Measurement {
                xi,
                sample: Sample::Point(i as f64 / (PLOT_SAMPLES - 1) as f64),
                phi: 0.0,
                sigma: None,
                line: 0,
            })
        })
        .collect();
    Some((
        xis,
        Data::Profiles(segflux_fit::Profiles {
            file: p.file.clone(),
            physical: p.physical,
            rows,
        }),
    ))
}
