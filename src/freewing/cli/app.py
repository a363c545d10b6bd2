"""Command definitions. Heavy modules are imported inside the commands, so ``freewing --help``
stays fast."""

from __future__ import annotations

from pathlib import Path

import typer

app = typer.Typer(
    name="freewing",
    help="Flight dynamics of free-wing aircraft (SI units; angles in rad unless marked _deg).",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


@app.callback()
def _root(
    debug: bool = typer.Option(False, "--debug", help="Show Python tracebacks on errors."),
) -> None:
    """Flight dynamics of free-wing aircraft."""


@app.command()
def equations(
    latex: Path | None = typer.Option(None, "--latex", help="Write the equations as LaTeX."),
    regenerate: bool = typer.Option(
        False, "--regenerate", help="Rewrite the generated module from the derivation."
    ),
) -> None:
    """Derive the equations of motion symbolically, check the generated code, export LaTeX."""
    from .equations_cmd import run

    run(latex=latex, regenerate=regenerate)
