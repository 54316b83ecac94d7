"""Finite-rotation maps: exactness and complex-step differentiability."""

import numpy as np

from solver_fem.fe.rotations import exp_and_right_jacobian, exp_map, log_map, right_jacobian, skew

RNG = np.random.default_rng(7)


def test_exp_is_a_rotation_and_log_inverts_it():
    # Angles from 1e-9 rad (series branch) to 3 rad (near pi but below it).
    angles = np.r_[1e-9, 1e-4, 0.3, 1.5, 3.0]
    axes = RNG.standard_normal((angles.size, 3))
    phi = axes / np.linalg.norm(axes, axis=1, keepdims=True) * angles[:, None]
    rotation = exp_map(phi)
    # Tolerance 1e-14: a few ulps of O(1) entries.
    np.testing.assert_allclose(rotation @ np.swapaxes(rotation, 1, 2), np.broadcast_to(np.eye(3), rotation.shape),
                               atol=1e-14)
    np.testing.assert_allclose(np.linalg.det(rotation), 1.0, atol=1e-14)
    # 3 rad is 0.14 rad from pi, where log loses ~1/sin(theta/2)... still
    # within 1e-12 of the angle.
    np.testing.assert_allclose(log_map(rotation), phi, rtol=1e-12, atol=1e-20)


def test_exp_matches_rodrigues_about_a_coordinate_axis():
    angle = 0.7
    expected = np.array([[np.cos(angle), -np.sin(angle), 0.0], [np.sin(angle), np.cos(angle), 0.0], [0.0, 0.0, 1.0]])
    np.testing.assert_allclose(exp_map(np.array([0.0, 0.0, angle])), expected, atol=1e-15)


def test_right_jacobian_by_complex_step():
    # exp(psi + i h d) = exp(psi) exp(i h J_r d): complex step of exp gives
    # exp(psi) skew(J_r d) exactly, so the match is to rounding (1e-13).
    psi = np.array([0.4, -0.9, 0.3])
    h = 1e-30
    for direction in np.eye(3):
        derivative = exp_map(psi + 1j * h * direction).imag / h
        expected = exp_map(psi) @ skew(right_jacobian(psi) @ direction)
        np.testing.assert_allclose(derivative, expected, atol=1e-13)


def test_complex_step_through_log_is_exact_at_zero_rotation():
    # d log(exp(i h d)) / dh = d at the identity: the series branch must be
    # complex-analytic (no abs), which this checks to rounding.
    h = 1e-30
    direction = np.array([0.3, -0.2, 0.9])
    np.testing.assert_allclose(log_map(exp_map(1j * h * direction)).imag / h, direction, atol=1e-15)


def test_shared_exp_and_right_jacobian_match_the_separate_maps():
    psi = RNG.standard_normal((5, 3)) * np.array([[1e-5], [1e-2], [0.3], [1.0], [2.5]])
    turn, jacobian = exp_and_right_jacobian(psi)
    np.testing.assert_allclose(turn, exp_map(psi), atol=1e-15)
    np.testing.assert_allclose(jacobian, right_jacobian(psi), atol=1e-15)
