//! `segflux plot`: the same kinds of picture as the paper's figures for any flux.

use std::path::{Path, PathBuf};

use segflux_generic::{
    analyse, image_point, segregation_velocities, solve_graded, solve_homogeneous, ExprFlux, Flux,
    VelocityProfile,
};

use crate::panels::{solution_legend, solution_panel, Sol, LEVELS};
use crate::scene::{
    Anchor, Axis, ColorBar, Dash, Key, Palette, Panel, Scene, Shape, Stroke, TopAxis, BLACK, GREY,
};
use crate::Result;

fn one_panel(title: &str, colorbar: bool) -> (Scene, (i32, i32, i32, i32)) {
    let (mut scene, rects) = Scene::grid(title, (1100, 680), 1, 1, colorbar, 1);
    if colorbar {
        scene.colorbar = Some(ColorBar {
            palette: Palette::Concentration { levels: LEVELS },
            label: "φ".into(),
        });
    }
    (scene, rects[0])
}

fn space(velocity: Option<&VelocityProfile>) -> String {
    velocity.map_or(String::new(), |v| {
        format!(", physical space ({} velocity)", v.name())
    })
}

/// The homogeneous-inflow solution (section 5) of any flux as a scene.
pub fn homogeneous_scene(
    flux: &ExprFlux,
    phi0: f64,
    sr: f64,
    velocity: Option<&VelocityProfile>,
) -> Result<Scene> {
    let an = analyse(flux)?;
    let sol = solve_homogeneous(flux, &an, phi0, sr)?;
    let title = format!(
        "Homogeneous inflow, {}, φ0 = {phi0}, S_r = {sr}",
        flux.name()
    );
    solution_scene(
        flux,
        Sol::Homogeneous(&sol),
        &title,
        sol.regime.as_str(),
        velocity,
    )
}

/// The normally graded solution (section 6) of any flux as a scene.
pub fn graded_scene(
    flux: &ExprFlux,
    psi_a: f64,
    sr: f64,
    velocity: Option<&VelocityProfile>,
) -> Result<Scene> {
    let an = analyse(flux)?;
    let sol = solve_graded(flux, &an, psi_a, sr)?;
    let title = format!(
        "Normally graded inflow, {}, ψ_A = {psi_a}, S_r = {sr}",
        flux.name()
    );
    solution_scene(
        flux,
        Sol::Graded(&sol),
        &title,
        sol.regime.as_str(),
        velocity,
    )
}

/// One solution panel with its legend, titled by the problem and the regime.
fn solution_scene(
    flux: &ExprFlux,
    s: Sol,
    title: &str,
    regime: &str,
    velocity: Option<&VelocityProfile>,
) -> Result<Scene> {
    let (mut scene, rect) = one_panel(&format!("{title}{}", space(velocity)), true);
    let panel_title = format!("{regime} structure");
    scene.panels.push(solution_panel(
        flux,
        s,
        rect,
        &panel_title,
        s.default_xi_max(),
        velocity,
    )?);
    scene.legend = solution_legend();
    Ok(scene)
}

/// A flux: (a) -F with its maximum, inflection points, phi_C = 1°, phi_D and their
/// chords, and one image-point chord; (b) the segregation velocities (3.1) per unit S_r.
pub fn flux_scene(flux: &ExprFlux) -> Result<Scene> {
    let an = analyse(flux)?;
    let (mut scene, rects) = Scene::grid(
        &format!("Flux {}", flux.name()),
        (1500, 640),
        1,
        2,
        false,
        1,
    );
    let n = 81;
    let ph: Vec<f64> = (0..n).map(|i| i as f64 / (n - 1) as f64).collect();
    let ymin = ph.iter().map(|&p| -flux.f(p)).fold(0.0, f64::min);
    let mut a = Panel::new(
        rects[0],
        "(a) flux −F(φ)",
        Axis::new(0.0, 1.0, "small-particle concentration φ"),
        Axis::new(1.12 * ymin, 0.03, "−F(φ)"),
    );
    a.grid = true;
    a.line(
        ph.iter().map(|&p| (p, -flux.f(p))).collect(),
        Stroke::new(BLACK, 3, Dash::Solid),
    );
    let pt = |p: f64| (p, -flux.f(p));
    a.marker(pt(an.phi_max), Shape::Dot, 6, BLACK);
    a.text(pt(an.phi_max), (0, 18), "φ_max", Anchor::Center);
    for &p in &an.inflections {
        a.marker(pt(p), Shape::Dot, 7, GREY);
        a.text(pt(p), (10, 14), "φ_inf", Anchor::Left);
    }
    if let Some(c) = an.phi_c {
        a.line(vec![pt(c), pt(1.0)], Stroke::new(BLACK, 2, Dash::Dashed));
        a.marker(pt(c), Shape::Ring, 6, BLACK);
        a.text(pt(c), (0, 20), "φ_C = 1°", Anchor::Center);
    }
    if let Some(d) = an.phi_d {
        a.line(vec![pt(d), pt(1.0)], Stroke::new(BLACK, 2, Dash::Dashed));
        a.marker(pt(d), Shape::Ring, 6, BLACK);
        a.text(pt(d), (8, 16), "φ_D", Anchor::Left);
        // One image-point chord (3.6), half way between phi_D and 1.
        let p = 0.5 * (d + 1.0);
        if let Some(img) = image_point(flux, &an, p)? {
            a.line(vec![pt(p), pt(img)], Stroke::new(BLACK, 2, Dash::Solid));
            a.marker(pt(p), Shape::Dot, 5, BLACK);
            a.marker(pt(img), Shape::Dot, 5, BLACK);
            a.text(pt(img), (8, 16), "φ°", Anchor::Left);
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
        "(b) segregation velocities (3.1)",
        Axis::new(0.0, 1.0, "small-particle concentration φ"),
        Axis::new(0.0, 1.1 * ymax, "|w^ν − w| / S_r"),
    );
    b.grid = true;
    b.top = Some(TopAxis {
        a: 1.0,
        b: -1.0,
        label: "large-particle concentration 1 − φ".into(),
    });
    b.line(
        v.iter().map(|x| (x.0, x.1)).collect(),
        Stroke::new(GREY, 3, Dash::Solid),
    );
    b.line(
        v.iter().map(|x| (x.0, x.2)).collect(),
        Stroke::new(BLACK, 3, Dash::Solid),
    );
    if let Some(c) = an.phi_c {
        let w = segregation_velocities(flux, 1.0, c);
        b.marker((c, w.large.abs()), Shape::Dot, 6, GREY);
        b.text((c, w.large.abs()), (0, -16), "φ_crit", Anchor::Center);
    }
    scene.panels = vec![a, b];
    scene.legend = vec![
        (
            Key::Line(Stroke::new(BLACK, 3, Dash::Solid)),
            "−F(φ); small particles".into(),
        ),
        (
            Key::Line(Stroke::new(GREY, 3, Dash::Solid)),
            "large particles".into(),
        ),
        (Key::Marker(Shape::Dot, GREY), "inflection point".into()),
        (
            Key::Line(Stroke::new(BLACK, 2, Dash::Dashed)),
            "chords {φ_C, 1}, {φ_D, 1}".into(),
        ),
    ];
    Ok(scene)
}

/// Draw the homogeneous solution to `stem.svg` and `stem.png`.
pub fn plot_homogeneous(
    flux: &ExprFlux,
    phi0: f64,
    sr: f64,
    velocity: Option<&VelocityProfile>,
    stem: &Path,
) -> Result<Vec<PathBuf>> {
    crate::save(&homogeneous_scene(flux, phi0, sr, velocity)?, stem)
}

/// Draw the graded solution to `stem.svg` and `stem.png`.
pub fn plot_graded(
    flux: &ExprFlux,
    psi_a: f64,
    sr: f64,
    velocity: Option<&VelocityProfile>,
    stem: &Path,
) -> Result<Vec<PathBuf>> {
    crate::save(&graded_scene(flux, psi_a, sr, velocity)?, stem)
}

/// Draw a flux to `stem.svg` and `stem.png`.
pub fn plot_flux(flux: &ExprFlux, stem: &Path) -> Result<Vec<PathBuf>> {
    crate::save(&flux_scene(flux)?, stem)
}
