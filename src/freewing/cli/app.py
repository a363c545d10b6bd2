"""The typer application. Each command lives in its own ``*_cmd.py`` module, which registers
itself on :data:`app`; :mod:`freewing.cli` imports them all. Heavy modules are imported inside
the commands, so ``freewing --help`` stays fast."""

from __future__ import annotations

import typer

app = typer.Typer(
    name="freewing",
    help="Flight dynamics of free-wing aircraft (SI units; angles in rad unless marked _deg).",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,  # help texts print literally: units such as [m/s] stay visible
)


@app.callback()
def _root(
    debug: bool = typer.Option(False, "--debug", help="Show Python tracebacks on errors."),
) -> None:
    """Flight dynamics of free-wing aircraft."""
from . import mission_cmd  # noqa: E402,F401  (registers ``freewing mission``)
