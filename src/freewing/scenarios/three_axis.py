"""Three-axis turbulence: Dryden u, v and w flown together, and the payload's three-axis
microgravity quality, free against fixed wing.

The paper flies only u and w (symmetric flight). Here the same encounter (trim at 150 m/s, sea
level, fuselage alpha = 0, thrust held, the free wing with ``damping_factor`` x its
aerodynamic hinge damping) meets all three Dryden components (MIL-F-8785C; isotropic, L = 300 m,
sigma = 1 m/s by default) of a frozen field (Taylor): the wing sees the gust at t, tailplane and
fin at t - l/V (l the wing-to-tail arm), flown by :func:`freewing.simulate` (RK4 at ``dt``).

Cases (:data:`CASES`): ``free`` (uncontrolled), ``fixed`` (wing locked at its trim deflection),
``free+lateral`` (the free wing with the rudder n_y loop and the ailerons' wings-level loop of
:mod:`freewing.control.lateral`).

Quality measures per run (:data:`QUALITY`, g and rad): the standard deviations of n_x, n_y, n_z
at the payload and of p, r, phi, and the magnitude of the specific-force error
|n - n_trim| (n = (n_x, n_y, n_z), n_trim its value at the trim), as RMS and maximum. Over
``seeds`` independent realisations each is reported as mean and a two-sided 95 % confidence
interval of the mean, mean +- t_{0.975, N-1} s / sqrt(N) (Student t; s the sample standard
deviation over the realisations).

Lateral gust PSDs (:func:`lateral_gust_psd`): from the linear lateral model, the one-sided
PSD S_y = |H_vg(j w) + H_tail(j w) (exp(-j w tau) - 1)|^2 S_v(w) of n_y, p, r, phi for the side
gust v (Dryden S_v, :meth:`freewing.environment.turbulence.Dryden.psd`); the linear lateral block
is the same for free and fixed wing (:mod:`freewing.analysis.lateral_modes`), so these PSDs
coincide; the simulated (nonlinear, all three components) spectra are set beside them by
Welch's method (:func:`simulated_psd`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy import signal, stats

from ..analysis.linearize import linearize
from ..analysis.study import free_and_fixed
from ..config import Aircraft
from ..control import with_wing_damping
from ..control.lateral import SideForceController, WingsLevelController
from ..environment.turbulence import Dryden
from ..simulation import simulate
from .turbulence import gust_field

CASES: tuple[str, ...] = ("free", "fixed", "free+lateral")
QUALITY: tuple[str, ...] = ("std_n_x_g", "std_n_y_g", "std_n_z_g", "std_p_rad_s", "std_r_rad_s",
                            "std_phi_rad", "rms_error_g", "max_error_g")  # fmt: skip
LATERAL_OUTPUTS: tuple[str, ...] = ("n_y", "p", "r", "phi")


def _models(aircraft, airspeed, damping_factor):
    (free, t_free), (fixed, t_fixed) = free_and_fixed(aircraft, airspeed)
    damped = with_wing_damping(free, damping_factor, t_free.state, t_free.inputs)
    return {"free": (damped, t_free), "fixed": (fixed, t_fixed)}


def quality(run, trim_outputs: dict) -> dict[str, float]:
    """:data:`QUALITY` of one run (g, rad, rad/s)."""
    n = np.stack([run["n_x"], run["n_y"], run["n_z"]])
    n0 = np.array([trim_outputs["n_x"], trim_outputs["n_y"], trim_outputs["n_z"]])
    err = np.linalg.norm(n - n0[:, None], axis=0)
    return {"std_n_x_g": float(np.std(run["n_x"])), "std_n_y_g": float(np.std(run["n_y"])),
            "std_n_z_g": float(np.std(run["n_z"])), "std_p_rad_s": float(np.std(run["p"])),
            "std_r_rad_s": float(np.std(run["r"])), "std_phi_rad": float(np.std(run["phi"])),
            "rms_error_g": float(np.sqrt(np.mean(err**2))), "max_error_g": float(err.max())}


def confidence_interval(samples, level: float = 0.95) -> dict[str, float]:
    """{"mean", "low", "high", "n"}: the mean of independent ``samples`` and its two-sided
    Student-t confidence interval at ``level``."""
    x = np.asarray(samples, dtype=float)
    if x.size < 2:
        raise ValueError(f"a confidence interval needs >= 2 realisations, got {x.size}")
    m = float(x.mean())
    half = float(stats.t.ppf(0.5 + level / 2.0, x.size - 1) * x.std(ddof=1) / np.sqrt(x.size))
    return {"mean": m, "low": m - half, "high": m + half, "n": int(x.size)}


def three_axis_encounter(aircraft: Aircraft | None = None, t_final: float = 60.0,
                         seeds=range(1, 9), sigma: float = 1.0, length_scale: float = 300.0,
                         airspeed: float = 150.0, damping_factor: float = 20.0,
                         dt: float = 0.002, cases=CASES) -> dict:
    """{"cases": {case: {"runs": [metrics per seed], "quality": {metric: confidence
    interval}}}, "records": {case: the run of the first seed}, "conditions": {...}}: every case
    flies the same realisations (one field per seed, u, v, w)."""
    ac = aircraft or Aircraft.reference()
    models = _models(ac, airspeed, damping_factor)
    lateral = (SideForceController(), WingsLevelController())
    setups = {"free": (*models["free"], ()), "fixed": (*models["fixed"], ()),
              "free+lateral": (*models["free"], lateral)}  # fmt: skip
    unknown = set(cases) - set(setups)
    if unknown:
        raise ValueError(f"cases: unknown {sorted(unknown)}; expected some of {CASES}")
    seeds = list(seeds)
    out = {"cases": {c: {"runs": []} for c in cases}, "records": {},
           "conditions": {"t_final_s": t_final, "sigma": sigma, "length": length_scale,
                          "airspeed": airspeed, "damping_factor": damping_factor,
                          "seeds": seeds}}  # fmt: skip
    for seed in seeds:
        field = gust_field(t_final, dt, seed, sigma, length_scale, airspeed, components="uvw")
        for case in cases:
            model, tr, ctl = setups[case]
            run = simulate(model, tr.state, t_final, dt=dt, controllers=ctl, inputs=tr.inputs,
                           gust=field, gust_dt=dt, method="rk4")  # fmt: skip
            _, trim_out = model.evaluate(tr.state, tr.inputs)
            out["cases"][case]["runs"].append(quality(run, trim_out))
            if seed == seeds[0]:
                out["records"][case] = run
    for case in cases:
        runs = out["cases"][case]["runs"]
        out["cases"][case]["quality"] = {k: confidence_interval([r[k] for r in runs])
                                         for k in QUALITY}  # fmt: skip
    return out


def lateral_gust_psd(aircraft: Aircraft | None = None, omega=None, sigma: float = 1.0,
                     length_scale: float = 300.0, airspeed: float = 150.0,
                     damping_factor: float = 20.0) -> dict:
    """{"omega": rad/s, config ("free", "fixed"): {output: one-sided PSD}} of
    :data:`LATERAL_OUTPUTS` (g^2 s/rad for n_y, (rad/s)^2 s/rad for p and r, rad^2 s/rad for
    phi) for the Dryden side gust, with the tail's delay l/V exact in the frequency domain."""
    ac = aircraft or Aircraft.reference()
    omega = np.logspace(-2, 2, 400) if omega is None else np.asarray(omega, dtype=float)
    turb = Dryden(length_scale=length_scale, sigma=sigma, airspeed=airspeed)
    S_v = turb.psd("v", omega)
    out = {"omega": omega}
    for config, (model, tr) in _models(ac, airspeed, damping_factor).items():
        lin = linearize(model, tr)
        tau = model.arrays.ap[19] / airspeed
        names = list(lin.state_labels)
        lat = [names.index(s) for s in ("v", "p", "r", "phi")]
        A = np.asarray(lin.A)[np.ix_(lat, lat)]
        i_w, i_t = lin.input_labels.index("v_gust"), lin.input_labels.index("v_gust_tail")
        B = np.asarray(lin.B)[lat][:, [i_w, i_t]]
        i_ny = lin.output_labels.index("n_y")
        C = np.vstack([np.asarray(lin.C)[i_ny, lat], np.eye(4)[1:]])
        D = np.vstack([np.asarray(lin.D)[i_ny, [i_w, i_t]], np.zeros((3, 2))])
        spectra = {k: np.empty(omega.size) for k in LATERAL_OUTPUTS}
        eye = np.eye(4)
        for j, w in enumerate(omega):
            H = C @ np.linalg.solve(1j * w * eye - A, B) + D  # (4, 2)
            h = H[:, 0] + H[:, 1] * (np.exp(-1j * w * tau) - 1.0)
            for k, name in enumerate(LATERAL_OUTPUTS):
                spectra[name][j] = abs(h[k]) ** 2 * S_v[j]
        out[config] = spectra
    return out


def simulated_psd(run, name: str, segment_s: float = 20.0) -> tuple[np.ndarray, np.ndarray]:
    """(omega rad/s, one-sided PSD per rad/s) of a simulated record by Welch's method
    (Hann window, ``segment_s`` segments, half overlap; the mean removed), scaled so that it
    integrates over omega to the record's variance."""
    t = run.time
    fs = 1.0 / (t[1] - t[0])
    f, P = signal.welch(run[name], fs=fs, nperseg=int(segment_s * fs), detrend="constant")
    return 2.0 * np.pi * f, P / (2.0 * np.pi)


def plot_lateral_psd(linear: dict, encounter: dict, path: str | Path,
                     formats=("png", "svg")) -> list[Path]:
    """:func:`lateral_psd_figure` saved to ``path`` (suffixes added per format)."""
    from ..plotting import save

    return save(lateral_psd_figure(linear, encounter), path, formats)


def lateral_psd_figure(linear: dict, encounter: dict):
    """2 x 2 figure: PSDs of n_y, p, r, phi, linear (side gust only; free = fixed) beside the
    simulated encounters (all three components; Welch, first seed) of each case."""
    from ..plotting import plt

    fig, axes = plt.subplots(2, 2, figsize=(10, 7.5))
    units = {"n_y": "g²·s/rad", "p": "(rad/s)²·s/rad", "r": "(rad/s)²·s/rad", "phi": "rad²·s/rad"}
    colours = {"free": "tab:blue", "fixed": "tab:orange", "free+lateral": "tab:green"}
    for ax, name in zip(axes.flat, LATERAL_OUTPUTS, strict=True):
        ax.loglog(linear["omega"], linear["fixed"][name], "k-", lw=1.5,
                  label="linear, v gust (free = fixed)")
        ax.loglog(linear["omega"], linear["free"][name], "w:", lw=0.8)
        for case, run in encounter["records"].items():
            w, P = simulated_psd(run, name)
            keep = (w > 0) & (w <= linear["omega"][-1])
            ax.loglog(w[keep], P[keep], lw=0.8, color=colours.get(case), alpha=0.8,
                      ls="--" if case == "free" else "-", label=f"simulated, {case}")
        ax.set_title(name, loc="left", fontsize=9)
        ax.set_ylabel(f"PSD [{units[name]}]")
        ax.set_xlabel("ω [rad/s]")
        ax.grid(alpha=0.3, which="both")
    axes[0, 0].legend(fontsize=7, loc="lower left")
    c = encounter["conditions"]
    fig.suptitle(f"Lateral response to three-axis Dryden turbulence (L = {c['length']:g} m, "
                 f"σ = {c['sigma']:g} m/s)")
    fig.tight_layout()
    return fig


def linear_std(linear: dict) -> dict[str, dict[str, float]]:
    """{config: {output: standard deviation}}: the square roots of the linear PSDs' integrals
    over :func:`lateral_gust_psd`'s grid (trapezoidal)."""
    w = linear["omega"]
    return {c: {k: float(np.sqrt(np.trapezoid(linear[c][k], w))) for k in LATERAL_OUTPUTS}
            for c in ("free", "fixed")}
