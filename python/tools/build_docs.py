"""Build the HTML documentation of the installed segflux package's API with pdoc (numpydoc
docstrings), into the directory given (default target/python-docs):

    pip install pdoc && python python/tools/build_docs.py [OUT_DIR]

Fails (exit 1) when pdoc warns (a docstring or a stub it cannot process, an object it
cannot inspect), or when the page lacks a public name of ``segflux.__all__`` or shows a
numpydoc section unrendered.
"""

import pathlib
import re
import sys
import warnings

import pdoc
import pdoc.render

import segflux

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main() -> int:
    out = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "target" / "python-docs"
    pdoc.render.configure(docformat="numpy", footer_text=f"segflux {segflux.__version__}")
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
    for title in re.findall(r"^(\w[\w ]*)\n-{3,}$", html, re.M):
        problems.append(f"{page}: the section {title!r} is not rendered")
    rendered = len(re.findall(r"<h6 id=\"parameters\"", html))
    if rendered == 0:
        problems.append(f"{page}: no Parameters section rendered")
    for p in problems:
        print(p, file=sys.stderr)
    if problems:
        return 1
    print(f"{page}: {len(segflux.__all__)} public names, {rendered} Parameters sections")
    return 0


if __name__ == "__main__":
    sys.exit(main())
