"""The README's Python examples run, and what they print is what the report says (issue 22):
each block of "## Python API" is executed as a user would paste it, its printed numbers are
read back from stdout and compared with results.json of one ``reproduce`` run (the session's
``reproduced`` folder); the numbers the README's prose states are recomputed."""

from __future__ import annotations

import contextlib
import io
import math
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FLOAT = r"[-+]?\d+\.?\d*(?:[eE][-+]?\d+)?"


def readme() -> str:
    return (ROOT / "README.md").read_text(encoding="utf-8")


def python_blocks() -> list[str]:
    section = readme().split("## Python API", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"```python\n(.+?)```", section, re.S)


def run_block(code: str) -> list[str]:
    """Execute ``code`` in a fresh namespace; its stdout, line by line."""
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, "README.md", "exec"), {"__name__": "__readme__"})
    return out.getvalue().splitlines()


def value(leaf) -> float:
    return leaf["value"] if isinstance(leaf, dict) else leaf


@pytest.fixture(scope="module")
def results(reproduced):
    import json

    return json.loads((reproduced / "results.json").read_text(encoding="utf-8"))


@pytest.fixture(scope="module")
def printed():
    blocks = python_blocks()
    assert len(blocks) == 2, "the README's Python API section has two examples"
    assert run_block(blocks[0])  # mechanics only: it runs and prints
    return run_block(blocks[1])


def test_the_trim_printed_is_the_reports(printed, results):
    ours = [float(x) for x in printed[0].split()]
    trim = results["trim"]["free"]
    paper = [value(trim[k]) for k in ("hinge_moment", "elevator", "thrust", "wing_deflection")]
    assert ours == pytest.approx(paper, rel=1e-9)


def test_the_modes_printed_are_the_reports(printed, results):
    rows = {}
    for line in printed:
        m = re.match(rf"(.+?)\s+zeta\s+({FLOAT})\s+omega0\s+({FLOAT}) rad/s", line)
        if m:
            rows[m.group(1).strip()] = (float(m.group(2)), float(m.group(3)))
    import freewing as fw

    report = {m["name"]: m for m in results["modes"]["free"]}
    labels = {fw.Mode(name, 0, 0, 0, 0, None, None, ()).label: name for name in report}
    assert {"short period", "wing mode", "speed divergence"} <= set(rows)
    for label, (zeta, omega0) in rows.items():
        mode = report[labels[label]]
        assert zeta == pytest.approx(value(mode["damping"]), abs=6e-4)
        assert omega0 == pytest.approx(value(mode["natural_frequency"]), abs=6e-4)


def test_the_stability_printed_is_the_speed_divergence(printed, results):
    line = next(x for x in printed if x.startswith(("False", "True")))
    assert line.startswith("False unstable at the start")
    doubles = float(re.search(rf"doubles in ({FLOAT}) s", line).group(1))
    assert f"doubles in {round(doubles):d} s" in readme()  # the comment beside the print
    # the report's speed divergence at the trim itself; the step moves the linearization
    # point (the elevator 0.005 rad down), which slows it
    (div,) = [m for m in results["modes"]["free"] if m["name"] == "speed_divergence"]
    assert 1.0 < doubles / -value(div["time_to_half"]) < 1.5


def test_the_zero_g_rms_printed_is_the_reports(printed, results):
    floats = [x for x in printed if re.fullmatch(FLOAT, x.strip())]
    case = results["trajectories"]["zero-g"]["cases"]["alpha+nz"]
    assert float(floats[0]) == pytest.approx(value(case["rms_deviation_late_g"]), rel=1e-6)


def test_the_turbulence_sigma_printed_is_the_reports(printed, results):
    sigma, stable = printed[-1].split()
    report = value(results["gust_encounter"]["cases"]["free+alpha"]["std_n_z_g"])
    # the same seed and u, w field; the README samples at 100 Hz, the report at 800 Hz
    assert float(sigma) == pytest.approx(report, rel=5e-3)
    assert stable == "True"


def test_the_undamped_case_the_readme_describes():
    """"+0.41 ± 35.6j 1/s (amplitude doubling every 1.7 s)": the alpha loop on the model without
    added hinge damping, linearized as simulate() flies it."""
    import freewing as fw
    from freewing.simulation.simulate import prepare
    from freewing.simulation.stability import start_eigenvalues

    m = re.search(rf"wing mode at ({FLOAT}) ± ({FLOAT})j 1/s \(amplitude doubling every\s+"
                  rf"({FLOAT}) s\)", readme())  # fmt: skip
    assert m, "the README states the undamped case's wing mode"
    model = fw.FreeWing(fw.Aircraft.reference())
    tr = fw.trim(model, airspeed=150.0)
    run = prepare(model, tr.state, 60.0, None, (fw.AlphaController(),), tr.inputs)
    (lam,) = start_eigenvalues(run.y0, run.cfg)
    assert float(m.group(1)) == pytest.approx(lam.real, abs=0.005)
    assert float(m.group(2)) == pytest.approx(lam.imag, abs=0.05)
    assert float(m.group(3)) == pytest.approx(math.log(2) / lam.real, abs=0.05)


def test_the_equations_doc_states_the_reference_sweep():
    import freewing as fw

    text = (ROOT / "docs" / "equations.md").read_text(encoding="utf-8")
    m = re.search(r"shipped reference aircraft follows section IV.A \(Λ = (\d+)°", text)
    assert m and float(m.group(1)) == fw.Aircraft.reference().hinge.sweep_deg
