"""HTML building blocks of the report: numbers with units, captioned tables, verdict badges and
figures embedded as base64 PNG data URIs."""

from __future__ import annotations

import base64
from html import escape

#: Numbers smaller than this in magnitude (in their SI unit) are rounding noise of the solvers
#: (a trim alpha of 4e-18 rad, the spread of a held elevator, 1e-17 rad) and print as 0.
NOISE_FLOOR = 1e-12

#: What an en dash in a table means.
DASH_NOTE = "–: never reached (a time), not defined (a period or damping) or not computed."

#: Row and column names in words of the results' keys (the cells carry the units).
WORDS = {
    "settling_time_s": "settling time", "quasi_steady_time_s": "transient time",
    "rms_deviation_g": "RMS n_z error from settling",
    "rms_deviation_late_g": "RMS n_z error, late",
    "peak_deviation_g": "peak |n_z error| from settling",
    "peak_deviation_late_g": "peak |n_z error|, late",
    "usable_duration_s": "usable time after settling", "min_airspeed": "lowest airspeed",
    "altitude_gained_m": "altitude gained", "altitude_lost_m": "altitude lost",
    "window_end_reason": "usable window ends by", "window_end_s": "usable window ends",
    "damping": "damping ratio ζ", "natural_frequency": "natural frequency ω0",
    "period": "period", "time_to_half": "time to half (or double) amplitude",
    "std_n_z_g": "σ n_z", "std_n_x_g": "σ n_x", "std_alpha_rad": "σ fuselage α",
    "std_alpha_wing_rad": "σ wing α", "std_elevator_rad": "σ elevator",
    "airspeed": "airspeed V", "altitude": "altitude h", "alpha": "fuselage α",
    "gamma": "flight-path angle γ", "load_factor": "load factor n",
    "hinge_moment": "hinge moment M0", "elevator": "elevator δe0", "thrust": "thrust T0",
    "wing_deflection": "wing deflection δw0",
    # settling without controllers (freewing.study.concept_stages)
    "residual_late_g": "mean n_z − set-point, late",
    "predicted_residual_late_g": "the same, predicted by the hinge balance",
    "rms_n_z_minus_predicted_late_g": "RMS of n_z − the prediction, late",
    # payload spectrum
    "var_all": "σ² n_z at the cg, 1–1000 rad/s", "var_wing": "σ² n_z at the cg, wing-mode band",
    "best_in_fuselage_all": "quietest point x on the fuselage, 1–1000 rad/s",
    "var_all_at_best": "σ² n_z there, 1–1000 rad/s",
    "best_in_fuselage_wing": "quietest point x on the fuselage, wing-mode band",
    "var_wing_at_best": "σ² n_z there, wing-mode band",
    # the mission (freewing.scenarios.mission_metrics)
    "duration_nz_10mg_s": "time within ±0.01 g of n_t", "duration_nz_50mg_s":
    "time within ±0.05 g of n_t", "duration_vec_10mg_s": "time |n − n_t| ≤ 0.01 g, three axes",
    "duration_vec_50mg_s": "time |n − n_t| ≤ 0.05 g, three axes",
    "arc_rms_nz_g": "arc RMS n_z − n_t", "arc_peak_nz_g": "arc peak |n_z − n_t|",
    "entry_transient_s": "entry transient", "entry_peak_deviation_g":
    "peak |n_z − n_t| in the arc's first 2 s", "arc_duration_s": "arc duration",
    "arc_bound_s": "point-mass bound of the arc", "peak_load_g": "peak load factor",
    "pull_excess_g": "largest n_z above n_pull", "peak_airspeed": "peak airspeed",
    "peak_dynamic_pressure": "peak dynamic pressure", "peak_mach": "peak Mach number",
    # three-axis quality (freewing.scenarios.three_axis)
    "std_n_y_g": "σ n_y", "std_p_rad_s": "σ roll rate p", "std_r_rad_s": "σ yaw rate r",
    "std_phi_rad": "σ bank angle φ", "rms_error_g": "RMS |n − n_trim|",
    "max_error_g": "peak |n − n_trim|",
}  # fmt: skip
#: Unit endings of results keys (the cells carry the units), longest first.
_UNIT_ENDINGS = ("_rad_s", "_m_s", "_g2", "_rad", "_deg", "_g", "_s", "_m")
#: Parts of results keys in words.
_PARTS = {"std": "σ", "var": "σ²", "rms": "RMS", "nz": "n_z", "nx": "n_x", "ny": "n_y"}


#: State and angle names as the report's symbols (in running text: "theta_w, alpha").
SYMBOLS = {"theta_w": "θ_w", "theta": "θ", "alpha": "α", "beta": "β", "phi": "φ", "psi": "ψ",
           "speed": "V", "gamma_entry": "γ_entry", "gamma_exit": "γ_exit"}


def symbols(text: str) -> str:
    """``text`` with the state and angle names of :data:`SYMBOLS` as symbols (whole words)."""
    import re

    return re.sub(r"\b(" + "|".join(sorted(SYMBOLS, key=len, reverse=True)) + r")\b",
                  lambda m: SYMBOLS[m.group(1)], text)


def words(key: str) -> str:
    """The name of a results key in words (:data:`WORDS`; else without its unit ending, "std"
    as σ, "var" as σ², and a one-letter part joined to the next as a symbol, "n_y")."""
    if key in WORDS:
        return WORDS[key]
    k = next((key[: -len(e)] for e in _UNIT_ENDINGS if key.endswith(e) and key != e), key)
    parts, out = k.split("_"), []
    while parts:
        a = parts.pop(0)
        if len(a) == 1 and parts and len(parts[0]) <= 2:
            out.append(f"{a}_{parts.pop(0)}")
        else:
            out.append(_PARTS.get(a, a))
    return " ".join(out)


def value(v: float, digits: int = 4) -> str:
    """A number with ``digits`` significant digits; below :data:`NOISE_FLOOR` it is 0."""
    return "0" if abs(v) < NOISE_FLOOR else f"{v:.{digits}g}"


def num(leaf: dict | str | None, digits: int = 4) -> str:
    """A results leaf ``{"value", "unit"}`` as text with its unit ("-" omitted, "^2" as "²"), a
    string as is; a missing value as an en dash; noise below :data:`NOISE_FLOOR` as 0."""
    if isinstance(leaf, str):
        return escape(leaf)
    if leaf is None or leaf["value"] is None:
        return "–"
    v = leaf["value"]
    text = value(v, digits) if isinstance(v, float) else escape(str(v))
    unit = leaf["unit"].replace("^2", "²")
    return text if unit == "-" else f"{text} {escape(unit)}"


def halving(leaf: dict | None) -> str:
    """A mode's time to half amplitude; an unstable mode's (negative in the results) as its
    time to double; a neutral mode's as an en dash."""
    if leaf is None or leaf["value"] is None:
        return "–"
    v = leaf["value"]
    return num(leaf) if v > 0 else f"doubles in {num({**leaf, 'value': -v})}"


def table(caption: str, head: list[str], rows: list[list[str]],
          numeric: set[int] = frozenset()) -> str:
    """A table with a one-line caption; ``rows`` hold escaped cell HTML, columns in
    ``numeric`` are right-aligned. A table with an en dash in a cell says what it means
    (:data:`DASH_NOTE`) in its caption."""
    if any("–" == c or c.startswith("– ") for r in rows for c in r):
        caption = f"{caption} {DASH_NOTE}"
    th = "".join(f"<th>{escape(h)}</th>" for h in head)
    body = "".join(
        "<tr>" + "".join(f'<td class="num">{c}</td>' if i in numeric else f"<td>{c}</td>"
                         for i, c in enumerate(r)) + "</tr>" for r in rows)  # fmt: skip
    return (f'<div class="wide"><table><caption>{escape(caption)}</caption><thead><tr>{th}'
            f"</tr></thead><tbody>{body}</tbody></table></div>")


def verdict(v: str, why: str | None = None) -> str:
    """An "agrees" / "disagrees" badge; beside a "disagrees" its one-line reason ``why``
    (:func:`freewing.claims.registry.reason`)."""
    badge = f'<span class="{v}">{v}</span>'
    return badge if not why else f'{badge}<span class="why">: {escape(why)}</span>'


class Figures:
    """Places figures (name -> {format: bytes}, "png" always) as PNG data URIs, numbered in the
    order placed; the caption names the files written."""

    def __init__(self, figures: dict):
        self.figures = figures
        self.n = 0

    def __call__(self, name: str, caption: str) -> str:
        self.n += 1
        formats = self.figures[name]
        data = base64.b64encode(formats["png"]).decode("ascii")
        files = ", ".join(f"<code>figures/{name}.{f}</code>" for f in formats)
        return (f'<figure id="fig-{name}"><img src="data:image/png;base64,{data}" '
                f'alt="{escape(caption)}"><figcaption><b>Figure {self.n}.</b> '
                f"{escape(caption)} ({files})</figcaption></figure>")
