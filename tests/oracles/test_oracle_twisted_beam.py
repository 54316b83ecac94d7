"""Twisted, anisotropic rotating beam: the Ritz solution converges and agrees with shooting on the strong form."""

import numpy as np
import pytest
from rotating_blade_oracle import RotatingCantilever, cantilever_model, rotating_cantilever_modes, solve_modes
from strong_form_shooting import bending_determinant, refine_root, torsion_tip_torque

# Every coupling on at once: chord stiffness 5x flap, 40 deg root pitch,
# -45 deg twist over the span, rotary inertia with I_c = 20 I_f, hub offset
# 0.1 L, lambda = 4.
BEAM = RotatingCantilever(
    tip_radius=1.1, mass_per_length=1.0, flap_stiffness=1.0, chord_stiffness=5.0, torsion_stiffness=0.5,
    flap_section_inertia=2e-4, chord_section_inertia=4e-3, root_radius=0.1,
    root_pitch_rad=np.radians(40.0), twist_rate_rad_per_length=np.radians(-45.0),
)
SPEED = 4.0
# Both solutions are converged far below this (Ritz: degree 16 and 24 agree to
# 1e-11, measured; shooting: the integration is held to rtol 1e-12 and the
# roots agree to 1e-13, measured); 1e-9 leaves margin for either.
AGREEMENT = 1e-9


def _omega(modes):
    return 2.0 * np.pi * modes.frequencies_hz


def test_ritz_converges_with_degree():
    coarse = _omega(rotating_cantilever_modes(BEAM, SPEED, n_modes=10, degree=16))
    fine = _omega(rotating_cantilever_modes(BEAM, SPEED, n_modes=10, degree=24))
    change = np.abs(coarse / fine - 1.0)
    assert change.max() < AGREEMENT, f"degree 16 -> 24 changes the lowest 10 frequencies by {change}"


def test_ritz_agrees_with_shooting():
    modes = rotating_cantilever_modes(BEAM, SPEED, n_modes=7)
    coupled = [mode for mode in modes.labels if not mode.startswith("torsion")]
    assert {"flap 1", "lag 1", "flap 2", "lag 2"} <= set(coupled), modes.labels
    report = []
    for omega, family, label in zip(_omega(modes), modes.families, modes.labels):
        if family == "torsion":
            root = refine_root(lambda w: torsion_tip_torque(BEAM, SPEED, w), omega)
        else:
            root = refine_root(lambda w: bending_determinant(BEAM, SPEED, w), omega)
        report.append(f"{label}: Ritz {omega:.12f}, shooting {root:.12f}")
        assert abs(omega / root - 1.0) < AGREEMENT, "\n".join(report)


def test_slope_product_term_is_the_same_in_both():
    # The section term -c Omega^2 S_yz w' v' / 2 depends on how the section
    # rotation is parametrized (module docstring); with c = 0 both solutions
    # must move together, and by far more than their agreement.
    base = _omega(rotating_cantilever_modes(BEAM, SPEED, n_modes=2))[1]
    without = _omega(solve_modes(cantilever_model(BEAM, slope_product_factor=0.0), SPEED, 24, 2))[1]
    root = refine_root(lambda w: bending_determinant(BEAM, SPEED, w, slope_product_factor=0.0), without)
    assert abs(without / base - 1.0) > 100 * AGREEMENT, f"c = 0 moves lag 1 only by {without / base - 1.0:.2e}"
    assert abs(without / root - 1.0) < AGREEMENT, f"c = 0: Ritz {without}, shooting {root}"


@pytest.mark.parametrize("pitch_rad", [0.0, np.radians(30.0)])
def test_isotropic_twisted_beam_without_section_inertia_ignores_the_twist(pitch_rad):
    # With EI_f = EI_c and no section inertia the section angle enters no
    # energy: any twist and pitch give the untwisted spectrum.
    common = dict(tip_radius=1.0, mass_per_length=1.0, flap_stiffness=2.0, chord_stiffness=2.0, torsion_stiffness=1.0)
    straight = rotating_cantilever_modes(RotatingCantilever(**common), SPEED, n_modes=6)
    twisted = rotating_cantilever_modes(
        RotatingCantilever(root_pitch_rad=pitch_rad, twist_rate_rad_per_length=np.radians(-60.0), **common),
        SPEED,
        n_modes=6,
    )
    np.testing.assert_allclose(twisted.frequencies_hz, straight.frequencies_hz, rtol=AGREEMENT)
