"""The study sections of the HTML report: trim and modes, step responses, trajectories, the
flight through turbulence, gust spectra. Each reads only the results tree
(:mod:`freewing.study.results`)."""

from __future__ import annotations

from html import escape

from ..analysis.modes import MODE_LABELS, ZERO_EIG
from ..plotting import CASE_LABELS
from .markup import halving, num, symbols, table, value, verdict, words

#: Where the report's readers find the readings explained (relative to the repository).
DOCS = "docs/against-the-paper.md"


def _alpha_words(r: dict) -> str:
    """Which alpha each controller measures, in words, from results["model"]."""
    m = r.get("model", {}).get("alpha_measurement", "inertial")
    how = ("inertially: atan(w/u) of the inertial velocity, blind to gusts" if m == "inertial"
           else "by air data (a vane): the gusts included")  # fmt: skip
    return (f"The alpha controller measures the fuselage α {how}; the n_z controller measures "
            f"n_z at the payload (see {DOCS}, 'What α is').")


def _damping_words(r: dict) -> str:
    m = r.get("model", {})
    k = m.get("damping_factor")
    aero = ("quasi-steady thin-airfoil wing damping" if m.get("wing_pitch_damping") ==
            "thin-airfoil" else "the wing's aerodynamic (ac plunge) damping")  # fmt: skip
    return f"Hinge damping: {aero}" + (f" + {k:g} × it added mechanically." if k else ".")

_MODE_KEYS = ("damping", "natural_frequency", "period", "time_to_half")
_METRICS = ("settling_time_s", "quasi_steady_time_s", "rms_deviation_g", "rms_deviation_late_g",
            "peak_deviation_late_g", "usable_duration_s", "min_airspeed", "altitude_gained_m",
            "window_end_reason")  # fmt: skip
_WINGS = {"free": "free wing", "fixed": "fixed wing", "free+alpha": "free wing + alpha control"}
_VARIANCES = ("var_nx_psd", "var_nx_lyapunov", "var_nz_psd", "var_nz_lyapunov")


def _approximation(m: dict) -> str:
    """The lateral mode's textbook approximation (Etkin & Reid, Cook; freewing.analysis.
    lateral_modes) in 1/s, an en dash for the others and for results written before it
    existed."""
    re_, im = m.get("approximation_real") or {}, m.get("approximation_imag") or {}
    if re_.get("value") is None:
        return "–"
    return _eigenvalue({"eigenvalue_real": re_, "eigenvalue_imag": im})


def modes(r: dict, fig) -> str:
    """Trim of both wings, the mode tables and the eigenvalue figure."""
    V = num(r["trim"]["free"]["airspeed"])
    keys = [k for k in r["trim"]["free"] if k != "residual"]
    out = '<h2 id="modes">Trim and modes</h2>' + table(
        f"Trim of the free wing and of the wing locked at its trim deflection, {V}.",
        ["", *map(words, keys)],
        [[kind, *(num(t[k], 6) for k in keys)] for kind, t in r["trim"].items()],
        set(range(1, len(keys) + 1)))  # fmt: skip
    for kind, ms in r["modes"].items():
        shown = [m for m in ms if m["natural_frequency"]["value"] >= ZERO_EIG]
        neutral = ", ".join(MODE_LABELS.get(m["name"], m["name"]) for m in ms if m not in shown)
        out += table(
            f"Modes of the {kind} wing linearized about its trim, fastest first"
            + (f"; not shown: {neutral} (|λ| < {ZERO_EIG:g} 1/s)." if neutral else "."),
            ["mode", "eigenvalue [1/s]", *map(words, _MODE_KEYS), "dominant motion",
             "textbook approximation [1/s]"],
            [[_mode_label(m), _eigenvalue(m),
              *(halving(m[k]) if k == "time_to_half" else num(m[k]) for k in _MODE_KEYS),
              escape(symbols(", ".join(m["dominant"]))), _approximation(m)] for m in shown],
            {1, 2, 3, 4, 5, 7})  # fmt: skip
    return out + fig("modes", f"Eigenvalues of the free and the fixed wing linearized at {V}; "
                              "b) zooms on the slow modes.")  # fmt: skip


def _mode_label(m: dict) -> str:
    """The mode's name in words; a growing one (Re λ > 0: a divergence or a growing
    oscillation) flagged "unstable" (its time to double is in the table's last column)."""
    label = escape(MODE_LABELS.get(m["name"], m["name"]))
    re_ = m["eigenvalue_real"]["value"]
    growing = re_ is not None and re_ > ZERO_EIG
    return f'{label} <strong class="unstable">unstable</strong>' if growing else label


def _eigenvalue(m: dict) -> str:
    re, im = m["eigenvalue_real"]["value"], m["eigenvalue_imag"]["value"]
    return value(re) if abs(im) < 1e-12 else f"{value(re)} ± {value(im)}j"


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
                "nonlinear solid, linear dashed; a band: the running min to max of the wing "
                "mode's fast oscillation (paper Fig. 4).") +
            fig("step_hinge_moment", f"Hinge-moment step of {num(h['amplitude'])} on the free "
                "wing, nonlinear solid, linear dashed; a band: the running min to max of the "
                "wing mode's fast oscillation (paper Fig. 5).") +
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
                  f"uncontrolled, alpha and alpha + n_z control (paper Fig. {paper_fig}). "
                  f"{_alpha_words(r)} Without wind the two α are the same. "
                  f"{_damping_words(r)} "
                  "Dotted: the set-point and, in each case's colour, the end of its usable "
                  "window; the n_z axes are clipped about the set-point, the insets show the "
                  "whole range of the entry from 1 g.")
        out += table(f"Micro-g quality of the {name} cases (n_z of the payload).",
                     ["metric", *(CASE_LABELS.get(c, c) for c in cases)],
                     [[words(k), *(num(cases[c][k]) for c in cases)]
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
                f"alpha control (paper Fig. 9). {_alpha_words(r)} {_damping_words(r)}") +
            table("Standard deviations over the flight through the same field.",
                  ["quantity", *(_WINGS.get(c, c) for c in cases)],
                  [[words(k), *(num(cases[c][k]) for c in cases)] for k in keys],
                  set(range(1, len(cases) + 1))))  # fmt: skip


def gust(r: dict, fig) -> str:
    """The PSD and transfer-function figures, the variance, ratio and band tables."""
    g = r["gust"]
    head = ["configuration", "gust", "σ²_nx by the PSD", "σ²_nx by Lyapunov", "σ²_nz by the PSD",
            "σ²_nz by Lyapunov"]  # fmt: skip

    def rows(tab):
        return [[escape(x["configuration"]), escape(x["gust"]), *(num(x[k]) for k in _VARIANCES)]
                for x in tab]

    bands = g["band_variance_nz"]
    band_rows = [[escape(c), *(num(bands[b][c][gu]) for b in bands for gu in ("u", "w"))]
                 for c in bands["low"]]  # fmt: skip
    band_head = ["configuration"] + [f"{words(b)} ({num(g['bands'][b]['from'], 3)} – "
                                     f"{num(g['bands'][b]['to'], 3)}), {gu}-gust"
                                     for b in bands for gu in ("u", "w")]  # fmt: skip
    turb = f"L = {num(g['length'])}, σ = {num(g['sigma'])}"
    return ('<h2 id="gust">Gust sensitivity (sec. IV.C)</h2>' +
            fig("psd", f"PSDs of n_x and n_z in Dryden turbulence ({turb}) for u and w gusts, "
                       f"four configurations (paper Fig. 10). {_alpha_words(r)} "
                       f"{_damping_words(r)}") +
            fig("transfer", f"Gust transfer-function magnitudes, tail gust (and the wing's "
                            f"downwash) delayed by {num(g['tail_delay'], 3)}. "
                            f"{_alpha_words(r)}") +
            table(f"Variances of n_x and n_z per gust component ({turb}), by the PSD integral "
                  "and by the Lyapunov equation.", head, rows(g["variances"]), {2, 3, 4, 5}) +
            table("The same variances divided by the fixed wing's.", head,
                  rows(g["ratio_to_fixed"]), {2, 3, 4, 5}) +
            table("n_z variance by frequency band (PSD integrated over the band).", band_head,
                  band_rows, set(range(1, len(band_head)))))  # fmt: skip


def _cell(j: dict, changed: bool = False) -> str:
    """A verdict badge with its headline number (a changed verdict in bold)."""
    n = j["number"]
    text = "never" if n is None else f"{n:.3g}" + ("" if j["unit"] == "-" else f" {j['unit']}")
    badge = verdict(j["verdict"])
    why = j.get("reason")
    tail = f'<span class="why">: {escape(why)}</span>' if why else ""
    return (f"<b>{badge}</b> {escape(text)}{tail}" if changed
            else f"{badge} {escape(text)}{tail}")


def robustness(r: dict, fig) -> str:
    """The robustness table (claim x reading -> verdict with its headline number), its
    headline, the readings in words, and a figure per reading that changes a verdict."""
    rb = r["robustness"]
    readings, base = rb["readings"], rb["baseline"]["claims"]
    claims = r["comparison"]["claims"]
    head = ["#", "claim", "headline number", "baseline",
            *(f"{words(x['key'])}: {x['alternative']}" for x in readings)]
    rows = [[str(i), escape(words(c["key"])), escape(c["number_label"]), _cell(base[c["key"]]),
             *(_cell(x["claims"][c["key"]], c["key"] in x["changed"]) for x in readings)]
            for i, c in enumerate(claims, 1)]  # fmt: skip
    listing = "".join(
        f"<li><b>{escape(words(x['key']))}</b>, {escape(x['question'])} ({escape(x['where'])}): "
        f"baseline {escape(x['baseline'])}; changed to {escape(x['alternative'])}.</li>"
        for x in readings)  # fmt: skip
    figs = "".join(
        fig(f"reading_{x['key']}", f"Reading '{words(x['key'])}' ({x['alternative']}): the "
            "headline "
            "number of each claim whose verdict it changes, baseline and reading; dashed: "
            "where the verdict turns.") for x in readings if x["changed"])  # fmt: skip
    return ('<h3 id="robustness">Robustness: every claim under every reading</h3>'
            f"<p><b>{escape(rb['headline']['text'])}</b></p>"
            "<p>Each reading is a choice the paper leaves open, changed one at a time from the "
            "baseline; an aircraft changed by a reading is recalibrated to the baseline's trim. "
            f"Explained in {DOCS}.</p><ul>{listing}</ul>" +
            table("Verdict and headline number of every claim under the baseline and under "
                  "each reading changed alone (bold: the verdict changes).", head, rows) + figs)


def mission(r: dict, fig) -> str:
    """Beyond the paper: the whole parabola (:mod:`freewing.study.mission_stage`) --
    phases, payload metrics per control case, target levels, the plan, weather availability,
    and the published anchors beside them."""
    m = r["mission"]
    st = m["start"]
    cases = m["cases"]
    first = next(iter(m["phases"]))
    out = ('<h2 id="mission">Beyond the paper: the whole parabola</h2><p>One whole mission on '
           f"the nonlinear model: level flight at {num(st['airspeed'])} and "
           f"{num(st['altitude'])}, pull-up at {num(st['n_pull'])} to γ = "
           f"{num(st['gamma_entry'])}, a transition limited to {num(st['jerk'])}, the arc, "
           f"pull-out and recovery above the floor {num(st['floor'])} (docs/mission.md).</p>")
    out += fig("mission", "Zero-g mission of the free wing (alpha + n_z control) and of the "
                          "fixed-wing twin (elevator n_z loop): trajectory with the phases "
                          "shaded, payload n_z and n_x with the ±0.01 g and ±0.05 g bands.")
    out += table("Phases of the free wing's mission (alpha + n_z) and what ended each.",
                 ["phase", "start", "end", "ended by", "least n_z", "largest n_z"],
                 [[escape(p["phase"]), num(p["start_s"]), num(p["end_s"]),
                   escape(symbols(p["ended_by"])), num(p["min_n_z"]), num(p["max_n_z"])]
                  for p in m["phases"].get("alpha+nz", m["phases"][first])],
                 {1, 2, 4, 5})  # fmt: skip
    keys = [k for k in next(iter(cases.values())) if k not in ("end_reason", "arc_ended_by")]
    out += table("Payload metrics of the zero-g mission per control case (calm air).",
                 ["metric", *cases],
                 [[escape(words(k)), *(num(cases[c][k]) for c in cases)] for k in keys]
                 + [["arc ended by", *(escape(symbols(str(cases[c]["arc_ended_by"])))
                                       for c in cases)],
                    ["mission", *(escape(cases[c]["end_reason"]) for c in cases)]],
                 set(range(1, len(cases) + 1)))  # fmt: skip
    lev = m["levels"]
    out += table("Target levels: time within ±0.01 g and ±0.05 g, arc duration and the "
                 "point-mass bound of the arc.",
                 ["level", "wing", "target", "±0.01 g", "±0.05 g", "arc", "bound"],
                 [[escape(name), escape(w), num(v["target_g"]), num(v["duration_nz_10mg_s"]),
                   num(v["duration_nz_50mg_s"]), num(v["arc_duration_s"]), num(v["arc_bound_s"])]
                  for name, by_w in lev.items() for w, v in by_w.items()],
                 {2, 3, 4, 5, 6})  # fmt: skip
    b = m["plan"]["best"]
    out += fig("mission_plan", "Planning: time within ±0.01 g against the start airspeed for "
                               "each entry angle, whole missions; dotted the bound of the arc.")
    from ..scenarios.mission_plan import DEFAULT_ANGLES_DEG, DEFAULT_SPEEDS

    pl = m["plan"]
    grid = ("" if "speeds" not in pl else
            f" ({len(pl['speeds'])} × {len(pl['angles'])}: V = "
            f"{', '.join(num(v) for v in pl['speeds'])}; γ_entry = "
            f"{', '.join(num(v) for v in pl['angles'])}; not the "
            f"{len(DEFAULT_SPEEDS)} × {len(DEFAULT_ANGLES_DEG)} grid of "
            "<code>freewing mission plan</code>, whose best plan can differ)")
    out += (f"<p>Best plan of this report's grid{grid} within the limits: " + (
        "none completes." if b is None else
        f"{num(b['airspeed'])}, γ_entry {num(b['gamma_entry_deg'])}: "
        f"{num(b['duration_nz_10mg_s'])} within ±0.01 g (bound {num(b['bound_s'])}).") + "</p>")
    w = m["weather"]
    out += fig("mission_weather", f"Weather availability: probability of at least "
                                  f"{num(w['threshold'])} within the band against the Dryden "
                                  f"σ ({num(w['runs'])} runs per point).")
    rows = []
    for key, what in (("bands", "n_z"), ("vector_bands", "|n − n_t|, three axes")):
        for band, by_case in w.get(key, {}).items():
            for c, v in by_case.items():
                rows.append([f"±{escape(band)} g ({what})", escape(c),
                             *(f"{num(x['fraction'], 3)} [{num(x['ci_low'], 3)}, "
                               f"{num(x['ci_high'], 3)}]" for x in v["by_sigma"]),
                             num(v["sigma_available"]),
                             num(v["sigma_available_lower_bound"])])  # fmt: skip
    sig = next(iter(next(iter(w["bands"].values())).values()))["by_sigma"]
    out += table(f"P(≥ {num(w['threshold'])} within the band) [95 % interval] and the largest "
                 f"σ of the grid with P ≥ {num(w['level'])} (estimate, lower bound).",
                 ["band", "case", *(f"σ = {num(x['sigma'])}" for x in sig), "σ available",
                  "σ (lower bound)"], rows, set(range(2, len(sig) + 4)))  # fmt: skip
    out += table("Published anchors (sources in docs/mission.md).",
                 ["facility", "level", "time", "note", "source"],
                 [[escape(x) for x in a] for a in m["anchors"]])
    return out


def availability(r: dict, fig) -> str:
    """Beyond the paper: availability over the MIL-F-8785C turbulence climatology by altitude
    per control design, and the gust variances with thrust holding n_x beside the paper's
    frozen thrust (:mod:`freewing.study.availability_stage`); "" for results without it."""
    a = r.get("availability")
    if a is None:
        return ""
    levels = [num(x, 3) for x in a["levels"]]
    out = ('<h2 id="availability">Beyond the paper: availability over the turbulence '
           "climatology</h2><p>The fraction of scheduled flights that give at least "
           f"{num(a['threshold'])} within ±{num(a['tolerance'])} of the target, integrated "
           "over the probability of meeting each turbulence intensity at the altitude "
           "(MIL-F-8785C: low-altitude model from W20, Fig. 7's probability-of-exceedance "
           "curves and L = 1750 ft above 2000 ft); each flight meets one turbulence level, its "
           "σ and L following the altitude; whole missions with realistic actuators, the "
           "quasi-steady aerodynamic reading, thrust lapsing with density (docs/"
           "availability.md).</p>")
    out += table("Turbulence by altitude: P(any turbulence), σ_w exceeded with probability "
                 "P, the scale length, and the full thrust there.",
                 ["altitude", "P(any)", *(f"σ_w, P = {x}" for x in levels), "L_w", "thrust"],
                 [[num(c["altitude"]), num(c["turbulence_probability"], 3),
                   *(num(x) for x in c["sigma_w"]), num(c["L_w"]), num(c["thrust"])]
                  for c in a["climate"]], set(range(0, len(levels) + 4)))  # fmt: skip
    out += fig("availability", "Availability (top) and expected time within the band per "
                               "flight (bottom) against the start altitude, best calm-air "
                               "entry per altitude, per control design; shaded the large "
                               "parabolic aircraft's band (20,000-34,000 ft).")
    rows = []
    for case, by_h in a["plan"].items():
        for x in by_h:
            ci, ce = x["availability_ci"], x["expected_time_ci"]
            rows.append([escape(case), num(x["altitude"]), num(x["airspeed"]),
                         num(x["gamma_entry_deg"]), num(x["calm_time"]),
                         f"{num(x['availability'], 3)} [{num(ci[0], 3)}, {num(ci[1], 3)}]",
                         f"{num(x['expected_time'])} [{num(ce[0])}, {num(ce[1])}]"])
    out += table(f"Where to fly ({num(a['runs'])} runs per σ node, strata of probability "
                 f"{num(a['weight'])}; 95 % intervals).",
                 ["design", "altitude", "start", "γ_entry", "calm", "availability",
                  "expected time"], rows, {1, 2, 3, 4})  # fmt: skip
    g = {t: {(x["configuration"], x["gust"]): x for x in rows_}
         for t, rows_ in a["gust"].items()}
    keys = list(g["frozen"])
    out += table(f"Gust response in 1 m/s Dryden turbulence: σ(n_x), σ(n_z) with thrust frozen "
                 "(the paper's Fig. 10 reading, as in the gust section) and with thrust "
                 f"holding n_x through the engine lag; whole / within ω ≥ "
                 f"{num(a['omega_min'], 3)} (what a 20 s arc sees); a divergent mode leaves the "
                 "variance unbounded.",
                 ["configuration", "gust", "σ(n_x) frozen", "σ(n_x) held", "σ(n_z) frozen",
                  "σ(n_z) held"],
                 [[escape(c), escape(k), *(f"{num(g[t][c, k][f'sigma_{v}'], 3)} / "
                                           f"{num(g[t][c, k][f'sigma_{v}_band'], 3)}"
                                           for v in ("nx", "nz") for t in ("frozen", "held"))]
                  for c, k in keys])  # fmt: skip
    return out


def aerodynamics(r: dict, fig) -> str:
    """Beyond the paper: the paper's quasi-steady loads against the unsteady reading (Wagner,
    Küssner, apparent mass; :mod:`freewing.study.aero_stage`); "" for results without it."""
    a = r.get("aerodynamics")
    if a is None:
        return ""
    out = ('<h2 id="aerodynamics">Beyond the paper: quasi-steady against unsteady '
           "aerodynamics</h2><p>The paper's loads are quasi-steady: a change of incidence or a "
           "gust gives its whole lift at once. The unsteady reading adds Wagner's lag of the "
           "circulatory lift (R. T. Jones' two-term approximation), Küssner's lag of the gust "
           "lift (Jones' three-term approximation) and Theodorsen's apparent mass, for each "
           "wing half, the tailplane and the fin (docs/aerodynamics.md). The paper's "
           "reproduction above keeps the quasi-steady loads; this section shows what the "
           "unsteady reading changes.</p>")
    out += table("Wing mode and short period (free wing, no controller): natural frequency, "
                 "damping, and the wing mode's reduced frequency k = ω c̄ / 2V.",
                 ["airspeed", "aerodynamic model", "wing mode ω0", "ζ", "k",
                  "short period ω0", "ζ", "lag modes"],
                 [[num(x["airspeed"]), escape(x["reading"]), num(x["wing_frequency"]),
                   num(x["wing_damping"], 3), num(x["reduced_frequency"], 3),
                   num(x["short_period_frequency"]), num(x["short_period_damping"], 3),
                   num(x["lag_modes"])] for x in a["modes"]], {0, 2, 3, 4, 5, 6, 7})
    by = {(x["configuration"], x["reading"]): x for x in a["gust"]}
    confs = list(dict.fromkeys(x["configuration"] for x in a["gust"]))
    readings = list(dict.fromkeys(x["reading"] for x in a["gust"]))

    def cell(x):
        if x["unstable"]:
            re, im = (num(v, 3) for v in x["unstable_root"])
            return f"{num(x['sigma_nz'], 3)} <b>unstable</b> (root {re} ± {im}j; not a variance)"
        return num(x["sigma_nz"], 3)

    out += table(f"σ(n_z) in Dryden turbulence of σ = {num(a['sigma'])}, L = "
                 f"{num(a['length_scale'])}, u and w gusts, at {num(a['airspeed'])} (the "
                 "configurations of Fig. 10).",
                 ["configuration", *(f"σ(n_z), {escape(m)}" for m in readings)],
                 [[escape(c), *(cell(by[c, m]) for m in readings)]
                  for c in confs])  # fmt: skip
    out += fig("aerodynamics", "Fig. 10's n_z PSDs, quasi-steady (solid) against unsteady "
                               "(dashed): the fixed wing and the free wing with both loops.")
    return out


def control(r: dict, fig) -> str:
    """Beyond the paper: microgravity in turbulence, the controller designs against the
    physical bound, linear (:mod:`freewing.study.control_stage`); "" for results without it."""
    c = r.get("control")
    if c is None:
        return ""
    out = ('<h2 id="control">Beyond the paper: microgravity in turbulence (linear)</h2><p>'
           "Which controller, on which actuators and sensors, gives the payload microgravity in "
           f"Dryden turbulence of σ = {num(c['sigma'])}, L = {num(c['length_scale'])} (u and w "
           f"gusts), at {num(c['airspeed'])} and n = {num(c['load_factor'])}, and what is the "
           "best any controller could do: the full-information H2 bound for the same actuators "
           "(second-order elevator servo and hinge motor of 30 rad/s with their rate limits, "
           "0.5 s engine lag: the aircraft file's [actuators]; the sensors of [sensors]). "
           "Realistic actuators and the quasi-steady aerodynamic reading, unlike the paper's "
           "reproduction above; a design ships when it is stable with 6 dB / 35° disk margins "
           "at every loop break (docs/control.md). The paper's PI loops on the paper's "
           f"idealised actuators give σ(n_z) = {num(c['paper_pi_sigma_nz'], 3)}; the bound is "
           f"{num(c['bound_sigma_nz'], 3)} (σ(n_x) {num(c['bound_sigma_nx'], 3)}); ±0.01 g at "
           "3σ needs 0.0033 g.</p>")
    rows = []
    for d in c["designs"]:
        if d["stable"]:
            nz = f"{num(d['sigma_nz'], 3)} ({num(d['ratio_to_paper_pi'], 2)} × paper's PI)"
            margin = f"{num(d['gain_margin'], 3)} / {num(d['phase_margin'], 3)}"
        else:
            re, im = (num(x, 3) for x in d["worst_eigenvalue"])
            nz, margin = f"<b>unstable</b> (root {re} ± {im}j)", "–"
        status = "shipped" if d["shipped"] else "not shipped"
        if d["name"] == c["recommended"]:
            status = "<b>recommended</b>"
        note = d["reason"].replace("hinge_moment", "hinge moment")  # signal names in words
        rows.append([escape(d["name"]), escape(d["method"]), num(d["order"]), nz,
                     num(d["sigma_nx"], 3) if d["stable"] else "–", margin, status,
                     escape(note) or "–"])
    out += table("The designs (linear closed loops on the evaluation plant): σ(n_z) and σ(n_x) "
                 "of the payload, the worst disk-based gain / phase margin over the loop "
                 "breaks, and why a design does not ship.",
                 ["design", "method", "order", "σ(n_z)", "σ(n_x)", "worst margin",
                  "status", "note"], rows, {2})  # fmt: skip
    out += fig("control", "Where the payload's n_z variance lives: cumulative σ(n_z) below ω "
                          "for each design and the bound (dashed); dotted, 3σ = 0.01 g.")
    return out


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
                  ["quantity", *cases], [[words(k), *(cell(cases[c][k]) for c in cases)]
                                         for k in keys], set(range(1, len(cases) + 1))) +
            table("Standard deviations from linear theory (side gust only).",
                  ["", *lin], [["linear", *(num(v) for v in lin.values())]],
                  set(range(1, len(lin) + 1))))  # fmt: skip
