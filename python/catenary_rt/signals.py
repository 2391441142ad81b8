"""Signal names, units and descriptions, as defined by the Rust core."""

from __future__ import annotations

from functools import lru_cache

from ._native import core


@lru_cache(maxsize=1)
def signal_table() -> dict[str, tuple[str, str]]:
    """name -> (unit, description), from the core (imported on first use)."""
    return {name: (unit, text) for name, unit, text in core().signal_info()}


def __getattr__(name: str):
    # SIGNALS: name -> (unit, description), computed when first read (PEP 562).
    if name == "SIGNALS":
        return signal_table()
    raise AttributeError(name)


#: Units of the model description arrays stored with every result.
MODEL_UNITS: dict[str, tuple[str, str]] = {
    "node_positions": ("m", "mesh node positions along the section"),
    "mast_positions": ("m", "mast positions along the section"),
    "dropper_positions": ("m", "dropper positions along the section"),
    "dropper_unstretched_length": ("m", "unstretched dropper lengths"),
    "static_dropper_force": ("N", "static dropper tension"),
    "static_dropper_slack": ("1", "1 where the dropper is slack in the static state"),
    "static_positions": ("m", "line positions of the static displacements (nodes; one span in the moving frame)"),
    "static_carrier_displacement": ("m", "static carrier-wire displacement from its reference line at static_positions"),
    "static_contact_displacement": ("m", "static contact-wire displacement from its reference height at static_positions"),
}
