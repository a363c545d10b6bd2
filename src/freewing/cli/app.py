"""The typer application. Each command lives in its own ``*_cmd.py`` module, which registers
itself on :data:`app`; :mod:`freewing.cli` imports them all. Heavy modules are imported inside
the commands, so ``freewing --help`` stays fast."""

from __future__ import annotations

import typer
from typer.core import TyperGroup

#: Order of the commands in ``freewing --help``: the workflow, from an aircraft file to the
#: report. Commands not listed follow, in the order they were registered.
WORKFLOW = ("init", "equations", "trim", "modes", "step", "simulate", "mission", "gust", "psd",
            "variance", "montecarlo", "sweep", "optimize", "reproduce")  # fmt: skip


class _WorkflowGroup(TyperGroup):
    def list_commands(self, ctx) -> list[str]:
        names = super().list_commands(ctx)
        rank = {n: i for i, n in enumerate(WORKFLOW)}
        return sorted(names, key=lambda n: (rank.get(n, len(WORKFLOW)), names.index(n)))

    def get_command(self, ctx, name):
        """The command, with the one validation table attached to its options
        (:func:`freewing.cli.checks.install`)."""
        from .checks import install

        command = super().get_command(ctx, name)
        if command is not None:
            install(command)
        return command


app = typer.Typer(
    name="freewing",
    cls=_WorkflowGroup,
    help="Flight dynamics of free-wing aircraft (SI units; angles in rad unless marked _deg). "
    "Commands in the order of the workflow: aircraft file, equations, trim and modes, "
    "responses and trajectories, gusts, campaigns, design studies, the whole report.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,  # help texts print literally: units such as [m/s] stay visible
)


def _version(value: bool) -> None:
    if value:
        from .. import __version__

        typer.echo(f"freewing {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    debug: bool = typer.Option(False, "--debug", help="Show Python tracebacks on errors."),
    strict: bool = typer.Option(False, "--strict", help="Plausibility warnings about the "
                                "aircraft file (geometry, inertia) become errors."),
    version: bool = typer.Option(False, "--version", is_eager=True, callback=_version,
                                 help="Print the version and exit."),
) -> None:
    """Flight dynamics of free-wing aircraft."""
