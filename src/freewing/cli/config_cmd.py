"""``freewing init``: a commented copy of the reference aircraft as a starting point."""

from __future__ import annotations

from pathlib import Path

import typer

from ..errors import FreewingError
from ..io import atomic_write_text
from .app import app


@app.command()
def init(
    file: Path = typer.Argument(..., help="Aircraft TOML file to write."),
    force: bool = typer.Option(False, "--force", help="Overwrite an existing file."),
    aircraft: str = typer.Option("reference", "--aircraft",
                                 help="Shipped aircraft to copy: reference or table1-swept."),
) -> None:
    """Write a commented copy of a shipped aircraft (SI units, degrees in *_deg keys)."""
    from ..config.aircraft import reference_text

    if file.is_dir():
        raise FreewingError(f"{file}: is a folder; give the name of the aircraft file to write")
    if file.exists() and not force:
        raise FreewingError(f"{file}: exists; use --force to overwrite it")
    text = reference_text(aircraft)
    atomic_write_text(file, text)
    typer.echo(f"wrote {file}")
