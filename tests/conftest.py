"""Shared fixtures: the book, built once per test run.

The ``book`` fixture runs ``jupyter-book build . --toc book/_toc.yml -W
--keep-going`` from the repository root, the same command as ``make book``,
with the Python environment that runs pytest. The build executes every
notebook of the toc (``execute_notebooks: force``), so tests that need
executed notebooks read the built book instead of executing them again.
``GEARLIB_REUSE_BOOK=1`` reuses the last successful build instead (for work
on the book's tests only: it does not check today's sources).
"""

import os
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parent.parent
TOC = ROOT / "book" / "_toc.yml"
BUILD = ROOT / "_build"
HTML = BUILD / "html"

# What `make vendor` puts in _vendor/ (see the Makefile and _config.yml).
VENDORED = ["_vendor/mathjax/tex-mml-chtml.js", "_vendor/require.js", "_vendor/embed-amd.js"]


def toc_docnames(toc=TOC):
    """Every document of the toc, in reading order (paths from the repository root, no suffix)."""
    names = []

    def walk(node):
        if isinstance(node, dict):
            for key in ("root", "file"):
                if key in node:
                    names.append(str(node[key]).removesuffix(".md").removesuffix(".ipynb"))
            for key in ("parts", "chapters", "sections"):
                for child in node.get(key, []):
                    walk(child)

    walk(yaml.safe_load(toc.read_text(encoding="utf-8")))
    return names


def html_pages(html_root):
    """Every HTML page of a build (not the sources or the static files), sorted."""
    return sorted(p for p in html_root.rglob("*.html") if p.relative_to(html_root).parts[0] not in ("_sources", "_static"))


def notebook_source(docname):
    """The notebook behind a toc document: an .ipynb, or a MyST-markdown notebook; else None."""
    ipynb = ROOT / f"{docname}.ipynb"
    if ipynb.is_file():
        return ipynb
    md = ROOT / f"{docname}.md"
    if md.is_file():
        text = md.read_text(encoding="utf-8")
        if text.startswith("---") and "kernelspec:" in text.split("\n---", 1)[0]:
            return md
    return None


@dataclass(frozen=True)
class Book:
    html: Path  # _build/html
    output: str  # what jupyter-book printed
    seconds: float  # how long the build took

    def page(self, docname):
        return self.html / f"{docname}.html"


def _jupyter_book_command():
    exe = Path(sys.executable).with_name("jupyter-book")
    if not exe.exists():
        found = shutil.which("jupyter-book")
        if found is None:
            pytest.fail(f"jupyter-book is not installed next to {sys.executable} nor on PATH", pytrace=False)
        exe = Path(found)
    return [str(exe), "build", ".", "--toc", str(TOC.relative_to(ROOT)), "-W", "--keep-going"]


@pytest.fixture(scope="session")
def book():
    """Build the book from scratch, once per test run; fail with the full log if the build fails."""
    missing = [path for path in VENDORED if not (ROOT / path).is_file()]
    if missing:
        pytest.fail(f"vendored JavaScript is missing: {missing}. Run `make vendor` (or `make test`).", pytrace=False)

    log = BUILD / "build.log"
    if os.environ.get("GEARLIB_REUSE_BOOK") == "1":  # working on the book's tests only: reuse the last good build
        if not (log.is_file() and (HTML / "index.html").is_file()):
            pytest.fail("GEARLIB_REUSE_BOOK=1, but there is no complete earlier build in _build/", pytrace=False)
        return Book(html=HTML, output=log.read_text(encoding="utf-8"), seconds=0.0)

    shutil.rmtree(BUILD, ignore_errors=True)  # a fresh build: every notebook runs against today's gearlib
    command = _jupyter_book_command()
    started = time.monotonic()
    result = subprocess.run(command, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    seconds = time.monotonic() - started

    if result.returncode != 0:
        logs = [
            f"----- {log.relative_to(ROOT)} -----\n{log.read_text(encoding='utf-8', errors='replace')}"
            for log in sorted((HTML / "reports").rglob("*.err.log"))
        ]
        pytest.fail(
            f"`{' '.join(command)}` failed (exit status {result.returncode}) after {seconds:.0f} s.\n"
            f"----- build output -----\n{result.stdout}\n" + "\n".join(logs or ["(no notebook error logs)"]),
            pytrace=False,
        )
    log.write_text(result.stdout, encoding="utf-8")  # only a successful build is kept for GEARLIB_REUSE_BOOK
    _BUILDS.append((seconds, result.stdout))
    return Book(html=HTML, output=result.stdout, seconds=seconds)


_BUILDS = []  # (seconds, output) of each build, for the summary


def pytest_sessionstart(session):
    """Compile the period map first (or load it from numba's cache), so that no timed test pays for it."""
    from gearlib.dynamics.kernel import warm_up

    warm_up()


def pytest_terminal_summary(terminalreporter):
    """Say how long the book build took: it is most of `make test`'s time."""
    for seconds, output in _BUILDS:
        terminalreporter.write_line(f"book build (executes every notebook once): {seconds:.0f} s")
        for line in output.splitlines():
            if "Executed notebook in" in line:  # myst-nb's "<path>: Executed notebook in N seconds"
                terminalreporter.write_line("  " + line.strip())
