"""Copy the docstrings of the installed segflux package into python/segflux/__init__.pyi,
so that the stub (what editors show) and ``help()`` (the runtime objects) say the same.

The signatures in the stub are written by hand; the docstrings are written once, in
``segflux/__init__.py`` (and, for the exception classes, in ``src/errors.rs``). Run this
after changing a docstring or adding a public name::

    python python/tools/stub_docs.py

``python/tests/test_docs.py`` fails while the two differ.
"""

import ast
import inspect
import pathlib
import sys

import segflux

STUB = pathlib.Path(__file__).resolve().parents[1] / "segflux" / "__init__.pyi"
HEADER = (
    "# Type stubs of segflux. The signatures are written here; the docstrings are copied\n"
    "# from the runtime objects by python/tools/stub_docs.py (edit them in __init__.py).\n"
)


def runtime_doc(qualname: str):
    """The cleaned docstring of segflux.<qualname>, or None where it has none."""
    obj = segflux
    for part in qualname.split("."):
        obj = inspect.getattr_static(obj, part)
    if isinstance(obj, (staticmethod, classmethod)):
        obj = obj.__func__
    doc = getattr(obj, "__doc__", None)
    return inspect.cleandoc(doc) if doc else None


def docstring_node(doc: str, indent: str) -> ast.Expr:
    lines = doc.splitlines()
    text = "\n".join([lines[0]] + [(indent + l) if l else "" for l in lines[1:]])
    if len(lines) > 1:
        text += "\n" + indent
    return ast.Expr(ast.Constant(text))


def set_doc(node, doc: str, indent: str) -> None:
    body = node.body
    if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant) \
            and isinstance(body[0].value.value, str):
        body = body[1:]
    if len(body) == 1 and isinstance(body[0], ast.Expr) and body[0].value.value is Ellipsis:
        body = []
    node.body = [docstring_node(doc, indent)] + body


def main() -> int:
    tree = ast.parse(STUB.read_text())
    missing = []
    module_doc = inspect.cleandoc(segflux.__doc__)
    set_doc(tree, module_doc, "")
    for node in tree.body:
        if not isinstance(node, (ast.ClassDef, ast.FunctionDef)):
            continue
        doc = runtime_doc(node.name)
        if doc is None:
            missing.append(node.name)
        else:
            set_doc(node, doc, "    ")
        if isinstance(node, ast.ClassDef):
            for member in node.body:
                if isinstance(member, ast.FunctionDef) and not member.name.startswith("_"):
                    qual = f"{node.name}.{member.name}"
                    doc = runtime_doc(qual)
                    if doc is None:
                        missing.append(qual)
                    else:
                        set_doc(member, doc, "        ")
    if missing:
        print("no runtime docstring for: " + ", ".join(missing), file=sys.stderr)
        return 1
    STUB.write_text(HEADER + ast.unparse(tree) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
