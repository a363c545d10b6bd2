"""Issue 11: the whole workflow from ``import freewing as fw``. The README's Python examples
run as written, every name they use comes from ``freewing`` alone, importing the package
is light (no SymPy), and the sub-packages export their functions (not modules)."""

from __future__ import annotations

import ast
import inspect
import re
import subprocess
import sys
from pathlib import Path

import pytest

import freewing as fw

ROOT = Path(__file__).resolve().parents[1]


def readme_examples() -> list[str]:
    return re.findall(r"```python\n(.+?)\n```", (ROOT / "README.md").read_text(), re.S)


def fw_names(code: str) -> set[str]:
    """Every ``fw.NAME`` in ``code``."""
    return {n.attr for n in ast.walk(ast.parse(code))
            if isinstance(n, ast.Attribute) and isinstance(n.value, ast.Name)
            and n.value.id == "fw"}  # fmt: skip


def test_readme_examples_import_only_freewing():
    examples = readme_examples()
    assert len(examples) >= 2
    for code in examples:
        tree = ast.parse(code)
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom):
                assert not (node.module or "").startswith("freewing"), ast.unparse(node)
            if isinstance(node, ast.Import):
                for a in node.names:
                    assert a.name in ("freewing", "numpy"), a.name
        for name in fw_names(code):
            assert name in fw.__all__, name
            exec(f"from freewing import {name}", {})


def test_readme_examples_run_as_written(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    for code in readme_examples():
        exec(compile(code, "README.md", "exec"), {"__name__": "readme"})


def test_every_export_resolves_and_is_documented():
    for name in fw.__all__:
        obj = getattr(fw, name)
        if callable(obj):
            assert inspect.getdoc(obj), f"fw.{name} has no docstring"
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        fw.nope  # noqa: B018


def test_issue_names_exist():
    for name in ("trim", "TrimError", "linearize", "modes", "simulate", "run_scenario", "Dryden",
                 "AlphaController", "NzController", "SimulationResult", "run_campaign",
                 "CampaignSpec", "reproduce"):
        assert name in fw.__all__


def test_import_is_light_and_never_runs_sympy():
    code = ("import sys; import freewing as fw; light = 'numba' not in sys.modules; "
            "fw.trim; fw.simulate; fw.run_scenario; fw.Dryden; "
            "print(light, 'sympy' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()
    assert out == ["True", "False"]


def test_subpackages_export_functions_not_modules():
    from freewing.analysis import linearize, modes, trim
    from freewing.report import reproduce
    from freewing.simulation import simulate

    for f in (trim, modes, linearize, simulate, reproduce):
        assert inspect.isfunction(f), f


def test_package_docstring_maps_the_workflow():
    doc = fw.__doc__
    for step in ("config", "model", "trim", "linearize", "modes", "simulate", "scenarios",
                 "gusts", "campaigns", "report"):
        assert step in doc
    positions = [doc.index(f"# {s}") for s in ("config", "model", "trim", "linearize",
                                               "simulate", "scenarios", "campaigns", "report")]
    assert positions == sorted(positions)


def test_version_everywhere(capsys):
    from importlib.metadata import version

    from freewing.cli import main

    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"freewing {fw.__version__}"
    assert version("freewing") == fw.__version__
