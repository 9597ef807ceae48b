"""The CPU cores this process may run on: those of its affinity mask (`taskset -c 1 ...` gives one),
else every core the machine has. Thread counts and worker pools are sized by it, so that a job
pinned to one core does not start a thread per core of the machine on that one core."""
from __future__ import annotations

import os


def usable_cores() -> int:
    """The number of cores this process may be scheduled on (at least 1)."""
    if hasattr(os, "sched_getaffinity"):
        return max(1, len(os.sched_getaffinity(0)))
    return os.cpu_count() or 1
