"""The documentation of the Python API: numpydoc docstrings on every public name, the same
in the type stub as at run time (``help()``), and examples that run."""

import ast
import doctest
import inspect
import pathlib
import pydoc
import re

import pytest

import segflux

STUB = pathlib.Path(segflux.__file__).with_suffix(".pyi")


def section(doc, name):
    """Whether a numpydoc docstring has the section `name` (a title underlined by dashes)."""
    return re.search(rf"^{name}\n-{{{len(name)}}}$", doc, re.M) is not None


def public_members(cls):
    """The public methods and properties a class defines (its own, not inherited ones)."""
    return {n: v for n, v in vars(cls).items() if not n.startswith("_")}


def runtime_names():
    """Every public name of the package: module names and Class.member names, with the
    object (properties and static methods unwrapped to what carries the docstring)."""
    out = {}
    for name in segflux.__all__:
        obj = getattr(segflux, name)
        out[name] = obj
        if inspect.isclass(obj) and obj.__module__ == "segflux":
            for m, v in public_members(obj).items():
                out[f"{name}.{m}"] = v.__func__ if isinstance(v, staticmethod) else v
    return out


def stub_names():
    """The same from the stub: name -> docstring (None where it has none)."""
    tree = ast.parse(STUB.read_text())
    out = {}
    for node in tree.body:
        if isinstance(node, (ast.ClassDef, ast.FunctionDef)):
            out[node.name] = ast.get_docstring(node)
            if isinstance(node, ast.ClassDef):
                for m in node.body:
                    if isinstance(m, ast.FunctionDef) and not m.name.startswith("_"):
                        out[f"{node.name}.{m.name}"] = ast.get_docstring(m)
    return out, ast.get_docstring(tree)


def test_every_public_callable_has_a_numpydoc_docstring():
    names = runtime_names()
    assert len(names) > 60
    for qual, obj in names.items():
        doc = inspect.getdoc(obj)
        assert doc and len(doc) >= 10, f"{qual} has no docstring"
        assert "\n" not in doc.split("\n\n")[0], f"{qual}: the summary is not one line"
        if isinstance(obj, property):
            continue  # a property is described by its summary line
        if inspect.isclass(obj):
            if not issubclass(obj, BaseException) or obj is segflux.SegfluxError:
                assert section(doc, "Attributes") or section(doc, "Examples"), qual
            continue
        assert callable(obj), qual
        assert section(doc, "Parameters") or section(doc, "Returns"), \
            f"{qual}: no Parameters or Returns section"
        assert section(doc, "Examples"), f"{qual}: no Examples section"
        params = [p for p in inspect.signature(obj).parameters if p not in ("self",)]
        if params:
            assert section(doc, "Parameters"), f"{qual}: no Parameters section"
            for p in params:
                assert re.search(rf"^(\*\*)?{p}\b|, {p}\b.* :", doc, re.M), \
                    f"{qual}: parameter {p} is not documented"


def test_the_stub_has_the_runtime_docstrings():
    names = runtime_names()
    stub, module_doc = stub_names()
    assert module_doc == inspect.cleandoc(segflux.__doc__)
    assert set(stub) == set(names), (
        f"only at run time: {sorted(set(names) - set(stub))}; "
        f"only in the stub: {sorted(set(stub) - set(names))}")
    for qual, obj in names.items():
        assert stub[qual] == inspect.getdoc(obj), (
            f"{qual}: the stub's docstring differs; run python/tools/stub_docs.py")


def test_help_shows_the_sections():
    text = pydoc.render_doc(segflux.Flux.graded, renderer=pydoc.plaintext)
    for s in ("Parameters", "Returns", "Raises", "Examples", "psi_a : float"):
        assert s in text


def test_the_examples_run():
    flags = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE
    result = doctest.testmod(segflux, optionflags=flags, report=True)
    assert result.failed == 0
    assert result.attempted > 100
