"""The folder of a weather-availability campaign (:mod:`.weather`), laid out like a Monte Carlo
campaign folder (:mod:`.storage`): ``manifest.json`` (arguments, their hash, runs), result
chunks ``runs-<ms>-<n>.parquet`` each written to a temporary name and renamed
(:func:`freewing.io.atomic_write`, so a chunk is there whole or not at all), and an advisory
lock ``.lock`` while a campaign writes. A folder holds one campaign: other arguments or code
are refused; more runs extend it."""

from __future__ import annotations

import fcntl
import json
import time
from pathlib import Path

from ..errors import FreewingError
from ..io import atomic_write, atomic_write_text
from .weather import KEY, METRICS, WeatherSpec

FORMAT = 1


def schema():
    """pyarrow schema of the rows."""
    import pyarrow as pa

    cols = [("sigma_index", pa.int64()), ("sigma", pa.float64()), ("run", pa.int64()),
            ("seed", pa.uint64()), ("case", pa.string()), ("error", pa.string()),
            ("end_reason", pa.string())]  # fmt: skip
    cols += [(m, pa.float64()) for m in METRICS]
    cols += [("wall_s", pa.float64()), ("cpu_s", pa.float64()), ("worker", pa.string())]
    return pa.schema(cols)


class WeatherStore:
    """Context manager holding the folder's lock; :meth:`done_keys`, :meth:`write`."""

    def __init__(self, folder, spec: WeatherSpec):
        self.folder, self.spec = Path(folder), spec
        self._lock, self._seq = None, 0

    def __enter__(self) -> WeatherStore:
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise FreewingError(f"{self.folder}: cannot create the folder ({exc.strerror})"
                                ) from None  # fmt: skip
        self._lock = open(self.folder / ".lock", "w")
        try:
            fcntl.flock(self._lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            self._lock.close()
            raise FreewingError(f"{self.folder}: another campaign is writing to this folder"
                                ) from None  # fmt: skip
        for tmp in self.folder.glob(".*.tmp"):
            tmp.unlink(missing_ok=True)
        self._manifest()
        return self

    def __exit__(self, *exc):
        fcntl.flock(self._lock, fcntl.LOCK_UN)
        self._lock.close()

    def _manifest(self):
        path = self.folder / "manifest.json"
        new = {"format": FORMAT, "kind": "weather", "arguments": self.spec.arguments(),
               "arguments_hash": self.spec.key(), "runs": self.spec.runs}  # fmt: skip
        if path.exists():
            old = json.loads(path.read_text(encoding="utf-8"))
            if old.get("kind") != "weather" or old.get("arguments_hash") != new["arguments_hash"]:
                diffs = [k for k, v in new["arguments"].items()
                         if old.get("arguments", {}).get(k) != v]  # fmt: skip
                raise FreewingError(
                    f"{self.folder} holds another campaign (differs in: "
                    f"{', '.join(diffs) or 'code version'}): runs of different arguments are "
                    "not mixed; use another --out folder")  # fmt: skip
            if self.spec.runs < old["runs"]:
                raise FreewingError(f"{self.folder} holds {old['runs']} runs per sigma and "
                                    f"case: --runs {self.spec.runs} would drop some")
            if self.spec.runs == old["runs"]:
                return
        atomic_write_text(path, json.dumps(new, indent=2) + "\n")

    def chunks(self) -> list[Path]:
        return sorted(self.folder.glob("runs-*.parquet"))

    def done_keys(self) -> set:
        import pyarrow.parquet as pq

        done = set()
        for p in self.chunks():
            t = pq.read_table(p, columns=list(KEY)).to_pydict()
            done.update(zip(*(t[k] for k in KEY), strict=True))
        return done

    def write(self, rows: list[dict]) -> Path:
        """Store rows as one new chunk, atomically."""
        import pyarrow as pa
        import pyarrow.parquet as pq

        sch = schema()
        table = pa.Table.from_pydict({f.name: [r.get(f.name) for r in rows] for f in sch},
                                     schema=sch)  # fmt: skip
        self._seq += 1
        path = self.folder / f"runs-{time.time_ns() // 1_000_000:013d}-{self._seq:05d}.parquet"
        return atomic_write(path, lambda p: pq.write_table(table, p))


def load_rows(folder):
    """pandas DataFrame of every stored row, sorted by sigma index, run, case."""
    import pandas as pd
    import pyarrow.parquet as pq

    paths = sorted(Path(folder).glob("runs-*.parquet"))
    if not paths:
        return pd.DataFrame(columns=[f.name for f in schema()])
    frame = pd.concat([pq.read_table(p).to_pandas() for p in paths], ignore_index=True)
    if frame.duplicated(list(KEY)).any():
        raise FreewingError(f"{folder}: a run is stored twice (chunk files copied in?)")
    return frame.sort_values(list(KEY), kind="stable").reset_index(drop=True)
