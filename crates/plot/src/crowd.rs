//! Crowded key points: where key points of a solution panel lie so close on the page that
//! their labels cannot be told apart (the pinched graded structure at small psi_A puts A,
//! B and D within a point or two of the origin), the corner is magnified in an inset, as
//! the paper magnifies details in insets (figures 5(e) and 9): the labels of the crowded
//! points move into the inset, a thin rectangle marks the magnified region in the panel
//! and a thin line joins it to the inset.
//!
//! Crowding is measured on the page, after layout ([`crate::draw::axes_box`]), so it
//! follows the page width and style; the inset's ranges magnify each direction by what it
//! needs to separate the points (at most [`MAX_ANISOTROPY`] times more in one than the
//! other), and the inset goes into the first corner of the panel that holds no other key
//! point.
//!
//! Two points that coincide (the pinched structure's H at C) are not crowded: they are
//! one point with one label, `C = H` ([`Sol::labelled_points`]).

use segflux_generic::{Flux, VelocityProfile};

use crate::draw::{axes_box, Options};
use crate::panels::{solution_view, Sol};
use crate::scene::{weight, Dash, Item, Panel, Place, Rect, Scene, Stroke, BLACK};
use crate::Result;

/// Key points closer than this on the page (in em of the style's font, centre to centre)
/// crowd each other: a label is about 1 em wide, and at 1.8 em two labels beside their
/// points can no longer both sit nearer their own point than the other.
pub const CROWD_EM: f64 = 1.8;
/// The inset's side as a fraction of the panel's axes box.
const INSET_FRACTION: f64 = 0.42;
/// The crowded points span this fraction of the inset in each direction they spread in
/// (the rest is margin for their labels).
const SPREAD_FRACTION: f64 = 0.55;
/// One direction is magnified at most this many times more than the other, so the inset
/// still looks like the corner it shows (its own ticks give its scales).
pub const MAX_ANISOTROPY: f64 = 8.0;
/// Largest magnification: beyond this the points coincide for any drawing purpose.
const MAX_MAGNIFICATION: f64 = 1e4;
/// Room left of the inset for its tick labels, in em.
const INSET_LEFT_EM: f64 = 3.0;
/// Room below the inset for its tick labels, in em.
const INSET_BELOW_EM: f64 = 1.8;
/// Another key point within this distance (em) of an inset's box (its tick labels
/// included) keeps the inset out of that corner: its label would go under the inset.
const CLEAR_EM: f64 = 2.5;
/// The rectangle marking the magnified region extends this far (em) around the points.
const MARK_EM: f64 = 0.6;

/// Groups of key points (indices into `pts`) closer than `d` to each other (single
/// linkage); groups of one are left out.
fn clusters(pts: &[(f64, f64)], d: f64) -> Vec<Vec<usize>> {
    let n = pts.len();
    let mut group: Vec<usize> = (0..n).collect();
    fn root(g: &mut [usize], mut i: usize) -> usize {
        while g[i] != i {
            g[i] = g[g[i]];
            i = g[i];
        }
        i
    }
    for i in 0..n {
        for j in i + 1..n {
            let (a, b) = (pts[i], pts[j]);
            if ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt() < d {
                let (ri, rj) = (root(&mut group, i), root(&mut group, j));
                group[ri] = rj;
            }
        }
    }
    let mut out: Vec<Vec<usize>> = Vec::new();
    let mut roots: Vec<usize> = Vec::new();
    for i in 0..n {
        let r = root(&mut group, i);
        match roots.iter().position(|&x| x == r) {
            Some(k) => out[k].push(i),
            None => {
                roots.push(r);
                out.push(vec![i]);
            }
        }
    }
    out.into_iter().filter(|c| c.len() > 1).collect()
}

/// The key-point labels of a panel: the auto-placed texts at their points.
fn key_labels(p: &Panel) -> Vec<(usize, (f64, f64))> {
    p.items
        .iter()
        .enumerate()
        .filter_map(|(i, it)| match it {
            Item::Text {
                at,
                place: Place::Auto,
                ..
            } => Some((i, *at)),
            _ => None,
        })
        .collect()
}

/// Resolve crowded key points of panel `k` of `scene` (a solution panel of `sol`) with
/// insets appended to the scene. Returns the number of insets added.
pub fn resolve<F: Flux + ?Sized>(
    flux: &F,
    sol: Sol<'_>,
    scene: &mut Scene,
    k: usize,
    velocity: Option<&VelocityProfile>,
    opts: &Options,
) -> Result<usize> {
    let em = opts.style.font;
    let p = &scene.panels[k];
    let b = axes_box(p, opts);
    let (xr, yr) = (p.x.range, p.y.range);
    let page = |(x, y): (f64, f64)| {
        (
            b.0 + (x - xr.0) / (xr.1 - xr.0) * b.2,
            b.1 + b.3 - (y - yr.0) / (yr.1 - yr.0) * b.3,
        )
    };
    let inside =
        |(x, y): (f64, f64)| x >= xr.0 && x <= xr.1 && y >= yr.0 && y <= yr.1 && x.is_finite();
    let labels: Vec<(usize, (f64, f64))> = key_labels(p)
        .into_iter()
        .filter(|(_, at)| inside(*at))
        .collect();
    let on_page: Vec<(f64, f64)> = labels.iter().map(|(_, at)| page(*at)).collect();
    let groups = clusters(&on_page, CROWD_EM * em);
    let mut taken: Vec<Rect> = Vec::new();
    let mut remove: Vec<usize> = Vec::new();
    let mut insets = Vec::new();
    let mut marks = Vec::new();
    for g in &groups {
        let pts: Vec<(f64, f64)> = g.iter().map(|&i| labels[i].1).collect();
        let pg: Vec<(f64, f64)> = g.iter().map(|&i| on_page[i]).collect();
        let others: Vec<(f64, f64)> = (0..labels.len())
            .filter(|i| !g.contains(i))
            .map(|i| on_page[i])
            .collect();
        let (iw, ih) = (INSET_FRACTION * b.2, INSET_FRACTION * b.3);
        let Some(frac) = place(b, (iw, ih), em, &pg, &others, &taken) else {
            continue;
        };
        // Magnifications that spread the points over SPREAD_FRACTION of the inset.
        let span = |v: &[f64]| {
            v.iter().copied().fold(f64::NEG_INFINITY, f64::max)
                - v.iter().copied().fold(f64::INFINITY, f64::min)
        };
        let pw = span(&pg.iter().map(|q| q.0).collect::<Vec<_>>()).max(1e-9);
        let ph = span(&pg.iter().map(|q| q.1).collect::<Vec<_>>()).max(1e-9);
        let (mx, my) = (SPREAD_FRACTION * iw / pw, SPREAD_FRACTION * ih / ph);
        let mx_used = mx.min(MAX_ANISOTROPY * my).min(MAX_MAGNIFICATION);
        let my_used = my.min(MAX_ANISOTROPY * mx).min(MAX_MAGNIFICATION);
        // The inset's data ranges, centred on the points and kept inside the panel's.
        let (cx, cy) = (
            0.5 * (min(pts.iter().map(|q| q.0)) + max(pts.iter().map(|q| q.0))),
            0.5 * (min(pts.iter().map(|q| q.1)) + max(pts.iter().map(|q| q.1))),
        );
        let rx = iw / mx_used * (xr.1 - xr.0) / b.2;
        let ry = ih / my_used * (yr.1 - yr.0) / b.3;
        let zx = shift_inside((cx - 0.5 * rx, cx + 0.5 * rx), xr);
        let zy = shift_inside((cy - 0.5 * ry, cy + 0.5 * ry), yr);
        // Ticks without axis labels: the coordinates are the panel's.
        let mut inset = solution_view(flux, sol, (0.0, 0.0, 1.0, 1.0), "", zx, zy, velocity)?;
        // The waves are tagged once, in the panel (the inset is a copy of a part).
        for it in &mut inset.items {
            if let Item::Line { wave, .. } = it {
                *wave = None;
            }
        }
        inset.x.label.clear();
        inset.y.label.clear();
        inset.x.step = Some(inset_step(zx));
        inset.y.step = Some(inset_step(zy));
        inset.inset = true;
        inset.within = Some((k, (frac.0, frac.1, INSET_FRACTION, INSET_FRACTION)));
        // The region in the panel, and a line from it to the inset's nearest corner.
        let m = MARK_EM * em;
        let unpage = |(u, v): (f64, f64)| {
            (
                xr.0 + (u - b.0) / b.2 * (xr.1 - xr.0),
                yr.0 + (b.1 + b.3 - v) / b.3 * (yr.1 - yr.0),
            )
        };
        let (l, r) = (
            min(pg.iter().map(|q| q.0)) - m,
            max(pg.iter().map(|q| q.0)) + m,
        );
        let (t, bt) = (
            min(pg.iter().map(|q| q.1)) - m,
            max(pg.iter().map(|q| q.1)) + m,
        );
        let corners = [(l, t), (r, t), (r, bt), (l, bt), (l, t)];
        marks.push(corners.iter().map(|&c| unpage(c)).collect::<Vec<_>>());
        let ib = (
            b.0 + frac.0 * b.2,
            b.1 + frac.1 * b.3,
            b.0 + (frac.0 + INSET_FRACTION) * b.2,
            b.1 + (frac.1 + INSET_FRACTION) * b.3,
        );
        let icorners = [(ib.0, ib.1), (ib.2, ib.1), (ib.2, ib.3), (ib.0, ib.3)];
        let (from, to) = nearest_pair(&corners[..4], &icorners);
        marks.push(vec![unpage(from), unpage(to)]);
        taken.push((ib.0, ib.1, ib.2 - ib.0, ib.3 - ib.1));
        remove.extend(g.iter().map(|&i| labels[i].0));
        insets.push(inset);
    }
    let n = insets.len();
    let p = &mut scene.panels[k];
    let mut i = 0;
    p.items.retain(|_| {
        i += 1;
        !remove.contains(&(i - 1))
    });
    for m in marks {
        p.line(m, Stroke::new(BLACK, weight::THIN, Dash::Solid));
    }
    scene.panels.extend(insets);
    Ok(n)
}

/// A tick step for an inset's range: the smallest of 1, 2, 5 times a power of ten that is
/// at least a third of the range (three labels at most across a narrow inset), or the
/// next smaller one if that leaves fewer than two ticks.
fn inset_step(r: (f64, f64)) -> f64 {
    let span = r.1 - r.0;
    let mag = 10f64.powf((span / 3.0).log10().floor());
    let nice: Vec<f64> = [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * mag).collect();
    let k = nice.iter().position(|s| *s >= span / 3.0).unwrap_or(3);
    let count = |s: f64| crate::draw::ticks_every(r.0, r.1, s).0.len();
    if count(nice[k]) < 2 && k > 0 {
        nice[k - 1]
    } else {
        nice[k]
    }
}

fn min(v: impl Iterator<Item = f64>) -> f64 {
    v.fold(f64::INFINITY, f64::min)
}

fn max(v: impl Iterator<Item = f64>) -> f64 {
    v.fold(f64::NEG_INFINITY, f64::max)
}

/// The range `z` moved (not shrunk) to lie inside `within`, or `within` if wider.
fn shift_inside(z: (f64, f64), within: (f64, f64)) -> (f64, f64) {
    let w = z.1 - z.0;
    if w >= within.1 - within.0 {
        return within;
    }
    if z.0 < within.0 {
        (within.0, within.0 + w)
    } else if z.1 > within.1 {
        (within.1 - w, within.1)
    } else {
        z
    }
}

fn nearest_pair(a: &[(f64, f64)], b: &[(f64, f64)]) -> ((f64, f64), (f64, f64)) {
    let mut best = (f64::INFINITY, a[0], b[0]);
    for &p in a {
        for &q in b {
            let d = (p.0 - q.0).powi(2) + (p.1 - q.1).powi(2);
            if d < best.0 {
                best = (d, p, q);
            }
        }
    }
    (best.1, best.2)
}

/// Where the inset goes, as fractions (left, top) of the axes box `b`: the first of the
/// corners lower right, upper right, upper left, lower left whose box, with room for its
/// tick labels and [`CLEAR_EM`] around, holds neither the crowded points, nor another key
/// point, nor an inset already placed.
fn place(
    b: Rect,
    (iw, ih): (f64, f64),
    em: f64,
    crowded: &[(f64, f64)],
    others: &[(f64, f64)],
    taken: &[Rect],
) -> Option<(f64, f64)> {
    let pad = 0.4 * em;
    let lefts = [b.0 + b.2 - iw - pad, b.0 + INSET_LEFT_EM * em];
    let tops = [b.1 + b.3 - ih - INSET_BELOW_EM * em, b.1 + pad];
    let order = [(0, 0), (0, 1), (1, 1), (1, 0)];
    let c = CLEAR_EM * em;
    for (i, j) in order {
        let (l, t) = (lefts[i], tops[j]);
        if l < b.0 || t < b.1 {
            continue;
        }
        // The inset's box with its tick labels (left and below) and the clearance.
        let zone = (
            l - INSET_LEFT_EM * em - c,
            t - c,
            l + iw + c,
            t + ih + INSET_BELOW_EM * em + c,
        );
        let hit = |q: &(f64, f64)| q.0 >= zone.0 && q.0 <= zone.2 && q.1 >= zone.1 && q.1 <= zone.3;
        let overlaps =
            |r: &Rect| r.0 < zone.2 && r.0 + r.2 > zone.0 && r.1 < zone.3 && r.1 + r.3 > zone.1;
        if crowded.iter().any(hit) || others.iter().any(hit) || taken.iter().any(overlaps) {
            continue;
        }
        return Some(((l - b.0) / b.2, (t - b.1) / b.3));
    }
    None
}
