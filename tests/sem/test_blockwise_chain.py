"""The blockwise chain (Zarr labels, several blocks) against the in-memory chain on the same labels:
equal shapes, contacts, bonds, branches, geometry and coordination numbers; and the two stages
(find_cells, analyse_labels) on both paths, for today's look and for looks that are inverted
(bright resin) or have no walls."""


import networkx as nx
import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import ndimage

from tangle.geometry.hull import penetrates
from tangle.sem.analysis import analyse, analyse_labels, find_cells, penetration_table
from tangle.sem.blocks import stack_gains
from tangle.sem.blockwise_chain import scan_contacts, scan_shapes
from tangle.sem.bonds import branches, optimal_bonds
from tangle.sem.branches import (
    BranchGeometryParams,
    branch_geometries,
    branch_geometries_from_crops,
    branch_table,
    coordination,
    overlapping_boxes,
    penetration_matrix,
)
from tangle.sem.chain import ChainParams, SegmentationRecord, calibrate
from tangle.sem.contacts import cell_shapes, contacts, pair_features, with_ring_brightness
from tangle.sem.render import render_params
from tangle.sem.segment import SegmentParams, segment_cells
from tangle.sem.stack_io import create_zarr, read_stack
from tangle.sem.synthetic import generate, toy_params

AXES = ["axis_z", "axis_y", "axis_x"]
GEOMETRY = BranchGeometryParams(min_branch_cells=3)
PARAMS = ChainParams(SegmentParams(marker_depth_um=0.5))


@pytest.fixture(scope="module")
def model(toy_training):
    return calibrate(toy_training, PARAMS)


LOOKS = [("bright_walls", "dark"), ("dark_walls", "bright"), ("filled", "bright")]


@pytest.fixture(scope="module")
def looks(toy_stack, toy_training, model):
    """(stack, bond model) of each look: today's toy stacks, and toy stacks of the same cells in
    the other looks with a model calibrated on one stack of that look."""
    out = {LOOKS[0]: (toy_stack, model)}
    for walls, resin in LOOKS[1:]:
        params = toy_params(side_um=28.0, voxel_um=0.5, render=render_params(walls, resin))
        train = [generate(params, seed=3, replicate=0, scene="train")]
        out[(walls, resin)] = (generate(params, seed=3, replicate=0, scene="test"), calibrate(train, PARAMS))
    return out


@pytest.fixture(scope="module")
def in_memory(toy_stack, model):
    """Whole-volume segmentation and every later stage in memory."""
    voxel = np.asarray(toy_stack.voxel_um)
    seg = segment_cells(toy_stack.image, voxel, PARAMS.segment)
    shapes = cell_shapes(seg.labels, voxel)
    table = contacts(seg.labels, seg.smooth, seg.high, voxel, PARAMS.reach_um)
    table = with_ring_brightness(table, shapes, seg.smooth, voxel, seg.high)
    pairs = pair_features(table, shapes)
    bonds = optimal_bonds(model.edge_weights(pairs))
    branch = branches(len(shapes), bonds)
    lut = np.concatenate([[0], branch + 1]).astype(np.int32)
    geoms = branch_geometries(lut[seg.labels], np.bincount(branch), voxel, GEOMETRY)
    return seg, shapes, table, pairs, bonds, branch, geoms


def test_inverted_look_blockwise_contacts_equal_the_in_memory_contacts(looks, tmp_path):
    """Dark walls on bright resin, several 24^3 blocks: the blocks are oriented as the segmentation
    oriented the whole stack, so the contact table (brightness, bud-scar rings) is the same."""
    stack, _ = looks[("dark_walls", "bright")]
    voxel = np.asarray(stack.voxel_um)
    seg = segment_cells(stack.image, voxel, PARAMS.segment)
    assert seg.appearance.invert and seg.slice_gains
    shapes = cell_shapes(seg.labels, voxel)
    table = contacts(seg.labels, seg.smooth, seg.high, voxel, PARAMS.reach_um)
    table = with_ring_brightness(table, shapes, seg.smooth, voxel, seg.high)
    image = create_zarr(tmp_path / "image.zarr", stack.image.shape, np.uint8, voxel, chunks=(16, 16, 16))
    image[...] = stack.image
    labels = create_zarr(tmp_path / "labels.zarr", stack.image.shape, np.int32, voxel, chunks=(16, 16, 16))
    labels[...] = seg.labels
    gains = stack_gains(read_stack(tmp_path / "image.zarr"))
    got_shapes, _ = scan_shapes(labels, voxel, int(seg.labels.max()), 24)
    got = scan_contacts(labels, image, gains, seg.high, voxel, got_shapes, PARAMS.segment.smooth_um,
                        PARAMS.reach_um, 24, seg.appearance)
    assert len(table) > 50
    pd.testing.assert_frame_equal(got, table, check_dtype=False, rtol=1e-9, atol=1e-12)
    unoriented = scan_contacts(labels, image, gains, seg.high, voxel, got_shapes, PARAMS.segment.smooth_um,
                               PARAMS.reach_um, 24)
    assert not np.allclose(unoriented.ring_brightness, table.ring_brightness)  # the step matters


@pytest.mark.parametrize("core", [13, 24])
def test_blockwise_stages_equal_the_in_memory_stages(toy_stack, model, in_memory, tmp_path, core):
    seg, shapes, table, pairs, bonds, branch, geoms = in_memory
    voxel = np.asarray(toy_stack.voxel_um)
    shape = toy_stack.image.shape
    assert shape[0] > 2 * core  # several blocks along every axis
    image = create_zarr(tmp_path / "image.zarr", shape, np.uint8, voxel, chunks=(16, 16, 16))
    image[...] = toy_stack.image
    labels = create_zarr(tmp_path / "labels.zarr", shape, np.int32, voxel, chunks=(16, 16, 16))
    labels[...] = seg.labels
    gains = stack_gains(read_stack(tmp_path / "image.zarr"))
    n = int(seg.labels.max())
    got_shapes, cell_box = scan_shapes(labels, voxel, n, core)
    got_table = scan_contacts(labels, image, gains, seg.high, voxel, got_shapes, PARAMS.segment.smooth_um,
                              PARAMS.reach_um, core)
    # shapes: equal up to round-off, long axes up to sign
    cols = [c for c in shapes if c not in AXES]
    pd.testing.assert_frame_equal(got_shapes[cols], shapes[cols], rtol=1e-9, atol=1e-9)
    dots = np.einsum("ij,ij->i", got_shapes[AXES].to_numpy(), shapes[AXES].to_numpy())
    np.testing.assert_allclose(np.abs(dots), 1.0, atol=1e-9)
    # bounding boxes: those of find_objects
    boxes = [(*(s.start for s in sl), *(s.stop for s in sl)) for sl in ndimage.find_objects(seg.labels)]
    np.testing.assert_array_equal(cell_box, np.array(boxes))
    assert shapes.truncated.any() and not shapes.truncated.all()
    # contacts: every interface face once, same sums; the same bud-scar rings
    assert len(table) > 50
    pd.testing.assert_frame_equal(got_table, table, check_dtype=False, rtol=1e-9, atol=1e-12)
    got_pairs = pair_features(got_table, got_shapes)
    pd.testing.assert_frame_equal(got_pairs, pairs, check_dtype=False, rtol=1e-7, atol=1e-9)
    got_bonds = optimal_bonds(model.edge_weights(got_pairs))
    pd.testing.assert_frame_equal(
        got_bonds[["mother", "child"]], bonds[["mother", "child"]], check_dtype=False
    )
    assert len(bonds) > 20
    got_branch = branches(len(got_shapes), got_bonds)
    np.testing.assert_array_equal(got_branch, branch)
    # geometry from per-branch crops of the Zarr labels
    got_geoms = branch_geometries_from_crops(labels, got_branch, cell_box, voxel, GEOMETRY)
    assert len(geoms) >= 3
    z, got_z = coordination(geoms, 0.25), coordination(got_geoms, 0.25)
    np.testing.assert_array_equal(got_z, z)
    pd.testing.assert_frame_equal(branch_table(got_geoms, got_z), branch_table(geoms, z))


def test_penetration_matrix_pruning_is_exact(in_memory):
    geoms = in_memory[-1]
    brute = np.array(
        [
            [i != j and penetrates(gi.mesh.vertices, gj.hull, 0.25) for j, gj in enumerate(geoms)]
            for i, gi in enumerate(geoms)
        ]
    )
    assert brute.any()
    np.testing.assert_array_equal(penetration_matrix(geoms, 0.25), brute)


_BOX = st.tuples(*[st.integers(-20, 20)] * 3, *[st.integers(0, 30)] * 3)


@settings(max_examples=60, deadline=None)
@given(st.lists(_BOX, max_size=40), st.sampled_from([1.0, 0.1, 1e3]))
def test_overlapping_boxes_equal_all_pairs(boxes, scale):
    """The k-d tree's pairs are exactly the closed boxes that overlap, tested against every pair:
    integer corners make touching faces, empty boxes and boxes inside others common, and boxes of
    very different sizes meet."""
    b = np.array(boxes, dtype=np.float64).reshape(-1, 6) * scale
    lo, hi = b[:, :3], b[:, :3] + b[:, 3:]
    want = [(i, j) for i in range(len(b)) for j in range(i + 1, len(b))
            if np.all((lo[i] <= hi[j]) & (lo[j] <= hi[i]))]
    got = overlapping_boxes(lo, hi)
    assert got.shape == (len(want), 2) and [tuple(p) for p in got] == want


def test_optimal_bonds_equal_networkx_maximum_branching():
    rng = np.random.default_rng(5)
    a = rng.integers(1, 200, 600)
    b = rng.integers(1, 200, 600)
    keep = a != b
    edges = pd.DataFrame({"mother": a[keep], "child": b[keep], "weight": rng.normal(0.5, 1.0, keep.sum())})
    edges = edges.drop_duplicates(["mother", "child"])
    got = optimal_bonds(edges)
    g = nx.DiGraph()
    for m, c, w in edges[edges.weight > 0].itertuples(index=False):
        g.add_edge(int(m), int(c), weight=float(w))
    best = nx.maximum_branching(g, attr="weight")
    assert got.weight.sum() == pytest.approx(sum(g[m][c]["weight"] for m, c in best.edges()), rel=1e-12)
    assert got.child.is_unique and nx.is_forest(nx.Graph(list(zip(got.mother, got.child, strict=True))))


def _tables(found):
    return (found.chain.shapes, found.chain.bonds, found.table, penetration_table(found))


@pytest.mark.parametrize("look", LOOKS, ids=["_".join(k) for k in LOOKS])
def test_two_stages_equal_the_one_call_chain_on_both_paths(looks, look, tmp_path):
    """find_cells then analyse_labels, in memory and blockwise (one block: the core is larger
    than the stack, so the blockwise segmentation gives the whole-volume labels), give the tables
    of analyse() on the image: exactly in memory, to round-off blockwise; the appearance (detected
    once on the blockwise path) is the one in memory and travels in the segmentation record."""
    toy, model = looks[look]
    zarr_path = tmp_path / "stack.zarr"
    arr = create_zarr(zarr_path, toy.image.shape, np.uint8, toy.voxel_um)
    arr[...] = toy.image
    stack = read_stack(zarr_path)
    want = analyse(toy.image, toy.voxel_um, model, PARAMS, GEOMETRY)
    assert want.coordinated and len(want.geoms) >= 3
    assert (want.chain.appearance.walls, want.chain.appearance.resin) == look
    for memory in (True, False):
        labels = create_zarr(tmp_path / f"labels_{memory}.zarr", stack.shape, np.int32, stack.voxel_um)
        cells, record = find_cells(stack, labels, PARAMS.segment, in_memory=memory)
        # in memory the slices keep their own medians (None) unless they are left unscaled (filled)
        assert (record.gains is None) == (memory and look[0] != "filled")
        assert record.n_cells == len(cells) == labels[...].max()
        assert record.appearance == want.chain.appearance
        assert SegmentationRecord.from_attrs(record.to_attrs()) == record  # exact round trip
        found = analyse_labels(labels, stack, record, model, PARAMS.reach_um, GEOMETRY, in_memory=memory)
        assert found.chain.appearance == record.appearance
        for got, table in zip(_tables(found), _tables(want), strict=True):
            if memory:
                pd.testing.assert_frame_equal(got, table)
            else:
                pd.testing.assert_frame_equal(got, table, check_dtype=False, rtol=1e-9, atol=1e-9)
    with pytest.raises(ValueError, match="slice gains of the segmentation record"):
        analyse_labels(labels, stack, SegmentationRecord(record.n_cells, 0.2, record.low, record.high), model,
                       PARAMS.reach_um, GEOMETRY, in_memory=False)
