"""Reduced-gravity scenarios of the paper (sec. IV.B): zero-g and partial-g trajectories with
the paper's controllers, their quality metrics, the wing-fuselage interaction experiment and the
figures."""

from .figures import plot_cases
from .interaction import wing_interaction_study
from .metrics import reduced_g_metrics, wing_interaction_nz
from .reduced_g import CASES, SCENARIOS, entry_pitch, run_cases, run_scenario, setup

__all__ = [
    "CASES",
    "SCENARIOS",
    "entry_pitch",
    "plot_cases",
    "reduced_g_metrics",
    "run_cases",
    "run_scenario",
    "setup",
    "wing_interaction_nz",
    "wing_interaction_study",
]
