"""Contact features against closed forms: bud-scar ring points and brightness, truncated cells."""

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tangle.sem.contacts import (
    RING_ANGLES,
    RING_RADII_UM,
    bounding_boxes,
    cell_shapes,
    ring_brightness,
    ring_points,
    sample_smooth,
    with_truncation,
)


def _two_cells(axis_a, axis_b):
    return pd.DataFrame(
        {
            "label": [1, 2],
            "axis_z": [axis_a[0], axis_b[0]],
            "axis_y": [axis_a[1], axis_b[1]],
            "axis_x": [axis_a[2], axis_b[2]],
        }
    )


@given(
    st.lists(st.floats(-1, 1), min_size=3, max_size=3).filter(lambda v: np.linalg.norm(v) > 0.1),
    st.lists(st.floats(-1, 1), min_size=3, max_size=3).filter(lambda v: np.linalg.norm(v) > 0.1),
)
@settings(max_examples=40, deadline=None)
def test_ring_points_are_circles_normal_to_either_axis(ua, ub):
    ua, ub = np.asarray(ua) / np.linalg.norm(ua), np.asarray(ub) / np.linalg.norm(ub)
    contact = pd.DataFrame({"a": [1], "b": [2], "z_um": [3.0], "y_um": [4.0], "x_um": [5.0]})
    pts = ring_points(contact, _two_cells(ua, ub))[0] - [3.0, 4.0, 5.0]
    k = len(RING_RADII_UM) * RING_ANGLES
    assert pts.shape == (2 * k, 3)
    radius = np.repeat(RING_RADII_UM, RING_ANGLES)
    for part, u in ((pts[:k], ua), (pts[k:], ub)):
        np.testing.assert_allclose(np.linalg.norm(part, axis=1), radius, atol=1e-12)
        np.testing.assert_allclose(part @ u, 0.0, atol=1e-12)
        # each circle is evenly sampled: its points average to its centre
        np.testing.assert_allclose(part.reshape(-1, RING_ANGLES, 3).mean(axis=1), 0.0, atol=1e-12)


def test_ring_brightness_of_a_linear_field_is_its_value_at_the_contact():
    """Trilinear sampling is exact for a linear field, and a circle's mean of a linear field is
    the value at its centre: every circle reads f(contact) / wall level."""
    voxel = np.array([0.5, 0.25, 0.25])
    grid = np.indices((30, 40, 40)).astype(np.float64) * voxel[:, None, None, None]
    field = (2.0 + 0.3 * grid[0] - 0.2 * grid[1] + 0.1 * grid[2]).astype(np.float64)
    contact = pd.DataFrame(
        {"a": [1, 1], "b": [2, 2], "z_um": [7.0, 6.2], "y_um": [5.0, 4.1], "x_um": [4.0, 5.3]}
    )
    cells = _two_cells([0.0, 0.6, 0.8], [1.0, 0.0, 0.0])
    samples = sample_smooth(field, ring_points(contact, cells), voxel)
    expected = 2.0 + 0.3 * contact.z_um - 0.2 * contact.y_um + 0.1 * contact.x_um
    np.testing.assert_allclose(ring_brightness(samples, 2.0), expected / 2.0, rtol=1e-12)
    # a block of the field, with its offset, samples the same values
    block = field[4:26, 6:36, 4:36]
    inner = sample_smooth(block, ring_points(contact, cells), voxel, offset=(4, 6, 4))
    np.testing.assert_allclose(inner, samples, rtol=1e-12)


def test_truncated_cells_are_those_the_block_face_cuts():
    labels = np.zeros((10, 10, 10), dtype=np.int32)
    labels[0:3, 4:6, 4:6] = 1  # touches z = 0
    labels[4:6, 4:6, 4:6] = 2  # inside
    labels[4:6, 4:6, 7:10] = 3  # touches x = 9
    box = bounding_boxes(labels, 4)
    np.testing.assert_array_equal(box[3], 0)  # label 4 is empty
    shapes = cell_shapes(labels, (1.0, 1.0, 1.0))
    assert shapes.truncated.tolist() == [True, False, True]
    cut = with_truncation(pd.DataFrame({"label": [1, 2, 3, 4]}), box, labels.shape)
    assert cut.truncated.tolist() == [True, False, True, False]
    assert shapes.voxels.tolist() == pytest.approx([12, 8, 12])
