"""Figures of the study in the paper's layouts (:mod:`freewing.plotting`: style, colours,
panel layouts, atomic PNG and SVG)."""

from __future__ import annotations

import matplotlib
import numpy as np

from ..plotting import COLOURS, paper_panels, plt, save

__all__ = ["COLOURS", "modes_figure", "psd_figure", "reduced_g_figure", "save", "step_figure",
           "transfer_figure"]  # fmt: skip

_LABELS = {
    "alpha": ("fuselage α", "deg", np.degrees),
    "theta": ("pitch θ", "deg", np.degrees),
    "airspeed": ("airspeed V", "m/s", None),
    "q": ("pitch rate q", "deg/s", np.degrees),
    "n_z": ("normal specific acceleration n_z", "g", None),
    "n_x": ("longitudinal specific acceleration n_x", "g", None),
    "theta_w": ("wing deflection θ_w", "deg", np.degrees),
    "s": ("hinge rate s", "deg/s", np.degrees),
}


def step_figure(responses: dict, title: str):
    """Paper Figs. 4/5 layout: four panels (α and θ; V and q; n_z and n_x; θ_w and s), each
    with two quantities on twin axes; ``responses`` maps a label ("free", "fixed") to a
    :class:`freewing.analysis.step.StepResponse`. Nonlinear solid, linear dashed."""
    pairs = [("alpha", "theta"), ("airspeed", "q"), ("n_z", "n_x"), ("theta_w", "s")]
    fig, axes = paper_panels("step")
    for row, pair in enumerate(pairs):
        for col, key in enumerate(pair):
            ax = axes[row, col]
            label, unit, conv = _LABELS[key]
            for name, resp in responses.items():
                c = COLOURS.get(name, None)
                nl = resp.nonlinear[key]
                li = resp.linear[key]
                if conv is not None:
                    nl, li = conv(nl), conv(li)
                ax.plot(resp.time, nl, color=c, lw=1.4, label=f"{name}, nonlinear")
                ax.plot(resp.time, li, color=c, lw=1.0, ls="--", label=f"{name}, linear")
            ax.set_ylabel(f"Δ{label} [{unit}]")
            ax.grid(alpha=0.3)
            ax.set_title(f"{'abcd'[row]}) {label}", fontsize=9, loc="left")
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    axes[0, 0].legend(fontsize=7, loc="best")
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def _gust_grid(models, curve, title, ylabel, suptitle, omega=None):
    """The 2 x 2 layout of paper Fig. 10: rows u and w gusts, columns n_x and n_z, the four
    configurations log-log against omega (rad/s); ``curve(conf, gust, resp, omega)`` gives
    the plotted values, ``title(gust, resp)`` each panel's title after its letter."""
    from ..analysis.spectra import CONFIGURATIONS

    omega = np.logspace(-3, 2.5, 2000) if omega is None else omega
    fig, axes = paper_panels("gust_spectra")
    for row, gust in enumerate(("u", "w")):
        for col, resp in enumerate(("n_x", "n_z")):
            ax = axes[row, col]
            for conf in CONFIGURATIONS:
                ax.loglog(omega, curve(conf, gust, resp, omega), color=COLOURS[conf], lw=1.2,
                          label=conf)  # fmt: skip
            ax.set_title(f"{'abcd'[2 * row + col]}) {title(gust, resp)}", loc="left",
                         fontsize=9)  # fmt: skip
            ax.set_ylabel(ylabel(resp))
            ax.grid(alpha=0.3, which="both")
    for ax in axes[-1]:
        ax.set_xlabel("ω [rad/s]")
    axes[0, 0].legend(fontsize=8)
    fig.suptitle(suptitle)
    fig.tight_layout()
    return fig


def psd_figure(models, omega=None):
    """Paper Fig. 10: S_nxnx and S_nznz (g^2 s/rad) for u-gusts (a, b) and w-gusts (c, d)."""
    def sub(resp):
        return "x" if resp == "n_x" else "z"

    t = models.turbulence
    return _gust_grid(
        models, models.psd,
        lambda gust, resp: f"S_n{sub(resp)}n{sub(resp)}, {gust}-gust",
        lambda resp: f"S_n{sub(resp)}n{sub(resp)} [g² s/rad]",
        f"Power spectral densities in Dryden turbulence (L = {t.length_scales['w']:g} m, "
        f"σ = {t.sigmas['w']:g} m/s, V = {t.airspeed:g} m/s)", omega,
    )  # fmt: skip


def transfer_figure(models, omega=None):
    """|H_nx,ug|, |H_nz,ug|, |H_nx,wg|, |H_nz,wg| (g per m/s), tail gust delayed."""
    return _gust_grid(
        models, lambda *a: np.abs(models.transfer(*a)),
        lambda gust, resp: f"|H {resp}, {gust}_gust|", lambda resp: "[g / (m/s)]",
        "Gust transfer functions (linearized closed loops)", omega,
    )  # fmt: skip


def modes_figure(modes_by_kind: dict):
    """Eigenvalues (1/s) of the free and the fixed wing in the complex plane, named; ``(a)``
    every mode, ``(b)`` the slow modes (|λ| < 0.5 1/s: phugoid, spiral); integrators
    (|λ| < ZERO_EIG) left out. ``modes_by_kind`` maps "free"/"fixed" to lists of
    :class:`freewing.analysis.modes.Mode`."""
    from ..analysis.modes import ZERO_EIG

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.6))
    for ax, slow in zip(axes, (False, True), strict=True):
        for kind, mode_list in modes_by_kind.items():
            shown = [m for m in mode_list if (m.natural_frequency < 0.5) == slow
                     and m.natural_frequency > ZERO_EIG]  # fmt: skip
            re = np.array([m.eigenvalue_real for m in shown])
            im = np.array([m.eigenvalue_imag for m in shown])
            ax.scatter(np.r_[re, re], np.r_[im, -im], color=COLOURS[kind], marker="x"
                       if kind == "fixed" else "o", facecolors="none" if kind == "free"
                       else None, label=f"{kind} wing")  # fmt: skip
            for m in shown:
                ax.annotate(m.name, (m.eigenvalue_real, m.eigenvalue_imag), fontsize=7,
                            color=COLOURS[kind], xytext=(4, 4 if kind == "free" else -10),
                            textcoords="offset points")  # fmt: skip
        ax.axvline(0.0, color="k", lw=0.6)
        ax.axhline(0.0, color="k", lw=0.6)
        ax.set_xlabel("real part [1/s]")
        ax.xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(6))
        ax.set_ylabel("imaginary part [rad/s]")
        ax.grid(alpha=0.3)
        ax.set_title("b) slow modes (|λ| < 0.5 1/s)" if slow else "a) all modes", loc="left",
                     fontsize=9)  # fmt: skip
    axes[0].legend(fontsize=8)
    fig.suptitle("Eigenvalues of the linearized free and fixed wing")
    fig.tight_layout()
    return fig


def reduced_g_figure(results: dict, g_level: float, title: str):
    """Paper Figs. 7/8 layout for {case: SimulationResult} of the cases "none", "alpha",
    "alpha+nz": a) n_z uncontrolled vs alpha control, b) n_z alpha vs alpha + n_z control,
    c) elevator, d) hinge moment, e) fuselage α, f) wing deflection θ_w; dotted: the set-point
    and, per case, the end of the usable window (``res.metrics["window_end_s"]``)."""
    panels = [("a) n_z [g]", "n_z", ("none", "alpha"), 1.0),
              ("b) n_z [g]", "n_z", ("alpha", "alpha+nz"), 1.0),
              ("c) elevator δe [deg]", "elevator", None, 180.0 / np.pi),
              ("d) hinge moment M [N m]", "hinge_moment", None, 1.0),
              ("e) fuselage α [deg]", "alpha", None, 180.0 / np.pi),
              ("f) wing deflection θ_w [deg]", "theta_w", None, 180.0 / np.pi)]  # fmt: skip
    fig, axes = paper_panels("reduced_g")
    for ax, (label, key, cases, scale) in zip(axes.ravel(), panels, strict=True):
        for case, res in results.items():
            if cases is None or case in cases:
                ax.plot(res.time, res[key] * scale, color=COLOURS[case], lw=1.1, label=case)
                if key == "n_z":
                    ax.axvline(res.metrics["window_end_s"], color=COLOURS[case], lw=0.7, ls=":")
        if key == "n_z":
            ax.axhline(g_level, color="k", lw=0.7, ls=":", label="set-point")
            ax.set_ylim(g_level - 0.15, g_level + 0.15)
        ax.set_title(label, loc="left", fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    fig.suptitle(title)
    fig.tight_layout()
    return fig
