"""Solution.plot, Flux.plot and segflux.figure against `segflux plot` and `segflux figure`.

Both front ends build the same request of segflux-plot (PlotRequest, FigureRequest), so the
SVG each writes for the same arguments is the same file, byte for byte.
"""

import os
import re
import shutil
import struct
import subprocess
from pathlib import Path

import pytest

import segflux
from segflux import _native

BIN = os.environ.get("SEGFLUX_BIN") or shutil.which("segflux")
needs_cli = pytest.mark.skipif(not BIN, reason="SEGFLUX_BIN not set and segflux not on PATH")
ROOT = Path(__file__).resolve().parents[2]

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def cli(*args):
    subprocess.run([BIN, *args], check=True, capture_output=True, text=True)


def png_dpi(path):
    """The resolution the pHYs chunk records, dots per inch (x, y)."""
    data = Path(path).read_bytes()
    assert data[:8] == PNG_SIGNATURE
    i = 8
    while i < len(data):
        (n,) = struct.unpack(">I", data[i:i + 4])
        kind = data[i + 4:i + 8]
        if kind == b"pHYs":
            x, y, unit = struct.unpack(">IIB", data[i + 8:i + 17])
            assert unit == 1, "pHYs unit is not the metre"
            return x * 0.0254, y * 0.0254
        i += 12 + n
    raise AssertionError("no pHYs chunk")


# (CLI arguments after `plot`, the Python call): mapped, physical, pinched, flux, slides.
CASES = {
    "graded-mapped": (
        ["graded", "--flux", "cubic", "--set", "gamma=0.9", "--psi-a", "0.5", "--sr", "0.5"],
        lambda out: segflux.Flux.family("cubic", gamma=0.9).graded(0.5, 0.5).plot(out),
    ),
    "graded-physical": (
        ["graded", "--flux", "quartic", "--psi-a", "0.5", "--sr", "0.5",
         "--velocity", "bagnold"],
        lambda out: segflux.Flux.family("quartic").graded(0.5, 0.5).plot(
            out, velocity="bagnold"),
    ),
    "physical-solution": (
        ["graded", "--flux", "quartic", "--psi-a", "0.5", "--sr", "0.5",
         "--velocity", "exponential:3.3"],
        lambda out: segflux.Flux.family("quartic").graded(0.5, 0.5).to_physical(
            "exponential:3.3").plot(out),
    ),
    "graded-pinched": (
        ["graded", "--flux", "cubic", "--set", "gamma=0.9", "--psi-a", "0.03", "--sr", "0.5"],
        lambda out: segflux.Flux.family("cubic", gamma=0.9).graded(0.03, 0.5).plot(out),
    ),
    "homogeneous-slides": (
        ["homogeneous", "--flux", "cubic", "--set", "gamma=0.9", "--phi0", "0.5", "--sr",
         "0.5", "--style", "slides", "--width", "16cm", "--title", "--grid"],
        lambda out: segflux.Flux.family("cubic", gamma=0.9).homogeneous(0.5, 0.5).plot(
            out, style="slides", width="16cm", title=True, grid=True),
    ),
    "track-graded": (
        ["graded", "--flux", "cubic", "--set", "gamma=0.9", "--psi-a", "0.5", "--sr", "0.5",
         "--engine", "track", "--delta", "0.015625", "--xi-max", "3", "--title"],
        lambda out: segflux.Flux.family("cubic", gamma=0.9).track(
            sr=0.5, delta=1 / 64, xi_end=3, psi_a=0.5).plot(out, title=True),
    ),
    "track-homogeneous-physical": (
        ["homogeneous", "--flux", "cubic", "--set", "gamma=0.9", "--phi0", "0.4", "--sr", "1",
         "--engine", "track", "--delta", "0.02", "--xi-max", "2", "--velocity", "bagnold"],
        lambda out: segflux.Flux.family("cubic", gamma=0.9).track(
            sr=1, delta=0.02, xi_end=2, phi0=0.4).to_physical("bagnold").plot(out),
    ),
    "flux": (
        ["flux", "--flux", "two-inflection"],
        lambda out: segflux.Flux.family("two-inflection").plot(out),
    ),
}


@needs_cli
@pytest.mark.parametrize("case", sorted(CASES))
def test_plot_svg_is_the_cli_svg_byte_for_byte(case, tmp_path):
    args, draw = CASES[case]
    cli("plot", *args, "--out", str(tmp_path / "cli.svg"))
    written = draw(tmp_path / "py.svg")
    assert written == [tmp_path / "py.svg"]
    cli_svg = (tmp_path / "cli.svg").read_bytes()
    assert cli_svg.startswith(b"<?xml") or cli_svg.startswith(b"<svg")
    assert (tmp_path / "py.svg").read_bytes() == cli_svg


@needs_cli
def test_figure_svg_is_the_cli_svg_byte_for_byte(tmp_path):
    cli("figure", "6", "--out", str(tmp_path / "cli"), "--format", "svg", "--width", "12cm")
    paths = segflux.figure(6, tmp_path / "py", formats=["svg"], width="12cm")
    assert paths == [tmp_path / "py" / "figure_06.svg"]
    assert paths[0].read_bytes() == (tmp_path / "cli" / "figure_06.svg").read_bytes()


def test_png_has_the_signature_and_the_dpi_asked_for(tmp_path):
    sol = segflux.Flux.family("cubic", gamma=0.9).homogeneous(0.5, 0.5)
    (png,) = sol.plot(tmp_path / "h.png", dpi=150)
    assert png.read_bytes()[:8] == PNG_SIGNATURE
    x, y = png_dpi(png)
    assert abs(x - 150) < 0.02 and abs(y - 150) < 0.02, (x, y)
    # The default resolution, in a figure written with SVG.
    paths = segflux.figure(6, tmp_path, formats=("svg", "png"))
    assert [p.suffix for p in paths] == [".svg", ".png"]
    x, _ = png_dpi(paths[1])
    assert abs(x - 300) < 0.02


def test_formats_follow_the_path_as_the_cli_does(tmp_path):
    flux = segflux.Flux.family("cubic", gamma=0.9)
    assert flux.plot(tmp_path / "a.PDF") == [tmp_path / "a.PDF"]
    assert (tmp_path / "a.PDF").read_bytes().startswith(b"%PDF")
    assert flux.plot(tmp_path / "b.png", format="svg") == [tmp_path / "b.svg"]
    assert flux.plot(tmp_path / "c", format=("png", "svg")) == [
        tmp_path / "c.png", tmp_path / "c.svg"]
    assert [p.name for p in flux.plot(tmp_path / "d")] == ["d.svg", "d.pdf", "d.png"]
    sol = flux.graded(0.5, 0.5)
    assert sol.plot(str(tmp_path / "sub") + "/", format="svg") == [
        tmp_path / "sub" / "graded.svg"]


BAD = [
    (lambda f, d: f.plot(d / "x.jpg"), r"cannot tell the format of `.*x\.jpg`.*or give format"),
    (lambda f, d: f.plot(d / "x.svg", style="poster"),
     r"unknown style `poster`: the styles are paper and slides"),
    (lambda f, d: f.plot(d / "x.svg", width="13"), r"width `13`: give a number with a unit"),
    (lambda f, d: f.plot(d / "x.svg", width="2cm"), r"width `2cm` is outside 4 to 60 cm"),
    (lambda f, d: f.plot(d / "x", format="svg,jpg"), r"unknown format `jpg`"),
    (lambda f, d: f.plot(d / "x", format=[]), r"format needs at least one of svg, pdf, png"),
    (lambda f, d: f.plot(d / "x.png", dpi=5), r"dpi 5 is outside 10 to 2400"),
    (lambda f, d: f.plot(d / "x.png", dpi="high"), r"dpi = 'high' is not a number"),
    (lambda f, d: f.plot("-"), r"standard output"),
    (lambda f, d: f.graded(0.5, 0.5).plot(d / "x.svg", velocity="exponential:0"),
     r"velocity"),
    (lambda f, d: f.track(sr=0.5, delta=3e-5, xi_end=7, psi_a=0.5).plot(d / "t.svg"),
     r"more than its cap of 100000000: use a larger delta \(about .* or more\) or a "
     r"smaller xi_max"),
    (lambda f, d: segflux.figure(2, d), r"no figure 2: the figures are 3 to 13"),
    (lambda f, d: segflux.figure(-1, d), r"figure number -1"),
    (lambda f, d: segflux.figure(10, d, formats="gif"), r"unknown format `gif`"),
]


@pytest.mark.parametrize("i", range(len(BAD)))
def test_bad_arguments_raise_parameter_errors_naming_them(i, tmp_path):
    call, message = BAD[i]
    flux = segflux.Flux.family("cubic", gamma=0.9)
    with pytest.raises(segflux.ParameterError, match=message) as e:
        call(flux, tmp_path)
    assert isinstance(e.value, ValueError)
    assert "--" not in str(e.value), "a Python message names a CLI flag"
    assert list(tmp_path.iterdir()) == [], "nothing is written on an error"


def test_an_unwritable_path_is_a_data_error(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(segflux.DataError, match="cannot write"):
        segflux.Flux.family("cubic").plot(blocker / "x.svg")


def test_the_error_mapping_covers_every_variant():
    text = (ROOT / "crates" / "plot" / "src" / "lib.rs").read_text()
    m = re.search(r"^pub enum Error \{\n(.*?)^\}", text, re.S | re.M)
    in_source = sorted(re.findall(r"^    ([A-Z]\w*)\b", m.group(1), re.M))
    cases = dict(_native._plot_error_cases())
    assert sorted(cases) == in_source
    runtime = {"Draw": segflux.NumericalError, "Io": segflux.DataError,
               "Model": segflux.ParameterError}
    for variant, exc in cases.items():
        assert type(exc) is runtime.get(variant, segflux.ParameterError), variant
