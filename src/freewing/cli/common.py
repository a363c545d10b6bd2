"""Helpers shared by the commands: loading the aircraft, printing JSON."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from ..io import json_safe

CONFIG_OPTION = typer.Option(
    None, "--config", help="Aircraft TOML file (default: the shipped reference aircraft)."
)
JSON_OPTION = typer.Option(False, "--json", help="Print machine-readable JSON (SI units, rad).")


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


def print_json(obj) -> None:
    """Print strict JSON (NaN/inf become null)."""
    typer.echo(json.dumps(json_safe(obj), indent=2, allow_nan=False))


def console():
    """A rich console that prints text literally (units like "[N m]" are not markup)."""
    from rich.console import Console

    return Console(markup=False)
