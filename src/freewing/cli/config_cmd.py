"""``freewing init``: a commented copy of the reference aircraft as a starting point."""

from __future__ import annotations

import re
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
    """Write a commented copy of a shipped aircraft (SI units, degrees in *_deg keys), named
    after the file (mine.toml: name = "mine")."""
    from ..config.aircraft import reference_text

    if file.is_dir():
        raise FreewingError(f"{file}: is a folder; give the name of the aircraft file to write")
    if file.exists() and not force:
        raise FreewingError(f"{file}: exists; use --force to overwrite it")
    atomic_write_text(file, named(reference_text(aircraft), file.stem))
    typer.echo(f"wrote {file}")


def named(text: str, name: str) -> str:
    """The aircraft file ``text`` with its top-level ``name`` set to ``name`` (the first
    ``name = ...`` line before any table; comments kept)."""
    head, sep, rest = text.partition("\n[")
    line = f"name = {_toml_string(name)}"
    new, n = re.subn(r"^name\s*=.*$", lambda _: line, head, count=1, flags=re.M)
    if n == 0:
        new = f"{line}\n{head}"
    return new + sep + rest


def _toml_string(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'
