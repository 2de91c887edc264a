"""The "done when" script of the Python conventions: examples/scipy_user.py, written as a
numpy/scipy user writes Python, runs unchanged (its own asserts check the numbers) and
saves its fit figure as a PNG."""

import pathlib
import subprocess
import sys

import pytest

pytest.importorskip("joblib")
pytest.importorskip("matplotlib")

SCRIPT = pathlib.Path(__file__).resolve().parents[1] / "examples" / "scipy_user.py"
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def test_the_script_runs_unchanged_and_saves_a_png(tmp_path):
    out = subprocess.run([sys.executable, str(SCRIPT), str(tmp_path)], capture_output=True,
                         text=True, cwd=tmp_path, timeout=120)
    assert out.returncode == 0, out.stdout + out.stderr
    for expect in ("pickled and restored: non-convex-semi-shock", "refused: ", "gamma = 1.0:",
                   "tracked the measured inflow", "gamma = 0.7797"):
        assert expect in out.stdout, out.stdout
    png = (tmp_path / "fit.png").read_bytes()
    assert png.startswith(PNG_SIGNATURE)
    # The IHDR chunk: width and height in pixels, 150 dpi of a (3 * stations) x 5 inch figure.
    width, height = int.from_bytes(png[16:20], "big"), int.from_bytes(png[20:24], "big")
    assert height == 750 and width >= 900, (width, height)
