"""Shared fixtures: the book, built once per test run.

The ``book`` fixture runs ``jupyter-book build . --toc book/_toc.yml -W
--keep-going`` from the repository root, the same command as ``make book``,
with the Python environment that runs pytest. The build executes every
notebook of the toc (``execute_notebooks: force``), so tests that need
executed notebooks read the built book instead of executing them again.
``GEARLIB_REUSE_BOOK=1`` reuses the last successful build instead (for work
on the book's tests only: it does not check today's sources).

``make test`` runs the suite on every core (pytest-xdist, ``-n auto``).  The
workers then share one build: the first that needs the book builds it under a
file lock, the others wait for it and read its record (``_build/build.json``).
The build is most of the run, so the tests are ordered to start it first:
one test that needs the book leads the collection, the tests that need no book
follow (the other workers run them meanwhile), and the rest of the book's
tests come last.
"""

import fcntl
import functools
import http.server
import json
import os
import shutil
import subprocess
import sys
import threading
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
def book(request):
    """Build the book from scratch, once per test run; fail with the full log if the build fails.

    Under pytest-xdist the workers of one run share the build (see the module's docstring).
    """
    missing = [path for path in VENDORED if not (ROOT / path).is_file()]
    if missing:
        pytest.fail(f"vendored JavaScript is missing: {missing}. Run `make vendor` (or `make test`).", pytrace=False)

    if os.environ.get("GEARLIB_REUSE_BOOK") == "1":  # working on the book's tests only: reuse the last good build
        if not (BUILD_LOG.is_file() and (HTML / "index.html").is_file()):
            pytest.fail("GEARLIB_REUSE_BOOK=1, but there is no complete earlier build in _build/", pytrace=False)
        return Book(html=HTML, output=BUILD_LOG.read_text(encoding="utf-8"), seconds=0.0)

    run = getattr(request.config, "workerinput", {}).get("testrunuid")  # None outside pytest-xdist
    with open(BUILD_LOCK, "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)  # released when the file closes
        record = _build_record()
        if run is None or record.get("run") != run:
            record = _build(run)
    if record["failure"]:
        pytest.fail(record["failure"], pytrace=False)
    return Book(html=HTML, output=record["output"], seconds=record["seconds"])


BUILD_LOCK = ROOT / ".book-build.lock"  # outside _build/, which each build removes
BUILD_RECORD = BUILD / "build.json"  # this run's build: {"run", "seconds", "output", "failure"}
BUILD_LOG = BUILD / "build.log"  # the output of the last good build, for GEARLIB_REUSE_BOOK


def _build_record() -> dict:
    try:
        return json.loads(BUILD_RECORD.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}


def _build(run) -> dict:
    """Build the book from scratch and record the outcome for the other workers of run ``run``."""
    shutil.rmtree(BUILD, ignore_errors=True)  # a fresh build: every notebook runs against today's gearlib
    command = _jupyter_book_command()
    started = time.monotonic()
    result = subprocess.run(command, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    seconds = time.monotonic() - started
    failure = ""
    if result.returncode != 0:
        logs = [
            f"----- {log.relative_to(ROOT)} -----\n{log.read_text(encoding='utf-8', errors='replace')}"
            for log in sorted((HTML / "reports").rglob("*.err.log"))
        ]
        failure = (
            f"`{' '.join(command)}` failed (exit status {result.returncode}) after {seconds:.0f} s.\n"
            f"----- build output -----\n{result.stdout}\n" + "\n".join(logs or ["(no notebook error logs)"])
        )
    else:
        BUILD_LOG.write_text(result.stdout, encoding="utf-8")  # only a good build is kept for GEARLIB_REUSE_BOOK
    record = {"run": run, "seconds": seconds, "output": result.stdout, "failure": failure}
    BUILD.mkdir(exist_ok=True)
    BUILD_RECORD.write_text(json.dumps(record), encoding="utf-8")
    return record


QUIET_GATE = ROOT / ".pytest-quiet-gate.lock"
QUIET_RUN = ROOT / ".pytest-quiet-run.lock"


def pytest_configure(config):
    config.addinivalue_line("markers", "quiet: a timing test that runs while no other test runs, on any pytest-xdist worker")


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_protocol(item, nextitem):
    """Run a ``quiet`` test alone: no test of another pytest-xdist worker runs meanwhile.

    Every test holds a shared lock while it runs (setup, call and teardown:
    the book build included); a quiet test takes it exclusively.  A gate lock
    in front keeps new tests from starting while a quiet test waits, so that
    the quiet test is not starved.  Outside pytest-xdist there is no one to
    wait for, and the locks are free at once.
    """
    quiet = item.get_closest_marker("quiet") is not None
    with open(QUIET_GATE, "w") as gate, open(QUIET_RUN, "w") as running:
        fcntl.flock(gate, fcntl.LOCK_EX)
        fcntl.flock(running, fcntl.LOCK_EX if quiet else fcntl.LOCK_SH)
        if not quiet:
            fcntl.flock(gate, fcntl.LOCK_UN)
        yield  # both files close, and so unlock, afterwards


def pytest_collection_modifyitems(config, items):
    """Start the book build first: one test that needs the book, then those that need none, then the
    book's, then the quiet ones.

    Under pytest-xdist the first worker takes the leading test and builds the
    book while the others run the tests that need none.  A quiet test waits
    until no other test runs, so it comes last: in the middle it would wait for
    the whole build.  In one process the order only changes when things happen.
    """
    quiet = [item for item in items if item.get_closest_marker("quiet") is not None]
    rest = [item for item in items if item.get_closest_marker("quiet") is None]
    needs_book = [item for item in rest if "book" in getattr(item, "fixturenames", ())]
    others = [item for item in rest if "book" not in getattr(item, "fixturenames", ())]
    items[:] = needs_book[:1] + others + needs_book[1:] + quiet


_SESSION_STARTED = [float("inf")]  # time.time() at the session's start


@pytest.hookimpl(tryfirst=True)
def pytest_sessionstart(session):
    """Compile the period map first (or load it from numba's cache), so that no timed test pays for it.

    First of the session-start hooks: under pytest-xdist the main process
    compiles it before it starts the workers, which then load the cache.
    """
    _SESSION_STARTED[0] = time.time()
    from gearlib.dynamics.kernel import warm_up

    warm_up()


def pytest_terminal_summary(terminalreporter):
    """Say how long the book build took: it is most of `make test`'s time."""
    # The record of this session's build, by this process or (under pytest-xdist) a worker; none when it reused one.
    record = _build_record() if BUILD_RECORD.is_file() and BUILD_RECORD.stat().st_mtime >= _SESSION_STARTED[0] else {}
    if record:
        terminalreporter.write_line(f"book build (executes every notebook once): {record['seconds']:.0f} s")
        for line in record["output"].splitlines():
            if "Executed notebook in" in line:  # myst-nb's "<path>: Executed notebook in N seconds"
                terminalreporter.write_line("  " + line.strip())


def load_benchmark(name: str):
    """The module ``benchmarks/<name>.py`` (the benchmarks are scripts, not a package), registered under ``name``."""
    import importlib.util

    spec = importlib.util.spec_from_file_location(name, ROOT / "benchmarks" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


# --- the browser and the served book, for every module that opens pages (test_book, test_book_print, ...) -----
# One session fixture each: a second sync_playwright in the same process fails ("Sync API inside the asyncio loop"),
# which a fixture imported into another test module would start.

try:
    from playwright.sync_api import sync_playwright
except ImportError:  # the browser tests then skip, or fail with CI=true
    sync_playwright = None

CHROMIUM = Path("/usr/bin/chromium")
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--headless",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]


def _skip_or_fail(reason):
    if os.environ.get("CI", "").lower() == "true":
        pytest.fail(f"{reason}. CI=true: the browser test must run in CI, not be skipped.", pytrace=False)
    pytest.skip(f"{reason}; the browser test is SKIPPED (it would fail with CI=true)")


@pytest.fixture(scope="session")
def chromium():
    if not CHROMIUM.exists():
        _skip_or_fail(f"{CHROMIUM} is missing (install it with `apt-get install chromium`, or run `make test` as root)")
    if sync_playwright is None:
        _skip_or_fail("the playwright package is not installed (it is in requirements.txt)")
    with sync_playwright() as playwright:
        # Headless Chromium hides scroll bars unless told not to; the layout test checks they are drawn.
        browser = playwright.chromium.launch(executable_path=str(CHROMIUM), args=CHROMIUM_ARGS, ignore_default_args=["--hide-scrollbars"])
        yield browser
        browser.close()


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


@pytest.fixture(scope="session")
def served_book(book):
    """The built book over HTTP on 127.0.0.1, on a free port."""
    handler = functools.partial(_QuietHandler, directory=str(book.html))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    yield f"http://127.0.0.1:{server.server_address[1]}/"
    server.shutdown()
    server.server_close()
