//! Lowering a [`Scene`] to a display list: axes, ticks, labels, legend and colour bar are
//! laid out in points and everything becomes filled or stroked paths ([`Prim`]). The SVG,
//! PDF and PNG writers only replay this list, so the three outputs have the same content.

use crate::scene::{
    Anchor, Hatch, Item, Key, Panel, Place, Rect, Rgba, Scene, Shape, Stroke, BLACK, COLORBAR_EM,
    WHITE,
};
use crate::text;

/// A path segment, in points, y down.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Seg {
    /// Move to.
    M(f64, f64),
    /// Line to.
    L(f64, f64),
    /// Quadratic Bézier to (control, end).
    Q(f64, f64, f64, f64),
    /// Cubic Bézier to (control 1, control 2, end).
    C(f64, f64, f64, f64, f64, f64),
    /// Close the subpath.
    Z,
}

impl Seg {
    /// The segment with `f` applied to each of its points.
    pub fn map(self, f: impl Fn((f64, f64)) -> (f64, f64)) -> Seg {
        match self {
            Seg::M(a, b) => {
                let p = f((a, b));
                Seg::M(p.0, p.1)
            }
            Seg::L(a, b) => {
                let p = f((a, b));
                Seg::L(p.0, p.1)
            }
            Seg::Q(a, b, c, d) => {
                let (p, q) = (f((a, b)), f((c, d)));
                Seg::Q(p.0, p.1, q.0, q.1)
            }
            Seg::C(a, b, c, d, e, g) => {
                let (p, q, r) = (f((a, b)), f((c, d)), f((e, g)));
                Seg::C(p.0, p.1, q.0, q.1, r.0, r.1)
            }
            Seg::Z => Seg::Z,
        }
    }
}

/// How a path is stroked, in points.
#[derive(Debug, Clone, PartialEq)]
pub struct Line {
    /// Colour.
    pub color: Rgba,
    /// Width in points.
    pub width: f64,
    /// Dash on/off lengths in points (empty: solid).
    pub dash: Vec<f64>,
    /// Round caps and joins (text halos, dots); otherwise butt caps and miter joins.
    pub round: bool,
}

/// One drawing operation.
#[derive(Debug, Clone, PartialEq)]
pub enum Prim {
    /// A path: stroked with `under` first (a halo), then filled, then stroked.
    Path {
        /// The outline.
        segs: Vec<Seg>,
        /// Fill (non-zero rule).
        fill: Option<Rgba>,
        /// Stroke.
        stroke: Option<Line>,
        /// A stroke painted below the fill (halo of a label).
        under: Option<Line>,
    },
    /// Restrict what follows (until the matching [`Prim::Unclip`]) to a region.
    Clip(Vec<Seg>),
    /// End the innermost clip.
    Unclip,
    /// Open a group (SVG `<g>` with a class and data attributes; ignored elsewhere).
    Begin {
        /// The class.
        class: String,
        /// `data-NAME` attributes.
        data: Vec<(String, String)>,
    },
    /// Close the innermost group.
    End,
}

/// Sizes of one style, in points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Style {
    /// Font size of tick labels, legends and labels (the smallest text).
    pub font: f64,
    /// The thinnest line.
    pub line: f64,
    /// Marker radius.
    pub marker: f64,
}

impl Style {
    /// Print: 8 pt text, 0.5 pt thinnest line (the journal minima).
    pub const PAPER: Style = Style {
        font: 8.0,
        line: 0.5,
        marker: 1.7,
    };
    /// Projection: 14 pt text, 1 pt thinnest line.
    pub const SLIDES: Style = Style {
        font: 14.0,
        line: 1.0,
        marker: 3.0,
    };
    /// By name: `paper` or `slides`.
    pub fn by_name(name: &str) -> Option<Style> {
        match name {
            "paper" => Some(Style::PAPER),
            "slides" => Some(Style::SLIDES),
            _ => None,
        }
    }
}

/// What to add to a figure beyond its content.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Sizes.
    pub style: Style,
    /// Draw the figure's title across the top.
    pub title: bool,
    /// Draw grid lines at the ticks.
    pub grid: bool,
    /// Page width in points (None: the figure's default, see
    /// [`crate::scene::FULL_WIDTH_CM`]).
    pub width: Option<f64>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            style: Style::PAPER,
            title: false,
            grid: false,
            width: None,
        }
    }
}

/// A laid-out figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Doc {
    /// Width in points.
    pub width: f64,
    /// Height in points.
    pub height: f64,
    /// The drawing operations, in order.
    pub prims: Vec<Prim>,
}

/// Gap between a tick label and its tick, and similar small spaces, in em.
const GAP_EM: f64 = 0.3;
/// Tick length in em.
const TICK_EM: f64 = 0.35;
/// A label overlapping a line sample costs this; overlapping another label or marker
/// costs [`HARD_COST`]; leaving the axes costs [`OUT_COST`].
const LINE_COST: f64 = 1.0;
const HARD_COST: f64 = 300.0;
const OUT_COST: f64 = 60.0;
/// A label nearer to another marked point than to its own costs this (more than any
/// crowding of lines: a label must not name the wrong point).
const AMBIGUOUS_COST: f64 = 200.0;
/// Candidate label distances from the anchor, in em; the last ones get a leader line.
const PLACE_RADII: [f64; 4] = [0.0, 0.6, 1.2, 2.2];
/// A label whose box is farther than this (em) from its point gets a leader line.
const LEADER_GAP: f64 = 1.1;
/// An arrow stops this many marker radii short of its end points.
const ARROW_GAP_MARKERS: f64 = 1.8;

fn rect_path(r: Rect) -> Vec<Seg> {
    let (l, t, w, h) = r;
    vec![
        Seg::M(l, t),
        Seg::L(l + w, t),
        Seg::L(l + w, t + h),
        Seg::L(l, t + h),
        Seg::Z,
    ]
}

fn polyline(pts: &[(f64, f64)]) -> Vec<Seg> {
    let mut v = Vec::with_capacity(pts.len());
    for (i, &(x, y)) in pts.iter().enumerate() {
        v.push(if i == 0 { Seg::M(x, y) } else { Seg::L(x, y) });
    }
    v
}

fn circle(c: (f64, f64), r: f64) -> Vec<Seg> {
    // Four cubic arcs (kappa = 0.5523).
    let k = 0.552_284_749_8 * r;
    let (x, y) = c;
    vec![
        Seg::M(x + r, y),
        Seg::C(x + r, y + k, x + k, y + r, x, y + r),
        Seg::C(x - k, y + r, x - r, y + k, x - r, y),
        Seg::C(x - r, y - k, x - k, y - r, x, y - r),
        Seg::C(x + k, y - r, x + r, y - k, x + r, y),
        Seg::Z,
    ]
}

/// Nice tick positions covering [lo, hi] with about `n` ticks, and the decimals to show.
pub fn ticks(lo: f64, hi: f64, n: usize) -> (Vec<f64>, usize) {
    let span = (hi - lo).abs();
    if !(span.is_finite() && span > 0.0) {
        return (vec![lo], 0);
    }
    let raw = span / n.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw * 0.999)
        .unwrap_or(10.0 * mag);
    let (a, b) = (lo.min(hi), lo.max(hi));
    let first = (a / step - 1e-9).ceil();
    let mut v = Vec::new();
    let mut k = first;
    while k * step <= b + 1e-9 * span {
        v.push(k * step);
        k += 1.0;
    }
    let dec = (0..8)
        .find(|&d| {
            let m = step * 10f64.powi(d as i32);
            (m - m.round()).abs() < 1e-6 * m.max(1.0)
        })
        .unwrap_or(8);
    (v, dec)
}

/// Ticks at the multiples of `step` in [lo, hi], and the decimals to show.
pub fn ticks_every(lo: f64, hi: f64, step: f64) -> (Vec<f64>, usize) {
    let span = (hi - lo).abs();
    if !(step.is_finite() && step > 0.0 && span.is_finite() && span / step < 1e3) {
        return ticks(lo, hi, 5);
    }
    let (a, b) = (lo.min(hi), lo.max(hi));
    let mut v = Vec::new();
    let mut k = (a / step - 1e-9).ceil();
    while k * step <= b + 1e-9 * span {
        v.push(k * step);
        k += 1.0;
    }
    let dec = (0..8)
        .find(|&d| {
            let m = step * 10f64.powi(d as i32);
            (m - m.round()).abs() < 1e-6 * m.max(1.0)
        })
        .unwrap_or(8);
    (v, dec)
}

/// A number as a tick label: fixed decimals, a true minus sign, never "−0".
pub fn tick_label(v: f64, dec: usize) -> String {
    let s = format!("{:.*}", dec, v);
    let zero = s
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.');
    let s = if zero {
        s.trim_start_matches('-').to_string()
    } else {
        s
    };
    s.replace('-', "\u{2212}")
}

/// A label set at a position: its outline translated, and its box.
struct Placed {
    segs: Vec<Seg>,
    bbox: (f64, f64, f64, f64),
}

/// Set `s` with its anchor point at `at` (vertically centred on the x height).
fn set_text(s: &str, size: f64, at: (f64, f64), anchor: Anchor) -> Placed {
    let sh = text::shape(s, size);
    let x0 = match anchor {
        Anchor::Left => at.0,
        Anchor::Center => at.0 - 0.5 * sh.width,
        Anchor::Right => at.0 - sh.width,
    };
    // Centre on the middle of the capitals.
    let y0 = at.1 + 0.36 * size;
    let segs = sh
        .segs
        .iter()
        .map(|s| s.map(|(x, y)| (x + x0, y + y0)))
        .collect();
    Placed {
        segs,
        bbox: (x0, y0 - sh.ascent, x0 + sh.width, y0 + sh.descent),
    }
}

/// The same, rotated a quarter turn anticlockwise about `at` (a y-axis label).
fn set_text_vertical(s: &str, size: f64, at: (f64, f64)) -> Placed {
    let sh = text::shape(s, size);
    let (cx, cy) = at;
    let rot = |(x, y): (f64, f64)| {
        // Centre the text on `at`, then rotate: (x, y) -> (y, -x).
        let (u, v) = (x - 0.5 * sh.width, y + 0.36 * size);
        (cx + v, cy - u)
    };
    let segs = sh.segs.iter().map(|s| s.map(rot)).collect();
    Placed {
        segs,
        bbox: (
            cx - sh.ascent,
            cy - 0.5 * sh.width,
            cx + sh.descent,
            cy + 0.5 * sh.width,
        ),
    }
}

/// The affine map from a panel's data coordinates to the page.
#[derive(Debug, Clone, Copy)]
struct Frame {
    x: (f64, f64),
    y: (f64, f64),
    /// The axes box on the page.
    b: Rect,
}

impl Frame {
    fn map(&self, (x, y): (f64, f64)) -> (f64, f64) {
        let far = self.x.1 + 10.0 * (self.x.1 - self.x.0);
        let x = if x.is_finite() { x } else { far };
        (
            self.b.0 + (x - self.x.0) / (self.x.1 - self.x.0) * self.b.2,
            self.b.1 + self.b.3 - (y - self.y.0) / (self.y.1 - self.y.0) * self.b.3,
        )
    }
    fn inside(&self, (x, y): (f64, f64)) -> bool {
        let tx = 1e-9 * (self.x.1 - self.x.0).abs();
        let ty = 1e-9 * (self.y.1 - self.y.0).abs();
        x >= self.x.0 - tx && x <= self.x.1 + tx && y >= self.y.0 - ty && y <= self.y.1 + ty
    }
}

struct Out {
    prims: Vec<Prim>,
}

impl Out {
    fn fill(&mut self, segs: Vec<Seg>, c: Rgba) {
        self.prims.push(Prim::Path {
            segs,
            fill: Some(c),
            stroke: None,
            under: None,
        });
    }
    fn stroke(&mut self, segs: Vec<Seg>, l: Line) {
        self.prims.push(Prim::Path {
            segs,
            fill: None,
            stroke: Some(l),
            under: None,
        });
    }
    /// A label: one path, filled, with a white halo under it if `halo`.
    fn label(&mut self, p: Placed, s: &str, size: f64, halo: Option<f64>) {
        self.prims.push(Prim::Begin {
            class: "label".into(),
            data: vec![
                ("text".into(), text::plain(s)),
                ("size-pt".into(), format!("{size:.2}")),
                ("bbox".into(), bbox_attr(p.bbox)),
            ],
        });
        self.prims.push(Prim::Path {
            segs: p.segs,
            fill: Some(BLACK),
            stroke: None,
            under: halo.map(|w| Line {
                color: WHITE,
                width: w,
                dash: vec![],
                round: true,
            }),
        });
        self.prims.push(Prim::End);
    }
}

/// A box (left, top, right, bottom) in points as an SVG data attribute: four numbers to
/// 0.01 pt.
fn bbox_attr(b: (f64, f64, f64, f64)) -> String {
    format!("{:.2} {:.2} {:.2} {:.2}", b.0, b.1, b.2, b.3)
}

fn line_of(s: &Stroke, st: &Style) -> Line {
    let width = s.weight * st.line;
    Line {
        color: s.color,
        width,
        dash: s.dash.pattern(width),
        round: false,
    }
}

/// Lay out and lower a scene.
pub fn lower(scene: &Scene, opts: &Options) -> Doc {
    let st = opts.style;
    let em = st.font;
    let mut out = Out { prims: Vec::new() };
    let title_h = if opts.title && !scene.title.is_empty() {
        2.0 * em
    } else {
        0.0
    };
    // The legend's rows.
    let legend = layout_legend(scene, &st);
    let legend_h = if legend.is_empty() {
        0.0
    } else {
        legend.iter().map(|e| e.1).fold(0.0, f64::max) + 0.9 * em
    };
    let width = scene.width;
    let height = title_h + scene.height + legend_h;
    out.fill(rect_path((0.0, 0.0, width, height)), WHITE);
    if title_h > 0.0 {
        let p = set_text(
            &scene.title,
            1.1 * em,
            (0.5 * width, 0.9 * em),
            Anchor::Center,
        );
        out.label(p, &scene.title, 1.1 * em, None);
    }
    let mut first_axes: Option<Rect> = None;
    let mut boxes: Vec<Rect> = Vec::new();
    for p in &scene.panels {
        let b = match p.within.and_then(|(k, f)| boxes.get(k).map(|b| (*b, f))) {
            Some((pb, f)) => {
                let mut q = p.clone();
                q.rect = (pb.0 + f.0 * pb.2, pb.1 + f.1 * pb.3, f.2 * pb.2, f.3 * pb.3);
                draw_panel(&mut out, &q, 0.0, opts)
            }
            None => draw_panel(&mut out, p, title_h, opts),
        };
        boxes.push(b);
        if first_axes.is_none() && !p.inset {
            first_axes = Some(b);
        }
    }
    if let (Some(cb), Some(b)) = (&scene.colorbar, first_axes) {
        draw_colorbar(&mut out, cb.levels, &cb.label, width, b, &st);
    }
    let y0 = title_h + scene.height + 0.6 * em;
    for (key, label, row_y, x) in legend.iter().map(|e| (&e.0 .0, &e.0 .1, e.1, e.2)) {
        let y = y0 + row_y - 0.5 * em;
        draw_key(&mut out, key, (x, y), &st);
        let p = set_text(label, em, (x + 2.6 * em, y), Anchor::Left);
        out.label(p, label, em, None);
    }
    Doc {
        width,
        height,
        prims: out.prims,
    }
}

/// Legend entries with the y of their row (bottom of the row) and their x.
#[allow(clippy::type_complexity)]
fn layout_legend<'a>(scene: &'a Scene, st: &Style) -> Vec<(&'a (Key, String), f64, f64)> {
    let em = st.font;
    let row_h = 1.45 * em;
    let (mut x, mut row) = (0.5 * em, 1.0);
    let mut v = Vec::new();
    for e in &scene.legend {
        let w = 2.6 * em + text::width(&e.1, em) + 1.4 * em;
        if x + w > scene.width && x > 0.5 * em {
            row += 1.0;
            x = 0.5 * em;
        }
        v.push((e, row * row_h, x));
        x += w;
    }
    v
}

fn draw_key(out: &mut Out, key: &Key, (x, y): (f64, f64), st: &Style) {
    let em = st.font;
    match key {
        Key::Line(s) => out.stroke(polyline(&[(x, y), (x + 2.2 * em, y)]), line_of(s, st)),
        Key::Arrow(s) => {
            let head = 0.6 * em;
            let end = x + 2.2 * em;
            out.stroke(polyline(&[(x, y), (end - head, y)]), line_of(s, st));
            out.fill(
                vec![
                    Seg::M(end, y),
                    Seg::L(end - head, y - 0.27 * head),
                    Seg::L(end - head, y + 0.27 * head),
                    Seg::Z,
                ],
                s.color,
            );
        }
        Key::Marker(shape, c) => draw_marker(out, (x + 1.1 * em, y), *shape, 1.0, *c, st),
        Key::Swatch(c, h) => {
            let r = (x, y - 0.45 * em, 2.2 * em, 0.9 * em);
            out.fill(rect_path(r), *c);
            if let Some(h) = h {
                hatch(out, &rect_path(r), r, h, st);
            }
            out.stroke(
                rect_path(r),
                Line {
                    color: Rgba::rgb(90, 90, 90),
                    width: st.line,
                    dash: vec![],
                    round: false,
                },
            );
        }
    }
}

fn hatch(out: &mut Out, region: &[Seg], bbox: Rect, h: &Hatch, st: &Style) {
    out.prims.push(Prim::Clip(region.to_vec()));
    let (l, t, w, hh) = bbox;
    let (cx, cy) = (l + 0.5 * w, t + 0.5 * hh);
    let r = 0.5 * (w * w + hh * hh).sqrt() + 1.0;
    let a = h.angle.to_radians();
    let (dx, dy) = (a.cos(), -a.sin());
    let (nx, ny) = (-dy, dx);
    let n = (r / h.spacing).ceil() as i64;
    let mut segs = Vec::new();
    for k in -n..=n {
        let o = k as f64 * h.spacing;
        let (px, py) = (cx + o * nx, cy + o * ny);
        segs.push(Seg::M(px - r * dx, py - r * dy));
        segs.push(Seg::L(px + r * dx, py + r * dy));
    }
    out.stroke(
        segs,
        Line {
            color: h.color,
            width: st.line,
            dash: vec![],
            round: false,
        },
    );
    out.prims.push(Prim::Unclip);
}

fn draw_marker(out: &mut Out, p: (f64, f64), shape: Shape, size: f64, c: Rgba, st: &Style) {
    let r = size * st.marker;
    match shape {
        Shape::Dot => out.fill(circle(p, r), c),
        Shape::Ring => {
            out.prims.push(Prim::Path {
                segs: circle(p, r),
                fill: Some(WHITE),
                stroke: Some(Line {
                    color: c,
                    width: 1.2 * st.line,
                    dash: vec![],
                    round: false,
                }),
                under: None,
            });
        }
        Shape::Cross => {
            let d = 1.2 * r;
            out.stroke(
                vec![
                    Seg::M(p.0 - d, p.1 - d),
                    Seg::L(p.0 + d, p.1 + d),
                    Seg::M(p.0 - d, p.1 + d),
                    Seg::L(p.0 + d, p.1 - d),
                ],
                Line {
                    color: c,
                    width: 1.6 * st.line,
                    dash: vec![],
                    round: false,
                },
            );
        }
    }
}

/// Draw a panel; returns its axes box.
/// Where a panel's parts go: its axes box and its ticks.
struct PanelLayout {
    b: Rect,
    xt: Vec<f64>,
    xd: usize,
    yt: Vec<f64>,
    ylabels: Vec<String>,
    ytw: f64,
    title_lines: Vec<String>,
    has_xlabel: bool,
    has_ylabel: bool,
    n_x: usize,
}

/// The axes box of a panel on the page (points from the top left of the figure body; an
/// inset's as given in its `rect`), as [`lower`] lays it out.
pub fn axes_box(p: &Panel, opts: &Options) -> Rect {
    panel_layout(p, 0.0, opts).b
}

fn panel_layout(p: &Panel, dy: f64, opts: &Options) -> PanelLayout {
    let st = opts.style;
    let em = st.font;
    let (l, t, w, h) = p.rect;
    let t = t + dy;
    let n_x = ((w / (4.5 * em)) as usize).clamp(2, 8);
    let n_y = ((h / (3.0 * em)) as usize).clamp(2, 8);
    let (n_x, n_y) = if p.inset {
        (n_x.min(3), n_y.min(3))
    } else {
        (n_x, n_y)
    };
    // An inset without axis labels or tick steps is a picture: no ticks either.
    let bare = p.inset
        && p.x.label.is_empty()
        && p.y.label.is_empty()
        && p.x.step.is_none()
        && p.y.step.is_none();
    let axis_ticks = |a: &crate::scene::Axis, n: usize| match a.step {
        _ if bare => (vec![], 0),
        Some(step) => ticks_every(a.range.0, a.range.1, step),
        None => ticks(a.range.0, a.range.1, n),
    };
    let (xt, xd) = axis_ticks(&p.x, n_x);
    let (yt, yd) = axis_ticks(&p.y, n_y);
    let ylabels: Vec<String> = if p.shared_y {
        vec![String::new(); yt.len()]
    } else {
        yt.iter().map(|&v| tick_label(v, yd)).collect()
    };
    let ytw = ylabels
        .iter()
        .map(|s| text::width(s, em))
        .fold(0.0, f64::max);
    let tick = TICK_EM * em;
    let gap = GAP_EM * em;
    let has_ylabel = !p.y.label.is_empty() && !p.shared_y;
    let has_xlabel = !p.x.label.is_empty();
    let left = if p.shared_y {
        tick + gap
    } else {
        tick + gap + ytw + if has_ylabel { gap + 1.25 * em } else { 0.0 } + gap
    };
    let bottom = tick + gap + 1.0 * em + if has_xlabel { gap + 1.2 * em } else { 0.0 } + gap;
    let mut top = 0.5 * em;
    let title_lines = wrap(&p.title, em, w - 0.5 * em);
    top += 1.25 * em * title_lines.len() as f64
        + if title_lines.is_empty() {
            0.0
        } else {
            0.15 * em
        };
    if p.top.is_some() {
        top += tick + gap + 1.0 * em + gap + 1.2 * em;
    }
    let right = if p.inset { 0.3 * em } else { 1.0 * em };
    // An inset's rect is its axes box: its ticks and labels go outside, on its ground.
    let b = if p.inset {
        (l, t, w, h)
    } else {
        (
            l + left,
            t + top,
            (w - left - right).max(1.0),
            (h - top - bottom).max(1.0),
        )
    };
    PanelLayout {
        b,
        xt,
        xd,
        yt,
        ylabels,
        ytw,
        title_lines,
        has_xlabel,
        has_ylabel,
        n_x,
    }
}

fn draw_panel(out: &mut Out, p: &Panel, dy: f64, opts: &Options) -> Rect {
    let st = opts.style;
    let em = st.font;
    let (l, t, w, _) = p.rect;
    let t = t + dy;
    let tick = TICK_EM * em;
    let gap = GAP_EM * em;
    let PanelLayout {
        b,
        xt,
        xd,
        yt,
        ylabels,
        ytw,
        title_lines,
        has_xlabel,
        has_ylabel,
        n_x,
    } = panel_layout(p, dy, opts);
    let f = Frame {
        x: p.x.range,
        y: p.y.range,
        b,
    };
    let thin = Line {
        color: BLACK,
        width: st.line,
        dash: vec![],
        round: false,
    };
    if p.inset {
        // A white ground under the inset's axes; its tick labels get halos instead.
        out.fill(rect_path(b), WHITE);
    }
    let tick_halo = p.inset.then_some(0.25 * em);
    out.prims.push(Prim::Begin {
        class: "panel".into(),
        data: vec![
            ("title".into(), text::plain(&p.title)),
            ("axes".into(), bbox_attr((b.0, b.1, b.0 + b.2, b.1 + b.3))),
            ("inset".into(), p.inset.to_string()),
        ],
    });
    if opts.grid {
        let mut segs = Vec::new();
        for &v in &xt {
            let (x, _) = f.map((v, p.y.range.0));
            segs.push(Seg::M(x, b.1));
            segs.push(Seg::L(x, b.1 + b.3));
        }
        for &v in &yt {
            let (_, y) = f.map((p.x.range.0, v));
            segs.push(Seg::M(b.0, y));
            segs.push(Seg::L(b.0 + b.2, y));
        }
        out.stroke(
            segs,
            Line {
                color: Rgba::rgb(200, 200, 200),
                width: st.line,
                dash: vec![],
                round: false,
            },
        );
    }
    // Contents, clipped to the axes.
    out.prims.push(Prim::Clip(rect_path(b)));
    let mut obstacles: Vec<(f64, f64)> = Vec::new();
    let mut hard: Vec<(f64, f64, f64, f64)> = Vec::new();
    let mut marks: Vec<(f64, f64)> = Vec::new();
    for item in &p.items {
        match item {
            Item::Fill {
                polys,
                fill,
                hatch: hz,
            } => {
                let mut segs = Vec::new();
                for poly in polys {
                    let pts: Vec<(f64, f64)> = poly.iter().map(|&q| f.map(q)).collect();
                    if pts.len() >= 3 {
                        segs.extend(polyline(&pts));
                        segs.push(Seg::Z);
                    }
                }
                if segs.is_empty() {
                    continue;
                }
                out.fill(segs.clone(), *fill);
                if let Some(hz) = hz {
                    hatch(out, &segs, b, hz, &st);
                }
            }
            Item::Line {
                points,
                stroke,
                wave,
            } => {
                let pts: Vec<(f64, f64)> = points
                    .iter()
                    .filter(|q| q.1.is_finite())
                    .map(|&q| f.map(q))
                    .collect();
                if pts.len() < 2 {
                    continue;
                }
                sample_line(&pts, &mut obstacles, b);
                if let Some(tag) = wave {
                    out.prims.push(Prim::Begin {
                        class: "segflux-wave".into(),
                        data: vec![
                            ("wave".into(), tag.name.clone()),
                            ("kind".into(), tag.kind.clone()),
                        ],
                    });
                }
                out.stroke(polyline(&pts), line_of(stroke, &st));
                if wave.is_some() {
                    out.prims.push(Prim::End);
                }
            }
            Item::Arrow { from, to, stroke } => {
                let (a, c) = (f.map(*from), f.map(*to));
                sample_line(&[a, c], &mut obstacles, b);
                let lw = stroke.weight * st.line;
                let (dx, dy) = (c.0 - a.0, c.1 - a.1);
                let len = (dx * dx + dy * dy).sqrt().max(1e-9);
                let (ux, uy) = (dx / len, dy / len);
                // Stop short of markers at either end, so the head shows.
                let gap = (ARROW_GAP_MARKERS * st.marker).min(0.3 * len);
                let (a, c) = (
                    (a.0 + gap * ux, a.1 + gap * uy),
                    (c.0 - gap * ux, c.1 - gap * uy),
                );
                let head = (3.0 * lw).max(2.2 * st.line * 2.0);
                let base = (c.0 - head * ux, c.1 - head * uy);
                out.stroke(polyline(&[a, base]), line_of(stroke, &st));
                let half = 0.45 * head;
                out.fill(
                    vec![
                        Seg::M(c.0, c.1),
                        Seg::L(base.0 - half * uy, base.1 + half * ux),
                        Seg::L(base.0 + half * uy, base.1 - half * ux),
                        Seg::Z,
                    ],
                    stroke.color,
                );
            }
            _ => {}
        }
    }
    out.prims.push(Prim::Unclip);
    // Markers, then labels (not clipped, but only where their point is inside).
    for item in &p.items {
        if let Item::Marker {
            at,
            shape,
            size,
            color,
        } = item
        {
            if f.inside(*at) {
                let q = f.map(*at);
                marks.push(q);
                draw_marker(out, q, *shape, *size, *color, &st);
                let r = size * st.marker + 0.3 * st.line;
                hard.push((q.0 - r, q.1 - r, q.0 + r, q.1 + r));
            }
        }
    }
    // The panel title and the tick labels to come are obstacles too.
    for (k, line) in title_lines.iter().enumerate() {
        let y = t + 0.5 * em + 0.6 * em + 1.25 * em * k as f64;
        let hw = 0.5 * text::width(line, em);
        let cx = l + 0.5 * w;
        hard.push((cx - hw, y - 0.8 * em, cx + hw, y + 0.5 * em));
    }
    for &v in &xt {
        let (x, y) = f.map((v, p.y.range.0));
        let hw = 0.5 * text::width(&tick_label(v, xd), em);
        hard.push((x - hw, y + tick, x + hw, y + tick + gap + 1.1 * em));
    }
    for (k, &v) in yt.iter().enumerate() {
        let (x, y) = f.map((p.x.range.0, v));
        let w = text::width(&ylabels[k], em);
        hard.push((x - tick - gap - w, y - 0.5 * em, x, y + 0.5 * em));
    }
    for item in &p.items {
        if let Item::Text {
            at,
            offset,
            text: s,
            size,
            anchor,
            place,
        } = item
        {
            if !f.inside(*at) {
                continue;
            }
            let size = size.max(1.0) * em;
            let q = f.map(*at);
            let placed = match place {
                Place::Fixed => set_text(
                    s,
                    size,
                    (q.0 + offset.0 * size, q.1 + offset.1 * size),
                    *anchor,
                ),
                Place::Auto => {
                    let (pl, leader) =
                        auto_place(s, size, q, *offset, *anchor, &obstacles, &hard, &marks, b);
                    if let Some(end) = leader {
                        out.stroke(polyline(&[q, end]), thin.clone());
                    }
                    pl
                }
            };
            hard.push(placed.bbox);
            out.label(placed, s, size, Some(0.5 * st.font / 4.0));
            // The point the label names, for tools that check labelling.
            if let Some(Prim::Begin { data, .. }) = out
                .prims
                .iter_mut()
                .rev()
                .find(|p| matches!(p, Prim::Begin { .. }))
            {
                data.push(("at".into(), format!("{:.2} {:.2}", q.0, q.1)));
            }
        }
    }
    // Frame, ticks, tick labels, axis labels, title.
    out.stroke(rect_path(b), thin.clone());
    let mut tsegs = Vec::new();
    for (k, &v) in xt.iter().enumerate() {
        let (x, y) = f.map((v, p.y.range.0));
        tsegs.push(Seg::M(x, y));
        tsegs.push(Seg::L(x, y + tick));
        let s = tick_label(v, xd);
        let pl = set_text(&s, em, (x, y + tick + gap + 0.5 * em), Anchor::Center);
        out.label(pl, &s, em, tick_halo);
        let _ = k;
    }
    for (k, &v) in yt.iter().enumerate() {
        let (x, y) = f.map((p.x.range.0, v));
        tsegs.push(Seg::M(x, y));
        tsegs.push(Seg::L(x - tick, y));
        if !p.shared_y {
            let pl = set_text(&ylabels[k], em, (x - tick - gap, y), Anchor::Right);
            out.label(pl, &ylabels[k], em, tick_halo);
        }
    }
    if let Some(top) = &p.top {
        let (tt, td) = ticks(
            top.a + top.b * p.x.range.0,
            top.a + top.b * p.x.range.1,
            n_x,
        );
        for &v in &tt {
            // Bottom-axis position of the top value v: x = (v - a) / b.
            let xv = (v - top.a) / top.b;
            let (x, y) = f.map((xv, p.y.range.1));
            tsegs.push(Seg::M(x, y));
            tsegs.push(Seg::L(x, y - tick));
            let s = tick_label(v, td);
            let pl = set_text(&s, em, (x, y - tick - gap - 0.5 * em), Anchor::Center);
            out.label(pl, &s, em, None);
        }
        let y = b.1 - tick - gap - 1.0 * em - gap - 0.6 * em;
        let pl = set_text(&top.label, em, (b.0 + 0.5 * b.2, y), Anchor::Center);
        out.label(pl, &top.label, em, None);
    }
    out.stroke(tsegs, thin);
    if has_xlabel {
        let y = b.1 + b.3 + tick + gap + 1.0 * em + gap + 0.6 * em;
        let pl = set_text(&p.x.label, em, (b.0 + 0.5 * b.2, y), Anchor::Center);
        out.label(pl, &p.x.label, em, None);
    }
    if has_ylabel {
        let x = b.0 - tick - gap - ytw - gap - 0.6 * em;
        let pl = set_text_vertical(&p.y.label, em, (x, b.1 + 0.5 * b.3));
        out.label(pl, &p.y.label, em, None);
    }
    for (k, line) in title_lines.iter().enumerate() {
        let y = t + 0.5 * em + 0.6 * em + 1.25 * em * k as f64;
        let pl = set_text(line, em, (l + 0.5 * w, y), Anchor::Center);
        out.label(pl, line, em, None);
    }
    out.prims.push(Prim::End);
    b
}

/// Break a title into lines no wider than `w`: after ": " or ", " first, then at spaces
/// (math spans `$...$` are never split).
fn wrap(s: &str, em: f64, w: f64) -> Vec<String> {
    if s.is_empty() {
        return vec![];
    }
    if text::width(s, em) <= w {
        return vec![s.to_string()];
    }
    // Break points outside math.
    let mut math = false;
    let mut cands: Vec<(usize, u8)> = Vec::new();
    for (i, c) in s.char_indices() {
        if c == '$' {
            math = !math;
        }
        if !math && c == ' ' {
            let prev = s[..i].chars().last();
            let rank = if matches!(prev, Some(':') | Some(',')) {
                0
            } else {
                1
            };
            cands.push((i, rank));
        }
    }
    // The best break: fits on the first line, preferring punctuation, then the latest.
    let fits = |i: usize| text::width(&s[..i], em) <= w;
    let pick = cands
        .iter()
        .filter(|(i, _)| fits(*i))
        .min_by_key(|(i, r)| (*r, usize::MAX - *i));
    match pick {
        Some(&(i, _)) => {
            let mut v = vec![s[..i].to_string()];
            v.extend(wrap(s[i + 1..].trim_start(), em, w));
            v
        }
        None => vec![s.to_string()],
    }
}

/// Points along a page polyline, about every point, kept inside the axes box.
fn sample_line(pts: &[(f64, f64)], into: &mut Vec<(f64, f64)>, b: Rect) {
    for s in pts.windows(2) {
        let (a, c) = (s[0], s[1]);
        let len = ((c.0 - a.0).powi(2) + (c.1 - a.1).powi(2)).sqrt();
        let n = (len.min(2000.0)).ceil().max(1.0) as usize;
        for i in 0..=n {
            let t = i as f64 / n as f64;
            let q = (a.0 + t * (c.0 - a.0), a.1 + t * (c.1 - a.1));
            if q.0 >= b.0 && q.0 <= b.0 + b.2 && q.1 >= b.1 && q.1 <= b.1 + b.3 {
                into.push(q);
            }
        }
    }
}

/// Choose where a label goes: candidates around the anchor point, scored by the curve
/// samples and labels/markers they cover and by leaving the axes; ties go to the
/// preferred offset. Returns the label and, if it went far, the end of a leader line.
#[allow(clippy::too_many_arguments)]
fn auto_place(
    s: &str,
    size: f64,
    q: (f64, f64),
    offset: (f64, f64),
    anchor: Anchor,
    obstacles: &[(f64, f64)],
    hard: &[(f64, f64, f64, f64)],
    marks: &[(f64, f64)],
    b: Rect,
) -> (Placed, Option<(f64, f64)>) {
    // Distance from a point to a box.
    let to_box = |p: (f64, f64), bb: (f64, f64, f64, f64)| {
        let dx = (bb.0 - p.0).max(p.0 - bb.2).max(0.0);
        let dy = (bb.1 - p.1).max(p.1 - bb.3).max(0.0);
        (dx * dx + dy * dy).sqrt()
    };
    let pref = (q.0 + offset.0 * size, q.1 + offset.1 * size);
    let base = set_text(s, size, pref, anchor);
    let (w, h) = (base.bbox.2 - base.bbox.0, base.bbox.3 - base.bbox.1);
    let margin = 0.15 * size;
    let score = |bb: (f64, f64, f64, f64)| -> f64 {
        let (x0, y0, x1, y1) = (bb.0 - margin, bb.1 - margin, bb.2 + margin, bb.3 + margin);
        let mut c = 0.0;
        for o in obstacles {
            if o.0 >= x0 && o.0 <= x1 && o.1 >= y0 && o.1 <= y1 {
                c += LINE_COST;
            }
        }
        for hb in hard {
            if hb.0 < x1 && hb.2 > x0 && hb.1 < y1 && hb.3 > y0 {
                c += HARD_COST;
            }
        }
        if bb.0 < b.0 || bb.2 > b.0 + b.2 || bb.1 < b.1 || bb.3 > b.1 + b.3 {
            c += OUT_COST;
        }
        // A label nearer another marked point than its own would name the wrong point.
        let own = to_box(q, bb);
        for m in marks {
            let other = (m.0 - q.0).abs() + (m.1 - q.1).abs() > 1e-6;
            if other && to_box(*m, bb) < own {
                c += AMBIGUOUS_COST;
            }
        }
        c
    };
    let mut best = (score(base.bbox), 0.0, base.bbox);
    let centre = (
        0.5 * (base.bbox.0 + base.bbox.2),
        0.5 * (base.bbox.1 + base.bbox.3),
    );
    for &r in &PLACE_RADII[1..] {
        for k in 0..16 {
            let a = k as f64 * std::f64::consts::PI / 8.0;
            // Around the anchor point, so the label's nearest edge is r em away.
            let (ux, uy) = (a.cos(), a.sin());
            let cx = q.0 + ux * (0.5 * w + r * size);
            let cy = q.1 + uy * (0.5 * h + r * size);
            let bb = (cx - 0.5 * w, cy - 0.5 * h, cx + 0.5 * w, cy + 0.5 * h);
            let d = ((cx - centre.0).powi(2) + (cy - centre.1).powi(2)).sqrt() / size;
            // A small cost for distance keeps labels near their point.
            let sc = score(bb) + 0.05 * d + 0.3 * r;
            if sc < best.0 - 1e-9 {
                best = (sc, d, bb);
            }
        }
    }
    let bb = best.2;
    let dx = bb.0 - base.bbox.0;
    let dy = bb.1 - base.bbox.1;
    let segs = base
        .segs
        .iter()
        .map(|g| g.map(|(x, y)| (x + dx, y + dy)))
        .collect();
    // A leader line when the label's box ended up far from its point.
    let near = (q.0.clamp(bb.0, bb.2), q.1.clamp(bb.1, bb.3));
    let gap = ((near.0 - q.0).powi(2) + (near.1 - q.1).powi(2)).sqrt() / size;
    let leader = (gap > LEADER_GAP).then_some(near);
    (Placed { segs, bbox: bb }, leader)
}

/// Colours of the concentration map at `phi`.
pub use crate::palette::concentration_color;

fn draw_colorbar(out: &mut Out, levels: usize, label: &str, width: f64, axes: Rect, st: &Style) {
    use crate::palette::{class_color, PURE_LARGE, PURE_SMALL};
    let em = st.font;
    let x0 = width - COLORBAR_EM * em + 0.8 * em;
    let bw = 0.9 * em;
    // Caps for the pure states below and above the bar of mixtures.
    let cap = 0.9 * em;
    let gap = 0.35 * em;
    let (top, bottom) = (axes.1 + 1.0 * em + cap + gap, axes.1 + axes.3 - cap - gap);
    let span = bottom - top;
    let thin = Line {
        color: BLACK,
        width: st.line,
        dash: vec![],
        round: false,
    };
    for k in 0..levels {
        let v0 = k as f64 / levels as f64;
        let v1 = (k + 1) as f64 / levels as f64;
        let y1 = bottom - v0 * span;
        let y0 = bottom - v1 * span;
        // Overlap the next band slightly so no hairline gap shows between bands.
        out.fill(
            rect_path((x0, y0 - 0.05, bw, y1 - y0 + 0.1)),
            class_color(k + 1, levels),
        );
    }
    out.stroke(rect_path((x0, top, bw, span)), thin.clone());
    let mut segs = Vec::new();
    let tick = |out: &mut Out, segs: &mut Vec<Seg>, y: f64, s: &str| {
        segs.push(Seg::M(x0 + bw, y));
        segs.push(Seg::L(x0 + bw + TICK_EM * em, y));
        let pl = set_text(s, em, (x0 + bw + (TICK_EM + GAP_EM) * em, y), Anchor::Left);
        out.label(pl, s, em, None);
    };
    for k in 1..5 {
        let v = k as f64 / 5.0;
        tick(out, &mut segs, bottom - v * span, &tick_label(v, 1));
    }
    for (y, c, s) in [
        (bottom + gap, PURE_LARGE, "0"),
        (top - gap - cap, PURE_SMALL, "1"),
    ] {
        let r = (x0, y, bw, cap);
        out.fill(rect_path(r), c);
        out.stroke(rect_path(r), thin.clone());
        tick(out, &mut segs, y + 0.5 * cap, s);
    }
    out.stroke(segs, thin);
    let pl = set_text(
        label,
        em,
        (x0 + 0.5 * bw, top - gap - cap - 0.8 * em),
        Anchor::Center,
    );
    out.label(pl, label, em, None);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_ticks() {
        let (t, d) = ticks(0.0, 1.0, 5);
        assert_eq!(t.len(), 6);
        assert_eq!(d, 1);
        let (t, d) = ticks(-0.28, 0.03, 4);
        assert_eq!(tick_label(t[0], d), "\u{2212}0.2");
        assert_eq!(tick_label(-0.0, 1), "0.0");
        let (t, d) = ticks(0.0, 10.0, 4);
        assert_eq!((t.len(), d), (5, 1));
    }
}
