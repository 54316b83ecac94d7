"""solver_fem's C81 tables: the interpolant against an independent one, the slopes complex steps see (the
breakpoint rule), the Mach clamp, and a rotor trim placed exactly on a breakpoint (docs/design.md "Airfoil
tables")."""

from __future__ import annotations

import math
from bisect import bisect_right

import numpy as np
import pytest
from rotor_testing import sibling
from scipy.interpolate import RegularGridInterpolator

import solver_fem.fe as fe
from cases import resolve
from cases.c81 import CoefficientTable, read_c81
from solver_fem.airfoil_tables import BREAKPOINT_TOLERANCE, StackedCoefficient, TableSections
from solver_fem.fe_rotor import build_fe_rotor
from solver_fem.trim import zero_torque_trim

H = sibling("aero_cases")
STEP = 1e-30
FIG6 = "fig06_rigid_rotor_wing[rotor_mass_accounting=remove_lumped_mass]"


@pytest.fixture
def two_regions(tmp_path):
    """Two tables with different, uneven axes (the stacked lookup must keep them apart)."""
    rng = np.random.default_rng(3)
    a1, m1 = np.array([-180.0, -10.0, -2.0, 0.0, 3.0, 12.0, 180.0]), np.array([0.0, 0.3, 0.5, 0.8])
    a2, m2 = np.array([-180.0, -5.0, 1.0, 4.0, 180.0]), np.array([0.1, 0.6])
    files = []
    for i, (a, m) in enumerate(((a1, m1), (a2, m2))):
        files.append(H.write_c81(tmp_path / f"r{i}.c81", a, m, rng.normal(size=(a.size, m.size)),
                                 rng.uniform(0.01, 0.02, size=(a.size, m.size)),
                                 rng.normal(scale=0.1, size=(a.size, m.size))))
    airfoils = [read_c81(f) for f in files]
    return airfoils, TableSections.of(airfoils, np.array([0, 1]))


def test_values_match_an_independent_bilinear_interpolant(two_regions):
    airfoils, tables = two_regions
    rng = np.random.default_rng(4)
    for panel, airfoil in enumerate(airfoils):
        t = airfoil.lift
        reference = RegularGridInterpolator((t.alpha_deg, t.mach), t.values)
        alpha = rng.uniform(-30.0, 30.0, 200)
        mach = rng.uniform(t.mach[0], t.mach[-1], 200)
        value, clamped = tables.coefficient(tables.lift, np.radians(alpha), mach, np.full(200, panel))
        # both are the same bilinear formula: rounding only
        assert np.max(np.abs(value - reference(np.stack([alpha, mach], axis=1)))) < 1e-13
        assert not clamped.any()


def test_complex_steps_give_the_cell_slope_and_the_mean_on_a_breakpoint(two_regions):
    airfoils, tables = two_regions
    t = airfoils[0].lift
    mach = 0.4                                   # inside the 0.3-0.5 Mach cell
    w = (mach - 0.3) / 0.2

    def column_slope(i):                         # slope (per deg) of alpha-cell i at this Mach
        return ((1 - w) * (t.values[i + 1, 1] - t.values[i, 1]) + w * (t.values[i + 1, 2] - t.values[i, 2])) \
            / (t.alpha_deg[i + 1] - t.alpha_deg[i])

    def slope_per_deg(alpha_deg):
        value, _ = tables.coefficient(tables.lift, np.radians(alpha_deg) + 1j * STEP, mach, np.array(0))
        return value.imag / STEP * math.pi / 180.0

    # inside the cell 0..3 deg: that cell's slope (complex step exact to rounding)
    assert slope_per_deg(1.3) == pytest.approx(column_slope(3), rel=1e-12)
    # exactly on the 3-deg breakpoint, and within its tolerance either side: the mean of cells 0..3 and 3..12
    mean = 0.5 * (column_slope(3) + column_slope(4))
    for offset in (0.0, 0.5 * BREAKPOINT_TOLERANCE * 9.0, -0.5 * BREAKPOINT_TOLERANCE * 3.0):
        assert slope_per_deg(3.0 + offset) == pytest.approx(mean, rel=1e-9)
    # the two one-sided slopes differ here (the test would otherwise not tell the rule from either side)
    assert abs(column_slope(3) - column_slope(4)) > 0.01 * abs(mean)
    # a symmetric central difference straddling the breakpoint gives the same mean (piecewise linear)
    h = 1e-4
    plus, _ = tables.coefficient(tables.lift, np.radians(3.0 + h), mach, np.array(0))
    minus, _ = tables.coefficient(tables.lift, np.radians(3.0 - h), mach, np.array(0))
    assert (plus - minus) / (2 * h) == pytest.approx(mean, rel=1e-8)


def test_mach_breakpoints_and_the_clamp(two_regions):
    airfoils, tables = two_regions
    t = airfoils[0].drag
    alpha = np.radians(-2.0)                     # an angle breakpoint row: the value is that row's
    row = t.values[2]

    def at(mach, step=0.0):
        return tables.coefficient(tables.drag, alpha, mach + 1j * step if step else mach, np.array(0))

    slopes = np.diff(row) / np.diff(t.mach)
    assert at(0.5, STEP)[0].imag / STEP == pytest.approx(0.5 * (slopes[1] + slopes[2]), rel=1e-12)
    assert at(0.4, STEP)[0].imag / STEP == pytest.approx(slopes[1], rel=1e-12)
    # beyond the range the coefficient is the end value, flat, and the panel is flagged
    value, clamped = at(0.95, STEP)
    assert value.real == pytest.approx(row[-1], rel=1e-14) and value.imag == 0.0 and clamped
    # on the end itself: the clamped interpolant's kink, so half the inside slope (the rule's mean with 0)
    value, clamped = at(0.8, STEP)
    assert value.imag / STEP == pytest.approx(0.5 * slopes[-1], rel=1e-12) and not clamped
    assert tables.mach_clamped(np.array([0.05, 0.9]), np.array([1, 1])).tolist() == [True, True]
    assert tables.mach_clamped(np.array([0.1, 0.6]), np.array([1, 1])).tolist() == [False, False]


def test_region_of_each_panel_follows_the_case(tmp_path):
    (sc,) = resolve("fig10_xv15_airfoils")
    tables = TableSections.from_case(sc.model.aero, sc.model.rotor.radius_in,
                                     0.5 * (H.panel_edges_r_over_R(sc)[1:] + H.panel_edges_r_over_R(sc)[:-1])
                                     * sc.model.rotor.radius_in)
    centers = 0.5 * (H.panel_edges_r_over_R(sc)[1:] + H.panel_edges_r_over_R(sc)[:-1])
    expected = np.searchsorted([0.55, 0.8, 0.95, 1.0], centers)         # the case's region ends
    assert tables.region.tolist() == expected.tolist()
    assert len(tables.names) == 4


def test_trim_exactly_on_a_breakpoint_linearizes_with_the_mean_slope(tmp_path):
    """Fig. 6 at 160 kt with a table encoding the linear model; one panel (the 12th) then gets its own table
    with a breakpoint exactly at its trimmed angle, the linear model on the left and a lift slope of 3 per rad
    on the right, or one with the mean slope through that angle. The trimmed state is a trim of all three
    (the loads there are the same); the kinked table must linearize like the mean one, not like either side."""
    base = H.at_speeds(FIG6, [160.0])
    edges = H.panel_edges_r_over_R(base)
    linear = H.linear_table(tmp_path / "linear.c81")
    subcase = H.with_tables(base, [(linear, edges[0], 1.0)])
    rotor = build_fe_rotor(subcase, airframe="held")
    trim = zero_torque_trim(rotor, subcase, 160.0)
    assert trim.converged
    state = trim.states[0]
    panel = 11
    alpha_p = float(np.degrees(np.real(rotor.aero.steady_loads(rotor.model, state).alpha_34[0, panel])))
    right_slope = 3.0

    def line(p, alpha_deg, slope_left, slope_right):
        cl_p = 5.7 * math.radians(alpha_p)
        alpha_deg = np.asarray(alpha_deg, float)
        cl = np.where(alpha_deg <= alpha_p, cl_p + slope_left * np.radians(alpha_deg - alpha_p),
                      cl_p + slope_right * np.radians(alpha_deg - alpha_p))
        return H.write_c81(p, alpha_deg, [0.0, 0.9], cl[:, None] * np.ones((1, 2)), 0.0095, 0.0)

    grid = [-180.0, alpha_p - 10.0, alpha_p, alpha_p + 10.0, 180.0]
    kinked = line(tmp_path / "kinked.c81", grid, 5.7, right_slope)
    mean = line(tmp_path / "mean.c81", grid, 0.5 * (5.7 + right_slope), 0.5 * (5.7 + right_slope))

    def tangents(table):
        regions = [(linear, edges[0], edges[panel]), (table, edges[panel], edges[panel + 1]),
                   (linear, edges[panel + 1], 1.0)]
        r = build_fe_rotor(H.with_tables(base, regions), airframe="held")
        f = r.aero.flight
        f.airspeed_in_per_s, f.inflow_in_per_s = rotor.aero.flight.airspeed_in_per_s, trim.inflow_in_per_s
        f.density_lb_s2_per_in4 = rotor.aero.flight.density_lb_s2_per_in4
        r.set_collective(trim.collective_rad)
        ev = fe.evaluate(r.model, state, groups=[r.aero])
        return ev.residual, ev.stiffness.toarray(), ev.damping.toarray()

    on_linear, on_kinked, on_mean = tangents(linear), tangents(kinked), tangents(mean)
    # the trimmed loads are the same with all three tables (the kinked and mean ones agree with the linear
    # model at the breakpoint: rounding of the table values only)
    assert H.relative(on_kinked[0], on_linear[0]) < 1e-12 and H.relative(on_mean[0], on_linear[0]) < 1e-12
    for kind in (1, 2):
        # kinked == mean: the complex steps follow the rule exactly (rounding); kinked != linear: one panel's
        # slope 4.35 instead of 5.7 changes the lifting line's tangents by ~1e-2 of their largest entry
        assert H.relative(on_kinked[kind], on_mean[kind]) < 1e-12
        assert H.relative(on_kinked[kind], on_linear[kind]) > 1e-3


def _scalar_rule(table, alpha_deg, mach):
    """(value, d/dalpha per deg, d/dMach, Mach clamped) of one real point, point by point from the docstring's
    rule: bilinear in the cell holding the clamped point (a point within tolerance of a cell's right end starts
    the next cell), the mean of the one-sided slopes on an interior breakpoint, the Mach slope zero outside the
    range and halved on its ends, no cells on a one-breakpoint axis."""
    a, m, v = table.alpha_deg, table.mach, table.values

    def cell(axis, x):
        if axis.size == 1:
            return 0, 0.0, False
        xc = min(max(x, axis[0]), axis[-1])
        i = min(max(bisect_right(axis, xc) - 1, 0), axis.size - 2)
        t = (xc - axis[i]) / (axis[i + 1] - axis[i])
        if 1.0 - t <= BREAKPOINT_TOLERANCE and i + 2 < axis.size:
            i, t = i + 1, 0.0
        return i, t, t <= BREAKPOINT_TOLERANCE and i > 0 and axis[0] <= x <= axis[-1]

    ia, ta, on_a = cell(a, alpha_deg)
    im, tm, on_m = cell(m, mach)
    ia1, im1 = min(ia + 1, a.size - 1), min(im + 1, m.size - 1)
    value = (1 - ta) * ((1 - tm) * v[ia, im] + tm * v[ia, im1]) + ta * ((1 - tm) * v[ia1, im] + tm * v[ia1, im1])

    def alpha_slope(i):
        i1 = min(i + 1, a.size - 1)
        return ((1 - tm) * (v[i1, im] - v[i, im]) + tm * (v[i1, im1] - v[i, im1])) / (a[i1] - a[i])

    def mach_slope(j):
        j1 = min(j + 1, m.size - 1)
        return ((1 - ta) * (v[ia, j1] - v[ia, j]) + ta * (v[ia1, j1] - v[ia1, j])) / (m[j1] - m[j])

    d_alpha = 0.5 * (alpha_slope(ia) + alpha_slope(ia - 1)) if on_a else alpha_slope(ia)
    clamped = not m[0] <= mach <= m[-1]
    if m.size == 1 or clamped:
        d_mach = 0.0
    else:
        d_mach = 0.5 * (mach_slope(im) + mach_slope(im - 1)) if on_m else mach_slope(im)
        at_end = (tm <= BREAKPOINT_TOLERANCE and im == 0) or (1 - tm <= BREAKPOINT_TOLERANCE and im + 2 >= m.size)
        d_mach = 0.5 * d_mach if at_end and not on_m else d_mach
    return value, d_alpha, d_mach, clamped


def _probe_points(rng, alpha_axis, mach_axis, n=400):
    """Random points of one table plus its breakpoints exactly, just inside the tolerance either side, just
    outside it, and Mach numbers beyond both ends."""
    width_a, width_m = np.diff(alpha_axis).min(), np.diff(mach_axis).min() if mach_axis.size > 1 else 1.0
    near = np.array([0.0, 0.4, -0.4, 3.0, -3.0]) * BREAKPOINT_TOLERANCE
    alpha = np.concatenate([rng.uniform(-180.0, 180.0, n), np.repeat(alpha_axis, near.size)
                            + np.tile(near * width_a, alpha_axis.size)])
    mach = np.concatenate([rng.uniform(mach_axis[0] - 0.2, mach_axis[-1] + 0.2, n),
                           np.repeat(mach_axis, near.size) + np.tile(near * width_m, mach_axis.size)])
    alpha = np.clip(alpha, -180.0, 180.0)
    k = min(alpha.size, mach.size)
    return rng.permutation(alpha)[:k], rng.permutation(mach)[:k]


def test_vectorized_lookup_equals_the_scalar_rule_on_every_kind_of_axis(two_regions):
    """Uneven axes differing by region, axes shared by every region (region 0's serve all) and a
    one-breakpoint Mach axis: the stacked, vectorized evaluation is the per-point rule, bit for bit (the same
    formula in the same order)."""
    airfoils, uneven = two_regions
    single = CoefficientTable("lift", np.array([0.5]), np.array([-180.0, -4.0, 0.0, 6.0, 180.0]),
                              np.random.default_rng(5).normal(size=(5, 1)))
    shared = TableSections.of([airfoils[0], airfoils[0]], np.array([0, 1]))
    rng = np.random.default_rng(6)
    stacks = [(uneven.lift, [a.lift for a in airfoils]), (uneven.moment, [a.moment for a in airfoils]),
              (shared.drag, [airfoils[0].drag] * 2)]
    stacks.append((StackedCoefficient.of([airfoils[1].lift, single]), [airfoils[1].lift, single]))
    assert [s.alpha.shared for s, _ in stacks] == [False, False, True, False]
    for stacked, tables in stacks:
        points = [_probe_points(rng, t.alpha_deg, t.mach) for t in tables]
        region = np.concatenate([np.full(p[0].size, r) for r, p in enumerate(points)])
        alpha, mach = np.concatenate([p[0] for p in points]), np.concatenate([p[1] for p in points])
        order = rng.permutation(region.size)                       # regions interleaved
        region, alpha, mach = region[order], alpha[order], mach[order]
        got = np.stack(stacked.evaluate(alpha, mach, region)[:3], axis=1)
        clamped = stacked.evaluate(alpha, mach, region)[3]
        expected = [_scalar_rule(tables[r], a, m) for r, a, m in zip(region, alpha, mach)]
        np.testing.assert_array_equal(got, np.array([e[:3] for e in expected]))
        assert clamped.tolist() == [e[3] for e in expected]
        assert clamped.any() and not clamped.all()
