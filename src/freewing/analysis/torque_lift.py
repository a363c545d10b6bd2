"""Does a constant hinge moment give a constant lift? (paper sec. IV.B)

The paper: "when the distance between the hinge axis and the aerodynamic center of the wing is
approximately constant, a constant torque input will generate a more or less constant wing
lift, and thus the desired specific acceleration". Two independent answers:

1. :class:`HingeBalance`, the quasi-static balance in closed form from the aircraft file alone
   (no multibody code). Three equations for the load factor n, the wing lift L (both halves)
   and the normal force Z_t of the tail, at fuselage angle of attack alpha, airspeed V, pitch
   rate q (moments positive nose-up, x forward, about the aircraft cg at x_G):

   - hinge (both halves, about the hinge axis; wing axes of the right half, lift arm
     d_ac = -x_ac,w behind the hinge, cg arm d_cg = -x_cg,w):
     ``M - d_ac (L cos a_w + D_w sin a_w) + z_ac (L sin a_w - D_w cos a_w) + qbar S cbar C_mac
     + m_W g d_cg cos(Gamma) cos(theta_w) n = 0``, theta_w = a_w - alpha. The last term is the
     *wing-weight term*: in the accelerating aircraft the wings (mass m_W, cg behind the
     hinge) weigh n g, so the hinge carries m_W g d_cg of nose-up moment per g;
   - normal force: ``m g n = Z_w + Z_t + Z_b``, with Z_w = L cos(Gamma) cos(alpha) + D_w
     sin(alpha) the wing's and Z_b = D_b sin(alpha) the body drag's share along -z_f;
   - pitch about the aircraft cg (steady rotation about a principal axis needs no moment):
     ``(x_ac - x_G) Z_w + (x_t - x_G) Z_t - x_G Z_b + M_b = 0`` (the body drag acts at the
     fuselage cg), M_b = qbar S cbar (C_m0 +
     C_m_alpha alpha + C_m_q q cbar / (2 V)) the body's moment; the elevator sets Z_t to this.

   With the body moment and the cg offset a = x_ac - x_G zero this gives exactly
   ``n = M / M1``, ``M1 = g (m d_ac - m_W d_cg)`` (Gamma = 0): the hinge moment per g
   (:attr:`HingeBalance.moment_per_g`) is the wing-lift term minus the wing-weight term, and
   a tail load Z_t adds d_ac Z_t / M1 to n (the difference amplifies it). Wing lift and drag
   follow the aircraft's linear model: C_L = a_w (a_w - alpha_0), C_D = C_D0 + k C_L^2
   (:func:`freewing.aerodynamics.estimation.resolve`). Approximations: the wing's positions
   along x_f taken at theta_w = 0 (an error of order theta_w^2 in the arms), the wing cg's z
   offset times n_x neglected, the wing's angle of attack and local airspeed without the
   pitch-rate part (q x / V), vertical offsets of thrust and drag from the cg neglected, pitch
   acceleration zero (quasi-static). The optional quasi-steady thin-airfoil wing damping
   (``aerodynamic_model.wing_pitch_damping = "thin-airfoil"``) is not in the balance: its
   pitch-rate moment about the hinge on a curved path (q = (n - 1) g / V) shifts the steady n
   of the reference aircraft by up to 0.04 g at 0 g, which only the nonlinear model shows.
   Sources: statics of the free wing about its hinge as in the paper sec. IV.B and Fig. 3;
   rigid-body moment balance, e.g. Etkin & Reid, *Dynamics of Flight*, sec. 2.3.

2. :func:`steady_load_factor`: the nonlinear model's steady flight at a fixed hinge moment
   (free wing, fuselage alpha held at 0 by the elevator, the paper's setting of that passage)
   or at a fixed elevator (the locked-wing twin, alpha free): the trim of
   :func:`freewing.analysis.trim.trim` on a path of constant curvature (q = (n - cos gamma)
   g / V) with the load factor n solved for by the secant method.

:func:`torque_lift_sweep` runs both over an airspeed range at the hinge moments g M0 and, for
the locked wing, at the elevators that give g at the reference airspeed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..core.rhs import G0
from ..environment.atmosphere import isa
from ..model import FreeWing
from .trim import TrimError, TrimResult, trim

#: Airspeeds of the steady sweep (m/s), the range of the paper's reduced-g arcs entered at
#: 150 m/s.
AIRSPEEDS = tuple(float(v) for v in np.arange(80.0, 181.0, 10.0))
#: Set-points of the sweep (g): the paper's zero-g and 0.38 g arcs and level flight.
G_LEVELS = (0.0, 0.38, 1.0)


def _xf(aircraft, point) -> float:
    """Fuselage x (m, from the fuselage cg) of a point given in right-wing axes, at theta_w = 0:
    the first row of R_z(Lambda) R_x(-Gamma) (paper Eq. 2, 3-1-2 rotation)."""
    L, G = aircraft.hinge.sweep, aircraft.hinge.dihedral
    x, y, z = point
    return aircraft.hinge.position[0] + math.cos(L) * x - math.sin(L) * (math.cos(G) * y
                                                                          + math.sin(G) * z)


@dataclass(frozen=True)
class HingeBalance:
    """The quasi-static hinge, force and pitch balance of the module docstring (SI units).

    mass, wing_mass (both halves), lift_arm d_ac and weight_arm d_cg (m, behind the hinge in
    wing axes), ac_height z_ac (m, wing axes), cos_dihedral; x_ac, x_tail, x_body: fuselage x
    (m) of the wing ac, the tail and the fuselage cg relative to the aircraft cg; area S, mac,
    and the coefficients wing_lift_slope (1/rad), zero_lift_angle (rad), wing_cd0,
    induced_drag_factor, cm_ac, body_cd0, cm0, cm_alpha (1/rad), cm_q; g (m/s^2).
    """

    mass: float
    wing_mass: float
    lift_arm: float
    weight_arm: float
    ac_height: float
    cos_dihedral: float
    x_ac: float
    x_tail: float
    x_body: float
    area: float
    mac: float
    wing_lift_slope: float
    zero_lift_angle: float
    wing_cd0: float
    induced_drag_factor: float
    cm_ac: float
    body_cd0: float
    cm0: float
    cm_alpha: float
    cm_q: float
    g: float = G0

    @classmethod
    def of(cls, aircraft, g: float = G0) -> HingeBalance:
        """The balance of an aircraft file (it needs the aerodynamic sections)."""
        from ..aerodynamics.estimation import resolve

        aircraft.require_aerodynamics()
        co = resolve(aircraft)
        w, b = aircraft.wing, aircraft.body
        m_w = 2.0 * aircraft.wing_half.mass
        x_g = m_w * _xf(aircraft, aircraft.wing_half.cg) / aircraft.total_mass
        return cls(
            mass=aircraft.total_mass, wing_mass=m_w, lift_arm=-float(w.ac[0]),
            weight_arm=-float(aircraft.wing_half.cg[0]), ac_height=float(w.ac[2]),
            cos_dihedral=math.cos(aircraft.hinge.dihedral), x_ac=_xf(aircraft, w.ac) - x_g,
            x_tail=float(aircraft.tail.position[0]) - x_g, x_body=-x_g, area=w.area, mac=w.mac,
            wing_lift_slope=co.wing_lift_slope, zero_lift_angle=math.radians(
                w.zero_lift_angle_deg), wing_cd0=w.cd0,
            induced_drag_factor=co.induced_drag_factor, cm_ac=w.cm_ac, body_cd0=b.cd0,
            cm0=b.cm0, cm_alpha=co.body_cm_alpha, cm_q=b.cm_q, g=g,
        )  # fmt: skip

    @property
    def lift_moment_per_g(self) -> float:
        """m g d_ac (N m per g): the hinge moment of the wing lift that carries the whole
        aircraft at 1 g."""
        return self.mass * self.g * self.lift_arm

    @property
    def wing_weight_moment_per_g(self) -> float:
        """m_W g d_cg cos(Gamma) (N m per g): the wing-weight term about the hinge."""
        return self.wing_mass * self.g * self.weight_arm * self.cos_dihedral

    @property
    def moment_per_g(self) -> float:
        """M1 (N m per g): the hinge moment for n = 1 with no body moment, small angles:
        g (m d_ac - m_W d_cg cos^2 Gamma k) / (cos Gamma k), k = 1 + a / l the share of the
        wing's force in the total with a tail that balances the cg offset a = x_ac."""
        k = 1.0 + self.x_ac / -self.x_tail
        c = self.cos_dihedral
        return self.g * (self.mass * self.lift_arm - self.wing_mass * self.weight_arm * c * c
                         * k) / (c * k)  # fmt: skip

    def solve(self, hinge_moment, airspeed, altitude=0.0, alpha=0.0, q=None, gamma=0.0,
              tol: float = 1e-12, max_iter: int = 50) -> dict:
        """{"n", "wing_lift", "tail_force", "q"} (-, N, N, rad/s) of the balance; arrays
        broadcast. ``q`` None: a path of constant curvature, q = (n - cos gamma) g / V.
        The equations are linear in L but for the wing's angle of attack and drag and for q,
        which are iterated to ``tol`` (relative change of n)."""
        M, V, h, a = (np.asarray(v, float) for v in (hinge_moment, airspeed, altitude, alpha))
        rho = isa(h)[0]
        qS = 0.5 * rho * V**2 * self.area
        ca, sa = np.cos(a), np.sin(a)
        c, d_ac, z_ac = self.cos_dihedral, self.lift_arm, self.ac_height
        xa, xb, ell = self.x_ac, self.x_body, -self.x_tail
        kz, kb = 1.0 + xa / ell, 1.0 + xb / ell  # shares of the wing's and the body's force
        mW = self.wing_mass * self.weight_arm * c
        Z_b = qS * self.body_cd0 * sa
        n = M / self.moment_per_g
        L = n * self.mass * self.g
        for _ in range(max_iter):
            CL = L / qS
            aw = self.zero_lift_angle + CL / self.wing_lift_slope
            cw, sw = np.cos(aw), np.sin(aw)
            D = qS * (self.wing_cd0 + self.induced_drag_factor * CL**2)
            qr = (n - np.cos(gamma)) * self.g / V if q is None else np.asarray(q, float)
            M_b = qS * self.mac * (self.cm0 + self.cm_alpha * a + self.cm_q * qr * self.mac
                                   / (2.0 * V))  # fmt: skip
            rest = (D * sa * kz + Z_b * kb + M_b / ell) / self.mass
            R = M - d_ac * D * sw - z_ac * D * cw + qS * self.mac * self.cm_ac
            cwt = mW * np.cos(aw - a)  # the wing-weight arm shrinks with theta_w = a_w - alpha
            L = (R + cwt * rest) / (d_ac * cw - z_ac * sw - cwt * c * ca * kz / self.mass)
            Z_w = L * c * ca + D * sa
            n_new = (Z_w * kz + Z_b * kb + M_b / ell) / (self.mass * self.g)
            done = np.all(np.abs(n_new - n) <= tol * np.maximum(1.0, np.abs(n_new)))
            n = n_new
            if done:
                Z_t = (xa * Z_w + xb * Z_b + M_b) / ell
                return {"n": n, "wing_lift": L, "tail_force": Z_t, "q": qr}
        raise ArithmeticError(f"hinge balance: no convergence in {max_iter} iterations")


def _secant(f, x0: float, x1: float, tol: float, what: str, max_iter: int = 30) -> float:
    f0, f1 = f(x0), f(x1)
    for _ in range(max_iter):
        if abs(f1) <= tol:
            return x1
        if f1 == f0:
            break
        x0, x1, f0 = x1, x1 - f1 * (x1 - x0) / (f1 - f0), f1
        f1 = f(x1)
    raise TrimError(f"{what}: no load factor found (last residual {f1:.3g})")


def steady_load_factor(model: FreeWing, airspeed: float, hinge_moment: float | None = None,
                       elevator: float | None = None, gamma: float = 0.0,
                       altitude: float = 0.0) -> TrimResult:
    """The steady flight of ``model`` at ``airspeed`` (m/s) on a path of constant curvature at
    flight-path angle ``gamma`` (rad) with the given ``hinge_moment`` (N m; free wing, fuselage
    alpha = 0, elevator free) or ``elevator`` (rad; locked wing, alpha free): the trim whose
    load factor makes that control take the given value. Raises TrimError."""
    if (hinge_moment is None) == (elevator is None) or model.locked != (elevator is not None):
        raise ValueError("steady_load_factor: give hinge_moment for a free wing or elevator "
                         "for a locked wing")
    key, target = ("elevator", elevator) if model.locked else ("hinge_moment", hinge_moment)
    fixed = {"alpha": None} if model.locked else {"alpha": 0.0, "hinge_moment": None}
    found = {}

    def residual(n):
        found["trim"] = trim(model, airspeed=airspeed, altitude=altitude, gamma=gamma,
                             load_factor=n, **fixed)  # fmt: skip
        return getattr(found["trim"], key) - target

    scale = 1e-11 * max(abs(target), 1.0) if model.locked else 1e-9 * max(abs(target), 1.0)
    _secant(residual, 0.0, 1.0, scale, f"steady flight at {airspeed} m/s, {key} = {target}")
    return found["trim"]


def n_z_of(model: FreeWing, tr: TrimResult) -> float:
    """n_z (g) at the model's payload point in the trimmed flight ``tr``."""
    return model.evaluate(tr.state, tr.inputs)[1]["n_z"]


@dataclass(frozen=True)
class TorqueLiftSweep:
    """n_z (g) of steady flight over ``airspeeds`` (m/s) for each of ``g_levels``: free wing at
    the hinge moment g M0 (``n_free``, nonlinear; ``n_balance``, :class:`HingeBalance`) and
    the locked wing at the elevator that gives g at ``reference_airspeed`` (``n_fixed``); rows
    g-levels, columns airspeeds. ``slopes``: dn_z/dV (g per m/s) at the reference airspeed,
    {"free", "balance", "fixed"} -> one per g-level (central difference, +-1 m/s)."""

    airspeeds: np.ndarray
    g_levels: np.ndarray
    m0: float
    reference_airspeed: float
    hinge_moments: np.ndarray
    elevators: np.ndarray
    n_free: np.ndarray
    n_balance: np.ndarray
    n_fixed: np.ndarray
    slopes: dict
    balance: HingeBalance

    def as_dict(self) -> dict:
        b = self.balance
        return {
            "airspeeds": self.airspeeds.tolist(), "g_levels": self.g_levels.tolist(),
            "m0": self.m0, "reference_airspeed": self.reference_airspeed,
            "hinge_moments": self.hinge_moments.tolist(), "elevators": self.elevators.tolist(),
            "n_free": self.n_free.tolist(), "n_balance": self.n_balance.tolist(),
            "n_fixed": self.n_fixed.tolist(),
            "slopes": {k: v.tolist() for k, v in self.slopes.items()},
            "moment_per_g": b.moment_per_g, "lift_moment_per_g": b.lift_moment_per_g,
            "wing_weight_moment_per_g": b.wing_weight_moment_per_g,
        }  # fmt: skip


def torque_lift_sweep(aircraft, airspeeds=AIRSPEEDS, g_levels=G_LEVELS,
                      reference_airspeed: float = 150.0, altitude: float = 0.0,
                      dv: float = 1.0) -> TorqueLiftSweep:
    """The sweep of :class:`TorqueLiftSweep`; M0 is the free wing's trim hinge moment in
    level flight at the reference airspeed, fuselage alpha = 0 (paper sec. IV.B)."""
    free = FreeWing(aircraft)
    t0 = trim(free, airspeed=reference_airspeed, altitude=altitude)
    fixed = free.fixed_wing(t0.wing_deflection)
    bal = HingeBalance.of(aircraft)
    V = np.asarray(airspeeds, float)
    gl = np.asarray(g_levels, float)
    M = gl * t0.hinge_moment
    elev = np.array([trim(fixed, airspeed=reference_airspeed, altitude=altitude, alpha=None,
                          load_factor=g).elevator for g in gl])  # fmt: skip

    def n_free(m, v):
        return n_z_of(free, steady_load_factor(free, v, hinge_moment=m, altitude=altitude))

    def n_fixed(e, v):
        return n_z_of(fixed, steady_load_factor(fixed, v, elevator=e, altitude=altitude))

    def n_bal(m, v):
        return float(bal.solve(m, v, altitude)["n"])

    vr = reference_airspeed
    grid = {"free": (n_free, M), "balance": (n_bal, M), "fixed": (n_fixed, elev)}
    out, slopes = {}, {}
    for name, (fn, ctrl) in grid.items():
        out[name] = np.array([[fn(c, v) for v in V] for c in ctrl])
        slopes[name] = np.array([(fn(c, vr + dv) - fn(c, vr - dv)) / (2 * dv) for c in ctrl])
    return TorqueLiftSweep(V, gl, t0.hinge_moment, float(vr), M, elev, out["free"],
                           out["balance"], out["fixed"], slopes, bal)


def along_run(balance: HingeBalance, result) -> np.ndarray:
    """n (g) that the hinge balance predicts at each sample of a simulation result from its
    hinge moment, airspeed, altitude, fuselage alpha and pitch rate (quasi-static: the wing
    mode and the short period are left out, so it is what n_z settles to)."""
    return balance.solve(result["hinge_moment"], result["airspeed"], result["altitude"],
                         result["alpha"], result["q"])["n"]  # fmt: skip
