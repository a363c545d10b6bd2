"""One rule for every ``--json`` (issue 22, item 7; freewing.cli.common.JSON_RULE): one JSON
object on stdout with a "units" map, the stability of every run flown, and no file written
unless ``--out`` is given (a campaign keeps its store, its state, in its folder). Also: the
old option spellings still work for one release, with a warning, and an interrupt ends the
command's worker processes. (``--out``: tests/test_cli_out.py.)"""

from __future__ import annotations

import json
import multiprocessing
import time

import pytest

from freewing.cli import main

#: command -> (arguments that keep it short, flies runs (a "stability" key), campaign folder)
COMMANDS = {
    "trim": (["trim"], False, None),
    "modes": (["modes"], False, None),
    "step": (["step", "--t-final", "1"], True, None),
    "simulate": (["simulate", "zero-g", "--t-final", "1"], True, None),
    "gust": (["gust", "--t-final", "1"], True, None),
    "psd": (["psd", "--no-progress"], False, None),
    "variance": (["variance"], False, None),
    "mission": (["mission"], True, None),
    "mission plan": (["mission", "plan", "--airspeed", "120", "--gamma-entry-deg", "20"],
                     False, None),
    "sweep": (["sweep", "--param", "sweep=0", "--no-sensitivity", "--no-progress"], False,
              None),
    "montecarlo": (["montecarlo", "zero-g", "--runs", "1", "--t-final", "1", "--serial",
                    "--no-progress"], False, "montecarlo-zero-g"),
}
SLOW = {
    "optimize": (["optimize", "--var", "hinge_x=0.1:0.3", "--maxiter", "1", "--no-progress"],
                 False, None),
}


def _params():
    yield from (pytest.param(k, *v, id=k) for k, v in COMMANDS.items())
    yield from (pytest.param(k, *v, id=k, marks=pytest.mark.slow) for k, v in SLOW.items())


@pytest.mark.parametrize("name, args, flies, store", list(_params()))
def test_every_json_follows_the_one_rule(name, args, flies, store, tmp_path, monkeypatch,
                                         capsys):
    monkeypatch.chdir(tmp_path)
    assert main([*args, "--json"]) == 0, capsys.readouterr().err
    doc = json.loads(capsys.readouterr().out)
    assert isinstance(doc, dict), name
    assert isinstance(doc.get("units"), dict) and doc["units"], name
    assert doc.get("files", []) == [], name
    left = sorted(p.name for p in tmp_path.iterdir())
    assert left == ([store] if store else []), (name, left)
    if flies:
        assert doc["stability"] and all(
            set(s) >= {"stable", "verdict", "reason", "unstable_eigenvalues"}
            for s in doc["stability"].values())  # fmt: skip


def test_json_with_out_writes_there_and_lists_the_files(tmp_path, capsys):
    out = tmp_path / "here"
    assert main(["step", "--t-final", "1", "--json", "--out", str(out)]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert sorted(doc["files"]) == sorted(str(p) for p in out.iterdir()) and doc["files"]


def test_the_json_help_states_the_rule():
    import typer.main

    from freewing.cli.app import app
    from freewing.cli.common import JSON_RULE

    def commands(group):
        for cmd in group.commands.values():
            yield cmd
            if hasattr(cmd, "commands"):
                yield from commands(cmd)

    helps = {cmd.name: p.help for cmd in commands(typer.main.get_command(app))
             for p in cmd.params if "--json" in p.opts}  # fmt: skip
    assert {"trim", "simulate", "montecarlo", "plan", "weather"} <= set(helps)
    assert all(h == JSON_RULE for h in helps.values()), helps


def test_old_spellings_work_with_a_warning(capsys):
    from freewing.cli.common import RENAMED_OPTIONS, renamed_options

    warned = []
    assert renamed_options(["simulate", "partial-g", "--g=0.38", "--sigmas", "1"],
                           warned.append) == ["simulate", "partial-g", "--target=0.38",
                                              "--sigma", "1"]  # fmt: skip
    assert len(warned) == 2 and all("deprecated" in w for w in warned)
    assert set(RENAMED_OPTIONS.values()) == {"--target", "--sigma", "--gamma-entry-deg",
                                              "--airspeed"}  # fmt: skip
    assert main(["simulate", "partial-g", "--g", "0.38", "--t-final", "1", "--json"]) == 0
    cap = capsys.readouterr()
    assert json.loads(cap.out)["g_level"] == 0.38
    assert "--g is deprecated" in cap.err and "use --target" in cap.err


def _sleep():
    time.sleep(60)


def test_an_interrupt_ends_the_worker_processes():
    """freewing.cli.common.stop_children: a pool's worker still running its task is ended (the
    interpreter would otherwise join it at exit: the 17-25 s after 'interrupted')."""
    from freewing.cli.common import stop_children

    child = multiprocessing.get_context("spawn").Process(target=_sleep)
    child.start()
    stop_children(grace=5.0)
    assert not child.is_alive() and child.exitcode is not None and child.exitcode < 0
