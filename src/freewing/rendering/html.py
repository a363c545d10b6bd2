"""The report as ONE self-contained HTML page: inline CSS, figures embedded as base64 PNG data
URIs (:mod:`freewing.rendering.markup`), no script and no network access needed.

Every number on the page is read from the results tree (:mod:`freewing.study.results`, the
content of ``results.json``) at render time; the page's text holds none of its own. The study
sections are :mod:`freewing.rendering.sections`; this module adds "Against the paper".
"""

from __future__ import annotations

from html import escape

from ..analysis.modes import MODE_LABELS
from ..claims.paper import SOURCE
from ..simulation.result import KEPT_RATE
from ..simulation.simulate import DEFAULT_DT
from . import concept_sections, sections
from .markup import NOISE_FLOOR, Figures, num, table, verdict, words

_CSS = """
body{font:15px/1.45 system-ui,-apple-system,"Segoe UI",sans-serif;margin:0 auto;max-width:1100px;
padding:0 1.2em 3em;color:#1d1d1f}
h1{font-size:1.6em;margin-top:1.2em}h2{border-bottom:2px solid #ddd;padding-bottom:.2em;
margin-top:2em}h3{margin-top:1.4em}
div.wide{overflow-x:auto}table{border-collapse:collapse;margin:.6em 0 1.2em;font-size:.92em}
caption{caption-side:top;text-align:left;color:#444;padding:.2em 0;font-size:.95em}
th,td{border:1px solid #d0d0d5;padding:.25em .55em;vertical-align:top}
th{background:#f3f3f6;text-align:left}td.num{text-align:right;font-variant-numeric:tabular-nums;
white-space:nowrap}
.agrees{background:#e3f6e5;color:#11602a;font-weight:600}
.disagrees{background:#fde6e4;color:#9b1c12;font-weight:600}
.why{color:#6b1a12;font-size:.92em}.unstable{color:#9b1c12}
figure{margin:1.2em 0}figure img{max-width:100%;height:auto;border:1px solid #eee}
figcaption{font-size:.9em;color:#444}p.meta,p.note{color:#555;font-size:.9em}
nav a{margin-right:1em}code{font-size:.9em}
"""


def _relative(v: float) -> str:
    return "0" if abs(v) < NOISE_FLOOR else f"{v:+.2e}"


def _against(r: dict) -> str:
    c = r["comparison"]
    cond = table("The conditions of this run beside the paper's.",
                 ["quantity", "ours", "paper", "where"],
                 [[escape(f"{words(x['quantity'])} ({x['symbol']})"), num(x["ours"]),
                   num(x["paper"]),
                   escape(x["ref"])] for x in c["conditions"]], {1, 2})  # fmt: skip
    trim = table("Our free-wing trim beside the paper's.",
                 ["quantity", "ours", "paper", "relative difference", "criterion", "verdict"],
                 [[escape(f"{x['symbol']} ({words(x['quantity'])})"), num(x["ours"], 6),
                   num(x["paper"], 6), _relative(x["relative_difference"]["value"]),
                   escape(x["criterion"]), verdict(x["verdict"], x.get("reason"))]
                  for x in c["trim"]],
                 {1, 2, 3})  # fmt: skip

    def mode(m, key):
        return "–" if m is None else num(m[key], 4)

    modes = table("Damping ratio and natural frequency of the paper's modes, free and fixed "
                  "wing, beside what the paper says of them.",
                  ["mode", "ζ free", "ω0 free", "ζ fixed", "ω0 fixed", "the paper says",
                   "verdict"],
                  [[escape(MODE_LABELS.get(x["mode"], words(x["mode"]))),
                    mode(x["free"], "damping"),
                    mode(x["free"], "natural_frequency"), mode(x["fixed"], "damping"),
                    mode(x["fixed"], "natural_frequency"), escape(f"{x['paper']} ({x['ref']})"),
                    verdict(x["verdict"], x.get("reason"))] for x in c["modes"]],
                  {1, 2, 3, 4})  # fmt: skip
    claims = table("Each qualitative claim of the paper, the criterion that tests it and the "
                   "numbers it was decided on.",
                   ["#", "the paper says", "where", "criterion", "measured", "verdict"],
                   [[str(i), escape(x["claim"]), escape(x["ref"]), escape(x["criterion"]),
                     escape(x["measured"]), verdict(x["verdict"], x.get("reason"))]
                    for i, x in enumerate(c["claims"], 1)])  # fmt: skip
    n_ok = sum(x["verdict"] == "agrees" for x in c["claims"])
    return (f'<h2 id="paper">Against the paper</h2><p>{n_ok} of {len(c["claims"])} '
            "qualitative claims agree with our results; each verdict is computed from the "
            "results by the criterion shown.</p>" + cond + trim + modes + claims)


def render(results: dict, figures: dict, files: list[str]) -> str:
    """The page for ``results`` (with its "comparison"), ``figures`` (name -> {format: bytes},
    a "png" in each) and the relative paths of the written ``files``."""
    m = results["meta"]
    fig = Figures(figures)
    body = [_against(results), sections.robustness(results, fig),
            sections.modes(results, fig), sections.steps(results, fig),
            sections.trajectories(results, fig), sections.encounter(results, fig),
            sections.gust(results, fig), concept_sections.section(results, fig),
            sections.three_axis(results, fig),
            sections.mission(results, fig), sections.availability(results, fig),
            sections.aerodynamics(results, fig), sections.control(results, fig)]
    listing = "".join(f"<li><code>{escape(f)}</code></li>" for f in files)
    nav = " ".join(f'<a href="#{i}">{t}</a>' for i, t in (
        ("paper", "Against the paper"), ("modes", "Trim and modes"), ("steps", "Steps"),
        ("trajectories", "Trajectories"), ("encounter", "Turbulence"), ("gust", "Gust PSDs"),
        ("concept", "Settling, torque, payload"),
        *((("three-axis", "Three-axis"),) if "three_axis" in results else ()),
        ("mission", "Whole parabola"),
        *((("availability", "Availability"),) if "availability" in results else ()),
        *((("aerodynamics", "Unsteady aerodynamics"),) if "aerodynamics" in results else ()),
        *((("control", "Microgravity in turbulence"),) if "control" in results else ()),
        ("files", "Files")))
    ac = m["aircraft"]
    return (f'<!DOCTYPE html><html lang="en"><head><meta charset="utf-8"><title>freewing '
            f"reproduce: {escape(ac['name'])}</title><style>{_CSS}</style></head>"
            f'<body><h1>{escape(SOURCE)}: reproduction</h1><p class="meta">aircraft '
            f"<b>{escape(ac['name'])}</b> ({escape(ac['file'])}, sha256 "
            f"{escape(ac['content_hash'][:12])}), freewing {escape(m['freewing_version'])}, "
            f"source {escape(m['source_hash'][:12])}</p><nav>{nav}</nav>{''.join(body)}"
            f'<h2 id="files">Files</h2><p>Written with this page into the same folder:</p>'
            f"<ul>{listing}<li><code>.cache/</code>: each stage's results, reused by the next "
            "run unless the aircraft file, the code or the parameters change (safe to delete; "
            "<code>--fresh</code> ignores it)</li></ul><p class=\"note\">Time series in "
            f"<code>data/</code> are kept at {KEPT_RATE:g} samples per second (the integration "
            f"runs at {1.0 / DEFAULT_DT:g}); <code>freewing simulate</code> and "
            "<code>freewing gust</code> write every step with <code>--full-rate</code>.</p>"
            "</body></html>")
