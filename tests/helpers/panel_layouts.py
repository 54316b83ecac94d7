"""The check both solvers' panel-layout tests make (assumption A-PANELS)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np


def assert_layouts_converge_together(trim: Callable[[str, int], np.ndarray]) -> None:
    """Cosine and equal panels are midpoint rules over one span, each with an O(h^2) error: the difference of their
    windmill trims (``trim(spacing, panels)``: collective, thrust) quarters when the panel count doubles (measured
    3.96 and 3.99 from 17 to 34 to 68, in both solvers); 3.5-4.5 allows the higher-order terms at 17 panels. And
    the alternative does change the trim at the paper's 17 panels."""
    gaps = [trim("cosine", n) - trim("equal", n) for n in (17, 34, 68)]
    for coarse, fine in zip(gaps, gaps[1:], strict=False):
        assert np.all((3.5 < coarse / fine) & (coarse / fine < 4.5)), (coarse, fine)
    assert np.all(np.abs(gaps[0]) > 1e-4)
