"""The guide's Python blocks run: every ```python block of docs/*.md, in order per page, with
exec in one fresh namespace per page, in a temporary working directory that links the
repository's data/, fluxes/, examples/ and docs/ (the rules are at the top of
docs/README.md). A block that raises fails the page with its number, its line in the page
and its source; tracebacks point at the page's own line numbers."""

import pathlib
import traceback

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"
LINKED = ["data", "fluxes", "examples", "docs", "mixtures"]


def python_blocks(text):
    """(line of the first code line, code) for each ```python block, in order."""
    blocks, code, start = [], None, 0
    for number, line in enumerate(text.splitlines(), 1):
        fence = line.strip().startswith("```")
        if code is None and fence and line.strip()[3:].strip() == "python":
            code, start = [], number + 1
        elif code is not None and fence:
            blocks.append((start, "\n".join(code) + "\n"))
            code = None
        elif code is not None:
            code.append(line)
    assert code is None, f"a python block opened at line {start - 1} is never closed"
    return blocks


PAGES = sorted(p for p in DOCS.glob("*.md") if python_blocks(p.read_text(encoding="utf-8")))


def test_the_guide_has_python_blocks():
    # The Python page at least: an empty list would make the test below vacuous.
    assert any(p.name == "python.md" for p in PAGES), PAGES


def test_block_parser():
    text = "a\n```python\nx = 1\n```\n```sh\nls\n```\n```python\ny = x\n```\n"
    assert python_blocks(text) == [(3, "x = 1\n"), (9, "y = x\n")]


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_every_python_block_of_the_page_runs(page, tmp_path, monkeypatch):
    for name in LINKED:
        (tmp_path / name).symlink_to(ROOT / name, target_is_directory=True)
    monkeypatch.chdir(tmp_path)
    namespace = {"__name__": f"guide_{page.stem.replace('-', '_')}"}
    shown = page.relative_to(ROOT)
    for number, (line, code) in enumerate(python_blocks(page.read_text(encoding="utf-8")), 1):
        # Padding with blank lines makes the traceback's line numbers the page's.
        compiled = compile("\n" * (line - 1) + code, str(shown), "exec")
        error = None
        try:
            exec(compiled, namespace)
        except Exception:
            error = traceback.format_exc()
        if error is not None:
            pytest.fail(
                f"{shown}, python block {number} (line {line}) raised:\n"
                f"{error}\n--- the block ---\n{code}",
                pytrace=False,
            )
