"""The typed model of a resolved case: every field with its unit, default, one-line meaning and source.

The dataclasses below are both the documentation and the validation of the case
language. Each field's metadata carries:

- ``unit``: the unit of the value (also in the key name, docs/design.md);
- ``meaning``: one line for a person;
- ``source``: where the value comes from (a paper table or page text, or
  "assumption" when it is listed in ``cases/data/paper/ASSUMPTIONS.md``);
- optional bounds (``gt``, ``ge``, ``lt``, ``le``, ``min_items``) and ``choices``; every bound states its
  reason in ``why`` (``spec`` refuses a bound without one), and the loader quotes it when the bound is broken.

Every number must be finite, unless the field says ``allow_inf`` (a bearing component, where inf means
locked), and no larger in magnitude than ``MAGNITUDE_LIMIT``. Bounds one field sets on another (a bearing
inside the blade, an airspeed below helical tip Mach 1) are ``CROSS_FIELD_BOUNDS`` at the end of this module.

A field without a default is required. The loader (``cases.loader``) walks these
declarations to check unknown keys, types, required values and physical bounds;
``whirlpair show`` prints from them.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

MISSING = dataclasses.MISSING

MAGNITUDE_LIMIT = 1.0e15
"""No finite number in a case may exceed this in magnitude. The largest in the data, the torsion stiffness of
the x1e4 rigid-limit set-up (cases/data/verification), is 1.0e13 lb-in^2; a number past 1e15 in the case's units
(in, lb, s, deg, rpm, kt, Hz) is a typo or an overflowed integer (9.2e18 is 2^63), and a unit-scale term added
to it keeps no significant digit in double precision (2.2e-16 x 1e15 = 0.2)."""


def spec(
    default: Any = MISSING,
    *,
    unit: str = "-",
    meaning: str,
    source: str = "",
    gt: float | None = None,
    ge: float | None = None,
    lt: float | None = None,
    le: float | None = None,
    min_items: int | None = None,
    increasing: bool = False,
    why: str = "",
    allow_inf: bool = False,
    choices: tuple | None = None,
    physical: bool = True,
):
    """Declare a case field. ``physical=False`` keeps a field out of the model hash.

    ``why`` is the reason for the bounds (required with any of them, and with ``allow_inf``)."""
    bounded = any(b is not None for b in (gt, ge, lt, le, min_items)) or allow_inf or increasing
    if bounded and not why:
        raise TypeError(f"a bounded case field needs its reason (why=...): {meaning!r}")
    metadata = dict(unit=unit, meaning=meaning, source=source, gt=gt, ge=ge, lt=lt, le=le, min_items=min_items,
                    increasing=increasing, why=why, allow_inf=allow_inf, choices=choices, physical=physical)
    if isinstance(default, (list, tuple)):
        value = tuple(default)
        return field(default_factory=lambda: value, metadata=metadata)
    if dataclasses.is_dataclass(default) and isinstance(default, type):
        return field(default_factory=default, metadata=metadata)
    return field(default=default, metadata=metadata)


@dataclass(frozen=True, kw_only=True)
class Distribution:
    """A spanwise distribution, linear between stations; a single number in TOML means uniform."""

    station_in: tuple[float, ...]
    value: tuple[float, ...]

    def scaled(self, factor: float) -> Distribution:
        return Distribution(station_in=self.station_in, value=tuple(v * factor for v in self.value))

    @property
    def is_uniform(self) -> bool:
        return len(set(self.value)) == 1


# --- metadata -----------------------------------------------------------------


@dataclass(frozen=True, kw_only=True)
class CaseInfo:
    title: str = spec(meaning="one-line title of the configuration", physical=False)
    figure: str = spec("", meaning="the paper figure(s) this case reproduces, e.g. 'Fig. 3'", physical=False)
    description: str = spec("", meaning="what changes relative to the parent and why", physical=False)


# --- operating condition --------------------------------------------------------


@dataclass(frozen=True, kw_only=True)
class Operating:
    speeds_kt: tuple[float, ...] = spec(unit="kt", meaning="airspeeds at which trim and stability are computed, "
                                        "increasing",
                                        ge=0.0, min_items=1, increasing=True,
            why='a case computes something: at least one airspeed; an airspeed is a magnitude (>= 0; > 0 with air '
                'loads and below helical tip Mach 1: CROSS_FIELD_BOUNDS); increasing, because modes are tracked '
                'from one speed to the next')
    density_slug_per_ft3: float = spec(0.002377, unit="slug/ft^3", meaning="freestream air density",
                                       source="paper Fig. 18 text: sea level standard", gt=0.0,
            why='air has mass: zero density is the vacuum set-up (aero.loads = none), not a density')
    speed_of_sound_ft_per_s: float = spec(1116.5, unit="ft/s", meaning="speed of sound (Mach number in airfoil tables)",
                                          source="paper Fig. 18 text: sea level standard", gt=0.0,
            why='a speed of sound is positive (it divides every Mach number)')
    rotor_speed_rpm: float = spec(742.0, unit="rpm", meaning="rotor rotational speed, constant relative to the shaft",
                                  source="Table 1", gt=0.0,
            why='the rotor turns (a fan diagram starts from a small positive speed, docs/design.md); the upper bound, '
                'hover tip Mach 1, is in CROSS_FIELD_BOUNDS')
    rotor_speed_reference: str = spec("shaft", meaning="what the rotor speed is constant relative to: shaft (an "
                                      "airframe roll of the shaft about its own axis turns the rotor with it and "
                                      "takes the drive's torque) or inertial (the drive holds the rotor's azimuth "
                                      "in inertial space: the rotor and rotating swashplate follow the shaft's "
                                      "translation and tilt but not its roll, which neither turns them nor takes "
                                      "their torque; docs/design.md 'Rotor speed')",
                                      source="assumption A-OMEGA", choices=("shaft", "inertial"))
    collective_deg: float = spec(0.0, unit="deg", meaning="commanded collective where nothing trims it (vacuum, "
                                 "aero.loads = none); with air loads the zero-torque trim finds it and this is refused",
                                 source="verification set-up (docs/design.md, vacuum and fan)", ge=-89.0, le=89.0,
            why='a blade pitched 90 deg or more faces edgewise or backwards: no rotor is set there')


# --- rotor ------------------------------------------------------------------------


@dataclass(frozen=True, kw_only=True)
class PitchLink:
    stiffness_lb_per_in: float = spec(975.0, unit="lb/in", meaning="axial stiffness of the pitch link (control system)",
                                      source="Table 1 (rigid rotor); Table 4: 558.33 for the elastic rotor", gt=0.0,
            why='a spring has positive stiffness; a zero-stiffness link leaves feathering unrestrained and the trim '
                'singular')
    delta3_deg: float = spec(-15.0, unit="deg", meaning="nominal pitch-flap coupling at zero collective; both link "
                             "ends placed on the circle about the shaft through the baseline horn point",
                             source="Table 1; docs/design.md pitch-link convention", ge=-89.0, le=89.0,
            why='tan(delta3) sets the pitch-flap coupling and is infinite at +/-90 deg')
    horn_spanwise_in: float = spec(0.7, unit="in", meaning="baseline horn attachment, spanwise from the hub center",
                                   source="paper text after Table 2", gt=0.0,
            why="the horn sits on its own blade's side of the hub center; the upper bound (inside the blade) is in "
                "CROSS_FIELD_BOUNDS")
    horn_chordwise_in: float = spec(2.6, unit="in",
                                    meaning="baseline horn attachment, chordwise toward the trailing edge",
                                    source="paper text after Table 2", gt=0.0,
            why='the horn arm has length toward the trailing edge (paper: 2.6 in); at zero the link acts on the '
                'pitch axis and the blade cannot be feathered')
    horn_station_in: float = spec(2.5, unit="in",
                                  meaning="radial station where the pitch horn attaches to the blade (cuff)",
                                  source="paper text after Table 2", gt=0.0,
            why='the horn attaches outboard of the hub center and inside the blade (upper bound in '
                'CROSS_FIELD_BOUNDS)')
    swashplate_below_hub_in: float = spec(12.0, unit="in", meaning="axial distance of the swashplate end below "
                                          "(aft of) the hub plane; the link is parallel to the shaft at zero "
                                          "collective",
                                          source="paper text after Table 2", gt=0.0,
            why='the swashplate end lies aft of the hub plane (paper: 12 in); at zero the link has no length')
    horn_orientation: str = spec("turns_with_collective", meaning="turns_with_collective (the horn is fixed to the "
                                 "blade and turns with it; the collective moves the swashplate, so delta3 and the "
                                 "control stiffness change with it) or zero_collective (the collective is a built-in "
                                 "rotation between horn and blade: the horn stays at its zero-collective orientation "
                                 "and the swashplate at its zero-collective position at every trim, so the link "
                                 "geometry, delta3 and the lever arm are those of zero collective; docs/design.md "
                                 "'Pitch link and delta3')",
                                 source="assumption A-LINK", choices=("turns_with_collective", "zero_collective"))


@dataclass(frozen=True, kw_only=True)
class SingleLoadPath:
    pitch_bearing_station_in: float = spec(2.5, unit="in",
                                           meaning="station of the pitch bearing at the end of the rigid hub arm",
                                           source="paper text, rigid rotor analyses", gt=0.0,
            why='the bearing sits outboard of the hub center and inside the blade (upper bound in '
                'CROSS_FIELD_BOUNDS)')
    feathering_stiffness_in_lb_per_rad: float = spec(57.296, unit="in-lb/rad",
                                                     meaning="torsional stiffness of the pitch bearing (all other "
                                                     "components rigid)",
                                                     source="paper text, rigid rotor analyses", ge=0.0,
            why='a stiffness cannot be negative (zero: a free bearing)')


_LOCKABLE = "a stiffness cannot be negative (zero: free); inf locks the component (Table 2: the outer bearing is " \
            "axially rigid)"


@dataclass(frozen=True, kw_only=True)
class Bearing:
    station_in: float = spec(unit="in", meaning="radial station of the bearing", source="Table 2", gt=0.0,
                             why="the bearing sits outboard of the hub center and inside the blade, inner before "
                                 "outer (CROSS_FIELD_BOUNDS)")
    kx_lb_per_in: float = spec(unit="lb/in", meaning="axial (spanwise) stiffness; inf locks it", source="Table 2",
                               ge=0.0, allow_inf=True, why=_LOCKABLE)
    ky_lb_per_in: float = spec(unit="lb/in", meaning="chordwise translational stiffness; inf locks it",
                               source="Table 2", ge=0.0, allow_inf=True, why=_LOCKABLE)
    kz_lb_per_in: float = spec(unit="lb/in", meaning="flapwise translational stiffness; inf locks it",
                               source="Table 2", ge=0.0, allow_inf=True, why=_LOCKABLE)
    ktheta_x_in_lb_per_rad: float = spec(unit="in-lb/rad", meaning="rotational stiffness about the span axis "
                                         "(feathering); inf locks it", source="Table 2", ge=0.0, allow_inf=True,
                                         why=_LOCKABLE)
    ktheta_y_in_lb_per_rad: float = spec(unit="in-lb/rad", meaning="rotational stiffness about the chord axis; "
                                         "inf locks it", source="Table 2", ge=0.0, allow_inf=True, why=_LOCKABLE)
    ktheta_z_in_lb_per_rad: float = spec(unit="in-lb/rad", meaning="rotational stiffness about the flapwise axis; "
                                         "inf locks it", source="Table 2", ge=0.0, allow_inf=True, why=_LOCKABLE)


def _inner_bearing() -> Bearing:
    return Bearing(station_in=2.5, kx_lb_per_in=0.0, ky_lb_per_in=90000.0, kz_lb_per_in=90000.0,
                   ktheta_x_in_lb_per_rad=57.296, ktheta_y_in_lb_per_rad=57.296, ktheta_z_in_lb_per_rad=57.296)


def _outer_bearing() -> Bearing:
    return Bearing(station_in=7.5, kx_lb_per_in=float("inf"), ky_lb_per_in=90000.0, kz_lb_per_in=90000.0,
                   ktheta_x_in_lb_per_rad=57.296, ktheta_y_in_lb_per_rad=57.296, ktheta_z_in_lb_per_rad=57.296)


@dataclass(frozen=True, kw_only=True)
class DualLoadPath:
    inner_bearing: Bearing = field(default_factory=_inner_bearing, metadata=dict(
        unit="-", meaning="bearing joining cuff and yoke, free axially (the cuff carries no centrifugal force)",
        source="Table 2", physical=True))
    outer_bearing: Bearing = field(default_factory=_outer_bearing, metadata=dict(
        unit="-", meaning="bearing joining cuff/blade and the yoke tip, rigid axially", source="Table 2",
        physical=True))


@dataclass(frozen=True, kw_only=True)
class SegmentStructure:
    """Elastic properties of one structural segment (yoke, cuff or blade); Table 4."""

    flap_stiffness_lb_in2: Distribution = spec(unit="lb-in^2", meaning="flapwise bending stiffness EI",
                                               source="Table 4")
    chord_stiffness_lb_in2: Distribution = spec(unit="lb-in^2", meaning="chordwise bending stiffness EI",
                                                source="Table 4")
    torsion_stiffness_lb_in2: Distribution = spec(unit="lb-in^2", meaning="torsional stiffness GJ", source="Table 4")
    axial_stiffness_lb: Distribution = spec(unit="lb", meaning="axial stiffness EA", source="assumption A-EA")


@dataclass(frozen=True, kw_only=True)
class ElasticRotor:
    yoke: SegmentStructure = spec(meaning="yoke, hub center to the outer bearing", source="Table 4")
    cuff: SegmentStructure = spec(meaning="cuff, inner to outer bearing", source="Table 4")
    blade: SegmentStructure = spec(meaning="blade, outer bearing to the tip", source="Table 4")


@dataclass(frozen=True, kw_only=True)
class Rotor:
    blade_count: int = spec(3, meaning="number of blades", source="Table 1", ge=2,
            why='multiblade coordinates (cyclic pairs, docs/design.md) need at least two blades')
    radius_in: float = spec(48.0, unit="in", meaning="blade tip radius", source="Table 1", gt=0.0,
            why='a rotor has a radius (zero radius is non-physical)')
    chord_in: float = spec(6.0, unit="in", meaning="blade chord (constant)", source="Table 1", gt=0.0,
            why='a section has a chord (it scales every air load)')
    rotation: int = spec(1, meaning="sign of the rotor angular velocity along +X (aft): +1 or -1",
                         source="assumption A-ROT", choices=(1, -1))
    hub: str = spec("gimballed", meaning="hub type", source="Table 1", choices=("gimballed",))
    gimbal_spring_in_lb_per_rad: float = spec(25.0, unit="in-lb/rad", meaning="gimbal (hub flap) spring",
                                              source="Table 1", ge=0.0,
            why='a stiffness cannot be negative (zero: a free gimbal)')
    precone_deg: float = spec(0.0, unit="deg", meaning="blade precone, positive upstream (toward -X)",
                              source="Table 1; Fig. 12 sweep", ge=-89.0, le=89.0,
            why='a blade coned by 90 deg or more lies along the shaft, not in a disk (Fig. 12 sweeps 0-5 deg)')
    undersling_in: float = spec(0.0, unit="in", meaning="axial offset of the blade plane from the gimbal pivot, "
                                "negative = blades below (aft of) the pivot (undersling); |offset| < radius_in "
                                "(CROSS_FIELD_BOUNDS)",
                                source="Table 1; Fig. 11 sweep")
    blade_model: str = spec("rigid", meaning="rigid (yoke, cuff, blade rigid bodies) or elastic (Table 4 beams)",
                            source="paper: rigid rotor / elastic rotor analyses", choices=("rigid", "elastic"))
    load_path: str = spec("single", meaning="single (hub arm + pitch bearing) or dual (yoke and cuff, Table 2)",
                          source="paper: first and second cases", choices=("single", "dual"))
    weight_per_length_lb_per_in: float = spec(0.06, unit="lb/in", meaning="blade weight per length, hub center to tip "
                                              "(halved on each of yoke and cuff where they run side by side)",
                                              source="Table 1; paper text on dual load path", gt=0.0,
            why='a blade has mass (zero mass leaves the blade equations singular)')
    section_flap_inertia_lb_s2: float = spec(1.1e-5, unit="lb-s^2", meaning="section mass moment of inertia per length "
                                             "about the chord line", source="Table 4; assumption A-INERTIA", ge=0.0,
            why='an inertia cannot be negative (zero: none)')
    section_chord_inertia_lb_s2: float = spec(2.0e-4, unit="lb-s^2", meaning="section mass moment of inertia per "
                                              "length about the thickness axis",
                                              source="Table 4; assumption A-INERTIA", ge=0.0,
            why='an inertia cannot be negative (zero: none)')
    twist_at_75_percent_deg: float = spec(15.0, unit="deg", meaning="blade built-in twist at 0.75 R",
                                          source="Table 1", ge=-90.0, le=90.0,
            why='a section twisted 90 deg or more from the disk plane faces edgewise or backwards (Table 1: 15 deg)')
    twist_rate_deg_per_radius: float = spec(-40.0, unit="deg/R", meaning="linear twist rate of the blade per radius",
                                            source="Table 1", ge=-180.0, le=180.0,
            why='no blade is twisted half a turn or more from hub to tip: sections beyond it face backwards (Table '
                '1: -40 deg/R)')
    structural_damping_ratio: float = spec(0.01, meaning="viscous damping of each in-vacuo rotating rotor mode, "
                                           "fraction of critical", source="Table 1", ge=0.0, le=1.0,
            why='a fraction of critical: negative damping would feed energy in, and above 1 a mode no longer '
                'oscillates')
    spring_rest: str = spec("undeformed", meaning="rest state of the pitch link and bearing springs: undeformed (each "
                            "unstrained at zero collective and zero deflection) or trim (per airspeed, every link "
                            "length and bearing displacement and rotation at rest in the undeformed reading's trim, so "
                            "no preload acts there; that model is trimmed again, its springs deflecting from the new "
                            "rests, and linearized about its own trim; the gimbal spring, untilted in axial flow, is "
                            "unchanged; docs/design.md 'Springs')",
                            source="assumption A-SPRINGS", choices=("undeformed", "trim"))
    pitch_link: PitchLink = spec(PitchLink, meaning="pitch link and horn geometry", source="Table 1; paper text")
    single_load_path: SingleLoadPath = spec(SingleLoadPath, meaning="single load-path hub arm and pitch bearing",
                                            source="paper text")
    dual_load_path: DualLoadPath = spec(DualLoadPath, meaning="dual load-path bearings", source="Table 2")
    elastic: ElasticRotor | None = field(default=None, metadata=dict(
        unit="-", meaning="elastic yoke, cuff and blade properties (required when blade_model = elastic)",
        source="Table 4", physical=True))


# --- aerodynamics ------------------------------------------------------------------


@dataclass(frozen=True, kw_only=True)
class AirfoilRegion:
    table: str = spec(meaning="C81 file, relative to the case file that names it", source="Ref. 10 (substitutes)")
    r_over_R_start: float = spec(unit="r/R", meaning="inner end of the radial region", ge=0.0, le=1.0,
            why='a fraction of the radius, from the hub center to the tip')
    r_over_R_end: float = spec(unit="r/R", meaning="outer end of the radial region", gt=0.0, le=1.0,
            why='a fraction of the radius, outboard of the hub center, at most the tip')


@dataclass(frozen=True, kw_only=True)
class Aerodynamics:
    loads: str = spec("lifting_line", meaning="air loads: the lifting line, or none (vacuum: no trim, the collective "
                      "from operating.collective_deg, density and airspeed irrelevant)",
                      source="verification set-up (docs/design.md, vacuum and fan)", choices=("lifting_line", "none"))
    section_model: str = spec("linear", meaning="linear section aerodynamics or C81 airfoil tables",
                              source="paper: linear airfoil aerodynamics, then XV-15 tables", choices=("linear", "c81"))
    unsteady_model: str = spec("quasi_steady", meaning="quasi-steady (docs/design.md) or attached-flow thin-airfoil",
                               source="paper: Fig. 9", choices=("quasi_steady", "thin_airfoil"))
    inflow: str = spec("uniform", meaning="induced inflow: none, or uniform momentum theory",
                       source="assumption A-INFLOW", choices=("none", "uniform"))
    lift_slope_per_rad: float = spec(5.7, unit="1/rad", meaning="linear section lift-curve slope", source="Table 1",
                                     gt=0.0,
            why='lift rises with angle of attack below stall (Table 1: 5.7/rad)')
    drag_coefficient: float = spec(0.0095, meaning="linear section drag coefficient", source="Table 1", ge=0.0,
            why='drag opposes the motion: a negative coefficient would drive the section')
    moment_coefficient: float = spec(0.0, meaning="linear section pitching-moment coefficient about the "
                                     "aerodynamic center", source="Table 1")
    root_cutout_r_over_R: float = spec(0.15625, unit="r/R", meaning="inner end of the aerodynamic span",
                                       source="paper text near Fig. 10", ge=0.0, lt=1.0,
            why='a fraction of the radius; below 1 so that the blade has an aerodynamic span (paper: 0.15625)')
    panel_count: int = spec(17, meaning="aerodynamic panels from the root cutout to the tip, loads at centers",
                            source="paper: 17 aerodynamic segments; spacing assumption A-PANELS", ge=1,
            why='the lifting line needs at least one panel')
    panel_spacing: str = spec("equal", meaning="panel widths: equal, or cosine (edge i at the root cutout plus "
                              "(R - cutout)(1 - cos(pi i / N)) / 2: narrow at root and tip)",
                              source="assumption A-PANELS", choices=("equal", "cosine"))
    airfoils: tuple[AirfoilRegion, ...] = spec((), meaning="C81 tables by radial region (section_model = c81)",
                                               source="paper near Fig. 10; Ref. 10")


# --- airframe ----------------------------------------------------------------------


@dataclass(frozen=True, kw_only=True)
class RigidPylon:
    mast_length_in: float = spec(48.0, unit="in", meaning="mast length from the pivot to the hub", source="Table 1",
                                 gt=0.0,
            why='the hub sits above the pylon pivot (Table 1: 48 in); a mast of no length has no pylon pitch inertia')
    mast_weight_per_length_lb_per_in: float = spec(0.01, unit="lb/in", meaning="mast weight per length",
                                                   source="Table 1", ge=0.0,
            why='a weight cannot be negative (zero: a massless mast)')
    pitch_spring_in_lb_per_rad: float = spec(84000.0, unit="in-lb/rad", meaning="pitch spring at the mast bottom",
                                             source="Table 1", gt=0.0,
            why='a positive, finite spring: the pylon pitch mode exists and is elastic (a locked pylon is '
                'airframe.model = fixed)')
    pitch_damper_in_lb_s_per_rad: float = spec(104.4, unit="in-lb-s/rad", meaning="pitch damper at the mast bottom",
                                               source="Table 1", ge=0.0,
            why='a damper dissipates: negative damping would feed energy in')


@dataclass(frozen=True, kw_only=True)
class AirframeMode:
    name: str = spec(meaning="mode name, also its named coordinate")
    frequency_hz: float = spec(unit="Hz", meaning="natural frequency (generalized mass 1 lb-in-s^2)", source="Table 3",
                               gt=0.0,
            why='an elastic airframe mode has a positive frequency')
    x_in: float = spec(unit="in", meaning="hub translation along +X (aft) per unit modal coordinate", source="Table 3")
    y_in: float = spec(unit="in", meaning="hub translation along +Y (outboard)", source="Table 3")
    z_in: float = spec(unit="in", meaning="hub translation along +Z (up)", source="Table 3")
    theta_x_rad: float = spec(unit="rad", meaning="hub rotation about +X", source="Table 3")
    theta_y_rad: float = spec(unit="rad", meaning="hub rotation about +Y", source="Table 3")
    theta_z_rad: float = spec(unit="rad", meaning="hub rotation about +Z", source="Table 3")


@dataclass(frozen=True, kw_only=True)
class ModalAirframe:
    modes_file: str = spec(meaning="airframe modal table (TOML), relative to the case file that names it",
                           source="Table 3")
    rotor_mass_accounting: str = spec("remove_lumped_mass", meaning="remove the lumped rotor mass from the modes "
                                      "(M = I - m Phi_t^T Phi_t) or add the rotor model's mass on top",
                                      source="assumption A-MASS", choices=("remove_lumped_mass", "add_on_top"))
    lumped_rotor_weight_lb: float = spec(8.64, unit="lb", meaning="rotor weight lumped at the hub in the NASTRAN modes "
                                         "(translation only)", source="paper text before Table 3", ge=0.0,
            why='a weight cannot be negative')
    structural_damping_ratio: float = spec(0.0, meaning="airframe modal damping, fraction of critical",
                                           source="paper text after Table 3: zero wing structural damping", ge=0.0,
            why='a fraction of critical cannot be negative (feeds energy in)')
    modes: tuple[AirframeMode, ...] = field(default=(), metadata=dict(
        unit="-", meaning="the modes read from modes_file (filled by the loader)", source="Table 3", physical=True))


@dataclass(frozen=True, kw_only=True)
class Airframe:
    model: str = spec("rigid_pylon", meaning="rigid pylon (one pitch degree of freedom), modal wing/pylon, or fixed "
                      "(the shaft held in space: no airframe coordinates)",
                      source="paper: Figs. 3-5 rigid pylon, Fig. 6 on NASTRAN modes; fixed: verification set-up",
                      choices=("rigid_pylon", "modal", "fixed"))
    rigid_pylon: RigidPylon = spec(RigidPylon, meaning="rigid pylon properties", source="Table 1")
    modal: ModalAirframe | None = field(default=None, metadata=dict(
        unit="-", meaning="modal airframe (required when model = modal)", source="Table 3", physical=True))


# --- per-solver numerics (not part of the physical model) ---------------------------


@dataclass(frozen=True, kw_only=True)
class ModalNumerics:
    trim_max_harmonic: int = spec(0, meaning="highest harmonic of the trim response (0 = one constant harmonic)",
                                  source="paper: a single steady (constant) harmonic", ge=0,
            why='harmonic 0 is the constant term; there is no negative harmonic')
    trim_azimuths: int = spec(24, meaning="azimuth steps per revolution in the trim calculation",
                              source="paper: 15 deg (24 steps)", ge=1,
            why='the trim needs at least one azimuth step')
    stability_harmonics: int = spec(5, meaning="harmonics used in the stability analysis", source="paper: five", ge=0,
            why='a count cannot be negative')
    stability_azimuths: int = spec(12, meaning="azimuth stations averaged for constant coefficients",
                                   source="paper: 30 deg (12 steps)", ge=1,
            why="averaging needs at least one azimuth station")
    flap_modes: int = spec(3, meaning="elastic flap modes kept", source="paper: 3 flap", ge=0,
            why='a count cannot be negative')
    lag_modes: int = spec(2, meaning="elastic lag modes kept", source="paper: 2 lag", ge=0,
            why='a count cannot be negative')
    torsion_modes: int = spec(1, meaning="elastic torsion modes kept", source="paper: 1 torsion", ge=0,
            why='a count cannot be negative')
    mode_basis: str = spec("trim", meaning="blade modes about the trimmed, deflected state (iterated with the trim) "
                           "or one reference basis per sub-case (the undeflected blade at zero collective)",
                           source="docs/design.md: modes about the trimmed state; 'reference' measures the choice",
                           choices=("trim", "reference"))
    beam_elements_yoke: int = spec(3, meaning="beam elements on the yoke for the blade modes",
                                   source="paper: CAMRAD II 3 yoke elements", ge=1,
            why='a segment needs at least one element')
    beam_elements_cuff: int = spec(1, meaning="beam elements on the cuff", source="paper: 1 cuff element", ge=1,
            why='a segment needs at least one element')
    beam_elements_blade: int = spec(7, meaning="beam elements on the blade", source="paper: 7 blade elements", ge=1,
            why='a segment needs at least one element')
    floquet: bool = spec(False, meaning="also compute Floquet (periodic-coefficient) stability",
                         source="paper: constant coefficient shown")
    aero_states: int = spec(4, meaning="aerodynamic states per panel realizing Theodorsen's C(k) when "
                            "aero.unsteady_model = thin_airfoil (the poles of a fitted rational approximation; "
                            "fits exist for 2 to 6)", source="assumption A-NUM", ge=2, le=6,
            why='fitted rational approximations of C(k) exist for 2 to 6 poles (tools/lift_deficiency)')
    trim_tolerance: float = spec(1e-10, meaning="Newton convergence tolerance on the scaled trim residual",
                                 source="assumption A-NUM", gt=0.0,
            why='a convergence tolerance is positive: zero is never met in floating point')
    trim_max_iterations: int = spec(50, meaning="Newton iteration limit", source="assumption A-NUM", ge=1,
            why='Newton needs at least one iteration')


@dataclass(frozen=True, kw_only=True)
class FemNumerics:
    elements_yoke: int = spec(4, meaning="beam elements on the yoke", source="paper: RCAS 4 yoke elements", ge=1,
            why='a segment needs at least one element')
    elements_cuff: int = spec(3, meaning="beam elements on the cuff", source="paper: RCAS 3 cuff elements", ge=1,
            why='a segment needs at least one element')
    elements_blade: int = spec(5, meaning="beam elements on the blade", source="paper: RCAS 5 blade elements", ge=1,
            why='a segment needs at least one element')
    trim_steps_per_rev: int = spec(72, meaning="time steps per revolution in the trim march",
                                   source="paper: 5 deg (72 steps)", ge=4,
            why='a revolution needs at least 4 steps to resolve 1/rev motion')
    stability_azimuths: int = spec(12, meaning="azimuth stations averaged for constant coefficients",
                                   source="paper: 30 deg (12 steps)", ge=1,
            why="averaging needs at least one azimuth station")
    rho_infinity: float = spec(0.8, meaning="generalized-alpha spectral radius at infinite frequency (dissipation)",
                               source="assumption A-NUM", ge=0.0, le=1.0,
            why='the generalized-alpha method is defined for a spectral radius in [0, 1]')
    max_trim_revolutions: int = spec(60, meaning="revolutions the trim march may take before it is reported failed",
                                     source="assumption A-NUM", ge=1,
            why='the march needs at least one revolution')
    periodicity_tolerance: float = spec(1e-6, meaning="relative change of the state over one revolution that counts "
                                        "as periodic", source="assumption A-NUM", gt=0.0,
            why='a convergence tolerance is positive: zero is never met in floating point')
    torque_tolerance_in_lb: float = spec(1e-3, unit="in-lb", meaning="mean rotor torque that counts as zero",
                                         source="assumption A-NUM", gt=0.0,
            why='a convergence tolerance is positive: zero is never met in floating point')
    linearization_step: float = spec(1e-6, meaning="relative perturbation for numerical linearization",
                                     source="assumption A-NUM", gt=0.0,
            why='a finite difference needs a non-zero step')
    floquet: bool = spec(False, meaning="also compute Floquet stability from the monodromy matrix",
                         source="paper: constant coefficient shown")
    aero_lag_states: int = spec(5, meaning="lagged angles per panel realizing Theodorsen's C(k) through Wagner's "
                                "function when aero.unsteady_model = thin_airfoil (2: R. T. Jones' approximation; "
                                "3 to 6: time-domain fits, tools/wagner)", source="assumption A-NUM", ge=2, le=6,
            why='exponential approximations of the Wagner function exist for 2 to 6 lags (solver_fem/unsteady.py)')


@dataclass(frozen=True, kw_only=True)
class Numerics:
    modal: ModalNumerics = spec(ModalNumerics, meaning="solver_modal settings", physical=False)
    fem: FemNumerics = spec(FemNumerics, meaning="solver_fem settings", physical=False)


# --- paper reference values ----------------------------------------------------------

REFERENCE_KINDS = ("absolute", "relative", "stable_throughout", "unstable_throughout", "unstable_in_range")


@dataclass(frozen=True, kw_only=True)
class FlutterReference:
    member: str = spec("", meaning="sweep member this applies to, 'param=value' (empty for an unswept case)")
    kind: str = spec(meaning="absolute speed, speed relative to another member, or a categorical result",
                     choices=REFERENCE_KINDS)
    speed_kt: float | None = spec(None, unit="kt", meaning="flutter speed (kind = absolute)", gt=0.0,
            why='an airspeed is positive')
    delta_speed_kt: float | None = spec(None, unit="kt",
                                        meaning="flutter speed minus that of relative_to (kind = relative)")
    relative_to: str = spec("", meaning="member the relative value is measured from")
    approximate: bool = spec(False, meaning="the paper says 'about'")
    peak_damping_ratio: float | None = spec(None, meaning="peak damping of the followed mode the paper reports", ge=0.0,
            why='the paper reports damping of stable modes (>= 0)')
    source: str = spec(meaning="where in the paper")


@dataclass(frozen=True, kw_only=True)
class Reference:
    followed_mode: str = spec(meaning="the mode the paper follows for this case (a mode label)",
                              choices=("pylon_pitch", "wing_beam", "lag_regressive"))
    flutter: tuple[FlutterReference, ...] = spec((), meaning="flutter results the paper reports")


# --- the whole case ------------------------------------------------------------------


@dataclass(frozen=True, kw_only=True)
class Model:
    """The physical model: everything that changes a result, and nothing else."""

    operating: Operating
    rotor: Rotor
    aero: Aerodynamics
    airframe: Airframe


SECTIONS = {"operating": Operating, "rotor": Rotor, "aero": Aerodynamics, "airframe": Airframe}


# --- bounds one field sets on another ---------------------------------------------------


def hover_tip_speed_ft_per_s(model: Model) -> float:
    """Omega R, the blade tip's speed from rotation alone."""
    from .constants import IN_PER_FT

    return model.operating.rotor_speed_rpm * 2.0 * math.pi / 60.0 * model.rotor.radius_in / IN_PER_FT


def helical_tip_mach_1_kt(model: Model) -> float:
    """The airspeed V at which the helical tip speed reaches the speed of sound: V^2 + (Omega R)^2 = a^2."""
    from .constants import FT_PER_S_PER_KT

    a = model.operating.speed_of_sound_ft_per_s
    return math.sqrt(max(a * a - hover_tip_speed_ft_per_s(model) ** 2, 0.0)) / FT_PER_S_PER_KT


def hover_tip_mach_1_rpm(model: Model) -> float:
    """The rotor speed at which Omega R reaches the speed of sound."""
    from .constants import IN_PER_FT

    return model.operating.speed_of_sound_ft_per_s / (model.rotor.radius_in / IN_PER_FT) * 60.0 / (2.0 * math.pi)


@dataclass(frozen=True, kw_only=True)
class CrossFieldBound:
    """A bound that other fields of the model set on one field, with its reason.

    ``values(model)`` gives the bounded numbers (several for a list such as the airspeeds), ``limit(model)`` the
    bound, ``relation`` how a valid value stands to it ('<', '>' or '<= |x| <'), ``expected`` the bound in words
    and ``why`` its reason; ``applies(model)`` says whether the bound is in force (e.g. only with air loads).
    """

    key: str
    relation: str
    values: Callable[[Model], tuple[float, ...]]
    limit: Callable[[Model], float]
    expected: str
    why: str
    unit: str = "in"
    applies: Callable[[Model], bool] = lambda model: True

    def broken_by(self, value: float, limit: float) -> bool:
        if self.relation == "<":
            return not value < limit
        if self.relation == ">":
            return not value > limit
        if self.relation == "|x| <":
            return not abs(value) < limit
        raise ValueError(f"unknown relation {self.relation!r}")


def _air_loads(model: Model) -> bool:
    return model.aero.loads != "none"


def _dual(model: Model) -> bool:
    return model.rotor.load_path == "dual"


def _single(model: Model) -> bool:
    return model.rotor.load_path == "single"


_INSIDE_BLADE = "a station on the blade lies between the hub center and the tip"

CROSS_FIELD_BOUNDS: tuple[CrossFieldBound, ...] = (
    CrossFieldBound(
        key="operating.rotor_speed_rpm", relation="<", values=lambda m: (m.operating.rotor_speed_rpm,),
        limit=hover_tip_mach_1_rpm, expected="the rotor speed of hover tip Mach 1, a / R", unit="rpm",
        why="a tiltrotor's tip is subsonic in hover (Table 1: tip Mach 0.28); Omega R = a leaves no airspeed below "
            "helical tip Mach 1, and past it centrifugal loads are far outside the model's structure"),
    CrossFieldBound(
        key="operating.speeds_kt", relation=">", values=lambda m: m.operating.speeds_kt, limit=lambda m: 0.0,
        expected="0 kt with air loads", unit="kt",
        why="airplane-mode axial flight: the zero-torque (windmill) trim needs flow through the disk, and uniform "
            "momentum inflow is singular at zero airspeed; only a vacuum set-up (aero.loads = none) may give 0",
        applies=_air_loads),
    CrossFieldBound(
        key="operating.speeds_kt", relation="<", values=lambda m: m.operating.speeds_kt, limit=helical_tip_mach_1_kt,
        expected="the airspeed of helical tip Mach 1, sqrt(a^2 - (Omega R)^2)", unit="kt",
        why="the lifting line and the airfoil tables describe subsonic sections: at V^2 + (Omega R)^2 = a^2 the "
            "tip is sonic",
        applies=_air_loads),
    CrossFieldBound(
        key="rotor.pitch_link.horn_station_in", relation="<", values=lambda m: (m.rotor.pitch_link.horn_station_in,),
        limit=lambda m: m.rotor.radius_in, expected="rotor.radius_in", why=_INSIDE_BLADE),
    CrossFieldBound(
        key="rotor.pitch_link.horn_spanwise_in", relation="<",
        values=lambda m: (m.rotor.pitch_link.horn_spanwise_in,), limit=lambda m: m.rotor.radius_in,
        expected="rotor.radius_in", why=_INSIDE_BLADE),
    CrossFieldBound(
        key="rotor.single_load_path.pitch_bearing_station_in", relation="<",
        values=lambda m: (m.rotor.single_load_path.pitch_bearing_station_in,), limit=lambda m: m.rotor.radius_in,
        expected="rotor.radius_in", why=_INSIDE_BLADE, applies=_single),
    CrossFieldBound(
        key="rotor.dual_load_path.outer_bearing.station_in", relation="<",
        values=lambda m: (m.rotor.dual_load_path.outer_bearing.station_in,), limit=lambda m: m.rotor.radius_in,
        expected="rotor.radius_in", why=_INSIDE_BLADE, applies=_dual),
    CrossFieldBound(
        key="rotor.dual_load_path.inner_bearing.station_in", relation="<",
        values=lambda m: (m.rotor.dual_load_path.inner_bearing.station_in,),
        limit=lambda m: m.rotor.dual_load_path.outer_bearing.station_in,
        expected="rotor.dual_load_path.outer_bearing.station_in",
        why="the cuff runs from the inner to the outer bearing (Table 2: 2.5 and 7.5 in): the inner one is inboard",
        applies=_dual),
    CrossFieldBound(
        key="rotor.undersling_in", relation="|x| <", values=lambda m: (m.rotor.undersling_in,),
        limit=lambda m: m.rotor.radius_in, expected="rotor.radius_in",
        why="undersling is a hub dimension (Fig. 11 sweeps +/-4 % R); an offset of a radius or more is not a hub"),
)
"""Every bound between fields; the loader checks each on every sub-case and quotes its reason when it fails."""
