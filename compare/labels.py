"""Name tracked modes from their dominant named coordinates (wing_beam, pylon_pitch, gimbal_regressive,
lag_collective, ...).

A mode's participation in a coordinate is its share of the squared eigenvector
norm in the common units of compare.coordinates. Coordinates group into
families: each airframe coordinate on its own; the gimbal tilt pair; per blade
motion (flap, lag, pitch: the tip and mid-span displacements are both flap or
lag, the elastic twist is pitch) the collective, each cyclic harmonic and the
reactionless coordinates. The family that dominates the mode at the most
speeds names it (ties go to the larger mean participation): a mode that veers
through another, like the elastic rotor's regressive lag through the wing beam
near 50 kt, is named for what it is over most of the range, not for the few
speeds where it borrowed the other's shape.

Whirl direction of a cyclic family (u_nc, u_ns) with complex amplitudes
(a_c, a_s) at positive frequency omega: the disk pattern's high point moves in
the direction of rotation when Im(conj(a_c) a_s) < 0 (then a_c = 1,
a_s = -i gives u_nc = cos(omega t), u_ns = sin(omega t): the peak sits at
n psi = omega t). Multiblade azimuth psi is measured in the direction of
rotation, so the rotor's rotation sign is already in the coordinates. Names
follow the rotating-frame branch, as the paper does ("regressive lag is
nu - 1/rev for a stiff-inplane rotor and 1/rev - nu for a soft-inplane one"):
progressive is the nu + n/rev branch, a pattern whirling with the rotor faster
than n/rev; a pattern whirling against the rotor, or with it but slower than
n/rev, is the regressive branch.
"""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass

import numpy as np

from cases.results import parse_coordinate

UNNAMED = "unnamed"
"""Label of a mode whose eigenvector has no component on any named coordinate."""


@dataclass(frozen=True, kw_only=True)
class ModeCharacter:
    """What a mode is made of: its dominant family, that family's share, and its whirl branch if cyclic."""

    family: str
    participation: float
    whirl: str | None
    participation_by_coordinate: dict[str, float]
    mean_frequency_hz: float = float("nan")
    airframe: bool = False
    solver_count: int = 1
    """How many solvers have the mode: a mode they share carries a name before one only one of them has."""

    @property
    def label(self) -> str:
        return f"{self.family}_{self.whirl}" if self.whirl else self.family


def coordinate_family(name: str) -> tuple[str, int | None]:
    """The family a coordinate belongs to, and its harmonic n if it is one of a cyclic pair."""
    coordinate = parse_coordinate(name)
    if coordinate.kind == "airframe":
        return name, None  # an airframe coordinate is its own family
    motion, part = coordinate.family, coordinate.part
    if part == "0":
        return f"{motion}_collective", None
    if part == "d":
        return f"{motion}_reactionless", None
    n = coordinate.harmonic
    return (motion if n == 1 else f"{motion}_{n}"), n


def participation(shapes: np.ndarray) -> np.ndarray:
    """Mean share of each coordinate in the squared norm over the speeds present ((speed, coordinate) in,
    (coordinate,) out)."""
    power = np.abs(shapes) ** 2
    total = np.sum(power, axis=1, keepdims=True)
    valid = np.isfinite(total[:, 0]) & (total[:, 0] > 0)
    if not valid.any():
        return np.zeros(shapes.shape[1])
    return np.mean(power[valid] / total[valid], axis=0)


def dominant_counts(shapes: np.ndarray, members: dict[str, list[int]]) -> dict[str, int]:
    """At how many speeds each family carries the largest share of the mode."""
    power = np.abs(shapes) ** 2
    valid = np.isfinite(power).all(1) & (power.sum(1) > 0)
    names = list(members)
    by_family = np.stack([power[valid][:, members[f]].sum(1) for f in names], 1) if valid.any() else np.zeros((0, 0))
    counts: dict[str, int] = defaultdict(int)
    for i in np.argmax(by_family, 1) if by_family.size else []:
        counts[names[i]] += 1
    return counts


def whirl_branch(shapes: np.ndarray, frequency_hz: np.ndarray, cosine: int, sine: int, harmonic: int,
                 rotor_speed_hz: float) -> str | None:
    """'progressive' or 'regressive' (rotating-frame branch) of a cyclic pair, None for a non-oscillating root."""
    valid = np.isfinite(frequency_hz) & (frequency_hz > 0) & np.all(np.isfinite(shapes), axis=1)
    if not valid.any():
        return None
    unit = shapes[valid] / np.linalg.norm(shapes[valid], axis=1, keepdims=True).clip(min=1e-300)
    rotation_sense = -np.sum(np.imag(np.conj(unit[:, cosine]) * unit[:, sine]))
    if rotation_sense == 0.0:
        return None
    with_rotor = rotation_sense > 0
    faster_than_harmonic = np.mean(frequency_hz[valid]) > harmonic * rotor_speed_hz
    return "progressive" if with_rotor and faster_than_harmonic else "regressive"


def characterize(shapes: np.ndarray, frequency_hz: np.ndarray, coordinates: tuple[str, ...],
                 rotor_speed_hz: float, solver_count: int = 1) -> ModeCharacter:
    """The dominant family of one mode from its (speed, coordinate) shapes and frequencies (of every solver that has
    it, ``solver_count``)."""
    share = participation(shapes)
    families: dict[str, float] = defaultdict(float)
    members: dict[str, list[int]] = defaultdict(list)
    pairs: dict[str, dict[str, dict[str, int]]] = defaultdict(lambda: defaultdict(dict))
    harmonics: dict[str, int] = {}
    for j, name in enumerate(coordinates):
        family, n = coordinate_family(name)
        families[family] += share[j]
        members[family].append(j)
        if n is not None:
            coordinate = parse_coordinate(name)
            pairs[family][coordinate.quantity][coordinate.part[-1]] = j
            harmonics[family] = n
    wins = dominant_counts(shapes, members)
    family = max(families, key=lambda f: (wins.get(f, 0), families[f]))
    if families[family] == 0.0:  # no named coordinate moves (a mode internal to one solver's model)
        family = UNNAMED
    whirl = None
    complete = [p for p in pairs.get(family, {}).values() if {"c", "s"} <= set(p)]
    if family in harmonics and complete:
        # the whirl of the family's strongest cyclic pair (tip and mid-span displacements whirl together)
        pair = max(complete, key=lambda p: share[p["c"]] + share[p["s"]])
        whirl = whirl_branch(shapes, frequency_hz, pair["c"], pair["s"], harmonics[family], rotor_speed_hz)
        whirl = whirl or "cyclic"
    valid = np.isfinite(frequency_hz)
    airframe = family != UNNAMED and parse_coordinate(coordinates[members[family][0]]).kind == "airframe"
    return ModeCharacter(family=family, participation=float(families[family]), whirl=whirl,
                         participation_by_coordinate={c: float(s) for c, s in zip(coordinates, share)},
                         mean_frequency_hz=float(np.mean(frequency_hz[valid])) if valid.any() else float("nan"),
                         airframe=airframe, solver_count=solver_count)


def unique_labels(characters: list[ModeCharacter]) -> list[str]:
    """One label per mode; modes sharing a label are numbered _2, _3, ...: modes more solvers have come first (a
    root only one solver tables, like solver_modal's 1/rev aerodynamic-state roots where it lost a structural
    root on Fig. 16, must not take the name of the mode both solvers have); then an airframe mode's label goes to
    its purest carrier (decreasing participation), blade modes count up from the lowest frequency (the first,
    second, ... elastic mode of that motion), oscillating modes before real roots: a non-oscillating root
    (0 Hz, heavily damped) whose largest share is the lag collective must not take 'lag_collective' from the
    blade's lag mode (it did on the soft-inplane Fig. 13 members, where such roots carry lag_0)."""
    by_label: dict[str, list[int]] = defaultdict(list)
    for i, character in enumerate(characters):
        by_label[character.label].append(i)
    labels = [""] * len(characters)
    for label, indices in by_label.items():
        if characters[indices[0]].airframe:
            ranked = sorted(indices, key=lambda i: (-characters[i].solver_count, -characters[i].participation))
        else:
            ranked = sorted(indices, key=lambda i: (-characters[i].solver_count,
                                                    not characters[i].mean_frequency_hz > 0.0,
                                                    np.nan_to_num(characters[i].mean_frequency_hz, nan=np.inf),
                                                    -characters[i].participation))
        for rank, i in enumerate(ranked):
            labels[i] = label if rank == 0 else f"{label}_{rank + 1}"
    return labels


WHIRL_SUFFIXES = ("progressive", "regressive", "cyclic")


def possible_labels(coordinates: tuple[str, ...]) -> set[str]:
    """Every label characterize can give a mode of a sub-case with these coordinates, before numbering."""
    labels = {UNNAMED}
    for name in coordinates:
        family, n = coordinate_family(name)
        labels |= {f"{family}_{w}" for w in WHIRL_SUFFIXES} if n is not None else {family}
    return labels


def is_possible_label(label: str, coordinates: tuple[str, ...]) -> bool:
    """Whether compare could name a mode so (numbered duplicates _2, _3, ... included)."""
    known = possible_labels(coordinates)
    stem, _, number = label.rpartition("_")
    return label in known or (stem in known and number.isdigit() and int(number) >= 2)


def given_character(label: str, mean_frequency_hz: float) -> ModeCharacter:
    """The character of a mode known only by the name its results gave it (no shapes to weigh)."""
    return ModeCharacter(family=label, participation=float("nan"), whirl=None, participation_by_coordinate={},
                         mean_frequency_hz=mean_frequency_hz)
