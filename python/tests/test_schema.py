"""Every command's --json output validates against schema/COMMAND.schema.json (JSON Schema
2020-12, with the maintained `jsonschema` package), and the schemas reject what they must."""

import copy
import json
import os
import pathlib
import shutil
import subprocess

import pytest

jsonschema = pytest.importorskip("jsonschema")

ROOT = pathlib.Path(__file__).resolve().parents[2]
BIN = os.environ.get("SEGFLUX_BIN") or shutil.which("segflux")
pytestmark = pytest.mark.skipif(not BIN, reason="SEGFLUX_BIN not set and segflux not on PATH")

CUBIC = ["--flux", "cubic", "--set", "gamma=0.9"]
CASES = [
    ("analyse", ["analyse", *CUBIC]),
    ("analyse", ["analyse", *CUBIC, "--path", "closed-form"]),
    ("analyse", ["analyse", "--flux", "logarithmic"]),
    ("image", ["image", *CUBIC, "--phi", "0.3"]),
    ("image", ["image", *CUBIC, "--phi", "0.05"]),
    ("homogeneous", ["homogeneous", *CUBIC, "--phi0", "0.5", "--sr", "0.5", "--waves", "--at", "1,0.5"]),
    ("homogeneous", ["homogeneous", *CUBIC, "--set", "gamma=1", "--phi0", "0.9", "--sr", "0.5", "--waves"]),
    ("homogeneous", ["homogeneous", *CUBIC, "--phi0", "0.05", "--sr", "0.5", "--path", "closed-form"]),
    ("graded", ["graded", *CUBIC, "--psi-a", "0.2", "--sr", "0.5", "--waves", "--at", "2,0.3"]),
    ("graded", ["graded", "--flux", "quartic", "--psi-a", "0.9", "--sr", "0.5"]),
    # The pinched regime (points G and H), also at gamma = 1 (F at infinity).
    ("graded", ["graded", *CUBIC, "--psi-a", "0.03", "--sr", "0.5", "--waves", "--at", "2,0.3"]),
    ("graded", ["graded", "--flux", "quartic", "--set", "gamma=1", "--psi-a", "0.2", "--sr", "0.5", "--waves"]),
    ("profile", ["profile", *CUBIC, "--psi-a", "0.2", "--sr", "0.5", "--xi", "1", "--points", "5"]),
    ("profile", ["profile", *CUBIC, "--phi0", "0.5", "--sr", "0.5", "--xi", "1", "--velocity", "bagnold"]),
    ("riemann", ["riemann", *CUBIC, "--left", "0.2", "--right", "0.8", "--sr", "0.5", "--at", "1,0.1"]),
    ("track", ["track", *CUBIC, "--psi-a", "0.5", "--sr", "0.5", "--delta", "0.02", "--xi-end", "3",
               "--at", "1,0.5", "--at", "3,0"]),
    ("track", ["track", "--flux", "two-inflection", "--phi0", "0.4", "--sr", "0.5", "--delta", "0.05",
               "--xi-end", "1"]),
    ("simulate", ["simulate", *CUBIC, "--psi-a", "0.5", "--sr", "0.5", "--cells", "40", "--xi-end", "1"]),
    ("sweep", ["sweep", "--flux", "cubic", "--grid", "gamma=0:1:3", "--grid", "sr=0:1:2", "--phi0", "0.5"]),
    ("simulate", ["simulate", *CUBIC, "--phi0", "0.5", "--sr", "0.5", "--dr", "0.05", "--cells", "40",
                  "--xi-end", "1", "--velocity", "bagnold", "--limiter", "mc"]),
    ("fit", ["fit", *CUBIC, "--free", "gamma,sr", "--observables", str(ROOT / "data/section63_observables.csv"),
             "--psi-a", "0.374"]),
    ("fit", ["fit", *CUBIC, "--free", "sr", "--profiles", str(ROOT / "data/cubic_binned.csv"), "--psi-a", "0.5",
             "--sr", "1", "--compare", "quartic"]),
    ("verify", ["verify", "--grid", "ci"]),
]


def schema(command):
    return json.loads((ROOT / "schema" / f"{command}.schema.json").read_text())


def run(args):
    out = subprocess.run([BIN, *args, "--json"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


def validator(command):
    s = schema(command)
    jsonschema.Draft202012Validator.check_schema(s)
    return jsonschema.Draft202012Validator(s)


@pytest.mark.parametrize("command,args", CASES, ids=[" ".join(a[:1] + a[-4:]) for _, a in CASES])
def test_output_validates(command, args):
    errors = sorted(validator(command).iter_errors(run(args)), key=str)
    assert not errors, "\n".join(f"{list(e.absolute_path)}: {e.message}" for e in errors)


def test_every_schema_is_exercised():
    files = sorted(p.name[: -len(".schema.json")] for p in (ROOT / "schema").glob("*.schema.json"))
    assert files == sorted({c for c, _ in CASES})


def test_schemas_reject_what_they_must():
    v = run(["graded", *CUBIC, "--psi-a", "0.5", "--sr", "0.5"])
    val = validator("graded")
    assert val.is_valid(v)
    for mutate in [
        lambda d: d.pop("phi_f"),
        lambda d: d.__setitem__("structure", d.pop("regime")),
        lambda d: d.__setitem__("regime", "concave"),
        lambda d: d["points"]["B"].__setitem__("xi", "NaN"),
        lambda d: d["points"].pop("C"),
        lambda d: d.__setitem__("flux", "cubic(gamma=0.9)"),
    ]:
        w = copy.deepcopy(v)
        mutate(w)
        assert not val.is_valid(w), w


def test_track_schema_rejects_what_it_must():
    v = run(["track", *CUBIC, "--psi-a", "0.5", "--sr", "0.5", "--delta", "0.05", "--xi-end", "2"])
    val = validator("track")
    assert val.is_valid(v)
    for mutate in [
        lambda d: d.pop("fronts_at_end"),
        lambda d: d["groups"].pop("shock"),
        lambda d: d["groups"].__setitem__("fan", 1),
        lambda d: d.__setitem__("fronts", -1),
        lambda d: d.__setitem__("interactions", 1.5),
        lambda d: d.__setitem__("delta", 0.5),
    ]:
        w = copy.deepcopy(v)
        mutate(w)
        assert not val.is_valid(w), w
