"""Build the HTML documentation of the installed segflux package's API with pdoc (numpydoc
docstrings), into the directory given (default target/python-docs):

    pip install pdoc && python python/tools/build_docs.py [OUT_DIR]

Fails (exit 1) when pdoc warns (a stub it cannot import, an object it cannot inspect), when
the page lacks a public name of ``segflux.__all__``, or when a numpydoc section of a
docstring is not rendered as a section heading.
"""

import ast
import pathlib
import re
import sys
import warnings

import pdoc
import pdoc.render

import segflux

ROOT = pathlib.Path(__file__).resolve().parents[2]
STUB = pathlib.Path(segflux.__file__).with_suffix(".pyi")
SECTIONS = ("Parameters", "Returns", "Raises", "Examples", "Attributes")


def sections(tree: ast.Module) -> dict:
    """How many docstrings of the stub have each numpydoc section."""
    count = dict.fromkeys(SECTIONS, 0)
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef)):
            doc = ast.get_docstring(node) or ""
            for title in SECTIONS:
                if re.search(rf"^{title}\n-+$", doc, re.M):
                    count[title] += 1
    return count


def main() -> int:
    out = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "target" / "python-docs"
    # No source listings: the page shows the rendered docstrings only, so a section left
    # unrendered (its title over a rule of dashes) can be seen in it.
    pdoc.render.configure(docformat="numpy", show_source=False,
                          footer_text=f"segflux {segflux.__version__}")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        pdoc.pdoc("segflux", output_directory=out)
    problems = [f"pdoc: {w.message}" for w in caught]
    page = out / "segflux.html"
    html = page.read_text(encoding="utf-8") if page.exists() else ""
    for name in segflux.__all__:
        if f'id="{name}"' not in html:
            problems.append(f"{page}: no entry for segflux.{name}")
    # A numpydoc section that pdoc did not convert stays as its title over a dash rule.
    for rule in re.findall(r"^.*\n\s*-{4,}\s*$", html, re.M):
        problems.append(f"{page}: a section is not rendered: {rule.strip()!r}")
    # Every numpydoc section of every docstring (pdoc shows the stub's, which test_docs
    # keeps equal to the runtime's) is a heading on the page.
    wanted = sections(ast.parse(STUB.read_text(encoding="utf-8")))
    for title, count in wanted.items():
        shown = len(re.findall(rf'<h6 id="{title.lower()}(-\d+)?"', html))
        if shown != count:
            problems.append(f"{page}: {shown} {title} sections rendered of {count} in the docstrings")
    for p in problems:
        print(p, file=sys.stderr)
    if problems:
        return 1
    print(f"{page}: {len(segflux.__all__)} public names; sections rendered: "
          + ", ".join(f"{n} {title}" for title, n in wanted.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
