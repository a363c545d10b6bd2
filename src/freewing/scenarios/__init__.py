"""Reduced-gravity scenarios of the paper (sec. IV.B): zero-g and partial-g trajectories with
the paper's controllers, their quality metrics, the wing-fuselage interaction experiment, the
flight through one Dryden turbulence field (sec. IV.C, Fig. 9), the figures, and beyond the
paper the whole parabolic mission (:func:`fly_mission`, :class:`MissionSpec`)."""

from .figures import plot_cases, reduced_g_figure
from .interaction import wing_interaction_study
from .metrics import reduced_g_metrics, wing_interaction_nz
from .mission import MissionSpec
from .mission_flight import MissionResult
from .mission_flight import fly as fly_mission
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
    "MissionResult",
    "MissionSpec",
    "SCENARIOS",
    "entry_pitch",
    "fly_mission",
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
