"""Figures of the study in the paper's layouts (:mod:`freewing.plotting`: style, colours,
panel layouts, atomic PNG and SVG)."""

from __future__ import annotations

import matplotlib
import numpy as np

from ..plotting import COLOURS, panel_title, paper_panels, plt, save
from ..scenarios.figures import reduced_g_figure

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


#: Window (s) of the min/max envelopes of the step figures: about two periods of the free
#: wing's wing mode (34.8 rad/s, period 0.18 s).
STEP_ENVELOPE_WINDOW = 0.4
#: About this many points of each envelope are drawn (the PNG looks the same, the SVG is small).
STEP_DRAWN_POINTS = 500


def step_figure(responses: dict, title: str):
    """Paper Figs. 4/5: four panel pairs a-d (α and θ; V and q; n_z and n_x; θ_w and s),
    lettered a1/a2 ... d1/d2; ``responses`` maps a label ("free", "fixed") to a
    :class:`freewing.analysis.step.StepResponse`. Each curve is drawn as its running min/max
    envelope over :data:`STEP_ENVELOPE_WINDOW` s: the free wing's lightly damped wing mode (about
    35 rad/s) shows as a band of its amplitude, nonlinear filled, linear dashed at its edges,
    and the slow motion stays readable through it; a curve without fast content is a line."""
    from ..plotting import running_envelope

    pairs = [("alpha", "theta"), ("airspeed", "q"), ("n_z", "n_x"), ("theta_w", "s")]
    fig, axes = paper_panels("step")
    for row, pair in enumerate(pairs):
        for col, key in enumerate(pair):
            ax = axes[row, col]
            label, unit, conv = _LABELS[key]
            for name, resp in responses.items():
                c = COLOURS.get(name, None)
                nl, li = resp.nonlinear[key], resp.linear[key]
                if conv is not None:
                    nl, li = conv(nl), conv(li)
                k = slice(None, None, max(1, len(resp.time) // STEP_DRAWN_POINTS))
                lo, hi = running_envelope(resp.time, nl, STEP_ENVELOPE_WINDOW)
                t, lo, hi = resp.time[k], lo[k], hi[k]
                ax.fill_between(t, lo, hi, color=c, alpha=0.3, lw=0)
                ax.plot(t, lo, color=c, lw=2.2, label=f"{name} wing, nonlinear")
                ax.plot(t, hi, color=c, lw=2.2)
                lo, hi = (x[k] for x in running_envelope(resp.time, li, STEP_ENVELOPE_WINDOW))
                ax.plot(t, lo, color="k", lw=0.9, ls=(0, (3, 2)), alpha=0.8,
                        label="linear (each wing)" if name == next(iter(responses)) else None)
                ax.plot(t, hi, color="k", lw=0.9, ls=(0, (3, 2)), alpha=0.8)
            ax.set_ylabel(f"Δ{label.split()[-1]} [{unit}]")
            ax.grid(alpha=0.3)
            panel_title(ax, f"{'abcd'[row]}{col + 1}", label)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    handles.append(plt.Rectangle((0, 0), 1, 1, color="0.6", alpha=0.3))
    labels.append(f"band: min to max over {STEP_ENVELOPE_WINDOW:g} s (fast oscillation)")
    axes[0, 0].legend(handles, labels, fontsize=7, loc="best")
    fig.suptitle(f"{title}\nnonlinear: solid, filled between its running min and max over "
                 f"{STEP_ENVELOPE_WINDOW:g} s (the wing mode's band); linear: black dashed",
                 fontsize=11)  # fmt: skip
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
    """Eigenvalues (1/s) of the free and the fixed wing in the complex plane, named in words:
    a) the fast modes (|λ| >= 0.5 1/s), b) the slow ones (phugoid, spiral); neutral modes
    (|λ| < ZERO_EIG: position, heading, altitude) left out. A mode the two aircraft share
    (same eigenvalue within 0.1 %) carries one label; labels are placed where they overlap
    neither another label nor the axes' edges. ``modes_by_kind`` maps "free"/"fixed" to lists
    of :class:`freewing.analysis.modes.Mode`."""
    from ..analysis.modes import ZERO_EIG

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.8))
    for ax, slow in zip(axes, (False, True), strict=True):
        labels = []  # (x, y, text, colour)
        for kind, mode_list in modes_by_kind.items():
            shown = [m for m in mode_list if (m.natural_frequency < 0.5) == slow
                     and m.natural_frequency > ZERO_EIG]  # fmt: skip
            re = np.array([m.eigenvalue_real for m in shown])
            im = np.array([m.eigenvalue_imag for m in shown])
            ax.scatter(np.r_[re, re], np.r_[im, -im], color=COLOURS[kind], marker="x"
                       if kind == "fixed" else "o", facecolors="none" if kind == "free"
                       else None, label=f"{kind} wing", zorder=3)  # fmt: skip
            for m in shown:
                twin = [i for i, (x, y, _, _) in enumerate(labels)
                        if abs(complex(x, y) - complex(m.eigenvalue_real, m.eigenvalue_imag))
                        <= 1e-3 * m.natural_frequency]  # fmt: skip
                if twin:
                    x, y, text, _ = labels[twin[0]]
                    labels[twin[0]] = (x, y, f"{text} (both)", "k")
                else:
                    labels.append((m.eigenvalue_real, m.eigenvalue_imag,
                                   f"{m.label} ({kind})", COLOURS[kind]))  # fmt: skip
        ax.axvline(0.0, color="k", lw=0.6)
        ax.axhline(0.0, color="k", lw=0.6)
        ax.margins(x=0.18, y=0.12)
        ax.set_xlabel("real part [1/s]")
        ax.xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(6))
        ax.set_ylabel("imaginary part [rad/s]")
        ax.grid(alpha=0.3)
        ax.set_title("b) slow modes (|λ| < 0.5 1/s)" if slow else "a) fast modes (|λ| ≥ 0.5 1/s)",
                     loc="left", fontsize=9)  # fmt: skip
        axes[0].legend(fontsize=8, loc="lower left")
        _place_labels(fig, ax, [(x, y, t.replace(" (free) (both)", " (both)"), c)
                                for x, y, t, c in labels])  # fmt: skip
    fig.suptitle("Eigenvalues of the linearized free and fixed wing (upper half-plane named)")
    fig.tight_layout()
    return fig


def _place_labels(fig, ax, labels) -> None:
    """Annotate each (x, y, text, colour) beside its point at the first of a few offsets
    where the text overlaps no marker, no label placed before and stays inside the axes; a
    thin leader line joins a label set further off to its point."""
    from matplotlib.transforms import Bbox

    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    box = ax.get_window_extent(renderer)
    placed = []
    for coll in ax.collections:
        for px, py in ax.transData.transform(coll.get_offsets()):
            placed.append(Bbox([[px - 6, py - 6], [px + 6, py + 6]]))
    offsets = [(7, 5, "left"), (7, -13, "left"), (-7, 5, "right"), (-7, -13, "right"),
               (10, 20, "left"), (-10, 20, "right"), (10, -28, "left"), (-10, -28, "right"),
               (20, 34, "left"), (-20, 34, "right"), (20, -42, "left"), (-20, -42, "right")]
    for x, y, text, colour in sorted(labels, key=lambda item: -item[1]):
        for dx, dy, ha in offsets:
            far = abs(dy) > 14
            t = ax.annotate(text, (x, y), xytext=(dx, dy), textcoords="offset points",
                            fontsize=7, color=colour, ha=ha, va="center" if far else "baseline",
                            arrowprops={"arrowstyle": "-", "lw": 0.5, "color": colour,
                                        "shrinkA": 0, "shrinkB": 4} if far else None)
            ext = t.get_window_extent(renderer)
            inside = (ext.x0 >= box.x0 + 2 and ext.x1 <= box.x1 - 2 and ext.y0 >= box.y0 + 2
                      and ext.y1 <= box.y1 - 2)  # fmt: skip
            if inside and not any(ext.overlaps(p) for p in placed):
                placed.append(ext)
                break
            t.remove()
        else:
            placed.append(ax.annotate(text, (x, y), xytext=(6, 6), textcoords="offset points",
                                      fontsize=7, color=colour).get_window_extent(renderer))
