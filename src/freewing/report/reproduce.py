"""``freewing reproduce``: the paper's whole study in one run, written as one report.

:func:`reproduce` checks its inputs first (:func:`prepare`: the aircraft file loads and has the
aerodynamic sections, the output folder can be created and written), then runs the study
(:func:`freewing.study.run.run_study`: every stage through the cache in ``<out>/.cache``, the
results tree, the comparison with the paper and every other reading) and writes into
``<out>``::

    report.html           one self-contained page (freewing.rendering.html)
    results.json          every number of the report, with units
    figures/<name>.png    and .svg
    data/<name>.csv       step responses, PSDs; data/<run>-<case>.parquet: trajectories and
                          the flight through turbulence (SimulationResult.to_parquet)

The output folder changes in one step (:mod:`freewing.report.publish`): the new set is
written into a staging folder beside ``<out>`` (``.<name>.staging-<pid>-*``) together with
``manifest.json`` (the SHA-256 of every file of the set) and swapped with ``<out>`` by one
atomic rename, so a run killed at any moment leaves the old complete set or the new one, never
a mix; the next run removes what a killed run left behind.
"""

from __future__ import annotations

import json
import os
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from ..errors import FreewingError
from ..study.progress import Listener, StageRecord

DEFAULT_OUT = Path("freewing-results")


@dataclass(frozen=True)
class Summary:
    """The outcome of a run: the report's path, one record per stage, the results tree."""

    out: Path
    report: Path
    records: tuple[StageRecord, ...]
    results: dict


def _check_out(out: Path) -> None:
    from ..io import plain_folder
    from .publish import CACHE, clean_up, refuse_foreign

    if out.exists() and not out.is_dir():
        raise FreewingError(f"--out {out}: exists and is not a folder")
    cwd = Path.cwd().resolve()
    if out.resolve() == cwd or out.resolve() in cwd.parents:
        raise FreewingError(f"--out {out}: is (or holds) the current folder, which a run "
                            "replaces whole when it ends; give a subfolder, e.g. --out "
                            f"{DEFAULT_OUT}")  # fmt: skip
    try:
        out.mkdir(parents=True, exist_ok=True)
        for folder in (out, out.absolute().parent):
            fd, probe = tempfile.mkstemp(dir=folder, prefix=".freewing-probe-")
            os.close(fd)
            os.unlink(probe)
    except OSError as exc:
        raise FreewingError(f"--out {out}: cannot write there or beside it ({exc.strerror}); "
                            "the report is built beside the folder and swapped in") from None
    clean_up(out)
    refuse_foreign(out)
    if os.path.lexists(out / CACHE):
        plain_folder(out / CACHE)  # a .cache that is a file or a symlink: refused before work


def prepare(config: Path | None, out: Path):
    """(aircraft, out) after checking both, before any work: raises ConfigError for a missing
    or invalid aircraft file, FreewingError for an output folder that cannot be written; removes
    what killed runs left behind."""
    from ..config import Aircraft

    aircraft = Aircraft.reference() if config is None else Aircraft.from_toml(config)
    aircraft.require_aerodynamics(str(config or "reference aircraft"))
    out = Path(out)
    _check_out(out)
    return aircraft, out


def _meta(aircraft, config: Path | None, source: str) -> dict:
    from .. import __version__

    return {"freewing_version": __version__, "source_hash": source,
            "aircraft": {"name": aircraft.name, "file": str(config or "reference.toml"),
                         "content_hash": aircraft.content_hash()}}  # fmt: skip


def _write(out: Path, outputs: dict, results: dict, meta: dict) -> None:
    """Figures, data, results.json and report.html, swapped into ``out`` in one step."""
    from ..rendering.html import render
    from .publish import publish

    files = {}
    for res in outputs.values():
        for name, formats in res.figures.items():
            for fmt, blob in formats.items():
                files[f"figures/{name}.{fmt}"] = blob
        for name, blob in res.files.items():
            files[f"data/{name}"] = blob
    files["results.json"] = json.dumps(results, indent=1, allow_nan=False).encode()
    figures = {n: f for r in outputs.values() for n, f in r.figures.items()}
    files["report.html"] = render(results, figures, list(files)).encode("utf-8")
    publish(out, files, meta)


def reproduce(config: Path | None = None, out: Path = DEFAULT_OUT, fresh: bool = False,
              listener: Listener | None = None) -> Summary:
    """Run the study for the aircraft file ``config`` (None: the reference aircraft) into
    ``out``; ``fresh`` recomputes every stage (and refreshes the cache)."""
    from .. import __version__
    from ..study.cache import StageCache, source_hash
    from ..study.run import run_study

    aircraft, out = prepare(config, out)
    listener = listener or Listener()
    src = source_hash()

    def cache_for(ac):
        return StageCache(out / ".cache", {"aircraft": ac.content_hash(), "version": __version__,
                                           "source": src}, fresh)

    meta = _meta(aircraft, config, src)
    study = run_study(aircraft, meta, cache_for, listener)
    listener.start("write", "report, figures, data")
    t0 = time.perf_counter()
    _write(out, study.outputs, study.results, meta)
    records = [*study.records, StageRecord("write", "report, figures, data", False,
                                           time.perf_counter() - t0)]
    listener.finish(records[-1])
    return Summary(out, out / "report.html", tuple(records), study.results)
