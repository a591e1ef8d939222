"""The blockwise chain split into group jobs (tangle.sem.block_jobs) against the one-process
blockwise path: bit-identical labels, shapes, contacts, bonds, branches and geometry for any number
of groups, at two block sizes; the merges refuse groups that miss, repeat or half-write blocks."""

import importlib.util
import itertools
import math
from pathlib import Path

import numba
import numpy as np
import pandas as pd
import pytest
import zarr
from hypothesis import given
from hypothesis import strategies as st

from tangle.sem.analysis import analyse_labels, find_cells, with_coordination
from tangle.sem.block_jobs import (
    SEGMENTATION_COST_EXPONENT,
    block_group,
    chain_from_groups,
    geometry_share,
    labels_from_groups,
    load_chain,
    load_plan,
    merge_cell_groups,
    read_geometry_groups,
    save_chain,
    save_plan,
    weighted_groups,
    write_cell_group,
    write_contact_group,
    write_geometry_group,
)
from tangle.sem.blocks import (
    OwnedCells,
    block_count,
    core_blocks,
    plan_blocks,
    stack_gains,
    with_halo,
    write_owned,
)
from tangle.sem.branches import BranchGeometryParams, kept_branches
from tangle.sem.chain import ChainParams, SegmentationRecord, calibrate
from tangle.sem.segment import SegmentParams, slice_gains
from tangle.sem.stack_io import create_zarr, read_stack

GEOMETRY = BranchGeometryParams(min_branch_cells=3)
PARAMS = ChainParams(SegmentParams(marker_depth_um=0.5))


@given(st.tuples(*[st.integers(1, 90)] * 3), st.integers(16, 40), st.integers(0, 12), st.integers(1, 12))
def test_block_groups_are_consecutive_runs_of_nearly_equal_voxels(shape, core, halo, groups):
    parts = [block_group(shape, core, (halo,) * 3, g, groups) for g in range(groups)]
    assert [i for p in parts for i in p.tolist()] == list(range(block_count(shape, core)))
    # restated: every block's voxels with its halo, clipped to the stack
    voxels = []
    for z, y, x in itertools.product(*[range(0, s, core) for s in shape]):
        voxels.append(math.prod(min(a + core + halo, s) - max(a - halo, 0)
                                for a, s in zip((z, y, x), shape, strict=True)))
    voxels = np.asarray(voxels, dtype=float)
    share = voxels.sum() / groups
    for p in parts:
        assert voxels[p].sum() <= share + voxels.max() + 1e-9


def _voxels_with_halo(shape, core, halo):
    return np.array([math.prod(s.stop - s.start for s in with_halo(c, halo, shape))
                     for c in core_blocks(shape, (core,) * 3)], dtype=float)


def test_block_groups_give_the_thin_far_blocks_to_fuller_groups():
    # 1024 = 5 x 192 + 64: four groups of 54 consecutive blocks would differ by 40% in voxels
    shape, halo = (1024,) * 3, (56, 56, 56)
    voxels = _voxels_with_halo(shape, 192, halo)
    by_count = [voxels[54 * g:54 * (g + 1)].sum() for g in range(4)]
    assert max(by_count) / min(by_count) > 1.4
    by_voxels = [voxels[block_group(shape, 192, halo, g, 4)].sum() for g in range(4)]
    assert max(by_voxels) / min(by_voxels) < 1.03


def test_cell_groups_balance_the_fitted_segmentation_cost():
    # in the power law the exponent was fitted with, groups weighted by voxels alone differ by 6%
    # (measured in a four-job run, with the earlier rounding of the shares: 611 s against 661-698 s)
    shape, halo = (1024,) * 3, (56, 56, 56)
    cost = _voxels_with_halo(shape, 192, halo) ** SEGMENTATION_COST_EXPONENT
    by_voxels = [cost[block_group(shape, 192, halo, g, 4)].sum() for g in range(4)]
    assert max(by_voxels) / min(by_voxels) > 1.05
    by_cost = [cost[block_group(shape, 192, halo, g, 4, SEGMENTATION_COST_EXPONENT)].sum() for g in range(4)]
    assert max(by_cost) / min(by_cost) < 1.02


@given(st.lists(st.integers(0, 50), max_size=60), st.integers(1, 12))
def test_weighted_groups_are_consecutive_and_balanced(weights, groups):
    parts = weighted_groups(weights, groups)
    assert [i for p in parts for i in p.tolist()] == list(range(len(weights)))
    w = np.asarray(weights, dtype=float)
    share = w.sum() / groups
    for p in parts:  # an item goes where its midpoint falls: a group misses its share by < one item
        assert abs(w[p].sum() - share) <= (w.max() if len(w) else 0) + 1e-9


def test_group_arguments_are_checked():
    with pytest.raises(ValueError, match="n_groups=0"):
        block_group((32, 32, 32), 16, (0, 0, 0), 0, 0)
    with pytest.raises(ValueError, match=r"group=3 must be in 0\.\.2"):
        block_group((32, 32, 32), 16, (0, 0, 0), 3, 3)


@pytest.fixture(scope="module")
def model(toy_training):
    return calibrate(toy_training, PARAMS)


@pytest.fixture(scope="module")
def stack(toy_stack, tmp_path_factory):
    path = tmp_path_factory.mktemp("stack") / "image.zarr"
    arr = create_zarr(path, toy_stack.image.shape, np.uint8, toy_stack.voxel_um, chunks=(16, 16, 16))
    arr[...] = toy_stack.image
    return read_stack(path)


def test_block_plan_does_not_depend_on_the_threads(stack):
    """The plan's slabs and sample blocks run on the job's threads; their random samples are drawn
    in order, so gains and thresholds equal a one-thread plan's, and the gains equal the plain
    slab-by-slab loop restated here."""
    before = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        one = plan_blocks(stack, PARAMS.segment, core_voxels=16, sample_blocks=5)
        gains_one = stack_gains(stack, slab=5, sample_per_slice=100, seed=3)
        numba.set_num_threads(min(3, numba.config.NUMBA_NUM_THREADS))
        many = plan_blocks(stack, PARAMS.segment, core_voxels=16, sample_blocks=5)
        gains_many = stack_gains(stack, slab=5, sample_per_slice=100, seed=3)
    finally:
        numba.set_num_threads(before)
    assert one.to_attrs() == many.to_attrs()
    np.testing.assert_array_equal(gains_one, gains_many)
    rng, image, med = np.random.default_rng(3), np.asarray(stack.data[...]), []
    for z0 in range(0, stack.shape[0], 5):
        block = image[z0:z0 + 5].reshape(len(image[z0:z0 + 5]), -1)
        med.extend(np.median(block[:, rng.integers(0, block.shape[1], 100)], axis=1))
    np.testing.assert_array_equal(gains_one, slice_gains(np.array(med)))


def test_drift_gains_on_a_stack_drawn_with_numpy_do_not_depend_on_the_threads(tmp_path):
    """Not our renderer's stack: noise whose slices drift in brightness; threaded slabs give the
    one-thread gains, and the gains undo the drift (each slice's median brought to a common one)."""
    rng = np.random.default_rng(11)
    drift = np.linspace(0.7, 1.3, 23)[:, None, None]
    image = np.clip(rng.normal(100, 20, (23, 40, 50)) * drift, 0, 255).astype(np.uint8)
    arr = create_zarr(tmp_path / "drawn.zarr", image.shape, np.uint8, (0.25,) * 3, chunks=(8, 16, 16))
    arr[...] = image
    stack, before = read_stack(tmp_path / "drawn.zarr"), numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        one = stack_gains(stack, slab=4, sample_per_slice=500, seed=2)
        numba.set_num_threads(min(2, numba.config.NUMBA_NUM_THREADS))
        many = stack_gains(stack, slab=4, sample_per_slice=500, seed=2)
    finally:
        numba.set_num_threads(before)
    np.testing.assert_array_equal(one, many)
    levelled = np.median(image.reshape(23, -1), axis=1) * one
    assert levelled.std() / levelled.mean() < 0.03 < drift.std() / drift.mean()


def _one_process(stack, model, core, folder):
    labels = create_zarr(folder / "labels.zarr", stack.shape, np.int32, stack.voxel_um, chunks=(16, 16, 16))
    _, record = find_cells(stack, labels, PARAMS.segment, in_memory=False, core_voxels=core)
    found = analyse_labels(labels, stack, record, model, PARAMS.reach_um, GEOMETRY, in_memory=False,
                           core_voxels=core)
    return np.asarray(labels[...]), record, found


def _in_groups(stack, model, core, groups, folder):
    """The chain as the workflow's group jobs run it, every stage split into ``groups`` groups,
    each stage's files written and read back as separate jobs would."""
    plan_path = folder / "plan.json"
    save_plan(plan_blocks(stack, PARAMS.segment, core_voxels=core), plan_path)
    plan = load_plan(plan_path)
    cells = [folder / f"cells_{g}.zarr" for g in range(groups)]
    for g, path in enumerate(cells):
        write_cell_group(stack, plan, PARAMS.segment, g, groups, path)
    labels = create_zarr(folder / "labels.zarr", stack.shape, np.int32, stack.voxel_um, chunks=(16, 16, 16))
    record = labels_from_groups(labels, plan, cells, PARAMS.segment, "the test stack")
    contacts = [folder / f"contacts_{g}.npz" for g in range(groups)]
    for g, path in enumerate(contacts):
        write_contact_group(labels, stack.data, record, stack.voxel_um, PARAMS.reach_um, core, g, groups,
                            path)
    chain, box = chain_from_groups(contacts, labels, stack.data, record, stack.voxel_um, model, core)
    save_chain(chain, box, folder / "chain.pkl")
    chain, box = load_chain(folder / "chain.pkl", labels)
    geometry = [folder / f"geometry_{g}.pkl" for g in range(groups)]
    for g, path in enumerate(geometry):
        write_geometry_group(labels, chain, box, stack.voxel_um, GEOMETRY, g, groups, path)
    geoms = read_geometry_groups(geometry, chain, GEOMETRY)
    return np.asarray(labels[...]), record, with_coordination(chain, geoms, GEOMETRY), (plan, cells, contacts)


@pytest.mark.parametrize("core", [16, 24])
def test_any_number_of_groups_gives_the_one_process_results_bit_for_bit(stack, model, core, tmp_path):
    want_labels, want_record, want = _one_process(stack, model, core, tmp_path)
    n_blocks = int(np.prod([-(-s // core) for s in stack.shape]))
    assert n_blocks >= 8 and want.coordinated and len(want.geoms) >= 3
    for groups in (1, 3, n_blocks + 2):  # one job, a few, and more jobs than blocks (some empty)
        folder = tmp_path / f"g{groups}"
        folder.mkdir()
        labels, record, got, _ = _in_groups(stack, model, core, groups, folder)
        np.testing.assert_array_equal(labels, want_labels)
        assert record == want_record
        for name in ("shapes", "pairs", "bonds"):
            pd.testing.assert_frame_equal(getattr(got.chain, name), getattr(want.chain, name))
        np.testing.assert_array_equal(got.chain.branch, want.chain.branch)
        pd.testing.assert_frame_equal(got.table, want.table)
        np.testing.assert_array_equal(got.penetrates, want.penetrates)
        for g, w in zip(got.geoms, want.geoms, strict=True):
            np.testing.assert_array_equal(g.mesh.vertices, w.mesh.vertices)


def test_merged_labels_do_not_depend_on_the_threads(stack, model, tmp_path):
    """Tiles merged on one thread, on three, and on tiles that cut every block: the labels of
    writing the blocks one after another (write_owned)."""
    _, _, _, (plan, cells, _) = _in_groups(stack, model, 16, 3, tmp_path)
    sequential = np.zeros(plan.shape, dtype=np.int32)
    n = 0
    for path in cells:
        root = zarr.open_group(str(path), mode="r")
        for block in root.attrs["blocks"]:
            arr = root[f"b{block}"]
            n += write_owned(sequential, OwnedCells(tuple(arr.attrs["start"]), np.asarray(arr[...])), n)
    for threads, chunks in ((1, (16, 16, 16)), (3, (16, 16, 16)), (2, (5, 7, 3))):
        out = zarr.create_array(store={}, shape=plan.shape, chunks=chunks, dtype=np.int32, fill_value=0)
        assert merge_cell_groups(out, plan, cells, threads=threads) == n
        np.testing.assert_array_equal(out[...], sequential)


def test_merges_refuse_missing_repeated_or_half_written_groups(stack, model, tmp_path):
    _, _, found, (plan, cells, contacts) = _in_groups(stack, model, 24, 3, tmp_path)
    out = np.zeros(plan.shape, dtype=np.int32)
    with pytest.raises(ValueError, match=r"cover \d+ of 27 blocks \(missing \["):
        merge_cell_groups(out, plan, cells[:2])
    with pytest.raises(ValueError, match="some twice"):
        merge_cell_groups(out, plan, [cells[0], cells[0], cells[1], cells[2]])
    zarr.open_group(str(cells[1]), mode="a").attrs["complete"] = False  # as a job killed mid-write
    with pytest.raises(ValueError, match=r"cells_1.zarr is incomplete \(its job was interrupted\): rerun it"):
        merge_cell_groups(out, plan, cells)
    labels = zarr.open_array(str(tmp_path / "labels.zarr"), mode="r")
    record = SegmentationRecord(int(labels[...].max()), 0.2, plan.low, plan.high, plan.gains, plan.appearance)
    with pytest.raises(ValueError, match="blocks groups"):
        chain_from_groups(contacts[::-1], labels, stack.data, record, stack.voxel_um, model, 24)
    kept = kept_branches(found.chain.branch, GEOMETRY)
    shares = [geometry_share(found.chain.branch, GEOMETRY, g, 2) for g in range(2)]
    np.testing.assert_array_equal(np.concatenate(shares), kept)
    (tmp_path / "plan.json").write_text("{}")
    with pytest.raises(ValueError, match="plan.json is not a block plan written by tangle"):
        load_plan(tmp_path / "plan.json")


def test_the_job_plan_adds_its_stages_and_divides_the_fanned_out_ones_by_the_cores():
    from tangle.sem.job_plan import MEASURED, plan_stages, projected_wall_seconds

    shape = (512, 512, 512)
    start = MEASURED.job_start_s
    assert start > 0
    one = plan_stages(shape, 0.25, 192, 1)
    many = plan_stages(shape, 0.25, 192, 27)
    # 27 blocks of 192^3 (+ a 56-voxel halo, clipped to the stack): one job per block
    assert [s.jobs for s in many] == [1, 27, 1, 27, 1, 27, 1]
    assert one[1].seconds_per_job == pytest.approx(start + 27 * 304**3 * MEASURED.cells_ns * 1e-9)
    # the work is divided among the jobs, the start-up is paid by each
    assert many[1].seconds_per_job - start == pytest.approx((one[1].seconds_per_job - start) / 27)
    serial = projected_wall_seconds(one, 1)
    assert serial == pytest.approx(sum(s.seconds_per_job for s in one))
    merges = sum(one[k].seconds_per_job for k in (0, 2, 4, 6))  # the plan and the three merges
    fanned_work = serial - merges - 3 * start
    assert projected_wall_seconds(many, 27) == pytest.approx(merges + 3 * start + fanned_work / 27)
    # ten cores: three rounds of jobs per fanned-out stage, each round paying the start-up
    assert projected_wall_seconds(many, 10) == pytest.approx(merges + 9 * start + 3 * fanned_work / 27)
    with pytest.raises(ValueError, match="block_jobs=0"):
        plan_stages(shape, 0.25, 192, 0)
    # the merges' memory grows with the stack; the last merge's also with the dense penetration
    # matrix of its branches (19 GB of a 4000^3 stack at 0.25 um)
    cube = plan_stages((4000,) * 3, 0.25, 192, 64)
    voxels, branches = 4000.0**3, 1000.0**3 * MEASURED.branches_per_um3
    assert cube[2].mem_mb == pytest.approx(MEASURED.cells_merge_mem.mb(voxels))
    assert cube[4].mem_mb == pytest.approx(MEASURED.bonds_mem.mb(voxels))
    assert cube[6].mem_mb == pytest.approx(MEASURED.tables_mem.mb(voxels) + branches**2 / 1e6)
    assert MEASURED.bonds_mem.mb(2 * voxels) > MEASURED.bonds_mem.mb(voxels) > MEASURED.bonds_mem.base_mb


def test_group_job_resources_come_from_exactly_one_stage_of_the_plan(stack, tmp_path):
    from types import SimpleNamespace

    from tangle.sem.job_plan import plan_stages
    from tangle.workflow.sem import group_job_resource

    save_plan(plan_blocks(stack, PARAMS.segment, core_voxels=16), tmp_path / "plan.json")
    plan = load_plan(tmp_path / "plan.json")
    stages = plan_stages(plan.shape, min(plan.voxel_um), 16, 3)
    geometry = next(s for s in stages if s.stage == "branch geometry: branch groups")
    assert len({s.mem_mb for s in stages}) > 1  # so that the wrong stage would show
    estimate = group_job_resource("branch geometry", "mem_mb", 3)
    assert estimate(None, SimpleNamespace(plan=tmp_path / "plan.json")) == int(2 * geometry.mem_mb + 1000)
    with pytest.raises(ValueError, match="exactly one"):
        group_job_resource("cells: block", "mem_mb", 3)  # the plan and the groups
    with pytest.raises(ValueError, match="exactly one"):
        group_job_resource("no such stage", "mem_mb", 3)


def test_a_stack_drawn_without_our_generator_splits_into_groups_bit_for_bit(model, tmp_path):
    """Sphere chains drawn directly with numpy (tests/sem/test_independent_stacks.py), not by
    tangle's renderer: the group path equals the one-process path on them too."""
    spec = importlib.util.spec_from_file_location("independent_stacks",
                                                  Path(__file__).with_name("test_independent_stacks.py"))
    drawing = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(drawing)
    centres, radii, _ = drawing.sphere_chains(seed=5)
    image, truth = drawing.draw_stack(centres, radii, drawing.LOOKS[("bright_walls", "dark")])
    arr = create_zarr(tmp_path / "drawn.zarr", image.shape, np.uint8, drawing.VOXEL_UM, chunks=(32, 32, 32))
    arr[...] = image
    drawn = read_stack(tmp_path / "drawn.zarr")
    want_labels, want_record, want = _one_process(drawn, model, 48, tmp_path)
    assert want_record.n_cells >= 0.9 * truth.max()  # the drawn cells are found
    (tmp_path / "groups").mkdir()
    labels, record, got, _ = _in_groups(drawn, model, 48, 4, tmp_path / "groups")
    np.testing.assert_array_equal(labels, want_labels)
    assert record == want_record
    for name in ("shapes", "pairs", "bonds"):
        pd.testing.assert_frame_equal(getattr(got.chain, name), getattr(want.chain, name))
    pd.testing.assert_frame_equal(got.table, want.table)


def test_merged_groups_without_a_cell_stop_with_the_stack_named(stack, tmp_path):
    """The fanned-out merge of a stack where the block plan finds no cell (here: the plan of a
    stack with cells, applied to plain resin) stops with a message naming the stack."""
    plan = plan_blocks(stack, PARAMS.segment, core_voxels=24)
    resin_path = tmp_path / "resin.zarr"
    resin = create_zarr(resin_path, stack.shape, np.uint8, stack.voxel_um, chunks=(16, 16, 16))
    resin[...] = np.uint8(np.median(np.asarray(stack.data[...])))
    empty = read_stack(resin_path)
    cells = [tmp_path / f"cells_{g}.zarr" for g in range(2)]
    for g, path in enumerate(cells):
        assert write_cell_group(empty, plan, PARAMS.segment, g, 2, path) == 0
    labels = create_zarr(tmp_path / "labels.zarr", stack.shape, np.int32, stack.voxel_um)
    with pytest.raises(ValueError, match=r"stack resin\.zarr: no cell of at least"):
        labels_from_groups(labels, plan, cells, PARAMS.segment, "resin.zarr")
