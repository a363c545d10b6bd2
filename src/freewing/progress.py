"""Progress bars with an ETA (rich.progress) for sweeps, optimisations and campaigns, on
stderr so that ``--json`` output on stdout stays clean."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager


@contextmanager
def progress_bar(description: str, total: int | None, enabled: bool = True, completed: int = 0
                 ) -> Iterator[Callable[..., None]]:
    """Yield ``advance(n=1, **fields)``; a no-op when ``enabled`` is False. ``total`` None
    shows a spinner-like bar without ETA; ``completed`` work already done (a resumed
    campaign)."""
    if not enabled:
        yield lambda n=1, **fields: None
        return
    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    columns = (TextColumn("[progress.description]{task.description}"), BarColumn(),
               MofNCompleteColumn(), TextColumn("{task.fields[note]}"), TimeElapsedColumn(),
               TextColumn("ETA"), TimeRemainingColumn())  # fmt: skip
    with Progress(*columns, console=Console(stderr=True), transient=False) as prog:
        task = prog.add_task(description, total=total, completed=completed, note="")
        yield lambda n=1, **fields: prog.update(task, advance=n, **fields)
