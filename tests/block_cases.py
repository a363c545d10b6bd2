"""Shared cases of the controller-block tests (issue 27): a damped free wing trimmed at 150 m/s, a
linear-quadratic-Gaussian design with integral action on n_z built here with python-control
(independent of the block's code), and the linear closed loop of a controller with the block's
actuators and sensors, built by ``control.interconnect`` from ``fw.linearize``."""

from __future__ import annotations

import functools

import control
import numpy as np

import freewing as fw
from freewing.analysis.linearize import subsystem
from freewing.control.block import actuator_parameters, sensor_bandwidths
from freewing.control.statespace import StateSpaceController

LONG_STATES = ("theta", "theta_w", "u", "w", "q", "s")
AIRSPEED = 150.0
#: Measurement noise RMS of the Kalman filter of :func:`lqg_design` (units of the signals):
#: large enough that the estimator's poles stay below ~100 rad/s.
NOISE = {"n_z": 0.05, "q": 0.05, "theta_w": 0.05, "s": 0.5}


@functools.cache
def case(hinge_limit: float | None = None, airspeed: float = AIRSPEED, altitude: float = 0.0):
    """(aircraft, damped model, trim at airspeed m/s, altitude m); hinge_limit (N m) replaces
    the motor's torque limit."""
    ac = fw.Aircraft.reference()
    if hinge_limit is not None:
        ac = ac.replace(**{"limits.hinge_moment": hinge_limit})
    model = fw.FreeWing(ac)
    tr = fw.trim(model, airspeed=airspeed, altitude=altitude, alpha=0.0)
    return ac, fw.with_wing_damping(model, 20.0, tr.state, tr.inputs), tr


def actuator(aircraft, command):
    """The block's actuator of ``command`` as a linear system (no limits)."""
    kind, w, zeta = actuator_parameters(aircraft, command)[:3]
    if kind == 1.0:
        return control.ss([[-w]], [[w]], [[1.0]], [[0.0]])
    return control.ss([[0.0, 1.0], [-w * w, -2.0 * zeta * w]], [[0.0], [w * w]], [[1.0, 0.0]],
                      [[0.0]])  # fmt: skip


def closed_loop(ctrl: StateSpaceController, model, tr, extra_inputs=("w_gust",), states=None):
    """The linear closed loop about ``tr``: plant (fw.linearize, all 14 states or the named
    ``states``), the block's
    actuators and sensors, the controller at its first design point; inputs: the plant's
    ``extra_inputs`` and ``ref_<measurement>`` (added to the measurement's trim, i.e.
    subtracted from what the controller sees); outputs: the plant's outputs."""
    lin = fw.linearize(model, tr)
    if states is not None:
        lin = subsystem(lin, states)
    ac = model.aircraft
    blocks = [lin]  # signals of equal names are connected (control.interconnect)
    for c in ctrl.commands:
        a = actuator(ac, c)
        blocks.append(control.ss(a.A, a.B, a.C, a.D, inputs=[f"cmd_{c}"], outputs=[c],
                                 name=f"act_{c}"))  # fmt: skip
    for m, w in zip(ctrl.measurements, sensor_bandwidths(ac, ctrl.measurements), strict=True):
        sens = (control.ss([[-w]], [[w]], [[1.0]], [[0.0]]) if w > 0.0
                else control.ss([], [], [], [[1.0]]))
        blocks.append(control.ss(sens.A, sens.B, sens.C, sens.D, inputs=[m],
                                 outputs=[f"sens_{m}"], name=f"sens_{m}"))  # fmt: skip
        blocks.append(control.ss([], [], [], [[1.0, -1.0]], inputs=[f"sens_{m}", f"ref_{m}"],
                                 outputs=[f"err_{m}"], name=f"sum_{m}"))  # fmt: skip
    k = ctrl.state_space()
    blocks.append(control.ss(k.A, k.B, k.C, k.D, inputs=[f"err_{m}" for m in ctrl.measurements],
                             outputs=[f"cmd_{c}" for c in ctrl.commands], name="K"))
    inputs = [*extra_inputs, *(f"ref_{m}" for m in ctrl.measurements)]
    sys = control.interconnect(blocks, inplist=inputs, inputs=inputs,
                               outlist=list(lin.output_labels),
                               outputs=list(lin.output_labels), check_unused=False)
    return sys


def lqg_design(ac, model, tr, measurements=("n_z", "q", "theta_w", "s"),
               commands=("hinge_moment", "elevator"), q_nz=1e2, r=1e2, name="lqg"):
    """An LQG design with integral action on n_z: LQR on the longitudinal plant with the
    block's actuators and the n_z integral (weights q_nz on n_z and its integral, unit on the
    rest, commands r per their ranges squared), a Kalman filter driven by the vertical gust."""
    lin = fw.linearize(model, tr)
    plant = subsystem(lin, LONG_STATES, [*commands, "w_gust"], list(measurements))
    acts = [actuator(ac, c) for c in commands]
    A_act = np.zeros((0, 0))
    for a in acts:
        A_act = np.block([[A_act, np.zeros((A_act.shape[0], a.nstates))],
                          [np.zeros((a.nstates, A_act.shape[1])), a.A]])  # fmt: skip
    n_p, n_a, p = plant.nstates, A_act.shape[0], len(commands)
    B_act = np.zeros((n_a, p))
    C_act = np.zeros((p, n_a))
    i = 0
    for j, a in enumerate(acts):
        B_act[i:i + a.nstates, j] = a.B[:, 0]
        C_act[j, i:i + a.nstates] = a.C[0]
        i += a.nstates
    Bp_u, Bp_w = plant.B[:, :p], plant.B[:, p:]
    Cp, Dp_u = plant.C, plant.D[:, :p]
    A = np.block([[plant.A, Bp_u @ C_act], [np.zeros((n_a, n_p)), A_act]])
    B = np.vstack([np.zeros((n_p, p)), B_act])
    G = np.vstack([Bp_w, np.zeros((n_a, 1))])
    C = np.hstack([Cp, Dp_u @ C_act])
    inz = list(measurements).index("n_z")
    n = A.shape[0]
    A_i = np.block([[A, np.zeros((n, 1))], [C[inz:inz + 1], np.zeros((1, 1))]])
    B_i = np.vstack([B, np.zeros((1, p))])
    Q = np.eye(n + 1) * 1e-2
    Q[:n, :n] += q_nz * np.outer(C[inz], C[inz])
    Q[n, n] = q_nz
    scale = np.array([actuator_parameters(ac, c)[5] for c in commands])
    K, _, _ = control.lqr(A_i, B_i, Q, r * np.diag(1.0 / scale**2))
    Kx, Ki = K[:, :n], K[:, n:]
    noise = np.diag([NOISE.get(m, 0.1) ** 2 for m in measurements])
    W = np.diag([1.0] + [1e-4] * n)  # the gust, and a small noise on every state
    L, _, _ = control.lqe(A, np.hstack([G, np.eye(n)]), C, W, noise)
    # controller: states (x_hat, x_i), input y (measurement deviations), output u
    Ak = np.block([[A - B @ Kx - L @ C, -B @ Ki], [np.zeros((1, n)), np.zeros((1, 1))]])
    Bk = np.vstack([L, np.eye(len(measurements))[inz:inz + 1]])
    Ck = np.hstack([-Kx, -Ki])
    sys = control.ss(Ak, Bk, Ck, np.zeros((p, len(measurements))), inputs=list(measurements),
                     outputs=list(commands))  # fmt: skip
    return StateSpaceController.from_statespace(sys, name=name, aircraft=ac, trim=tr,
                                                model=model, meta={"method": "lqg (test)"})



def pi_design(ac, model, tr, kp_nz=3.0, ki_nz=10.0, kq=0.1, sensor_tau=0.02, name="pi"):
    """The paper's n_z PI loop (Table 2 structure, :mod:`freewing.control.controllers`) with a
    pitch damper, as one second-order state-space controller on n_z and q: states (n_z filter
    g, n_z error integral m/s); hinge moment = -kp_nz g0 n_f + ki_nz int(-g0 n_f), elevator =
    kq q (positive elevator pitches the nose down)."""
    g0 = 9.80665
    A = [[-1.0 / sensor_tau, 0.0], [-g0, 0.0]]
    B = [[1.0 / sensor_tau, 0.0], [0.0, 0.0]]
    C = [[-kp_nz * g0, ki_nz], [0.0, 0.0]]
    D = [[0.0, 0.0], [0.0, kq]]
    sys = control.ss(A, B, C, D, inputs=["n_z", "q"], outputs=["hinge_moment", "elevator"])
    return StateSpaceController.from_statespace(sys, name=name, aircraft=ac, trim=tr,
                                                model=model, meta={"method": "pi (test)"})
