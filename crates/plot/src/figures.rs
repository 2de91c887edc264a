//! The paper's figures 3-11 and 13, for the cubic family (3.4) with the paper's parameters,
//! or for any one-parameter family ([`FluxSet`]) with the same parameter values.

use std::path::{Path, PathBuf};

use segflux_generic::{
    analyse, image_point, load_flux, segregation_velocities, shock_speed, solve_graded,
    solve_homogeneous, ExprFlux, Flux, FluxAnalysis, VelocityProfile, WaveKind,
};

use crate::draw::Options;
use crate::panels::{solution_legend, solution_panel, solution_view, Sol};
use crate::plots::{page_width, regime_words};
use crate::render::Output;
use crate::scene::{
    weight, Anchor, Axis, Dash, Hatch, Item, Key, Panel, Rect, Rgba, Scene, Shape, Stroke, TopAxis,
    WaveTag, BLACK, COLUMN_WIDTH_CM, FULL_WIDTH_CM, GREY,
};
use crate::{Error, Result};

/// The figures drawn: the paper's numbers.
pub const FIGURES: [u32; 11] = [3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13];

/// Figure 7(c): the caption says phi0 = 0.65, but with gamma = 0.9, phi_inf = 0.704 > 0.65,
/// so by the paper's own criterion (section 5.2, figure 8) 0.65 is a semi-shock, not the
/// fan regime the panel shows. 0.75 (the value of figure 6(e, f)) is drawn instead.
pub const FIG7_PHI0: [f64; 3] = [0.08, 0.5, 0.75];

/// A one-parameter flux family and the values the figures use.
#[derive(Debug, Clone, PartialEq)]
pub struct FluxSet {
    /// Built-in family name or RON file.
    pub family: String,
    /// The parameter the figures vary (gamma for the cubic).
    pub param: String,
    /// Other settings, NAME=VALUE.
    pub fixed: Vec<String>,
    /// Its range for the regime maps (figures 8, 11).
    pub range: (f64, f64),
}

impl FluxSet {
    /// The paper's cubic (3.4), varying gamma in [0, 1].
    pub fn cubic() -> Self {
        FluxSet {
            family: "cubic".into(),
            param: "gamma".into(),
            fixed: vec![],
            range: (0.0, 1.0),
        }
    }
    /// Another family varying `param` over `range`.
    pub fn new(family: &str, param: &str, range: (f64, f64)) -> Self {
        FluxSet {
            family: family.into(),
            param: param.into(),
            fixed: vec![],
            range,
        }
    }
    /// The flux at parameter value `v`.
    pub fn at(&self, v: f64) -> Result<ExprFlux> {
        let mut s = self.fixed.clone();
        s.push(format!("{}={v}", self.param));
        Ok(load_flux(&self.family, &s)?)
    }
    fn label(&self, v: f64) -> String {
        if self.param == "gamma" {
            format!("$γ = {v}$")
        } else {
            format!("{} = {v}", self.param)
        }
    }
    fn title(&self) -> String {
        if self.family == "cubic" {
            "cubic flux (3.4)".into()
        } else {
            format!("{} flux", self.family)
        }
    }
}

/// Draw figure `n` with the paper's parameters into `dir` as `figure_NN.svg`, `.pdf`
/// and `.png` (those asked for in `out`).
pub fn figure(n: u32, dir: &Path, out: &Output) -> Result<Vec<PathBuf>> {
    let scene = figure_scene(n, &FluxSet::cubic(), &out.opts)?;
    crate::save(&scene, &dir.join(format!("figure_{n:02}")), out)
}

/// The scene of figure `n` for a flux family (the paper's is [`FluxSet::cubic`]).
pub fn figure_scene(n: u32, set: &FluxSet, opts: &Options) -> Result<Scene> {
    match n {
        3 => figure_3(set, opts),
        4 => figure_4(set, opts),
        5 => figure_5(set, opts),
        6 => figure_6(set, opts),
        7 => figure_7(set, 0.9, 0.5, FIG7_PHI0, opts),
        8 => crate::maps::figure_8(set, opts),
        9 => figure_9(set, opts),
        10 => figure_10(set, None, opts),
        11 => crate::maps::figure_11(set, opts),
        12 => figure_12(set, opts),
        13 => figure_10(set, Some(VelocityProfile::Bagnold), opts),
        _ => Err(Error::UnknownFigure(n)),
    }
}

fn quadratic() -> Result<ExprFlux> {
    Ok(load_flux("quadratic", &[])?)
}

const SAMPLES: usize = 161;

fn samples() -> impl Iterator<Item = f64> {
    (0..SAMPLES).map(|i| i as f64 / (SAMPLES - 1) as f64)
}

/// The curve (phi, -S_r F(phi)).
fn neg_flux<F: Flux + ?Sized>(f: &F, sr: f64) -> Vec<(f64, f64)> {
    samples().map(|p| (p, -sr * f.f(p))).collect()
}

fn neg_flux_on<F: Flux + ?Sized>(f: &F, sr: f64, a: f64, b: f64) -> Vec<(f64, f64)> {
    (0..=120)
        .map(|i| {
            let p = a + (b - a) * i as f64 / 120.0;
            (p, -sr * f.f(p))
        })
        .collect()
}

fn thick(dash: Dash) -> Stroke {
    Stroke::new(BLACK, weight::THICK, dash)
}

fn medium(dash: Dash) -> Stroke {
    Stroke::new(BLACK, weight::MEDIUM, dash)
}

fn thin() -> Stroke {
    Stroke::new(BLACK, weight::THIN, Dash::Solid)
}

fn flux_panel(rect: Rect, title: &str, ylabel: &str, ylo: f64) -> Panel {
    Panel::new(
        rect,
        title,
        Axis::new(0.0, 1.0, "concentration $φ$"),
        Axis::new(ylo, 0.03, ylabel),
    )
}

/// Figure 3: (a) -F for the quadratic and two asymmetric members, inflection point;
/// (b) the image point construction (3.6) and the chords {1, phi_C}, {phi_D, 1}.
fn figure_3(set: &FluxSet, opts: &Options) -> Result<Scene> {
    let em = opts.style.font;
    let (mut scene, rects) = Scene::grid(
        &format!("Figure 3: asymmetric flux functions, {}", set.title()),
        page_width(opts, FULL_WIDTH_CM),
        em,
        1,
        2,
        false,
        0.85,
    );
    let q = quadratic()?;
    let (lo, hi) = (set.at(0.35)?, set.at(0.9)?);
    let mut a = flux_panel(rects[0], "(a) flux functions", "$-F(φ)$", -0.28);
    a.line(neg_flux(&q, 1.0), thin());
    a.line(neg_flux(&lo, 1.0), thick(Dash::Dashed));
    a.line(neg_flux(&hi, 1.0), thick(Dash::Solid));
    let mut n_inf = 0;
    for f in [&lo, &hi] {
        let an = analyse(f)?;
        for &p in &an.inflections {
            a.marker((p, -f.f(p)), Shape::Dot, 1.3, GREY);
            a.text((p, -f.f(p)), (0.5, 1.0), "$φ_{inf}$", Anchor::Left);
            n_inf += 1;
        }
    }
    let mut b = flux_panel(
        rects[1],
        &format!("(b) image points, {}", set.label(0.9)),
        "$-F(φ)$",
        -0.28,
    );
    b.line(neg_flux(&hi, 1.0), thick(Dash::Solid));
    let an = analyse(&hi)?;
    let pt = |p: f64| (p, -hi.f(p));
    let phi = 0.3;
    let mut has_image = false;
    if let Some(img) = image_point(&hi, &an, phi)? {
        b.line(vec![pt(phi), pt(img)], medium(Dash::Solid));
        b.marker(pt(phi), Shape::Dot, 1.0, BLACK);
        b.marker(pt(img), Shape::Dot, 1.0, BLACK);
        b.text(pt(phi), (0.0, 1.3), "$φ$", Anchor::Center);
        // Below the curve, clear of the chord that arrives from the left.
        b.text(pt(img), (0.3, 1.3), "$φ°$", Anchor::Left);
        has_image = true;
    }
    let mut has_chords = false;
    if let Some(c) = an.phi_c {
        b.line(vec![pt(c), pt(1.0)], medium(Dash::Dotted));
        b.marker(pt(c), Shape::Ring, 1.0, BLACK);
        b.text(pt(c), (0.0, 1.4), "$φ_C = 1°$", Anchor::Center);
        has_chords = true;
    }
    if let Some(d) = an.phi_d {
        b.line(vec![pt(d), pt(1.0)], medium(Dash::Dotted));
        b.marker(pt(d), Shape::Ring, 1.0, BLACK);
        b.text(pt(d), (0.5, 1.0), "$φ_D$", Anchor::Left);
        has_chords = true;
    }
    b.marker(pt(1.0), Shape::Ring, 1.0, BLACK);
    b.text(pt(1.0), (-0.4, -0.9), "1", Anchor::Right);
    scene.panels = vec![a, b];
    scene.legend = vec![
        (Key::Line(thin()), "quadratic (2.14)".into()),
        (Key::Line(thick(Dash::Dashed)), set.label(0.35)),
        (Key::Line(thick(Dash::Solid)), set.label(0.9)),
    ];
    if n_inf > 0 {
        scene
            .legend
            .push((Key::Marker(Shape::Dot, GREY), "inflection point".into()));
    }
    if has_image {
        scene.legend.push((
            Key::Line(medium(Dash::Solid)),
            "image pair {$φ$, $φ°$} (3.6)".into(),
        ));
    }
    if has_chords {
        scene.legend.push((
            Key::Line(medium(Dash::Dotted)),
            "chords {1, $φ_C$}, {$φ_D$, 1}".into(),
        ));
    }
    Ok(scene)
}

/// Figure 4: |w_l - w| (grey) and |w_s - w| (black), (3.1), per unit S_r.
fn figure_4(set: &FluxSet, opts: &Options) -> Result<Scene> {
    let em = opts.style.font;
    let (mut scene, rects) = Scene::grid(
        &format!(
            "Figure 4: normal segregation velocities (3.1), {}",
            set.title()
        ),
        page_width(opts, COLUMN_WIDTH_CM),
        em,
        1,
        1,
        false,
        0.85,
    );
    let fluxes: Vec<(ExprFlux, Dash, String)> = vec![
        (quadratic()?, Dash::Solid, "quadratic (2.14)".into()),
        (set.at(0.35)?, Dash::Dashed, set.label(0.35)),
        (set.at(0.9)?, Dash::DashDot, set.label(0.9)),
    ];
    let mut ymax: f64 = 0.0;
    let mut curves = Vec::new();
    for (f, dash, _) in &fluxes {
        let v: Vec<(f64, f64, f64)> = samples()
            .map(|p| {
                let w = segregation_velocities(f, 1.0, p);
                (p, w.large.abs(), w.small.abs())
            })
            .collect();
        ymax = v.iter().fold(ymax, |m, x| m.max(x.1).max(x.2));
        curves.push((v, *dash));
    }
    let mut p = Panel::new(
        rects[0],
        "",
        Axis::new(0.0, 1.0, "small-particle concentration $φ$"),
        Axis::new(0.0, 1.15 * ymax, "segregation speed $|w^ν - w| / S_r$"),
    );
    p.top = Some(TopAxis {
        a: 1.0,
        b: -1.0,
        label: "large-particle concentration $1 - φ$".into(),
    });
    for (v, dash) in &curves {
        p.line(
            v.iter().map(|x| (x.0, x.1)).collect(),
            Stroke::new(GREY, weight::THICK, *dash),
        );
        p.line(
            v.iter().map(|x| (x.0, x.2)).collect(),
            Stroke::new(BLACK, weight::THICK, *dash),
        );
    }
    // A, B: the convex member's fastest small (phi = 0) and large (phi = 1) speeds;
    // C: the non-convex member's fastest large-particle rise, at phi_crit (3.3).
    let conv = &fluxes[1].0;
    let w0 = segregation_velocities(conv, 1.0, 0.0);
    let w1 = segregation_velocities(conv, 1.0, 1.0);
    p.marker((0.0, w0.small.abs()), Shape::Dot, 1.2, BLACK);
    p.text((0.0, w0.small.abs()), (0.6, -0.8), "$A$", Anchor::Left);
    p.marker((1.0, w1.large.abs()), Shape::Dot, 1.2, GREY);
    p.text((1.0, w1.large.abs()), (-0.6, -0.8), "$B$", Anchor::Right);
    let non = &fluxes[2].0;
    if let Some(c) = analyse(non)?.phi_c {
        let w = segregation_velocities(non, 1.0, c);
        p.marker((c, w.large.abs()), Shape::Dot, 1.2, GREY);
        p.text(
            (c, w.large.abs()),
            (0.0, -1.1),
            "$C$ ($φ_{crit}$)",
            Anchor::Center,
        );
    }
    scene.panels = vec![p];
    scene.legend = vec![
        (
            Key::Line(Stroke::new(GREY, weight::THICK, Dash::Solid)),
            "large particles".into(),
        ),
        (
            Key::Line(Stroke::new(BLACK, weight::THICK, Dash::Solid)),
            "small particles".into(),
        ),
    ];
    for (_, dash, label) in &fluxes {
        scene.legend.push((
            Key::Line(Stroke::new(BLACK, weight::MEDIUM, *dash)),
            label.clone(),
        ));
    }
    Ok(scene)
}

/// A local characteristics sketch in (xi, psi) around a discontinuity at the origin.
fn sketch(rect: Rect, title: &str) -> Panel {
    Panel::new(
        rect,
        title,
        Axis::new(0.0, 1.0, "$ξ$"),
        Axis::new(-0.6, 0.6, "$ψ - ψ_0$"),
    )
}

/// Family of parallel characteristics of slope `c` from the inflow boundary, on psi of
/// `side` (> 0 above the origin, < 0 below, 0 everywhere), ending on the line psi = s xi
/// if `stop` is given.
fn parallel(p: &mut Panel, c: f64, side: f64, stop: Option<f64>) {
    let n = 16;
    for k in 0..=n {
        let psi0 = -2.0 + 4.0 * k as f64 / n as f64;
        if side > 0.0 && psi0 <= 0.0 || side < 0.0 && psi0 >= 0.0 {
            continue;
        }
        let mut x1 = 1.0;
        if let Some(s) = stop {
            let x = psi0 / (s - c);
            if x > 0.0 {
                x1 = x.min(1.0);
            }
        }
        p.line(vec![(0.0, psi0), (x1, psi0 + c * x1)], thin());
    }
}

fn fan(p: &mut Panel, f: &ExprFlux, sr: f64, lo: f64, hi: f64) {
    for k in 1..9 {
        let phi = lo + (hi - lo) * k as f64 / 9.0;
        let c = -sr * f.df(phi);
        p.line(vec![(0.0, 0.0), (1.0, c)], thin());
    }
}

fn sketch_wave(p: &mut Panel, name: &str, kind: WaveKind, slope: f64) {
    p.items.push(Item::Line {
        points: vec![(0.0, 0.0), (1.0, slope)],
        stroke: Stroke::wave(kind),
        wave: Some(WaveTag {
            name: name.into(),
            kind: crate::panels::kind_name(kind).into(),
        }),
    });
}

fn shade(p: &mut Panel, pts: Vec<(f64, f64)>, fill: Rgba, hatch: Option<Hatch>) {
    p.items.push(Item::Fill {
        polys: vec![pts],
        fill,
        hatch,
    });
}

/// The paper hatches the areas of figure 6; the two fills also differ in grey (0.78 and
/// 0.90 luminance) so either alone tells them apart.
const ADMISSIBLE: Rgba = Rgba::rgb(190, 190, 190);
const INADMISSIBLE: Rgba = Rgba::rgb(250, 222, 214);
const ADMISSIBLE_HATCH: Hatch = Hatch {
    angle: 45.0,
    spacing: 2.4,
    color: Rgba::rgb(90, 90, 90),
};
const INADMISSIBLE_HATCH: Hatch = Hatch {
    angle: -45.0,
    spacing: 1.8,
    color: Rgba::rgb(200, 80, 60),
};

/// Figure 5: convex flux, gamma = 0.35, S_r = 1: tangents and chords of -S_r F give the
/// gradients of characteristics (4.7) and shocks (4.9).
fn figure_5(set: &FluxSet, opts: &Options) -> Result<Scene> {
    let sr = 1.0;
    let f = set.at(0.35)?;
    let (mut scene, rects) = Scene::grid(
        &format!(
            "Figure 5: characteristics and shocks, {}, {}, $S_r = 1$",
            set.title(),
            set.label(0.35)
        ),
        page_width(opts, FULL_WIDTH_CM),
        opts.style.font,
        2,
        3,
        false,
        0.95,
    );
    let c = |p: f64| -sr * f.df(p);
    let nf = |p: f64| -sr * f.f(p);
    let ylab = "$-S_r F(φ)$";
    // (a) tangent at 1/2.
    let mut a = flux_panel(rects[0], "(a) gradient $c(1/2)$", ylab, -0.3);
    a.line(neg_flux(&f, sr), thick(Dash::Solid));
    a.line(
        vec![
            (0.2, nf(0.5) + c(0.5) * -0.3),
            (0.8, nf(0.5) + c(0.5) * 0.3),
        ],
        medium(Dash::Dashed),
    );
    a.marker((0.5, nf(0.5)), Shape::Dot, 1.0, BLACK);
    a.text((0.5, nf(0.5)), (0.0, 1.3), "$c(1/2)$", Anchor::Center);
    let mut b = sketch(rects[3], "(b) characteristics, $φ = 1/2$");
    parallel(&mut b, c(0.5), 0.0, None);
    // (c) tangents at 0 and 1.
    let mut cc = flux_panel(rects[1], "(c) gradients $c(0)$, $c(1)$", ylab, -0.3);
    cc.line(neg_flux(&f, sr), thick(Dash::Solid));
    cc.line(
        vec![(0.0, 0.0), (0.35, 0.35 * c(0.0))],
        medium(Dash::Dashed),
    );
    cc.line(
        vec![(1.0, 0.0), (0.65, -0.35 * c(1.0))],
        medium(Dash::Dashed),
    );
    cc.marker((0.0, 0.0), Shape::Dot, 1.0, BLACK);
    cc.marker((1.0, 0.0), Shape::Dot, 1.0, BLACK);
    cc.text((0.0, 0.0), (0.6, 1.0), "$c(0)$", Anchor::Left);
    cc.text((1.0, 0.0), (-0.6, 1.0), "$c(1)$", Anchor::Right);
    let mut d = sketch(rects[4], "(d) fan: $φ^+ = 1$ over $0$");
    parallel(&mut d, c(1.0), 1.0, None);
    parallel(&mut d, c(0.0), -1.0, None);
    fan(&mut d, &f, sr, 0.0, 1.0);
    sketch_wave(&mut d, "phi=1 edge", WaveKind::FanEdge, c(1.0));
    sketch_wave(&mut d, "phi=0 edge", WaveKind::FanEdge, c(0.0));
    // (e) chord 2/5 - 1.
    let s = shock_speed(&f, sr, 0.4, 1.0);
    let mut e = flux_panel(rects[2], "(e) chord $c(2/5, 1)$", ylab, -0.3);
    e.line(neg_flux(&f, sr), thick(Dash::Solid));
    e.line(vec![(0.4, nf(0.4)), (1.0, 0.0)], medium(Dash::Dashed));
    e.marker((0.4, nf(0.4)), Shape::Dot, 1.0, BLACK);
    e.marker((1.0, 0.0), Shape::Dot, 1.0, BLACK);
    e.text((0.4, nf(0.4)), (0.0, 1.3), "$φ^+ = 2/5$", Anchor::Center);
    e.text((1.0, 0.0), (-0.5, 1.0), "$φ^- = 1$", Anchor::Right);
    let mut ff = sketch(rects[5], "(f) shock: $φ^+ = 2/5$ over $1$");
    parallel(&mut ff, c(0.4), 1.0, Some(s));
    parallel(&mut ff, c(1.0), -1.0, Some(s));
    sketch_wave(&mut ff, "shock", WaveKind::Shock, s);
    scene.panels = vec![a, cc, e, b, d, ff];
    scene.legend = vec![
        (Key::Line(thick(Dash::Solid)), "flux $-S_r F(φ)$".into()),
        (Key::Line(medium(Dash::Dashed)), "tangent or chord".into()),
        (Key::Line(Stroke::wave(WaveKind::Shock)), "shock".into()),
        (
            Key::Line(Stroke::wave(WaveKind::FanEdge)),
            "fan edge".into(),
        ),
        (Key::Line(thin()), "characteristic".into()),
    ];
    Ok(scene)
}

/// Figure 6: non-convex flux, gamma = 0.9, S_r = 1: admissible shock (a, b), semi-shock
/// with adjacent fan (c, d), fan (e, f). Arrows run along the chords from phi- to phi+;
/// (e) has an inset of its thin non-admissible area.
fn figure_6(set: &FluxSet, opts: &Options) -> Result<Scene> {
    let sr = 1.0;
    let f = set.at(0.9)?;
    let an: FluxAnalysis = analyse(&f)?;
    let (mut scene, rects) = Scene::grid(
        &format!(
            "Figure 6: admissibility, {}, {}, $S_r = 1$",
            set.title(),
            set.label(0.9)
        ),
        page_width(opts, FULL_WIDTH_CM),
        opts.style.font,
        2,
        3,
        false,
        0.95,
    );
    let c = |p: f64| -sr * f.df(p);
    let nf = |p: f64| -sr * f.f(p);
    let ylab = "$-S_r F(φ)$";
    let arrow = medium(Dash::Solid);
    let pm = 0.65;
    // (a), (b): phi- = 0.65 below, phi+ = 0 above.
    let mut a = flux_panel(rects[0], "(a) $φ^- = 0.65$ to $φ^+ = 0$", ylab, -0.3);
    shade(
        &mut a,
        neg_flux_on(&f, sr, 0.0, pm),
        ADMISSIBLE,
        Some(ADMISSIBLE_HATCH),
    );
    a.line(neg_flux(&f, sr), thick(Dash::Solid));
    a.arrow((pm, nf(pm)), (0.0, 0.0), arrow);
    a.marker((0.0, 0.0), Shape::Dot, 1.0, BLACK);
    a.marker((pm, nf(pm)), Shape::Dot, 1.0, BLACK);
    a.text((pm, nf(pm)), (0.6, 0.6), "$φ^-$", Anchor::Left);
    a.text((0.0, 0.0), (0.6, -0.8), "$φ^+$", Anchor::Left);
    let s = shock_speed(&f, sr, 0.0, pm);
    let mut b = sketch(rects[3], "(b) admissible shock");
    parallel(&mut b, c(0.0), 1.0, Some(s));
    parallel(&mut b, c(pm), -1.0, Some(s));
    sketch_wave(&mut b, "shock", WaveKind::Shock, s);
    // (c), (d): phi- = 0 below, phi+ = 1 above: semi-shock 1 - 1° and a fan [0, 1°].
    let mut cc = flux_panel(rects[1], "(c) $φ^- = 0$ to $φ^+ = 1$", ylab, -0.3);
    shade(
        &mut cc,
        neg_flux(&f, sr),
        INADMISSIBLE,
        Some(INADMISSIBLE_HATCH),
    );
    let mut d = sketch(rects[4], "(d) semi-shock and fan");
    let mut has_semi = false;
    if let Some(pc) = an.phi_c {
        shade(
            &mut cc,
            neg_flux_on(&f, sr, pc, 1.0),
            ADMISSIBLE,
            Some(ADMISSIBLE_HATCH),
        );
        cc.line(vec![(pc, nf(pc)), (1.0, 0.0)], medium(Dash::Dashed));
        cc.marker((pc, nf(pc)), Shape::Dot, 1.0, BLACK);
        cc.text((pc, nf(pc)), (0.0, 1.3), "$1°$", Anchor::Center);
        let ss = c(pc);
        parallel(&mut d, c(1.0), 1.0, Some(ss));
        parallel(&mut d, c(0.0), -1.0, None);
        fan(&mut d, &f, sr, 0.0, pc);
        sketch_wave(&mut d, "semi-shock", WaveKind::SemiShock, ss);
        sketch_wave(&mut d, "phi=0 edge", WaveKind::FanEdge, c(0.0));
        has_semi = true;
    }
    cc.line(neg_flux(&f, sr), thick(Dash::Solid));
    cc.arrow((0.0, 0.0), (1.0, 0.0), arrow);
    cc.marker((0.0, 0.0), Shape::Dot, 1.0, BLACK);
    cc.marker((1.0, 0.0), Shape::Dot, 1.0, BLACK);
    cc.text((0.0, 0.0), (0.5, -0.8), "$φ^-$", Anchor::Left);
    cc.text((1.0, 0.0), (-0.5, -0.8), "$φ^+$", Anchor::Right);
    // (e), (f): phi- = 1 below, phi+ = 0.75 above: a fan.
    let pp = 0.75;
    let mut e = flux_panel(rects[2], "(e) $φ^- = 1$ to $φ^+ = 0.75$", ylab, -0.3);
    let sliver = neg_flux_on(&f, sr, pp, 1.0);
    shade(
        &mut e,
        sliver.clone(),
        INADMISSIBLE,
        Some(INADMISSIBLE_HATCH),
    );
    e.line(neg_flux(&f, sr), thick(Dash::Solid));
    e.arrow((1.0, 0.0), (pp, nf(pp)), arrow);
    e.marker((pp, nf(pp)), Shape::Dot, 1.0, BLACK);
    e.marker((1.0, 0.0), Shape::Dot, 1.0, BLACK);
    e.text((pp, nf(pp)), (0.0, 1.3), "$φ^+$", Anchor::Center);
    e.text((1.0, 0.0), (-0.5, -0.8), "$φ^-$", Anchor::Right);
    if let Some(pi) = an.phi_inf() {
        e.marker((pi, nf(pi)), Shape::Dot, 1.2, GREY);
        e.text((pi, nf(pi)), (-0.6, 0.8), "$φ_{inf}$", Anchor::Right);
    }
    // The inset: the sliver between the chord and the curve, enlarged.
    // The inset: the middle of the sliver, where it is widest, enlarged; its y range is
    // the curve's over that stretch with a margin of a fifth.
    let (z0, z1) = (pp + 0.3 * (1.0 - pp), pp + 0.7 * (1.0 - pp));
    let (ya, yb) = (nf(z0), nf(z1));
    let pad = 0.2 * (yb - ya).abs();
    let mut ins = Panel::new(
        rects[2],
        "",
        Axis::new(z0, z1, ""),
        Axis::new(ya.min(yb) - pad, ya.max(yb) + pad, ""),
    );
    ins.inset = true;
    // In the lower right of (e)'s axes, below the curve; a picture without ticks.
    ins.within = Some((2, (0.66, 0.64, 0.31, 0.32)));
    shade(&mut ins, sliver, INADMISSIBLE, Some(INADMISSIBLE_HATCH));
    ins.line(neg_flux_on(&f, sr, pp, 1.0), thick(Dash::Solid));
    ins.line(vec![(1.0, 0.0), (pp, nf(pp))], arrow);
    // Where the inset is taken from.
    e.line(
        vec![
            (z0, ya.min(yb) - pad),
            (z1, ya.min(yb) - pad),
            (z1, ya.max(yb) + pad),
            (z0, ya.max(yb) + pad),
            (z0, ya.min(yb) - pad),
        ],
        thin(),
    );
    let mut ff = sketch(rects[5], "(f) rarefaction fan");
    parallel(&mut ff, c(pp), 1.0, None);
    parallel(&mut ff, c(1.0), -1.0, None);
    fan(&mut ff, &f, sr, pp, 1.0);
    sketch_wave(&mut ff, "phi=0.75 edge", WaveKind::FanEdge, c(pp));
    sketch_wave(&mut ff, "phi=1 edge", WaveKind::FanEdge, c(1.0));
    scene.panels = vec![a, cc, e, b, d, ff, ins];
    scene.legend = vec![
        (Key::Line(thick(Dash::Solid)), "flux $-S_r F(φ)$".into()),
        (Key::Arrow(arrow), "chord from $φ^-$ to $φ^+$".into()),
        (
            Key::Swatch(ADMISSIBLE, Some(ADMISSIBLE_HATCH)),
            "left of the chord: admissible".into(),
        ),
        (
            Key::Swatch(INADMISSIBLE, Some(INADMISSIBLE_HATCH)),
            "right of the chord: not admissible".into(),
        ),
        (Key::Line(Stroke::wave(WaveKind::Shock)), "shock".into()),
    ];
    if has_semi {
        scene.legend.push((
            Key::Line(Stroke::wave(WaveKind::SemiShock)),
            "semi-shock".into(),
        ));
    }
    scene.legend.push((
        Key::Line(Stroke::wave(WaveKind::FanEdge)),
        "fan edge".into(),
    ));
    scene
        .legend
        .push((Key::Line(thin()), "characteristic".into()));
    Ok(scene)
}

/// Figure 7: homogeneous inflow, gamma = 0.9, S_r = 0.5, three phi0.
pub fn figure_7(
    set: &FluxSet,
    value: f64,
    sr: f64,
    phi0s: [f64; 3],
    opts: &Options,
) -> Result<Scene> {
    let f = set.at(value)?;
    let an = analyse(&f)?;
    let (mut scene, rects) = Scene::grid(
        &format!(
            "Figure 7: homogeneous inflow, {}, {}, $S_r = {sr}$",
            set.title(),
            set.label(value)
        ),
        page_width(opts, FULL_WIDTH_CM),
        opts.style.font,
        1,
        3,
        true,
        1.15,
    );
    let mut sols = Vec::new();
    for &phi0 in &phi0s {
        sols.push(solve_homogeneous(&f, &an, phi0, sr)?);
    }
    for (k, sol) in sols.iter().enumerate() {
        let s = Sol::Homogeneous(sol);
        let title = format!(
            "({}) $φ_0 = {}$: {}",
            ["a", "b", "c"][k],
            phi0s[k],
            regime_words(sol.regime.as_str())
        );
        scene.panels.push(solution_panel(
            &f,
            s,
            rects[k],
            &title,
            s.default_xi_max(),
            None,
        )?);
    }
    let all: Vec<Sol> = sols.iter().map(Sol::Homogeneous).collect();
    scene.legend = solution_legend(&all);
    Ok(scene)
}

/// Figure 9: the segregation distance xi_F against phi0 (5.14), S_r = 0.5, with the
/// inset xi_E (5.8); circles where the structure changes at phi_D.
fn figure_9(set: &FluxSet, opts: &Options) -> Result<Scene> {
    let sr = 0.5;
    let (mut scene, rects) = Scene::grid(
        &format!(
            "Figure 9: segregation distance $ξ_F$, {}, $S_r = {sr}$",
            set.title()
        ),
        page_width(opts, COLUMN_WIDTH_CM),
        opts.style.font,
        1,
        1,
        false,
        0.85,
    );
    let cases: Vec<(ExprFlux, Stroke, String)> = vec![
        (
            quadratic()?,
            Stroke::new(GREY, weight::THICK, Dash::Solid),
            "quadratic (2.14)".into(),
        ),
        (set.at(0.35)?, thick(Dash::Dashed), set.label(0.35)),
        (set.at(0.65)?, thick(Dash::Solid), set.label(0.65)),
        (set.at(0.9)?, thick(Dash::DashDot), set.label(0.9)),
    ];
    let phis: Vec<f64> = (1..160).map(|i| i as f64 / 160.0).collect();
    let mut curves = Vec::new();
    let mut ymax: f64 = 0.0;
    let mut emax: f64 = 0.0;
    for (f, stroke, label) in &cases {
        let an = analyse(f)?;
        let mut xf = Vec::new();
        let mut xe = Vec::new();
        for &p in &phis {
            let s = solve_homogeneous(f, &an, p, sr)?;
            if s.xi_f.is_finite() {
                xf.push((p, s.xi_f));
                ymax = ymax.max(s.xi_f);
            }
            if let Some(e) = s.e {
                xe.push((p, e.xi));
                emax = emax.max(e.xi);
            }
        }
        let change = match an.phi_d {
            Some(d) if d > 0.0 && d < 1.0 => Some((d, solve_homogeneous(f, &an, d, sr)?.xi_f)),
            _ => None,
        };
        curves.push((xf, xe, change, *stroke, label.clone()));
    }
    let mut p = Panel::new(
        rects[0],
        "",
        Axis::new(0.0, 1.0, "inflow concentration $φ_0$"),
        Axis::new(0.0, 1.08 * ymax, "segregation distance $ξ_F$"),
    );
    let mut has_change = false;
    for (xf, _, change, stroke, _) in &curves {
        p.line(xf.clone(), *stroke);
        if let Some(c) = change {
            p.marker(*c, Shape::Ring, 1.3, BLACK);
            has_change = true;
        }
    }
    // The inset: xi_E, top left.
    let mut inset = Panel::new(
        rects[0],
        "",
        Axis::new(0.0, 1.0, "$φ_0$"),
        Axis::new(0.0, 1.08 * emax.max(1e-3), "$ξ_E$"),
    );
    inset.inset = true;
    inset.within = Some((0, (0.2, 0.04, 0.42, 0.38)));
    for (_, xe, _, stroke, _) in &curves {
        if !xe.is_empty() {
            inset.line(xe.clone(), *stroke);
        }
    }
    scene.panels = vec![p, inset];
    scene.legend = curves
        .iter()
        .map(|c| (Key::Line(c.3), c.4.clone()))
        .collect();
    if has_change {
        scene.legend.push((
            Key::Marker(Shape::Ring, BLACK),
            "$φ_0 = φ_D$: change of structure".into(),
        ));
    }
    Ok(scene)
}

/// The (xi, psi) box around the non-centred fan DEFD of a graded solution, with a margin.
fn defd_box(sol: &segflux_generic::GradedSolution) -> Option<((f64, f64), (f64, f64))> {
    let d = sol.d?;
    let e = sol.e?;
    let f = sol.f;
    let pts = [d, e, f];
    if pts.iter().any(|p| !p.xi.is_finite()) {
        return None;
    }
    let (x0, x1) = pts.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
        (a.0.min(p.xi), a.1.max(p.xi))
    });
    let (y0, y1) = pts.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
        (a.0.min(p.psi), a.1.max(p.psi))
    });
    let mx = 0.12 * (x1 - x0).max(1e-6);
    let my = 0.15 * (y1 - y0).max(1e-6);
    Some((
        ((x0 - mx).max(0.0), x1 + mx),
        ((y0 - my).max(0.0), (y1 + my).min(1.0)),
    ))
}

/// Figure 10 (mapped coordinates) and, with a velocity profile, figure 13 (physical
/// coordinates): normally graded inflow, psi_A = 1/2, S_r = 0.5, gamma = 0.35, 0.65, 0.9,
/// two panels a row, and (d) the non-centred fan DEFD of (c) enlarged.
fn figure_10(set: &FluxSet, velocity: Option<VelocityProfile>, opts: &Options) -> Result<Scene> {
    let (sr, psi_a) = (0.5, 0.5);
    let n = if velocity.is_some() { 13 } else { 10 };
    let space = match &velocity {
        Some(VelocityProfile::Bagnold) => {
            " in physical space (Bagnold velocity (6.34))".to_string()
        }
        Some(v) => format!(" in physical space ({} velocity)", v.name()),
        None => String::new(),
    };
    let (mut scene, rects) = Scene::grid(
        &format!(
            "Figure {n}: normally graded inflow{space}, {}, $ψ_A = {psi_a}$, $S_r = {sr}$",
            set.title()
        ),
        page_width(opts, FULL_WIDTH_CM),
        opts.style.font,
        2,
        2,
        true,
        0.72,
    );
    let mut sols = Vec::new();
    let mut fluxes = Vec::new();
    for &v in &[0.35, 0.65, 0.9] {
        let f = set.at(v)?;
        let an = analyse(&f)?;
        sols.push(solve_graded(&f, &an, psi_a, sr)?);
        fluxes.push(f);
    }
    for (k, sol) in sols.iter().enumerate() {
        let s = Sol::Graded(sol);
        let title = format!(
            "({}) {}: {}",
            ["a", "b", "c"][k],
            set.label([0.35, 0.65, 0.9][k]),
            regime_words(sol.regime.as_str())
        );
        scene.panels.push(solution_panel(
            &fluxes[k],
            s,
            rects[k],
            &title,
            s.default_xi_max(),
            velocity.as_ref(),
        )?);
    }
    // (d): the non-centred fan of (c), where there is one; otherwise (c)'s key points.
    let c = &sols[2];
    let zoom = defd_box(c).or_else(|| {
        let x = Sol::Graded(c).xi_f();
        x.is_finite().then_some(((0.6 * x, 1.1 * x), (0.0, 1.0)))
    });
    if let Some((xr, yr)) = zoom {
        let yr = match &velocity {
            Some(v) => (v.z(yr.0).unwrap_or(0.0), v.z(yr.1).unwrap_or(1.0)),
            None => yr,
        };
        scene.panels.push(solution_view(
            &fluxes[2],
            Sol::Graded(c),
            rects[3],
            "(d) the non-centred fan of (c), enlarged",
            xr,
            yr,
            velocity.as_ref(),
        )?);
    }
    let all: Vec<Sol> = sols.iter().map(Sol::Graded).collect();
    scene.legend = solution_legend(&all);
    Ok(scene)
}

/// Figure 12 (a sketch in the paper), drawn from the solution: the non-centred fan DEFD
/// of figure 10(c) (gamma = 0.9, psi_A = 1/2, S_r = 0.5) with its characteristics.
fn figure_12(set: &FluxSet, opts: &Options) -> Result<Scene> {
    let (sr, psi_a, v) = (0.5, 0.5, 0.9);
    let f = set.at(v)?;
    let an = analyse(&f)?;
    let sol = solve_graded(&f, &an, psi_a, sr)?;
    let (mut scene, rects) = Scene::grid(
        &format!(
            "Figure 12: the non-centred fan DEFD, {}, {}, $ψ_A = {psi_a}$, $S_r = {sr}$",
            set.title(),
            set.label(v)
        ),
        page_width(opts, COLUMN_WIDTH_CM),
        opts.style.font,
        1,
        1,
        true,
        0.8,
    );
    let Some((xr, yr)) = defd_box(&sol) else {
        return Err(Error::Invalid(format!(
            "figure 12: {} at {} has no non-centred fan (regime {})",
            set.family,
            set.label(v),
            sol.regime.as_str()
        )));
    };
    scene.panels.push(solution_view(
        &f,
        Sol::Graded(&sol),
        rects[0],
        "",
        xr,
        yr,
        None,
    )?);
    scene.legend = solution_legend(&[Sol::Graded(&sol)]);
    Ok(scene)
}
