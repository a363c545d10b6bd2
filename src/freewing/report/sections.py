"""The study sections of the HTML report: trim and modes, step responses, trajectories, the
flight through turbulence, gust spectra. Each reads only the results tree
(:mod:`freewing.report.results`)."""

from __future__ import annotations

from html import escape

from .markup import num, table

_MODE_KEYS = ("damping", "natural_frequency", "period", "time_to_half")
_METRICS = ("settling_time_s", "quasi_steady_time_s", "rms_deviation_g", "rms_deviation_late_g",
            "peak_deviation_late_g", "usable_duration_s", "min_airspeed", "altitude_gained_m",
            "window_end_reason")  # fmt: skip
_VARIANCES = ("var_nx_psd", "var_nx_lyapunov", "var_nz_psd", "var_nz_lyapunov")


def _approximation(m: dict) -> str:
    """The lateral mode's textbook approximation (Etkin & Reid, Cook; freewing.analysis.
    lateral_modes), "-" for the others and for results written before it existed."""
    re_, im = m.get("approximation_real", {}), m.get("approximation_imag", {})
    if not re_ or re_.get("value") is None:
        return "-"
    return f"{re_['value']:.4g} ± {im['value']:.4g}j 1/s"


def modes(r: dict, fig) -> str:
    """Trim of both wings, the mode tables and the eigenvalue figure."""
    V = num(r["trim"]["free"]["airspeed"])
    keys = [k for k in r["trim"]["free"] if k != "residual"]
    out = '<h2 id="modes">Trim and modes</h2>' + table(
        f"Trim of the free wing and of the wing locked at its trim deflection, {V}.",
        ["", *keys], [[kind, *(num(t[k], 6) for k in keys)] for kind, t in r["trim"].items()],
        set(range(1, len(keys) + 1)))  # fmt: skip
    for kind, ms in r["modes"].items():
        out += table(
            f"Modes of the {kind} wing linearized about its trim, fastest first.",
            ["mode", "eigenvalue", *_MODE_KEYS, "dominant", "textbook approximation"],
            [[escape(m["name"]), f"{m['eigenvalue_real']['value']:.4g} ± "
              f"{m['eigenvalue_imag']['value']:.4g}j 1/s", *(num(m[k]) for k in _MODE_KEYS),
              escape(", ".join(m["dominant"])), _approximation(m)] for m in ms],
            {1, 2, 3, 4, 5})  # fmt: skip
    return out + fig("modes", f"Eigenvalues of the free and the fixed wing linearized at {V}; "
                              "b) zooms on the slow modes.")  # fmt: skip


def steps(r: dict, fig) -> str:
    """The elevator and hinge-moment step figures and their summary table."""
    e, h = r["steps"]["elevator"], r["steps"]["hinge_moment"]
    rows = [[escape(f"{inp} {num(s['amplitude'])}"), escape(kind),
             num(s["phugoid_speed_peak"][kind]), num(s["peak_deviation"][kind]["airspeed"]),
             num(s["peak_deviation"][kind]["n_z"]),
             f"{max(x['value'] for x in s['nonlinear_vs_linear'][kind].values()):.2%}"]
            for inp, s in (("elevator", e), ("hinge moment", h))
            for kind in s["phugoid_speed_peak"]]  # fmt: skip
    return ('<h2 id="steps">Step responses (sec. IV.A)</h2>' +
            fig("step_elevator", f"Elevator step of {num(e['amplitude'])}: free vs fixed wing, "
                "nonlinear solid, linear dashed (paper Fig. 4).") +
            fig("step_hinge_moment", f"Hinge-moment step of {num(h['amplitude'])} on the free "
                "wing, nonlinear solid, linear dashed (paper Fig. 5).") +
            table(f"Over 0-{num(e['t_final'])}: the phugoid's part of the airspeed response "
                  "(modal decomposition), peak deviations, and how far the nonlinear response "
                  "departs from the linear one.",
                  ["step", "wing", "phugoid part of ΔV (peak)", "peak |ΔV|", "peak |Δn_z|",
                   "max |nonlinear − linear| / peak"], rows, {2, 3, 4, 5}))  # fmt: skip


def trajectories(r: dict, fig) -> str:
    """The zero-g and partial-g figures and metric tables."""
    out = '<h2 id="trajectories">Zero-g and partial-g trajectories (sec. IV.B)</h2>'
    for name, paper_fig in (("zero-g", 7), ("partial-g", 8)):
        t = r["trajectories"][name]
        cases = t["cases"]
        out += f"<h3>{escape(name)}, set-point {num(t['g_level'])}</h3>" + fig(
            name, f"Injected at θ0 = {num(cases['none']['theta0'])}, "
                  f"{num(r['trim']['free']['airspeed'])} with thrust cancelling drag: "
                  f"uncontrolled, alpha and alpha + n_z control (paper Fig. {paper_fig}).")
        out += table(f"Micro-g quality of the {name} cases (n_z of the payload).",
                     ["metric", *cases], [[k, *(num(cases[c][k]) for c in cases)]
                                          for k in _METRICS], set(range(1, len(cases) + 1)))
    m = r["trajectories"]["zero-g"]
    tol, late = num(m["cases"]["none"]["tolerance_g"]), num(m["cases"]["none"]["late_start_s"])
    return out + (f'<p class="note">settling: n_z within ±{tol} of the set-point from then on; '
                  f"transient: within ±{tol} of its own level over every "
                  f"{num(m['quasi_steady_window'])}; RMS/peak errors from settling, or from "
                  f"{late} (late), to the end of the usable window.</p>")  # fmt: skip


def encounter(r: dict, fig) -> str:
    """The flight through one turbulence field (Fig. 9): figure and standard deviations."""
    e, g = r["gust_encounter"], r["gust"]
    cases = e["cases"]
    keys = list(next(iter(cases.values())))
    return ('<h2 id="encounter">Flight through turbulence (sec. IV.C)</h2>' +
            fig("gust_encounter", f"Trimmed at {num(r['trim']['free']['airspeed'])} and flown "
                f"{num(e['t_final'])} through one Dryden field (L = {num(g['length'])}, σ = "
                f"{num(g['sigma'])}, seed {num(e['seed'])}): free, fixed and free wing with "
                "alpha control (paper Fig. 9).") +
            table("Standard deviations over the flight through the same field.",
                  ["quantity", *cases], [[k, *(num(cases[c][k]) for c in cases)] for k in keys],
                  set(range(1, len(cases) + 1))))  # fmt: skip


def gust(r: dict, fig) -> str:
    """The PSD and transfer-function figures, the variance, ratio and band tables."""
    g = r["gust"]
    head = ["configuration", "gust", "σ²_nx PSD", "σ²_nx Lyapunov", "σ²_nz PSD",
            "σ²_nz Lyapunov"]  # fmt: skip

    def rows(tab):
        return [[escape(x["configuration"]), escape(x["gust"]), *(num(x[k]) for k in _VARIANCES)]
                for x in tab]

    bands = g["band_variance_nz"]
    band_rows = [[escape(c), *(num(bands[b][c][gu]) for b in bands for gu in ("u", "w"))]
                 for c in bands["low"]]  # fmt: skip
    band_head = ["configuration"] + [f"{b} ({num(g['bands'][b]['from'], 3)} – "
                                     f"{num(g['bands'][b]['to'], 3)}), {gu}-gust"
                                     for b in bands for gu in ("u", "w")]  # fmt: skip
    turb = f"L = {num(g['length'])}, σ = {num(g['sigma'])}"
    return ('<h2 id="gust">Gust sensitivity (sec. IV.C)</h2>' +
            fig("psd", f"PSDs of n_x and n_z in Dryden turbulence ({turb}) for u and w gusts, "
                       "four configurations (paper Fig. 10).") +
            fig("transfer", f"Gust transfer-function magnitudes, tail gust delayed by "
                            f"{num(g['tail_delay'], 3)}.") +
            table(f"Variances of n_x and n_z per gust component ({turb}), by the PSD integral "
                  "and by the Lyapunov equation.", head, rows(g["variances"]), {2, 3, 4, 5}) +
            table("The same variances divided by the fixed wing's.", head,
                  rows(g["ratio_to_fixed"]), {2, 3, 4, 5}) +
            table("n_z variance by frequency band (PSD integrated over the band).", band_head,
                  band_rows, set(range(1, len(band_head)))))  # fmt: skip


def three_axis(r: dict, fig) -> str:
    """Three-axis turbulence (u, v, w together): lateral PSDs and the three-axis quality with
    95 % confidence intervals over the realisations; "" for results without it."""
    t = r.get("three_axis")
    if t is None:
        return ""
    cases = t["cases"]
    keys = list(next(iter(cases.values())))

    def cell(ci):
        return f"{num(ci['mean'])} [{num(ci['low'], 3)}, {num(ci['high'], 3)}]"

    n = len(t["seeds"]["value"])
    lin = t["linear_std"]["fixed"]
    return ('<h2 id="three-axis">Three-axis turbulence</h2>' +
            fig("lateral_psd", "PSDs of n_y, p, r and φ: linear theory for the side gust (the "
                "same for free and fixed wing: the hinge motion is symmetric) beside the "
                "simulated flights through u, v and w together (Welch, first realisation).") +
            table(f"Three-axis quality over {n} realisations of {num(t['t_final'])} each: mean "
                  "and 95 % confidence interval of the mean (Student t); error = |n − n_trim| "
                  "of the payload's specific force (n_x, n_y, n_z).",
                  ["quantity", *cases], [[k, *(cell(cases[c][k]) for c in cases)]
                                         for k in keys], set(range(1, len(cases) + 1))) +
            table("Standard deviations from linear theory (side gust only).",
                  ["", *lin], [["linear", *(num(v) for v in lin.values())]],
                  set(range(1, len(lin) + 1))))  # fmt: skip
