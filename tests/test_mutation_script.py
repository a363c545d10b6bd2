"""scripts/mutation.py's hand-made mutations must point at code that exists: each one's text
occurs exactly once in its file (issue 30: those of core/aero.py had rotted)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import freewing

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = Path(freewing.__file__).resolve().parent


def test_every_listed_mutation_finds_its_text_once():
    spec = importlib.util.spec_from_file_location("mutation", ROOT / "scripts" / "mutation.py")
    mutation = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mutation)
    for path, before, after, what in mutation.LISTED:
        text = (PACKAGE / path).read_text()
        assert text.count(before) == 1, (path, what)
        assert before != after
