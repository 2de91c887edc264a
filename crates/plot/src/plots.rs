//! `segflux plot`: the same kinds of picture as the paper's figures for any flux.

use std::path::{Path, PathBuf};

use segflux_generic::{
    analyse, image_point, segregation_velocities, solve_graded, solve_homogeneous, ExprFlux, Flux,
    VelocityProfile,
};

use crate::draw::Options;
use crate::panels::{solution_legend, solution_panel, Sol};
use crate::render::Output;
use crate::scene::{
    weight, Anchor, Axis, Dash, Key, Panel, Scene, Shape, Stroke, TopAxis, BLACK, COLUMN_WIDTH_CM,
    FULL_WIDTH_CM, GREY, PT_PER_CM,
};
use crate::Result;

/// The page width: the one asked for, or `default_cm`.
pub(crate) fn page_width(opts: &Options, default_cm: f64) -> f64 {
    opts.width.unwrap_or(default_cm * PT_PER_CM)
}

fn space(velocity: Option<&VelocityProfile>) -> String {
    velocity.map_or(String::new(), |v| {
        format!(", physical space ({} velocity)", v.name())
    })
}

/// A regime name in words, for panel titles.
pub fn regime_words(name: &str) -> String {
    match name {
        "three-shock" => "three shocks".into(),
        "semi-shock" => "semi-shock and fan".into(),
        "fan" => "rarefaction fan".into(),
        "convex" => "convex flux".into(),
        "non-convex" => "semi-shock AC, shock BF".into(),
        "non-convex-semi-shock" => "semi-shock DE, non-centred fan".into(),
        "non-convex-pinched" => "DE meets AC at G: a lens of mixture".into(),
        other => other.replace('-', " "),
    }
}

/// The homogeneous-inflow solution (section 5) of any flux as a scene.
pub fn homogeneous_scene(
    flux: &ExprFlux,
    phi0: f64,
    sr: f64,
    velocity: Option<&VelocityProfile>,
    opts: &Options,
) -> Result<Scene> {
    let an = analyse(flux)?;
    let sol = solve_homogeneous(flux, &an, phi0, sr)?;
    let title = format!(
        "Homogeneous inflow, {}, $φ_0 = {phi0}$, $S_r = {sr}$",
        flux.name()
    );
    solution_scene(
        flux,
        Sol::Homogeneous(&sol),
        &title,
        sol.regime.as_str(),
        velocity,
        opts,
    )
}

/// The normally graded solution (section 6) of any flux as a scene.
pub fn graded_scene(
    flux: &ExprFlux,
    psi_a: f64,
    sr: f64,
    velocity: Option<&VelocityProfile>,
    opts: &Options,
) -> Result<Scene> {
    let an = analyse(flux)?;
    let sol = solve_graded(flux, &an, psi_a, sr)?;
    let title = format!(
        "Normally graded inflow, {}, $ψ_A = {psi_a}$, $S_r = {sr}$",
        flux.name()
    );
    solution_scene(
        flux,
        Sol::Graded(&sol),
        &title,
        sol.regime.as_str(),
        velocity,
        opts,
    )
}

/// One solution panel with its legend, titled by the regime in words.
fn solution_scene(
    flux: &ExprFlux,
    s: Sol,
    title: &str,
    regime: &str,
    velocity: Option<&VelocityProfile>,
    opts: &Options,
) -> Result<Scene> {
    let w = page_width(opts, COLUMN_WIDTH_CM);
    let (mut scene, rects) = Scene::grid(
        &format!("{title}{}", space(velocity)),
        w,
        opts.style.font,
        1,
        1,
        true,
        0.78,
    );
    scene.panels.push(solution_panel(
        flux,
        s,
        rects[0],
        &regime_words(regime),
        s.default_xi_max(),
        velocity,
    )?);
    crate::crowd::resolve(flux, s, &mut scene, 0, velocity, opts)?;
    scene.legend = solution_legend(&[s]);
    Ok(scene)
}

/// A flux: (a) -F with its maximum, inflection points, phi_C = 1°, phi_D and their
/// chords, and one image-point chord; (b) the segregation velocities (3.1) per unit S_r.
pub fn flux_scene(flux: &ExprFlux, opts: &Options) -> Result<Scene> {
    let an = analyse(flux)?;
    let w = page_width(opts, FULL_WIDTH_CM);
    let (mut scene, rects) = Scene::grid(
        &format!("Flux {}", flux.name()),
        w,
        opts.style.font,
        1,
        2,
        false,
        0.9,
    );
    let n = 161;
    let ph: Vec<f64> = (0..n).map(|i| i as f64 / (n - 1) as f64).collect();
    let ymin = ph.iter().map(|&p| -flux.f(p)).fold(0.0, f64::min);
    let mut a = Panel::new(
        rects[0],
        "(a) flux",
        Axis::new(0.0, 1.0, "small-particle concentration $φ$"),
        Axis::new(1.12 * ymin, 0.03 * ymin.abs().max(1e-3), "$-F(φ)$"),
    );
    let thick = Stroke::new(BLACK, weight::THICK, Dash::Solid);
    let chord = Stroke::new(BLACK, weight::MEDIUM, Dash::Dashed);
    a.line(ph.iter().map(|&p| (p, -flux.f(p))).collect(), thick);
    let pt = |p: f64| (p, -flux.f(p));
    a.marker(pt(an.phi_max), Shape::Dot, 1.0, BLACK);
    a.text(pt(an.phi_max), (0.0, 1.2), "$φ_{max}$", Anchor::Center);
    for &p in &an.inflections {
        a.marker(pt(p), Shape::Dot, 1.2, GREY);
        a.text(pt(p), (0.5, 1.0), "$φ_{inf}$", Anchor::Left);
    }
    let mut has_chords = false;
    if let Some(c) = an.phi_c {
        a.line(vec![pt(c), pt(1.0)], chord);
        a.marker(pt(c), Shape::Ring, 1.0, BLACK);
        a.text(pt(c), (0.0, 1.3), "$φ_C = 1°$", Anchor::Center);
        has_chords = true;
    }
    let mut has_image = false;
    if let Some(d) = an.phi_d {
        a.line(vec![pt(d), pt(1.0)], chord);
        a.marker(pt(d), Shape::Ring, 1.0, BLACK);
        a.text(pt(d), (0.5, 1.0), "$φ_D$", Anchor::Left);
        // One image-point chord (3.6), half way between phi_D and 1.
        let p = 0.5 * (d + 1.0);
        if let Some(img) = image_point(flux, &an, p)? {
            a.line(
                vec![pt(p), pt(img)],
                Stroke::new(BLACK, weight::MEDIUM, Dash::Solid),
            );
            a.marker(pt(p), Shape::Dot, 1.0, BLACK);
            a.marker(pt(img), Shape::Dot, 1.0, BLACK);
            a.text(pt(p), (0.0, -1.2), "$φ$", Anchor::Center);
            a.text(pt(img), (0.0, -1.2), "$φ°$", Anchor::Center);
            has_image = true;
        }
    }
    let v: Vec<(f64, f64, f64)> = ph
        .iter()
        .map(|&p| {
            let w = segregation_velocities(flux, 1.0, p);
            (p, w.large.abs(), w.small.abs())
        })
        .collect();
    let ymax = v.iter().fold(0.0f64, |m, x| m.max(x.1).max(x.2));
    let mut b = Panel::new(
        rects[1],
        "(b) segregation speeds (3.1)",
        Axis::new(0.0, 1.0, "small-particle concentration $φ$"),
        Axis::new(0.0, 1.1 * ymax, "$|w^ν - w| / S_r$"),
    );
    b.top = Some(TopAxis {
        a: 1.0,
        b: -1.0,
        label: "large-particle concentration $1 - φ$".into(),
    });
    b.line(
        v.iter().map(|x| (x.0, x.1)).collect(),
        Stroke::new(GREY, weight::THICK, Dash::Solid),
    );
    b.line(v.iter().map(|x| (x.0, x.2)).collect(), thick);
    if let Some(c) = an.phi_c {
        let w = segregation_velocities(flux, 1.0, c);
        b.marker((c, w.large.abs()), Shape::Dot, 1.2, GREY);
        b.text(
            (c, w.large.abs()),
            (0.0, -1.2),
            "$φ_{crit}$",
            Anchor::Center,
        );
    }
    scene.panels = vec![a, b];
    scene.legend = vec![
        (Key::Line(thick), "$-F(φ)$; small particles".into()),
        (
            Key::Line(Stroke::new(GREY, weight::THICK, Dash::Solid)),
            "large particles".into(),
        ),
    ];
    if !an.inflections.is_empty() {
        scene
            .legend
            .push((Key::Marker(Shape::Dot, GREY), "inflection point".into()));
    }
    if has_chords {
        scene
            .legend
            .push((Key::Line(chord), "chords {$φ_C$, 1}, {$φ_D$, 1}".into()));
    }
    if has_image {
        scene.legend.push((
            Key::Line(Stroke::new(BLACK, weight::MEDIUM, Dash::Solid)),
            "image pair {$φ$, $φ°$} (3.6)".into(),
        ));
    }
    Ok(scene)
}

/// Draw the homogeneous solution to `stem` in the formats asked for.
pub fn plot_homogeneous(
    flux: &ExprFlux,
    phi0: f64,
    sr: f64,
    velocity: Option<&VelocityProfile>,
    stem: &Path,
    out: &Output,
) -> Result<Vec<PathBuf>> {
    crate::save(
        &homogeneous_scene(flux, phi0, sr, velocity, &out.opts)?,
        stem,
        out,
    )
}

/// Draw the graded solution to `stem` in the formats asked for.
pub fn plot_graded(
    flux: &ExprFlux,
    psi_a: f64,
    sr: f64,
    velocity: Option<&VelocityProfile>,
    stem: &Path,
    out: &Output,
) -> Result<Vec<PathBuf>> {
    crate::save(
        &graded_scene(flux, psi_a, sr, velocity, &out.opts)?,
        stem,
        out,
    )
}

/// Draw a flux to `stem` in the formats asked for.
pub fn plot_flux(flux: &ExprFlux, stem: &Path, out: &Output) -> Result<Vec<PathBuf>> {
    crate::save(&flux_scene(flux, &out.opts)?, stem, out)
}
