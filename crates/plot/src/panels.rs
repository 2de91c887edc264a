//! Panels of solutions in (xi, psi) or, through a velocity profile, in (x, z): the
//! concentration as a filled contour, the waves, thin characteristics and the key points.
//! Everything is read from the `Solution` and the `Flux`; nothing is solved here.

use segflux_generic::solution::WaveName;
use segflux_generic::{
    characteristic_speed, Field, Flux, GradedSolution, HomogeneousSolution, Point, VelocityProfile,
    Wave, WaveKind,
};

use crate::scene::{Anchor, Axis, Item, Key, Panel, Rect, Shape, Stroke, WaveTag, BLACK};
use crate::Result;

/// Key points closer than this (relative in xi, absolute in psi) are one point with one
/// label: the construction places a coinciding pair (H at C) at the same station up to
/// its root-finding tolerance, far below this, and distinct points lie far above it.
const COINCIDENT: f64 = 1e-9;
/// Number of concentration bands of the filled contour.
pub const LEVELS: usize = 20;
/// Every this many samples of a curved wave (65 samples, uniform in phi), a fan
/// characteristic is drawn to it (about 8 per fan: black lines, so not too many).
const CHAR_STEP: usize = 8;
/// Characteristics drawn from the inflow boundary, and from each of the base and surface.
const BOUNDARY_CHARS: (usize, usize) = (8, 14);
/// Points per straight segment when it is mapped to physical coordinates (it becomes a curve).
const MAP_SAMPLES: usize = 48;

/// A solution of either problem, for drawing.
#[derive(Debug, Clone, Copy)]
pub enum Sol<'a> {
    /// Homogeneous inflow, section 5.
    Homogeneous(&'a HomogeneousSolution),
    /// Normally graded inflow, section 6.
    Graded(&'a GradedSolution),
}

impl Sol<'_> {
    /// Its waves.
    pub fn waves(&self) -> &[Wave] {
        match self {
            Sol::Homogeneous(s) => &s.waves,
            Sol::Graded(s) => &s.waves,
        }
    }
    fn sr(&self) -> f64 {
        match self {
            Sol::Homogeneous(s) => s.sr,
            Sol::Graded(s) => s.sr,
        }
    }
    /// The centre of the centred fan (A).
    fn centre(&self) -> Point {
        match self {
            // The fan of a mirrored homogeneous solution is centred at B (0, 1).
            Sol::Homogeneous(s) if s.mirrored.is_some() => s.b,
            Sol::Homogeneous(s) => s.a,
            Sol::Graded(s) => s.a,
        }
    }
    /// Named key points.
    pub fn points(&self) -> Vec<(&'static str, Point)> {
        let mut v = Vec::new();
        match self {
            Sol::Homogeneous(s) => {
                v.push(("A", s.a));
                v.push(("B", s.b));
                if let Some(e) = s.e {
                    v.push(("E", e));
                }
                v.push(("F", s.f));
            }
            Sol::Graded(s) => {
                v.push(("A", s.a));
                v.push(("B", s.b));
                v.push(("C", s.c));
                if let Some(d) = s.d {
                    v.push(("D", d));
                }
                if let Some(e) = s.e {
                    v.push(("E", e));
                }
                v.push(("F", s.f));
                if let Some(p) = &s.pinched {
                    v.push(("G", p.g));
                    // H coincides with C (the lens reaches the surface there).
                    if (p.h.xi - s.c.xi).abs() > 1e-9 * s.c.xi.abs().max(1.0) {
                        v.push(("H", p.h));
                    }
                }
            }
        }
        v
    }
    /// The key points to label: [`Sol::points`] with the points that coincide on one
    /// label, their names joined by ` = ` (the pinched structure's H where it is C:
    /// `C = H`), so every point of the structure is named.
    pub fn labelled_points(&self) -> Vec<(String, Point)> {
        let mut all: Vec<(&'static str, Point)> = self.points();
        if let Sol::Graded(s) = self {
            if let Some(p) = &s.pinched {
                if !all.iter().any(|(n, _)| *n == "H") {
                    all.push(("H", p.h));
                }
            }
        }
        let same = |a: &Point, b: &Point| {
            let scale = a.xi.abs().max(b.xi.abs()).max(1.0);
            (a.xi - b.xi).abs() <= COINCIDENT * scale && (a.psi - b.psi).abs() <= COINCIDENT
        };
        let mut out: Vec<(String, Point)> = Vec::new();
        for (name, p) in all {
            match out.iter_mut().find(|(_, q)| same(q, &p)) {
                Some((n, _)) => {
                    n.push_str(" = ");
                    n.push_str(name);
                }
                None => out.push((name.to_string(), p)),
            }
        }
        out
    }
    /// The segregation distance xi_F.
    pub fn xi_f(&self) -> f64 {
        match self {
            Sol::Homogeneous(s) => s.xi_f,
            Sol::Graded(s) => s.f.xi,
        }
    }
    /// A downstream range that shows the whole structure: 15% beyond F, or beyond the
    /// farthest finite wave point when F is at infinity.
    pub fn default_xi_max(&self) -> f64 {
        let xf = self.xi_f();
        if xf.is_finite() {
            return 1.15 * xf;
        }
        let far = self
            .waves()
            .iter()
            .flat_map(|w| w.path.iter())
            .filter(|p| p.xi.is_finite())
            .map(|p| p.xi)
            .fold(0.0, f64::max);
        (1.3 * far).max(1.0)
    }
    fn phi_at<F: Flux + ?Sized>(&self, flux: &F, xi: f64, psi: f64) -> Option<f64> {
        match self {
            Sol::Homogeneous(s) => s.phi_at(flux, xi, psi).ok(),
            Sol::Graded(s) => s.phi_at(flux, xi, psi).ok(),
        }
    }
}

/// The name of a wave kind in the SVG.
pub fn kind_name(k: WaveKind) -> &'static str {
    match k {
        WaveKind::Shock => "shock",
        WaveKind::SemiShock => "semi-shock",
        WaveKind::FanEdge => "fan-edge",
    }
}

/// The legend of solution panels: only the kinds of wave the solutions drawn contain.
pub fn solution_legend(sols: &[Sol<'_>]) -> Vec<(Key, String)> {
    let has = |k: WaveKind| sols.iter().any(|s| s.waves().iter().any(|w| w.kind == k));
    let mut v = Vec::new();
    for (k, name) in [
        (WaveKind::Shock, "shock"),
        (WaveKind::SemiShock, "semi-shock"),
        (WaveKind::FanEdge, "edge of rarefaction fan"),
    ] {
        if has(k) {
            v.push((Key::Line(Stroke::wave(k)), name.to_string()));
        }
    }
    v.push((Key::Line(Stroke::characteristic()), "characteristic".into()));
    v
}

/// Thin characteristics in mapped coordinates, as segments: the centred fan's from A to
/// the wave point of the same concentration (every curved wave is parametrised by the fan
/// characteristic that meets it), the non-centred fan's from DE to EF at the same DE
/// parameter, and in the constant regions from the inflow, base and surface (slope
/// -S_r F'(phi), (4.7)) to the first wave they meet.
pub fn characteristics<F: Flux + ?Sized>(
    flux: &F,
    sol: Sol<'_>,
    xi_max: f64,
) -> Vec<[(f64, f64); 2]> {
    let mut out: Vec<[(f64, f64); 2]> = Vec::new();
    let mut ends: Vec<(f64, f64)> = Vec::new();
    let centre = sol.centre();
    let non_centred = matches!(sol, Sol::Graded(g) if g.regime.has_non_centred_fan());
    let waves = sol.waves();
    let de = waves.iter().find(|w| w.is(WaveName::DE));
    for w in waves {
        let Some(params) = &w.phi else { continue };
        let on_lens = [WaveName::EF, WaveName::GH, WaveName::HF]
            .into_iter()
            .any(|n| w.is(n));
        if non_centred && on_lens {
            let Some(de) = de else { continue };
            let Some(dp) = &de.phi else { continue };
            let (lo, hi) = params
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &p| {
                    (a.min(p), b.max(p))
                });
            for i in (CHAR_STEP..dp.len()).step_by(CHAR_STEP) {
                if dp[i] < lo || dp[i] > hi {
                    continue; // this characteristic ends on the other lens shock
                }
                let j = nearest(params, dp[i]);
                let (p, q) = (de.path[i], w.path[j]);
                if p.xi.is_finite() && q.xi.is_finite() {
                    out.push([(p.xi, p.psi), (q.xi, q.psi)]);
                }
            }
            continue;
        }
        let n = params.len();
        let mut idx: Vec<usize> = (CHAR_STEP..n).step_by(CHAR_STEP).collect();
        if n > 1 && idx.last() != Some(&(n - 1)) {
            idx.push(n - 1);
        }
        for i in idx {
            let q = w.path[i];
            if !q.xi.is_finite() {
                continue;
            }
            let e = (q.xi, q.psi);
            let scale = xi_max.max(1.0);
            if ends
                .iter()
                .any(|o| (o.0 - e.0).abs() < 1e-9 * scale && (o.1 - e.1).abs() < 1e-9)
            {
                continue;
            }
            ends.push(e);
            out.push([(centre.xi, centre.psi), e]);
        }
    }
    // Obstacles: every wave, and the base and surface.
    let far = 50.0 * xi_max.max(1.0);
    let mut segs: Vec<((f64, f64), (f64, f64))> = Vec::new();
    for w in waves {
        for s in w.path.windows(2) {
            let fix = |p: Point| (if p.xi.is_finite() { p.xi } else { far }, p.psi);
            segs.push((fix(s[0]), fix(s[1])));
        }
    }
    segs.push(((0.0, 0.0), (far, 0.0)));
    segs.push(((0.0, 1.0), (far, 1.0)));
    let sr = sol.sr();
    let pure = |phi: f64| !(1e-9..=1.0 - 1e-9).contains(&phi);
    let tiny = 1e-9 * xi_max.max(1.0);
    let mut starts: Vec<((f64, f64), f64)> = Vec::new();
    let (nl, nb) = BOUNDARY_CHARS;
    for k in 0..nl {
        let psi = (k as f64 + 0.5) / nl as f64;
        if let Some(phi) = sol.phi_at(flux, tiny, psi) {
            starts.push(((0.0, psi), characteristic_speed(flux, sr, phi)));
        }
    }
    for k in 1..=nb {
        let xi = xi_max * k as f64 / nb as f64;
        for (psi, sign) in [(0.0, 1.0), (1.0, -1.0)] {
            if let Some(phi) = sol.phi_at(flux, xi, psi) {
                let c = characteristic_speed(flux, sr, phi);
                // Only states that enter the domain from this boundary.
                if pure(phi) && sign * c > 1e-12 {
                    starts.push(((xi, psi), c));
                }
            }
        }
    }
    for ((x0, y0), c) in starts {
        let mut t_end = 2.0 * xi_max;
        for &(a, b) in &segs {
            let (ux, uy) = (b.0 - a.0, b.1 - a.1);
            let det = uy - c * ux;
            if det.abs() < 1e-14 {
                continue;
            }
            let (px, py) = (x0 - a.0, y0 - a.1);
            let s = (py - c * px) / det;
            let t = (ux * py - uy * px) / det;
            if (0.0..=1.0).contains(&s) && t > tiny && t < t_end {
                t_end = t;
            }
        }
        out.push([(x0, y0), (x0 + t_end, y0 + c * t_end)]);
    }
    out
}

fn nearest(v: &[f64], x: f64) -> usize {
    let mut best = 0;
    for (i, y) in v.iter().enumerate() {
        if (y - x).abs() < (v[best] - x).abs() {
            best = i;
        }
    }
    best
}

/// Map a polyline of mapped coordinates to physical ones, refining straight segments.
fn to_physical(v: &VelocityProfile, pts: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for s in pts.windows(2) {
        let (a, b) = (s[0], s[1]);
        let n = if a.0.is_finite() && b.0.is_finite() {
            MAP_SAMPLES
        } else {
            2
        };
        for i in 0..n {
            if i == 0 && !out.is_empty() {
                continue;
            }
            // The end points exactly (one of them may be at infinity).
            let (x, psi) = if i == 0 {
                a
            } else if i == n - 1 {
                b
            } else {
                let t = i as f64 / (n - 1) as f64;
                (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1))
            };
            let z = v.z(psi.clamp(0.0, 1.0)).unwrap_or(f64::NAN);
            out.push((x, z));
        }
    }
    out
}

/// The stations where the structure of a solution changes (its key points).
fn stops(sol: Sol<'_>) -> Vec<f64> {
    let mut v: Vec<f64> = sol
        .points()
        .iter()
        .map(|p| p.1.xi)
        .filter(|x| x.is_finite())
        .collect();
    for w in sol.waves() {
        for p in [w.path.first(), w.path.last()].into_iter().flatten() {
            if p.xi.is_finite() {
                v.push(p.xi);
            }
        }
    }
    v
}

/// A panel of a solution over [0, xi_max]: see [`solution_view`].
pub fn solution_panel<F: Flux + ?Sized>(
    flux: &F,
    sol: Sol<'_>,
    rect: Rect,
    title: &str,
    xi_max: f64,
    velocity: Option<&VelocityProfile>,
) -> Result<Panel> {
    solution_view(flux, sol, rect, title, (0.0, xi_max), (0.0, 1.0), velocity)
}

/// A panel of a solution: the concentration as bands bounded by the exact waves,
/// characteristics, waves, key points; over `xr` x `yr` (an inset shows a part). With
/// `velocity`, in physical (x, z) through psi(z) (4.2); otherwise in mapped (xi, psi).
pub fn solution_view<F: Flux + ?Sized>(
    flux: &F,
    sol: Sol<'_>,
    rect: Rect,
    title: &str,
    xr: (f64, f64),
    yr: (f64, f64),
    velocity: Option<&VelocityProfile>,
) -> Result<Panel> {
    let (xl, yl) = if velocity.is_some() {
        ("downstream distance $x$", "height $z$")
    } else {
        ("downstream coordinate $ξ$", "streamfunction $ψ$")
    };
    let mut panel = Panel::new(
        rect,
        title,
        Axis::new(xr.0, xr.1, xl),
        Axis::new(yr.0, yr.1, yl),
    );
    let stops = stops(sol);
    let fills = match sol {
        Sol::Homogeneous(s) => crate::fill::bands(s, flux, xr, &stops, LEVELS, velocity),
        Sol::Graded(s) => crate::fill::bands(s, flux, xr, &stops, LEVELS, velocity),
    };
    panel.items.extend(fills);
    let xi_max = xr.1;
    let map = |pts: &[(f64, f64)]| match velocity {
        Some(v) => to_physical(v, pts),
        None => pts.to_vec(),
    };
    for seg in characteristics(flux, sol, xi_max) {
        panel.line(map(&seg), Stroke::characteristic());
    }
    for w in sol.waves() {
        let pts: Vec<(f64, f64)> = w.path.iter().map(|p| (p.xi, p.psi)).collect();
        // Curved waves are already sampled; straight ones get refined by `map`.
        let pts = if w.phi.is_some() {
            match velocity {
                Some(v) => pts
                    .iter()
                    .map(|&(x, y)| (x, v.z(y.clamp(0.0, 1.0)).unwrap_or(f64::NAN)))
                    .collect(),
                None => pts,
            }
        } else {
            map(&pts)
        };
        panel.items.push(Item::Line {
            points: pts,
            stroke: Stroke::wave(w.kind),
            wave: Some(WaveTag {
                name: w.name.clone(),
                kind: kind_name(w.kind).into(),
            }),
        });
    }
    for (name, p) in sol.labelled_points() {
        if !p.xi.is_finite() || p.xi > xr.1 || p.xi < xr.0 {
            continue;
        }
        let y = match velocity {
            Some(v) => v.z(p.psi.clamp(0.0, 1.0)).unwrap_or(p.psi),
            None => p.psi,
        };
        panel.marker((p.xi, y), Shape::Dot, 1.0, BLACK);
        let dy = if y > 0.5 * (yr.0 + yr.1) { 0.9 } else { -0.9 };
        panel.text((p.xi, y), (0.4, dy), &format!("${name}$"), Anchor::Left);
    }
    Ok(panel)
}
