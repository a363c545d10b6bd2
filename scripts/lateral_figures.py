"""The lateral controllers' figures of docs/lateral.md ("Lateral controllers for the reduced-g
arc"): the linear closed loop's roots against the open lateral modes, and the n_y settling
after a 3 m/s sideslip disturbance on the zero-g arc and in level flight.

Run from the repository root: ``python scripts/lateral_figures.py``.
"""

from __future__ import annotations

import numpy as np

from freewing.analysis.lateral_modes import closed_lateral_loop
from freewing.analysis.linearize import linearize
from freewing.analysis.study import free_and_fixed
from freewing.config import Aircraft
from freewing.control.lateral import SideForceController, WingsLevelController
from freewing.scenarios.reduced_g import setup
from freewing.simulation import simulate

LATERAL = (SideForceController(), WingsLevelController())


def settled(run, limit: float = 0.01) -> float:
    """Time (s) after which |n_y| stays within ``limit`` g."""
    bad = np.flatnonzero(np.abs(run["n_y"]) > limit)
    return 0.0 if bad.size == 0 else float(run.time[bad[-1]])


def main() -> None:
    (free, t_free), (fixed, t_fixed) = free_and_fixed(Aircraft.reference(), 150.0)
    closed, lat = closed_lateral_loop(linearize(free, t_free), *LATERAL)
    print("closed-loop roots (1/s):", np.round(np.linalg.eigvals(closed.A), 3))
    print("open lateral modes (1/s):", np.round(np.linalg.eigvals(lat.A), 3))

    zg = setup("zero-g")
    x0 = zg.x0.copy()
    x0[8] = 3.0
    loops = zg.controllers("alpha+nz")
    on = simulate(zg.model, x0, 15.0, dt=0.002, controllers=loops + LATERAL, inputs=zg.inputs,
                  method="rk4")  # fmt: skip
    off = simulate(zg.model, x0, 15.0, dt=0.002, controllers=loops, inputs=zg.inputs,
                   method="rk4")  # fmt: skip
    late = on.time > 5.0
    print(f"zero-g arc: n_y within 0.01 g after {settled(on):.3f} s with the lateral loops, "
          f"{settled(off):.3f} s without; max |n_y| after 5 s {np.abs(on['n_y'][late]).max():.3g}"
          f" g; bank at 15 s {on['phi'][-1]:.3g} rad with, {off['phi'][-1]:.3g} rad without")
    for name, (model, trim) in (("free", (free, t_free)), ("fixed", (fixed, t_fixed))):
        x = trim.state.copy()
        x[8] = 3.0
        on = simulate(model, x, 10.0, dt=0.002, controllers=LATERAL, inputs=trim.inputs,
                      method="rk4")  # fmt: skip
        off = simulate(model, x, 10.0, dt=0.002, inputs=trim.inputs, method="rk4")
        print(f"{name} wing, level flight: settles in {settled(on):.3f} s with the loops, "
              f"{settled(off):.3f} s without")


if __name__ == "__main__":
    main()
