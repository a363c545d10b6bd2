"""The folder of a weather-availability campaign (:mod:`.weather`): the layout and checks of
a Monte Carlo campaign folder (:mod:`.chunk_store`: a sealed manifest with the SHA-256 and
size of every artifact, seeds, Parquet chunks with page checksums and the campaign's arguments
hash, a log, a lock). A folder holds one campaign: other arguments or code are refused, a
smaller ``runs`` is refused, a larger one extends it. Each row's seed must be the campaign's
seed of its run, its sigma the campaign's sigma of its index and its case one of the
campaign's cases."""

from __future__ import annotations

from pathlib import Path

from ..errors import StoreError
from . import chunk_store
from .chunk_store import RECOVER_CHUNK, ChunkStore, Manifest
from .weather_spec import KEY, METRICS, WeatherSpec

FORMAT = 2  # 1: no checksums, no file list, no seeds


class WeatherManifest(Manifest):
    target_g: float


def schema():
    """pyarrow schema of the rows."""
    import pyarrow as pa

    cols = [("sigma_index", pa.int64()), ("sigma", pa.float64()), ("run", pa.int64()),
            ("seed", pa.uint64()), ("case", pa.string()), ("error", pa.string()),
            ("end_reason", pa.string())]  # fmt: skip
    cols += [(m, pa.float64()) for m in METRICS]
    cols += [("wall_s", pa.float64()), ("cpu_s", pa.float64()), ("worker", pa.string())]
    return pa.schema(cols)


class WeatherStore(ChunkStore):
    """Context manager holding the folder's lock; :meth:`done_keys`, :meth:`write`."""

    FORMAT = FORMAT
    KIND = "weather"
    KEY = KEY
    SCHEMA = WeatherManifest

    def __init__(self, folder, spec: WeatherSpec):
        super().__init__(folder, spec)

    def fields(self) -> dict:
        return {"target_g": float(self.spec.mission.target_g)}

    def row_schema(self):
        return schema()

    def check_rows(self, frame, name: str) -> None:
        sigmas, cases = self.spec.sigmas, set(self.spec.cases)
        j = frame["sigma_index"].to_numpy()
        ok = (j >= 0) & (j < len(sigmas)) & frame["case"].isin(cases).to_numpy()
        if "sigma" in frame and ok.all():
            ok &= frame["sigma"].to_numpy() == [sigmas[i] for i in j]
        if not ok.all():
            bad = frame[~ok].iloc[0]
            raise StoreError(self.folder, f"holds a row (sigma index {bad['sigma_index']}, case "
                             f"{str(bad['case'])[:20]!r}) that is not one of the campaign's",
                             RECOVER_CHUNK, file=self.folder / name)  # fmt: skip


def load_rows(folder, spec: WeatherSpec | None = None):
    """pandas DataFrame of every stored row, sorted by sigma index, run, case, after the
    checks of :func:`.chunk_store.load_rows` (and with ``spec`` those of the rows' keys)."""
    import pandas as pd

    frame = chunk_store.load_rows(Path(folder), WeatherStore, None, spec)
    if frame.empty:
        return pd.DataFrame(columns=[f.name for f in schema()])
    return frame
