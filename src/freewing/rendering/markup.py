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
}  # fmt: skip


def words(key: str) -> str:
    """The name of a results key in words (:data:`WORDS`; else its underscores as spaces)."""
    return WORDS.get(key, key.replace("_", " "))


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


def verdict(v: str) -> str:
    """An "agrees" / "disagrees" badge."""
    return f'<span class="{v}">{v}</span>'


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
