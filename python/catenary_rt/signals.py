"""Signal names, units and descriptions, as defined by the Rust core."""

from __future__ import annotations

from . import _core

#: name -> (unit, description)
SIGNALS: dict[str, tuple[str, str]] = {name: (unit, text) for name, unit, text in _core.signal_info()}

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
