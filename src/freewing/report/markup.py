"""HTML building blocks of the report: numbers with units, captioned tables, verdict badges and
figures embedded as base64 PNG data URIs."""

from __future__ import annotations

import base64
from html import escape


def num(leaf: dict | str | None, digits: int = 4) -> str:
    """A results leaf ``{"value", "unit"}`` as text with its unit ("-" omitted, "^2" as "²"), a
    string as is; a missing value as an en dash."""
    if isinstance(leaf, str):
        return escape(leaf)
    if leaf is None or leaf["value"] is None:
        return "–"
    v = leaf["value"]
    text = f"{v:.{digits}g}" if isinstance(v, float) else escape(str(v))
    unit = leaf["unit"].replace("^2", "²")
    return text if unit == "-" else f"{text} {escape(unit)}"


def table(caption: str, head: list[str], rows: list[list[str]],
          numeric: set[int] = frozenset()) -> str:
    """A table with a one-line caption; ``rows`` hold escaped cell HTML, columns in
    ``numeric`` are right-aligned."""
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
