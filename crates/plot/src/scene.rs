//! A figure as plain data: panels with axes and the items drawn in them, a shared legend
//! and colour bar. Figures are built as a [`Scene`] once and rendered to SVG and PNG by
//! [`crate::render`]; tests can inspect the scene as well as the SVG.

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
    /// On/off lengths in pixels for a line of width `w` (empty: solid).
    pub fn pattern(self, w: f64) -> Vec<f64> {
        let s = w.max(1.0).sqrt();
        match self {
            Dash::Solid => vec![],
            Dash::Dashed => vec![11.0 * s, 6.0 * s],
            Dash::DashDot => vec![11.0 * s, 4.0 * s, 2.0 * s, 4.0 * s],
            Dash::Dotted => vec![2.0 * s, 4.0 * s],
        }
    }
    /// The SVG `stroke-dasharray` equivalent, for documentation.
    pub fn name(self) -> &'static str {
        match self {
            Dash::Solid => "solid",
            Dash::Dashed => "dashed",
            Dash::DashDot => "dash-dot",
            Dash::Dotted => "dotted",
        }
    }
}

/// How a line is stroked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stroke {
    /// Colour.
    pub color: Rgba,
    /// Width in pixels.
    pub width: u32,
    /// Dash pattern.
    pub dash: Dash,
}

impl Stroke {
    /// A stroke.
    pub const fn new(color: Rgba, width: u32, dash: Dash) -> Self {
        Stroke { color, width, dash }
    }
    /// The paper's convention for a wave: shocks solid thick, semi-shocks dash-dot thick,
    /// fan edges dashed thick.
    pub fn wave(kind: WaveKind) -> Self {
        let dash = match kind {
            WaveKind::Shock => Dash::Solid,
            WaveKind::SemiShock => Dash::DashDot,
            WaveKind::FanEdge => Dash::Dashed,
        };
        Stroke::new(BLACK, 3, dash)
    }
    /// A thin characteristic.
    pub const fn characteristic() -> Self {
        Stroke::new(Rgba::rgb(20, 20, 20).alpha(0.55), 1, Dash::Solid)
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

/// How the values of a raster are coloured.
#[derive(Debug, Clone, PartialEq)]
pub enum Palette {
    /// The concentration map: values in [0, 1] in `levels` equal bands (a filled contour).
    Concentration {
        /// Number of bands.
        levels: usize,
    },
    /// Integer categories (regime maps): value k gets colour k.
    Categories(Vec<Rgba>),
}

/// Something drawn inside a panel, in the panel's data coordinates.
#[derive(Debug, Clone, PartialEq)]
pub enum Item {
    /// Values on a uniform `nx` x `ny` cell grid covering the whole axes range, row-major
    /// from the bottom row; NaN cells are left empty.
    Raster {
        /// Columns.
        nx: usize,
        /// Rows.
        ny: usize,
        /// The values, `values[j * nx + i]` for column i, row j.
        values: Vec<f64>,
        /// The colouring.
        palette: Palette,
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
    /// A filled polygon.
    Polygon {
        /// Its corners.
        points: Vec<(f64, f64)>,
        /// Fill colour.
        fill: Rgba,
    },
    /// A point marker.
    Marker {
        /// Where.
        at: (f64, f64),
        /// Shape.
        shape: Shape,
        /// Radius in pixels.
        size: u32,
        /// Colour.
        color: Rgba,
    },
    /// A text label, offset by `offset` pixels from `at`.
    Text {
        /// Where (data coordinates).
        at: (f64, f64),
        /// Offset in pixels (right, down).
        offset: (i32, i32),
        /// The text.
        text: String,
        /// Font size in pixels.
        size: u32,
        /// Anchor.
        anchor: Anchor,
    },
}

/// A coordinate axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// Lower and upper ends.
    pub range: (f64, f64),
    /// Its label.
    pub label: String,
}

impl Axis {
    /// An axis.
    pub fn new(lo: f64, hi: f64, label: &str) -> Self {
        Axis {
            range: (lo, hi),
            label: label.to_string(),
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

/// One chart.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Where, in figure pixels: left, top, width, height (including tick labels).
    pub rect: (i32, i32, i32, i32),
    /// Caption above the panel.
    pub title: String,
    /// Horizontal axis.
    pub x: Axis,
    /// Vertical axis.
    pub y: Axis,
    /// An optional top axis.
    pub top: Option<TopAxis>,
    /// Draw light grid lines.
    pub grid: bool,
    /// Smaller fonts (insets).
    pub small: bool,
    /// Items, drawn in order.
    pub items: Vec<Item>,
}

impl Panel {
    /// An empty panel.
    pub fn new(rect: (i32, i32, i32, i32), title: &str, x: Axis, y: Axis) -> Self {
        Panel {
            rect,
            title: title.to_string(),
            x,
            y,
            top: None,
            grid: false,
            small: false,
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
    /// Add a marker.
    pub fn marker(&mut self, at: (f64, f64), shape: Shape, size: u32, color: Rgba) {
        self.items.push(Item::Marker {
            at,
            shape,
            size,
            color,
        });
    }
    /// Add a text label.
    pub fn text(&mut self, at: (f64, f64), offset: (i32, i32), text: &str, anchor: Anchor) {
        self.items.push(Item::Text {
            at,
            offset,
            text: text.to_string(),
            size: if self.small { 13 } else { 16 },
            anchor,
        });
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
    /// A marker.
    Marker(Shape, Rgba),
    /// A filled swatch.
    Swatch(Rgba),
}

/// A colour bar for a raster palette.
#[derive(Debug, Clone, PartialEq)]
pub struct ColorBar {
    /// The palette.
    pub palette: Palette,
    /// Its label.
    pub label: String,
}

/// A whole figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Title across the top.
    pub title: String,
    /// The charts.
    pub panels: Vec<Panel>,
    /// Legend entries, laid out in a strip along the bottom.
    pub legend: Vec<(Key, String)>,
    /// A colour bar along the right-hand side.
    pub colorbar: Option<ColorBar>,
}

/// Height of the title strip.
pub const TITLE_H: i32 = 40;
/// Height of the legend strip.
pub const LEGEND_H: i32 = 44;
/// Width of the colour-bar strip.
pub const COLORBAR_W: i32 = 110;

impl Scene {
    /// A scene with `n` panels in one row (or `rows` rows), leaving room for the title,
    /// the legend and (if `colorbar`) the colour bar.
    pub fn grid(
        title: &str,
        size: (u32, u32),
        rows: usize,
        cols: usize,
        colorbar: bool,
        legend_rows: usize,
    ) -> (Self, Vec<(i32, i32, i32, i32)>) {
        let (w, h) = (size.0 as i32, size.1 as i32);
        let right = if colorbar { COLORBAR_W } else { 10 };
        let bottom = LEGEND_H * legend_rows as i32 + 6;
        let pw = (w - right - 10) / cols as i32;
        let ph = (h - TITLE_H - bottom) / rows as i32;
        let mut rects = Vec::new();
        for r in 0..rows {
            for c in 0..cols {
                rects.push((10 + c as i32 * pw, TITLE_H + r as i32 * ph, pw, ph));
            }
        }
        (
            Scene {
                width: size.0,
                height: size.1,
                title: title.to_string(),
                panels: Vec::new(),
                legend: Vec::new(),
                colorbar: None,
            },
            rects,
        )
    }
    /// The number of wave lines in the whole figure.
    pub fn wave_count(&self) -> usize {
        self.panels.iter().map(Panel::wave_count).sum()
    }
}
