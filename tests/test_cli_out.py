"""Issue 11: one rule for every command's ``--out``: the folder is created, and checked to be
writable before any work; a folder that cannot be written is a usage error (exit 2) with one
line, before the command imports its models."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from freewing.cli import main

#: Each command with --out, with arguments that keep a real run short.
COMMANDS = {
    "modes": ["modes"],
    "step": ["step", "--t-final", "1"],
    "simulate": ["simulate", "zero-g", "--t-final", "1"],
    "gust": ["gust", "--t-final", "1"],
    "psd": ["psd"],
    "montecarlo": ["montecarlo", "zero-g", "--runs", "1", "--t-final", "1", "--serial",
                   "--no-progress"],
    "sweep": ["sweep", "--param", "sweep=0", "--no-sensitivity", "--no-progress"],
    "optimize": ["optimize", "--var", "hinge_x=0.1:0.3", "--maxiter", "1", "--no-progress"],
    "reproduce": ["reproduce"],
}


def test_every_command_with_out_is_covered():
    from freewing.cli.app import app

    with_out = set()
    for cmd in app.registered_commands:
        import inspect

        if "out" in inspect.signature(cmd.callback).parameters:
            with_out.add(cmd.name or cmd.callback.__name__)
    assert with_out == set(COMMANDS)


@pytest.mark.parametrize("name", sorted(set(COMMANDS) - {"reproduce"}))
def test_out_is_created(name, tmp_path, capsys):
    """A missing --out, two levels deep, is created and the command's files land in it
    (``reproduce`` into a missing folder: tests/test_reproduce.py)."""
    out = tmp_path / "new" / "deeper"
    assert main([*COMMANDS[name], "--out", str(out)]) == 0
    written = [p.name for p in out.iterdir() if not p.name.startswith(".")]
    assert written, name
    assert not [p for p in out.iterdir() if p.name.startswith(".freewing-probe")]


def test_a_bad_aircraft_file_stops_before_out_is_created(tmp_path, capsys):
    out = tmp_path / "never"
    for args in COMMANDS.values():
        assert main([*args, "--out", str(out), "--config", str(tmp_path / "missing.toml")]) == 2
        assert "missing.toml" in capsys.readouterr().err
    assert not out.exists()


def test_unwritable_out_fails_first_for_every_command(tmp_path):
    """--out below a regular file (cannot be created, even by root) or naming a file: exit 2,
    one line naming --out, and none of the models was imported (no work began)."""
    blocker = tmp_path / "a-file"
    blocker.write_text("x")
    cases = {name: [*args, "--out", str(blocker / "sub")] for name, args in COMMANDS.items()}
    cases["modes, --out a file"] = [*COMMANDS["modes"], "--out", str(blocker)]
    code = ("import contextlib, io, json, sys\n"
            "from freewing.cli import main\n"
            f"cases = {cases!r}\n"
            "res = {}\n"
            "for name, args in cases.items():\n"
            "    err = io.StringIO()\n"
            "    with contextlib.redirect_stderr(err):\n"
            "        res[name] = [main(args), err.getvalue()]\n"
            "heavy = [m for m in ('freewing.model', 'freewing.simulation', 'numba', 'matplotlib')"
            " if m in sys.modules]\n"
            "print(json.dumps({'results': res, 'heavy': heavy}))\n")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       timeout=300, check=True)  # fmt: skip
    d = json.loads(p.stdout)
    for name, (rc, err) in d["results"].items():
        assert rc == 2, (name, err)
        assert err.startswith("error: --out ") and err.count("\n") == 1, (name, err)
    assert d["heavy"] == []
