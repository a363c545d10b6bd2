"""The ``freewing`` command line (typer + rich).

Every command prints one clear line and exits non-zero on bad input; ``--debug`` shows the
Python traceback instead.
"""

from __future__ import annotations

import sys

from . import (  # noqa: F401  (each registers)
    analysis_cmd,
    config_cmd,
    design_cmd,
    equations_cmd,
    gust_cmd,
    simulate_cmd,  # noqa: F401
)
from .app import app


def main(argv: list[str] | None = None) -> int:
    """Console-script entry point."""
    from ..errors import FreewingError

    args = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in args
    if debug:
        args.remove("--debug")
    try:
        app(args=args, standalone_mode=False, prog_name="freewing")
    except FreewingError as exc:
        if debug:
            raise
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted: nothing half-written was left behind", file=sys.stderr)
        return 130
    except Exception as exc:  # click usage errors and unexpected failures
        import click

        if isinstance(exc, click.exceptions.Exit):
            return exc.exit_code
        if isinstance(exc, click.ClickException):
            exc.show()
            return exc.exit_code
        if isinstance(exc, click.exceptions.Abort):
            print("aborted", file=sys.stderr)
            return 130
        if debug:
            raise
        print(f"error: {type(exc).__name__}: {exc} (run with --debug for the traceback)",
              file=sys.stderr)
        return 1
    return 0
