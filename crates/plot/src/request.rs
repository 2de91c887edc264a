//! Requests for a picture, as a front end receives them: what to draw ([`PlotRequest`],
//! [`FigureRequest`]), where and how to write it ([`DrawRequest`]). Both the command line
//! (`segflux plot`, `segflux figure`) and the Python package build these and call `run`,
//! so the choice of output path, format, style and width is made in one place.
//!
//! The rules, as matplotlib's `savefig` takes a file name:
//!
//! - `out` with an extension `.svg`, `.pdf` or `.png` (any case) and no `format`: that one
//!   file, in the format its extension names; another extension is an error
//!   ([`Error::OutExtension`]), since it would otherwise be replaced silently.
//! - `out` with no extension, or with `format` given: one file per format, the extension
//!   replaced by each format's (`q` or `q.svg` with `format = "svg,png"`: `q.svg`, `q.png`).
//! - `out` a directory (an existing one, or a path ending in `/`): the kind's name inside
//!   it (`homogeneous`, `graded`, `flux`), in every format asked for.
//! - `out` = `-`: standard output, which takes one SVG (`format = "svg"`).

use std::path::{Path, PathBuf};

use segflux_generic::{ExprFlux, VelocityProfile};

use crate::draw::Options;
use crate::render::{parse_style, parse_width, save, save_file, Format, Output, DEFAULT_DPI};
use crate::scene::Scene;
use crate::{Error, Result};

/// Lowest and highest PNG resolutions accepted, in dots per inch: below 10 a figure of a
/// column's width is under 35 pixels across; above 2400 a full-width PNG passes 12 000
/// pixels a side (over half a gigabyte of pixels to anti-alias).
pub const DPI_RANGE: (f64, f64) = (10.0, 2400.0);

/// S_r of a solution plot when none is given.
pub const DEFAULT_PLOT_SR: f64 = 0.5;

/// How a picture is written, as given by a front end: the formats, page width, style,
/// title, grid and PNG resolution. [`DrawRequest::output`] checks it and gives the
/// [`Output`] the writers take.
#[derive(Debug, Clone, PartialEq)]
pub struct DrawRequest {
    /// Formats, comma-separated (`svg,pdf,png`); None: the caller's default.
    pub format: Option<String>,
    /// Page width with a unit ([`parse_width`]); None: the figure's default.
    pub width: Option<String>,
    /// Style name ([`parse_style`]): `paper` or `slides`.
    pub style: String,
    /// Draw the figure's title across the top.
    pub title: bool,
    /// Draw grid lines at the ticks.
    pub grid: bool,
    /// PNG resolution in dots per inch, within [`DPI_RANGE`].
    pub dpi: f64,
}

impl Default for DrawRequest {
    /// Every format, the figure's width, the paper style, no title, no grid, 300 dpi.
    fn default() -> Self {
        DrawRequest {
            format: None,
            width: None,
            style: "paper".into(),
            title: false,
            grid: false,
            dpi: DEFAULT_DPI,
        }
    }
}

impl DrawRequest {
    /// The output settings, or a typed error naming the bad field (`format`, `width`,
    /// `style`, `dpi`); without `format`, the formats of `default` (None: every format).
    pub fn output(&self, default: Option<Format>) -> Result<Output> {
        let formats = match (&self.format, default) {
            (Some(list), _) => Format::parse_list(list)?,
            (None, Some(f)) => vec![f],
            (None, None) => Output::default().formats,
        };
        let style = parse_style(&self.style)?;
        let width = self.width.as_deref().map(parse_width).transpose()?;
        if !(self.dpi.is_finite() && self.dpi >= DPI_RANGE.0 && self.dpi <= DPI_RANGE.1) {
            return Err(Error::DpiOutOfRange { dpi: self.dpi });
        }
        Ok(Output {
            formats,
            dpi: self.dpi,
            opts: Options {
                style,
                title: self.title,
                grid: self.grid,
                width,
            },
        })
    }
}

/// What a solution plot draws.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum PlotKind {
    /// The homogeneous inflow solution (section 5); needs `phi0`.
    Homogeneous,
    /// The normally graded inflow solution (section 6); needs `psi_a`.
    Graded,
    /// The flux curve, its key points and the segregation velocities (3.1).
    Flux,
    /// A front-tracked solution from any inflow, drawn by [`TrackedPlot`] (its inflow,
    /// S_r and delta are the track's).
    Track,
}

impl PlotKind {
    /// The kind's name: `homogeneous`, `graded` or `flux` (the file name inside a
    /// directory).
    pub fn name(self) -> &'static str {
        match self {
            PlotKind::Homogeneous => "homogeneous",
            PlotKind::Graded => "graded",
            PlotKind::Flux => "flux",
            PlotKind::Track => "track",
        }
    }
}

/// Where a picture went.
#[derive(Debug, Clone, PartialEq)]
pub enum Written {
    /// The files written, in the order of the formats.
    Files(Vec<PathBuf>),
    /// The SVG text, for standard output (`out` = `-`).
    Stdout(String),
}

/// A picture of a flux or of one of its exact solutions, to be written to `out`
/// (the rules are in the [module documentation](self)).
#[derive(Debug, Clone)]
pub struct PlotRequest {
    /// What to draw.
    pub kind: PlotKind,
    /// Inflow concentration (homogeneous only).
    pub phi0: Option<f64>,
    /// Height of the initial interface (graded only).
    pub psi_a: Option<f64>,
    /// Segregation number; None: [`DEFAULT_PLOT_SR`] (not for a flux plot).
    pub sr: Option<f64>,
    /// Draw in physical (x, z) through this profile; None: mapped (xi, psi) (not for a
    /// flux plot).
    pub velocity: Option<VelocityProfile>,
    /// The output path, a directory, or `-` for standard output.
    pub out: String,
    /// How to write it.
    pub draw: DrawRequest,
}

impl PlotRequest {
    /// A request for `kind` to `out` with nothing else set.
    pub fn new(kind: PlotKind, out: impl Into<String>) -> Self {
        PlotRequest {
            kind,
            phi0: None,
            psi_a: None,
            sr: None,
            velocity: None,
            out: out.into(),
            draw: DrawRequest::default(),
        }
    }

    /// S_r as given, or [`DEFAULT_PLOT_SR`].
    pub fn sr(&self) -> f64 {
        self.sr.unwrap_or(DEFAULT_PLOT_SR)
    }

    /// Refuse the fields this kind of plot would ignore, naming the first
    /// (`Error::IgnoredArgument` of segflux-generic).
    pub fn check_fields(&self) -> Result<()> {
        let (kind, unused): (&str, &[(&str, bool)]) = match self.kind {
            PlotKind::Homogeneous => ("homogeneous", &[("psi_a", self.psi_a.is_some())]),
            PlotKind::Graded => ("graded", &[("phi0", self.phi0.is_some())]),
            PlotKind::Flux => (
                "flux",
                &[
                    ("phi0", self.phi0.is_some()),
                    ("psi_a", self.psi_a.is_some()),
                    ("sr", self.sr.is_some()),
                    ("velocity", self.velocity.is_some()),
                ],
            ),
            PlotKind::Track => (
                "track",
                &[
                    ("phi0", self.phi0.is_some()),
                    ("psi_a", self.psi_a.is_some()),
                    ("sr", self.sr.is_some()),
                ],
            ),
        };
        match unused.iter().find(|(_, given)| *given) {
            Some((field, _)) => Err(segflux_generic::Error::IgnoredArgument {
                field: (*field).into(),
                reason: format!("a {kind} plot does not use it"),
            }
            .into()),
            None => Ok(()),
        }
    }

    /// The inflow value the kind needs: `phi0` (homogeneous) or `psi_a` (graded); an error
    /// naming it when it is missing, None for a flux or track plot.
    pub fn inflow_value(&self) -> Result<Option<f64>> {
        match self.kind {
            PlotKind::Homogeneous => self.phi0.map(Some).ok_or(Error::Missing {
                field: "phi0",
                kind: "homogeneous",
                meaning: "the inflow concentration",
            }),
            PlotKind::Graded => self.psi_a.map(Some).ok_or(Error::Missing {
                field: "psi_a",
                kind: "graded",
                meaning: "the height of the initial interface",
            }),
            PlotKind::Flux | PlotKind::Track => Ok(None),
        }
    }

    /// The output settings: the format of `out`'s extension when `format` is not given
    /// (see the [module documentation](self)), checked against standard output.
    pub fn output(&self) -> Result<Output> {
        let draw = self.draw.output(self.named_format()?)?;
        if self.out == "-" && draw.formats != [Format::Svg] {
            return Err(Error::StdoutNotSvg);
        }
        Ok(draw)
    }

    /// The scene of the exact construction (or of the flux itself); a track plot has
    /// none (its scene is [`TrackedPlot::scene`]).
    pub fn exact_scene(&self, flux: &ExprFlux, out: &Output) -> Result<Scene> {
        let v = self.velocity.as_ref();
        match (self.kind, self.inflow_value()?) {
            (PlotKind::Homogeneous, Some(phi0)) => {
                crate::plots::homogeneous_scene(flux, phi0, self.sr(), v, &out.opts)
            }
            (PlotKind::Graded, Some(psi_a)) => {
                crate::plots::graded_scene(flux, psi_a, self.sr(), v, &out.opts)
            }
            (PlotKind::Flux, _) => crate::plots::flux_scene(flux, &out.opts),
            _ => Err(Error::Invalid(
                "a track plot is drawn from its tracked solution (TrackedPlot), not from the \
                 exact construction"
                    .into(),
            )),
        }
    }

    /// Write `scene` (made with `out`, from [`PlotRequest::output`]) where `out` says.
    pub fn write(&self, scene: &Scene, out: &Output) -> Result<Written> {
        if self.out == "-" {
            let bytes = crate::render(scene, Format::Svg, out)?;
            return String::from_utf8(bytes)
                .map(Written::Stdout)
                .map_err(|e| Error::Draw(e.to_string()));
        }
        if self.named_format()?.is_some() {
            // The file as named, in the format of its extension.
            return Ok(Written::Files(vec![save_file(
                scene,
                Path::new(&self.out),
                out,
            )?]));
        }
        Ok(Written::Files(save(scene, &self.stem(), out)?))
    }

    /// Check, draw the exact construction (or the flux) and write it.
    pub fn run(&self, flux: &ExprFlux) -> Result<Written> {
        self.check_fields()?;
        let out = self.output()?;
        let scene = self.exact_scene(flux, &out)?;
        self.write(&scene, &out)
    }

    /// The format `out` names by its extension when `format` is not given; None for no
    /// extension, a directory or standard output (then every format, or those of
    /// `format`); another extension is an error.
    fn named_format(&self) -> Result<Option<Format>> {
        let path = Path::new(&self.out);
        if self.draw.format.is_some()
            || self.out == "-"
            || is_dir(&self.out)
            || path.extension().is_none()
        {
            return Ok(None);
        }
        Format::from_path(path)
            .map(Some)
            .map_err(|_| Error::OutExtension {
                path: self.out.clone(),
            })
    }

    /// The path of the files without their extension: `out` with a known extension
    /// removed, or the kind's name inside `out` when it is a directory.
    fn stem(&self) -> PathBuf {
        let path = Path::new(&self.out);
        if is_dir(&self.out) {
            return path.join(self.kind.name());
        }
        match Format::from_path(path) {
            Ok(_) => path.with_extension(""),
            Err(_) => path.to_path_buf(),
        }
    }
}

/// `out` names a directory: an existing one, or a path ending in `/`.
fn is_dir(out: &str) -> bool {
    out.ends_with('/') || out.ends_with(std::path::MAIN_SEPARATOR) || Path::new(out).is_dir()
}

/// A front-tracked solution drawn as `plot graded|homogeneous --engine track` draws it:
/// [`TrackedPlot::scene`] refuses a drawing over [`crate::tracked::MAX_PLOT_WORK`] and titles
/// the picture by the inflow, S_r and delta.
#[derive(Debug, Clone, Copy)]
pub struct TrackedPlot<'a> {
    /// The tracked solution.
    pub sol: &'a segflux_track::TrackSolution,
    /// The name of the flux F_delta interpolates.
    pub flux_name: &'a str,
    /// The inflow it was tracked from.
    pub inflow: &'a segflux_generic::Inflow,
    /// The segregation number it was tracked with.
    pub sr: f64,
    /// The node spacing of F_delta.
    pub delta: f64,
    /// Downstream end of the picture.
    pub xi_max: f64,
    /// Draw in physical (x, z) through this profile; None: mapped (xi, psi).
    pub velocity: Option<&'a VelocityProfile>,
}

impl TrackedPlot<'_> {
    /// The scene, or [`Error::TooMuchWork`] (with the delta that would fit) when drawing
    /// every front would pass [`crate::tracked::MAX_PLOT_WORK`].
    pub fn scene(&self, opts: &Options) -> Result<Scene> {
        use crate::tracked::MAX_PLOT_WORK;
        let work = crate::tracked::sweep_work(self.sol, self.xi_max);
        if work > MAX_PLOT_WORK {
            // The work grows about as 1/delta^2: the delta that would bring it under the
            // cap, with a margin of 10 % for that "about", rounded up to two digits.
            let x = 1.1 * self.delta * (work as f64 / MAX_PLOT_WORK as f64).sqrt();
            let unit = 10f64.powf(x.log10().floor() - 1.0);
            return Err(Error::TooMuchWork {
                work,
                fronts: self.sol.fronts.len(),
                events: self.sol.events.len(),
                suggest_delta: (x / unit).ceil() * unit,
            });
        }
        Ok(crate::tracked::scene(
            self.sol,
            &self.title(),
            self.xi_max,
            self.velocity,
            opts,
        ))
    }

    /// The title: the inflow, S_r, delta (as 1/N when it is one) and the space.
    pub fn title(&self) -> String {
        let name = self.flux_name;
        let what = match self.inflow {
            segflux_generic::Inflow::Homogeneous { phi0 } => {
                format!("Homogeneous inflow, {name}, $φ_0 = {phi0}$")
            }
            segflux_generic::Inflow::Graded { psi_a } => {
                format!("Normally graded inflow, {name}, $ψ_A = {psi_a}$")
            }
            segflux_generic::Inflow::Layers(_) => format!("Layered inflow, {name}"),
            segflux_generic::Inflow::Formula(f) => format!("Inflow $φ = {f}$, {name}"),
            _ => format!("Tabulated inflow, {name}"),
        };
        // delta as 1/N when it is one (1/1024 reads better than 0.0009765625).
        let d = self.delta;
        let n = (1.0 / d).round();
        let delta = if n > 1.0 && (1.0 / n - d).abs() <= 4.0 * f64::EPSILON * d {
            format!("1/{n}")
        } else {
            format!("{d}")
        };
        format!(
            "{what}, $S_r = {}$, front tracking $δ = {delta}${}",
            self.sr,
            self.velocity.map_or(String::new(), |v| format!(
                ", physical space ({} velocity)",
                v.name()
            ))
        )
    }
}

/// One of the paper's figures, written as `figure_NN.<ext>` into `dir` in each format of
/// `draw` (every format when it names none).
#[derive(Debug, Clone, PartialEq)]
pub struct FigureRequest {
    /// The paper's figure number (see [`crate::FIGURES`]).
    pub number: u32,
    /// The directory written into (made if missing).
    pub dir: PathBuf,
    /// How to write it.
    pub draw: DrawRequest,
}

impl FigureRequest {
    /// Check, draw and write the figure; the paths written, in the order of the formats.
    pub fn run(&self) -> Result<Vec<PathBuf>> {
        let out = self.draw.output(None)?;
        crate::figure(self.number, &self.dir, &out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use segflux_generic::error::OwnNames;

    fn req(out: &str, format: Option<&str>) -> PlotRequest {
        let mut r = PlotRequest::new(PlotKind::Graded, out);
        r.draw.format = format.map(str::to_string);
        r
    }

    #[test]
    fn the_extension_names_the_format_unless_format_is_given() {
        let one = req("a/q.PNG", None);
        assert_eq!(one.named_format().unwrap(), Some(Format::Png));
        assert_eq!(one.output().unwrap().formats, [Format::Png]);
        let listed = req("a/q.png", Some("svg,pdf"));
        assert_eq!(listed.named_format().unwrap(), None);
        assert_eq!(listed.output().unwrap().formats, [Format::Svg, Format::Pdf]);
        assert_eq!(listed.stem(), Path::new("a/q"));
        let bare = req("a/q", None);
        assert_eq!(bare.output().unwrap().formats, Output::default().formats);
        assert_eq!(bare.stem(), Path::new("a/q"));
        assert_eq!(req("a/", None).stem(), Path::new("a/graded"));
        let e = req("q.jpg", None).output().unwrap_err();
        assert!(matches!(e, Error::OutExtension { .. }), "{e}");
        assert!(e.to_string().ends_with("or give format"), "{e}");
    }

    #[test]
    fn standard_output_takes_svg_alone() {
        assert!(matches!(req("-", None).output(), Err(Error::StdoutNotSvg)));
        assert_eq!(
            req("-", Some("svg")).output().unwrap().formats,
            [Format::Svg]
        );
    }

    #[test]
    fn bad_draw_fields_are_named() {
        let bad = |f: fn(&mut DrawRequest)| {
            let mut d = DrawRequest::default();
            f(&mut d);
            d.output(None).unwrap_err().message_with(&OwnNames)
        };
        assert!(bad(|d| d.dpi = 5.0).starts_with("dpi 5 is outside 10 to 2400"));
        assert!(bad(|d| d.dpi = f64::NAN).starts_with("dpi NaN"));
        assert!(bad(|d| d.style = "poster".into()).contains("unknown style `poster`"));
        assert!(bad(|d| d.width = Some("13".into())).starts_with("width `13`"));
        assert!(bad(|d| d.format = Some("svg,jpg".into())).contains("unknown format `jpg`"));
    }

    #[test]
    fn each_kind_refuses_what_it_does_not_use_and_needs_its_value() {
        let mut h = PlotRequest::new(PlotKind::Homogeneous, "x.svg");
        assert!(matches!(
            h.inflow_value(),
            Err(Error::Missing { field: "phi0", .. })
        ));
        h.psi_a = Some(0.5);
        let e = h.check_fields().unwrap_err().to_string();
        assert!(e.contains("`psi_a` has no effect here"), "{e}");
        let mut f = PlotRequest::new(PlotKind::Flux, "x.svg");
        assert_eq!(f.inflow_value().unwrap(), None);
        f.sr = Some(1.0);
        assert!(f.check_fields().unwrap_err().to_string().contains("`sr`"));
    }
}
