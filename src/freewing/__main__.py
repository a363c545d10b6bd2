"""``python -m freewing`` runs the command line."""

from .cli import run

run()
