"""The Dask worker plugin of :mod:`freewing.campaigns.lifetime` (imported only with Dask)."""

from __future__ import annotations

from distributed import WorkerPlugin

from .lifetime import die_with_parent


class DieWithParent(WorkerPlugin):
    """Each worker of a LocalCluster, restarted ones too, dies with the coordinator that
    spawned it."""

    name = "freewing-die-with-parent"

    def setup(self, worker) -> None:
        die_with_parent()
