"""Designs as controller files: each shipped design is written through
:class:`freewing.control.statespace.StateSpaceController` (INTERFACES.md section 4), the
recommended one also as ``controller.json``; a schedule over design points is one file with
several points (interpolated in airspeed and n_set by the controller itself)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from ..errors import FreewingError

#: The file every other command takes with ``--controller``.
RECOMMENDED_FILE = "controller.json"


def controller_of(result, design, aero_model: str = "quasi-steady"):
    """The :class:`StateSpaceController` of ``design`` (a :class:`freewing.synthesis.study.
    Design`) at the design point of ``result``, its verdict in ``meta``."""
    from ..control.statespace import StateSpaceController

    s = design.summary(result.bound_cost)
    meta = {"method": design.method, "sigma_nz_g": s["sigma_nz"], "sigma_nx_g": s["sigma_nx"],
            "bound_sigma_nz_g": result.bound_rms["payload_n_z"],
            "cost_over_bound": s["cost_over_bound"], "margins": s["margins"],
            "limits_use": s["limits_use"], "settings": s["settings"],
            "turbulence": "Dryden L = 300 m, sigma = 1 m/s",
            "plant": result.plant.settings, "issue": 26}  # fmt: skip
    return StateSpaceController.from_statespace(
        design.controller, name=design.name, aircraft=result.plant.aircraft, trim=result.trim,
        aero_model=aero_model, meta=meta)


def write_designs(result, folder: Path, aero_model: str = "quasi-steady") -> dict[str, Path]:
    """Write every shipped design of ``result`` as ``FOLDER/<name>.json`` and the recommended
    one also as ``FOLDER/controller.json``; {name: path}. Raises FreewingError (nothing
    written) if no design is shipped."""
    if result.recommended is None:
        reasons = "; ".join(f"{d.name}: {d.reason}" for d in result.designs.values())
        raise FreewingError(f"no design meets the margins and limits, none written ({reasons})")
    ctrls = {name: controller_of(result, d, aero_model)
             for name, d in result.designs.items() if d.shipped}
    folder = Path(folder)
    out = {}
    for name, c in ctrls.items():
        out[name] = c.to_file(folder / f"{name}.json")
    out["controller"] = ctrls[result.recommended].to_file(folder / RECOMMENDED_FILE)
    return out


def margins_of_file(aircraft, path=None, aero_model: str = "quasi-steady") -> dict:
    """The linear verdict of a controller file on the generalized plant of ``aircraft`` at its
    first design point: stability, sigma(n_z), the disk margins at each loop break (each with
    ``met``: at least 6 dB / 35 deg). ``path`` None: the recommended design, designed now.
    Raises the controller file's own errors (wrong aircraft, malformed) and
    :class:`SignalMismatchError` if it reads or drives a signal the plant has not."""
    from .study import design_point, plants
    from .verdicts import REQUIRED_GAIN_MARGIN_DB, REQUIRED_PHASE_MARGIN_DEG, verdict

    if path is None:
        res = design_point(aircraft, designs=("lqg-preview",))
        d = res.designs["lqg-preview"]
        name, K, gp = d.name, d.controller, res.plant
    else:
        from ..control.statespace import StateSpaceController

        ctrl = StateSpaceController.from_file(path, aircraft, aero_model)
        p = ctrl.points[0]
        _, gp, _ = plants(aircraft, p.airspeed, p.n_set, p.altitude, ctrl.aero_model)
        K = ctrl.state_space()
        name = ctrl.name
        for kind, have, need in (("measurement", gp.measurements, ctrl.measurements),
                                 ("command", gp.controls, ctrl.commands)):  # fmt: skip
            missing = [s for s in need if s not in have]
            if missing:
                raise SignalMismatchError(
                    f"{path}: {kind}(s) {', '.join(missing)} not in the longitudinal plant "
                    f"(it has {', '.join(have)})")
    v = verdict(gp, K)
    doc = v.as_dict()
    for m in doc["margins"].values():
        g = m["gain_margin_db"]
        m["met"] = (g is None or g >= REQUIRED_GAIN_MARGIN_DB) and \
            m["phase_margin_deg"] >= REQUIRED_PHASE_MARGIN_DEG
    return {"name": name, "controller": None if path is None else str(path),
            "sigma_nz": doc["rms"]["payload_n_z"], **doc}


class SignalMismatchError(FreewingError):
    """A controller whose measurements or commands are not signals of the plant."""


def write_schedule(points, aircraft, folder: Path, name: str = "lqg-preview-scheduled",
                   aero_model: str = "quasi-steady") -> Path:
    """Write the schedule ``points`` (:func:`freewing.synthesis.study.schedule`) as one
    controller file ``FOLDER/<name>.json``, each point's verdict in ``meta["points"]``."""
    from ..control.statespace import StateSpaceController

    per_point = [{"airspeed": p.trim.airspeed, "n_set": p.trim.load_factor,
                  "stable": p.verdict.stable, "sigma_nz_g": p.verdict.rms["payload_n_z"],
                  "margins_met": p.verdict.margins_met} for p in points]  # fmt: skip
    ctrls = [StateSpaceController.from_statespace(p.controller, name=name, aircraft=aircraft,
                                                  trim=p.trim, aero_model=aero_model)
             for p in points]  # fmt: skip
    sched = StateSpaceController.schedule(ctrls, name=name)
    sched = replace(sched, meta={**sched.meta, "method": "robust LQG at each point",
                                 "points": per_point, "issue": 26})
    return sched.to_file(Path(folder) / f"{name}.json")
