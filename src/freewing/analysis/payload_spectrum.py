"""The wing's mechanical effect on the payload's acceleration in the reduced-g arc (paper sec. I,
issue 2: "influence of the mechanical wing-fuselage interaction on the acceleration level of
the payload").

The aircraft is trimmed at the entry of a reduced-g arc (airspeed V, flight-path angle
gamma = theta0, load factor n = g_level: a push-over, q = (n - cos gamma) g / V, fuselage
alpha = 0, the free wing's hinge moment and the elevator held at their trim values) and its
longitudinal motion is linearized there, frozen: valid above the phugoid, whose slow
gravity terms change along the arc, so spectra and variances are taken from
:data:`LOW_EDGE` rad/s up. Three configurations (:data:`CONFIGURATIONS`), uncontrolled so that
the mechanics alone is compared:

- ``locked``: the wing locked at its arc trim deflection (no wing mode);
- ``free``: the free wing with the paper's extra hinge damping (``damping_factor`` x its
  aerodynamic damping, sec. IV.B: x20);
- ``free-undamped``: the free wing with its aerodynamic hinge damping only.

Excitation: Dryden u and w gusts (the paper's L = 300 m, sigma = 1 m/s), the tail seeing
them tau = l / V later (:class:`freewing.analysis.spectra.GustModels`).

The payload at x (m, fuselage axes from the fuselage cg, on the x axis) feels
n_z(x) = n_z(0) + x q_dot / g0 (rigid fuselage: the z part of q_dot x r; the centripetal
q^2 x acts along x), so H_nz(x) = H_nz(0) + x j omega H_q / g0 and the n_z variance over a band
is the quadratic A + 2 B x + C x^2 in x (sum over the two gust components), least at
x* = -B / C (:func:`position_moments`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..aerodynamics.parameters import AERO_INDEX
from ..control import with_wing_damping
from ..core.rhs import G0
from ..environment.turbulence import Dryden
from ..model import FreeWing
from .linearize import linearize, longitudinal
from .modes import find, modes
from .spectra import GUSTS, GustModels, closed_loop
from .trim import trim

CONFIGURATIONS = ("locked", "free", "free-undamped")
#: Lower edge (rad/s) of the band where the frozen linearization of the arc holds.
LOW_EDGE = 1.0
#: Upper edge of the integrals (rad/s): the Dryden input and the responses are negligible there.
HIGH_EDGE = 1000.0
#: The wing-mode band: this range times the wing mode's natural frequency.
WING_BAND = (0.8, 1.25)
#: Frequency grid of the integrals (rad/s).
GRID = np.logspace(np.log10(LOW_EDGE), np.log10(HIGH_EDGE), 6001)


@dataclass(frozen=True)
class ArcModels:
    """Linear models at one arc entry: ``models`` (GustModels of :data:`CONFIGURATIONS`, outputs
    n_z and q at the fuselage cg), wing-mode natural frequency (rad/s, free-undamped and free)
    and the arc condition (g_level g, gamma rad, airspeed m/s)."""

    models: GustModels
    wing_frequency: dict
    g_level: float
    gamma: float
    airspeed: float
    _moments: dict = field(default_factory=dict, repr=False, compare=False)

    def transfer(self, configuration: str, gust: str, x: float, omega) -> np.ndarray:
        """H (g per m/s) from the ``gust`` component to n_z of a payload at x (m)."""
        w = np.asarray(omega, float)
        h0 = self.models.transfer(configuration, gust, "n_z", w)
        hq = self.models.transfer(configuration, gust, "q", w)
        return h0 + x * 1j * w * hq / G0

    def psd(self, configuration: str, x: float, omega) -> np.ndarray:
        """One-sided n_z PSD (g^2 s/rad) of a payload at x, u and w gusts together."""
        w = np.asarray(omega, float)
        return sum(np.abs(self.transfer(configuration, g, x, w)) ** 2
                   * self.models.turbulence.psd(g, w) for g in GUSTS)  # fmt: skip

    def band(self, name: str) -> tuple[float, float]:
        """(from, to) rad/s of "all" (:data:`LOW_EDGE` .. :data:`HIGH_EDGE`) or "wing"."""
        if name == "all":
            return LOW_EDGE, HIGH_EDGE
        w = self.wing_frequency["free-undamped"]
        return WING_BAND[0] * w, WING_BAND[1] * w

    def position_moments(self, configuration: str, band: str = "all") -> tuple[float, ...]:
        """(A, B, C) of var n_z(x) = A + 2 B x + C x^2 (g^2, g^2/m, g^2/m^2) over a band."""
        if (configuration, band) in self._moments:
            return self._moments[configuration, band]
        lo, hi = self.band(band)
        w = GRID[(GRID >= lo) & (GRID <= hi)]
        A = B = C = 0.0
        for g in GUSTS:
            s = self.models.turbulence.psd(g, w)
            h0 = self.models.transfer(configuration, g, "n_z", w)
            hd = 1j * w * self.models.transfer(configuration, g, "q", w) / G0
            A += np.trapezoid(np.abs(h0) ** 2 * s, w)
            B += np.trapezoid(np.real(np.conj(h0) * hd) * s, w)
            C += np.trapezoid(np.abs(hd) ** 2 * s, w)
        self._moments[configuration, band] = (float(A), float(B), float(C))
        return self._moments[configuration, band]

    def variance(self, configuration: str, x=0.0, band: str = "all"):
        """n_z variance (g^2) of a payload at x (m; scalar or array) over a band."""
        A, B, C = self.position_moments(configuration, band)
        x = np.asarray(x, float)
        return A + 2.0 * B * x + C * x**2

    def best_position(self, configuration: str, band: str = "all") -> float:
        """x* (m) where the payload's n_z variance over the band is least."""
        _, B, C = self.position_moments(configuration, band)
        return -B / C


def arc_models(aircraft, g_level: float, gamma: float, airspeed: float = 150.0,
               altitude: float = 0.0, damping_factor: float = 20.0, length: float = 300.0,
               sigma: float = 1.0) -> ArcModels:
    """The three linear models of the module docstring at one arc entry."""
    free = FreeWing(aircraft)
    tf = trim(free, airspeed=airspeed, altitude=altitude, alpha=0.0, gamma=gamma,
              load_factor=g_level)  # fmt: skip
    locked = free.fixed_wing(tf.wing_deflection)
    tl = trim(locked, airspeed=airspeed, altitude=altitude, alpha=None, gamma=gamma,
              load_factor=g_level)  # fmt: skip
    damped = with_wing_damping(free, damping_factor, tf.state, tf.inputs)
    inputs = ["u_gust", "w_gust", "u_gust_tail", "w_gust_tail"]
    outputs = ["n_z", "q"]
    lin = {"locked": linearize(locked, tl), "free": linearize(damped, tf),
           "free-undamped": linearize(free, tf)}  # fmt: skip
    systems = {k: closed_loop(longitudinal(v), [], inputs, outputs) for k, v in lin.items()}
    wing = {k: find(modes(lin[k], airspeed), "wing").natural_frequency
            for k in ("free", "free-undamped")}  # fmt: skip
    delay = free.arrays.ap[AERO_INDEX["downwash_arm"]] / airspeed
    turb = Dryden(length_scale=length, sigma=sigma, airspeed=airspeed)
    return ArcModels(GustModels(systems, float(delay), turb), wing, float(g_level),
                     float(gamma), float(airspeed))
