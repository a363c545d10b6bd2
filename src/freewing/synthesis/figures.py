"""Figures of the designs at one design point (``freewing control design --out``): where the
n_z variance lives (cumulative sigma against frequency), sigma(n_z) against actuator use for
the designs and the bound, the recommended design's loops at each actuator (Bode, Nichols,
disk margins), the paper's PI against loop gain and servo bandwidth (root locus), and the
probability of leaving the +-0.01 g band within T."""

from __future__ import annotations

import math

import control
import numpy as np

from ..plotting import plt, save
from . import designs as ds
from .verdicts import (
    closed_loop,
    exit_probability,
    filtered_rate_rms,
    frequency_response,
    loop_at_a_time,
    rms,
)

#: Band of the microgravity requirement, g.
BAND = 0.01
OMEGA = np.logspace(-3, 3, 600)


def _shown(res):
    """(name, closed loop) of the stable designs, then the bound."""
    out = [(n, closed_loop(res.plant, d.controller)) for n, d in res.designs.items()
           if d.verdict.stable]
    return out + [("bound", ds.bound(res.plant, res.weights))]


def cumulative_psd(cl, output="payload_n_z", omega=OMEGA) -> np.ndarray:
    """sqrt of int_0^omega S(w) dw, S the one-sided PSD |H|^2 / pi of ``output`` (unit white
    inputs, the convention of :mod:`freewing.environment.turbulence`)."""
    H = frequency_response(cl[cl.output_labels.index(output), :], omega)[:, 0, :]
    S = (np.abs(H) ** 2).sum(axis=1) / math.pi
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (S[1:] + S[:-1]) * np.diff(omega))])
    return np.sqrt(cum)


def cumulative_figure(res, path):
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for name, cl in _shown(res):
        ax.loglog(OMEGA, cumulative_psd(cl), label=name, lw=2.2 if name == "bound" else 1.4,
                  ls="--" if name == "bound" else "-", color="k" if name == "bound" else None)
    ax.set_ylim(1e-4, None)
    ax.set_xlabel("frequency ω [rad/s]")
    ax.set_ylabel("cumulative σ(n_z) below ω [g]")
    ax.set_title(f"Where the payload's n_z lives ({res.trim.airspeed:g} m/s, n = "
                 f"{res.trim.load_factor:g}; Dryden σ = 1 m/s)", fontsize=10)
    ax.axhline(BAND / 3, color="0.5", lw=0.8, ls=":")
    ax.text(OMEGA[0], BAND / 3, " 3σ = 0.01 g", va="bottom", fontsize=8, color="0.4")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    return save(fig, path)


def tradeoff_figure(res, path, efforts=np.logspace(-1.5, 1.0, 9)):
    """sigma(n_z) against the hinge motor's 3 sigma rate use for the designs (points) and the
    bound at several effort weights (line)."""
    fig, ax = plt.subplots(figsize=(7, 4.2))
    room = ds.headroom(res.plant)
    rate_lim = room["hinge_moment"][1]
    pts = []
    for e in efforts:
        w = ds.Weights(**{**res.weights.__dict__, "effort": float(e)})
        r = rms(ds.bound(res.plant, w))
        pts.append((3 * r["hinge_moment_rate"] / rate_lim, r["payload_n_z"]))
    x, y = np.array(pts).T
    ax.loglog(x, y, "k--", lw=2, label="bound (full information, effort weight varied)")
    for (name, d), marker in zip(res.designs.items(), "osD^vP*X", strict=False):
        if d.verdict.stable:
            r = d.verdict.rms
            ax.plot(3 * r["hinge_moment_rate"] / rate_lim, r["payload_n_z"], marker,
                    mfc="none", ms=9, mew=1.5,
                    label=name + ("" if d.shipped else " (not shipped)"))
    ax.axvline(1.0, color="0.5", lw=0.8, ls=":")
    ax.set_xlabel("hinge motor: 3σ torque rate / rate limit [-]")
    ax.set_ylabel("σ(n_z) [g]")
    ax.set_title("σ(n_z) against actuator use: designs and the physical bound", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    return save(fig, path)


def loops_figure(res, name, path):
    """Bode and Nichols of the loop at each actuator of design ``name`` (others closed)."""
    d = res.designs[name]
    K = d.controller
    P = res.plant.open_loop(K.input_labels, K.output_labels)
    Lw = -frequency_response(K, OMEGA) @ frequency_response(P, OMEGA)
    loops = loop_at_a_time(Lw)
    fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(12, 3.8))
    for i, c in enumerate(K.output_labels):
        m = d.verdict.margins[f"input:{c}"]
        g = m["gain_margin_db"]
        lab = f"{c}: {'inf' if not math.isfinite(g) else f'{g:.1f}'} dB / " \
              f"{m['phase_margin_deg']:.0f}°"
        mag, ph = 20 * np.log10(np.abs(loops[:, i])), np.degrees(np.unwrap(np.angle(loops[:, i])))
        ph = ph - 360.0 * np.round((ph[np.argmin(np.abs(mag))] + 180.0) / 360.0)  # -180 at 0 dB
        a1.semilogx(OMEGA, mag, label=lab)
        a2.semilogx(OMEGA, ph)
        a3.plot(ph, mag)
    a1.axhline(0, color="k", lw=0.6)
    a1.set_ylabel("|L| [dB]")
    a2.set_ylabel("phase of L [deg]")
    for a in (a1, a2):
        a.set_xlabel("ω [rad/s]")
        a.grid(True, which="both", alpha=0.3)
    a3.plot([-180], [0], "k+", ms=12)
    a3.set_xlabel("phase [deg]")
    a3.set_ylabel("|L| [dB]")
    a3.set_ylim(-60, 40)
    a3.grid(True, alpha=0.3)
    a1.legend(fontsize=7, title="disk margins", title_fontsize=7)
    fig.suptitle(f"{name}: loop at each actuator, the other loops closed", fontsize=10)
    fig.tight_layout()
    return save(fig, path)


def root_locus_figure(paper_plant, path, gains=np.linspace(0.05, 1.5, 30),
                      bandwidths=np.geomspace(10.0, 300.0, 30)):
    """The paper's PI loops on the paper's plant behind a second-order elevator servo
    (damping 0.7): closed-loop eigenvalues against the loop-gain factor (servo 30 rad/s)
    and against the servo bandwidth (Table 2 gains)."""
    from .plant import servo

    def eig(k, w):
        K = ds.pi({c: (k * a, k * b) for c, (a, b) in ds.PAPER_GAINS.items()},
                  {"elevator": None, "hinge_moment": ds.PI_FILTER_S}).copy()
        s = servo(w, 0.7, "elevator")[0, :]
        ser = control.append(s, control.ss([], [], [], [[1.0]])) * K
        ser = control.ss(ser.A, ser.B, ser.C, ser.D, inputs=["alpha_inertial", "n_z"],
                         outputs=["elevator", "hinge_moment"])
        return np.linalg.eigvals(closed_loop(paper_plant, ser).A)

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    for ax, values, lab, fn in ((axes[0], gains, "gain factor × Table 2 (servo 30 rad/s)",
                                 lambda v: eig(v, 30.0)),
                                (axes[1], bandwidths, "servo bandwidth [rad/s] (Table 2)",
                                 lambda v: eig(1.0, v))):  # fmt: skip
        for v in values:
            e = fn(v)
            e = e[(np.abs(e) < 60) & (np.abs(e.real) < 20)]
            sc = ax.scatter(e.real, e.imag, c=np.full(e.size, v), cmap="viridis", s=8,
                            vmin=values.min(), vmax=values.max())
        fig.colorbar(sc, ax=ax, label=lab)
        ax.axvline(0, color="r", lw=0.8)
        ax.set_xlabel("Re λ [1/s]")
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("Im λ [rad/s]")
    fig.suptitle("The paper's PI loops: closed-loop eigenvalues against gain and servo "
                 "bandwidth (right of the red line: unstable)", fontsize=10)
    fig.tight_layout()
    return save(fig, path)


def exit_figure(res, path, T=np.logspace(-2.0, 1.5, 141)):
    """P(|n_z| leaves +-0.01 g within T) of each stable design and of the bound (Rice)."""
    fig, ax = plt.subplots(figsize=(7, 4.2))
    bw = res.plant.aircraft.sensors.accelerometer.bandwidth_rad_s
    for name, cl in _shown(res):
        s, sd = filtered_rate_rms(cl, "payload_n_z", bw)
        ax.semilogx(T, exit_probability(s, sd, BAND, T), label=f"{name} (σ {s:.4f} g)",
                lw=2.2 if name == "bound" else 1.4, ls="--" if name == "bound" else "-",
                color="k" if name == "bound" else None)
    ax.set_xlabel("T [s]")
    ax.set_ylabel("P(|n_z| leaves ±0.01 g within T)")
    ax.set_ylim(-0.02, 1.02)
    ax.set_title("Leaving the band (linear, Gaussian; Rice crossing rate; n_z through the "
                 "accelerometer's lag)", fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    return save(fig, path)


def all_figures(res, folder, paper_plant=None) -> list:
    """Every figure of ``res`` into ``folder``; the root locus needs the paper plant."""
    out = cumulative_figure(res, folder / "cumulative_sigma_nz")
    out += tradeoff_figure(res, folder / "sigma_nz_vs_actuator_use")
    if res.recommended:
        out += loops_figure(res, res.recommended, folder / "loops")
    if paper_plant is not None:
        out += root_locus_figure(paper_plant, folder / "root_locus_paper_pi")
    out += exit_figure(res, folder / "band_exit_probability")
    return out
