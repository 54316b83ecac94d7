"""solver_fem's elastic blades (Table 4): the model's layout, the vacuum fan cases against the independent
Rayleigh-Ritz oracle (tests/oracles), shear stiffness, numerics read, trim columns, the rigid limit."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from rotor_testing import blade_oracle, variant

import solver_fem
import solver_fem.elastic_blades as elastic_blades
from cases import resolve
from cases.constants import GRAVITY_IN_PER_S2
from cases.results import ELASTIC_TRIM_COLUMNS
from solver_fem.fe_rotor import build_fe_rotor
from solver_fem.rotor_layout import ElasticMesh, node_stations

FIG7 = "fig07_elastic_rotor"
FAN_742 = "fan_elastic_blade[rotor_speed_rpm=742.0]"
FAN30_742 = "fan_elastic_blade_collective30[rotor_speed_rpm=742.0]"
RPM = 742.0
ORACLE_LABELS = ("flap 1", "lag 1", "torsion 1", "flap 2", "lag 2", "flap 3", "lag 3")


def collective_modes(result):
    """(frequency_hz) of the eigen table's roots dominated by collective (u_0) blade coordinates, ascending.

    With the shaft fixed these are the rotating-frame blade modes (a collective mode puts no moment on the
    gimbal). Dominance is judged on lengths: inches for flap and lag, radians times the 48 in radius for pitch
    and twist."""
    e = result.eigen

    def size(names):
        return np.max([np.hypot(e[f"shape_{n}_re"], e[f"shape_{n}_im"]) * (48.0 if n.startswith(("pitch", "twist"))
                                                                             else 1.0) for n in names], axis=0)

    quantities = ("flap", "lag", "pitch", "flap_mid", "lag_mid", "twist")
    collective = size([f"{q}_0" for q in quantities])
    cyclic = np.maximum(size([f"{q}_1{p}" for q in quantities for p in "cs"]),
                        48.0 * size(["gimbal_1c", "gimbal_1s"]))
    return np.sort(e["frequency_hz"].to_numpy()[collective > cyclic])


# ----- layout --------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("elements,nodes,coordinates", [((4, 3, 5), 78, 449), ((3, 1, 5), 60, 341)])
def test_dof_counts(elements, nodes, coordinates):
    # Held model (trim): shaft, swashplate, hub + per blade 2 n_yoke yoke nodes (the root is the hub node),
    # 2 n_cuff + 1 cuff nodes, 2 n_blade blade nodes (the root is the cuff tip); constraints: gimbal 4 and
    # three outer-bearing axial rows; coordinates: 2 gimbal tilts + per blade 6 per node minus the cuff tip's
    # axial translation. 12 elements: 3 + 3 x 25 = 78 nodes, 468 DOFs, 456 free (shaft and swashplate fixed),
    # 7 constraints, 449 = 2 + 3 x 149 coordinates; 9 elements: 3 + 3 x 19 = 60, 2 + 3 x 113 = 341.
    sc = variant(FIG7, fem=dict(elements_yoke=elements[0], elements_cuff=elements[1], elements_blade=elements[2]))
    held = build_fe_rotor(sc, airframe="held")
    m = held.model
    assert m.n_nodes == nodes
    assert m.free_dofs.size == 6 * nodes - 12
    assert m.n_constraints == 7
    assert held.n_coordinates == coordinates == m.free_dofs.size - m.n_constraints
    assert held.elastic.beams.node_ids.shape[0] == 3 * sum(elements)
    free = build_fe_rotor(sc)
    # free (Table 3 airframe): + swashplate drive 6 + super-element 6 constraints, 4 modal coordinates
    assert free.model.n_constraints == 19 and free.n_coordinates == coordinates + 4


def test_yoke_mesh_has_its_node_at_the_inner_bearing():
    (sc,) = resolve(FIG7)
    for n in (2, 3, 4, 5, 7):
        mesh = ElasticMesh.from_case(sc.model.rotor, dataclasses.replace(sc.numerics.fem, elements_yoke=n))
        assert mesh.yoke_in.size == n + 1 and np.any(np.isclose(mesh.yoke_in, 2.5))
        assert mesh.yoke_in[0] == 0.0 and mesh.yoke_in[-1] == 7.5
    assert np.allclose(ElasticMesh.from_case(sc.model.rotor, sc.numerics.fem).yoke_in, [0, 2.5, 2.5 + 5 / 3,
                                                                                        2.5 + 10 / 3, 7.5])


def test_mass_and_section_inertia_add_up():
    # Table 1 / docs/design.md: 0.06 lb/in from the hub center to the tip, 0.03 lb/in each on yoke and cuff
    # between the bearings: 8.64 lb for three 48 in blades; section inertias likewise 48 in worth per blade.
    (sc,) = resolve(FIG7)
    beams = build_fe_rotor(sc, airframe="held").elastic.beams
    lengths = beams.length
    mass = beams.section.mass_per_length @ lengths
    assert mass == pytest.approx(8.64 / GRAVITY_IN_PER_S2, rel=1e-12)
    assert beams.section.flap_inertia_per_length @ lengths == pytest.approx(3 * 48 * 1.1e-5, rel=1e-12)
    assert beams.section.chord_inertia_per_length @ lengths == pytest.approx(3 * 48 * 2.0e-4, rel=1e-12)


def test_yoke_stiffness_is_sampled_linearly_at_the_stiffness_points():
    (sc,) = resolve(FIG7)
    beams = build_fe_rotor(sc, airframe="held").elastic.beams
    mesh = ElasticMesh.from_case(sc.model.rotor, sc.numerics.fem)
    yoke = slice(0, mesh.yoke_in.size - 1)
    starts = mesh.yoke_in[:-1]
    gauss = np.array([0.5 - 0.5 / math.sqrt(3), 0.5 + 0.5 / math.sqrt(3)])
    stations = starts[:, None] + gauss * np.diff(mesh.yoke_in)[:, None]
    # Table 4: flap 36,000 -> 5,040, chord 288,000 -> 100,800 lb-in^2, linear from 0 to 7.5 in
    assert np.allclose(beams.section.flap_bending_stiffness[yoke], 36000.0 + (5040.0 - 36000.0) * stations / 7.5)
    assert np.allclose(beams.section.chord_bending_stiffness[yoke], 288000.0 + (100800.0 - 288000.0) * stations / 7.5)
    assert np.all(node_stations(mesh.yoke_in)[1:] > 0.0)


def test_element_counts_are_read():
    base = collective_modes(solver_fem.analyze(variant(FAN_742)))[:6]
    for change in (dict(elements_yoke=3), dict(elements_cuff=2), dict(elements_blade=6)):
        other = collective_modes(solver_fem.analyze(variant(FAN_742, fem=change)))[:6]
        assert not np.allclose(other, base, rtol=1e-9, atol=0.0), change


# ----- vacuum: the fan cases and the oracle ----------------------------------------------------------------------
def _oracle_frequencies(collective_deg, rpm=RPM):
    # the outer bearing axially rigid along the yoke's section axis, as docs/design.md measures it (the oracle's
    # default holds it along the hub's), and linearized about the static pitch deflection at collective
    modes = blade_oracle().table4_blade_frequencies(rpm, collective_deg, n_modes=9, outer_bearing_axis="yoke",
                                                about_static_pitch=True)
    return np.sort([modes.frequencies_hz[modes.labels.index(label)] for label in ORACLE_LABELS])


# Measured at the paper's 4/3/5 mesh, collective 0, relative to the oracle: flap 1 +4e-6, lag 1 +1.3e-5,
# torsion 1 +2.8e-5, flap 2 +4.9e-4, lag 2 +2.8e-4, flap 3 +1.8e-3, lag 3 +1.9e-3 (the elements' O(h^4)
# discretization: at 8/6/10 they fall to -3e-6, -6e-6, -6e-6, -1.8e-5, -2.6e-5, +7.1e-5, +2.7e-5, the
# negative ones the shear compliance of GA = 10 EA, which the oracle leaves out). The bounds are about twice
# the measured differences, far below a modelling slip (the outer bearing held along the hub axis instead
# moves lag 1 by 2.7e-3, flap 3 by 1.1e-3).
PAPER_MESH_BOUND = np.array([1e-5, 4e-5, 6e-5, 1e-3, 6e-4, 3.5e-3, 4e-3])


def test_table4_blade_at_742_rpm_matches_the_independent_oracle():
    fem = collective_modes(solver_fem.analyze(variant(FAN_742, rotor=dict(structural_damping_ratio=0.0))))[:7]
    oracle = _oracle_frequencies(0.0)
    assert np.all(np.abs(fem / oracle - 1.0) < PAPER_MESH_BOUND), dict(zip(ORACLE_LABELS, fem / oracle - 1.0))


@pytest.mark.slow   # two 24-element fan analyses (~12 s)
def test_table4_blade_refinement_closes_on_the_oracle():
    # doubling every element count shrinks each difference at least eightfold where discretization
    # dominates (flap 2 .. lag 3; O(h^4) gives 16; measured 27, 11, 25, 69) and leaves the lowest five
    # within 4e-5 (measured 2.6e-5 at most: GA = 10 EA's shear compliance, outside the oracle)
    coarse = collective_modes(solver_fem.analyze(variant(FAN_742, rotor=dict(structural_damping_ratio=0.0))))[:7]
    fine = collective_modes(solver_fem.analyze(variant(FAN_742, rotor=dict(structural_damping_ratio=0.0),
                                                       fem=dict(elements_yoke=8, elements_cuff=6,
                                                                elements_blade=10))))[:7]
    oracle = _oracle_frequencies(0.0)
    coarse_gap, fine_gap = np.abs(coarse / oracle - 1.0), np.abs(fine / oracle - 1.0)
    assert np.all(fine_gap[:5] < 4e-5), fine_gap
    assert np.all(coarse_gap[3:] / fine_gap[3:] > 8.0), coarse_gap / fine_gap


def test_table4_blade_at_30_deg_collective_beside_the_oracle():
    # At collective the FE rotor is linearized about its full static equilibrium (link force, bearing
    # preload, the blade's bending under them); the oracle about the straight blade turned by its static
    # pitch only, and it lists what that leaves out (the link preload's geometric stiffness, ~0.4 % of the
    # link's at 30 deg, and the static bending). Measured against it: torsion 1 +8.4e-3, flap 1 +7.3e-4,
    # lag 1 +1.6e-4 and the higher modes within the 0-deg discretization bounds (the first three the same at
    # 8/6/10: not discretization). Bounds: those gaps with ~30 % margin for torsion, flap 1 and lag 1.
    fem = collective_modes(solver_fem.analyze(variant(FAN30_742, rotor=dict(structural_damping_ratio=0.0))))[:7]
    oracle = _oracle_frequencies(30.0)
    gap = fem / oracle - 1.0
    bound = np.maximum(PAPER_MESH_BOUND, [1e-3, 2.5e-4, 1.1e-2, 0, 0, 0, 0])
    assert np.all(np.abs(gap) < bound), dict(zip(ORACLE_LABELS, gap))
    # the torsion mode is stiffer in the FE model, as the omitted link preload stiffening would make it
    assert gap[2] > 0.0


def test_shear_stiffness_changes_no_frequency_by_more_than_a_hundredth_of_a_percent():
    # docs/design.md: GA large enough to change no frequency by more than 0.01 %. The shear compliance scales
    # as 1/GA: from GA = 10 EA (the model's) to 100 EA the blade frequencies below 1 kHz rise by at most
    # 7.1e-5 (lag 3; measured), which is 0.9 of the whole way to the shear-rigid limit, so every one sits
    # within 1e-4 of it. (GA = EA, the fe default, is 3.7e-4 from it on lag 2 and fails.)
    base = collective_modes(solver_fem.analyze(variant(FAN_742)))[:7]
    saved = elastic_blades.SHEAR_TO_AXIAL_STIFFNESS
    try:
        elastic_blades.SHEAR_TO_AXIAL_STIFFNESS = 10.0 * saved
        stiffer = collective_modes(solver_fem.analyze(variant(FAN_742)))[:7]
    finally:
        elastic_blades.SHEAR_TO_AXIAL_STIFFNESS = saved
    assert np.abs(stiffer / base - 1.0).max() < 0.9e-4


def test_fan_case_members_follow_the_oracle_across_rotor_speed():
    # The fan diagram's 10 % and 120 % members (the sweep's ends), collective modes 1-5 against the oracle at
    # the same speed. Measured, 74.2 RPM: +1.1e-4, +1.6e-5, +9.5e-5, +8.6e-4, +2.9e-4 (with little
    # centrifugal stiffening flap 1, 5.6 Hz, rests on the yoke flexure, whose mesh matters more); 890.4 RPM:
    # +1.7e-5, -6e-6, -1e-6, +3.5e-4, +2.7e-4. Bounds about twice the larger of the two.
    bound = np.array([2.5e-4, 4e-5, 2e-4, 1.5e-3, 6e-4])
    for rpm in (74.2, 890.4):
        sc = variant(f"fan_elastic_blade[rotor_speed_rpm={rpm}]", rotor=dict(structural_damping_ratio=0.0))
        result = solver_fem.analyze(sc)
        assert list(result.trim["status"]) == ["converged"]
        fem = collective_modes(result)[:5]
        oracle = _oracle_frequencies(0.0, rpm)[:5]
        assert np.all(np.abs(fem / oracle - 1.0) < bound), (rpm, fem / oracle - 1.0)


def test_vacuum_rows_have_no_loads_and_the_elastic_columns():
    result = solver_fem.analyze(variant(FAN30_742))
    row = result.trim.iloc[0]
    assert row["status"] == "converged"
    assert row["thrust_lb"] == 0.0 and row["torque_residual_in_lb"] == 0.0 and row["inflow_ft_per_s"] == 0.0
    assert row["commanded_collective_deg"] == pytest.approx(30.0, abs=1e-12)
    assert set(ELASTIC_TRIM_COLUMNS) <= set(result.trim.columns)
    # in vacuum at 30 deg the blade flaps only through its section inertias and the link's load: the steady
    # coning is small and the link, holding the bearings' 57.296 in-lb/rad preload, twists the tip little
    assert abs(row["coning_deg"]) < 0.5 and abs(row["tip_twist_deg"]) < 0.1
    # the blade's built-in twist (15 deg at 0.75 R) and the collective, less the static pitch deflection the
    # link allows (about 1 deg, the oracle's estimate at 20-30 deg)
    assert 43.0 < row["pitch_075_deg"] < 45.0


# ----- the rigid limit ------------------------------------------------------------------------------------------
def _stiffened(scale_on_x1e3):
    """The x1e3 rigid-limit case with its Table 4 stiffnesses scaled once more (0.1: x1e2)."""
    (sc,) = resolve("rigid_limit_stiffness_x1e3")
    elastic = sc.model.rotor.elastic
    fields = ("flap_stiffness_lb_in2", "chord_stiffness_lb_in2", "torsion_stiffness_lb_in2", "axial_stiffness_lb")

    def scaled(segment):
        return dataclasses.replace(segment, **{f: getattr(segment, f).scaled(scale_on_x1e3) for f in fields})

    rotor = dataclasses.replace(sc.model.rotor, elastic=dataclasses.replace(
        elastic, yoke=scaled(elastic.yoke), cuff=scaled(elastic.cuff), blade=scaled(elastic.blade)))
    return dataclasses.replace(sc, model=dataclasses.replace(sc.model, rotor=rotor))


def _roots(sc, speed_kt):
    sc = dataclasses.replace(sc, model=dataclasses.replace(sc.model, operating=dataclasses.replace(
        sc.model.operating, speeds_kt=(speed_kt,))))
    result = solver_fem.analyze(sc)
    assert set(result.trim["status"]) == {"converged"}, result.trim["status"].tolist()
    e = result.eigen
    return e["real_per_s"].to_numpy() + 1j * e["imag_rad_per_s"].to_numpy(), result.trim.iloc[0]


def test_stiffened_elastic_rotor_tends_to_the_rigid_dual_load_path():
    # Fig. 6 with elastic blades whose Table 4 stiffnesses are scaled up (the rigid stage's 975 lb/in link
    # kept): the elastic compliance the rigid model lacks scales as 1/stiffness, so ten times stiffer is ten
    # times closer. Compared at 160 kt: every rigid-rotor root below 40 Hz (airframe, gimbal, feathering,
    # the bearing-borne lag and flap) and the trimmed collective.
    speed = 160.0
    (rigid_case,) = resolve("fig06_rigid_rotor_wing[rotor_mass_accounting=remove_lumped_mass]")
    rigid, rigid_trim = _roots(rigid_case, speed)
    low = rigid[np.abs(rigid) < 2 * math.pi * 40]
    gaps, collective = {}, {}
    for label, sc in (("1e2", _stiffened(0.1)), ("1e3", resolve("rigid_limit_stiffness_x1e3")[0]),
                      ("1e4", resolve("rigid_limit_stiffness_x1e4")[0])):
        roots, trim = _roots(sc, speed)
        nearest = np.array([roots[np.argmin(np.abs(roots - lam))] for lam in low])
        gaps[label] = float(np.max(np.abs(nearest - low) / np.abs(low)))
        collective[label] = abs(trim["commanded_collective_deg"] - rigid_trim["commanded_collective_deg"])
    # The trim (a static equilibrium) follows 1/scale all the way: measured 4.32e-3, 4.46e-4, 4.47e-5 deg.
    assert 8.0 < collective["1e2"] / collective["1e3"] < 12.0, collective
    assert 8.0 < collective["1e3"] / collective["1e4"] < 12.0, collective
    # The roots follow it from x1e2 to x1e3 (measured 3.0e-3 -> 2.8e-4; the factor-of-two band allows for what
    # does not scale: the rigid model's section-inertia quadrature, ~1e-7). At x1e4 they stop at ~7e-4: the
    # double-precision floor of a full-FE eigen-analysis whose stiffest modes (axial, shear) sit ~1e6 times
    # above these in frequency, eps (omega_max / omega)^2 ~ 1e-4; x1e3 is already within 1e-3.
    assert 5.0 < gaps["1e2"] / gaps["1e3"] < 20.0, gaps
    assert gaps["1e3"] < 1e-3 and gaps["1e4"] < 1e-3, gaps
