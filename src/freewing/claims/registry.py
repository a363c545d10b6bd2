"""The claims registry: each claim of :data:`freewing.claims.paper.CLAIMS` has a
:class:`Criterion` in :data:`CRITERIA`, registered with :func:`criterion`: the names of the
stages whose results it reads (``needs``, :func:`freewing.study.stages.stages`) and a function
of the results tree (:mod:`freewing.study.results`) returning a :class:`Judgement` (verdict,
the criterion in words, the numbers it was decided on, and one headline number).

The paper's criteria are :mod:`freewing.claims.paper_criteria`, the free-wing concept's
:mod:`freewing.claims.concept_criteria`; importing :mod:`freewing.claims` registers both.
:func:`judge_all` evaluates every registered criterion on one results tree, which is how
:mod:`freewing.study.readings` scores every claim under every reading.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass


@dataclass(frozen=True)
class Judgement:
    """The outcome of a criterion: ``ok`` (the claim agrees), ``criterion`` and ``measured`` in
    words, and the headline ``number`` (None: not defined, e.g. never settled) with its ``unit``
    and ``label``; ``threshold``: the value of ``number`` where the verdict changes, if one
    number decides it; ``why``: one line saying why the claim disagrees, computed from the
    numbers (None: :func:`reason` says it from number and threshold); ``uncertainty``: the
    criterion's own uncertainty on ``number`` (relative) with its basis in words, where one is
    known: a number within it of the threshold is a near tie."""

    ok: bool
    criterion: str
    measured: str
    number: float | None
    label: str
    unit: str = "-"
    threshold: float | None = None
    why: str | None = None
    uncertainty: tuple[float, str] | None = None


def reason(j: Judgement) -> str | None:
    """The one line beside a "disagrees" (None for "agrees"): the criterion's own ``why``, else
    its headline number against the threshold; "a near tie" when the number lies within the
    criterion's ``uncertainty`` of the threshold, with that uncertainty and its basis."""
    if j.ok:
        return None
    if j.why is not None:
        text = j.why
    elif j.number is None:
        text = f"{j.label}: not reached"
    elif j.threshold is not None:
        side = "above" if j.number > j.threshold else "below"
        text = f"{j.label} {j.number:.3g} is {side} {j.threshold:g}"
    else:
        text = f"{j.label} {j.number:.3g}"
    if (j.uncertainty is not None and j.number is not None and j.threshold
            and abs(j.number / j.threshold - 1.0) <= j.uncertainty[0]):
        text = (f"a near tie: {text}, within the criterion's own uncertainty of "
                f"±{j.uncertainty[0]:.0%} ({j.uncertainty[1]})")
    return text


@dataclass(frozen=True)
class Criterion:
    """A registered criterion: the stages it reads and its judge (results tree -> Judgement)."""

    key: str
    needs: tuple[str, ...]
    judge: Callable[[dict], Judgement]


#: claim key -> Criterion (filled by :func:`criterion`).
CRITERIA: dict[str, Criterion] = {}


def criterion(key: str, needs: tuple[str, ...]):
    """Register the decorated function (results tree -> :class:`Judgement`) as the criterion
    of the claim ``key``, reading the results of the stages ``needs``."""

    def register(judge):
        CRITERIA[key] = Criterion(key, tuple(needs), judge)
        return judge

    return register


def value(leaf):
    """The number of a results leaf ``{"value", "unit"}`` (None for a missing leaf)."""
    return None if leaf is None else leaf["value"]


def mode_of(results: dict, kind: str, name: str) -> dict | None:
    """The mode ``name`` of the ``kind`` wing ("free", "fixed") in a results tree, or None."""
    return next((m for m in results["modes"][kind] if m["name"] == name), None)


def judge_all(tree: dict) -> dict:
    """{claim key: {"verdict", "number", "unit", "label", "threshold", "measured"}} of every
    registered criterion on a results tree."""
    from . import paper  # read at call time: the list of claims may grow after import

    out = {}
    for c in paper.CLAIMS:
        j = CRITERIA[c.key].judge(tree)
        out[c.key] = {"verdict": "agrees" if j.ok else "disagrees", "number": j.number,
                      "unit": j.unit, "label": j.label, "threshold": j.threshold,
                      "measured": j.measured, "reason": reason(j)}  # fmt: skip
    return out
