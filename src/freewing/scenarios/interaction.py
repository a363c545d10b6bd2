"""Wing-fuselage interaction in the payload acceleration (paper sec. I, issue 2).

The payload n_z is computed from the full multibody state and its derivative, so it contains
the reaction of the wing swinging about its hinge. This experiment shows that contribution by
flying the same scenario case with and without the extra mechanical hinge damping and with the
wing mode excited by an initial hinge rate s0, and reporting the micro-g metrics together with
the wing-motion part of n_z (:func:`freewing.scenarios.metrics.wing_interaction_nz`).
"""

from __future__ import annotations

from .reduced_g import run_scenario

#: Metrics reported per variant.
COLUMNS: tuple[str, ...] = (
    "settling_time_s", "quasi_steady_time_s", "rms_deviation_late_g", "peak_deviation_late_g",
    "wing_interaction_peak_g", "wing_interaction_rms_late_g",
)  # fmt: skip


def wing_interaction_study(name: str = "zero-g", control: str = "alpha+nz",
                           initial_s: float = 0.5, damping_factor: float = 20.0,
                           **options) -> list[dict]:
    """Rows ``{"variant", "damping_factor", "initial_s", *COLUMNS}`` for: the paper's damping,
    no extra damping, and both with the wing mode excited by s0 = ``initial_s`` rad/s.
    ``options`` go to :func:`freewing.scenarios.run_scenario`."""
    rows = []
    for label, k, s0 in (
        (f"x{damping_factor:g} hinge damping", damping_factor, 0.0),
        ("no extra hinge damping", 0.0, 0.0),
        (f"x{damping_factor:g} hinge damping, s0 = {initial_s:g} rad/s", damping_factor,
         initial_s),
        (f"no extra hinge damping, s0 = {initial_s:g} rad/s", 0.0, initial_s),
    ):  # fmt: skip
        m = run_scenario(name, control=control, damping_factor=k, initial_s=s0, **options).metrics
        rows.append({"variant": label, "damping_factor": k, "initial_s": s0,
                     **{c: m[c] for c in COLUMNS}})  # fmt: skip
    return rows
