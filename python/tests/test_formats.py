"""Files the command line writes for array tools: `field --format npy` is read by NumPy as the
CSV's numbers with the grid's shape."""

import os
import subprocess

import numpy as np
import pytest

BIN = os.environ.get("SEGFLUX_BIN")


@pytest.mark.skipif(not BIN, reason="SEGFLUX_BIN (the segflux CLI) is not set")
@pytest.mark.parametrize("extra", [[], ["--velocity", "exponential:2"]])
def test_field_npy_loads_as_the_csv(tmp_path, extra):
    args = [BIN, "field", "--flux", "cubic", "--psi-a", "0.3", "--sr", "1",
            "--nx", "6", "--nz", "7", *extra]
    csv = subprocess.run([*args, "--out", "-"], check=True, capture_output=True, text=True).stdout
    rows = np.loadtxt(csv.splitlines()[1:], delimiter=",")
    out = tmp_path / "f.npy"
    subprocess.run([*args, "--out", str(out), "--format", "npy"], check=True, capture_output=True)
    a = np.load(out)
    assert a.dtype == np.float64 and a.shape == (6, 7, rows.shape[1])
    assert np.array_equal(a.reshape(-1, rows.shape[1]), rows)
    # phi on the grid, xi along axis 0 and depth along axis 1.
    assert np.all(a[:, :, 0] == a[:, :1, 0]) and np.all((a[..., -1] >= 0) & (a[..., -1] <= 1))
