"""Eigenmotions of a linear model: eigenvalue, damping ratio, undamped natural frequency,
period, time to half (or double) amplitude, and a name found from the eigenvector.

Definitions (e.g. Etkin & Reid, *Dynamics of Flight*, sec. 4.2; Mulder et al., ch. 9): for an
eigenvalue lambda = n + j w, omega_0 = |lambda|, zeta = -n / |lambda|, period P = 2 pi / |w|,
T_1/2 = ln 2 / (-n) (for n < 0; for n > 0 the time to double, reported negative).

Naming: each eigenvector is measured in physically comparable units: speed change u/V, angle of
attack w/V, sideslip v/V and the attitude angles theta, phi, psi and the hinge angle theta_w
(rates are lambda times these and add nothing). A mode is lateral when v/V, phi, psi dominate;
lateral oscillatory = dutch_roll, fast real = roll_subsidence, slow real = spiral. A
longitudinal oscillation is the wing mode when the hinge angle relative to the fuselage
dominates and the fuselage angles are small; the phugoid when the speed change dominates the
angle of attack; else the short period. A real longitudinal root is a subsidence when it decays
and a divergence when it grows (speed, pitch or wing: ``speed_divergence``, ...; Etkin & Reid
sec. 6.2); a growing oscillation keeps its name and is flagged (:attr:`Mode.unstable`, "(unstable)"
in its label). Zero eigenvalues of the position and heading
integrators are removed first: states whose column of A is zero (x, y, psi: the equations do
not depend on position and heading) only add zero eigenvalues. Altitude z stays (the density
gradient couples it weakly) but is not used for naming, except for a mode that is nothing else.
With the unsteady aerodynamic reading the lag states (``lag_*``, angles in rad) are measured
by their largest member; a mode that they dominate (more than twice every other measure) is an
aerodynamic lag mode, ``aero_lag`` (the Wagner and Küssner poles, near -b_i 2V/c).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import control
import numpy as np

#: Zero eigenvalues below this magnitude (1/s) are integrators (position, heading).
ZERO_EIG = 1e-6

#: The modes' names in words, for tables and figures (:attr:`Mode.label`).
MODE_LABELS = {"short_period": "short period", "phugoid": "phugoid", "wing": "wing mode",
               "dutch_roll": "Dutch roll", "roll_subsidence": "roll subsidence",
               "spiral": "spiral", "wing_subsidence": "wing subsidence",
               "speed_subsidence": "speed subsidence", "pitch_subsidence": "pitch subsidence",
               "altitude": "altitude (neutral)", "neutral": "neutral",
               "speed_divergence": "speed divergence", "pitch_divergence": "pitch divergence",
               "wing_divergence": "wing divergence", "aero_lag": "aerodynamic lag"}  # fmt: skip
#: The modes that make up the phugoid: the oscillation, or the real roots it splits into (as
#: for the free wing of the reference aircraft, whose lift is held by the hinge balance).
PHUGOID_MODES: tuple[str, ...] = ("phugoid", "speed_subsidence", "speed_divergence")


@dataclass(frozen=True)
class Mode:
    """One eigenmotion (a complex pair counts once, with its positive-imaginary member).

    Eigenvalue 1/s, natural_frequency rad/s, period s (None if not oscillatory), time_to_half s
    (negative: time to double; None if neutral); dominant: the three largest of the eigenvector's
    measures (speed u/V, alpha w/V, beta v/V, theta, phi, psi, theta_w, z/V, lag).
    """

    name: str
    eigenvalue_real: float
    eigenvalue_imag: float
    damping: float
    natural_frequency: float
    period: float | None
    time_to_half: float | None
    dominant: tuple[str, ...]

    @property
    def unstable(self) -> bool:
        """The mode grows (eigenvalue real part > :data:`ZERO_EIG`)."""
        return self.eigenvalue_real > ZERO_EIG

    @property
    def label(self) -> str:
        """The name in words ("short period", "Dutch roll", "speed divergence"),
        :data:`MODE_LABELS`; "(unstable)" added to a growing mode not named a divergence."""
        text = MODE_LABELS.get(self.name, self.name.replace("_", " "))
        return f"{text} (unstable)" if self.unstable and "divergence" not in text else text

    def as_dict(self, keys=None) -> dict:
        """The fields as a dict (all, or ``keys`` in that order)."""
        d = asdict(self)
        d["dominant"] = list(self.dominant)
        return d if keys is None else {k: d[k] for k in keys}


def _measures(lin: control.StateSpace, vec: np.ndarray, airspeed: float) -> dict:
    labels = lin.state_labels
    m = {}
    for name, key, scale in (("speed", "u", airspeed), ("alpha", "w", airspeed),
                             ("beta", "v", airspeed), ("theta", "theta", 1.0),
                             ("phi", "phi", 1.0), ("psi", "psi", 1.0),
                             ("theta_w", "theta_w", 1.0), ("z", "z", airspeed)):  # fmt: skip
        m[name] = abs(vec[labels.index(key)]) / scale if key in labels else 0.0
    lags = [abs(v) for v, k in zip(vec, labels, strict=True) if k.startswith("lag_")]
    m["lag"] = max(lags, default=0.0)
    return m


def _name(lam: complex, meas: dict) -> str:
    lateral = meas["beta"] + meas["phi"] + meas["psi"]
    longitudinal = meas["speed"] + meas["alpha"] + meas["theta"] + meas["theta_w"]
    oscillatory = abs(lam.imag) > 1e-9
    if abs(lam) < ZERO_EIG:
        return "altitude" if meas["z"] > lateral + longitudinal else "neutral"
    if meas["lag"] > 2.0 * max(v for k, v in meas.items() if k != "lag"):
        return "aero_lag"
    if lateral > longitudinal:
        if oscillatory:
            return "dutch_roll"
        return "roll_subsidence" if abs(lam) > 1.0 else "spiral"
    if longitudinal < 1e-6 * meas["z"]:
        return "altitude"
    fuselage = max(meas["alpha"], meas["theta"], meas["speed"])
    if oscillatory:
        if meas["theta_w"] > 2.0 * fuselage:
            return "wing"
        return "phugoid" if meas["speed"] > meas["alpha"] else "short_period"
    kind = "divergence" if lam.real > ZERO_EIG else "subsidence"
    if meas["theta_w"] > 2.0 * fuselage:
        return f"wing_{kind}"
    return f"speed_{kind}" if meas["speed"] > meas["alpha"] else f"pitch_{kind}"


def modes(lin: control.StateSpace, airspeed: float | None = None) -> list[Mode]:
    """The eigenmotions of ``lin`` sorted by natural frequency (high first); ``airspeed`` (m/s)
    scales velocity components (default: 150 m/s, or the trim airspeed if the caller knows it)."""
    V = 150.0 if airspeed is None else float(airspeed)
    keep = list(range(lin.nstates))
    while True:  # drop pure integrators, repeatedly (psi only feeds x and y)
        sub = np.abs(lin.A[np.ix_(keep, keep)])
        col = sub.max(axis=0)
        new = [k for k, c in zip(keep, col, strict=True) if c > 1e-9 * col.max()]
        if new == keep:
            break
        keep = new
    names = [lin.state_labels[i] for i in keep]
    lin = control.ss(lin.A[np.ix_(keep, keep)], np.zeros((len(keep), 1)),
                     np.zeros((1, len(keep))), 0.0, states=names)  # fmt: skip
    eigvals, eigvecs = np.linalg.eig(lin.A)
    out = []
    for lam, vec in zip(eigvals, eigvecs.T, strict=True):
        if lam.imag < -1e-12:
            continue
        n, w = float(lam.real), float(abs(lam.imag)) if abs(lam.imag) > 1e-12 else 0.0
        wn = math.hypot(n, w)
        meas = _measures(lin, vec, V)
        top = sorted(meas, key=meas.get, reverse=True)[:3]
        out.append(
            Mode(
                name=_name(complex(n, w), meas),
                eigenvalue_real=n,
                eigenvalue_imag=w,
                damping=-n / wn if wn > ZERO_EIG else float("nan"),
                natural_frequency=wn,
                period=2 * math.pi / w if w > 0 else None,
                time_to_half=math.log(2) / -n if abs(n) > ZERO_EIG else None,
                dominant=tuple(top),
            )
        )
    return sorted(out, key=lambda m: -m.natural_frequency)


def find(mode_list: list[Mode], name: str) -> Mode:
    """The mode called ``name`` (the first, i.e. fastest, if there are several)."""
    for m in mode_list:
        if m.name == name:
            return m
    raise KeyError(f"no {name!r} mode among {[m.name for m in mode_list]}")
