"""The memory a run may take: what the machine has available now (Linux ``MemAvailable``: free
memory plus what the kernel can reclaim), or the physical memory elsewhere. The Rust core estimates
a run's needs from its scenario and refuses one above this before allocating it."""

from __future__ import annotations

import os


def available_bytes() -> int | None:
    """Bytes a new run may use, or None when the platform does not say."""
    try:
        with open("/proc/meminfo", encoding="ascii") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):
        return None
