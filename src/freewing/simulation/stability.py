"""Whether a run is stable: the closed loop linearized at its start, and how the run ended.

A run is flagged (:class:`Stability`) when

- *unstable at the start*: the Jacobian of the whole closed loop (plant, servo, sensor and
  controller states: :func:`freewing.simulation.loop.augmented_rhs`) at the initial state, in
  still air with the held controls, has an eigenvalue with real part above
  :data:`GROWTH_RATE_FLOOR`; a central finite difference of the compiled right-hand side (the
  linearization of the simulated system itself, independent of
  :func:`freewing.analysis.linearize`, which tests/test_stability.py compares it with). On a
  steady flight path (a trim, also with a control step applied: the translational
  accelerations below :data:`STEADY_ACCELERATION`) every such eigenvalue counts. A run that
  starts off it (the paper's injection into a reduced-g arc, where gravity decelerates the
  aircraft at ~0.9 g0; a manoeuvre) has no stability of its own, and
  the frozen Jacobian's slow real roots are the arc's kinematics (speed and flight path
  changing under gravity), not a mode: there only growing oscillations faster than
  :data:`FROZEN_FREQUENCY` count (short-period and wing-mode band, where the arc changes
  slowly over a period; the reading of frozen-time eigenvalues, e.g. Khalil, *Nonlinear
  Systems*, 3rd ed., sec. 9.6, slowly varying systems);
- or *diverged*: the run ended because its state blew up (non-finite state, the step budget
  used up or the step fell below its floor), or, unstable at the start, it ended early at an
  envelope limit (ground, airspeed, attitude or angle-of-attack limits).

A growth rate sigma = Re(lambda) > 0 doubles the mode's amplitude every ln 2 / sigma s
(Etkin & Reid, *Dynamics of Flight*, 3rd ed., sec. 6.2: "time to double").
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..core.aero import N_DIAG
from ..core.rhs import G0, OUTPUTS
from . import loop
from .events import REASONS

#: Growth rates (1/s) at or below this count as neutral: a doubling slower than ln 2 / 1e-3
#: = 693 s, longer than any flight the toolkit flies, and within the finite difference's
#: resolution of the neutral position, heading and integrator states.
GROWTH_RATE_FLOOR = 1e-3
#: A start is on a steady flight path when |(du, dv, dw)/dt| in still air is at most this
#: (m/s^2): 0.1 g0 (an elevator step of the paper gives 0.18 m/s^2, the injection into the
#: zero-g arc 9.3 m/s^2).
STEADY_ACCELERATION = 0.1 * G0
#: Off a steady flight path, only growing oscillations above this frequency (rad/s) count.
FROZEN_FREQUENCY = 1.0
#: End reasons that mean the state blew up.
BLOW_UP = ("non-finite", "step-budget", "step-size")
#: End reasons of the envelope: a divergence when the run was unstable at the start.
ENVELOPE = ("ground", "atmosphere", "airspeed", "fuselage-alpha", "wing-alpha", "theta_w")


@dataclass(frozen=True)
class Stability:
    """The stability of one run.

    unstable_eigenvalues: eigenvalues (1/s) of the closed loop linearized at the initial state
    with real part > :data:`GROWTH_RATE_FLOOR`, fastest growth first (one of each complex
    pair, the one with positive imaginary part); diverged: the run's state blew up, or it was
    unstable at the start and ended early at an envelope limit (module docstring); reason: one
    line saying why it is not stable ("" when stable); duration: the run's planned duration
    (s), against which :attr:`verdict` tells a fast instability from a slow divergence."""

    unstable_eigenvalues: tuple[complex, ...] = field(default=())
    diverged: bool = False
    reason: str = ""
    duration: float | None = None

    @property
    def verdict(self) -> str:
        """"stable", "diverged", "unstable" (an amplitude doubles within the run's duration)
        or "slow divergence" (unstable, but slower: doubling takes longer than the run)."""
        if self.diverged:
            return "diverged"
        if not self.unstable_eigenvalues:
            return "stable"
        fastest = math.log(2.0) / self.unstable_eigenvalues[0].real
        slow = self.duration is not None and fastest > self.duration
        return "slow divergence" if slow else "unstable"

    @property
    def unstable_at_start(self) -> bool:
        """The closed loop linearized at the initial state has an unstable eigenvalue."""
        return bool(self.unstable_eigenvalues)

    @property
    def stable(self) -> bool:
        """Neither unstable at the start nor diverged."""
        return not (self.unstable_at_start or self.diverged)

    def as_dict(self) -> dict:
        """JSON-ready: stable, diverged, unstable_at_start, reason, and per unstable eigenvalue
        its real and imaginary parts (1/s) and time to double (s)."""
        return {"stable": self.stable, "verdict": self.verdict, "diverged": self.diverged,
                "unstable_at_start": self.unstable_at_start, "reason": self.reason,
                "duration_s": self.duration,
                "unstable_eigenvalues": [
                    {"real_1_s": lam.real, "imag_1_s": lam.imag,
                     "time_to_double_s": math.log(2.0) / lam.real}
                    for lam in self.unstable_eigenvalues]}  # fmt: skip

    @classmethod
    def from_dict(cls, d: dict | None) -> Stability | None:
        """The inverse of :meth:`as_dict` (None passes through)."""
        if d is None:
            return None
        lams = tuple(complex(e["real_1_s"], e["imag_1_s"]) for e in d["unstable_eigenvalues"])
        return cls(lams, bool(d["diverged"]), str(d["reason"]), d.get("duration_s"))


#: The units of :meth:`Stability.as_dict` (for a command's "units" map).
STABILITY_UNITS = {"real_1_s": "1/s", "imag_1_s": "rad/s", "time_to_double_s": "s"}


def describe_eigenvalues(lams, duration: float | None = None) -> str:
    """"+0.413 ± 35.59j 1/s (an oscillation, its amplitude doubles in 1.68 s), ..." for unstable
    eigenvalues; a doubling slower than ``duration`` (s) says so."""
    parts = []
    for lam in lams:
        double = math.log(2.0) / lam.real
        slow = (f", longer than the run's {duration:.3g} s"
                if duration is not None and double > duration else "")  # fmt: skip
        if abs(lam.imag) > 0.0:
            parts.append(f"{lam.real:+.4g} ± {abs(lam.imag):.4g}j 1/s (an oscillation, its "
                         f"amplitude doubles in {double:.3g} s{slow})")  # fmt: skip
        else:
            parts.append(f"{lam.real:+.4g} 1/s (a divergence, doubles in {double:.3g} s{slow})")
    return "; ".join(parts)


def closed_loop_jacobian(y0, cfg, t: float = 0.0) -> np.ndarray:
    """(n, n) Jacobian d(dy/dt)/dy of the closed loop at (t, y0) over the whole augmented state
    (n = len(y0); the states of a loop that is off have zero rates, hence zero eigenvalues), by
    central differences with step 1e-6 max(1, |y_i|) (SI units)."""
    n = len(y0)
    dy, ctrl = np.empty(n), np.empty(loop.N_CTRL)
    diag, out = np.zeros(N_DIAG), np.empty(len(OUTPUTS))

    def f(y):
        loop.augmented_rhs(t, y, cfg, dy, ctrl, diag, out)
        return dy.copy()

    J = np.empty((n, n))
    for i in range(n):
        h = 1e-6 * max(1.0, abs(float(y0[i])))
        yp, ym = np.array(y0, dtype=np.float64), np.array(y0, dtype=np.float64)
        yp[i] += h
        ym[i] -= h
        J[:, i] = (f(yp) - f(ym)) / (2.0 * h)
    return J


def still_air(cfg) -> tuple:
    """The closed-loop configuration ``cfg`` without its gust record (the held wind kept)."""
    return (*cfg[:2], np.zeros((0, 3)), *cfg[3:])


def steady_start(y0, cfg) -> bool:
    """Whether y0 starts the closed loop ``cfg`` on a steady flight path
    (:data:`STEADY_ACCELERATION`)."""
    dy = np.empty(len(y0))
    code = loop.augmented_rhs(0.0, np.array(y0, dtype=np.float64), cfg, dy,
                              np.empty(loop.N_CTRL), np.zeros(N_DIAG), np.empty(len(OUTPUTS)))
    return code == 0 and float(np.linalg.norm(dy[7:10])) <= STEADY_ACCELERATION


def start_eigenvalues(y0, cfg) -> tuple[complex, ...]:
    """The unstable eigenvalues (:class:`Stability`) of the closed loop ``cfg`` at (0, y0) in
    still air (off a steady path only the oscillations above :data:`FROZEN_FREQUENCY`); () if
    the Jacobian is not finite there (the run then ends at once with its own reason)."""
    calm = still_air(cfg)
    J = closed_loop_jacobian(y0, calm)
    if not np.all(np.isfinite(J)):
        return ()
    lams = np.linalg.eigvals(J)
    grow = (lams.real > GROWTH_RATE_FLOOR) & (lams.imag >= 0.0)
    if not steady_start(y0, calm):
        grow &= lams.imag > FROZEN_FREQUENCY
    lams = lams[grow]
    return tuple(complex(v) for v in lams[np.argsort(-lams.real)])


def judge(lams, end: str, t_end: float, t_final: float) -> Stability:
    """The :class:`Stability` of a run with unstable start eigenvalues ``lams``
    (:func:`start_eigenvalues`) that ended at t_end (s) of t_final for the reason ``end`` (a
    name of :data:`freewing.simulation.events.REASONS`; the mission's spellings with a space,
    "step budget", are read alike)."""
    lams = tuple(lams)
    end_code = end.replace(" ", "-")
    early = t_end < t_final * (1.0 - 1e-9)
    diverged = end_code in BLOW_UP or (bool(lams) and early and end_code in ENVELOPE)
    parts = []
    if lams:
        parts.append("unstable at the start: the closed loop linearized at t = 0 has "
                     + describe_eigenvalues(lams, t_final))
    if diverged:
        parts.append(f"diverged: the run ended at t = {t_end:.4g} s ({end})")
    return Stability(lams, diverged, "; ".join(parts), float(t_final))


def assess(y0, cfg, reason: int, t_end: float, t_final: float) -> Stability:
    """:func:`judge` of a run started at y0 with the closed-loop configuration cfg
    (:func:`freewing.simulation.simulate.prepare`, not yet changed by a manoeuvre schedule)
    that ended at t_end (s) of t_final with reason code ``reason``
    (:data:`freewing.simulation.events.REASONS`)."""
    return judge(start_eigenvalues(y0, cfg), REASONS[reason], t_end, t_final)
