"""How the stages of a study ran, and who is told: one :class:`StageRecord` per stage (and per
reading), and the :class:`Listener` callbacks of :func:`freewing.report.reproduce`."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class StageRecord:
    """How a stage ran: ``cached`` True if its result came from the cache; seconds wall time."""

    name: str
    title: str
    cached: bool
    seconds: float


class Listener:
    """Progress callbacks of :func:`freewing.report.reproduce` (this base class ignores them)."""

    def start(self, name: str, title: str) -> None:
        """A stage begins (``name`` "write" for the output files)."""

    def finish(self, record: StageRecord) -> None:
        """A stage ended."""
