"""Reduced-gravity scenarios of the paper (sec. IV.B): zero-g and partial-g trajectories with
the paper's controllers, their quality metrics, the wing-fuselage interaction experiment, the
flight through one Dryden turbulence field (sec. IV.C, Fig. 9) and the figures."""

from .figures import plot_cases, reduced_g_figure
from .interaction import wing_interaction_study
from .metrics import reduced_g_metrics, wing_interaction_nz
from .reduced_g import CASES, SCENARIOS, entry_pitch, run_cases, run_scenario, setup
from .turbulence import (
    GUST_CASES,
    gust_encounter,
    gust_encounter_figure,
    gust_field,
    plot_gust_encounter,
)

__all__ = [
    "CASES",
    "GUST_CASES",
    "SCENARIOS",
    "entry_pitch",
    "gust_encounter",
    "gust_encounter_figure",
    "gust_field",
    "plot_cases",
    "plot_gust_encounter",
    "reduced_g_figure",
    "reduced_g_metrics",
    "run_cases",
    "run_scenario",
    "setup",
    "wing_interaction_nz",
    "wing_interaction_study",
]
