"""freewing: flight dynamics of free-wing aircraft (SI units, radians; n in g).

The workflow, one call each (``import freewing as fw``)::

    ac = fw.Aircraft.reference()          # config: a validated aircraft (or .from_toml(file))
    model = fw.FreeWing(ac)               # model: the 7-DOF equations of motion, compiled
    tr = fw.trim(model, airspeed=150.0)   # trim: the steady flight condition (fw.TrimResult)
    lin = fw.linearize(model, tr)         # linearize: a python-control StateSpace about trim
    fw.modes(lin)                         # modes: eigenmotions, named (fw.Mode)
    fw.step_response(model, tr)           # steps: nonlinear and linear (paper Figs. 4, 5)
    fw.simulate(model, tr.state, 10.0)    # simulate: nonlinear, DOPRI5 (fw.SimulationResult)
    fw.Stepper(model, tr).step(1 / 400)   # stepper: one step at a time, with sensors (SITL)
    fw.run_scenario("zero-g")             # scenarios: the paper's reduced-g trajectories
    fw.fly_mission(fw.MissionSpec())      # mission: a whole parabola from level flight and back
    fw.gust_encounter()                   # gusts: one fw.Dryden turbulence field, three aircraft
    fw.gust_models(ac)                    # gusts: transfer functions, PSDs, variances (Fig. 10)
    fw.run_campaign(fw.CampaignSpec(...), folder)  # campaigns: Monte Carlo, resumable
    fw.run_weather(fw.WeatherSpec(...), folder)    # campaigns: the mission's weather availability
    fw.sweep(...), fw.optimize(...)       # design: grid sweeps and optimisation
    fw.reproduce()                        # report: the paper's whole study as one HTML page

Controllers: ``fw.AlphaController``, ``fw.NzController`` (paper Table 2); beyond the paper
``fw.StateSpaceController`` (any order, scheduled, a ``controller.json`` file; flown with the
aircraft's actuators and sensors by ``fw.simulate(..., controllers=[ctrl])`` and every command's
``--controller FILE``, docs/control.md). Errors: every error
the toolkit raises is a ``fw.FreewingError`` (``fw.ConfigError``, ``fw.TrimError``, ...).
Command line: ``freewing --help``. Every name is imported on first use, so ``import freewing``
stays fast and never runs SymPy.

Rooms (sub-packages and modules), lowest first; a room imports only from rooms below it
(tests/test_layers.py checks every import, also those inside functions)::

    errors -> quantities -> io -> store -> progress -> plotting -> environment -> validation
    -> config -> equations -> aerodynamics -> core -> model -> control -> simulation -> analysis
    -> synthesis -> scenarios -> campaigns -> claims -> rendering -> study -> report -> design
    -> bridges -> cli -> __main__

The report is four rooms, one job each: ``claims`` (what the paper says and how each claim is
judged: a new claim touches only this room), ``rendering`` (the HTML page and the figures),
``study`` (the stages with their cache, the results tree, the readings) and ``report`` (one
run of ``freewing reproduce``, written into its folder in one step).

The package itself (this file) holds only ``__version__`` and the lazy exports; any room may
read ``__version__`` from it.
"""

from __future__ import annotations

import importlib

__version__ = "0.1.0"

#: Public name -> the module that defines it (imported on first access).
_EXPORTS = {
    # errors
    "FreewingError": "freewing.errors",
    "ConfigError": "freewing.errors",
    "TrimError": "freewing.analysis.trim",
    # configuration and model
    "Aircraft": "freewing.config",
    "FreeWing": "freewing.model",
    "Inputs": "freewing.model",
    "STATE_NAMES": "freewing.model",
    # environment
    "Dryden": "freewing.environment",
    "isa": "freewing.environment",
    # control
    "AlphaController": "freewing.control",
    "NzController": "freewing.control",
    "with_wing_damping": "freewing.control",
    "StateSpaceController": "freewing.control",
    "DesignPoint": "freewing.control",
    "ControllerError": "freewing.control",
    # simulation
    "simulate": "freewing.simulation",
    "SimulationResult": "freewing.simulation",
    "EndConditions": "freewing.simulation",
    "Stepper": "freewing.simulation.stepper",
    # analysis
    "trim": "freewing.analysis",
    "TrimResult": "freewing.analysis",
    "linearize": "freewing.analysis",
    "longitudinal": "freewing.analysis",
    "modes": "freewing.analysis",
    "Mode": "freewing.analysis",
    "step_response": "freewing.analysis",
    "StepResponse": "freewing.analysis",
    "free_and_fixed": "freewing.analysis",
    "gust_models": "freewing.analysis",
    "GustModels": "freewing.analysis",
    "variance_table": "freewing.analysis",
    # synthesis: controller design for gust rejection (issue 26)
    "generalized_plant": "freewing.synthesis",
    "GeneralizedPlant": "freewing.synthesis",
    # scenarios, and beyond the paper the whole parabolic mission
    "fly_mission": "freewing.scenarios",
    "MissionSpec": "freewing.scenarios",
    "MissionResult": "freewing.scenarios",
    "run_scenario": "freewing.scenarios",
    "run_cases": "freewing.scenarios",
    "reduced_g_metrics": "freewing.scenarios",
    "gust_encounter": "freewing.scenarios",
    # campaigns
    "CampaignSpec": "freewing.campaigns",
    "CampaignResult": "freewing.campaigns",
    "run_campaign": "freewing.campaigns",
    "summarize": "freewing.campaigns",
    "load_rows": "freewing.campaigns",
    "WeatherSpec": "freewing.campaigns",
    "run_weather": "freewing.campaigns",
    # report
    "reproduce": "freewing.report",
    # design
    "Design": "freewing.design",
    "Study": "freewing.design",
    "sweep": "freewing.design",
    "optimize": "freewing.design",
    "parse_grid": "freewing.design",
    "parse_bounds": "freewing.design",
}

__all__ = sorted(_EXPORTS) + ["__version__"]


def __getattr__(name: str):
    try:
        module = _EXPORTS[name]
    except KeyError:
        raise AttributeError(f"module 'freewing' has no attribute {name!r}") from None
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__():
    return __all__
