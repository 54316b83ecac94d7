"""Pitch-link geometry: horn and swashplate points from delta3, swashplate travel with collective, effective delta3.

docs/design.md "Pitch link and delta3". Everything is written for blade 0 in the
hub frame at zero deflection with three physical directions: the span e_r, the
direction of motion e_t (leading edge at zero pitch) and the shaft axis e_x
(aft, downstream). The chordwise offset of the horn is measured toward the
trailing edge (-e_t). The horn and the swashplate end lie on the circle about
the shaft through the paper's baseline horn point (0.7 in spanwise, 2.6 in
chordwise), at the angle that gives the nominal delta3 at zero collective:

    spanwise  a = -rho sin(delta3),  chordwise  c = rho cos(delta3),
    rho = sqrt(0.7^2 + 2.6^2),       tan(delta3) = -a / c.

Nose-up pitch turns the trailing-edge horn aft (+e_x) by c sin(theta) and
inboard toward the pitch axis by c (1 - cos theta); the swashplate end moves
only along the shaft, and the link keeps its length, so the swashplate axial
position for a commanded collective theta_c is

    x_s(theta_c) = c sin(theta_c) + sqrt(L^2 - c^2 (1 - cos theta_c)^2).

Precone (docs/design.md elastic stage): the horn point is coned with the pitch axis, (e_r, e_t, e_x) become the
blade's coned axes, and the swashplate end still lies directly aft of the horn point along the shaft e_X =
cos(beta_p) e_x - sin(beta_p) e_r at zero collective. Nose-up pitch moves the horn by c (1 - cos theta) e_t +
c sin(theta) e_x, and the length condition |c (1 - cos theta) e_t + c sin(theta) e_x - x_s e_X| = L gives

    x_s(theta_c) = c sin(theta_c) cos(beta_p)
                   + sqrt(L^2 - c^2 (1 - cos theta_c)^2 - c^2 sin^2(theta_c) sin^2(beta_p)),

the swashplate moving along the shaft, not along the coned e_x.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cases.schema import PitchLink


@dataclass(frozen=True)
class PitchLinkGeometry:
    """Horn offsets (in) and link length (in) of one blade's pitch link; stiffness in lb/in."""

    spanwise_in: float
    chordwise_in: float
    length_in: float
    stiffness_lb_per_in: float
    precone_rad: float = 0.0

    @classmethod
    def from_case(cls, link: PitchLink, precone_rad: float = 0.0) -> PitchLinkGeometry:
        radius = math.hypot(link.horn_spanwise_in, link.horn_chordwise_in)
        delta3 = math.radians(link.delta3_deg)
        return cls(spanwise_in=-radius * math.sin(delta3), chordwise_in=radius * math.cos(delta3),
                   length_in=link.swashplate_below_hub_in, stiffness_lb_per_in=link.stiffness_lb_per_in,
                   precone_rad=precone_rad)

    @property
    def shaft_axis(self) -> np.ndarray:
        """The shaft direction e_X in the blade's (coned) (e_r, e_t, e_x) components."""
        return np.array([-math.sin(self.precone_rad), 0.0, math.cos(self.precone_rad)])

    # --- points in the blade's (e_r, e_t, e_x) components ---------------------------------------
    def horn_point(self, pitch_rad):
        """Horn point after a rigid nose-up pitch about the span axis: (r, t, x) components."""
        pitch = np.asarray(pitch_rad, dtype=float)
        a, c = self.spanwise_in, self.chordwise_in
        return np.stack([np.full_like(pitch, a), -c * np.cos(pitch), c * np.sin(pitch)], axis=-1)

    def swashplate_axial_in(self, commanded_collective_rad):
        """Axial (aft) position of the swashplate end that leaves the link unstrained at this collective."""
        theta = np.asarray(commanded_collective_rad, dtype=float)
        c = self.chordwise_in
        cone, sin_cone = math.cos(self.precone_rad), math.sin(self.precone_rad)
        return c * np.sin(theta) * cone + np.sqrt(self.length_in**2 - (c * (1.0 - np.cos(theta))) ** 2
                                                  - (c * np.sin(theta) * sin_cone) ** 2)

    def swashplate_point(self, commanded_collective_rad):
        """Swashplate end: aft of the zero-collective horn point along the shaft: (r, t, x) components."""
        theta = np.asarray(commanded_collective_rad, dtype=float)
        a, c = self.spanwise_in, self.chordwise_in
        horn = np.stack([np.full_like(theta, a), np.full_like(theta, -c), np.zeros_like(theta)], axis=-1)
        return horn + self.swashplate_axial_in(theta)[..., None] * self.shaft_axis

    def commanded_collective_rad(self, swashplate_axial_in):
        """Inverse of swashplate_axial_in (Newton; monotonic for |theta| < 80 deg)."""
        theta = 0.0
        for _ in range(50):
            f = float(self.swashplate_axial_in(theta)) - swashplate_axial_in
            step = 1e-7
            slope = ((float(self.swashplate_axial_in(theta + step)) - float(self.swashplate_axial_in(theta - step)))
                     / (2 * step))
            theta -= f / slope
            if abs(f) < 1e-13:
                break
        return theta

    # --- linear coupling at a collective (diagnostics; the model uses the geometry itself) -------
    def _length_gradients(self, collective_rad):
        """d(link length)/d(pitch) and d(link length)/d(flap) at a collective, rigid unloaded link."""
        theta = collective_rad
        horn = self.horn_point(theta)
        swash = self.swashplate_point(theta)
        unit = (horn - swash) / self.length_in
        # (r, t, x) components: nose-up pitch axis p = -s e_r turns e_t into -e_x and e_x into e_t;
        # flap up about f = s e_t turns e_r into -e_x and e_x into e_r (s = rotation sign cancels).
        r, t, x = horn
        d_pitch = np.array([0.0, x, -t])
        d_flap = np.array([x, 0.0, -r])
        return float(unit @ d_pitch), float(unit @ d_flap)

    def effective_delta3_deg(self, collective_rad: float) -> float:
        """delta3 the geometry gives at a collective: pitch change -tan(delta3) per unit flap."""
        d_pitch, d_flap = self._length_gradients(collective_rad)
        return math.degrees(math.atan(d_flap / d_pitch))

    def control_stiffness_in_lb_per_rad(self, collective_rad: float) -> float:
        """Feathering stiffness the link alone gives at a collective: k (dl/dtheta)^2."""
        d_pitch, _ = self._length_gradients(collective_rad)
        return self.stiffness_lb_per_in * d_pitch**2
