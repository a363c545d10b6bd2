"""Worker processes that die with their parent: a campaign killed with SIGKILL leaves no
worker (nor, through them, multiprocessing's resource tracker) behind.

On Linux a worker asks the kernel to send it SIGKILL when its parent exits (``prctl
PR_SET_PDEATHSIG``, prctl(2)); it exits at once if the parent is already gone. Elsewhere this
is a no-op (the pool's own shutdown still ends the workers of a campaign that ends normally).
"""

from __future__ import annotations

import ctypes
import os
import signal
import sys

_PR_SET_PDEATHSIG = 1


def die_with_parent(parent: int | None = None) -> bool:
    """Arrange SIGKILL of this process when its parent exits; ``parent``: the pid the parent
    must have (exit now if it is no longer it). True if arranged."""
    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        ok = libc.prctl(_PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0) == 0
    except (OSError, AttributeError):
        return False
    if (parent is not None and os.getppid() != parent) or os.getppid() == 1:
        os._exit(1)  # the parent died before the request took effect
    return ok


def pool_worker_init(parent: int) -> None:
    """Initializer of process-pool workers: SIGINT ignored (Ctrl-C reaches only the
    coordinator, which drains them), SIGTERM's default action (a forked worker would otherwise
    inherit the coordinator's drain-on-SIGTERM handler) and death with the coordinator
    ``parent``."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    die_with_parent(parent)
