"""The claims of the paper and how each is judged: what the paper says (:mod:`.paper`: its
conditions, trim values and claims), the registry of criteria (:mod:`.registry`), the criteria
of the paper's claims (:mod:`.paper_criteria`) and of the free-wing concept's
(:mod:`.concept_criteria`), the rows of "Against the paper" (:mod:`.comparison`).

Someone adding a claim touches only this room: its :class:`~.paper.Claim` in
:data:`.paper.CLAIMS` and its function registered with :func:`.registry.criterion`. Every
criterion reads only the results tree (numbers with units), so it can be tested on a made-up
tree. Importing this package registers every criterion.
"""

from . import concept_criteria, paper_criteria  # noqa: F401  (each registers its criteria)
from .registry import CRITERIA, Criterion, Judgement, criterion, judge_all

__all__ = ["CRITERIA", "Criterion", "Judgement", "criterion", "judge_all"]
