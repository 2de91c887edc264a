//! Regime maps, figures 8 and 11, drawn from the boundary curves: regions are polygons
//! bounded by the curves, so nothing is cell-stepped at any zoom.
//!
//! Figure 8 (homogeneous inflow): phi0 = phi_D(gamma) and phi0 = phi_inf(gamma), from the
//! flux analysis at each gamma (section 5.2). Figure 11 (graded inflow): for the cubic the
//! closed forms (6.26) [`segflux_cubic::graded::graded_boundary`] and psi_A*(gamma)
//! [`segflux_cubic::graded::graded_lower_limit`]; for other families the same boundaries
//! located on the solvers' regimes by bisection in psi_A at each gamma. The curves start
//! where the flux first has an inflection point in (0, 1) (gamma = 1/2 for the cubic),
//! found by bisection, at psi_A or phi0 = 1.

use segflux_generic::graded::graded_regime;
use segflux_generic::{analyse, solve_graded, ExprFlux, FluxAnalysis, GradedRegime};

use crate::draw::Options;
use crate::figures::{FluxSet, FIG7_PHI0};
use crate::plots::page_width;
use crate::scene::{
    weight, Anchor, Axis, Dash, Item, Key, Panel, Rgba, Scene, Shape, Stroke, BLACK,
    COLUMN_WIDTH_CM,
};
use crate::Result;

/// Samples of each boundary curve in the parameter (closed forms and flux analysis).
const CURVE_SAMPLES: usize = 400;
/// Samples of a boundary located by bisection on the solver (each sample costs
/// [`BISECT`] solves; at a column width, 1/64 of the axis is about 3 points, and the
/// samples cluster where the curves turn, at the ends).
const BISECT_SAMPLES: usize = 64;
/// Bisection steps for a boundary located on the solver's regime: 2^-24 of its bracket,
/// far below a line width.
const BISECT: usize = 24;

/// Region colours (a), (b), (c), (d): distinct hues with distinct greys (luminance
/// 0.86, 0.78, 0.69, 0.55), so the map reads in greyscale too.
pub const COLORS: [Rgba; 4] = [
    Rgba::rgb(222, 232, 245),
    Rgba::rgb(250, 200, 150),
    Rgba::rgb(160, 210, 150),
    Rgba::rgb(150, 140, 190),
];

/// Where the family first has an inflection point in (0, 1) over its range, if it does.
fn onset(set: &FluxSet) -> Option<f64> {
    let (lo, hi) = set.range;
    let has = |v: f64| -> bool {
        set.at(v)
            .ok()
            .and_then(|f| analyse(&f).ok())
            .and_then(|a| a.phi_inf())
            .is_some()
    };
    if !has(hi) {
        return None;
    }
    if has(lo) {
        return Some(lo);
    }
    let (mut a, mut b) = (lo, hi);
    for _ in 0..50 {
        let m = 0.5 * (a + b);
        if has(m) {
            b = m;
        } else {
            a = m;
        }
    }
    Some(b)
}

/// `n` + 1 parameter samples from `a` to `b`, clustered at both ends (Chebyshev spacing).
fn params_n(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..=n)
        .map(|i| {
            let t = i as f64 / n as f64;
            a + (b - a) * 0.5 * (1.0 - (std::f64::consts::PI * t).cos())
        })
        .collect()
}

fn params(a: f64, b: f64) -> Vec<f64> {
    params_n(a, b, CURVE_SAMPLES)
}

/// The sample of a curve nearest to parameter `v`.
fn nearest(c: &[(f64, f64)], v: f64) -> (f64, f64) {
    c.iter()
        .copied()
        .min_by(|a, b| (a.0 - v).abs().total_cmp(&(b.0 - v).abs()))
        .unwrap_or((v, 0.5))
}

/// The polygon between a lower and an upper curve sampled at the same parameters.
fn between(lower: &[(f64, f64)], upper: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut v: Vec<(f64, f64)> = lower.to_vec();
    v.extend(upper.iter().rev());
    v
}

fn swatch_legend(names: &[&str]) -> Vec<(Key, String)> {
    names
        .iter()
        .zip(COLORS)
        .map(|(n, c)| (Key::Swatch(c, None), n.to_string()))
        .collect()
}

fn region(p: &mut Panel, poly: Vec<(f64, f64)>, k: usize) {
    p.items.push(Item::Fill {
        polys: vec![poly],
        fill: COLORS[k],
        hatch: None,
    });
}

fn curve_stroke() -> Stroke {
    Stroke::new(BLACK, weight::THICK, Dash::Solid)
}

fn sym(set: &FluxSet) -> String {
    if set.param == "gamma" {
        "$γ$".into()
    } else {
        set.param.clone()
    }
}

fn set_title(set: &FluxSet) -> String {
    if set.family == "cubic" {
        "cubic flux (3.4)".into()
    } else {
        format!("{} flux", set.family)
    }
}

/// The boundary curves of figure 8: (phi_D, phi_inf) at each parameter from the onset.
type Curves = (Vec<(f64, f64)>, Vec<(f64, f64)>);

/// phi_D(v) and phi_inf(v) for v from the onset of non-convexity to the range's end.
pub fn homogeneous_boundaries(set: &FluxSet) -> Result<Option<Curves>> {
    let Some(v0) = onset(set) else {
        return Ok(None);
    };
    let mut d = vec![(v0, 1.0)];
    let mut inf = vec![(v0, 1.0)];
    for v in params(v0, set.range.1).into_iter().skip(1) {
        let a = analyse(&set.at(v)?)?;
        let Some(pi) = a.phi_inf() else { continue };
        inf.push((v, pi));
        // Without phi_D the semi-shock range is empty: the two curves coincide.
        d.push((v, a.phi_d.unwrap_or(pi)));
    }
    Ok(Some((d, inf)))
}

/// Figure 8: the (gamma, phi0) map of the homogeneous problem, with figure 7's values.
pub fn figure_8(set: &FluxSet, opts: &Options) -> Result<Scene> {
    let (mut scene, rects) = Scene::grid(
        &format!("Figure 8: homogeneous inflow regimes, {}", set_title(set)),
        page_width(opts, COLUMN_WIDTH_CM),
        opts.style.font,
        1,
        1,
        false,
        0.9,
    );
    let (lo, hi) = set.range;
    let mut p = Panel::new(
        rects[0],
        "",
        Axis::new(lo, hi, &format!("asymmetry {}", sym(set))),
        Axis::new(0.0, 1.0, "inflow concentration $φ_0$"),
    );
    region(&mut p, vec![(lo, 0.0), (hi, 0.0), (hi, 1.0), (lo, 1.0)], 0);
    let names = [
        "(a) three shocks",
        "(b) semi-shock and fan",
        "(c) rarefaction fan",
    ];
    let mut drawn = vec![names[0]];
    if let Some((d, inf)) = homogeneous_boundaries(set)? {
        let top: Vec<(f64, f64)> = inf.iter().map(|q| (q.0, 1.0)).collect();
        region(&mut p, between(&d, &inf), 1);
        region(&mut p, between(&inf, &top), 2);
        p.line(d.clone(), curve_stroke());
        p.line(inf.clone(), curve_stroke());
        drawn.extend([names[1], names[2]]);
        // Curve labels as the caption names them, on the side of region (a).
        let v0 = d[0].0;
        let at = |c: &[(f64, f64)], f: f64| nearest(c, v0 + f * (hi - v0));
        p.text(at(&d, 0.3), (-0.5, 0.0), "$φ_0 = φ_D$", Anchor::Right);
        p.text(at(&inf, 0.25), (0.3, -1.0), "$φ_0 = φ_{inf}$", Anchor::Left);
        let (b0, b1) = (at(&d, 0.9), at(&inf, 0.9));
        p.text(
            (b0.0, 0.5 * (b0.1 + b1.1)),
            (0.0, 0.0),
            "(b)",
            Anchor::Center,
        );
        let c0 = at(&inf, 0.8);
        p.text(
            (c0.0, 0.5 * (c0.1 + 1.0)),
            (0.0, 0.0),
            "(c)",
            Anchor::Center,
        );
    }
    p.text_fixed(
        (lo + 0.3 * (hi - lo), 0.5),
        (0.0, 0.0),
        "(a)",
        Anchor::Center,
    );
    let v = 0.9;
    if v >= lo && v <= hi {
        for (k, phi0) in FIG7_PHI0.iter().enumerate() {
            p.marker((v, *phi0), Shape::Cross, 1.3, BLACK);
            p.text(
                (v, *phi0),
                (-0.8, 0.0),
                &format!("7({})", ["a", "b", "c"][k]),
                Anchor::Right,
            );
        }
        p.marker((v, 0.65), Shape::Ring, 1.3, BLACK);
        p.text((v, 0.65), (-0.8, 0.0), "caption 7(c)", Anchor::Right);
    }
    scene.panels = vec![p];
    scene.legend = swatch_legend(&drawn);
    scene
        .legend
        .push((Key::Marker(Shape::Cross, BLACK), "figure 7 as drawn".into()));
    scene.legend.push((
        Key::Marker(Shape::Ring, BLACK),
        "figure 7(c) caption: $φ_0 = 0.65$ (a semi-shock)".into(),
    ));
    Ok(scene)
}

/// The regime of the graded problem as an index: (a) 0, (b) 1, (c) 2, and 3 for what
/// lies below psi_A* (a structure beyond the paper's, or no solution from this solver).
fn graded_class(f: &ExprFlux, an: &FluxAnalysis, psi_a: f64, sr: f64) -> usize {
    match solve_graded(f, an, psi_a, sr).map(|s| s.regime) {
        Ok(GradedRegime::Convex) => 0,
        Ok(GradedRegime::NonConvex) => 1,
        Ok(GradedRegime::NonConvexSemiShock) => 2,
        _ => 3,
    }
}

/// Bisection in psi_A on [0, hi] for where `below(psi_A)` stops holding (it holds below
/// the boundary and not above).
fn bisect_psi(hi: f64, below: impl Fn(f64) -> bool) -> f64 {
    let (mut a, mut b) = (0.0, hi);
    for _ in 0..BISECT {
        let m = 0.5 * (a + b);
        if below(m) {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

/// (6.26) and psi_A* at one parameter value, located on the solvers: (6.26) where the
/// regime test (6.9) at phi_D changes sign (`graded_regime`, no solve needed), psi_A*
/// where the full solve stops giving structure (c).
fn bisected_boundaries(set: &FluxSet, v: f64, sr: f64) -> Option<(f64, f64)> {
    let f = set.at(v).ok()?;
    let an = analyse(&f).ok()?;
    let b = bisect_psi(1.0, |psi| {
        !matches!(
            graded_regime(&f, &an, psi),
            Ok((GradedRegime::NonConvex, _)) | Ok((GradedRegime::Convex, _))
        )
    });
    let lower = bisect_psi(b, |psi| graded_class(&f, &an, psi, sr) == 3);
    Some((b, lower.min(b)))
}

/// The boundary curves of figure 11 from the onset of non-convexity: (6.26) between
/// (b) and (c), and psi_A* below (c).
pub fn graded_boundaries(set: &FluxSet, sr: f64) -> Option<Curves> {
    let v0 = onset(set)?;
    let cubic = set.family == "cubic" && set.param == "gamma" && set.fixed.is_empty();
    let mut b = Vec::new();
    let mut lower = Vec::new();
    let n = if cubic { CURVE_SAMPLES } else { BISECT_SAMPLES };
    for v in params_n(v0, set.range.1, n) {
        if cubic {
            b.push((v, segflux_cubic::graded::graded_boundary(v)));
            lower.push((v, segflux_cubic::graded::graded_lower_limit(v)));
        } else if let Some((x, y)) = bisected_boundaries(set, v, sr) {
            b.push((v, x));
            lower.push((v, y));
        }
    }
    if let (Some(f), Some(l)) = (b.first_mut(), lower.first_mut()) {
        // At the onset the boundary starts at psi_A = 0 (no semi-shock range yet).
        *f = (v0, f.1.min(1.0));
        *l = (v0, l.1.min(f.1));
    }
    Some((b, lower))
}

/// Figure 11: the (gamma, psi_A) map of the normally graded problem, with figure 10's values.
pub fn figure_11(set: &FluxSet, opts: &Options) -> Result<Scene> {
    let sr = 0.5;
    let (mut scene, rects) = Scene::grid(
        &format!(
            "Figure 11: normally graded inflow regimes, {}",
            set_title(set)
        ),
        page_width(opts, COLUMN_WIDTH_CM),
        opts.style.font,
        1,
        1,
        false,
        0.9,
    );
    let (lo, hi) = set.range;
    let mut p = Panel::new(
        rects[0],
        "",
        Axis::new(lo, hi, &format!("asymmetry {}", sym(set))),
        Axis::new(0.0, 1.0, "initial interface height $ψ_A$"),
    );
    let names = [
        "(a) convex: fan and shocks",
        "(b) semi-shock AC, shock BF",
        "(c) semi-shock DE, non-centred fan",
        "(d) $ψ_A < ψ_A^*$: DE meets AC at G, a lens of mixture",
    ];
    region(&mut p, vec![(lo, 0.0), (hi, 0.0), (hi, 1.0), (lo, 1.0)], 0);
    let mut drawn = vec![names[0]];
    if let Some((b, lower)) = graded_boundaries(set, sr) {
        let v0 = b[0].0;
        let top: Vec<(f64, f64)> = b.iter().map(|q| (q.0, 1.0)).collect();
        let base: Vec<(f64, f64)> = b.iter().map(|q| (q.0, 0.0)).collect();
        region(&mut p, between(&b, &top), 1);
        region(&mut p, between(&lower, &b), 2);
        region(&mut p, between(&base, &lower), 3);
        // The onset line between (a) and the rest.
        p.line(vec![(v0, 0.0), (v0, 1.0)], curve_stroke());
        p.line(b.clone(), curve_stroke());
        p.line(lower.clone(), curve_stroke());
        drawn.extend([names[1], names[2], names[3]]);
        let at = |c: &[(f64, f64)], f: f64| nearest(c, v0 + f * (hi - v0));
        // (6.26) is the cubic's closed form of phi_F = phi_D; other families get the
        // condition itself.
        let name = if set.family == "cubic" {
            "(6.26)"
        } else {
            "$φ_F = φ_D$"
        };
        p.text(at(&b, 0.35), (0.6, 0.0), name, Anchor::Left);
        p.text(at(&lower, 0.6), (0.0, -1.0), "$ψ_A^*$", Anchor::Center);
        // Region letters clear of the crosses at psi_A = 1/2.
        let q = at(&b, 0.2);
        p.text(
            (q.0, q.1 + 0.75 * (1.0 - q.1)),
            (0.0, 0.0),
            "(b)",
            Anchor::Center,
        );
        let (q, r) = (at(&b, 0.8), at(&lower, 0.8));
        p.text(
            (q.0, r.1 + 0.25 * (q.1 - r.1)),
            (0.0, 0.0),
            "(c)",
            Anchor::Center,
        );
        let r = at(&lower, 0.93);
        p.text((r.0, 0.45 * r.1), (0.0, 0.0), "(d)", Anchor::Center);
    }
    p.text_fixed(
        (lo + 0.25 * (hi - lo), 0.5),
        (0.0, 0.0),
        "(a)",
        Anchor::Center,
    );
    for (k, v) in [0.35, 0.65, 0.9].iter().enumerate() {
        if *v < lo || *v > hi {
            continue;
        }
        p.marker((*v, 0.5), Shape::Cross, 1.3, BLACK);
        p.text(
            (*v, 0.5),
            (0.0, -1.1),
            &format!("10({})", ["a", "b", "c"][k]),
            Anchor::Center,
        );
    }
    scene.panels = vec![p];
    scene.legend = swatch_legend(&drawn);
    scene
        .legend
        .push((Key::Marker(Shape::Cross, BLACK), "figures 10 and 13".into()));
    Ok(scene)
}
