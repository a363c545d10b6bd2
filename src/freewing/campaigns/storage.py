"""A Monte Carlo campaign folder: the layout and checks of :mod:`.chunk_store` (sealed
manifest with the SHA-256 of every artifact, seeds, checksummed chunks, log, lock), with the
campaign's own manifest fields (scenario, aircraft hash and name, variants) and row schema.
"""

from __future__ import annotations

from pathlib import Path

from ..store import seal  # noqa: F401  (tests forge manifests with it)
from . import chunk_store
from .chunk_store import MANIFEST, SEEDS, ChunkStore, Manifest, computed_keys  # noqa: F401
from .flights import LEVEL_METRICS, REDUCED_G_METRICS, SERIES
from .spec import CampaignSpec

FORMAT = 3  # 1: no checksums; 2: no kind, no arguments hash in the chunks
KEY = ["run", "case", "wing"]


class CampaignManifest(Manifest):
    scenario: str
    aircraft_hash: str
    aircraft_name: str
    variants: list[list[str]]


def schema(spec: CampaignSpec):
    """pyarrow schema of the result rows of ``spec``."""
    import pyarrow as pa

    cols = [("run", pa.int64()), ("seed", pa.uint64()), ("case", pa.string()),
            ("wing", pa.string()), ("error", pa.string()), ("end_reason", pa.string()),
            ("end_time_s", pa.float64())]  # fmt: skip
    if spec.scenario == "level":
        cols += [(m, pa.float64()) for m in LEVEL_METRICS]
    else:
        cols += [(m, pa.float64()) for m in REDUCED_G_METRICS]
        cols.append(("window_end_reason", pa.string()))
    cols += [(f"d_{n}", pa.float64()) for n, _ in spec.dispersions]
    if spec.series_dt is not None:
        cols += [(f"series_{s}", pa.list_(pa.float64())) for s in SERIES]
    cols += [("wall_s", pa.float64()), ("worker", pa.string())]
    return pa.schema(cols)


class CampaignStore(ChunkStore):
    """The folder of one Monte Carlo campaign; use as a context manager (takes the lock)."""

    FORMAT = FORMAT
    KIND = "montecarlo"
    KEY = tuple(KEY)
    SCHEMA = CampaignManifest

    def fields(self) -> dict:
        spec = self.spec
        return {"scenario": spec.scenario, "aircraft_hash": spec.aircraft.content_hash(),
                "aircraft_name": spec.aircraft.name,
                "variants": [list(v) for v in spec.variants]}  # fmt: skip

    def row_schema(self):
        return schema(self.spec)

    def check_rows(self, frame, name: str) -> None:
        variants = {tuple(v) for v in self.spec.variants}
        keys = set(zip(frame["case"], frame["wing"], strict=True))
        if not keys <= variants:
            from ..errors import StoreError

            raise StoreError(self.folder, f"holds rows of variant {sorted(keys - variants)[0]}, "
                             "not one of the campaign's", chunk_store.RECOVER_CHUNK,
                             file=self.folder / name)  # fmt: skip


def read_manifest(folder) -> dict | None:
    """The verified manifest of a campaign folder, None if there is none (StoreError naming
    the file if it is damaged: :func:`.chunk_store.read_manifest`)."""
    return chunk_store.read_manifest(folder, FORMAT, CampaignManifest)


def load_rows(folder, columns=None, spec: CampaignSpec | None = None):
    """pandas DataFrame of every stored row of a campaign folder, sorted by run, variant
    (:func:`.chunk_store.load_rows`; ``spec`` adds the check of the rows' variants)."""
    return chunk_store.load_rows(Path(folder), CampaignStore, columns, spec)
