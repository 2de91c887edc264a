//! The field of a front-tracking solution (segflux-track): what `segflux plot
//! graded|homogeneous --engine track --delta D` draws.
//!
//! The tracked solution is piecewise constant between straight fronts, so it is drawn
//! exactly, not rasterised: the domain is cut into strips at the xi of every event (an
//! initial Riemann problem or an interaction), inside which no front starts or ends and
//! every front is one straight segment. In a strip, the region between two neighbouring
//! fronts is a trapezoid with corners on the fronts at the strip's ends; neighbouring
//! regions of one colour band are merged into one trapezoid (bounded by the outermost
//! fronts), and every band is one filled path, as for the exact fields. A raster would
//! blur the fronts into cell steps and cost a profile per pixel column; the polygons
//! cost a sweep over the events and have no resolution. Shock fronts (jumps over several
//! node intervals of F_delta) are drawn as thick lines, and every k-th step of the fans as a
//! thin grey line (at most [`MAX_STEP_LINES`]), like the characteristics of the exact plots.

use segflux_generic::{VelocityProfile, WaveKind};
use segflux_track::{FrontKind, TrackSolution};

use crate::draw::Options;
use crate::palette::{class, class_color};
use crate::panels::LEVELS;
use crate::scene::{
    weight, Axis, Dash, Item, Key, Panel, Rect, Scene, Stroke, COLUMN_WIDTH_CM, GREY, PT_PER_CM,
};

/// At most this many fan steps are drawn as thin lines, every k-th in order of creation
/// (the steps of one fan are created together, so these are evenly spread in phi): more
/// fill the fans with grey and hide the colours, as characteristics would.
pub const MAX_STEP_LINES: usize = 60;
/// Cap on the fronts and interactions of the tracking behind a plot (below the tracker's
/// own [`segflux_track::MAX_COUNT`]): 10^6 fronts are tracked in about a second here (1.35
/// million for the graded cubic at delta = 1e-6 in 0.96 s), where the tracker's own cap of
/// 10^7 took 111 s to reach at delta = 1e-7; every front costs the drawing at least one
/// unit of [`MAX_PLOT_WORK`], so a run near this cap is refused by that one anyway.
pub const MAX_PLOT_FRONTS: usize = 1_000_000;
/// Cap on [`sweep_work`], the (front, strip) pairs that the drawing visits: the drawing
/// takes about 3e-8 s per pair here (0.54 s for 1.96e7 pairs at delta = 1e-4, 6.0 s for
/// 2.18e8 at 3e-5, graded cubic gamma = 0.9 to xi = 7), so 10^8 pairs keep a plot to a few
/// seconds and its SVG to tens of MB (4 MB at 1e-4, 42 MB at 1e-5); the fan steps are
/// then already far closer together than a pixel.
pub const MAX_PLOT_WORK: u128 = 100_000_000;
/// Strips narrower than this (relative to the panel's xi range) are skipped: events at
/// one xi up to the rounding of their positions (the tracker's `MERGE_TOL` is 1e-12).
const MIN_STRIP: f64 = 1e-13;
/// Points per straight edge in physical space: psi -> z(psi) bends straight fronts, and
/// the sampling is refined with the edge's share of the panel width.
const PHYSICAL_SAMPLES: usize = 24;

/// The panel of a tracked solution over [0, xi_max] x [0, 1], in (xi, psi) or through
/// `velocity` in (x, z).
pub fn panel(
    sol: &TrackSolution,
    rect: Rect,
    title: &str,
    xi_max: f64,
    velocity: Option<&VelocityProfile>,
) -> Panel {
    let (xl, yl) = if velocity.is_some() {
        ("downstream distance $x$", "height $z$")
    } else {
        ("downstream coordinate $ξ$", "streamfunction $ψ$")
    };
    let mut panel = Panel::new(
        rect,
        title,
        Axis::new(0.0, xi_max, xl),
        Axis::new(0.0, 1.0, yl),
    );
    let y = |psi: f64| match velocity {
        Some(v) => v.z(psi.clamp(0.0, 1.0)).unwrap_or(f64::NAN),
        None => psi,
    };
    // A straight edge psi = p(xi) from a to b, as points.
    let edge = |a: f64, b: f64, pa: f64, pb: f64, out: &mut Vec<(f64, f64)>| {
        let n = match velocity {
            None => 2,
            Some(_) => 2 + (PHYSICAL_SAMPLES as f64 * (b - a) / xi_max).ceil() as usize,
        };
        for k in 0..n {
            let t = k as f64 / (n - 1) as f64;
            out.push((a + t * (b - a), y((pa + t * (pb - pa)).clamp(0.0, 1.0))));
        }
    };
    for item in fill(sol, xi_max, &edge) {
        panel.items.push(item);
    }
    let stride = step_stride(sol, xi_max);
    let shock = Stroke::wave(WaveKind::Shock);
    let thin = Stroke::new(GREY, weight::THIN, Dash::Solid);
    let mut step = 0;
    for f in &sol.fronts {
        if f.xi0 >= xi_max {
            continue;
        }
        if f.kind == FrontKind::Step {
            step += 1;
            if step % stride != 0 {
                continue;
            }
        }
        let b = f.xi1.min(xi_max);
        let mut pts = Vec::new();
        edge(f.xi0, b, f.psi0, f.psi_at(b), &mut pts);
        panel.line(
            pts,
            if f.kind == FrontKind::Shock {
                shock
            } else {
                thin
            },
        );
    }
    panel
}

/// Every how many fan steps one is drawn.
fn step_stride(sol: &TrackSolution, xi_max: f64) -> usize {
    let steps = sol
        .fronts
        .iter()
        .filter(|f| f.kind == FrontKind::Step && f.xi0 < xi_max)
        .count();
    steps.div_ceil(MAX_STEP_LINES).max(1)
}

/// Appends the points of the straight edge psi from `pa` at xi = `a` to `pb` at `b`.
type Edge<'a> = &'a dyn Fn(f64, f64, f64, f64, &mut Vec<(f64, f64)>);

/// The strip boundaries of [`fill`]: 0, every event station inside (0, xi_max), xi_max,
/// ascending, events closer than [`MIN_STRIP`] merged.
fn strip_cuts(sol: &TrackSolution, xi_max: f64) -> Vec<f64> {
    let mut cuts: Vec<f64> = sol
        .events
        .iter()
        .map(|e| e.xi)
        .filter(|&x| x > 0.0 && x < xi_max)
        .collect();
    cuts.push(0.0);
    cuts.push(xi_max);
    cuts.sort_by(f64::total_cmp);
    cuts.dedup_by(|a, b| *a - *b <= MIN_STRIP * xi_max);
    cuts
}

/// The work of drawing `sol` up to `xi_max`: the number of (front, strip) pairs the sweep
/// of the band fill visits, each front counted in every strip it crosses (it is sorted and
/// its trapezoid edges are emitted there). This is what the drawing's time and the size
/// of the picture grow with, about as 1/delta^2 (1/delta fronts through 1/delta strips);
/// it is counted exactly, by a binary search per front, before anything is drawn.
pub fn sweep_work(sol: &TrackSolution, xi_max: f64) -> u128 {
    let cuts = strip_cuts(sol, xi_max);
    let mids: Vec<f64> = cuts.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect();
    sol.fronts
        .iter()
        .map(|f| {
            // Strips with xi0 <= mid < xi1, as the sweep keeps them.
            let first = mids.partition_point(|&m| m < f.xi0);
            let end = mids.partition_point(|&m| m < f.xi1);
            end.saturating_sub(first) as u128
        })
        .sum()
}

/// The band polygons: one strip per pair of consecutive event stations.
fn fill(sol: &TrackSolution, xi_max: f64, edge: Edge<'_>) -> Vec<Item> {
    let cuts = strip_cuts(sol, xi_max);
    // Fronts by creation station: a sweep keeps those alive in each strip.
    let mut order: Vec<usize> = (0..sol.fronts.len()).collect();
    order.sort_by(|&a, &b| sol.fronts[a].xi0.total_cmp(&sol.fronts[b].xi0));
    let mut next = 0;
    let mut alive: Vec<usize> = Vec::new();
    let mut polys: Vec<Vec<Vec<(f64, f64)>>> = vec![Vec::new(); LEVELS + 2];
    for w in cuts.windows(2) {
        let (a, b) = (w[0], w[1]);
        let mid = 0.5 * (a + b);
        while next < order.len() && sol.fronts[order[next]].xi0 <= mid {
            alive.push(order[next]);
            next += 1;
        }
        alive.retain(|&i| sol.fronts[i].xi1 > mid);
        alive.sort_by(|&i, &j| {
            sol.fronts[i]
                .psi_at(mid)
                .total_cmp(&sol.fronts[j].psi_at(mid))
        });
        // Pieces from the base up: (class, lower edge at a and b); the ghost state 1
        // below the base, as in `TrackSolution::profile_at`.
        let at = |i: usize, x: f64| sol.fronts[i].psi_at(x).clamp(0.0, 1.0);
        let mut lo = (0.0, 0.0);
        let mut k = class(1.0, LEVELS);
        let mut emit = |k: usize, lo: (f64, f64), hi: (f64, f64)| {
            if hi.0 - lo.0 <= 0.0 && hi.1 - lo.1 <= 0.0 {
                return;
            }
            let mut poly = Vec::new();
            edge(a, b, lo.0, lo.1, &mut poly);
            let mut top = Vec::new();
            edge(a, b, hi.0, hi.1, &mut top);
            poly.extend(top.into_iter().rev());
            if poly.iter().all(|p| p.1.is_finite()) {
                polys[k].push(poly);
            }
        };
        for &i in &alive {
            let above = class(sol.fronts[i].above, LEVELS);
            if above == k {
                continue;
            }
            let hi = (at(i, a), at(i, b));
            emit(k, lo, hi);
            lo = hi;
            k = above;
        }
        emit(k, lo, (1.0, 1.0));
    }
    polys
        .into_iter()
        .enumerate()
        .filter(|(_, p)| !p.is_empty())
        .map(|(k, p)| Item::Fill {
            polys: p,
            fill: class_color(k, LEVELS),
            hatch: None,
        })
        .collect()
}

/// The scene: one panel with the colour bar and a legend of what the lines are.
pub fn scene(
    sol: &TrackSolution,
    title: &str,
    xi_max: f64,
    velocity: Option<&VelocityProfile>,
    opts: &Options,
) -> Scene {
    let w = opts.width.unwrap_or(COLUMN_WIDTH_CM * PT_PER_CM);
    let (mut scene, rects) = Scene::grid(title, w, opts.style.font, 1, 1, true, 0.78);
    let words = format!(
        "front tracking: {} fronts, {} interactions",
        sol.fronts.len(),
        sol.interactions
    );
    scene
        .panels
        .push(panel(sol, rects[0], &words, xi_max, velocity));
    scene.legend = vec![(
        Key::Line(Stroke::wave(WaveKind::Shock)),
        "shock front of $F_δ$".to_string(),
    )];
    let stride = step_stride(sol, xi_max);
    scene.legend.push((
        Key::Line(Stroke::new(GREY, weight::THIN, Dash::Solid)),
        if stride == 1 {
            "fan step (one node interval)".to_string()
        } else {
            format!("every {stride}th fan step")
        },
    ));
    scene
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Shoelace area of a polygon.
    fn area(p: &[(f64, f64)]) -> f64 {
        let n = p.len();
        0.5 * (0..n)
            .map(|i| {
                let (a, b) = (p[i], p[(i + 1) % n]);
                a.0 * b.1 - b.0 * a.1
            })
            .sum::<f64>()
            .abs()
    }

    /// The band polygons tile the panel (no gap, no overlap: their areas add up to the
    /// panel's), and each band's area is the area where the tracked field, sampled point by
    /// point through `TrackSolution::phi_at` (not the sweep), lies in that band.
    #[test]
    fn bands_tile_the_domain_and_match_the_sampled_field() {
        let flux = segflux_generic::load_flux("cubic", &["gamma=0.9".into()]).unwrap();
        let xi_max = 8.0;
        let sol = segflux_track::solve(
            &flux,
            0.5,
            &segflux_generic::Inflow::Graded { psi_a: 0.5 },
            1.0 / 64.0,
            xi_max,
        )
        .unwrap();
        let straight = |a: f64, b: f64, pa: f64, pb: f64, out: &mut Vec<(f64, f64)>| {
            out.push((a, pa));
            out.push((b, pb));
        };
        let mut by_class = [0.0; LEVELS + 2];
        for item in fill(&sol, xi_max, &straight) {
            let Item::Fill { polys, fill, .. } = item else {
                panic!("only fills")
            };
            let k = (0..LEVELS + 2)
                .find(|&k| class_color(k, LEVELS) == fill)
                .unwrap();
            by_class[k] += polys.iter().map(|p| area(p)).sum::<f64>();
        }
        let total: f64 = by_class.iter().sum();
        // Rounding of a few thousand trapezoid areas of order 1e-2.
        assert!((total - xi_max).abs() < 1e-11, "total area {total}");
        let (nx, nz) = (800, 400);
        let mut sampled = [0.0; LEVELS + 2];
        let cell = xi_max / nx as f64 / nz as f64;
        for i in 0..nx {
            let xi = (i as f64 + 0.5) * xi_max / nx as f64;
            for j in 0..nz {
                let psi = (j as f64 + 0.5) / nz as f64;
                sampled[class(sol.phi_at(xi, psi).unwrap(), LEVELS)] += cell;
            }
        }
        // The midpoint rule misclassifies parts of the ~3000 cells (area 2.5e-5 each) cut
        // by a band boundary; along straight boundaries the errors cancel to first order,
        // leaving 3.5e-4 measured. A lost or doubled trapezoid is larger: strips here
        // average 0.17 wide (46 events over xi in [0, 8]), pieces ~0.02 high (3e-3).
        const SAMPLING_TOL: f64 = 1e-3;
        for k in 0..LEVELS + 2 {
            assert!(
                (by_class[k] - sampled[k]).abs() < SAMPLING_TOL,
                "class {k}: polygons {} sampled {}",
                by_class[k],
                sampled[k]
            );
        }
    }

    /// `sweep_work` counts exactly the (front, strip) pairs the sweep of `fill` keeps alive:
    /// against a brute-force count over every strip and front.
    #[test]
    fn sweep_work_is_the_count_of_the_sweep() {
        let flux = segflux_generic::load_flux("cubic", &["gamma=0.9".into()]).unwrap();
        for (inflow, xi_max) in [
            (segflux_generic::Inflow::Graded { psi_a: 0.5 }, 8.0),
            (segflux_generic::Inflow::Homogeneous { phi0: 0.4 }, 3.0),
        ] {
            let sol = segflux_track::solve(&flux, 0.5, &inflow, 1.0 / 128.0, xi_max).unwrap();
            let cuts = strip_cuts(&sol, xi_max);
            let brute: u128 = cuts
                .windows(2)
                .map(|w| {
                    let mid = 0.5 * (w[0] + w[1]);
                    sol.fronts
                        .iter()
                        .filter(|f| f.xi0 <= mid && f.xi1 > mid)
                        .count() as u128
                })
                .sum();
            assert_eq!(sweep_work(&sol, xi_max), brute);
            assert!(brute > sol.fronts.len() as u128, "{brute}");
        }
    }
}
