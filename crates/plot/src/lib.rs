//! segflux-plot: the figures of Gajjar & Gray (2014) and the same pictures for any flux,
//! drawn from `Solution` and `Flux` data only (no physics here), as SVG, PDF and PNG.
//!
//! A figure is first built as a [`Scene`] (plain data: panels in points, items in data
//! coordinates, legend, colour bar), then laid out once into a display list of paths
//! ([`draw::lower`]) that three small writers replay ([`output`]): SVG with its physical
//! size in mm and a viewBox in points, a one-page PDF (pdf-writer), and an anti-aliased PNG
//! (tiny-skia) whose pHYs chunk records its resolution. Text is set in the bundled DejaVu
//! Sans and outlined ([`text`]), so the three files show the same letters with no font
//! lookup. In the SVG every wave of a solution is a group
//! `<g class="segflux-wave" data-wave="AF" data-kind="shock">` and every label a group
//! `<g class="label" data-text=".." data-size-pt=".." data-bbox="left top right bottom">`
//! (its box in points) and every panel a group `<g class="panel" data-axes="..">`, so tools
//! can find and check them.
//!
//! Conventions of the paper's figures 7, 10 and 13: shocks solid thick, semi-shocks
//! dash-dot thick, fan edges dashed thick, characteristics thin solid black; the
//! concentration phi is a filled contour in 20 bands bounded by the exact waves ([`fill`]).
#![warn(missing_docs)]
#![deny(clippy::float_cmp)]

pub mod crowd;
pub mod draw;
pub mod figures;
pub mod fill;
pub mod fit;
pub mod maps;
pub mod output;
pub mod palette;
pub mod panels;
pub mod plots;
pub mod render;
pub mod request;
pub mod scene;
pub mod text;
pub mod tracked;

pub use draw::{Options, Style};
pub use figures::{figure, figure_scene, FIGURES};
pub use fit::{fit_scene, FitPlot};
pub use plots::{plot_flux, plot_graded, plot_homogeneous};
pub use render::{parse_style, parse_width, render, render_svg, save, save_file, Format, Output};
pub use request::{DrawRequest, FigureRequest, PlotKind, PlotRequest, TrackedPlot, Written};
pub use scene::Scene;

use segflux_generic::error::{Naming, OwnNames};

/// Everything that can go wrong while drawing.
///
/// Messages name the output options by their fields (`format`, `width`, `style`);
/// [`Error::message_with`] writes them a front end's way.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The model could not be solved or evaluated.
    #[error(transparent)]
    Model(#[from] segflux_generic::Error),
    /// Encoding an image failed.
    #[error("drawing failed: {0}")]
    Draw(String),
    /// A file could not be written.
    #[error("cannot write `{path}`: {message}")]
    Io {
        /// The path.
        path: String,
        /// The operating-system message.
        message: String,
    },
    /// Not one of the paper's figures that this crate draws.
    #[error("no figure {0}: the figures are 3 to 13 (12 is the non-centred fan of figure 10(c); 1 and 2 are sketches with no data)")]
    UnknownFigure(u32),
    /// A request that cannot be drawn (e.g. a parameter missing from a family).
    #[error("{0}")]
    Invalid(String),
    /// A `format` list ([`Format::parse_list`]) names a format that is not svg, pdf or png.
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    UnknownFormat {
        /// The unknown format.
        format: String,
        /// The list as given.
        list: String,
    },
    /// A file name whose extension names no format (see [`Format::from_path`]).
    #[error(
        "cannot tell the format of `{path}` from its extension: name the file .svg, .png or .pdf"
    )]
    UnknownExtension {
        /// The path as given.
        path: String,
    },
    /// A `format` list names no format at all.
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    NoFormat,
    /// A page `width` ([`parse_width`]) is not a number with a unit.
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    BadWidth {
        /// The width as given.
        text: String,
    },
    /// A page `width` lies outside [`render::WIDTH_RANGE_CM`].
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    WidthOutOfRange {
        /// The width as given.
        text: String,
    },
    /// A `style` ([`parse_style`]) that is not one of the styles.
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    UnknownStyle {
        /// The style as given.
        style: String,
    },
    /// A PNG resolution `dpi` outside [`request::DPI_RANGE`].
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    DpiOutOfRange {
        /// The resolution as given.
        dpi: f64,
    },
    /// A plot request without the inflow value its kind needs.
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    Missing {
        /// The field, `phi0` or `psi_a`.
        field: &'static str,
        /// The kind of plot, `homogeneous` or `graded`.
        kind: &'static str,
        /// What the field is, in words.
        meaning: &'static str,
    },
    /// Drawing every front of a tracked solution would pass
    /// [`tracked::MAX_PLOT_WORK`] (front, strip) pairs.
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    TooMuchWork {
        /// The (front, strip) pairs the drawing would visit.
        work: u128,
        /// The fronts.
        fronts: usize,
        /// The events (strips between them).
        events: usize,
        /// A node spacing that would fit, with a margin.
        suggest_delta: f64,
    },
    /// A plot to standard output (`out` = `-`) in a format other than SVG alone.
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    StdoutNotSvg,
    /// A plot's output path whose extension names no format, with no `format` given
    /// ([`PlotRequest`]).
    #[error("{}", self.named(&OwnNames).unwrap_or_default())]
    OutExtension {
        /// The path as given.
        path: String,
    },
}

impl Error {
    /// The message with every field it names (`format`, `width`, `style`) written by `names`
    /// ([`Naming`]); `message_with(&OwnNames)` is the [`std::fmt::Display`] form.
    pub fn message_with(&self, names: &dyn Naming) -> String {
        match self {
            Error::Model(e) => e.message_with(names),
            other => other.named(names).unwrap_or_else(|| other.to_string()),
        }
    }

    /// The message of a variant that names a field; `None` for the others.
    fn named(&self, names: &dyn Naming) -> Option<String> {
        let (lo, hi) = render::WIDTH_RANGE_CM;
        Some(match self {
            Error::UnknownFormat { format, list } => format!(
                "unknown format `{format}` in {} `{list}`: the formats are svg, pdf and png",
                names.field("format")
            ),
            Error::NoFormat => format!(
                "{} needs at least one of svg, pdf, png",
                names.field("format")
            ),
            Error::BadWidth { text } => format!(
                "{} `{text}`: give a number with a unit, e.g. 13cm, 130mm, 5.1in or 368pt",
                names.field("width")
            ),
            Error::WidthOutOfRange { text } => {
                format!(
                    "{} `{text}` is outside {lo} to {hi} cm",
                    names.field("width")
                )
            }
            Error::DpiOutOfRange { dpi } => format!(
                "{} {dpi} is outside {} to {}",
                names.field("dpi"),
                request::DPI_RANGE.0,
                request::DPI_RANGE.1
            ),
            Error::Missing {
                field,
                kind,
                meaning,
            } => format!("a {kind} plot needs {} ({meaning})", names.field(field)),
            Error::TooMuchWork {
                work,
                fronts,
                events,
                suggest_delta,
            } => format!(
                "drawing the tracked solution would draw {work} front segments ({fronts} \
                 fronts through {events} strips between events), more than its cap of {}: use \
                 a larger {} (about {suggest_delta:.1e} or more) or a smaller {}",
                tracked::MAX_PLOT_WORK,
                names.field("delta"),
                names.field("xi_max")
            ),
            Error::StdoutNotSvg => format!(
                "{} writes to standard output, which takes one text image: add {} (PDF and \
                 PNG need a file)",
                names.argument("out", "-"),
                names.argument("format", "svg")
            ),
            Error::OutExtension { path } => format!(
                "cannot tell the format of `{path}` from its extension: name the file .svg, \
                 .png or .pdf, or give {}",
                names.field("format")
            ),
            Error::UnknownStyle { style } => format!(
                "unknown {} `{style}`: the styles are paper and slides",
                names.field("style")
            ),
            _ => return None,
        })
    }
}

/// Results of this crate.
pub type Result<T> = std::result::Result<T, Error>;
