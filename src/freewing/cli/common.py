"""Helpers shared by the commands: loading the aircraft, the one rule of ``--out``, printing
JSON with units, tables that fit 80 columns."""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

import typer

from ..errors import FreewingError
from ..io import json_safe


def checked_config(config: Path | None) -> Path | None:
    """typer callback of every ``--config``: the file loads and validates (ConfigError, exit
    2, otherwise), checked first, while the command line is parsed, so that a bad file stops
    a command before its ``--out`` folder is created."""
    if config is not None:
        from ..config import Aircraft

        Aircraft.from_toml(config)
    return config


CONTROLLER_OPTION = typer.Option(
    None, "--controller", help="State-space controller file (controller.json of `freewing "
    "control design`) for this aircraft, flown with its sensors and actuators beside the "
    "paper's cases (refused if designed for another aircraft or unstable at the start).",
)  # fmt: skip
CONFIG_OPTION = typer.Option(
    None, "--config", help="Aircraft TOML file (default: the shipped reference aircraft).",
    callback=checked_config, is_eager=True,
)  # fmt: skip
#: The one rule of every ``--json`` (said in its help; tests/test_cli_json.py checks it).
JSON_RULE = ("Print one JSON object instead of the table: everything the table shows, SI units "
             "(rad), each number's unit in its key or in the \"units\" map, and the stability "
             "of every run flown (\"stability\"); no files are written unless --out is given "
             "(they are then listed under \"files\"; a campaign keeps its store, its state, "
             "in its folder).")
JSON_OPTION = typer.Option(False, "--json", help=JSON_RULE)

#: Said of every ``--out`` in its help.
OUT_RULE = "Created if missing; checked writable before any work."


def results_folder(command: str) -> Path:
    """The default ``--out`` of ``command``: the named folder ``freewing-<command>`` in the
    working folder, never the working folder itself (so a run from a checkout leaves no loose
    files; ``reproduce`` uses ``freewing-results``, the campaigns ``montecarlo-SCENARIO`` and
    ``mission-weather``)."""
    return Path(f"freewing-{command}")

#: Units of the trim quantities (``freewing trim --json``).
TRIM_UNITS = {"airspeed": "m/s", "altitude": "m", "alpha": "rad", "gamma": "rad",
              "load_factor": "-", "hinge_moment": "N m", "elevator": "rad", "thrust": "N",
              "wing_deflection": "rad",
              "residual": "m/s^2 or rad/s^2 (max |d omega/dt|)"}  # fmt: skip


#: Folders this process created for an ``--out`` (innermost first): removed again if still
#: empty when the command fails (:func:`remove_unused_folders`), so a refused command leaves
#: nothing behind.
CREATED: list[Path] = []


def remove_unused_folders() -> None:
    """Remove the folders of :data:`CREATED` that are still empty (innermost first): after a
    failure, and after a command that wrote nothing there (``--json`` runs), so that no empty
    folder is left behind."""
    while CREATED:
        folder = CREATED.pop(0)
        try:
            folder.rmdir()  # only if empty
        except OSError:
            pass


def writable_folder(out: Path | None) -> Path | None:
    """The rule of every ``--out``: create the folder (with its parents) and check that a file
    can be written in it, before any work. Raises FreewingError (exit 2) naming the folder and
    the reason; None passes through (the command's own default)."""
    if out is None:
        return None
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise FreewingError(f"--out {out}: exists and is not a folder")
    try:
        missing = [p for p in (out, *out.parents) if not p.exists()]
        out.mkdir(parents=True, exist_ok=True)
        CREATED.extend(missing)  # innermost first
        fd, probe = tempfile.mkstemp(dir=out, prefix=".freewing-probe-")
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise FreewingError(f"--out {out}: cannot create the folder or write in it "
                            f"({exc.strerror})") from None  # fmt: skip
    return out


def writable_file(path: Path | None) -> Path | None:
    """The rule of every output file given by name (``equations --latex FILE``): its folder
    is created and checked writable (:func:`writable_folder`), and the name is a new one or a
    regular file (never a folder, symlink, FIFO or device), before any work."""
    if path is None:
        return None
    from ..io import regular_or_absent

    path = Path(path)
    if path.is_dir():
        raise FreewingError(f"{path}: is a folder; give the name of the file to write")
    writable_folder(path.parent if str(path.parent) else Path("."))
    regular_or_absent(path)
    return path


def out_option(default: Path | None, help: str):
    """A ``--out`` option: ``help`` + :data:`OUT_RULE`, checked by :func:`writable_folder` while
    the command line is parsed (so before the command runs)."""
    return typer.Option(default, "--out", help=f"{help} {OUT_RULE}", callback=writable_folder)


#: Old option spellings -> the one name now used for the thing (issue 22, one vocabulary):
#: accepted for one release with a deprecation warning (:func:`renamed_options`).
RENAMED_OPTIONS = {"--g": "--target", "--sigmas": "--sigma", "--angles-deg": "--gamma-entry-deg",
                   "--speeds": "--airspeed"}  # fmt: skip
#: Old spellings of option values -> the current ones (same rule).
RENAMED_VALUES = {"free+alpha+moment": "free+alpha+nz"}


def renamed_options(args: list[str], warn=None) -> list[str]:
    """``args`` with the old spellings of :data:`RENAMED_OPTIONS` and :data:`RENAMED_VALUES`
    replaced (also ``--old=value``); one "warning:" line on stderr for each old spelling."""
    warn = warn or (lambda m: typer.echo(f"warning: {m}", err=True))
    out = []
    for arg in args:
        name, eq, val = arg.partition("=")
        if name in RENAMED_OPTIONS:
            warn(f"{name} is deprecated and will be removed in the next release: use "
                 f"{RENAMED_OPTIONS[name]}")
            arg = RENAMED_OPTIONS[name] + eq + val
        elif arg in RENAMED_VALUES:
            warn(f"{arg!r} is deprecated and will be removed in the next release: use "
                 f"{RENAMED_VALUES[arg]!r}")
            arg = RENAMED_VALUES[arg]
        out.append(arg)
    return out


#: Help of every ``--target``.
TARGET_HELP = ("Target level: a number [g] or zero-g, moon (0.165), mars (0.38); "
               "formerly --g.")


def target_option(default, help: str = TARGET_HELP):
    """A ``--target`` option (the reduced-g level; :func:`target_value` reads it)."""
    return typer.Option(default, "--target", help=help)


def target_value(text: str | None, low: float = 0.0, high: float = 1.0) -> float | None:
    """The g-level of a ``--target`` (a number or a name of
    :data:`freewing.scenarios.mission.LEVELS`), checked within [low, high) g; None passes."""
    if text is None:
        return None
    from ..scenarios.mission import target_level
    from ..validation import number

    g = target_level(text)
    number("--target", g, low, high, high_open=True, unit="g0")
    return g


#: Set by ``freewing --strict``: plausibility warnings about the aircraft become errors.
STRICT = False


def load_aircraft(config: Path | None):
    """The aircraft of --config, or the reference aircraft, after the plausibility checks of
    :func:`freewing.validation.check_plausible` (a "warning:" line each on stderr, or an error
    under --strict)."""
    import sys

    from ..config import Aircraft
    from ..validation import check_plausible

    if config is None:
        return Aircraft.reference()
    aircraft = Aircraft.from_toml(config)
    check_plausible(aircraft, STRICT, str(config),
                    warn=lambda m: print(f"warning: {m}", file=sys.stderr))  # fmt: skip
    return aircraft


def json_folder(out: Path | None, json_out: bool, default: Path | None) -> Path | None:
    """The folder a command writes into under the one rule of ``--json`` (:data:`JSON_RULE`):
    with ``--json``, only an explicit ``--out`` (None: write nothing); without, ``--out`` or
    the command's ``default`` (created and checked, :func:`writable_folder`)."""
    if out is not None or json_out:
        return out
    return writable_folder(default)


def flag_unstable(runs: dict) -> dict:
    """{name: stability} (:meth:`freewing.simulation.stability.Stability.as_dict`) of the runs
    that carry one (``runs``: {name: a result with a ``stability``}); one "warning:" line on
    stderr for each that is not stable, naming it and saying why."""
    flagged = {}
    for name, run in runs.items():
        st = getattr(run, "stability", None)
        if st is None:
            continue
        flagged[name] = st.as_dict()
        if not st.stable:
            typer.echo(f"warning: {name}: {st.reason}", err=True)
    return flagged


def stability_mark(run) -> str:
    """A table cell: "" for a stable run, else its verdict: "diverged", "unstable" or "slow
    divergence" (:attr:`freewing.simulation.stability.Stability.verdict`)."""
    st = getattr(run, "stability", None)
    return "" if st is None or st.stable else st.verdict


def print_json(obj, units: dict | None = None, stability: dict | None = None,
               files=None) -> None:
    """Print one strict JSON object (NaN/inf become null): ``obj`` with ``units`` (key ->
    unit) as "units", ``stability`` (:func:`flag_unstable`) as "stability" (its units added
    to "units") and the paths ``files`` (if given) as "files"."""
    obj = dict(obj)
    if stability is not None:
        from ..simulation.stability import STABILITY_UNITS

        obj["stability"] = stability
        units = {**(units or {}), **STABILITY_UNITS}
    if files is not None:
        obj["files"] = [str(p) for p in files]
    if units is not None:
        obj["units"] = units
    typer.echo(json.dumps(json_safe(obj), indent=2, allow_nan=False))


def console():
    """A rich console that prints text literally (units like "[N m]" are not markup); tables
    and notes are laid out for 80 columns at most, so they look the same in any terminal
    (print paths with ``soft_wrap=True``: a long path stays one line to copy)."""
    from rich.console import Console

    return Console(markup=False, width=min(80, _terminal_width()))


def _terminal_width() -> int:
    import shutil

    return shutil.get_terminal_size((80, 24)).columns


def table(title: str | None = None, **kw):
    """A rich table in the commands' one style (a rule under the head, no borders, no
    padding at the edges), at least as wide as its title; the columns of each command are
    chosen to fit 80 terminal columns."""
    from rich import box
    from rich.table import Table

    kw.setdefault("min_width", min(len(title or ""), 80))
    return Table(title=title, box=box.SIMPLE_HEAD, show_edge=False, pad_edge=False,
                 collapse_padding=True, **kw)


def stop_children(grace: float = 1.0) -> None:
    """End this process's worker processes (a process pool's, e.g. ``reproduce``'s second
    process) after an interrupt: SIGTERM, then SIGKILL to any still alive after ``grace`` s.
    Without it the interpreter's exit joins a pool's workers, i.e. waits for the stage in
    flight to finish (17-25 s, issue 22). Their work is lost, never half-written: every file
    is written atomically by the process that finishes it."""
    import multiprocessing
    import time

    children = multiprocessing.active_children()
    for child in children:
        child.terminate()
    end = time.monotonic() + grace
    for child in children:
        child.join(max(0.0, end - time.monotonic()))
        if child.is_alive():
            child.kill()
            child.join(1.0)
