"""The package as a user installs it: from a wheel, into a fresh virtual environment (issue 26).

An editable install (``make``'s ``pip install -e .``) runs gearlib from the source tree, so it hides a subpackage or a
data file the wheel leaves out.  This test builds the wheel from a copy of the sources, installs it into a new
virtual environment in a temporary folder, and from outside the repository imports every subpackage found in the
source tree and runs ``gearlib run nasa-baseline`` through the new environment's console script.

No network is used: the wheel is built without build isolation (the running environment's setuptools), and the new
environment gets gearlib's dependencies from the running environment's site-packages through a ``.pth`` file.  A path
line in a ``.pth`` file only adds the folder to ``sys.path``; the ``.pth`` files inside it (an editable gearlib's) are
not processed, so the only gearlib the new environment sees is the wheel's.  Measured on this machine: 18-31 s,
most of it numba compiling the kernels ``run`` calls (the new environment's cache is cold).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SOURCE = ROOT / "gearlib"
SKIPPED = ("__pycache__", ".*", "*.pyc", "*.nbi", "*.nbc")  # caches of Python and numba, editor and notebook files


def _source_files() -> set[str]:
    """Files of the source tree's gearlib/, relative to it, without caches."""
    found = set()
    for folder, names, files in os.walk(SOURCE):
        names[:] = [n for n in names if n != "__pycache__" and not n.startswith(".")]
        found |= {str((Path(folder) / f).relative_to(SOURCE)) for f in files if not f.startswith(".") and not f.endswith((".pyc", ".nbi", ".nbc"))}
    return found


def _subpackages() -> list[str]:
    """Dotted names of gearlib and every folder under it that holds Python modules (a package)."""
    return sorted({"gearlib" + "".join(f".{part}" for part in Path(f).parent.parts) for f in _source_files() if f.endswith(".py")})


def _clean_environment() -> dict:
    """The environment without what would show the source tree's gearlib (PYTHONPATH: pip then takes the tree's
    ``gearlib.egg-info`` for an installed gearlib and skips the wheel) or another interpreter's settings."""
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME", "PYTHONSTARTUP")}
    env["PYTHONNOUSERSITE"] = "1"
    return env


def _run(args, **kwargs) -> subprocess.CompletedProcess:
    kwargs.setdefault("env", _clean_environment())
    result = subprocess.run([str(a) for a in args], capture_output=True, text=True, **kwargs)
    assert result.returncode == 0, f"{' '.join(map(str, args))} failed ({result.returncode}):\n{result.stdout}\n{result.stderr}"
    return result


def test_wheel_installs_into_a_fresh_environment_and_runs(tmp_path, capsys):
    # The wheel, from a copy of the sources (a build in the tree leaves build/ behind, and its stale files ship).
    tree = tmp_path / "src"
    tree.mkdir()
    for name in ("pyproject.toml", "README.md"):
        shutil.copy2(ROOT / name, tree / name)
    shutil.copytree(SOURCE, tree / "gearlib", ignore=shutil.ignore_patterns(*SKIPPED))
    wheels = tmp_path / "wheels"
    _run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "--no-index", "--disable-pip-version-check",
          "-q", "-w", wheels, tree])
    (wheel,) = wheels.glob("gearlib-*.whl")

    # A fresh environment, the wheel installed into it before it sees the running environment's packages.
    venv = tmp_path / "venv"
    _run([sys.executable, "-m", "venv", "--without-pip", venv])
    python = venv / "bin" / "python"
    _run([sys.executable, "-m", "pip", "--python", python, "install", "--no-deps", "--no-index", "--disable-pip-version-check", "-q", wheel])
    site_packages = Path(_run([python, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"]).stdout.strip())
    installed = site_packages / "gearlib"
    shipped = {str(p.relative_to(installed)) for p in installed.rglob("*") if p.is_file() and "__pycache__" not in p.parts}
    assert shipped == _source_files(), f"the wheel leaves out {sorted(_source_files() - shipped)}, adds {sorted(shipped - _source_files())}"
    parents = dict.fromkeys(sysconfig.get_paths()[key] for key in ("purelib", "platlib"))
    (site_packages / "_gearlib_test_dependencies.pth").write_text("".join(f"{p}\n" for p in parents), encoding="utf-8")

    # From outside the repository, with no PYTHONPATH: every subpackage imports, and from the new environment.
    env = _clean_environment()
    packages = _subpackages()
    assert "gearlib.dynamics" in packages
    code = ("import importlib, sys\n"
            f"for name in {packages!r}:\n"
            "    module = importlib.import_module(name)\n"
            f"    assert module.__file__.startswith({str(installed)!r}), (name, module.__file__)\n"
            "print(sorted(m for m in sys.modules if 'editable' in m))")
    assert _run([python, "-c", code], cwd=tmp_path, env=env).stdout.strip() == "[]"

    # The console script runs a preset, and says what the source tree's gearlib says.
    from gearlib.cli import main

    capsys.readouterr()
    assert main(["run", "nasa-baseline"]) == 0
    expected = capsys.readouterr().out
    result = _run([venv / "bin" / "gearlib", "run", "nasa-baseline"], cwd=tmp_path, env=env)
    assert result.stdout == expected
