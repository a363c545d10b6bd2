"""The ``freewing`` command line (typer + rich).

Every command prints one clear line and exits non-zero on bad input; ``--debug`` shows the
Python traceback instead.
"""

from __future__ import annotations

import sys

from . import (  # noqa: F401  (each registers)
    analysis_cmd,
    campaign_cmd,
    config_cmd,
    control_cmd,
    design_cmd,
    equations_cmd,
    fgfs_cmd,
    gust_cmd,
    mission_cmd,
    reproduce_cmd,
    simulate_cmd,  # noqa: F401
    sitl_cmd,  # noqa: F401
)
from .app import app


def main(argv: list[str] | None = None) -> int:
    """Console-script entry point: the command's exit code; one line on stderr for errors."""
    import typer

    from ..errors import FreewingError

    args = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in args
    if debug:
        args.remove("--debug")
    from . import common

    common.STRICT = "--strict" in args  # plausibility warnings become errors
    if common.STRICT:
        args.remove("--strict")
    args = common.renamed_options(args)
    try:
        code = _run(args)
    except FreewingError as exc:
        if debug:
            raise
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except (KeyboardInterrupt, typer.Abort):
        common.stop_children()
        print("interrupted: nothing half-written was left behind", file=sys.stderr)
        return 130
    except typer.Exit as exc:
        return int(exc.exit_code)
    except Exception as exc:
        if _interrupted(exc):  # e.g. Ctrl-C while a library was importing
            common.stop_children()
            print("interrupted: nothing half-written was left behind", file=sys.stderr)
            return 130
        if hasattr(exc, "show") and hasattr(exc, "exit_code"):  # usage errors (click's kind)
            exc.show()
            return int(exc.exit_code)
        if debug:
            raise
        print(f"error: {type(exc).__name__}: {exc} (run with --debug for the traceback)",
              file=sys.stderr)
        return 1
    if code == 130:  # typer turns KeyboardInterrupt into exit code 130, silently
        common.stop_children()
        print("interrupted: nothing half-written was left behind", file=sys.stderr)
    return int(code or 0)


def run() -> None:
    """The process entry point (``freewing``, ``python -m freewing``): exit with :func:`main`'s
    code; after an interrupt at once, without the interpreter's teardown (seconds under load
    with NumPy, Numba and matplotlib loaded), since nothing is left to write: its workers are
    ended (:func:`freewing.cli.common.stop_children`) and every file is written atomically."""
    import os

    try:
        code = main()
    except SystemExit as exc:  # a command's own exit (reproduce's after an interrupt)
        code = exc.code if isinstance(exc.code, int) else 1
    if code == 130:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)
    sys.exit(code)


def _run(args: list[str]):
    """Run the app; on any failure remove the ``--out`` folders it created and left empty."""
    from . import common

    common.CREATED.clear()
    try:
        code = app(args=args, standalone_mode=False, prog_name="freewing")
    except BaseException:
        common.remove_unused_folders()
        raise
    common.remove_unused_folders()  # those still empty: a failure, or nothing written
    return code


def _interrupted(exc: BaseException) -> bool:
    """True if a KeyboardInterrupt is among the causes of ``exc``."""
    seen = set()
    while exc is not None and id(exc) not in seen:
        if isinstance(exc, KeyboardInterrupt):
            return True
        seen.add(id(exc))
        exc = exc.__cause__ or exc.__context__
    return False
