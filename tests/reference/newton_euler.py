"""Independent Newton-Euler reference for the 3-body free-wing aircraft (7 DOF).

This module is used ONLY by the test-suite to cross-check the main equations of motion.
It is written from first principles with numpy only and deliberately shares no code with
``freewing.equations`` / ``freewing.core``.

Bodies
------
* ``F``  fuselage, mass ``m_f``, inertia ``J_f`` about its cg in fuselage axes.
* ``R``  right wing half, hinged to the fuselage at the point ``h`` about the axis ``a_R``.
* ``L``  left wing half, mirror image of ``R`` in the x_f-z_f plane, axis ``a_L``.

Both halves share the hinge angle ``theta_w`` (a linkage enforces it).

Notation (all vectors are resolved in FUSELAGE axes unless stated otherwise)
------------------------------------------------------------------------------
* ``v = (u, v, w)``      inertial velocity of the fuselage cg.
* ``om = (p, q, r)``     inertial angular velocity of the fuselage.
* ``s``                  hinge rate d(theta_w)/dt.
* ``C_i``                rotation wing-i axes -> fuselage axes (``wing_rotation``).
* ``c_i``                wing-i cg from ``h`` in wing-i axes; ``d_i = C_i c_i``.
* ``r_i = h + d_i``      wing-i cg from the fuselage cg.
* ``a_i``                unit hinge axis of wing i (constant in fuselage axes).

Kinematics of wing i (derivation)
---------------------------------
The vector ``d_i`` is fixed in wing i, which rotates relative to the fuselage with angular
velocity ``s a_i``; hence its derivative *seen from the fuselage frame* is
``(d/dt)_F d_i = s a_i x d_i`` and ``(d/dt)_F a_i = 0``.

Velocity of the wing cg (transport theorem, ``(d/dt)_I = (d/dt)_F + om x``)::

    v_i = v + om x r_i + s a_i x d_i

Acceleration, applying the transport theorem once more to ``v_i``::

    acc_i = (vdot + om x v)                       inertial acceleration of fuselage cg
          + omdot x r_i + om x (om x r_i)         rigid-body transport with the fuselage
          + sdot a_i x d_i + s^2 a_i x (a_i x d_i) relative (hinge) tangential + centripetal
          + 2 s om x (a_i x d_i)                  Coriolis

Note ``vdot`` here is the derivative of the fuselage-axis COMPONENTS (u,v,w), so the inertial
acceleration of the fuselage cg is ``vdot + om x v`` (not ``vdot``).  The Coriolis term
arises because ``om x`` acts on ``s a_i x d_i`` once from differentiating ``om x r_i``
(``(d/dt)_F r_i = s a_i x d_i``) and once from the transport of the relative velocity.

Angular velocity / acceleration of wing i::

    om_i    = om + s a_i
    alpha_i = (d/dt)_F om_i + om x om_i = omdot + sdot a_i + s om x a_i

(``omdot`` = derivative of the components (p,q,r) = inertial angular acceleration of the
fuselage, because ``om x om = 0``.)  The term ``s om x a_i`` is the rate of change of the
hinge axis direction in inertial space, carried by the fuselage rotation.

Dynamics: Newton-Euler with constraint loads
--------------------------------------------
For every body ``B``: ``m_B acc_B = sum F``  and, about its own cg,
``J_B alpha_B + om_B x (J_B om_B) = sum M_cg`` (all in fuselage axes; ``J_B`` of a wing is
rotated into fuselage axes by ``C_i J C_i^T``; the Euler equation is frame-covariant).

Constraint (reaction) unknowns, 11 in total:

* ``F_i`` (3 per wing): force exerted BY THE FUSELAGE ON wing i, applied at the hinge point
  ``h``.  The wing exerts ``-F_i`` on the fuselage at ``h``.
* ``M_i = mu_i1 b_i1 + mu_i2 b_i2`` (2 per wing): reaction moment exerted BY THE FUSELAGE ON
  wing i, perpendicular to the hinge axis (``b_i1, b_i2`` orthonormal, perpendicular to
  ``a_i``).  The wing exerts ``-M_i`` on the fuselage.  A revolute joint transmits no moment
  about its axis (besides the motor/damper torque, which is an applied load).
* ``T`` (1): linkage torque.  The linkage exerts ``+T a_R`` on the right wing and ``-T a_L``
  on the left wing, and the reaction ``-T a_R + T a_L`` on the fuselage (the linkage is a
  massless mechanism carried by the fuselage).  Its power is ``T (s_R - s_L) = 0`` for the
  constrained motion ``s_R = s_L = s``: it is an ideal (workless) constraint.

Applied loads:

* hinge torque ``tau`` and damping ``-c s``: ``tau_h = tau - c s`` in total, ``tau_h/2`` on
  each half about its own axis (``+tau_h/2 a_i`` on wing i), reaction ``-tau_h/2 a_i`` on the
  fuselage for each half;
* external point forces and body moments (each body's own axes);
* gravity ``m g`` along +z_g at each cg.

Unknown vector (18)::

    z = [udot, vdot, wdot, pdot, qdot, rdot, sdot,
         F_R(3), mu_R(2), F_L(3), mu_L(2), T]

Equations (18): fuselage force (3), fuselage moment (3), wing-R force (3), wing-R moment (3),
wing-L force (3), wing-L moment (3).  Accelerations appear linearly, so the system is
``A z = b``, solved with ``numpy.linalg.solve``.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np

__all__ = [
    "rot_x",
    "rot_y",
    "rot_z",
    "fuselage_rotation",
    "hinge_axis",
    "wing_rotation",
    "wing_kinematics",
    "body_velocities",
    "newton_euler_solve",
    "newton_euler_xdot",
    "total_energy",
    "linear_momentum_geodetic",
    "angular_momentum_geodetic",
    "system_cg_geodetic",
    "composite_rigid_body",
    "applied_power",
]

SIDES = ("right", "left")
WING_BODY = {"right": "right_wing", "left": "left_wing"}
MIRROR = np.diag([1.0, -1.0, 1.0])

# Index layout of the unknown vector z.
I_VDOT = slice(0, 3)
I_OMDOT = slice(3, 6)
I_SDOT = 6
I_F = {"right": slice(7, 10), "left": slice(12, 15)}
I_MU = {"right": slice(10, 12), "left": slice(15, 17)}
I_T = 17
N_UNKNOWNS = 18

# Row layout of the equations.
ROW_F_FORCE = slice(0, 3)
ROW_F_MOMENT = slice(3, 6)
ROW_W_FORCE = {"right": slice(6, 9), "left": slice(12, 15)}
ROW_W_MOMENT = {"right": slice(9, 12), "left": slice(15, 18)}

# Sign with which the linkage torque T acts on each half (about its own axis).
LINK_SIGN = {"right": 1.0, "left": -1.0}


# --------------------------------------------------------------------------------------
# Elementary rotations and frames
# --------------------------------------------------------------------------------------
def rot_x(a: float) -> np.ndarray:
    """Active rotation about x: [[1,0,0],[0,c,-s],[0,s,c]]."""
    c, s = np.cos(a), np.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(a: float) -> np.ndarray:
    """Active rotation about y: [[c,0,s],[0,1,0],[-s,0,c]]."""
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(a: float) -> np.ndarray:
    """Active rotation about z: [[c,-s,0],[s,c,0],[0,0,1]]."""
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def skew(v: np.ndarray) -> np.ndarray:
    """Cross-product matrix: ``skew(a) @ b == np.cross(a, b)``."""
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def fuselage_rotation(phi: float, theta: float, psi: float) -> np.ndarray:
    """R_f^g = Rz(psi) Ry(theta) Rx(phi): fuselage-axis components -> geodetic (NED)."""
    return rot_z(psi) @ rot_y(theta) @ rot_x(phi)


def _check_side(side: str) -> str:
    if side in ("right", "rw", "right_wing"):
        return "right"
    if side in ("left", "lw", "left_wing"):
        return "left"
    raise ValueError(f"unknown wing side {side!r}")


def _wing_base_rotation(params: dict, side: str) -> np.ndarray:
    """Constant part of the wing rotation: Rz(+-Lambda) Rx(-+Gamma)."""
    side = _check_side(side)
    lam, gam = float(params["sweep"]), float(params["dihedral"])
    if side == "right":
        return rot_z(lam) @ rot_x(-gam)
    return rot_z(-lam) @ rot_x(gam)


def wing_rotation(params: dict, theta_w: float, side: str) -> np.ndarray:
    """R_i^f, wing-i axes -> fuselage axes.

    right: Rz(Lambda) Rx(-Gamma) Ry(theta_w);  left: Rz(-Lambda) Rx(+Gamma) Ry(theta_w).
    The left one equals ``M R_rw^f M`` with ``M = diag(1,-1,1)`` (mirror image).
    """
    return _wing_base_rotation(params, side) @ rot_y(theta_w)


def hinge_axis(params: dict, side: str) -> np.ndarray:
    """Unit hinge axis a_i = R_i^f e_y in fuselage axes (independent of theta_w).

    Since R_i^f = B_i Ry(theta_w) with B_i constant, dR/dt R^T = skew(B_i e_y) s, i.e. the
    relative angular velocity of wing i w.r.t. the fuselage is s * B_i e_y.
    """
    return _wing_base_rotation(params, side) @ np.array([0.0, 1.0, 0.0])


def _hinge_perpendiculars(params: dict, side: str) -> tuple[np.ndarray, np.ndarray]:
    """Two orthonormal vectors perpendicular to the hinge axis (B_i e_x, B_i e_z)."""
    b = _wing_base_rotation(params, side)
    return b[:, 0].copy(), b[:, 2].copy()


def wing_cg_local(params: dict, side: str) -> np.ndarray:
    """Wing-i cg from h in wing-i axes: w (right) or M w (left)."""
    w = np.asarray(params["w"], dtype=float)
    return w.copy() if _check_side(side) == "right" else MIRROR @ w


def wing_inertia_local(params: dict, side: str) -> np.ndarray:
    """Wing-i inertia about its cg in wing-i axes: J_w (right) or M J_w M (left)."""
    jw = np.asarray(params["J_w"], dtype=float)
    return jw.copy() if _check_side(side) == "right" else MIRROR @ jw @ MIRROR


# --------------------------------------------------------------------------------------
# Kinematics
# --------------------------------------------------------------------------------------
def _unpack(x: Sequence[float]):
    x = np.asarray(x, dtype=float)
    if x.shape != (14,):
        raise ValueError("state must have shape (14,)")
    pos = x[0:3]
    phi, theta, psi = x[3:6]
    theta_w = x[6]
    vel = x[7:10]
    om = x[10:13]
    s = x[13]
    return pos, phi, theta, psi, theta_w, vel, om, s


def wing_kinematics(params: dict, x: Sequence[float], side: str) -> dict:
    """Geometry and velocity-level kinematics of wing ``side`` (fuselage axes).

    Returns a dict with
      C      wing-i axes -> fuselage axes,
      a      hinge axis,
      d      h -> wing cg,
      r      fuselage cg -> wing cg (= h + d),
      v      inertial velocity of the wing cg  = v_f + om x r + s a x d,
      om     inertial angular velocity of the wing = om_f + s a,
      J      wing inertia about its cg in fuselage axes, C J_local C^T.
    """
    side = _check_side(side)
    _, _, _, _, theta_w, vel, om, s = _unpack(x)
    h = np.asarray(params["h"], dtype=float)
    c_mat = wing_rotation(params, theta_w, side)
    a = hinge_axis(params, side)
    d = c_mat @ wing_cg_local(params, side)
    r = h + d
    v_i = vel + np.cross(om, r) + s * np.cross(a, d)
    om_i = om + s * a
    j_i = c_mat @ wing_inertia_local(params, side) @ c_mat.T
    return {"C": c_mat, "a": a, "d": d, "r": r, "v": v_i, "om": om_i, "J": j_i}


def body_velocities(params: dict, x: Sequence[float]) -> dict:
    """Per-body (mass, r_from_fuselage_cg, v_cg, omega, J) in fuselage axes.

    Keys "fuselage", "right_wing", "left_wing".
    """
    _, _, _, _, _, vel, om, _ = _unpack(x)
    out = {
        "fuselage": {
            "m": float(params["m_f"]),
            "r": np.zeros(3),
            "v": vel.copy(),
            "om": om.copy(),
            "J": np.asarray(params["J_f"], dtype=float),
        }
    }
    for side in SIDES:
        k = wing_kinematics(params, x, side)
        out[WING_BODY[side]] = {
            "m": float(params["m_w"]),
            "r": k["r"],
            "v": k["v"],
            "om": k["om"],
            "J": k["J"],
        }
    return out


def euler_rates(phi: float, theta: float, p: float, q: float, r: float) -> np.ndarray:
    """3-2-1 Euler angle rates from body rates."""
    sp, cp = np.sin(phi), np.cos(phi)
    return np.array(
        [
            p + (q * sp + r * cp) * np.tan(theta),
            q * cp - r * sp,
            (q * sp + r * cp) / np.cos(theta),
        ]
    )


# --------------------------------------------------------------------------------------
# Applied loads
# --------------------------------------------------------------------------------------
def _applied_loads(
    params: dict,
    x: Sequence[float],
    point_forces: Iterable,
    body_moments: Iterable,
) -> dict:
    """Resultant external force and moment ABOUT EACH BODY'S CG, in fuselage axes.

    Point-force convention: (body, point, force); point and force in the body's own axes,
    point from the fuselage cg (fuselage) or from h (wings).  Gravity excluded here.
    """
    _, _, _, _, theta_w, _, _, _ = _unpack(x)
    loads = {b: [np.zeros(3), np.zeros(3)] for b in ("fuselage", "right_wing", "left_wing")}
    rot = {"fuselage": np.eye(3)}
    lever_origin = {"fuselage": np.zeros(3)}  # body cg in the body's own point coordinates
    for side in SIDES:
        rot[WING_BODY[side]] = wing_rotation(params, theta_w, side)
        lever_origin[WING_BODY[side]] = wing_cg_local(params, side)
    for body, point, force in point_forces:
        if body not in loads:
            raise ValueError(f"unknown body {body!r}")
        c_mat = rot[body]
        f_f = c_mat @ np.asarray(force, dtype=float)
        lever = c_mat @ (np.asarray(point, dtype=float) - lever_origin[body])
        loads[body][0] += f_f
        loads[body][1] += np.cross(lever, f_f)
    for body, moment in body_moments:
        if body not in loads:
            raise ValueError(f"unknown body {body!r}")
        loads[body][1] += rot[body] @ np.asarray(moment, dtype=float)
    return loads


# --------------------------------------------------------------------------------------
# Newton-Euler assembly
# --------------------------------------------------------------------------------------
def newton_euler_solve(
    params: dict,
    x: Sequence[float],
    tau: float = 0.0,
    point_forces: Iterable = (),
    body_moments: Iterable = (),
) -> dict:
    """Assemble and solve the 18x18 Newton-Euler system.

    Returns a dict with ``vdot`` (3), ``omdot`` (3), ``sdot``, the reactions ``F`` / ``M``
    (dict by side, force/moment exerted BY the fuselage ON the wing half, fuselage axes;
    ``F`` acts at the hinge point h), the linkage torque ``T`` (``+T a_R`` on the right
    half, ``-T a_L`` on the left half), plus the matrix ``A`` and right-hand side ``b``.

    Every equation is written as  (terms linear in unknowns) = (known terms), i.e. the
    known velocity-product / gravity / applied-load terms are moved to ``b``.
    """
    point_forces = list(point_forces)
    body_moments = list(body_moments)
    _, phi, theta, psi, _, vel, om, s = _unpack(x)
    m_f = float(params["m_f"])
    j_f = np.asarray(params["J_f"], dtype=float)
    m_w = float(params["m_w"])
    h = np.asarray(params["h"], dtype=float)
    grav = float(params["g"])
    c_damp = float(params.get("damping", 0.0))

    # gravity acceleration resolved in fuselage axes: (R_f^g)^T (0, 0, g)
    g_f = fuselage_rotation(phi, theta, psi).T @ np.array([0.0, 0.0, grav])
    ext = _applied_loads(params, x, point_forces, body_moments)
    tau_h = float(tau) - c_damp * s  # total hinge torque (motor + damper), half per wing

    a_mat = np.zeros((N_UNKNOWNS, N_UNKNOWNS))
    b = np.zeros(N_UNKNOWNS)
    eye = np.eye(3)

    # ---------------- fuselage, translation ----------------------------------------------
    #   m_f (vdot + om x v) = m_f g_f + F_ext_f - F_R - F_L
    a_mat[ROW_F_FORCE, I_VDOT] = m_f * eye
    for side in SIDES:
        a_mat[ROW_F_FORCE, I_F[side]] = eye  # + F_i on the left-hand side
    b[ROW_F_FORCE] = -m_f * np.cross(om, vel) + m_f * g_f + ext["fuselage"][0]

    # ---------------- fuselage, rotation about its cg ------------------------------------
    #   J_f omdot + om x J_f om = M_ext_f + sum_i [ h x (-F_i) - M_i - (tau_h/2) a_i
    #                                                - sigma_i T a_i ]
    a_mat[ROW_F_MOMENT, I_OMDOT] = j_f
    b[ROW_F_MOMENT] = -np.cross(om, j_f @ om) + ext["fuselage"][1]
    for side in SIDES:
        a_i = hinge_axis(params, side)
        b1, b2 = _hinge_perpendiculars(params, side)
        a_mat[ROW_F_MOMENT, I_F[side]] = skew(h)  # + h x F_i moved to the left
        a_mat[ROW_F_MOMENT, I_MU[side]] = np.column_stack([b1, b2])  # + M_i moved left
        a_mat[ROW_F_MOMENT, I_T] += LINK_SIGN[side] * a_i  # + sigma_i T a_i moved left
        b[ROW_F_MOMENT] += -0.5 * tau_h * a_i

    # ---------------- wings -------------------------------------------------------------
    for side in SIDES:
        k = wing_kinematics(params, x, side)
        a_i, d_i, r_i, om_i, j_i = k["a"], k["d"], k["r"], k["om"], k["J"]
        b1, b2 = _hinge_perpendiculars(params, side)
        f_ext, m_ext = ext[WING_BODY[side]]

        # acc_i = vdot - r_i x omdot + (a_i x d_i) sdot + acc_bias
        acc_bias = (
            np.cross(om, vel)
            + np.cross(om, np.cross(om, r_i))
            + 2.0 * s * np.cross(om, np.cross(a_i, d_i))
            + s * s * np.cross(a_i, np.cross(a_i, d_i))
        )
        # alpha_i = omdot + a_i sdot + alpha_bias
        alpha_bias = s * np.cross(om, a_i)

        # translation:  m_w acc_i - F_i = m_w g_f + F_ext_i
        rows = ROW_W_FORCE[side]
        a_mat[rows, I_VDOT] = m_w * eye
        a_mat[rows, I_OMDOT] = -m_w * skew(r_i)
        a_mat[rows, I_SDOT] = m_w * np.cross(a_i, d_i)
        a_mat[rows, I_F[side]] = -eye
        b[rows] = m_w * g_f + f_ext - m_w * acc_bias

        # rotation about the wing cg:
        #   J_i alpha_i + om_i x J_i om_i
        #       = M_ext_i + (h - r_i) x F_i + M_i + (tau_h/2) a_i + sigma_i T a_i
        # with h - r_i = -d_i, i.e.  (-d_i) x F_i = skew(-d_i) F_i.
        rows = ROW_W_MOMENT[side]
        a_mat[rows, I_OMDOT] = j_i
        a_mat[rows, I_SDOT] = j_i @ a_i
        a_mat[rows, I_F[side]] = skew(d_i)  # -( -d_i x F_i ) moved left
        a_mat[rows, I_MU[side]] = -np.column_stack([b1, b2])
        a_mat[rows, I_T] = -LINK_SIGN[side] * a_i
        b[rows] = m_ext + 0.5 * tau_h * a_i - j_i @ alpha_bias - np.cross(om_i, j_i @ om_i)

    z = np.linalg.solve(a_mat, b)

    reactions_f = {side: z[I_F[side]].copy() for side in SIDES}
    reactions_m = {}
    for side in SIDES:
        b1, b2 = _hinge_perpendiculars(params, side)
        mu = z[I_MU[side]]
        reactions_m[side] = mu[0] * b1 + mu[1] * b2
    return {
        "vdot": z[I_VDOT].copy(),
        "omdot": z[I_OMDOT].copy(),
        "sdot": float(z[I_SDOT]),
        "F": reactions_f,
        "M": reactions_m,
        "T": float(z[I_T]),
        "A": a_mat,
        "b": b,
        "z": z,
    }


def newton_euler_xdot(
    params: dict,
    x: Sequence[float],
    tau: float = 0.0,
    point_forces: Iterable = (),
    body_moments: Iterable = (),
) -> np.ndarray:
    """State derivative (14,) of x = (x,y,z, phi,theta,psi, theta_w, u,v,w, p,q,r, s).

    ``tau``: hinge motor torque (N m, positive increases theta_w), tau/2 on each half.
    ``point_forces``: iterable of (body, point, force), body in {"fuselage", "right_wing",
    "left_wing"}, point and force in that body's own axes (wing points from h).
    ``body_moments``: iterable of (body, moment) in that body's own axes.
    """
    _, phi, theta, psi, _, vel, om, s = _unpack(x)
    sol = newton_euler_solve(params, x, tau, point_forces, body_moments)
    xdot = np.empty(14)
    xdot[0:3] = fuselage_rotation(phi, theta, psi) @ vel
    xdot[3:6] = euler_rates(phi, theta, *om)
    xdot[6] = s
    xdot[7:10] = sol["vdot"]
    xdot[10:13] = sol["omdot"]
    xdot[13] = sol["sdot"]
    return xdot


# --------------------------------------------------------------------------------------
# Invariants and helpers
# --------------------------------------------------------------------------------------
def total_energy(params: dict, x: Sequence[float]) -> float:
    """Kinetic + potential energy (J).

    T = sum_B 1/2 m_B |v_B|^2 + 1/2 om_B . J_B om_B  (body velocities computed directly),
    V = -g sum_B m_B z_B  (NED: z down, so potential decreases with z).
    """
    pos, phi, theta, psi, _, _, _, _ = _unpack(x)
    rfg = fuselage_rotation(phi, theta, psi)
    kin = 0.0
    pot = 0.0
    for body in body_velocities(params, x).values():
        kin += 0.5 * body["m"] * body["v"] @ body["v"] + 0.5 * body["om"] @ body["J"] @ body["om"]
        z_cg = pos[2] + (rfg @ body["r"])[2]
        pot += -float(params["g"]) * body["m"] * z_cg
    return float(kin + pot)


def linear_momentum_geodetic(params: dict, x: Sequence[float]) -> np.ndarray:
    """Total linear momentum in geodetic axes: R_f^g sum_B m_B v_B."""
    _, phi, theta, psi, _, _, _, _ = _unpack(x)
    p_f = sum(b["m"] * b["v"] for b in body_velocities(params, x).values())
    return fuselage_rotation(phi, theta, psi) @ p_f


def system_cg_geodetic(params: dict, x: Sequence[float]) -> np.ndarray:
    """Position of the system cg in geodetic axes."""
    pos, phi, theta, psi, _, _, _, _ = _unpack(x)
    bodies = body_velocities(params, x).values()
    m_tot = sum(b["m"] for b in bodies)
    r_c = sum(b["m"] * b["r"] for b in bodies) / m_tot
    return pos + fuselage_rotation(phi, theta, psi) @ r_c


def angular_momentum_geodetic(params: dict, x: Sequence[float]) -> np.ndarray:
    """Total angular momentum about the (moving) system cg, in geodetic axes.

    H_c = sum_B [ J_B om_B + m_B (r_B - r_c) x (v_B - v_c) ]  (fuselage axes), rotated to g.
    """
    _, phi, theta, psi, _, _, _, _ = _unpack(x)
    bodies = list(body_velocities(params, x).values())
    m_tot = sum(b["m"] for b in bodies)
    r_c = sum(b["m"] * b["r"] for b in bodies) / m_tot
    v_c = sum(b["m"] * b["v"] for b in bodies) / m_tot
    h_c = np.zeros(3)
    for b in bodies:
        h_c += b["J"] @ b["om"] + b["m"] * np.cross(b["r"] - r_c, b["v"] - v_c)
    return fuselage_rotation(phi, theta, psi) @ h_c


def composite_rigid_body(params: dict, theta_w: float) -> tuple[float, np.ndarray, np.ndarray]:
    """Locked-hinge composite body: (total mass, cg from fuselage cg, inertia about that cg).

    All in fuselage axes.  Inertia by the parallel-axis theorem:
    J_c = sum_B [ J_B + m_B (|d_B|^2 I - d_B d_B^T) ],  d_B = r_B - r_c.
    """
    x = np.zeros(14)
    x[6] = theta_w
    bodies = list(body_velocities(params, x).values())
    m_tot = sum(b["m"] for b in bodies)
    r_c = sum(b["m"] * b["r"] for b in bodies) / m_tot
    j_c = np.zeros((3, 3))
    for b in bodies:
        d = b["r"] - r_c
        j_c += b["J"] + b["m"] * (d @ d * np.eye(3) - np.outer(d, d))
    return float(m_tot), r_c, j_c


def applied_power(
    params: dict,
    x: Sequence[float],
    tau: float = 0.0,
    point_forces: Iterable = (),
    body_moments: Iterable = (),
) -> float:
    """Power (W) of the non-gravitational applied loads: should equal dE/dt.

    Motor + damper: (tau - c s) s.  Point force: F . v_point.  Body moment: M . om_body.
    (Gravity is accounted for in the potential energy; constraint loads do no work.)
    """
    _, _, _, _, theta_w, _, _, s = _unpack(x)
    power = (float(tau) - float(params.get("damping", 0.0)) * s) * s
    bodies = body_velocities(params, x)
    rot = {"fuselage": np.eye(3)}
    origin = {"fuselage": np.zeros(3)}
    for side in SIDES:
        rot[WING_BODY[side]] = wing_rotation(params, theta_w, side)
        origin[WING_BODY[side]] = wing_cg_local(params, side)
    for body, point, force in point_forces:
        bd = bodies[body]
        lever = rot[body] @ (np.asarray(point, dtype=float) - origin[body])
        v_point = bd["v"] + np.cross(bd["om"], lever)
        power += (rot[body] @ np.asarray(force, dtype=float)) @ v_point
    for body, moment in body_moments:
        power += (rot[body] @ np.asarray(moment, dtype=float)) @ bodies[body]["om"]
    return float(power)
