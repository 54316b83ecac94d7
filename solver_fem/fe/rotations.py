"""Finite rotations on SO(3): exponential and logarithm maps and the right Jacobian.

Every function is vectorized over leading axes and complex-analytic, so that
complex-step differentiation through it is exact: the trigonometric factors
are written as even functions of the rotation angle, i.e. functions of
theta^2 = phi . phi (no absolute value, no norm), with Taylor series below a
small threshold where the closed forms lose precision.
"""

import numpy as np

# Below this |theta^2| the closed forms cancel badly; the 3-term series are
# accurate to ~theta^6 / 5040 < 1e-20 there.
_SERIES_BELOW_THETA_SQUARED = 1e-6


def cross(a, b):
    """Cross product over the last axis (broadcasting; lighter than numpy.cross)."""
    a1, a2, a3 = a[..., 0], a[..., 1], a[..., 2]
    b1, b2, b3 = b[..., 0], b[..., 1], b[..., 2]
    first = a2 * b3 - a3 * b2
    out = np.empty(first.shape + (3,), dtype=first.dtype)
    out[..., 0] = first
    out[..., 1] = a3 * b1 - a1 * b3
    out[..., 2] = a1 * b2 - a2 * b1
    return out


def skew(vector):
    """Cross-product matrix: skew(a) @ b == cross(a, b), shape (..., 3, 3)."""
    vector = np.asarray(vector)
    out = np.zeros(vector.shape[:-1] + (3, 3), dtype=vector.dtype)
    out[..., 0, 1] = -vector[..., 2]
    out[..., 0, 2] = vector[..., 1]
    out[..., 1, 0] = vector[..., 2]
    out[..., 1, 2] = -vector[..., 0]
    out[..., 2, 0] = -vector[..., 1]
    out[..., 2, 1] = vector[..., 0]
    return out


def _where_small(small, series, closed):
    """numpy.where(small, series(), closed()), evaluating only a branch some element takes: each is a dozen
    ufunc calls on small arrays, whose call overhead, not arithmetic, is their cost (same values either way)."""
    if small.all():
        return series()
    if not small.any():
        return closed()
    return np.where(small, series(), closed())


def _even_factors(theta_squared):
    """sin(t)/t, (1-cos t)/t^2, (t - sin t)/t^3 as functions of t^2."""
    small = np.abs(theta_squared) < _SERIES_BELOW_THETA_SQUARED
    safe = np.where(small, 1.0, theta_squared)
    # sqrt of a complex number picks one branch; all three factors are even in
    # theta, so the branch does not matter.
    theta = np.sqrt(safe)
    sin = np.sin(theta)
    t2 = theta_squared
    sinc = _where_small(small, lambda: 1.0 - t2 / 6.0 + t2 * t2 / 120.0, lambda: sin / theta)
    cosc = _where_small(small, lambda: 0.5 - t2 / 24.0 + t2 * t2 / 720.0, lambda: (1.0 - np.cos(theta)) / safe)
    sinc3 = _where_small(small, lambda: 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0,
                         lambda: (theta - sin) / (safe * theta))
    return sinc, cosc, sinc3


def exp_map(rotation_vector):
    """Rotation matrix exp(skew(phi)) (Rodrigues), shape (..., 3, 3)."""
    phi_hat = skew(rotation_vector)
    theta_squared = np.sum(rotation_vector * rotation_vector, axis=-1)
    sinc, cosc, _ = _even_factors(theta_squared)
    eye = np.broadcast_to(np.eye(3), phi_hat.shape)
    return eye + sinc[..., None, None] * phi_hat + cosc[..., None, None] * (phi_hat @ phi_hat)


def log_map(rotation):
    """Rotation vector phi with exp_map(phi) == rotation, for angles below pi.

    Goes through the unit quaternion (w, v): phi = 2 atan(|v|/w) v/|v|, which
    is accurate near zero angle. Valid for w > 0 (angle < pi); used for
    relative rotations inside one element or across one joint, which stay far
    below pi.
    """
    trace = rotation[..., 0, 0] + rotation[..., 1, 1] + rotation[..., 2, 2]
    w = 0.5 * np.sqrt(1.0 + trace)
    axial = np.empty(rotation.shape[:-1], dtype=rotation.dtype)
    axial[..., 0] = rotation[..., 2, 1] - rotation[..., 1, 2]
    axial[..., 1] = rotation[..., 0, 2] - rotation[..., 2, 0]
    axial[..., 2] = rotation[..., 1, 0] - rotation[..., 0, 1]
    v = axial / (4.0 * w[..., None])
    s_squared = np.sum(v * v, axis=-1)
    ratio_squared = s_squared / (w * w)
    small = np.abs(ratio_squared) < _SERIES_BELOW_THETA_SQUARED
    safe = np.where(small, 1.0, ratio_squared)
    root = np.sqrt(safe)
    # 2 atan(s/w) / s, even in s.
    factor = _where_small(
        small,
        lambda: (2.0 / w) * (1.0 - ratio_squared / 3.0 + ratio_squared * ratio_squared / 5.0),
        lambda: 2.0 * np.arctan(root) / (root * w),
    )
    return factor[..., None] * v


def right_jacobian(rotation_vector):
    """J_r(psi): exp(psi + d) = exp(psi) exp(J_r(psi) d) to first order in d.

    Also gives the material curvature of an interpolated rotation field:
    Lambda = R exp(psi(s)) has Lambda^T Lambda' = skew(J_r(psi) psi').
    """
    psi_hat = skew(rotation_vector)
    theta_squared = np.sum(rotation_vector * rotation_vector, axis=-1)
    _, cosc, sinc3 = _even_factors(theta_squared)
    eye = np.broadcast_to(np.eye(3), psi_hat.shape)
    return eye - cosc[..., None, None] * psi_hat + sinc3[..., None, None] * (psi_hat @ psi_hat)


def exp_and_right_jacobian(rotation_vector):
    """(exp_map(psi), right_jacobian(psi)) sharing one evaluation of the trigonometric factors."""
    psi_hat = skew(rotation_vector)
    psi_hat_squared = psi_hat @ psi_hat
    theta_squared = np.sum(rotation_vector * rotation_vector, axis=-1)
    sinc, cosc, sinc3 = _even_factors(theta_squared)
    eye = np.broadcast_to(np.eye(3), psi_hat.shape)
    cosc, sinc3, sinc = cosc[..., None, None], sinc3[..., None, None], sinc[..., None, None]
    return eye + sinc * psi_hat + cosc * psi_hat_squared, eye - cosc * psi_hat + sinc3 * psi_hat_squared


# The derivative factors below cancel to O(theta^4) relative to their terms; under theta^2 = 1e-2 their
# 4-term series are exact to ~1e-17 relative (the next term is (theta^2)^4 times ~1e-8), and above it the
# closed forms lose at most eps / theta^4 ~ 2e-12.
_DERIVATIVE_SERIES_BELOW_THETA_SQUARED = 1e-2


def jacobian_derivative_factors(theta_squared):
    """(dc1/dt, dc2/dt, c3) with t = theta^2, c1 = (1 - cos t)/t^2 and c2 = (t - sin t)/t^3 the factors of
    J_r = I - c1 skew(psi) + c2 skew(psi)^2, and c3 = (1 - (theta/2) cot(theta/2)) / theta^2 the factor of the
    inverse left Jacobian J_l^-1 = I - skew(psi)/2 + c3 skew(psi)^2. Even in theta: complex-analytic."""
    t = theta_squared
    small = np.abs(t) < _DERIVATIVE_SERIES_BELOW_THETA_SQUARED
    safe = np.where(small, 1.0, t)
    theta = np.sqrt(safe)
    sin, cos = np.sin(theta), np.cos(theta)
    dc1 = _where_small(small, lambda: -1.0 / 24.0 + t / 360.0 - t * t / 13440.0 + t**3 / 907200.0,
                       lambda: (theta * sin - 2.0 * (1.0 - cos)) / (2.0 * safe * safe))
    dc2 = _where_small(small, lambda: -1.0 / 120.0 + t / 2520.0 - t * t / 120960.0 + t**3 / 9979200.0,
                       lambda: ((1.0 - cos) * theta - 3.0 * (theta - sin)) / (2.0 * safe * safe * theta))
    c3 = _where_small(small, lambda: 1.0 / 12.0 + t / 720.0 + t * t / 30240.0 + t**3 / 1209600.0,
                      lambda: 1.0 / safe - (1.0 + cos) / (2.0 * theta * sin))
    return dc1, dc2, c3


def inverse_left_jacobian_factor(theta_squared):
    """c3 of jacobian_derivative_factors alone: J_l^-1 = I - skew(psi)/2 + c3 skew(psi)^2."""
    t = theta_squared
    small = np.abs(t) < _DERIVATIVE_SERIES_BELOW_THETA_SQUARED
    safe = np.where(small, 1.0, t)
    theta = np.sqrt(safe)
    return _where_small(small, lambda: 1.0 / 12.0 + t / 720.0 + t * t / 30240.0 + t**3 / 1209600.0,
                        lambda: 1.0 / safe - (1.0 + np.cos(theta)) / (2.0 * theta * np.sin(theta)))


def rotation_about_axis(axis, angle_rad):
    """Rotation by angle_rad about a (not necessarily unit) axis."""
    axis = np.asarray(axis, dtype=float)
    unit = axis / np.linalg.norm(axis, axis=-1, keepdims=True)
    return exp_map(unit * np.asarray(angle_rad, dtype=float)[..., None])
