"""Model assembly: the rigid gimballed rotor, its pitch link and the airframe, as arrays in one consistent unit set.

Units inside solver_modal: inch, pound (force), second; mass in lb-s^2/in.

Frames. The case's frame is the Table 3 frame (+X aft, +Y outboard, +Z up). The
rotor is analyzed in a *canonical rotor frame* in which it is a standard
counter-clockwise rotor: x_c = +Z, y_c = -s Y, z_c = -X (upstream, the thrust
direction), s = rotor.rotation. Blade k's span axis is (cos psi_k, sin psi_k, 0)
with psi_k measured from +Z in the direction of rotation, for either sign of s.
For s = +1 the map is a reflection; positions and forces map with P, rotation
vectors (pseudovectors) with det(P) P. Reversing the rotation therefore only
mirrors the airframe shapes seen by the rotor (docs/design.md, rotation convention).

Blade frame (rotating with the shaft, not with the gimbal): x along the span,
y toward the leading edge (direction of rotation), z upstream (flap up). Nose-up
pitch rotates y toward z.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from cases import SubCase, UnsupportedFeature
from cases.constants import GRAVITY_IN_PER_S2, SLUG_PER_FT3_TO_LB_S2_PER_IN4, knots_to_in_per_s
from cases.schema import ModalNumerics

from .airfoil import section_model
from .beam import BeamBlade, build_beam_blade
from .blade import Blade
from .elastic_blade import reference_blade
from .panels import panel_edges
from .rigid_blade import build_rigid_blade

SOLVER = "modal"

@dataclass(frozen=True)
class AirframeModel:
    """The airframe in canonical rotor axes: modal coordinates moving the hub."""

    names: tuple[str, ...]
    mass: np.ndarray               # (n, n)
    damping: np.ndarray
    stiffness: np.ndarray
    translation: np.ndarray        # (3, n) hub translation per unit coordinate (linear part)
    rotation: np.ndarray           # (3, n) hub rotation vector the rotor follows per unit coordinate (rotor_turn)
    pivot_offset: np.ndarray       # (3,) hub position relative to the rotation centre (rigid pylon); zero for modes

    @property
    def n_dof(self) -> int:
        return len(self.names)


@dataclass(frozen=True)
class RotorModel:
    blade: Blade                   # the blade model the trim and stability use (rigid, or modal elastic)
    blade_count: int
    radius_in: float
    omega: float                   # rad/s
    gimbal_spring: float
    damping_ratio: float
    rotation: int
    density: float                 # lb-s^2/in^4
    section: object                # the section coefficients (airfoil.LinearSection or TableSection)
    speed_of_sound_in_per_s: float
    inflow: str
    collective_in_vacuum_rad: float    # operating.collective_deg: the commanded collective when nothing trims it
    springs_rest_at_trim: bool = False  # rotor.spring_rest = "trim" (A-SPRINGS): retrim, springs at rest in the first


@dataclass(frozen=True)
class SystemModel:
    rotor: RotorModel
    airframe: AirframeModel
    speeds_in_per_s: tuple[float, ...]
    speeds_kt: tuple[float, ...]
    beam: BeamBlade | None = None  # the elastic blade's beam model in nodal coordinates (None for rigid blades)

    def with_blade(self, blade: Blade) -> SystemModel:
        return dataclasses.replace(self, rotor=dataclasses.replace(self.rotor, blade=blade))


def check_supported(case: SubCase, lock_feathering: bool = False) -> None:
    """Refuse, naming the feature, whatever this solver does not implement."""
    m = case.model
    refuse = []
    if m.rotor.load_path == "dual":
        d = m.rotor.dual_load_path
        if not math.isinf(d.outer_bearing.kx_lb_per_in):
            refuse.append("a dual load path whose outer bearing is not axially rigid")
        for name, b in (("inner", d.inner_bearing), ("outer", d.outer_bearing)):
            vals = [b.ky_lb_per_in, b.kz_lb_per_in, b.ktheta_x_in_lb_per_rad, b.ktheta_y_in_lb_per_rad,
                    b.ktheta_z_in_lb_per_rad] + ([b.kx_lb_per_in] if name == "inner" else [])
            if any(math.isinf(v) for v in vals):
                refuse.append(f"a locked {name}-bearing component other than the outer axial one")
    if math.isinf(m.rotor.pitch_link.stiffness_lb_per_in):
        refuse.append("a rigid pitch link (infinite stiffness)")
    if lock_feathering and (m.rotor.load_path != "single" or m.rotor.blade_model != "rigid"):
        refuse.append("lock_feathering (a verification set-up of the rigid single load path)")
    if (case.numerics.modal.floquet and not lock_feathering and m.rotor.section_flap_inertia_lb_s2 == 0.0
            and m.rotor.section_chord_inertia_lb_s2 == 0.0):
        refuse.append("Floquet exponents with zero section inertias (a massless feathering degree of freedom has "
                      "no state of its own in the monodromy matrix)")
    unread = ModalNumerics().stability_harmonics
    if case.numerics.modal.stability_harmonics != unread:
        refuse.append(f"numerics.modal.stability_harmonics = {case.numerics.modal.stability_harmonics} (not read: "
                      f"the stability analysis linearizes about the constant harmonic; leave it at {unread})")
    if refuse:
        raise UnsupportedFeature("solver_modal", case.id, "; ".join(refuse))


def frame_maps(rotation: int) -> tuple[np.ndarray, np.ndarray]:
    """(P, Q): canonical = P @ Table-3 vector for positions/forces, Q = det(P) P for rotation vectors."""
    s = float(rotation)
    P = np.array([[0.0, 0.0, 1.0], [0.0, -s, 0.0], [-1.0, 0.0, 0.0]])
    return P, np.linalg.det(P) * P


SHAFT_AXIS = np.array([0.0, 0.0, 1.0])
"""The shaft in canonical rotor axes (z_c = -X)."""


def rotor_turn(case: SubCase, hub_rotation: np.ndarray) -> np.ndarray:
    """The part (3, n) of the airframe's hub rotation (3, n, canonical axes) that turns the rotor.

    Rotor speed constant relative to the shaft: all of it, so a roll of the shaft about its own axis adds to the
    spin. Relative to inertial space (assumption A-OMEGA): the drive holds the rotor's azimuth in inertial space,
    so the rotor follows the shaft's tilt but not that roll; the roll coordinate then neither turns the rotor nor
    takes its torque (the drive's reaction is in inertial space)."""
    if case.model.operating.rotor_speed_reference == "shaft":
        return hub_rotation
    return hub_rotation - np.outer(SHAFT_AXIS, SHAFT_AXIS @ hub_rotation)


def build_airframe(case: SubCase, lock_pylon: bool = False) -> AirframeModel:
    af = case.model.airframe
    P, Q = frame_maps(case.model.rotor.rotation)
    if af.model == "fixed" or (af.model == "rigid_pylon" and (lock_pylon or math.isinf(
            af.rigid_pylon.pitch_spring_in_lb_per_rad))):
        return AirframeModel(names=(), mass=np.zeros((0, 0)), damping=np.zeros((0, 0)), stiffness=np.zeros((0, 0)),
                             translation=np.zeros((3, 0)), rotation=np.zeros((3, 0)), pivot_offset=np.zeros(3))
    if af.model == "rigid_pylon":
        p = af.rigid_pylon
        L = p.mast_length_in
        mast = p.mast_weight_per_length_lb_per_in / GRAVITY_IN_PER_S2 * L**3 / 3.0
        # pylon pitch: rotation about +Y (shaft tilts toward +Z) about the pivot 48 in aft (+X) of the hub
        rot = Q @ np.array([0.0, 1.0, 0.0])
        offset = P @ np.array([-L, 0.0, 0.0])     # hub relative to the pivot
        return AirframeModel(names=("pylon_pitch",), mass=np.array([[mast]]),
                             damping=np.array([[p.pitch_damper_in_lb_s_per_rad]]),
                             stiffness=np.array([[p.pitch_spring_in_lb_per_rad]]),
                             translation=np.zeros((3, 1)), rotation=rotor_turn(case, rot[:, None]),
                             pivot_offset=offset)
    md = af.modal
    modes = md.modes
    t = np.array([[mo.x_in, mo.y_in, mo.z_in] for mo in modes]).T
    th = np.array([[mo.theta_x_rad, mo.theta_y_rad, mo.theta_z_rad] for mo in modes]).T
    omega = np.array([2 * math.pi * mo.frequency_hz for mo in modes])
    mass = np.eye(len(modes))
    if md.rotor_mass_accounting == "remove_lumped_mass":
        mass = mass - GRAVITY_IN_PER_S2**-1 * md.lumped_rotor_weight_lb * t.T @ t
    damping = np.diag(2.0 * md.structural_damping_ratio * omega)   # zeta on unit generalized mass (Table 3)
    return AirframeModel(names=tuple(mo.name for mo in modes), mass=mass, damping=damping,
                         stiffness=np.diag(omega**2), translation=P @ t, rotation=rotor_turn(case, Q @ th),
                         pivot_offset=np.zeros(3))


def panel_centres(case: SubCase) -> np.ndarray:
    """Radial stations of the aerodynamic panels' centres (docs/design.md; spacing A-PANELS)."""
    edges = panel_edges(case.model.aero, case.model.rotor.radius_in)
    return 0.5 * (edges[1:] + edges[:-1])


def build_model(case: SubCase, *, lock_feathering: bool = False, lock_pylon: bool = False,
                aero: bool = True, rotor_damping: bool = True) -> SystemModel:
    """The whole model of one sub-case; the keyword options are verification set-ups, not case physics."""
    check_supported(case, lock_feathering)
    m = case.model
    r = m.rotor
    if r.blade_model == "elastic":
        beam = build_beam_blade(case)
        blade = reference_blade(case, beam)
    else:
        beam, blade = None, build_rigid_blade(case, lock_feathering)
    rotor = RotorModel(
        blade=blade, blade_count=r.blade_count, radius_in=r.radius_in,
        omega=m.operating.rotor_speed_rpm * 2 * math.pi / 60.0, gimbal_spring=r.gimbal_spring_in_lb_per_rad,
        damping_ratio=r.structural_damping_ratio if rotor_damping else 0.0, rotation=r.rotation,
        density=(m.operating.density_slug_per_ft3 * SLUG_PER_FT3_TO_LB_S2_PER_IN4)
        if aero and m.aero.loads == "lifting_line" else 0.0,
        section=section_model(case, panel_centres(case)), inflow=m.aero.inflow,
        speed_of_sound_in_per_s=m.operating.speed_of_sound_ft_per_s * 12.0,
        collective_in_vacuum_rad=math.radians(m.operating.collective_deg), springs_rest_at_trim=r.spring_rest == "trim")
    speeds_kt = tuple(float(v) for v in m.operating.speeds_kt)
    return SystemModel(rotor=rotor, airframe=build_airframe(case, lock_pylon),
                       speeds_in_per_s=tuple(knots_to_in_per_s(v) for v in speeds_kt), speeds_kt=speeds_kt, beam=beam)
