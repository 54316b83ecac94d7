"""The lifting line's panel edges from the root cutout to the tip: equal widths or cosine spacing (A-PANELS)."""

from __future__ import annotations

import numpy as np

from cases.schema import Aerodynamics


def panel_edges(aero: Aerodynamics, radius_in: float) -> np.ndarray:
    """The ``panel_count + 1`` panel edges (in); loads act at the panel centres (docs/design.md).

    Cosine spacing puts edge i at the projection of equal angles pi i / N on a half circle over the span, so panels
    narrow toward the root cutout and the tip, where the load gradients are steepest."""
    start = aero.root_cutout_r_over_R * radius_in
    if aero.panel_spacing == "equal":
        return np.linspace(start, radius_in, aero.panel_count + 1)
    fraction = 0.5 * (1.0 - np.cos(np.pi * np.arange(aero.panel_count + 1) / aero.panel_count))
    return start + (radius_in - start) * fraction
