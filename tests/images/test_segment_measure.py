"""Cluster segmentation and measurement on images drawn directly with skimage.draw."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import ndimage
from skimage.draw import disk
from skimage.morphology import disk as skdisk

from tangle.images.measure import detection_scores, match_objects, measure_clusters
from tangle.images.segment import SegmentParams, absorb_fragments, flat_field, segment_clusters

PARAMS = SegmentParams(smooth_um=0.0, min_diameter_um=4.0)


def bright_field(shape, disks, vignetting=0.0, noise=0.01, seed=0):
    """Background 1 (with optional quadratic falloff), each disk (row, col, radius) darkened to 0.3."""
    image = np.ones(shape)
    for r, c, rad in disks:
        rr, cc = disk((r, c), rad, shape=shape)
        image[rr, cc] = 0.3
    yy, xx = np.mgrid[0 : shape[0], 0 : shape[1]] / np.array(shape).reshape(2, 1, 1) - 0.5
    image *= 1 - vignetting * (yy**2 + xx**2)
    return image + np.random.default_rng(seed).normal(0, noise, shape)


@pytest.mark.parametrize("radius", [6.0, 12.5, 30.0])
def test_disk_diameter_is_2r(radius):
    image = bright_field((256, 256), [(128, 128, radius)], vignetting=0.3)
    labels = segment_clusters(image, PARAMS, pixel_um=0.5)
    table = measure_clusters(labels, 0.5)
    assert len(table) == 1
    assert table["diameter_um"].iloc[0] == pytest.approx(2 * radius * 0.5, abs=0.5 * 1.0)
    assert table["area_um2"].iloc[0] == pytest.approx(math.pi * (radius * 0.5) ** 2, rel=0.08)


def test_touching_disks_are_split_and_border_dropped():
    image = bright_field((256, 256), [(100, 80, 20), (100, 119, 20), (200, 200, 15), (5, 200, 15)])
    labels = segment_clusters(image, PARAMS, pixel_um=1.0)
    table = measure_clusters(labels, 1.0)
    assert len(table) == 3  # the pair split in two, the disk at the edge dropped
    assert sorted(np.round(table["diameter_um"]).astype(int)) == [30, 40, 40] or np.allclose(
        sorted(table["diameter_um"]), [30, 39.5, 39.5], atol=2.0
    )


def test_no_watershed_keeps_pair_whole():
    image = bright_field((256, 256), [(100, 80, 20), (100, 119, 20)])
    labels = segment_clusters(image, SegmentParams(smooth_um=0.0, watershed_footprint=0.0), pixel_um=1.0)
    assert labels.max() == 1


def test_size_filter_and_holes_filled():
    image = bright_field((200, 200), [(100, 100, 30), (40, 40, 1.5)])
    rr, cc = disk((100, 100), 8, shape=image.shape)
    image[rr, cc] = 1.0  # a hole inside the cluster
    labels = segment_clusters(image, SegmentParams(smooth_um=0.0, min_diameter_um=10.0), pixel_um=1.0)
    assert labels.max() == 1
    assert (labels > 0).sum() == pytest.approx(math.pi * 30**2, rel=0.05)


def test_flat_field_recovers_quadratic_illumination():
    yy, xx = np.mgrid[0:256, 0:256] / 256.0 - 0.5
    light = 1.0 - 0.4 * (yy**2 + xx**2) + 0.1 * xx
    image = light.copy()
    rr, cc = disk((128, 128), 20)
    image[rr, cc] *= 0.3
    assert np.abs(flat_field(image, 16) / light - 1).max() < 0.02


def test_bad_inputs():
    with pytest.raises(ValueError, match="2-D"):
        segment_clusters(np.ones((10,)), PARAMS, 1.0)
    with pytest.raises(ValueError, match="pixel_um"):
        segment_clusters(np.ones((128, 128)), PARAMS, 0.0)
    with pytest.raises(ValueError, match="empty field"):
        segment_clusters(np.ones((128, 128)), PARAMS, 1.0)
    with pytest.raises(ValueError, match="watershed_footprint"):
        SegmentParams(watershed_footprint=-1)


def test_match_objects_and_scores_by_hand():
    truth = np.zeros((20, 20), int)
    truth[2:8, 2:8], truth[10:18, 10:18], truth[2:5, 12:15] = 1, 2, 3
    found = np.zeros_like(truth)
    found[2:8, 3:8] = 5  # IoU 30/36 with object 1
    found[10:13, 10:18] = 6  # IoU 24/64 with object 2: no match
    found[15:19, 0:4] = 7  # nothing there
    m = match_objects(truth, found)
    assert m[["object", "label"]].values.tolist() == [[1, 5]]
    assert m["iou"].iloc[0] == pytest.approx(30 / 36)
    s = detection_scores(m, [1, 2], [5, 6, 7], ignored_objects=[3])
    assert (s["tp"], s["fp"], s["fn"]) == (1, 2, 1)
    assert s["f1"] == pytest.approx(2 / 5)


@settings(max_examples=20, deadline=None)
@given(st.integers(1, 5), st.integers(0, 10_000))
def test_measure_area_is_pixel_count(n, seed):
    rng = np.random.default_rng(seed)
    labels, _ = ndimage.label(rng.random((40, 40)) < 0.3)
    labels = np.where(labels <= n, labels, 0)
    table = measure_clusters(labels, 0.7)
    counts = np.bincount(labels.ravel())[1:]
    assert np.allclose(table["area_um2"], counts[counts > 0] * 0.49)
    assert np.allclose(table["diameter_um"], 2 * np.sqrt(table["area_um2"] / np.pi))


def test_absorb_fragments_merges_small_pieces_within_reach():
    """Reach r joins objects across gaps of up to r - 1 pixels: a 3 x 3 piece 1 px from a 30 x 30
    object joins it at reach 2, not at reach 1; a 2 x 2 piece touching the 3 x 3 one ends in the
    big object with it (a chain of merges); a 12 x 12 object 5 px away joins only at reach 6 and
    only when 144 px is under the fraction of 900 px."""
    labels = np.zeros((60, 80), dtype=np.int32)
    labels[10:40, 10:40] = 1  # big, 900 px
    labels[20:23, 41:44] = 2  # piece, 9 px; gap of 1 px (column 40)
    labels[45:57, 20:32] = 3  # 144 px; gap of 5 px (rows 40-44)
    labels[20:22, 44:46] = 4  # 4 px, touching piece 2
    out = absorb_fragments(labels, 2, 0.5)
    assert out[21, 42] == out[21, 45] == out[20, 20] != out[50, 25] and out.max() == 2
    assert np.array_equal(out > 0, labels > 0)
    at_one = absorb_fragments(labels, 1, 0.5)
    assert at_one[21, 42] == at_one[21, 45] != at_one[20, 20] and at_one.max() == 3
    assert absorb_fragments(labels, 6, 0.5)[50, 25] == absorb_fragments(labels, 6, 0.5)[20, 20]
    tight = absorb_fragments(labels, 6, 0.1)  # 144 / 900 = 0.16: stays; 9 / 900: joins
    assert tight[50, 25] != tight[20, 20] == tight[21, 42] == tight[21, 45]  # 4 / 9 > 0.1: via 2
    assert np.array_equal(absorb_fragments(labels, 0, 0.5), labels)


@given(st.integers(0, 10_000), st.integers(1, 4), st.floats(0.01, 0.5))
@settings(max_examples=40, deadline=None)
def test_absorb_fragments_only_merges(seed, reach, fraction):
    """On random blobs: the foreground is unchanged, labels run 1..m with m <= n, every new
    object is a union of old ones, and no kept object is within reach of one more than
    1 / fraction times larger."""
    rng = np.random.default_rng(seed)
    blobs = ndimage.gaussian_filter(rng.random((64, 64)), 2.0) > 0.52
    labels = ndimage.label(blobs)[0]
    out = absorb_fragments(labels, reach, fraction)
    assert np.array_equal(out > 0, labels > 0)
    assert set(np.unique(out[out > 0])) == set(range(1, out.max() + 1)) and out.max() <= labels.max()
    for k in range(1, labels.max() + 1):
        assert len(np.unique(out[labels == k])) == 1
    before = np.bincount(labels.ravel())
    reach_disk = skdisk(reach).astype(bool)
    for k in range(1, labels.max() + 1):
        own = labels == k
        near = np.unique(labels[ndimage.binary_dilation(own, reach_disk) & ~own])
        near = near[near > 0]
        largest_after = before[np.unique(labels[out == out[own][0]])].max()
        if near.size and before[k] < fraction * before[near].max():  # merged into something larger
            assert largest_after * fraction > before[k]
        else:  # kept: the largest of its new object
            assert largest_after == before[k]
