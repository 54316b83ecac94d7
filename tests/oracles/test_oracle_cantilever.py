"""The oracle on uniform cantilevers against exact and published frequencies."""

import numpy as np
import pytest
import scipy.optimize
from rotating_blade_oracle import RotatingCantilever, rotating_cantilever_modes

# Unit length, mass per length, EI and GJ: frequencies and rotor speed are
# already nondimensional (omega sqrt(m L^4 / EI), lambda = Omega sqrt(m L^4 / EI)).
UNIT_BEAM = RotatingCantilever(
    tip_radius=1.0, mass_per_length=1.0, flap_stiffness=1.0, chord_stiffness=1.0, torsion_stiffness=1.0
)

# Uniform cantilever roots beta_n L of 1 + cos(bL) cosh(bL) = 0 as published
# (7 digits; verification data of the project, any vibration text).
PUBLISHED_ROOTS = (1.875104, 4.694091, 7.854757)

# The Ritz solution at the default degree 24 is converged to ~1e-12 (measured
# against degree 40); 1e-10 leaves room for rounding in the eigen-solution.
CONVERGED = 1e-10


def _exact_cantilever_roots(count):
    def frequency_equation(b):
        return 1.0 + np.cos(b) * np.cosh(b)

    # The n-th root lies within 1 of (n + 1/2) pi.
    brackets = [((n + 0.5) * np.pi - 1.0, (n + 0.5) * np.pi + 1.0) for n in range(count)]
    return np.array([scipy.optimize.brentq(frequency_equation, a, b, xtol=1e-15) for a, b in brackets])


def _omega(modes, family):
    """Angular frequencies of one family (rad per time unit), lowest first."""
    return 2.0 * np.pi * modes.frequencies_hz[np.array(modes.families) == family]


def test_exact_roots_match_the_published_ones():
    # Seven published digits: half a unit of the sixth decimal.
    np.testing.assert_allclose(_exact_cantilever_roots(3), PUBLISHED_ROOTS, atol=5e-7)


def test_nonrotating_bending_roots_flap_and_lag():
    # No section inertia (Euler-Bernoulli without rotary inertia); different
    # flap and chord stiffness so each family has its own roots.
    beam = RotatingCantilever(
        tip_radius=1.3, mass_per_length=0.7, flap_stiffness=2.0, chord_stiffness=9.0, torsion_stiffness=1.0
    )
    modes = rotating_cantilever_modes(beam, 0.0, n_modes=8)
    roots = _exact_cantilever_roots(3)
    for family, stiffness in (("flap", 2.0), ("lag", 9.0)):
        expected = roots**2 * np.sqrt(stiffness / (0.7 * 1.3**4))
        computed = _omega(modes, family)[:3]
        np.testing.assert_allclose(computed, expected, rtol=CONVERGED, err_msg=f"{family}: {computed} vs {expected}")


def test_nonrotating_torsion_roots():
    # omega_n = (2n - 1) (pi / 2) sqrt(GJ / (I_p L^2)), I_p = I_f + I_c; the
    # section inertias also give the bending modes rotary inertia, which does
    # not couple into torsion (section centre of mass on the axis).
    beam = RotatingCantilever(
        tip_radius=1.5, mass_per_length=1.0, flap_stiffness=1.0, chord_stiffness=1.0, torsion_stiffness=0.02,
        flap_section_inertia=0.3e-3, chord_section_inertia=0.7e-3,
    )
    modes = rotating_cantilever_modes(beam, 0.0, n_modes=12)
    n = np.arange(1, 4)
    expected = (2 * n - 1) * np.pi / 2 * np.sqrt(0.02 / (1.0e-3 * 1.5**2))
    computed = _omega(modes, "torsion")[:3]
    np.testing.assert_allclose(computed, expected, rtol=CONVERGED, err_msg=f"{computed} vs {expected}")


@pytest.mark.parametrize("pitch_rad", [0.0, 0.3])
def test_torsion_propeller_moment(pitch_rad):
    # Uniform section at constant angle alpha, torsion alone (uncoupled from
    # bending): GJ phi'' + (omega^2 I_p - Omega^2 (I_c - I_f) cos 2 alpha) phi = 0,
    # clamped-free, so exactly
    #   omega_n^2 = ((2n - 1) pi / (2 L))^2 GJ / I_p + Omega^2 (I_c - I_f) cos(2 alpha) / I_p,
    # at zero pitch omega^2 = (GJ part) + Omega^2 (I_c - I_f) / (I_c + I_f).
    i_f, i_c, gj, length, speed = 0.2e-3, 1.8e-3, 0.05, 1.0, 3.0
    beam = RotatingCantilever(
        tip_radius=length, mass_per_length=1.0, flap_stiffness=1.0, chord_stiffness=1.0, torsion_stiffness=gj,
        flap_section_inertia=i_f, chord_section_inertia=i_c, root_pitch_rad=pitch_rad,
    )
    modes = rotating_cantilever_modes(beam, speed, n_modes=12)
    n = np.arange(1, 4)
    i_p = i_f + i_c
    elastic = ((2 * n - 1) * np.pi / (2 * length)) ** 2 * gj / i_p
    expected = np.sqrt(elastic + speed**2 * (i_c - i_f) * np.cos(2 * pitch_rad) / i_p)
    computed = _omega(modes, "torsion")[:3]
    np.testing.assert_allclose(computed, expected, rtol=CONVERGED, err_msg=f"{computed} vs {expected}")


# Wright, Smith, Thresher and Wang (1982), "Vibration modes of centrifugally
# stiffened beams", J. Applied Mechanics 49; tabulated again in Bir (2009),
# AIAA 2009-1035, Table 3a: omega sqrt(m L^4 / EI) of flap modes 1-3 against
# lambda = Omega sqrt(m L^4 / EI), uniform beam, no hub offset.
WRIGHT_1982 = {
    0: (3.516, 22.035, 61.697), 1: (3.682, 22.181, 61.842), 2: (4.137, 22.615, 62.273),
    3: (4.797, 23.320, 62.985), 4: (5.585, 24.273, 63.967), 5: (6.450, 25.446, 65.205),
    6: (7.360, 26.809, 66.684), 7: (8.300, 28.334, 68.386), 8: (9.257, 29.995, 70.293),
    9: (10.226, 31.771, 72.387), 10: (11.202, 33.640, 74.649), 11: (12.184, 35.589, 77.064),
    12: (13.170, 37.603, 79.615),
}


def _half_unit_of_fourth_significant_digit(value):
    # The table is good to four significant digits: its third decimals are not
    # all correctly rounded (lambda = 0, mode 2 is printed 22.035 where the
    # exact 4.694091^2 = 22.03449; lambda = 12, mode 3: 79.615 against 79.6145).
    return 0.5 * 10.0 ** (np.floor(np.log10(value)) - 3)


def test_rotating_flap_matches_wright_1982():
    beam = UNIT_BEAM
    worst = 0.0
    for speed, published in WRIGHT_1982.items():
        computed = _omega(rotating_cantilever_modes(beam, float(speed), n_modes=8), "flap")[:3]
        error = np.abs(computed - published)
        worst = max(worst, error.max())
        tolerance = np.array([_half_unit_of_fourth_significant_digit(p) for p in published])
        assert np.all(error <= tolerance), f"lambda {speed}: oracle {computed}, Wright {published}"
    # And close to three decimals everywhere (measured worst 5.2e-4).
    assert worst < 6e-4, f"largest difference from the table: {worst:.2e}"


@pytest.mark.parametrize("speed", [2.0, 6.0, 12.0])
def test_lag_is_flap_less_speed_squared(speed):
    # Isotropic, untwisted, no section inertia: the lag energy differs from the
    # flap energy only by -Omega^2 int m v^2 / 2, Omega^2 times the lag kinetic
    # energy form, so omega_lag,n^2 = omega_flap,n^2 - Omega^2 exactly, mode by
    # mode; both come from one eigen-solution, so only rounding separates them.
    beam = UNIT_BEAM
    modes = rotating_cantilever_modes(beam, speed, n_modes=8)
    flap, lag = _omega(modes, "flap")[:4], _omega(modes, "lag")[:4]
    np.testing.assert_allclose(lag**2, flap**2 - speed**2, rtol=CONVERGED, err_msg=f"flap {flap}, lag {lag}")


def test_constant_pitch_turns_the_principal_axes_without_changing_nonrotating_frequencies():
    # Without rotation a constant section angle only turns the beam about its
    # axis (stiffness and section inertia turn together): same spectrum.
    common = dict(tip_radius=1.0, mass_per_length=1.0, flap_stiffness=1.0, chord_stiffness=4.0, torsion_stiffness=0.1,
                  flap_section_inertia=1e-4, chord_section_inertia=1e-3)
    flat = rotating_cantilever_modes(RotatingCantilever(**common), 0.0, n_modes=10)
    pitched = rotating_cantilever_modes(RotatingCantilever(root_pitch_rad=0.7, **common), 0.0, n_modes=10)
    np.testing.assert_allclose(pitched.frequencies_hz, flat.frequencies_hz, rtol=CONVERGED)
    assert pitched.families == flat.families


def test_hub_offset_stiffens_flap_by_the_extra_tension():
    # With hub offset e the tension m Omega^2 (R^2 - x^2) / 2 is larger than for
    # a beam of the same length from the axis; the non-rotating limit is the
    # cantilever of length R - e. Check that limit exactly and the ordering.
    common = dict(mass_per_length=1.0, flap_stiffness=1.0, chord_stiffness=1.0, torsion_stiffness=1.0)
    offset = RotatingCantilever(tip_radius=1.25, root_radius=0.25, **common)
    still = _omega(rotating_cantilever_modes(offset, 0.0, n_modes=6), "flap")[:3]
    np.testing.assert_allclose(still, _exact_cantilever_roots(3) ** 2, rtol=CONVERGED)
    spinning = _omega(rotating_cantilever_modes(offset, 6.0, n_modes=6), "flap")[:3]
    no_offset = _omega(rotating_cantilever_modes(UNIT_BEAM, 6.0, n_modes=6), "flap")[:3]
    assert np.all(spinning > no_offset), f"offset {spinning} vs none {no_offset}"
