//! segflux-plot: the figures of Gajjar & Gray (2014) and the same pictures for any flux,
//! drawn from `Solution` and `Flux` data only (no physics here), as SVG and PNG.
//!
//! A figure is first built as a [`Scene`] (plain data: panels, items, legend, colour
//! bar), then rendered by [`render`] with plotters: SVG always, PNG with the bundled
//! DejaVu Sans font (no system font libraries). In the SVG every wave of a solution is a
//! group `<g class="segflux-wave" data-wave="AF" data-kind="shock">`, so a figure's waves
//! can be found and counted by tools.
//!
//! Conventions of the paper's figures 7, 10 and 13: shocks solid thick, semi-shocks
//! dash-dot thick, fan edges dashed thick, characteristics thin; the concentration phi
//! is a filled contour in 20 bands with a colour bar.
#![warn(missing_docs)]
#![deny(clippy::float_cmp)]

pub mod figures;
pub mod maps;
pub mod panels;
pub mod plots;
pub mod render;
pub mod scene;

pub use figures::{figure, figure_scene, FIGURES};
pub use plots::{plot_flux, plot_graded, plot_homogeneous};
pub use render::{render_svg, save};
pub use scene::Scene;

/// Everything that can go wrong while drawing.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The model could not be solved or evaluated.
    #[error(transparent)]
    Model(#[from] segflux_generic::Error),
    /// plotters failed.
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
    #[error("no figure {0}: the figures are 3, 4, 5, 6, 7, 8, 9, 10, 11 and 13")]
    UnknownFigure(u32),
    /// A request that cannot be drawn (e.g. a parameter missing from a family).
    #[error("{0}")]
    Invalid(String),
}

/// Results of this crate.
pub type Result<T> = std::result::Result<T, Error>;
