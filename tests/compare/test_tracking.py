"""Mode tracking on synthetic eigenvalue sets whose branches are known: crossings, veering, appearing roots."""

import numpy as np

from cases.results import coordinate_names
from compare.coordinates import coordinate_scales, mac
from compare.tracking import track_modes

SPEEDS = np.arange(30.0, 160.0, 10.0)


def _tracks(subcase, eigen):
    return track_modes(eigen, coordinate_names(subcase), coordinate_scales(subcase))


def test_mac_is_scale_and_phase_free():
    a = np.array([[1.0, 2.0j, 0.5]])
    b = (3.0 - 4.0j) * a
    # exact algebra: the complex factor cancels; 1e-12 covers rounding of three products
    assert abs(mac(a, b)[0, 0] - 1.0) < 1e-12
    assert mac(a, np.array([[0.0, 0.0, 0.0]]))[0, 0] == 0.0


def test_crossing_modes_keep_their_shapes(pylon_subcase, make_eigen, mode_factory):
    # pylon pitch falls through a rising lag-collective root; the two never couple, so the
    # branches cross at 90 kt and each track must keep one shape (one frequency line)
    pylon = mode_factory(lambda v: 6.4 - 0.01 * v, lambda v: 0.03, lambda v: {"pylon_pitch": 1.0})
    lag = mode_factory(lambda v: 2.8 + 0.03 * v, lambda v: 0.05, lambda v: {"lag_0": 10.0})
    tracks = _tracks(pylon_subcase, make_eigen(pylon_subcase, [pylon, lag], SPEEDS))
    assert tracks.mode_count == 2
    for t in range(2):
        shapes = tracks.shapes[:, t, :]
        dominant = np.argmax(np.abs(shapes), axis=1)
        assert len(set(dominant)) == 1, "a track jumped between shapes at the crossing"
        slope = np.diff(tracks.frequency_hz[:, t]) / np.diff(SPEEDS)
        # each synthetic branch is a straight line: 1e-9 Hz/kt covers round-off of the eigenvalue round trip
        assert np.ptp(slope) < 1e-9


def test_crossing_with_similar_shapes_follows_frequency_trend(pylon_subcase, make_eigen, mode_factory):
    # both roots are mostly gimbal tilt with a little of one distinguishing coordinate: MAC alone is
    # ambiguous (about 0.98 either way), so the extrapolated frequency must carry the branches through
    a = mode_factory(lambda v: 5.0 - 0.02 * v, lambda v: 0.02, lambda v: {"gimbal_1c": 1.0, "pitch_0": 0.1})
    b = mode_factory(lambda v: 2.0 + 0.02 * v, lambda v: 0.02, lambda v: {"gimbal_1c": 1.0, "lag_0": 1.0})
    tracks = _tracks(pylon_subcase, make_eigen(pylon_subcase, [a, b], SPEEDS))
    slopes = np.sort([np.mean(np.diff(tracks.frequency_hz[:, t])) for t in range(2)])
    # exact lines: 0.2 Hz per 10 kt step each way, within round-off
    np.testing.assert_allclose(slopes, [-0.2, 0.2], atol=1e-9)


def test_veering_modes_follow_the_continuous_branch(pylon_subcase, make_eigen, mode_factory):
    # two coupled oscillators whose uncoupled frequencies cross at 90 kt; the coupling makes them
    # veer: the eigenvectors rotate smoothly through 90 degrees, so each track stays on its branch
    def branches(v):
        a, b, c = 16.0 + 0.1 * (v - 90), 16.0 - 0.1 * (v - 90), 1.0
        values, vectors = np.linalg.eigh(np.array([[a, c], [c, b]]))
        return np.sqrt(values), vectors

    lower = mode_factory(lambda v: branches(v)[0][0], lambda v: 0.02,
                         lambda v: {"pylon_pitch": branches(v)[1][0, 0], "lag_0": branches(v)[1][1, 0]})
    upper = mode_factory(lambda v: branches(v)[0][1], lambda v: 0.02,
                         lambda v: {"pylon_pitch": branches(v)[1][0, 1], "lag_0": branches(v)[1][1, 1]})
    tracks = _tracks(pylon_subcase, make_eigen(pylon_subcase, [lower, upper], SPEEDS))
    expected = np.array([branches(v)[0] for v in SPEEDS])
    # the tracks are the sorted branches exactly (1e-12 Hz: round-off of the eigen round trip)
    np.testing.assert_allclose(tracks.frequency_hz, expected, atol=1e-12)
    assert tracks.present().all()


def test_a_root_that_appears_starts_its_own_track(pylon_subcase, make_eigen, mode_factory):
    pylon = mode_factory(lambda v: 6.0, lambda v: 0.03, lambda v: {"pylon_pitch": 1.0})
    lag = mode_factory(lambda v: 3.0, lambda v: 0.05, lambda v: {"lag_0": 10.0})
    eigen = make_eigen(pylon_subcase, [pylon, lag], SPEEDS)
    eigen = eigen[~((eigen["speed_kt"] < 70) & (eigen["frequency_hz"] < 4))]  # the lag root exists from 70 kt
    tracks = _tracks(pylon_subcase, eigen)
    assert tracks.mode_count == 2
    counts = sorted(tracks.present().sum(axis=0))
    assert counts == [int(np.sum(SPEEDS >= 70)), SPEEDS.size]


def test_a_vanished_mode_is_not_continued_by_an_unrelated_root(pylon_subcase, make_eigen, mode_factory):
    # Fig. 17 at 890.4 RPM: solver_modal's flap collective root is missing from 180 kt on and a 1/rev root of
    # another shape (MAC 0.02) sits 16 % below it; the old cost (1 - MAC) + jump = 1.14 let it continue the track
    flap = mode_factory(lambda v: 18.3 + 0.004 * v, lambda v: 0.2, lambda v: {"flap_0": 10.0, "lag_0": 5.0})
    other = mode_factory(lambda v: 16.0, lambda v: 0.15, lambda v: {"pylon_pitch": 1.0, "gimbal_1s": 0.3j})
    eigen = make_eigen(pylon_subcase, [flap, other], SPEEDS)
    flap_hz = eigen["frequency_hz"] > 17.0
    eigen = eigen[(flap_hz & (eigen["speed_kt"] < 120)) | (~flap_hz & (eigen["speed_kt"] >= 120))]
    tracks = _tracks(pylon_subcase, eigen)
    assert tracks.mode_count == 2
    assert sorted(tracks.present().sum(axis=0)) == [int(np.sum(SPEEDS >= 120)), int(np.sum(SPEEDS < 120))]


def test_two_modes_nearly_crossing_keep_their_shapes(pylon_subcase, make_eigen, mode_factory):
    # a rising and a falling mode pass within 0.1 Hz (0.5 %) of each other at 90 kt without coupling: the tracks
    # must keep their shapes through the near-crossing, though extrapolated frequencies cannot tell them apart
    a = mode_factory(lambda v: 19.0 - 0.02 * (v - 90) + 0.05, lambda v: 0.2, lambda v: {"flap_0": 10.0})
    b = mode_factory(lambda v: 19.0 + 0.02 * (v - 90) - 0.05, lambda v: 0.03, lambda v: {"pylon_pitch": 1.0})
    tracks = _tracks(pylon_subcase, make_eigen(pylon_subcase, [a, b], SPEEDS))
    assert tracks.mode_count == 2 and tracks.present().all()
    for t in range(2):
        dominant = np.argmax(np.abs(tracks.shapes[:, t, :]), axis=1)
        assert len(set(dominant)) == 1, "a track swapped modes at the near-crossing"
