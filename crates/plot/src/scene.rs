//! A figure as plain data: panels with axes and the items drawn in them, a shared legend
//! and colour bar. Figures are built as a [`Scene`] once, in points, and written as SVG, PDF
//! and PNG by [`mod@crate::render`]; tests can inspect the scene as well as the files.

use segflux_generic::WaveKind;

/// An RGB colour with opacity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rgba {
    /// Red.
    pub r: u8,
    /// Green.
    pub g: u8,
    /// Blue.
    pub b: u8,
    /// Opacity in [0, 1].
    pub a: f64,
}

impl Rgba {
    /// An opaque colour.
    pub const fn rgb(r: u8, g: u8, b: u8) -> Self {
        Rgba { r, g, b, a: 1.0 }
    }
    /// The same colour with opacity `a`.
    pub const fn alpha(self, a: f64) -> Self {
        Rgba { a, ..self }
    }
}

/// Black.
pub const BLACK: Rgba = Rgba::rgb(0, 0, 0);
/// White.
pub const WHITE: Rgba = Rgba::rgb(255, 255, 255);
/// The grey of the paper's secondary curves.
pub const GREY: Rgba = Rgba::rgb(130, 130, 130);

/// The dash pattern of a line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dash {
    /// Continuous.
    Solid,
    /// Long dashes (fan edges).
    Dashed,
    /// Dash-dot (semi-shocks).
    DashDot,
    /// Dots.
    Dotted,
}

impl Dash {
    /// On/off lengths in points for a line of width `w` points (empty: solid). The
    /// pattern grows with the square root of the width, so thick dashes stay readable.
    pub fn pattern(self, w: f64) -> Vec<f64> {
        let s = (w / 0.5).max(1.0).sqrt();
        match self {
            Dash::Solid => vec![],
            Dash::Dashed => vec![3.6 * s, 1.8 * s],
            Dash::DashDot => vec![3.6 * s, 1.3 * s, 0.6 * s, 1.3 * s],
            Dash::Dotted => vec![0.6 * s, 1.2 * s],
        }
    }
    /// Its name.
    pub fn name(self) -> &'static str {
        match self {
            Dash::Solid => "solid",
            Dash::Dashed => "dashed",
            Dash::DashDot => "dash-dot",
            Dash::Dotted => "dotted",
        }
    }
}

/// Line weights, as multiples of the style's thinnest line (0.5 pt on paper).
pub mod weight {
    /// Characteristics, construction lines, frames.
    pub const THIN: f64 = 1.0;
    /// Chords and secondary curves.
    pub const MEDIUM: f64 = 1.5;
    /// Waves and main curves.
    pub const THICK: f64 = 2.2;
}

/// How a line is stroked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stroke {
    /// Colour.
    pub color: Rgba,
    /// Width as a multiple of the style's thinnest line (see [`weight`]).
    pub weight: f64,
    /// Dash pattern.
    pub dash: Dash,
}

impl Stroke {
    /// A stroke.
    pub const fn new(color: Rgba, weight: f64, dash: Dash) -> Self {
        Stroke {
            color,
            weight,
            dash,
        }
    }
    /// The paper's convention for a wave: shocks solid thick, semi-shocks dash-dot thick,
    /// fan edges dashed thick.
    pub fn wave(kind: WaveKind) -> Self {
        let dash = match kind {
            WaveKind::Shock => Dash::Solid,
            WaveKind::SemiShock => Dash::DashDot,
            WaveKind::FanEdge => Dash::Dashed,
        };
        Stroke::new(BLACK, weight::THICK, dash)
    }
    /// A thin characteristic: solid black, as the paper's captions say.
    pub const fn characteristic() -> Self {
        Stroke::new(BLACK, weight::THIN, Dash::Solid)
    }
}

/// A wave's identity, written into the SVG as a group
/// `<g class="segflux-wave" data-wave="NAME" data-kind="KIND">`.
#[derive(Debug, Clone, PartialEq)]
pub struct WaveTag {
    /// Its name in the paper, e.g. "AF".
    pub name: String,
    /// "shock", "semi-shock" or "fan-edge".
    pub kind: String,
}

/// The shape of a point marker.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    /// A filled circle.
    Dot,
    /// An open circle.
    Ring,
    /// A cross (x).
    Cross,
}

/// How text is anchored at its position.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Anchor {
    /// Left edge, vertically centred.
    Left,
    /// Centred.
    Center,
    /// Right edge, vertically centred.
    Right,
}

/// Hatching of a filled region (for greyscale printing, as the paper hatches).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hatch {
    /// Angle of the hatch lines in degrees, anticlockwise from the x axis (on the page).
    pub angle: f64,
    /// Distance between lines in points.
    pub spacing: f64,
    /// Line colour.
    pub color: Rgba,
}

/// Where a text label goes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Place {
    /// Exactly at the offset given.
    Fixed,
    /// The offset is a preference: the renderer moves the label to the nearest place
    /// free of curves, markers and other labels, with a leader line if it moved far.
    Auto,
}

/// Something drawn inside a panel, in the panel's data coordinates.
#[derive(Debug, Clone, PartialEq)]
pub enum Item {
    /// Filled polygons of one colour, drawn as one path (no seams between them),
    /// clipped to the axes; optionally hatched.
    Fill {
        /// The polygons.
        polys: Vec<Vec<(f64, f64)>>,
        /// Fill colour.
        fill: Rgba,
        /// Optional hatching on top of the fill.
        hatch: Option<Hatch>,
    },
    /// A polyline (clipped to the axes; x may be +inf, meaning the right edge).
    Line {
        /// Its points.
        points: Vec<(f64, f64)>,
        /// Its stroke.
        stroke: Stroke,
        /// Set for waves of a solution.
        wave: Option<WaveTag>,
    },
    /// An arrow from one point to another.
    Arrow {
        /// Tail.
        from: (f64, f64),
        /// Head.
        to: (f64, f64),
        /// Its stroke.
        stroke: Stroke,
    },
    /// A point marker.
    Marker {
        /// Where.
        at: (f64, f64),
        /// Shape.
        shape: Shape,
        /// Radius as a multiple of the style's marker size.
        size: f64,
        /// Colour.
        color: Rgba,
    },
    /// A text label (markup, see [`crate::text`]), offset by `offset` em from `at`.
    Text {
        /// Where (data coordinates).
        at: (f64, f64),
        /// Offset in em (right, down).
        offset: (f64, f64),
        /// The text.
        text: String,
        /// Size as a multiple of the style's font size (at least 1).
        size: f64,
        /// Anchor.
        anchor: Anchor,
        /// Fixed or placed clear of other marks.
        place: Place,
    },
}

/// A coordinate axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// Lower and upper ends.
    pub range: (f64, f64),
    /// Its label (markup).
    pub label: String,
    /// The tick spacing, where the automatic choice (about one tick per 4.5 em) would
    /// leave too few ticks to read the axis by (a narrow panel); None: automatic.
    pub step: Option<f64>,
}

impl Axis {
    /// An axis.
    pub fn new(lo: f64, hi: f64, label: &str) -> Self {
        Axis {
            range: (lo, hi),
            label: label.to_string(),
            step: None,
        }
    }
    /// The same axis with ticks every `step`.
    pub fn with_step(self, step: f64) -> Self {
        Axis {
            step: Some(step),
            ..self
        }
    }
}

/// A secondary top axis showing `a + b x` at each bottom-axis position x.
#[derive(Debug, Clone, PartialEq)]
pub struct TopAxis {
    /// Offset a.
    pub a: f64,
    /// Slope b.
    pub b: f64,
    /// Label.
    pub label: String,
}

/// A rectangle on the page in points: left, top, width, height.
pub type Rect = (f64, f64, f64, f64);

/// One chart.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Where on the page, in points from the top left of the figure body: left, top,
    /// width, height, including tick labels, axis labels and the panel title.
    pub rect: Rect,
    /// Title above the panel, in words (markup).
    pub title: String,
    /// Horizontal axis.
    pub x: Axis,
    /// Vertical axis.
    pub y: Axis,
    /// An optional top axis.
    pub top: Option<TopAxis>,
    /// An inset: drawn over another panel, on a white ground, with fewer ticks.
    pub inset: bool,
    /// For an inset: the index of the panel it sits in and its place there as fractions
    /// (left, top, width, height) of that panel's axes box; `rect` is then ignored.
    pub within: Option<(usize, Rect)>,
    /// The vertical axis is the one of the panel to its left, at the same height: its ticks
    /// are drawn, its tick labels and axis label are not, and the panel sits close to that
    /// one (a residual panel beside its data).
    pub shared_y: bool,
    /// Items, drawn in order.
    pub items: Vec<Item>,
}

impl Panel {
    /// An empty panel.
    pub fn new(rect: Rect, title: &str, x: Axis, y: Axis) -> Self {
        Panel {
            rect,
            title: title.to_string(),
            x,
            y,
            top: None,
            inset: false,
            within: None,
            shared_y: false,
            items: Vec::new(),
        }
    }
    /// Add a plain line.
    pub fn line(&mut self, points: Vec<(f64, f64)>, stroke: Stroke) {
        self.items.push(Item::Line {
            points,
            stroke,
            wave: None,
        });
    }
    /// Add a marker (size 1 is the style's marker).
    pub fn marker(&mut self, at: (f64, f64), shape: Shape, size: f64, color: Rgba) {
        self.items.push(Item::Marker {
            at,
            shape,
            size,
            color,
        });
    }
    /// Add a label placed clear of curves near its preferred offset (in em).
    pub fn text(&mut self, at: (f64, f64), offset: (f64, f64), text: &str, anchor: Anchor) {
        self.items.push(Item::Text {
            at,
            offset,
            text: text.to_string(),
            size: 1.0,
            anchor,
            place: Place::Auto,
        });
    }
    /// Add a label exactly where asked.
    pub fn text_fixed(&mut self, at: (f64, f64), offset: (f64, f64), text: &str, anchor: Anchor) {
        self.items.push(Item::Text {
            at,
            offset,
            text: text.to_string(),
            size: 1.0,
            anchor,
            place: Place::Fixed,
        });
    }
    /// Add an arrow.
    pub fn arrow(&mut self, from: (f64, f64), to: (f64, f64), stroke: Stroke) {
        self.items.push(Item::Arrow { from, to, stroke });
    }
    /// The number of wave lines in the panel.
    pub fn wave_count(&self) -> usize {
        self.items
            .iter()
            .filter(|i| matches!(i, Item::Line { wave: Some(_), .. }))
            .count()
    }
}

/// A legend entry's symbol.
#[derive(Debug, Clone, PartialEq)]
pub enum Key {
    /// A line sample.
    Line(Stroke),
    /// An arrow sample.
    Arrow(Stroke),
    /// A marker.
    Marker(Shape, Rgba),
    /// A filled swatch, optionally hatched.
    Swatch(Rgba, Option<Hatch>),
}

/// A colour bar of the concentration map.
#[derive(Debug, Clone, PartialEq)]
pub struct ColorBar {
    /// Number of bands.
    pub levels: usize,
    /// Its label.
    pub label: String,
}

/// A whole figure. Sizes are in points (1/72 inch): the page is `width` wide; the body
/// (the panels) is `height` high; the renderer adds the title strip (only with
/// `--title`) above and the legend rows below.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// Width in points.
    pub width: f64,
    /// Height of the body in points.
    pub height: f64,
    /// Title (drawn only on request).
    pub title: String,
    /// The charts.
    pub panels: Vec<Panel>,
    /// Legend entries, laid out in rows along the bottom.
    pub legend: Vec<(Key, String)>,
    /// A colour bar along the right-hand side.
    pub colorbar: Option<ColorBar>,
}

/// Width of the colour-bar strip as a multiple of the style's font size.
pub const COLORBAR_EM: f64 = 4.2;

/// Points per centimetre.
pub const PT_PER_CM: f64 = 72.0 / 2.54;

/// The page width a figure uses when none is asked for: the JFM text width (13 cm) for
/// figures with panels side by side, and a single column (8.5 cm) for one-panel figures.
pub const FULL_WIDTH_CM: f64 = 13.0;
/// See [`FULL_WIDTH_CM`].
pub const COLUMN_WIDTH_CM: f64 = 8.5;

impl Scene {
    /// A scene `width` points wide with `rows` x `cols` panels of height/width ratio
    /// `aspect`, leaving room on the right for a colour bar if asked. `em` is the style's
    /// font size (to size the colour-bar strip).
    pub fn grid(
        title: &str,
        width: f64,
        em: f64,
        rows: usize,
        cols: usize,
        colorbar: bool,
        aspect: f64,
    ) -> (Self, Vec<Rect>) {
        let right = if colorbar { COLORBAR_EM * em } else { 0.0 };
        let pw = (width - right) / cols as f64;
        let ph = pw * aspect;
        let mut rects = Vec::new();
        for r in 0..rows {
            for c in 0..cols {
                rects.push((c as f64 * pw, r as f64 * ph, pw, ph));
            }
        }
        (
            Scene {
                width,
                height: rows as f64 * ph,
                title: title.to_string(),
                panels: Vec::new(),
                legend: Vec::new(),
                colorbar: colorbar.then(|| ColorBar {
                    levels: 20,
                    label: "$φ$".into(),
                }),
            },
            rects,
        )
    }
    /// The number of wave lines in the whole figure.
    pub fn wave_count(&self) -> usize {
        self.panels.iter().map(Panel::wave_count).sum()
    }
}
