"""Print the README's "Against the paper" tables (markdown) from a ``freewing reproduce`` run.

Usage: python scripts/readme_table.py [RESULTS_JSON]   (default freewing-results/results.json)

Every number comes from the file's "comparison" section (:mod:`freewing.claims.paper_criteria`).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path


def _leaf(x: dict) -> str:
    return f"{x['value']:.4g} {x['unit']}".replace(" -", "")


def markdown(results: dict) -> str:
    """Two markdown tables: the trim beside the paper's, and the verdict on each claim; then the
    robustness headline over the readings."""
    comp = results["comparison"]
    lines = ["| trim (sec. IV.B) | ours | paper | verdict |", "|---|---|---|---|"]
    lines += [f"| {r['symbol']} | {_leaf(r['ours'])} | {_leaf(r['paper'])} | {r['verdict']} |"
              for r in comp["trim"]]  # fmt: skip
    lines += ["", "| the paper says | where | criterion | measured | verdict |",
              "|---|---|---|---|---|"]  # fmt: skip
    lines += [f"| {r['claim']} | {r['ref']} | {r['criterion']} | {r['measured']} | "
              f"**{r['verdict']}**" + (f": {r['reason']}" if r.get("reason") else "") + " |"
              for r in comp["claims"]]  # fmt: skip
    robustness = results.get("robustness")
    if robustness:  # the readings the paper leaves open (freewing.study.readings)
        lines += ["", "Under the readings the paper leaves open (docs/against-the-paper.md): "
                  + robustness["headline"]["text"]]
    return "\n".join(lines)


def main(argv: list[str]) -> int:
    path = Path(argv[0] if argv else "freewing-results/results.json")
    try:
        results = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        print(f"error: {path}: {exc}", file=sys.stderr)
        return 2
    print(markdown(results))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
