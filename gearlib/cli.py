"""The ``gearlib`` command line: run TOML case files for batch work.

Commands
--------
``gearlib run CASE [--json]``
    Run a case file (or a preset by name) and print a summary, or one JSON
    object in SI with the unit in every key.
``gearlib presets``
    List the shipped presets.
``gearlib init NAME [PATH]``
    Write a preset out as an editable case file.

Bad input prints one line on stderr naming the file, the key and the
problem, and exits with status 2.  Warnings print one line each
(``gearlib: warning: ...``).  An error gearlib did not foresee is a bug: it
prints one line saying so, and exits with status 70 (``EX_SOFTWARE``).
"""

from __future__ import annotations

import argparse
import json
import os
import stat
import sys
import warnings
from pathlib import Path

from . import __version__
from .casefiles import CaseError, preset_names, preset_text, preset_title  # (light: each command imports what it needs)

EXIT_BAD_INPUT = 2
EXIT_INTERNAL_ERROR = 70  # EX_SOFTWARE of sysexits.h


def _run(args) -> int:
    from .case import load_case

    folder = _output_folder(args.out) if args.out is not None else None
    case = load_case(args.case)
    try:
        return _run_case(case, args, folder)
    except CaseError:
        raise
    except ValueError as exc:  # the model refuses the system it was given (a solver limit, say): the case's problem
        from .dynamics.propagation import WorkCapError  # (on the error's path only: the command line starts without it)

        if isinstance(exc, WorkCapError):  # in the case's words: no case key sets the solver's own arguments
            raise CaseError(case.source, "", _work_cap_message(case, exc)) from None
        raise CaseError(case.source, "", str(exc)) from None


def _work_cap_message(case, exc) -> str:
    """A solver's work cap, said for a case: where, and what in the case makes a motion settle slowly."""
    return (f"at {exc.speed_rpm:.4g} rpm the solver stopped at its work limit (gearlib.dynamics.MAX_SUBSTEP_EVALUATIONS) after "
            f"{exc.periods} mesh periods without an answer: the motion settles slowly there; a lightly damped mesh "
            f"([damping] mesh_ratio = {case.mesh_damping_ratio:.4g}) or a low speed ([operation] speed, [sweep] speed_min) makes it so")


def _run_case(case, args, folder) -> int:
    from .case import format_summary

    if folder is not None and not case.sweep:
        raise CaseError(case.source, "[sweep]", "--out writes the sweep, but the case has no [sweep] section")
    if folder is not None:  # every output checked before any work is done or anything is written
        for path in _sweep_paths(case, folder).values():
            _check_writable_file(path, folder_to_be_made=not _is_dir(folder))
        _made(folder)
    if args.json:
        result = case.to_dict()  # (a model's refusal here is the case's error, said as it is: _run)
        try:
            text = json.dumps(result, indent=2, allow_nan=False)
        except ValueError as exc:  # a NaN or infinity: never written
            raise CaseError(case.source, "", f"the result holds a number that is not finite ({exc}); nothing was written") from None
        print(text)
    else:
        print(format_summary(case, sweep=folder is None))
    if folder is not None:
        _write_sweep(case, folder, quiet=args.json)
    return 0


def _is_dir(path: Path) -> bool:
    """Whether ``path`` is a folder (False where it cannot even be looked at: a name too long, say)."""
    try:
        return path.is_dir()
    except OSError:
        return False


def _output_folder(out: str) -> Path:
    """The ``--out`` folder, checked before any work is done (made by :func:`_made` once its files are checked too)."""
    folder = Path(out)
    where = f"--out {_short(out)}"
    too_long = _name_too_long(folder)
    if too_long:
        raise CaseError(where, "", f"cannot be made: {too_long}")
    try:
        exists, is_folder = folder.exists(), folder.is_dir()
    except OSError as exc:
        raise CaseError(where, "", f"cannot be made: {exc.strerror or exc}") from None
    if exists and not is_folder:
        raise CaseError(where, "", "is a file, not a folder; --out takes a folder to write the sweep's CSV and PNG into")
    on_the_way = _nearest_existing(folder.absolute().parent)
    if not exists and on_the_way is not None and not on_the_way.is_dir():
        raise CaseError(where, "", f"cannot be made: {_short(str(on_the_way))} is a file, not a folder")
    if exists and not os.access(folder, os.W_OK | os.X_OK) or not exists and on_the_way is not None and not os.access(on_the_way, os.W_OK | os.X_OK):
        raise CaseError(where, "", "is not writable")
    return folder


def _made(folder: Path) -> None:
    """Make the ``--out`` folder (its parents too), where it does not exist yet."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise CaseError(f"--out {_short(str(folder))}", "", f"cannot be made: {exc.strerror or exc}") from None


def _short(text: str, limit: int = 80) -> str:
    """A path as messages show it, cut to ``limit`` characters: its end, where the file's own name is."""
    text = str(text)
    return text if len(text) <= limit else "…" + text[len(text) - limit + 1 :]


def _write_sweep(case, folder: Path, quiet: bool) -> None:
    """Write the case's sweep as CSV and the Figure III.4 plot as PNG."""
    import matplotlib

    matplotlib.use("Agg")
    from .figures import figure_dynamic_factor, figure_parameter_effect
    from .study import study_frame

    result = case.run_sweep(progress=not quiet)
    paths = _sweep_paths(case, folder)
    if isinstance(result, dict):
        parameter = case.sweep["parameter"]
        study_frame(result, parameter).to_csv(paths["table"], index=False)
        figure = figure_parameter_effect(result, parameter, "III.4", f"dynamic factor against speed for each {parameter}")
    else:
        result.summary_frame().to_csv(paths["table"], index=False)
        result.to_csv(paths["positions"])
        figure = figure_dynamic_factor(result)
    figure.savefig(paths["plot"], dpi=120)
    if not quiet:
        print(f"wrote {paths['table']} and {paths['plot']}")


def _sweep_paths(case, folder: Path) -> dict:
    """The files ``--out`` writes for the case's sweep: ``{"table": ..., "positions": ..., "plot": ...}`` (no positions
    table for a parameter study)."""
    stem = Path(case.source).stem
    paths = {"table": folder / f"{stem}-sweep.csv", "positions": folder / f"{stem}-sweep-positions.csv", "plot": folder / f"{stem}-sweep.png"}
    if case.sweep.get("parameter"):
        del paths["positions"]
    return paths


def _check_writable_file(path: Path, folder_to_be_made: bool = False) -> None:
    """Refuse (exit 2, naming the path) a file that cannot be written: a name longer than the file system allows,
    a folder or other non-file already there, or a folder on the way that is a file or does not exist (unless it is
    ``folder_to_be_made``, checked by :func:`_output_folder`)."""
    where = _short(str(path))
    too_long = _name_too_long(path)
    if too_long:
        raise CaseError(where, "", f"cannot be written: {too_long}")
    if folder_to_be_made:
        return
    folder = path.absolute().parent
    if not _is_dir(folder):
        on_the_way = _nearest_existing(folder)
        reason = f"{_short(str(on_the_way))} is a file, not a folder" if on_the_way is not None and not on_the_way.is_dir() else \
            f"the folder {_short(str(folder))} does not exist"
        raise CaseError(where, "", f"cannot be written: {reason}")
    try:
        mode = path.stat().st_mode
    except FileNotFoundError:
        mode = None
    except OSError as exc:
        raise CaseError(where, "", f"cannot be written: {exc.strerror or exc}") from None
    if mode is not None and stat.S_ISDIR(mode):
        raise CaseError(where, "", "is a folder: the file cannot be written there")
    if mode is not None and not stat.S_ISREG(mode):
        raise CaseError(where, "", "exists and is not a regular file")
    if mode is not None and not os.access(path, os.W_OK) or mode is None and not os.access(folder, os.W_OK | os.X_OK):
        raise CaseError(where, "", "cannot be written: not writable")


def _name_too_long(path: Path) -> str:
    """Why ``path``'s own name cannot exist on its file system ("its name is 305 bytes, and the file system allows 255"),
    or "" where it can."""
    size, limit = len(os.fsencode(path.name)), _name_limit(path.parent)
    return f"its name is {size} bytes, and the file system allows {limit}" if size > limit else ""


def _nearest_existing(path: Path) -> Path | None:
    """``path`` itself or its nearest parent that exists (None where none does)."""
    return next((p for p in [path, *path.parents] if p.exists()), None)


def _name_limit(folder: Path) -> int:
    """Longest file name (bytes) the file system of ``folder`` (or of its nearest existing parent) allows."""
    for place in [folder, *folder.absolute().parents]:
        try:
            return int(os.pathconf(place, "PC_NAME_MAX"))
        except (OSError, ValueError):
            continue
    return 255


def _presets(args) -> int:
    names = preset_names()
    width = max(len(name) for name in names) + 2
    for name in names:
        title = preset_title(name)
        print(f"{name:{width}s}{title}")
    return 0


def _init(args) -> int:
    text = preset_text(args.name)
    target = Path(args.path) if args.path else Path(f"{args.name}.toml")
    if not _name_too_long(target) and _is_dir(target):  # a folder: write NAME.toml into it
        target = target / f"{args.name}.toml"
    where = _short(str(target))
    _check_writable_file(target)
    if target.exists() and not args.force:
        raise CaseError(where, "", "file exists; pass --force to overwrite it")
    try:
        target.write_text(text, encoding="utf-8")
    except OSError as exc:
        raise CaseError(where, "", f"cannot be written: {exc.strerror or exc}") from None
    print(f"wrote {target}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``gearlib`` command."""
    parser = argparse.ArgumentParser(prog="gearlib", description="Spur gear dynamics workbench (NASA report reproduction).")
    parser.add_argument("--version", action="version", version=f"gearlib {__version__}")
    commands = parser.add_subparsers(dest="command", required=True)

    run = commands.add_parser("run", help="run a case file or a preset")
    run.add_argument("case", help="path of a TOML case file, or a preset name (see 'gearlib presets')")
    run.add_argument("--json", action="store_true", help="print one JSON object (SI, units in the keys)")
    run.add_argument("--out", metavar="DIR", help="write the [sweep] as CSV and a PNG of the Figure III.4 plot into DIR")
    run.set_defaults(func=_run)

    presets = commands.add_parser("presets", help="list the shipped presets")
    presets.set_defaults(func=_presets)

    init = commands.add_parser("init", help="write a preset out as an editable case file")
    init.add_argument("name", help="preset name")
    init.add_argument("path", nargs="?", help="output file (default NAME.toml)")
    init.add_argument("--force", action="store_true", help="overwrite an existing file")
    init.set_defaults(func=_init)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``gearlib`` console script."""
    args = build_parser().parse_args(argv)
    caught: list = []
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            status = args.func(args)
        _print_warnings(caught)
        return status
    except CaseError as exc:  # the error alone: warnings about a case that did not run are noise
        print(f"gearlib: {_one_line(str(exc))}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except BrokenPipeError:  # output piped into `head` and closed early
        sys.stderr.close()
        return 0
    except KeyboardInterrupt:
        print("gearlib: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # noqa: BLE001 - a bug: one line, not a traceback
        print(
            f"gearlib: internal error (a bug in gearlib; please report it with the case file): "
            f"{type(exc).__name__}: {_one_line(str(exc))}",
            file=sys.stderr,
        )
        return EXIT_INTERNAL_ERROR


def _one_line(text: str, limit: int = 500) -> str:
    """A message on one line, at most ``limit`` characters."""
    text = " ".join(text.split())
    return text if len(text) <= limit else text[: limit - 1] + "…"


def _print_warnings(caught) -> None:
    for message in dict.fromkeys(_one_line(str(w.message)) for w in caught):  # each once, in order
        print(f"gearlib: warning: {message}", file=sys.stderr)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
