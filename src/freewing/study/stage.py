"""What every stage of ``freewing reproduce`` is made of: a :class:`Stage` (one cached unit of
work) returning a :class:`StageResult`, the model options a study runs with that are not part
of the aircraft (:data:`OPTIONS`, :func:`resolve_options`, :func:`model_of`), and
:func:`rendered`, which turns a stage's matplotlib figures into the bytes it caches. The
paper's stages are :mod:`freewing.study.stages`, the free-wing concept's
:mod:`freewing.study.concept_stages`.
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from ..claims.paper import CONDITIONS

#: Simulated time of each reduced-gravity case (s; the paper's Figs. 7, 8 span about 30 s).
TRAJECTORY_DURATION = 30.0
#: Model options of a study that are not part of the aircraft file, with their defaults (the
#: paper's; None: from :data:`freewing.claims.paper.CONDITIONS`): hinge damping added as a
#: multiple of the wing's aerodynamic damping (sec. IV.B), and the alpha controller's
#: measurement ("inertial" or "air", :class:`freewing.control.AlphaController`).
OPTIONS = {"damping_factor": None, "alpha_measurement": "inertial"}


@dataclass
class StageResult:
    """data: picklable numbers and arrays; figures: name -> {"png": bytes, "svg": bytes} (the
    Fig. 9 figure comes from :func:`freewing.scenarios.turbulence.plot_gust_encounter`, PNG only);
    files: name (under ``data/``) -> bytes of a time-series or spectrum file."""

    data: dict
    figures: dict = field(default_factory=dict)
    files: dict = field(default_factory=dict)


@dataclass(frozen=True)
class Stage:
    """One cached unit of work: ``title`` is shown in the progress display."""

    name: str
    title: str
    params: dict
    compute: Callable[..., StageResult]


def rendered(figures: dict) -> dict:
    """{name: {"png": bytes, "svg": bytes}} of matplotlib figures (closed afterwards)."""
    from ..rendering.figures import save

    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name, fig in figures.items():
            paths = save(fig, Path(tmp) / name, formats=("png", "svg"))
            out[name] = {p.suffix[1:]: p.read_bytes() for p in paths}
    return out


def model_of(aircraft, options: dict | None = None) -> dict:
    """What a study's model is, in the words its criteria and captions use: the options of
    :func:`stages` and the aircraft's aerodynamic-model options."""
    o = resolve_options(options)
    return {"damping_factor": o["damping_factor"], "alpha_measurement": o["alpha_measurement"],
            "wing_pitch_damping": aircraft.aerodynamic_model.wing_pitch_damping,
            "compressibility": aircraft.aerodynamic_model.compressibility,
            "sweep_deg": aircraft.hinge.sweep_deg, "mac": aircraft.wing.mac,
            "body_cm0": aircraft.body.cm0}  # fmt: skip


def resolve_options(options: dict | None) -> dict:
    """The options of :func:`freewing.study.stages.stages` with the defaults filled in; raises
    ValueError for an unknown one."""
    unknown = set(options or {}) - set(OPTIONS)
    if unknown:
        raise ValueError(f"stages: unknown option(s) {sorted(unknown)}; known: {list(OPTIONS)}")
    return {**OPTIONS, "damping_factor": CONDITIONS["damping_factor"].value,
            **(options or {})}
