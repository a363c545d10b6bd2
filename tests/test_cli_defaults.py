"""Issue 29: one default, defined once. Every option of a command that is also a parameter of
the API call behind it (same name) has the API's default, or None, meaning "the API's
default" (the command then passes nothing for it), or its help says why it differs ("differs
from the API's ..."). A default defined in two places drifts:
``freewing montecarlo`` once flew 1/800 s steps while ``CampaignSpec`` flew 1/50 s."""

from __future__ import annotations

import dataclasses
import enum
import inspect

import pytest
import typer.main

import freewing as fw
from freewing.cli.app import app

#: command path -> the API calls whose parameters its options set.
TARGETS = {
    "trim": lambda: [fw.trim],
    "modes": lambda: [fw.trim],
    "step": lambda: [fw.step_response],
    "simulate": lambda: [fw.run_scenario],
    "gust": lambda: [fw.gust_encounter],
    "psd": lambda: [fw.gust_models],
    "variance": lambda: [fw.gust_models],
    "montecarlo": lambda: [fw.CampaignSpec, fw.run_campaign],
    "mission": lambda: [fw.MissionSpec],
    "mission plan": lambda: [_plan(), fw.MissionSpec],
    "mission weather": lambda: [fw.WeatherSpec, _campaign_mission(), fw.run_weather],
    "mission availability": lambda: [_availability()[0], _availability()[1](),
                                     _availability()[2]],
    "sweep": lambda: [fw.Study, fw.sweep],
    "optimize": lambda: [fw.Study, fw.optimize],
    "sitl": lambda: [_ardupilot(), fw.Stepper],
}
#: Options that are the command line's own (how it shows things), not the computation's.
UI_OPTIONS = {"config", "json_out", "out", "progress", "figures", "full_rate"}


def _plan():
    from freewing.scenarios.mission_plan import plan

    return plan


def _availability():
    from freewing.campaigns.availability import (
        AvailabilitySpec,
        availability_mission,
        run_availability,
    )

    return AvailabilitySpec, availability_mission, run_availability


def _ardupilot():
    from freewing.bridges.ardupilot import ArduPilotBackend

    return ArduPilotBackend


def _campaign_mission():
    from freewing.campaigns.weather_spec import campaign_mission

    return campaign_mission()


def _api_defaults(target) -> dict:
    if dataclasses.is_dataclass(target):  # a class or an instance (its values are the defaults)
        if isinstance(target, type):
            return {f.name: f.default for f in dataclasses.fields(target)
                    if f.default is not dataclasses.MISSING}
        return {f.name: getattr(target, f.name) for f in dataclasses.fields(target)}
    return {n: p.default for n, p in inspect.signature(target).parameters.items()
            if p.default is not inspect.Parameter.empty}


def _commands(group=None, path=()):
    group = group or typer.main.get_command(app)
    for name, sub in group.commands.items():
        yield " ".join((*path, name)), sub
        if hasattr(sub, "commands"):
            yield from _commands(sub, (*path, name))


def _same(cli, api) -> bool:
    if isinstance(cli, enum.Enum):
        cli = cli.value
    if isinstance(api, tuple) and cli == "all":  # a selection: "all" is the API's full tuple
        return len(api) > 0
    if isinstance(api, tuple) and isinstance(cli, str):
        return tuple(float(v) for v in cli.split(",")) == tuple(float(v) for v in api)
    if isinstance(api, float | int) and isinstance(cli, float | int):
        return float(cli) == float(api)
    return cli == api


COMMANDS = dict(_commands())


@pytest.mark.parametrize("path", sorted(TARGETS))
def test_cli_default_is_the_api_default(path):
    api = {}
    for target in reversed(TARGETS[path]()):  # the first target named wins a shared name
        api.update(_api_defaults(target))
    checked, wrong = 0, []
    for p in COMMANDS[path].params:
        if p.name in UI_OPTIONS or p.name not in api or p.default is None:
            continue
        checked += 1
        if not _same(p.default, api[p.name]) and "differs from the API" not in (p.help or ""):
            wrong.append(f"--{p.name.replace('_', '-')}: CLI {p.default!r}, API "
                         f"{api[p.name]!r}")
    assert not wrong, f"freewing {path}: " + "; ".join(wrong)
    assert checked, f"freewing {path}: no option shares a name with its API call"


def test_every_command_with_integration_options_is_mapped():
    """A new command that exposes a computation's parameter joins :data:`TARGETS`."""
    unmapped = [path for path, c in COMMANDS.items() if not hasattr(c, "commands")
                and path not in TARGETS and {p.name for p in c.params} & {
                    "dt", "gust_dt", "t_final", "runs", "sigma", "seed", "rtol"}]
    assert not unmapped, unmapped


def test_montecarlo_passes_the_api_step_when_not_given(tmp_path, monkeypatch):
    """``--dt`` and ``--gust-dt`` left out: the campaign flies CampaignSpec's defaults."""
    from typer.testing import CliRunner

    from freewing.campaigns import campaign

    seen = {}

    def fake_run(spec, folder, **kw):
        seen["spec"] = spec
        raise SystemExit(0)

    monkeypatch.setattr(campaign, "run_campaign", fake_run)
    monkeypatch.setattr(fw.campaigns, "run_campaign", fake_run, raising=False)
    CliRunner().invoke(app, ["montecarlo", "level", "--runs", "2", "--control", "none",
                             "--out", str(tmp_path / "mc")])
    spec = seen["spec"]
    assert (spec.dt, spec.gust_dt) == (fw.CampaignSpec.dt, fw.CampaignSpec.gust_dt)
