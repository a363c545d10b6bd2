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


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_out_is_created_before_any_work(name, tmp_path, capsys):
    """A missing --out (two levels deep) exists before the command reads its aircraft file
    (which is missing here, so the command stops right after)."""
    out = tmp_path / "new" / "deeper"
    args = [*COMMANDS[name], "--out", str(out), "--config", str(tmp_path / "missing.toml")]
    assert main(args) == 2
    assert "missing.toml" in capsys.readouterr().err
    assert out.is_dir()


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


def test_modes_and_step_write_into_a_new_folder(tmp_path, capsys):
    out = tmp_path / "figs" / "here"
    assert main([*COMMANDS["modes"], "--out", str(out)]) == 0
    assert main([*COMMANDS["step"], "--out", str(out)]) == 0
    names = {p.name for p in out.iterdir()}
    assert {"modes.png", "modes.svg", "step_elevator.png", "step_elevator.svg"} <= names
    assert not [n for n in names if n.startswith(".freewing-probe")]
