"""Span-wise shapes of tracked rotor modes from the named coordinates: flap (relative to the shaft, the gimbal's
tilt included) and lag at the hub, 0.5 R and the tip, feathering at the pitch horn and the tip, for one blade at
the azimuth where it moves most.

What the solvers export (cases.results): per blade, in multiblade form, tip flap and lag (``flap``, ``lag``),
the same at 0.5 R (``flap_mid``, ``lag_mid``), feathering at the horn (``pitch``) and the elastic twist of the
tip relative to the horn (``twist``). So flap and lag have three stations (the hub is zero in the gimbal-fixed
hub frame) and feathering two; a finer shape (a node between 0.5 R and the tip, twist at mid-span) would need
more stations in that export, in both solvers. Amplitudes are the energy-weighted coordinates of
compare.coordinates, so flap, lag and feathering are on one scale, normalized by the mode's largest
coordinate (an airframe mode's own coordinate for a wing mode); the blade's values are turned in phase so that
its largest is real and positive and the real part is drawn, so a sign change along the span is a node (or a
motion in opposite phase).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cases.results import parse_coordinate

from .analysis import Mode, SubcaseAnalysis

AZIMUTHS_DEG = np.arange(0.0, 360.0, 15.0)
"""Azimuths tried for the blade shown: the one where the blade's weighted motion is largest."""


@dataclass(frozen=True, kw_only=True)
class SpanShape:
    """One mode's blade shape in one solver at one airspeed."""

    speed_kt: float
    frequency_hz: float
    damping_ratio: float
    azimuth_deg: float
    stations: dict[str, np.ndarray]
    """'flap', 'lag', 'feathering' -> r/R of each value."""
    values: dict[str, np.ndarray]
    blade_share: float
    """Share of the mode's weighted squared norm on the rotor (blade and gimbal coordinates; the rest is the
    airframe's)."""


def _blade_value(shape: np.ndarray, index: dict[tuple[str, str], int], quantity: str, psi: float) -> complex:
    """u(psi) = u_0 + sum_n (u_nc cos n psi + u_ns sin n psi) + u_d (-1)^k, here for blade 1 at psi."""
    total = 0j
    for (q, part), j in index.items():
        if q != quantity:
            continue
        if part == "0":
            total += shape[j]
        elif part == "d":
            total += shape[j]
        else:
            n = int(part[:-1])
            total += shape[j] * (np.cos(n * psi) if part.endswith("c") else np.sin(n * psi))
    return total


def span_shape(analysis: SubcaseAnalysis, mode: Mode, solver: str, speed_kt: float) -> SpanShape | None:
    """The blade shape of a mode at the tracked speed nearest speed_kt; None without elastic-blade coordinates."""
    tracks, t = analysis.tracks[solver], mode.track[solver]
    present = tracks.present()[:, t]
    if not present.any() or tracks.given_labels:  # results that only name their modes have no shapes
        return None
    k = int(np.flatnonzero(present)[np.argmin(np.abs(tracks.speeds_kt[present] - speed_kt))])
    shape = tracks.shapes[k, t, :]
    names = tracks.coordinates
    index, gimbal = {}, {}
    for j, name in enumerate(names):
        c = parse_coordinate(name)
        if c.kind == "blade":
            index[(c.quantity, c.part)] = j
        elif c.kind == "gimbal":
            gimbal[c.part] = j
    if not any(q == "flap_mid" for q, _ in index):
        return None  # rigid blades: no span-wise information
    largest = int(np.nanargmax(np.abs(shape)))
    norm = shape * np.exp(-1j * np.angle(shape[largest])) / max(np.abs(shape[largest]), 1e-300)
    rotor_rows = [*index.values(), *gimbal.values()]
    blade_share = float(np.sum(np.abs(shape[rotor_rows]) ** 2) / max(np.sum(np.abs(shape) ** 2), 1e-300))

    def at(psi):
        u = {q: _blade_value(norm, index, q, psi) for q in ("flap", "flap_mid", "lag", "lag_mid", "pitch", "twist")}
        # the gimbal's tilt flaps the blade rigidly: beta (rad) gives beta r of flap, and in the weighted units
        # (compare.coordinates: gimbal by sqrt(N/2 I_b), tip flap by sqrt(N/2 I_b / R^2)) that is the weighted
        # tilt times r / R, so flap is drawn relative to the shaft
        beta = sum(norm[j] * (np.cos(psi) if part == "1c" else np.sin(psi)) for part, j in gimbal.items())
        u["flap"] = u["flap"] + beta
        u["flap_mid"] = u["flap_mid"] + 0.5 * beta
        return u

    energies = [sum(abs(v) ** 2 for v in at(np.radians(a)).values()) for a in AZIMUTHS_DEG]
    psi_deg = float(AZIMUTHS_DEG[int(np.argmax(energies))])
    u = at(np.radians(psi_deg))
    # the blade's own phase: its largest value real and positive (a whirl mode moves every blade alike, a
    # quarter period apart, so any blade at its largest shows the shape)
    drawn = ("flap", "flap_mid", "lag", "lag_mid", "pitch", "twist")
    lead = max(drawn, key=lambda q: abs(u[q]))
    turn = np.exp(-1j * np.angle(u[lead])) if abs(u[lead]) > 0 else 1.0
    u = {q: u[q] * turn for q in drawn}
    rotor = analysis.subcase.model.rotor
    horn = rotor.pitch_link.horn_station_in / rotor.radius_in
    stations = {"flap": np.array([0.0, 0.5, 1.0]), "lag": np.array([0.0, 0.5, 1.0]),
                "feathering": np.array([horn, 1.0])}
    values = {"flap": np.real([0.0, u["flap_mid"], u["flap"]]), "lag": np.real([0.0, u["lag_mid"], u["lag"]]),
              "feathering": np.real([u["pitch"], u["pitch"] + u["twist"]])}
    return SpanShape(speed_kt=float(tracks.speeds_kt[k]), frequency_hz=float(tracks.frequency_hz[k, t]),
                     damping_ratio=float(tracks.damping_ratio[k, t]), azimuth_deg=psi_deg, stations=stations,
                     values=values, blade_share=blade_share)


def rotor_modes(analysis: SubcaseAnalysis, max_per_rev: float = 3.0, followed: str | None = None) -> list[Mode]:
    """The modes whose shapes are worth drawing: every mode both solvers have (or the one solver present) below
    max_per_rev whose dominant family is blade or gimbal motion, and the followed mode (its rotor part); no
    real roots."""
    ceiling = max_per_rev * analysis.subcase.model.operating.rotor_speed_rpm / 60.0
    shaped = set(analysis.solvers) - set(analysis.given_labels)  # solvers whose results carry shapes
    chosen = []
    for mode in analysis.modes:
        if not shaped <= set(mode.track) or not 0.0 < mode.character.mean_frequency_hz <= ceiling:
            continue  # real roots (0 Hz, non-oscillating) have no whirl or shape to tell a mode by
        if mode.label == followed or not mode.character.airframe and mode.character.family != "unnamed":
            chosen.append(mode)
    return chosen


def shape_speeds(analysis: SubcaseAnalysis, followed: str | None) -> list[float]:
    """The airspeeds shown (of those with roots): the lowest and the one nearest the followed mode's flutter speed in
    the modal solver (else the FE one), or the top of the range when it stays stable."""
    speeds = np.unique(np.concatenate([t.speeds_kt for t in analysis.tracks.values()])) if analysis.tracks \
        else np.asarray(analysis.subcase.model.operating.speeds_kt, float)
    chosen = [float(speeds.min())]
    near = float(speeds.max())
    for solver in analysis.solvers:
        result = analysis.flutter.get((followed, solver)) if followed else None
        if result is not None and np.isfinite(result.flutter_speed_kt):
            near = float(speeds[np.argmin(np.abs(speeds - result.flutter_speed_kt))])
            break
    if near not in chosen:
        chosen.append(near)
    return chosen
