//! The figure of a fit: measured data with their error bars against the fitted model, and
//! the normalised residuals (data − model)/σ beside them.
//!
//! The input is plain data ([`FitPlot`]): the front end evaluates the fitted model at each
//! datum and along a curve per station, and this module only draws. Profiles are drawn as
//! the paper draws concentration profiles, phi across and depth (psi, or z in physical
//! space) up: one panel per station with the data (rings, ±σ bars across, a bin's depth
//! interval as a bar up) and the model curve, and beside it a narrow panel of the
//! residuals on the same depth axis, with the ±2 lines. Observables (distances such as
//! xi_B, concentrations, ratios) are drawn as fitted against measured value about the
//! diagonal, with their residuals beside them. The legend sits below the panels, so it
//! never covers a curve.

use crate::draw::Options;
use crate::plots::page_width;
use crate::scene::{
    weight, Anchor, Axis, Dash, Key, Panel, Rect, Scene, Shape, Stroke, BLACK, COLUMN_WIDTH_CM,
    FULL_WIDTH_CM, GREY,
};
use crate::{Error, Result};

/// One datum of a measured profile, with the fitted model's value for it.
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileDatum {
    /// Depth of the datum (psi, or z in physical space): `(d, d)` for a point value,
    /// `(lo, hi)` for the average over a bin.
    pub depth: (f64, f64),
    /// Measured concentration.
    pub phi: f64,
    /// Its standard deviation, if the data give one.
    pub sigma: Option<f64>,
    /// The fitted model's value for this datum (the bin average for a bin).
    pub model: f64,
}

/// The data and the fitted profile at one downstream station.
#[derive(Debug, Clone, PartialEq)]
pub struct Station {
    /// The station (xi, or x in physical space).
    pub xi: f64,
    /// The data at this station.
    pub data: Vec<ProfileDatum>,
    /// The fitted model's profile, as (depth, phi) points ascending in depth.
    pub curve: Vec<(f64, f64)>,
}

/// One measured observable with the fitted model's value.
#[derive(Debug, Clone, PartialEq)]
pub struct ObservableDatum {
    /// Its name (`B.xi`, `phi_f`, ...).
    pub name: String,
    /// Measured value.
    pub value: f64,
    /// Its standard deviation, if the data give one.
    pub sigma: Option<f64>,
    /// The fitted model's value.
    pub model: f64,
}

/// What was fitted.
#[derive(Debug, Clone, PartialEq)]
pub enum FitData {
    /// Concentration profiles at stations.
    Profiles {
        /// Depth z and station x are physical (mapped through a velocity profile);
        /// otherwise psi and xi.
        physical: bool,
        /// The stations, in the order to draw.
        stations: Vec<Station>,
    },
    /// Scalar observables.
    Observables(Vec<ObservableDatum>),
}

/// A fit to draw: the data with the model's values, and the words of the legend.
#[derive(Debug, Clone, PartialEq)]
pub struct FitPlot {
    /// The flux family fitted (its name).
    pub family: String,
    /// The fitted values of the free parameters, by the library's names (`gamma`, `sr`,
    /// `psi_a`, ...), in the order to show.
    pub parameters: Vec<(String, f64)>,
    /// chi^2 at the optimum.
    pub chi2: f64,
    /// Degrees of freedom.
    pub dof: i64,
    /// The noise estimated from the residuals, used for the data without a sigma (None:
    /// not estimable, e.g. dof = 0; residuals are then drawn unscaled).
    pub noise: Option<f64>,
    /// The data and the model.
    pub data: FitData,
}

/// Residuals of this size (in σ) are marked by dotted lines: about 95 % of the residuals
/// of a correct model with Gaussian errors lie within them.
pub const RESIDUAL_BAND: f64 = 2.0;
/// The residual axis reaches at least this far (in σ) either way, so a good fit does not
/// look as scattered as a bad one.
const RESIDUAL_MIN_RANGE: f64 = 3.0;
/// Fraction of the data range added at each end of an axis, so no marker sits on a frame.
const PAD: f64 = 0.05;
/// The residual panel's share of a station's width.
const RESIDUAL_SHARE: f64 = 0.34;
/// Height / width of a station's cell.
const CELL_ASPECT: f64 = 0.78;
/// Height / width of a panel of observables.
const OBSERVABLE_ASPECT: f64 = 0.9;
/// Stations per row: two pairs of panels fit a 13 cm page with their tick labels readable.
const COLUMNS: usize = 2;
/// Half height of an error bar's caps, as a fraction of the vertical axis: the bars of
/// the usual few-percent sigmas are about as long as a marker is wide, and the caps make
/// them visible beside it.
const CAP: f64 = 0.012;

/// A horizontal ±`e` bar through `at` with caps of half height `cap` (data units).
fn error_bar(p: &mut Panel, at: (f64, f64), e: f64, cap: f64, s: Stroke) {
    let (x, y) = at;
    p.line(vec![(x - e, y), (x + e, y)], s);
    for end in [x - e, x + e] {
        p.line(vec![(end, y - cap), (end, y + cap)], s);
    }
}

/// Marker radius of a datum, in the style's marker size: small enough that a ±σ bar of
/// 2 % of the concentration axis shows beside it.
const MARKER: f64 = 0.75;
/// Colour of the model curves: the deep blue of the concentration map's pure small
/// particles, which reads against the black data and in greyscale.
const MODEL_COLOR: crate::scene::Rgba = crate::palette::PURE_SMALL;

/// The markup of a parameter name: Greek letters as symbols, indices as subscripts
/// (`gamma` is `$γ$`, `psi_a` is `$ψ_A$`, `sr` is `$S_r$`).
pub fn parameter_markup(name: &str) -> String {
    format!("${}$", parameter_math(name))
}

/// [`parameter_markup`] without the `$` around it.
fn parameter_math(name: &str) -> String {
    let greek = |s: &str| -> Option<&'static str> {
        Some(match s {
            "alpha" => "α",
            "beta" => "β",
            "gamma" => "γ",
            "delta" => "δ",
            "epsilon" => "ε",
            "kappa" => "κ",
            "lambda" => "λ",
            "mu" => "μ",
            "nu" => "ν",
            "phi" => "φ",
            "psi" => "ψ",
            "sigma" => "σ",
            "theta" => "θ",
            "xi" => "ξ",
            _ => return None,
        })
    };
    let body = match name {
        "sr" => "S_r".to_string(),
        "dr" => "D_r".to_string(),
        "psi_a" => "ψ_A".to_string(),
        "z_a" => "z_A".to_string(),
        "phi0" => "φ_0".to_string(),
        other => match other.split_once('_') {
            Some((a, b)) if !b.is_empty() => {
                format!("{}_{{{}}}", greek(a).unwrap_or(a), greek(b).unwrap_or(b))
            }
            _ => {
                let digits = other.trim_start_matches(|c: char| !c.is_ascii_digit());
                let head = &other[..other.len() - digits.len()];
                match (greek(head), digits.is_empty()) {
                    (Some(g), true) => g.to_string(),
                    (Some(g), false) => format!("{g}_{{{digits}}}"),
                    (None, _) => other.to_string(),
                }
            }
        },
    };
    body
}

/// A number with four significant digits, as the legend shows fitted values (math
/// markup: below 10^-4 as a power of ten).
fn sig4(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    if v.abs() < 1e-4 {
        let e = v.abs().log10().floor();
        return format!("{:.2} × 10^{{{}}}", v / 10f64.powf(e), e as i32);
    }
    let d = (3 - v.abs().log10().floor() as i32).clamp(0, 8) as usize;
    format!("{:.*}", d, v)
}

fn check(what: &str, v: f64) -> Result<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Error::Invalid(format!(
            "the fit figure needs finite values: {what} is {v}"
        )))
    }
}

impl FitPlot {
    /// Every number finite, sigmas positive, at least one datum.
    fn validate(&self) -> Result<()> {
        let sigma = |s: Option<f64>, what: &str| -> Result<()> {
            match s {
                Some(s) if !(s.is_finite() && s > 0.0) => Err(Error::Invalid(format!(
                    "the fit figure needs positive sigmas: {what} has sigma {s}"
                ))),
                _ => Ok(()),
            }
        };
        sigma(self.noise, "the estimated noise")?;
        match &self.data {
            FitData::Profiles { stations, .. } => {
                if stations.iter().all(|s| s.data.is_empty()) {
                    return Err(Error::Invalid("the fit figure has no data".into()));
                }
                for s in stations {
                    check("a station", s.xi)?;
                    for d in &s.data {
                        let what = format!("the datum at station {} depth {:?}", s.xi, d.depth);
                        check(&what, d.depth.0)?;
                        check(&what, d.depth.1)?;
                        check(&what, d.phi)?;
                        check(&format!("the model value of {what}"), d.model)?;
                        sigma(d.sigma, &what)?;
                    }
                    for p in &s.curve {
                        check(&format!("the model curve at station {}", s.xi), p.1)?;
                    }
                }
            }
            FitData::Observables(rows) => {
                if rows.is_empty() {
                    return Err(Error::Invalid("the fit figure has no data".into()));
                }
                for r in rows {
                    check(&r.name, r.value)?;
                    check(&format!("the model value of {}", r.name), r.model)?;
                    sigma(r.sigma, &r.name)?;
                }
            }
        }
        Ok(())
    }

    /// The sigma a datum's residual is scaled by: its own, else the estimated noise.
    fn scale(&self, sigma: Option<f64>) -> Option<f64> {
        sigma.or(self.noise)
    }

    /// Whether every residual can be scaled by a sigma.
    fn scaled(&self) -> bool {
        match &self.data {
            FitData::Profiles { stations, .. } => stations
                .iter()
                .flat_map(|s| &s.data)
                .all(|d| self.scale(d.sigma).is_some()),
            FitData::Observables(rows) => rows.iter().all(|r| self.scale(r.sigma).is_some()),
        }
    }

    /// A residual, scaled if every residual can be.
    fn residual(&self, data: f64, model: f64, sigma: Option<f64>, scaled: bool) -> f64 {
        match (scaled, self.scale(sigma)) {
            (true, Some(s)) => (data - model) / s,
            _ => data - model,
        }
    }

    /// The legend's words for the model.
    fn model_words(&self) -> String {
        let ps: Vec<String> = self
            .parameters
            .iter()
            .map(|(n, v)| format!("${} = {}$", parameter_math(n), sig4(*v)))
            .collect();
        let mut s = format!("fitted {}", self.family);
        if !ps.is_empty() {
            s += &format!(": {}", ps.join(", "));
        }
        s += &format!(" ($χ^2 = {}$, {} dof)", sig4(self.chi2), self.dof);
        s
    }

    /// The legend's words for the data.
    fn data_words(&self, any_sigma: bool) -> String {
        match (any_sigma, self.noise) {
            (true, _) => "data, bars $±σ$".into(),
            (false, Some(_)) => "data, bars $±σ$ estimated from the residuals".into(),
            (false, None) => "data".into(),
        }
    }
}

/// The residual axis's half range: the largest residual with a margin, at least
/// [`RESIDUAL_MIN_RANGE`] when scaled.
fn residual_range(rs: impl Iterator<Item = f64>, scaled: bool) -> f64 {
    let m = rs.map(f64::abs).fold(0.0, f64::max);
    let r = m * (1.0 + 2.0 * PAD);
    if scaled {
        r.max(RESIDUAL_MIN_RANGE)
    } else if r > 0.0 {
        r
    } else {
        1.0
    }
}

/// The tick spacing of a residual axis of half range `r`: the largest of 1, 2, 4, 5 times a
/// power of ten within `r`, so a narrow panel shows just -s, 0 and s (each candidate is at
/// least half the next, so 2s > r); with the usual scaled range of 3 this puts ticks on
/// the ±2σ guides.
fn residual_step(r: f64) -> f64 {
    let mag = 10f64.powf(r.log10().floor());
    [5.0, 4.0, 2.0, 1.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s <= r)
        .unwrap_or(mag)
}

fn residual_label(scaled: bool) -> &'static str {
    if scaled {
        "$(φ - φ_{fit})/σ$"
    } else {
        "$φ - φ_{fit}$"
    }
}

/// Vertical reference lines at 0 and at ±[`RESIDUAL_BAND`] of a residual panel with its
/// residual across.
fn residual_guides(p: &mut Panel, scaled: bool, lo: f64, hi: f64, across: bool) {
    let line = |p: &mut Panel, v: f64, s: Stroke| {
        let pts = if across {
            vec![(v, lo), (v, hi)]
        } else {
            vec![(lo, v), (hi, v)]
        };
        p.line(pts, s);
    };
    line(p, 0.0, Stroke::new(GREY, weight::THIN, Dash::Solid));
    if scaled {
        for v in [-RESIDUAL_BAND, RESIDUAL_BAND] {
            line(p, v, Stroke::new(GREY, weight::THIN, Dash::Dotted));
        }
    }
}

/// The scene of a fit.
pub fn fit_scene(fit: &FitPlot, opts: &Options) -> Result<Scene> {
    fit.validate()?;
    match &fit.data {
        FitData::Profiles { physical, stations } => profile_scene(fit, *physical, stations, opts),
        FitData::Observables(rows) => observable_scene(fit, rows, opts),
    }
}

fn profile_scene(
    fit: &FitPlot,
    physical: bool,
    stations: &[Station],
    opts: &Options,
) -> Result<Scene> {
    let stations: Vec<&Station> = stations.iter().filter(|s| !s.data.is_empty()).collect();
    let n = stations.len();
    let cols = n.min(COLUMNS);
    let rows = n.div_ceil(cols);
    let w = page_width(
        opts,
        if cols == 1 {
            COLUMN_WIDTH_CM
        } else {
            FULL_WIDTH_CM
        },
    );
    let cw = w / cols as f64;
    let ch = cw * CELL_ASPECT;
    let scaled = fit.scaled();
    let (xs, ds) = if physical {
        ("x", "height $z$")
    } else {
        ("ξ", "streamfunction $ψ$")
    };
    // The concentration axis: [0, 1] and every datum with its bar, padded.
    let (mut plo, mut phi_hi) = (0.0f64, 1.0f64);
    for s in &stations {
        for q in &s.data {
            let e = fit.scale(q.sigma).filter(|_| scaled || q.sigma.is_some());
            let e = e.unwrap_or(0.0);
            plo = plo.min(q.phi - e).min(q.model);
            phi_hi = phi_hi.max(q.phi + e).max(q.model);
        }
    }
    let span = phi_hi - plo;
    let (plo, phi_hi) = (plo - PAD * span, phi_hi + PAD * span);
    let r = residual_range(
        stations
            .iter()
            .flat_map(|s| &s.data)
            .map(|q| fit.residual(q.phi, q.model, q.sigma, scaled)),
        scaled,
    );
    let mut scene = Scene {
        width: w,
        height: rows as f64 * ch,
        title: format!("Fit of {} to concentration profiles", fit.family),
        panels: Vec::new(),
        legend: Vec::new(),
        colorbar: None,
    };
    let model = Stroke::new(MODEL_COLOR, weight::MEDIUM, Dash::Solid);
    let bar = Stroke::new(BLACK, weight::THIN, Dash::Solid);
    let mut any_sigma = false;
    for (k, s) in stations.iter().enumerate() {
        let (c, row) = (k % cols, k / cols);
        let cell: Rect = (c as f64 * cw, row as f64 * ch, cw, ch);
        let pw = cw * (1.0 - RESIDUAL_SHARE);
        let mut p = Panel::new(
            (cell.0, cell.1, pw, ch),
            &format!("${xs} = {}$", s.xi),
            Axis::new(plo, phi_hi, "concentration $φ$"),
            Axis::new(0.0, 1.0, if c == 0 { ds } else { "" }),
        );
        let mut q = Panel::new(
            (cell.0 + pw, cell.1, cw - pw, ch),
            "residuals",
            Axis::new(-r, r, residual_label(scaled)).with_step(residual_step(r)),
            Axis::new(0.0, 1.0, ""),
        );
        q.shared_y = true;
        residual_guides(&mut q, scaled, 0.0, 1.0, true);
        p.line(s.curve.iter().map(|&(d, phi)| (phi, d)).collect(), model);
        for dat in &s.data {
            let mid = 0.5 * (dat.depth.0 + dat.depth.1);
            if dat.depth.1 > dat.depth.0 {
                p.line(vec![(dat.phi, dat.depth.0), (dat.phi, dat.depth.1)], bar);
            }
            if let Some(e) = dat.sigma.or(if scaled { fit.noise } else { None }) {
                any_sigma |= dat.sigma.is_some();
                error_bar(&mut p, (dat.phi, mid), e, CAP, bar);
            }
            p.marker((dat.phi, mid), Shape::Ring, MARKER, BLACK);
            let res = fit.residual(dat.phi, dat.model, dat.sigma, scaled);
            if dat.depth.1 > dat.depth.0 {
                q.line(vec![(res, dat.depth.0), (res, dat.depth.1)], bar);
            }
            q.marker((res, mid), Shape::Ring, MARKER, BLACK);
        }
        scene.panels.push(p);
        scene.panels.push(q);
    }
    scene.legend = legend(fit, any_sigma, scaled);
    Ok(scene)
}

fn legend(fit: &FitPlot, any_sigma: bool, scaled: bool) -> Vec<(Key, String)> {
    let mut v = vec![
        (Key::Marker(Shape::Ring, BLACK), fit.data_words(any_sigma)),
        (
            Key::Line(Stroke::new(MODEL_COLOR, weight::MEDIUM, Dash::Solid)),
            fit.model_words(),
        ),
    ];
    if scaled {
        v.push((
            Key::Line(Stroke::new(GREY, weight::THIN, Dash::Dotted)),
            format!("residual $±{RESIDUAL_BAND}σ$"),
        ));
    }
    v
}

fn observable_scene(fit: &FitPlot, rows: &[ObservableDatum], opts: &Options) -> Result<Scene> {
    let w = page_width(opts, FULL_WIDTH_CM);
    let scaled = fit.scaled();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for r in rows {
        let e = fit.scale(r.sigma).unwrap_or(0.0);
        lo = lo.min(r.value - e).min(r.model).min(0.0);
        hi = hi.max(r.value + e).max(r.model);
    }
    let span = (hi - lo).max(1e-9 * hi.abs()).max(f64::MIN_POSITIVE);
    let (lo, hi) = (lo - PAD * span, hi + PAD * span);
    let pw = 0.5 * w;
    let ph = pw * OBSERVABLE_ASPECT;
    let mut a = Panel::new(
        (0.0, 0.0, pw, ph),
        "fitted against measured",
        Axis::new(lo, hi, "measured value"),
        Axis::new(lo, hi, "fitted value"),
    );
    a.line(
        vec![(lo, lo), (hi, hi)],
        Stroke::new(GREY, weight::THIN, Dash::Dashed),
    );
    let r = residual_range(
        rows.iter()
            .map(|o| fit.residual(o.value, o.model, o.sigma, scaled)),
        scaled,
    );
    let mut b = Panel::new(
        (pw, 0.0, pw, ph),
        "residuals",
        Axis::new(lo, hi, "measured value"),
        Axis::new(-r, r, &residual_label(scaled).replace("φ", "y")),
    );
    residual_guides(&mut b, scaled, lo, hi, false);
    let bar = Stroke::new(BLACK, weight::THIN, Dash::Solid);
    let mut any_sigma = false;
    for o in rows {
        if let Some(e) = o.sigma.or(if scaled { fit.noise } else { None }) {
            any_sigma |= o.sigma.is_some();
            error_bar(&mut a, (o.value, o.model), e, CAP * (hi - lo), bar);
        }
        a.marker((o.value, o.model), Shape::Ring, 1.0, BLACK);
        a.text(
            (o.value, o.model),
            (0.6, -0.6),
            &name_markup(&o.name),
            Anchor::Left,
        );
        let res = fit.residual(o.value, o.model, o.sigma, scaled);
        b.marker((o.value, res), Shape::Ring, 1.0, BLACK);
        b.text(
            (o.value, res),
            (0.6, -0.6),
            &name_markup(&o.name),
            Anchor::Left,
        );
    }
    let mut scene = Scene {
        width: w,
        height: ph,
        title: format!("Fit of {} to observables", fit.family),
        panels: vec![a, b],
        legend: Vec::new(),
        colorbar: None,
    };
    scene.legend = vec![
        (Key::Marker(Shape::Ring, BLACK), fit.data_words(any_sigma)),
        (
            Key::Line(Stroke::new(GREY, weight::THIN, Dash::Dashed)),
            format!("fitted = measured; {}", fit.model_words()),
        ),
    ];
    if scaled {
        scene.legend.push((
            Key::Line(Stroke::new(GREY, weight::THIN, Dash::Dotted)),
            format!("residual $±{RESIDUAL_BAND}σ$"),
        ));
    }
    Ok(scene)
}

/// An observable's name as markup: `B.xi` as $ξ_B$, `phi_f` as $φ_f$, a ratio with `/`.
fn name_markup(name: &str) -> String {
    let one = |s: &str| -> String {
        match s.split_once('.') {
            Some((point, "xi")) => format!("$ξ_{{{point}}}$"),
            Some((point, "x")) => format!("$x_{{{point}}}$"),
            _ => match s.split_once('_') {
                Some(("phi", i)) => format!("$φ_{{{i}}}$"),
                Some(("xi", i)) => format!("$ξ_{{{i}}}$"),
                _ => s.to_string(),
            },
        }
    };
    name.split('/').map(one).collect::<Vec<_>>().join("/")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Item;

    /// Two stations of point data, one with a bin, sigma 0.1.
    fn profiles() -> FitPlot {
        let station = |xi: f64, shift: f64| Station {
            xi,
            data: vec![
                ProfileDatum {
                    depth: (0.25, 0.25),
                    phi: 0.3 + shift,
                    sigma: Some(0.1),
                    model: 0.3,
                },
                ProfileDatum {
                    depth: (0.5, 0.7),
                    phi: 0.6,
                    sigma: Some(0.1),
                    model: 0.65,
                },
            ],
            curve: vec![(0.0, 0.1), (0.5, 0.5), (1.0, 0.9)],
        };
        FitPlot {
            family: "cubic".into(),
            parameters: vec![("gamma".into(), 0.79812), ("sr".into(), 0.5)],
            chi2: 1.25,
            dof: 2,
            noise: None,
            data: FitData::Profiles {
                physical: false,
                stations: vec![station(0.5, 0.2), station(1.0, -0.05)],
            },
        }
    }

    fn markers(p: &Panel) -> Vec<(f64, f64)> {
        p.items
            .iter()
            .filter_map(|i| match i {
                Item::Marker { at, .. } => Some(*at),
                _ => None,
            })
            .collect()
    }

    /// A data panel and a residual panel per station; the residual markers sit at
    /// (data - model)/sigma at the data's depths (a bin at its middle), and the model
    /// curve is drawn phi across, depth up.
    #[test]
    fn residuals_are_data_minus_model_over_sigma() {
        let scene = fit_scene(&profiles(), &Options::default()).unwrap();
        assert_eq!(scene.panels.len(), 4);
        let res = markers(&scene.panels[1]);
        let want = [((0.5 - 0.3) / 0.1, 0.25), ((0.6 - 0.65) / 0.1, 0.6)];
        assert_eq!(res.len(), 2);
        for (got, want) in res.iter().zip(want) {
            assert!((got.0 - want.0).abs() < 1e-12 && (got.1 - want.1).abs() < 1e-12);
        }
        assert_eq!(markers(&scene.panels[0]), vec![(0.5, 0.25), (0.6, 0.6)]);
        assert!(scene.panels[1].shared_y && !scene.panels[0].shared_y);
        let curve = scene.panels[0].items.iter().find_map(|i| match i {
            Item::Line { points, .. } if points.len() == 3 => Some(points.clone()),
            _ => None,
        });
        assert_eq!(curve, Some(vec![(0.1, 0.0), (0.5, 0.5), (0.9, 1.0)]));
        // The residual axis covers at least ±3 sigma and ticks at the ±2 guides.
        let x = &scene.panels[1].x;
        assert!(x.range.0 <= -RESIDUAL_MIN_RANGE && x.range.1 >= RESIDUAL_MIN_RANGE);
        assert_eq!(x.step, Some(2.0));
        // Three labels across the narrow panel at any range.
        for (r, step) in [
            (3.3, 2.0),
            (4.3, 4.0),
            (6.0, 5.0),
            (12.0, 10.0),
            (0.05, 0.05),
        ] {
            assert!((residual_step(r) - step).abs() < 1e-12, "{r}");
            let (t, _) = crate::draw::ticks_every(-r, r, residual_step(r));
            assert_eq!(t.len(), 3, "{r}");
        }
    }

    /// Labels in math markup: Greek symbols, subscripts; no ASCII `phi`, `psi`, `gamma`.
    #[test]
    fn labels_are_mathematics() {
        let scene = fit_scene(&profiles(), &Options::default()).unwrap();
        let svg = crate::output::svg(&crate::draw::lower(&scene, &Options::default()));
        for want in [
            "data-text=\"concentration φ\"",
            "data-text=\"streamfunction ψ\"",
            "data-text=\"ξ = 0.5\"",
            "data-text=\"(φ − φfit)/σ\"",
            "data-text=\"fitted cubic: γ = 0.7981, Sr = 0.5000 (χ2 = 1.250, 2 dof)\"",
        ] {
            assert!(svg.contains(want), "{want}");
        }
        for ascii in ["phi", "psi", "gamma", "sigma"] {
            assert!(!svg.contains(ascii), "{ascii}");
        }
        assert_eq!(parameter_markup("psi_a"), "$ψ_A$");
        assert_eq!(parameter_markup("beta1"), "$β_{1}$");
        assert_eq!(parameter_markup("k"), "$k$");
        assert_eq!(name_markup("C.xi/B.xi"), "$ξ_{C}$/$ξ_{B}$");
    }

    /// The legend lies below every panel, so it covers no curve.
    #[test]
    fn legend_is_below_the_panels() {
        let scene = fit_scene(&profiles(), &Options::default()).unwrap();
        let doc = crate::draw::lower(&scene, &Options::default());
        let svg = crate::output::svg(&doc);
        let tree = roxmltree::Document::parse(&svg).unwrap();
        let legend_labels = ["data, bars ±σ", "residual ±2σ"];
        let mut found = 0;
        for n in tree
            .descendants()
            .filter(|n| n.attribute("class") == Some("panel"))
        {
            // A panel's group holds its own labels only: no legend entry among them.
            for l in n.descendants() {
                if let Some(t) = l.attribute("data-text") {
                    assert!(!legend_labels.contains(&t), "{t} inside a panel");
                }
            }
            found += 1;
        }
        assert_eq!(found, 4);
        assert!(scene
            .panels
            .iter()
            .all(|p| p.rect.1 + p.rect.3 <= scene.height + 1e-9));
        assert!(doc.height > scene.height, "legend rows below the body");
        assert_eq!(scene.legend.len(), 3);
    }

    /// Without sigmas the residuals are scaled by the estimated noise; with neither they
    /// are drawn unscaled and the axis says so.
    #[test]
    fn estimated_and_missing_sigmas() {
        let mut f = profiles();
        if let FitData::Profiles { stations, .. } = &mut f.data {
            for d in stations.iter_mut().flat_map(|s| s.data.iter_mut()) {
                d.sigma = None;
            }
        }
        f.noise = Some(0.05);
        let s = fit_scene(&f, &Options::default()).unwrap();
        assert!((markers(&s.panels[1])[0].0 - 0.2 / 0.05).abs() < 1e-12);
        assert_eq!(
            s.legend[0].1,
            "data, bars $±σ$ estimated from the residuals"
        );
        f.noise = None;
        let s = fit_scene(&f, &Options::default()).unwrap();
        assert!((markers(&s.panels[1])[0].0 - 0.2).abs() < 1e-12);
        assert_eq!(s.panels[1].x.label, "$φ - φ_{fit}$");
        assert_eq!(s.legend.len(), 2);
    }

    /// Observables: fitted against measured about the diagonal, residuals beside.
    #[test]
    fn observables_are_drawn_against_the_diagonal() {
        let f = FitPlot {
            data: FitData::Observables(vec![
                ObservableDatum {
                    name: "B.xi".into(),
                    value: 0.17,
                    sigma: Some(0.01),
                    model: 0.18,
                },
                ObservableDatum {
                    name: "C.xi".into(),
                    value: 0.53,
                    sigma: Some(0.01),
                    model: 0.52,
                },
            ]),
            ..profiles()
        };
        let s = fit_scene(&f, &Options::default()).unwrap();
        assert_eq!(markers(&s.panels[0]), vec![(0.17, 0.18), (0.53, 0.52)]);
        let r = markers(&s.panels[1]);
        assert!((r[0].1 + 1.0).abs() < 1e-9 && (r[1].1 - 1.0).abs() < 1e-9);
    }

    /// Bad input is a typed error, not a figure with NaN in it.
    #[test]
    fn bad_input_is_refused() {
        let mut f = profiles();
        if let FitData::Profiles { stations, .. } = &mut f.data {
            stations[0].data[0].model = f64::NAN;
        }
        let e = fit_scene(&f, &Options::default()).unwrap_err().to_string();
        assert!(e.contains("finite") && e.contains("model value"), "{e}");
        let mut f = profiles();
        if let FitData::Profiles { stations, .. } = &mut f.data {
            stations[1].data[1].sigma = Some(0.0);
        }
        let e = fit_scene(&f, &Options::default()).unwrap_err().to_string();
        assert!(e.contains("positive sigmas"), "{e}");
        let f = FitPlot {
            data: FitData::Observables(vec![]),
            ..profiles()
        };
        assert!(fit_scene(&f, &Options::default()).is_err());
    }
}
