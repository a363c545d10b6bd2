"""Stopping a campaign cleanly on a signal: the first SIGINT or SIGTERM asks the engine to
stop submitting and to drain (the tasks in flight finish and are stored), a second aborts."""

from __future__ import annotations

import signal
import sys
import threading


class StopOnSignal:
    """First SIGINT/SIGTERM: ``requested()`` turns true; second: KeyboardInterrupt. Handlers are
    installed only in the main thread (elsewhere signals are not ours to take)."""

    def __init__(self):
        self.flag = False
        self.old = {}

    def __enter__(self):
        if threading.current_thread() is threading.main_thread():
            for sig in (signal.SIGINT, signal.SIGTERM):
                self.old[sig] = signal.signal(sig, self._handle)
        return self

    def _handle(self, signum, frame):
        if self.flag:
            raise KeyboardInterrupt
        self.flag = True
        print("stopping: storing the runs in progress (signal again to abort)", file=sys.stderr)

    def requested(self) -> bool:
        return self.flag

    def __exit__(self, *exc):
        for sig, handler in self.old.items():
            signal.signal(sig, handler)
