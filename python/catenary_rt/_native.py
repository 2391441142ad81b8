"""The compiled core, imported on first use: the rest of the package (results, statistics, plots)
works without it, and its absence is said plainly instead of as an import cycle."""

from __future__ import annotations

from types import ModuleType

_module: ModuleType | None = None


def core() -> ModuleType:
    """``catenary_rt._core``, or an ImportError saying how to get it."""
    global _module
    if _module is None:
        try:
            from . import _core
        except ImportError as err:
            raise ImportError(
                f"catenary_rt's compiled core (catenary_rt._core) cannot be imported ({err}). Build it with "
                "`make install` (needs Rust), or install a wheel made by `make wheel`. Reading saved results "
                "(catenary_rt.Result.load, h5py, xarray) works without it."
            ) from err
        _module = _core
    return _module
