"""The closed forms both solvers' massless-feathering set-ups are tested against (assumption A-INERTIA,
alternative off_on_rigid_blades): a rigid single-load-path rotor in vacuum whose section inertias are zero, so its
mass points sit on the pitch axis and the feathering has no inertia.

The feathering then follows the tilt statically. At zero collective (links and bearing unstrained, A-SPRINGS) the
horn point sits at (a, -b, 0) in the blade frame, a = R_h sin|delta3| spanwise and b = R_h cos delta3 toward the
trailing edge (R_h: the circle through the baseline horn point, docs/design.md "Pitch link and delta3"), the link
parallel to the shaft. Feathering theta, a hub tilt alpha about the blade's span and a flap beta stretch the link
by b (theta + alpha) - a beta (sign aside), so a blade stores
    1/2 k_L b^2 (theta + alpha - (a / b) beta)^2 + 1/2 k_f theta^2,
least at theta = -k_L b^2 u / (k_L b^2 + k_f), u = alpha - (a / b) beta, where it is 1/2 k_s u^2 with
k_s = k_L b^2 k_f / (k_L b^2 + k_f). For N >= 3 blades sum_k u_k^2 = N / 2 (1 + tan^2 delta3) |g|^2 for the
gimbal tilt g (alpha and beta are its components along and across each span): an isotropic gimbal spring
    K_link = N / 2 k_L R_h^2 k_f / (k_L b^2 + k_f).
The propeller moment (-Omega^2 (I_chord - I_flap) sin theta cos theta) and every other inertial feathering term
vanish with the inertias, so the rotor is the point-mass disk (polar inertia twice the diametral one exactly) on
gimbal springs K_G + K_link."""

from __future__ import annotations

import math

import numpy as np

from cases.constants import GRAVITY_IN_PER_S2


def without_section_inertias(rotor_changes: dict | None = None) -> dict:
    """The rotor fields of the alternative (both section inertias zero), with any further changes."""
    return dict(section_flap_inertia_lb_s2=0.0, section_chord_inertia_lb_s2=0.0, **(rotor_changes or {}))


def link_gimbal_stiffness(rotor) -> float:
    """K_link (in-lb/rad): the gimbal spring the statically following feathering of all blades adds."""
    link = rotor.pitch_link
    k_l, k_f = link.stiffness_lb_per_in, rotor.single_load_path.feathering_stiffness_in_lb_per_rad
    r_h = math.hypot(link.horn_spanwise_in, link.horn_chordwise_in)
    b = r_h * math.cos(math.radians(link.delta3_deg))
    return rotor.blade_count / 2 * k_l * r_h**2 * k_f / (k_l * b**2 + k_f)


def diametral_inertia(rotor) -> float:
    """I_G = N / 2 I_b, I_b = m R^3 / 3 of the line mass from the hub centre to the tip."""
    return rotor.blade_count / 2 * rotor.weight_per_length_lb_per_in / GRAVITY_IN_PER_S2 * rotor.radius_in**3 / 3


def omega(subcase) -> float:
    return subcase.model.operating.rotor_speed_rpm * 2 * math.pi / 60


def gimbal_frequencies_hz(subcase) -> np.ndarray:
    """Shaft held: (nu - 1) and (nu + 1) per rev, nu^2 = 1 + (K_G + K_link) / (I_G Omega^2)."""
    rotor, om = subcase.model.rotor, omega(subcase)
    nu = math.sqrt(1 + (rotor.gimbal_spring_in_lb_per_rad + link_gimbal_stiffness(rotor))
                   / (diametral_inertia(rotor) * om**2))
    return np.array([nu - 1, nu + 1]) * om / (2 * math.pi)


def pylon_root(subcase) -> complex:
    """Rigid pylon, rotor damping off: the pylon root of the 3-dof model of the pylon pitch theta and the disk's
    absolute tilt tau = (tau_1, tau_2) (tau_2 about the pylon's pitch axis), the gimbal springs acting on the
    tilt relative to the shaft, g = tau - (0, theta). Pylon: I_p theta'' + C theta' + K theta = K_g (tau_2 -
    theta) with I_p the rotor mass at the hub on the mast plus the mast; disk: I_G tau'' + 2 I_G Omega J tau' =
    -K_g g (J the quarter turn; the sense of rotation does not change the roots)."""
    rotor, pylon, om = subcase.model.rotor, subcase.model.airframe.rigid_pylon, omega(subcase)
    k_g = rotor.gimbal_spring_in_lb_per_rad + link_gimbal_stiffness(rotor)
    i_g = diametral_inertia(rotor)
    rotor_mass = rotor.weight_per_length_lb_per_in * rotor.radius_in * rotor.blade_count / GRAVITY_IN_PER_S2
    mast_mass = pylon.mast_weight_per_length_lb_per_in * pylon.mast_length_in / GRAVITY_IN_PER_S2
    i_p = (rotor_mass + mast_mass / 3) * pylon.mast_length_in**2
    relative = np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 1.0]])        # g = relative @ [theta, tau_1, tau_2]
    mass = np.diag([i_p, i_g, i_g])
    damping = np.zeros((3, 3))
    damping[0, 0] = pylon.pitch_damper_in_lb_s_per_rad
    damping[1:, 1:] = 2 * i_g * om * np.array([[0.0, 1.0], [-1.0, 0.0]])
    stiffness = k_g * relative.T @ relative
    stiffness[0, 0] += pylon.pitch_spring_in_lb_per_rad
    system = np.block([[np.zeros((3, 3)), np.eye(3)],
                       [-np.linalg.solve(mass, stiffness), -np.linalg.solve(mass, damping)]])
    lam, vec = np.linalg.eig(system)
    j = int(np.argmax(np.abs(vec[0]) / np.linalg.norm(vec[:3], axis=0) * (lam.imag > 0)))
    return complex(lam[j])
