"""The contact map of one geometry (:mod:`loopsqueal.rail.contact_map`) against the congruences written
out in the test, pair by pair (``T_i Y_0(x_i - x_j) T_j^T``, thesis eqs 7.15-7.19 and A.11; zero between
rails, eq. 7.9), and the loop's rail block against the per-rail assembly of :class:`RailGroups`.

Tolerance 1e-12 relative: the same products summed in another order (one matrix against three
GEMMs per block), so only round-off may differ."""

import numpy as np
import pytest

from loopsqueal.frames import contact_transformation
from loopsqueal.loop import RailGroups, TrackBlock
from loopsqueal.rail import load_track
from loopsqueal.rail.contact_map import ContactMap
from loopsqueal.validation import InputError

FREQ_HZ = np.array([150.0, 800.0, 2200.0, 3640.0, 4900.0])
OFFSETS = np.array([[0.0, 0.0, 0.0], [0.0, 0.036, 0.014], [0.05, -0.01, 0.0]])
ANGLES = np.array([0.0, np.deg2rad(80.0), np.deg2rad(-2.8)])


@pytest.fixture(scope="module")
def track():
    return load_track("uic60-ballasted")


@pytest.mark.parametrize("labels", [None, ("a", "b", "a"), ("x", "y", "z")])
def test_map_applies_each_pairs_congruence(track, labels):
    rows = [contact_transformation((0.0, o[1], o[2]), a) for o, a in zip(OFFSETS, ANGLES, strict=True)]
    cmap = ContactMap(OFFSETS[:, 0], rows, labels)
    got = cmap.apply(track.rail_frame(FREQ_HZ, cmap.distances_m))
    same = [0, 0, 0] if labels is None else list(labels)
    ref = np.zeros_like(got)
    for i in range(3):
        for j in range(3):
            if same[i] == same[j]:
                y0 = track.rail_frame(FREQ_HZ, [OFFSETS[i, 0] - OFFSETS[j, 0]])[0]
                ref[:, 4 * i : 4 * i + 4, 4 * j : 4 * j + 4] = rows[i] @ y0 @ rows[j].T
    np.testing.assert_allclose(got, ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())
    assert np.all(got[ref == 0.0] == 0.0)  # no coupling between rails at all


@pytest.mark.parametrize("rail_ids", [None, ("running", "check", "check"), ("a", "b", "a")])
def test_the_loops_rail_block_equals_the_per_rail_assembly(track, rail_ids):
    block = TrackBlock(track, OFFSETS, ANGLES, rail_ids)
    got = block.mobility(FREQ_HZ)
    ref = (
        track.contact_mobility(FREQ_HZ, OFFSETS, ANGLES)
        if rail_ids is None
        else RailGroups(track, rail_ids).contact_mobility(FREQ_HZ, OFFSETS, ANGLES)
    )
    np.testing.assert_allclose(got, ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())
    np.testing.assert_array_equal(block.mobility(FREQ_HZ), got)  # the kept map gives the same again


def test_bad_rows_and_rail_frames_are_refused(track):
    rows = [contact_transformation((0.0, 0.0, 0.0), 0.0)] * 2
    with pytest.raises(InputError, match="rows have shape"):
        ContactMap([0.0, 0.05, 0.1], rows)
    with pytest.raises(InputError, match="rail_labels has 1 entries"):
        ContactMap([0.0, 0.05], rows, ["a"])
    cmap = ContactMap([0.0, 0.05], rows)
    with pytest.raises(InputError, match="rail_frame has shape"):
        cmap.apply(track.rail_frame(FREQ_HZ, [0.0]))  # three distances are needed
