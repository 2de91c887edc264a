//! `Solution.plot`, `Flux.plot` and `segflux.figure`: the pictures of `segflux plot` and
//! `segflux figure`, through the same requests of segflux-plot
//! (`PlotRequest`, `FigureRequest`, `DrawRequest`).

use std::path::PathBuf;

use pyo3::prelude::*;

use segflux_plot::{DrawRequest, FigureRequest, PlotKind, PlotRequest, TrackedPlot, Written};

use crate::errors::Class;
use crate::track::NativeTrack;
use crate::velocity::NativeVelocity;
use crate::{to_py, NativeFlux};

/// A segflux-plot error as the exception of its class.
pub(crate) fn plot_to_py(e: segflux_plot::Error) -> PyErr {
    use segflux_plot::Error as E;
    let msg = e.to_string();
    match e {
        E::Model(g) => to_py(g),
        E::Draw(_) => Class::Numerical.err(msg),
        E::Io { .. } => Class::Data.err(msg),
        E::UnknownFigure(_)
        | E::Invalid(_)
        | E::UnknownFormat { .. }
        | E::UnknownExtension { .. }
        | E::NoFormat
        | E::BadWidth { .. }
        | E::WidthOutOfRange { .. }
        | E::UnknownStyle { .. }
        | E::DpiOutOfRange { .. }
        | E::Missing { .. }
        | E::TooMuchWork { .. }
        | E::StdoutNotSvg
        | E::OutExtension { .. } => Class::Parameter.err(msg),
        // Forced by #[non_exhaustive]; test_plot.py fails on any variant not above.
        _ => Class::Segflux.err(msg),
    }
}

/// The drawing keywords as plain values: (format, width, style, title, grid, dpi), the
/// fields of `DrawRequest`.
type DrawState = (Option<String>, Option<String>, String, bool, bool, f64);

/// The request of the drawing keywords.
fn draw((format, width, style, title, grid, dpi): DrawState) -> DrawRequest {
    DrawRequest {
        format,
        width,
        style,
        title,
        grid,
        dpi,
    }
}

/// Refuse `-` (standard output): a Python call writes files.
fn file_target(out: &str) -> PyResult<()> {
    if out == "-" {
        return Err(Class::Parameter.err(
            "path `-` (standard output) is the command line's: give a file name or a \
             directory",
        ));
    }
    Ok(())
}

/// The paths of what was written.
fn files(w: Written) -> PyResult<Vec<String>> {
    match w {
        Written::Files(p) => Ok(paths(p)),
        Written::Stdout(_) => Err(Class::Segflux.err("standard output is not a file")),
    }
}

fn paths(p: Vec<PathBuf>) -> Vec<String> {
    p.into_iter().map(|p| p.display().to_string()).collect()
}

/// Draw a flux (`kind` = `flux`) or one of its exact solutions (`homogeneous` with
/// `phi0`, `graded` with `psi_a`) to `out`, as `segflux plot KIND` does; the paths written.
#[pyfunction]
#[pyo3(signature = (flux, kind, out, draw_state, phi0=None, psi_a=None, sr=None,
    velocity=None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn plot(
    py: Python<'_>,
    flux: PyRef<'_, NativeFlux>,
    kind: &str,
    out: String,
    draw_state: DrawState,
    phi0: Option<f64>,
    psi_a: Option<f64>,
    sr: Option<f64>,
    velocity: Option<PyRef<'_, NativeVelocity>>,
) -> PyResult<Vec<String>> {
    let kind = match kind {
        "homogeneous" => PlotKind::Homogeneous,
        "graded" => PlotKind::Graded,
        "flux" => PlotKind::Flux,
        other => {
            return Err(Class::Parameter.err(format!(
                "unknown plot kind `{other}`: the kinds are homogeneous, graded and flux"
            )))
        }
    };
    file_target(&out)?;
    let request = PlotRequest {
        kind,
        phi0,
        psi_a,
        sr,
        velocity: velocity.map(|v| v.v.clone()),
        out,
        draw: draw(draw_state),
    };
    let f = &flux.flux;
    files(py.detach(|| request.run(f)).map_err(plot_to_py)?)
}

/// Draw a front-tracked solution of `flux` over the whole track (to its xi_end), as
/// `segflux plot graded|homogeneous --engine track` does; the paths written.
#[pyfunction]
#[pyo3(signature = (track, flux, out, xi_end, draw_state, velocity=None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn plot_track(
    py: Python<'_>,
    track: PyRef<'_, NativeTrack>,
    flux: PyRef<'_, NativeFlux>,
    out: String,
    xi_end: f64,
    draw_state: DrawState,
    velocity: Option<PyRef<'_, NativeVelocity>>,
) -> PyResult<Vec<String>> {
    if out == "-" {
        return Err(Class::Parameter.err(
            "path `-` (standard output) is the command line's: give a file name or a \
             directory",
        ));
    }
    let velocity = velocity.map(|v| v.v.clone());
    let request = PlotRequest {
        velocity: velocity.clone(),
        draw: draw(draw_state),
        ..PlotRequest::new(PlotKind::Track, out)
    };
    let name = segflux_generic::Flux::name(&flux.flux);
    let t = &*track;
    let run = || {
        request.check_fields()?;
        let output = request.output()?;
        let scene = TrackedPlot {
            sol: &t.sol,
            flux_name: &name,
            inflow: &t.inflow,
            sr: t.sr,
            delta: t.delta,
            xi_max: xi_end,
            velocity: velocity.as_ref(),
        }
        .scene(&output.opts)?;
        request.write(&scene, &output)
    };
    files(py.detach(run).map_err(plot_to_py)?)
}

/// Draw figure `number` of the paper into `dir`, as `segflux figure` does; the paths
/// written.
#[pyfunction]
#[pyo3(signature = (number, dir, draw_state))]
pub(crate) fn figure(
    py: Python<'_>,
    number: u32,
    dir: String,
    draw_state: DrawState,
) -> PyResult<Vec<String>> {
    let request = FigureRequest {
        number,
        dir: PathBuf::from(dir),
        draw: draw(draw_state),
    };
    py.detach(|| request.run()).map(paths).map_err(plot_to_py)
}

/// One value of every variant of segflux-plot's error, converted: (variant, exception),
/// for `test_plot.py`, which checks each class and that no variant is missing here.
#[pyfunction]
#[pyo3(name = "_plot_error_cases")]
pub(crate) fn plot_error_cases(py: Python<'_>) -> Vec<(String, Py<PyAny>)> {
    use segflux_plot::Error as E;
    let s = || "x".to_string();
    let cases = vec![
        E::Model(segflux_generic::Error::NotPositiveFinite {
            name: s(),
            value: 0.0,
        }),
        E::Draw(s()),
        E::Io {
            path: s(),
            message: s(),
        },
        E::UnknownFigure(1),
        E::Invalid(s()),
        E::UnknownFormat {
            format: s(),
            list: s(),
        },
        E::UnknownExtension { path: s() },
        E::NoFormat,
        E::BadWidth { text: s() },
        E::WidthOutOfRange { text: s() },
        E::UnknownStyle { style: s() },
        E::DpiOutOfRange { dpi: 1.0 },
        E::Missing {
            field: "phi0",
            kind: "homogeneous",
            meaning: "the inflow concentration",
        },
        E::TooMuchWork {
            work: 2,
            fronts: 1,
            events: 1,
            suggest_delta: 0.1,
        },
        E::StdoutNotSvg,
        E::OutExtension { path: s() },
    ];
    cases
        .into_iter()
        .map(|e| {
            let name = format!("{e:?}")
                .split(|c: char| !c.is_alphanumeric() && c != '_')
                .next()
                .unwrap_or_default()
                .to_string();
            (name, plot_to_py(e).into_value(py).into_any())
        })
        .collect()
}
