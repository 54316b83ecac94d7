"""C81 airfoil tables as section coefficients: linear interpolation in angle of attack and Mach, complex-step
differentiable, with the breakpoint rule built into the derivative.

docs/design.md "Airfoil tables": the local angle of attack and Mach number index the panel's region table; linear
interpolation in both, the Mach number clamped to the table's range (flagged, for the trim table's
`mach_clamped_panels`), nothing else. Linearization takes the slope of the interpolant at the trim point; exactly
at a breakpoint (in angle or Mach) the mean of the two one-sided slopes.

fe differentiates the lifting line by complex step, and a complex step through a piecewise-linear table would
take the slope of whichever cell the real part falls in: at a breakpoint that is one of the one-sided slopes,
not the mean. So the interpolant is evaluated at the real point and continued to first order along its
(rule-following) slopes:

    c(alpha, M) = c(alpha_r, M_r) + c_alpha (alpha - alpha_r) + c_M (M - M_r)

with alpha_r, M_r the real parts. For real arguments that is the table's value; for a complex step
alpha_r + i h it is c + i h c_alpha, the slope the rule asks for, in every cell and on every breakpoint. A
central difference of the residual straddling a breakpoint symmetrically gives the same mean; nothing in
solver_fem's tangents uses one.

The tables of all regions are stacked into one set of arrays per coefficient, so one call serves every panel
(one searchsorted per region present).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from cases.c81 import AirfoilTable, CoefficientTable, parse_c81

BREAKPOINT_TOLERANCE = 1e-9
"""A point within this fraction of the neighbouring cell width of a breakpoint is on it: a trimmed state lands on
a breakpoint only to the trim's own tolerance (relative state changes of 1e-6 leave angles good to ~1e-8 rad,
~1e-8 of a 1-deg cell), while a point this close to one makes a difference to the slope of at most that
fraction of the slope change."""

@dataclass(frozen=True)
class _Axis:
    """One axis of every region, stacked: region r's breakpoints are keys[start[r]:start[r] + size[r]];
    padded[r] holds them too, followed by +inf up to the longest axis; shared: every region has the same
    breakpoints (then region 0's serve all: the same numbers, without a gather per point)."""

    keys: np.ndarray
    start: np.ndarray
    size: np.ndarray
    padded: np.ndarray
    shared: bool
    has_single: bool

    @classmethod
    def stack(cls, axes):
        axes = [np.asarray(a, float) for a in axes]
        sizes = np.array([a.size for a in axes])
        padded = np.full((len(axes), sizes.max()), np.inf)
        for r, a in enumerate(axes):
            padded[r, :a.size] = a
        return cls(keys=np.concatenate(axes), start=np.concatenate([[0], np.cumsum(sizes)[:-1]]), size=sizes,
                   padded=padded, shared=all(np.array_equal(a, axes[0]) for a in axes),
                   has_single=bool((sizes == 1).any()))

    def of_region(self, region):
        """(start, size) of each point's region: scalars (region 0's) when the axis is shared."""
        if self.shared:
            return self.start[0], self.size[0]
        return self.start[region], self.size[region]

    def lookup(self, x, region):
        """For real x (1-D) on each region's axis: (local index of the cell's left breakpoint, cell weight t,
        cell width, on an interior breakpoint (the left end of the cell), clamped below, clamped above).
        Single-point axes have no cells (index of the point, weight 0, width 1)."""
        start, size = self.of_region(region)
        lo, hi = self.keys[start], self.keys[start + size - 1]
        below, above = x < lo, x > hi
        xc = np.clip(x, lo, hi)
        if self.shared:
            local = np.searchsorted(self.keys[:size], xc, side="right") - 1
        else:   # the same of every region at once: breakpoints at or below xc, less one
            local = np.count_nonzero(self.padded[region] <= xc[:, None], axis=1) - 1
        local = np.clip(local, 0, np.maximum(size - 2, 0))
        left = start + local
        right = left + (size > 1)           # a one-breakpoint axis has no cells: its point is both ends
        width = self.keys[right] - self.keys[left]
        if self.has_single:
            width = np.where(size == 1, 1.0, width)      # weight 0 on it (xc is the point), width 1
        t = (xc - self.keys[left]) / width
        # a point within tolerance of a cell's right end belongs to the next cell's left end (if there is one)
        to_next = (1.0 - t <= BREAKPOINT_TOLERANCE) & (local + 2 < size)
        if to_next.any():
            left, right, local = left + to_next, right + to_next, local + to_next
            width = np.where(to_next, self.keys[np.minimum(right, self.keys.size - 1)] - self.keys[left], width)
            t = np.where(to_next, 0.0, t)
        on_interior = (t <= BREAKPOINT_TOLERANCE) & (local > 0) & ~below & ~above
        return local, t, width, on_interior, below, above


@dataclass(frozen=True)
class StackedCoefficient:
    """One coefficient (lift, drag or moment) of every region: values flattened region by region, each
    (n_alpha, n_mach) row-major."""

    alpha: _Axis
    mach: _Axis
    values: np.ndarray
    value_start: np.ndarray

    @classmethod
    def of(cls, tables: list[CoefficientTable]):
        sizes = [t.values.size for t in tables]
        return cls(alpha=_Axis.stack([t.alpha_deg for t in tables]), mach=_Axis.stack([t.mach for t in tables]),
                   values=np.concatenate([t.values.ravel() for t in tables]),
                   value_start=np.concatenate([[0], np.cumsum(sizes)[:-1]]))

    def evaluate(self, alpha_deg, mach, region):
        """(value, d/dalpha per deg, d/dMach, Mach clamped) at real 1-D arguments, the breakpoint rule in the
        slopes: on an interior breakpoint of either axis the mean of the two one-sided slopes; the Mach axis's
        ends are breakpoints of the clamped interpolant too (slope zero outside), on them the mean of the
        table's slope and zero."""
        ia, ta, _, on_a, _, _ = self.alpha.lookup(alpha_deg, region)
        im, tm, _, on_m, below, above = self.mach.lookup(mach, region)
        a_start, n_a = self.alpha.of_region(region)
        m_start, n_m = self.mach.of_region(region)
        ia1 = np.minimum(ia + 1, n_a - 1)
        im1 = np.minimum(im + 1, n_m - 1)
        base = self.value_start[region]

        def row(i):                            # flat index of (alpha row i, Mach column 0) of each point
            return base + i * n_m

        r0, r1 = row(ia), row(ia1)
        v00, v10, v01, v11 = self.values[r0 + im], self.values[r1 + im], self.values[r0 + im1], self.values[r1 + im1]
        value = (1 - ta) * ((1 - tm) * v00 + tm * v01) + ta * ((1 - tm) * v10 + tm * v11)

        def alpha_slope(cell, c1, lo, hi):     # slope in alpha of alpha-cell `cell` (rows lo, hi), at the Mach weight
            width = np.where(n_a > 1, self.alpha.keys[a_start + c1] - self.alpha.keys[a_start + cell], 1.0)
            return ((1 - tm) * (self.values[hi + im] - self.values[lo + im])
                    + tm * (self.values[hi + im1] - self.values[lo + im1])) / width

        def mach_slope(cell, c1):              # slope in Mach of Mach-cell `cell`, at the angle weight
            width = np.where(n_m > 1, self.mach.keys[m_start + c1] - self.mach.keys[m_start + cell], 1.0)
            return ((1 - ta) * (self.values[r0 + c1] - self.values[r0 + cell])
                    + ta * (self.values[r1 + c1] - self.values[r1 + cell])) / width

        d_alpha = alpha_slope(ia, ia1, r0, r1)
        if on_a.any():
            before = np.maximum(ia - 1, 0)
            after = np.minimum(before + 1, n_a - 1)
            d_alpha = np.where(on_a, 0.5 * (d_alpha + alpha_slope(before, after, row(before), row(after))), d_alpha)
        d_mach = mach_slope(im, im1)
        if on_m.any():
            before = np.maximum(im - 1, 0)
            d_mach = np.where(on_m, 0.5 * (d_mach + mach_slope(before, np.minimum(before + 1, n_m - 1))), d_mach)
        # the clamped interpolant is flat outside the Mach range; at an end exactly, half the inside slope
        at_end = ((tm <= BREAKPOINT_TOLERANCE) & (im == 0)) | ((1 - tm <= BREAKPOINT_TOLERANCE) & (im + 2 >= n_m))
        d_mach = np.where(below | above, 0.0, np.where(at_end & ~on_m, 0.5 * d_mach, d_mach))
        d_mach = np.where(n_m > 1, d_mach, 0.0)
        return value, d_alpha, d_mach, below | above


def _read(path: Path) -> AirfoilTable:
    """cases.c81.read_c81, its parse kept by the file's text: analyze builds two rotors of one case, and parsing
    is most of their tables' cost (the parsed tables are read-only arrays)."""
    return _parsed(path.read_text(encoding="utf-8", errors="strict"), str(path))


@lru_cache(maxsize=16)
def _parsed(text: str, source: str) -> AirfoilTable:
    return parse_c81(text, source=source)


def _wrap_deg(alpha_deg_real):
    """Angle wrapped to [-180, 180) deg (a C81 table spans -180 to 180)."""
    return alpha_deg_real - 360.0 * np.floor((alpha_deg_real + 180.0) / 360.0)


@dataclass(frozen=True)
class TableSections:
    """The C81 tables of a lifting line by panel: panel p reads region[p]'s lift, drag and moment tables."""

    region: np.ndarray                   # (panels,) region index of each panel
    lift: StackedCoefficient
    drag: StackedCoefficient
    moment: StackedCoefficient
    names: tuple[str, ...]

    @classmethod
    def of(cls, airfoils: list[AirfoilTable], region: np.ndarray) -> TableSections:
        return cls(region=np.asarray(region, dtype=int), lift=StackedCoefficient.of([a.lift for a in airfoils]),
                   drag=StackedCoefficient.of([a.drag for a in airfoils]),
                   moment=StackedCoefficient.of([a.moment for a in airfoils]), names=tuple(a.name for a in airfoils))

    @classmethod
    def from_case(cls, aero, radius_in: float, panel_centers_in: np.ndarray) -> TableSections:
        """Each panel reads the region holding its center (regions sorted by their inner end; the loader checks
        that they cover the span without gaps)."""
        regions = sorted(aero.airfoils, key=lambda reg: reg.r_over_R_start)
        ends = np.array([reg.r_over_R_end for reg in regions]) * radius_in
        index = np.minimum(np.searchsorted(ends, panel_centers_in, side="left"), len(regions) - 1)
        return cls.of([_read(Path(reg.table)) for reg in regions], index)

    def coefficient(self, which: StackedCoefficient, alpha_rad, mach, panel):
        """One coefficient at (possibly complex) angle of attack (rad) and Mach number of panels `panel` (an
        index array broadcasting with them): the table's value at the real parts continued along the
        rule-following slopes (module docstring). Returns (value, Mach clamped)."""
        alpha_deg = alpha_rad * (180.0 / np.pi)          # np.degrees refuses complex input
        alpha_real = np.real(alpha_deg)
        wrapped = _wrap_deg(alpha_real)
        mach_real = np.real(mach)
        region = np.broadcast_to(self.region[panel], np.broadcast_shapes(np.shape(alpha_real), np.shape(mach_real)))
        wrapped, mach_b = np.broadcast_arrays(wrapped, mach_real)
        value, d_alpha, d_mach, clamped = which.evaluate(wrapped.ravel(), mach_b.ravel(), region.ravel())
        shape = wrapped.shape
        value, d_alpha, d_mach = value.reshape(shape), d_alpha.reshape(shape), d_mach.reshape(shape)
        if np.iscomplexobj(alpha_deg) or np.iscomplexobj(mach):
            value = value + d_alpha * (alpha_deg - alpha_real) + d_mach * (mach - mach_real)
        return value, clamped.reshape(shape)

    def mach_clamped(self, mach, panel) -> np.ndarray:
        """Whether each panel's Mach number lies outside the Mach range of any of its three tables."""
        out = np.zeros(np.shape(mach), dtype=bool)
        for which in (self.lift, self.drag, self.moment):
            out |= self.coefficient(which, np.zeros(np.shape(mach)), np.real(mach), panel)[1]
        return out
