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

import numpy as np

from cases.c81 import AirfoilTable, CoefficientTable, read_c81

BREAKPOINT_TOLERANCE = 1e-9
"""A point within this fraction of the neighbouring cell width of a breakpoint is on it: a trimmed state lands on
a breakpoint only to the trim's own tolerance (relative state changes of 1e-6 leave angles good to ~1e-8 rad,
~1e-8 of a 1-deg cell), while a point this close to one makes a difference to the slope of at most that
fraction of the slope change."""

@dataclass(frozen=True)
class _Axis:
    """One axis of every region, stacked: region r's breakpoints are keys[start[r]:start[r] + size[r]]."""

    keys: np.ndarray
    start: np.ndarray
    size: np.ndarray

    @classmethod
    def stack(cls, axes):
        sizes = np.array([a.size for a in axes])
        return cls(keys=np.concatenate([np.asarray(a, float) for a in axes]),
                   start=np.concatenate([[0], np.cumsum(sizes)[:-1]]), size=sizes)

    def lookup(self, x, region):
        """For real x on each region's axis: (local index of the cell's left breakpoint, cell weight t, cell
        width, on an interior breakpoint (the left end of the cell), clamped below, clamped above). Single-point
        axes have no cells (index of the point, weight 0, width 1)."""
        start, size = self.start[region], self.size[region]
        lo, hi = self.keys[start], self.keys[start + size - 1]
        below, above = x < lo, x > hi
        xc = np.clip(x, lo, hi)
        local = np.zeros(x.shape, dtype=int)
        for r in np.unique(region):                 # one search per region present (a handful)
            rows = region == r
            axis = self.keys[self.start[r]:self.start[r] + self.size[r]]
            local[rows] = np.searchsorted(axis, xc[rows], side="right") - 1
        single = size == 1
        local = np.where(single, 0, np.clip(local, 0, np.maximum(size - 2, 0)))
        left = start + local
        right = np.where(single, left, left + 1)
        width = np.where(single, 1.0, self.keys[right] - self.keys[left])
        t = np.where(single, 0.0, (xc - self.keys[left]) / width)
        # a point within tolerance of a cell's right end belongs to the next cell's left end (if there is one)
        to_next = (1.0 - t <= BREAKPOINT_TOLERANCE) & (local + 2 < size)
        left, right, local = left + to_next, right + to_next, local + to_next
        width = np.where(to_next, self.keys[np.minimum(right, self.keys.size - 1)] - self.keys[left], width)
        t = np.where(to_next, 0.0, t)
        on_interior = (t <= BREAKPOINT_TOLERANCE) & (local > 0) & ~single & ~below & ~above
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

    def _at(self, region, i, j):
        return self.values[self.value_start[region] + i * self.mach.size[region] + j]

    def evaluate(self, alpha_deg, mach, region):
        """(value, d/dalpha per deg, d/dMach, Mach clamped) at real arguments of one shape, the breakpoint rule in
        the slopes: on an interior breakpoint of either axis the mean of the two one-sided slopes; the Mach
        axis's ends are breakpoints of the clamped interpolant too (slope zero outside), on them the mean of
        the table's slope and zero."""
        ia, ta, wa, on_a, _, _ = self.alpha.lookup(alpha_deg, region)
        im, tm, wm, on_m, below, above = self.mach.lookup(mach, region)
        n_a, n_m = self.alpha.size[region], self.mach.size[region]
        ia1 = np.minimum(ia + 1, n_a - 1)
        im1 = np.minimum(im + 1, n_m - 1)
        v00, v10 = self._at(region, ia, im), self._at(region, ia1, im)
        v01, v11 = self._at(region, ia, im1), self._at(region, ia1, im1)
        value = (1 - ta) * ((1 - tm) * v00 + tm * v01) + ta * ((1 - tm) * v10 + tm * v11)

        def alpha_slope(cell):                 # slope in alpha of alpha-cell `cell`, at the Mach weight
            c1 = np.minimum(cell + 1, n_a - 1)
            width = np.where(n_a > 1, self.alpha.keys[self.alpha.start[region] + c1]
                             - self.alpha.keys[self.alpha.start[region] + cell], 1.0)
            return ((1 - tm) * (self._at(region, c1, im) - self._at(region, cell, im))
                    + tm * (self._at(region, c1, im1) - self._at(region, cell, im1))) / width

        def mach_slope(cell):                  # slope in Mach of Mach-cell `cell`, at the angle weight
            c1 = np.minimum(cell + 1, n_m - 1)
            width = np.where(n_m > 1, self.mach.keys[self.mach.start[region] + c1]
                             - self.mach.keys[self.mach.start[region] + cell], 1.0)
            return ((1 - ta) * (self._at(region, ia, c1) - self._at(region, ia, cell))
                    + ta * (self._at(region, ia1, c1) - self._at(region, ia1, cell))) / width

        d_alpha = alpha_slope(ia)
        d_alpha = np.where(on_a, 0.5 * (d_alpha + alpha_slope(np.maximum(ia - 1, 0))), d_alpha)
        d_mach = mach_slope(im)
        d_mach = np.where(on_m, 0.5 * (d_mach + mach_slope(np.maximum(im - 1, 0))), d_mach)
        # the clamped interpolant is flat outside the Mach range; at an end exactly, half the inside slope
        at_end = ((tm <= BREAKPOINT_TOLERANCE) & (im == 0)) | ((1 - tm <= BREAKPOINT_TOLERANCE) & (im + 2 >= n_m))
        d_mach = np.where(below | above, 0.0, np.where(at_end & ~on_m, 0.5 * d_mach, d_mach))
        d_mach = np.where(n_m > 1, d_mach, 0.0)
        return value, d_alpha, d_mach, below | above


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
        return cls.of([read_c81(reg.table) for reg in regions], index)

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
