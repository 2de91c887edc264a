//! Regime maps, figures 8 and 11: which structure each (parameter, phi0) or
//! (parameter, psi_A) gives, read from the solvers' `regime`, with the boundaries located
//! by bisection on the regime and the figures' parameter values marked.

use segflux_generic::{analyse, solve_graded, solve_homogeneous, GradedRegime, HomogeneousRegime};

use crate::figures::{FluxSet, FIG7_PHI0};
use crate::scene::{
    Anchor, Axis, Dash, Item, Key, Palette, Panel, Rgba, Scene, Shape, Stroke, BLACK,
};
use crate::Result;

/// Cells of the regime raster (each cell is one solve).
const CELLS: (usize, usize) = (90, 90);
/// Bisection steps locating a boundary between two cells.
const BISECT: usize = 24;

/// Region colours (a), (b), (c).
const COLORS: [Rgba; 3] = [
    Rgba::rgb(205, 222, 240),
    Rgba::rgb(251, 215, 170),
    Rgba::rgb(203, 232, 192),
];

/// Classify a point, or None where the solver refuses it.
type Classify<'a> = dyn Fn(f64, f64) -> Option<usize> + 'a;

fn bisect(g: &Classify<'_>, a: (f64, f64), b: (f64, f64), ra: usize) -> (f64, f64) {
    let (mut a, mut b) = (a, b);
    for _ in 0..BISECT {
        let m = (0.5 * (a.0 + b.0), 0.5 * (a.1 + b.1));
        if g(m.0, m.1) == Some(ra) {
            a = m;
        } else {
            b = m;
        }
    }
    (0.5 * (a.0 + b.0), 0.5 * (a.1 + b.1))
}

/// Split sorted points into runs where consecutive points are closer than `gap` in the
/// sort coordinate.
fn runs(mut pts: Vec<(f64, f64)>, by_x: bool, gap: f64) -> Vec<Vec<(f64, f64)>> {
    let key = |p: &(f64, f64)| if by_x { p.0 } else { p.1 };
    pts.sort_by(|a, b| key(a).total_cmp(&key(b)));
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    for p in pts {
        match out.last_mut() {
            Some(r) if key(&p) - key(r.last().expect("non-empty")) < gap => r.push(p),
            _ => out.push(vec![p]),
        }
    }
    out.retain(|r| r.len() >= 2);
    out
}

/// A regime map panel of `classify` over `xr` x (0, 1).
fn regime_panel(
    rect: (i32, i32, i32, i32),
    x: Axis,
    y: Axis,
    classify: &Classify<'_>,
    names: [&str; 3],
    avoid: &[(f64, f64)],
) -> Panel {
    let (xr, yr) = (x.range, y.range);
    let (nx, ny) = CELLS;
    let dx = (xr.1 - xr.0) / nx as f64;
    let dy = (yr.1 - yr.0) / ny as f64;
    let cx = |i: usize| xr.0 + (i as f64 + 0.5) * dx;
    let cy = |j: usize| yr.0 + (j as f64 + 0.5) * dy;
    let mut cat = vec![None; nx * ny];
    for i in 0..nx {
        for j in 0..ny {
            cat[j * nx + i] = classify(cx(i), cy(j));
        }
    }
    let values: Vec<f64> = cat
        .iter()
        .map(|c| c.map_or(f64::NAN, |k| k as f64))
        .collect();
    let mut panel = Panel::new(rect, "", x, y);
    panel.items.push(Item::Raster {
        nx,
        ny,
        values,
        palette: Palette::Categories(COLORS.to_vec()),
    });
    // Boundaries: bisection across each change between neighbouring cells, up the
    // columns (curves as functions of x) and along the rows (for steep ones).
    let mut col_pts: Vec<((usize, usize), (f64, f64))> = Vec::new();
    let mut row_pts: Vec<((usize, usize), (f64, f64))> = Vec::new();
    for i in 0..nx {
        for j in 0..ny - 1 {
            if let (Some(a), Some(b)) = (cat[j * nx + i], cat[(j + 1) * nx + i]) {
                if a != b {
                    let p = bisect(classify, (cx(i), cy(j)), (cx(i), cy(j + 1)), a);
                    col_pts.push(((a.min(b), a.max(b)), p));
                }
            }
        }
    }
    for j in 0..ny {
        for i in 0..nx - 1 {
            if let (Some(a), Some(b)) = (cat[j * nx + i], cat[j * nx + i + 1]) {
                if a != b {
                    let p = bisect(classify, (cx(i), cy(j)), (cx(i + 1), cy(j)), a);
                    // Keep only where the column scan does not already see this boundary.
                    let seen = col_pts.iter().any(|(k, q)| {
                        *k == (a.min(b), a.max(b))
                            && (q.0 - p.0).abs() < 1.5 * dx
                            && (q.1 - p.1).abs() < 1.5 * dy
                    });
                    if !seen {
                        row_pts.push(((a.min(b), a.max(b)), p));
                    }
                }
            }
        }
    }
    let stroke = Stroke::new(BLACK, 2, Dash::Solid);
    for key in [(0, 1), (0, 2), (1, 2)] {
        let pts: Vec<(f64, f64)> = col_pts
            .iter()
            .filter(|(k, _)| *k == key)
            .map(|x| x.1)
            .collect();
        for r in runs(pts, true, 2.5 * dx) {
            panel.line(r, stroke);
        }
        let pts: Vec<(f64, f64)> = row_pts
            .iter()
            .filter(|(k, _)| *k == key)
            .map(|x| x.1)
            .collect();
        for r in runs(pts, false, 2.5 * dy) {
            panel.line(r, stroke);
        }
    }
    // Region labels where the region is widest: the cell farthest from the region's
    // edge and from the marked points (labels are wide, so x distances count less).
    let to_cells = |p: &(f64, f64)| ((p.0 - xr.0) / dx - 0.5, (p.1 - yr.0) / dy - 0.5);
    let avoid: Vec<(f64, f64)> = avoid.iter().map(to_cells).collect();
    for (k, name) in names.iter().enumerate() {
        let inside = |i: i64, j: i64| {
            i >= 0
                && j >= 0
                && (i as usize) < nx
                && (j as usize) < ny
                && cat[j as usize * nx + i as usize] == Some(k)
        };
        let mut members = Vec::new();
        let mut edge: Vec<(f64, f64)> = avoid.clone();
        for i in 0..nx as i64 {
            for j in 0..ny as i64 {
                if !inside(i, j) {
                    continue;
                }
                members.push((i as f64, j as f64));
                if !(inside(i - 1, j) && inside(i + 1, j) && inside(i, j - 1) && inside(i, j + 1)) {
                    edge.push((i as f64, j as f64));
                }
            }
        }
        if members.len() < 20 {
            continue;
        }
        let dist = |m: &(f64, f64)| {
            edge.iter()
                .map(|e| ((m.0 - e.0) / 2.5).powi(2) + (m.1 - e.1).powi(2))
                .fold(f64::INFINITY, f64::min)
        };
        let best = members
            .iter()
            .max_by(|a, b| dist(a).total_cmp(&dist(b)))
            .expect("non-empty");
        let at = (xr.0 + (best.0 + 0.5) * dx, yr.0 + (best.1 + 0.5) * dy);
        panel.text(at, (0, 0), name, Anchor::Center);
    }
    panel
}

fn homogeneous_index(r: HomogeneousRegime) -> usize {
    match r {
        HomogeneousRegime::ThreeShock => 0,
        HomogeneousRegime::SemiShock => 1,
        HomogeneousRegime::Fan => 2,
    }
}

fn graded_index(r: GradedRegime) -> usize {
    match r {
        GradedRegime::Convex => 0,
        GradedRegime::NonConvex => 1,
        GradedRegime::NonConvexSemiShock => 2,
        GradedRegime::NonConvexPinched => 3,
    }
}

fn legend(names: [&str; 3]) -> Vec<(Key, String)> {
    let mut v: Vec<(Key, String)> = names
        .iter()
        .zip(COLORS)
        .map(|(n, c)| (Key::Swatch(c), n.to_string()))
        .collect();
    v.push((
        Key::Line(Stroke::new(BLACK, 2, Dash::Solid)),
        "regime boundary".into(),
    ));
    v
}

/// Figure 8: the (gamma, phi0) map of the homogeneous problem, with figure 7's values.
pub fn figure_8(set: &FluxSet) -> Result<Scene> {
    let sr = 0.5;
    let (mut scene, rects) = Scene::grid(
        &format!("Figure 8: homogeneous inflow regimes, {}", set_title(set)),
        (1000, 820),
        1,
        1,
        false,
        2,
    );
    let classify = |v: f64, phi0: f64| -> Option<usize> {
        let f = set.at(v).ok()?;
        let an = analyse(&f).ok()?;
        solve_homogeneous(&f, &an, phi0, sr)
            .ok()
            .map(|s| homogeneous_index(s.regime))
    };
    let names = [
        "(a) three shocks",
        "(b) semi-shock + fan",
        "(c) rarefaction fan",
    ];
    let mut p = regime_panel(
        rects[0],
        Axis::new(set.range.0, set.range.1, &format!("asymmetry {}", sym(set))),
        Axis::new(0.0, 1.0, "inflow concentration φ0"),
        &classify,
        names,
        &[(0.9, 0.08), (0.9, 0.5), (0.9, 0.65), (0.9, 0.75)],
    );
    let v = 0.9;
    for (k, phi0) in FIG7_PHI0.iter().enumerate() {
        p.marker((v, *phi0), Shape::Cross, 7, BLACK);
        p.text(
            (v, *phi0),
            (12, 0),
            &format!("7({})", ["a", "b", "c"][k]),
            Anchor::Left,
        );
    }
    p.marker((v, 0.65), Shape::Ring, 6, BLACK);
    p.text((v, 0.65), (-12, 0), "caption 7(c)", Anchor::Right);
    scene.panels = vec![p];
    scene.legend = legend(names);
    scene
        .legend
        .push((Key::Marker(Shape::Cross, BLACK), "figure 7 as drawn".into()));
    scene.legend.push((
        Key::Marker(Shape::Ring, BLACK),
        "figure 7(c) caption: φ0 = 0.65 (a semi-shock)".into(),
    ));
    Ok(scene)
}

/// Figure 11: the (gamma, psi_A) map of the normally graded problem, with figure 10's values.
pub fn figure_11(set: &FluxSet) -> Result<Scene> {
    let sr = 0.5;
    let (mut scene, rects) = Scene::grid(
        &format!(
            "Figure 11: normally graded inflow regimes, {}",
            set_title(set)
        ),
        (1000, 820),
        1,
        1,
        false,
        2,
    );
    let classify = |v: f64, psi_a: f64| -> Option<usize> {
        let f = set.at(v).ok()?;
        let an = analyse(&f).ok()?;
        solve_graded(&f, &an, psi_a, sr)
            .ok()
            .map(|s| graded_index(s.regime))
    };
    let names = [
        "(a) convex",
        "(b) semi-shock AC, shock BF",
        "(c) semi-shock DE, non-centred fan",
    ];
    let mut p = regime_panel(
        rects[0],
        Axis::new(set.range.0, set.range.1, &format!("asymmetry {}", sym(set))),
        Axis::new(0.0, 1.0, "initial interface height ψ_A"),
        &classify,
        names,
        &[(0.35, 0.5), (0.65, 0.5), (0.9, 0.5)],
    );
    for (k, v) in [0.35, 0.65, 0.9].iter().enumerate() {
        p.marker((*v, 0.5), Shape::Cross, 7, BLACK);
        p.text(
            (*v, 0.5),
            (0, -16),
            &format!("10({})", ["a", "b", "c"][k]),
            Anchor::Center,
        );
    }
    scene.panels = vec![p];
    scene.legend = legend(names);
    scene
        .legend
        .push((Key::Marker(Shape::Cross, BLACK), "figures 10 and 13".into()));
    scene.legend.push((
        Key::Swatch(crate::scene::WHITE),
        "white: the solver gives no solution".into(),
    ));
    Ok(scene)
}

fn sym(set: &FluxSet) -> String {
    if set.param == "gamma" {
        "γ".into()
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
