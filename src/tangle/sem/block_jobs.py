"""The blockwise SEM chain split into separate jobs, each over one group of consecutive blocks (or
branches), so that a scheduler (Snakemake on local cores or through its Slurm executor) runs the
groups in parallel and reruns only the groups that are missing or failed.

Three stages fan out, each followed by a short merge that runs once:

1. cells: :func:`tangle.sem.blocks.plan_blocks` settles gains, appearance and thresholds once;
   every group job segments its blocks (:func:`write_cell_group`: the cells each block owns,
   centroid in its core, halo longer than any cell: the tile-ownership rule of blockwise
   segmentation tools such as StarDist's ``predict_instances_big``); the merge
   (:func:`merge_cell_groups`) numbers them in block order and writes the label volume;
2. shapes and contacts: per-block moment sums and contact face sums (:func:`write_contact_group`),
   merged in block order into the cell shapes and contacts (:func:`chain_from_groups`), which then
   samples the bud-scar rings and chooses bonds and branches;
3. branch geometry: every group job meshes its share of the kept branches, split by cell count
   (:func:`write_geometry_group`), read back in branch order (:func:`read_geometry_groups`).

Every merge adds the groups' parts in block order, exactly as the one-process path
(:func:`~tangle.sem.blocks.segment_blockwise`,
:func:`~tangle.sem.blockwise_chain.chain_from_label_store`) adds its blocks, so labels, shapes,
contacts, bonds, branches and geometry are bit-identical for any number of groups (tested on
small stacks; in a 1024^3 run one of 56800 bond weights differed in its last bit, from BLAS's
thread count in the bond scores, since computed as plain row sums). A group file
is written atomically (a cell group's Zarr is marked complete last), and a merge refuses a set of
groups that misses or repeats a block, or a group left incomplete.
"""

from __future__ import annotations

import json
import math
import pickle
from pathlib import Path

import numpy as np
import pandas as pd
import zarr

from tangle import io
from tangle.progress import track
from tangle.sem.analysis import require_cells
from tangle.sem.blocks import (
    BlockPlan,
    OwnedCells,
    block_count,
    core_blocks,
    owned_cells,
    with_halo,
    write_owned,
)
from tangle.sem.blockwise_chain import (
    ShapeSums,
    block_contact_sums,
    chain_from_sums,
    record_gains,
    shape_sums,
)
from tangle.sem.bonds import BondModel
from tangle.sem.branches import (
    BranchGeometry,
    BranchGeometryParams,
    branch_geometries_from_crops,
    cache_mesh_properties,
    kept_branches,
)
from tangle.sem.chain import ChainResult, SegmentationRecord
from tangle.sem.contacts import SUM_COLUMNS
from tangle.sem.segment import SegmentParams, look_smooth_um
from tangle.sem.stack_io import Stack
from tangle.threads import map_in_threads

#: A block's segmentation time grows as its voxel count (with halo) to this power: fitted to 24
#: blocks of the 1024^3 synthetic stack timed one by one (3.8 to 25.7 s, 7.4 to 28.1 M voxels; rms
#: residual 1.4 s against 1.6 s for a plain proportion). Weighting by voxels alone left the groups
#: that hold the small blocks of the stack's far faces 8-12% short of work (group jobs of 611 s
#: against 661-698 s in a four-job run), and one core idle at the end of the stage.
SEGMENTATION_COST_EXPONENT = 1.2


def block_group(shape, core_voxels: int, halo, group: int, n_groups: int,
                cost_exponent: float = 1.0) -> np.ndarray:
    """The blocks (in :func:`~tangle.sem.blocks.core_blocks` order) of group ``group`` of
    ``n_groups`` consecutive groups of nearly equal work: :func:`weighted_groups` of each block's
    voxels with a halo of ``halo`` voxels per axis (clipped to ``shape``; zeros for the cores
    alone), raised to ``cost_exponent``. Counting blocks instead would leave the groups that hold
    the thin blocks at the stack's far faces short of work, and the other groups late."""
    if not 0 <= group < n_groups:
        raise ValueError(f"group={group} must be in 0..{n_groups - 1} (n_groups={n_groups} >= 1)")
    cores = core_blocks(shape, (core_voxels,) * 3)
    voxels = np.array([math.prod(s.stop - s.start for s in with_halo(c, halo, shape)) for c in cores],
                      dtype=np.float64)
    return weighted_groups(voxels**cost_exponent, n_groups)[group]


def cell_group_blocks(plan: BlockPlan, group: int, n_groups: int) -> np.ndarray:
    """The blocks a cell group job segments: :func:`block_group` of the plan's blocks with their
    halo, weighted by :data:`SEGMENTATION_COST_EXPONENT`."""
    return block_group(plan.shape, plan.core_voxels, plan.halo, group, n_groups, SEGMENTATION_COST_EXPONENT)


def weighted_groups(weights, n_groups: int) -> list[np.ndarray]:
    """Split items 0..n-1 (in order) into ``n_groups`` consecutive groups of nearly equal total
    ``weights``: each item goes to the share its midpoint in the running total falls in, so a
    group's total misses the equal share by at most one item's weight; returns the index arrays."""
    w = np.asarray(weights, dtype=np.float64)
    if n_groups < 1:
        raise ValueError(f"n_groups={n_groups} must be >= 1")
    if w.ndim != 1 or np.any(w < 0):
        raise ValueError("weights must be a 1-D array of non-negative numbers")
    middle = np.cumsum(w) - w / 2
    total = float(w.sum())
    if total > 0:
        group = np.minimum((middle * n_groups / total).astype(np.int64), n_groups - 1)
    else:  # no weight: equal counts
        group = np.arange(len(w)) * n_groups // max(len(w), 1)
    return [np.flatnonzero(group == g) for g in range(n_groups)]


# ---- the plan -------------------------------------------------------------------------------------
def save_plan(plan: BlockPlan, path, prov: dict | None = None) -> None:
    """Write the block plan as JSON (atomically)."""
    with io.atomic_path(path) as tmp:
        Path(tmp).write_text(json.dumps(plan.to_attrs(), indent=1))
    if prov is not None:
        io.write_provenance(path, prov)


def load_plan(path) -> BlockPlan:
    """The block plan of :func:`save_plan` (a ValueError naming the file if it is not one)."""
    try:
        return BlockPlan.from_attrs(json.loads(Path(path).read_text()))
    except (json.JSONDecodeError, TypeError, KeyError, ValueError) as err:
        raise ValueError(f"{path} is not a block plan written by tangle ({err}): rerun its rule") from err


# ---- stage 1: cells -------------------------------------------------------------------------------
def write_cell_group(stack: Stack, plan: BlockPlan, params: SegmentParams, group: int, n_groups: int,
                     path) -> int:
    """Segment the blocks of group ``group`` (:func:`block_group` of the plan's blocks with their
    halo) and write the cells each owns into the Zarr group ``path`` (one array ``b<block>`` per
    block, its stack start as attribute); returns the number of cells. The group is marked complete
    last."""
    blocks = cell_group_blocks(plan, group, n_groups).tolist()
    root = zarr.open_group(str(path), mode="w")
    found = 0
    for block in track(list(blocks), desc=f"segmentation blocks of group {group}"):
        owned = owned_cells(stack, plan, block, params)
        arr = root.create_array(f"b{block}", data=owned.labels)
        arr.attrs.update({"start": list(owned.start), "cells": owned.count})
        found += owned.count
    root.attrs.update({"blocks": list(blocks), "group": group, "n_groups": n_groups, "complete": True})
    return found


def _read_groups(paths, n_items: int, what: str, blocks_of) -> list:
    """The groups' contents in order, checked to cover items 0..n_items-1 once each."""
    parts, covered = [], []
    for path in paths:
        part, items = blocks_of(path)
        parts.append(part)
        covered.extend(items)
    if covered != list(range(n_items)):
        missing = sorted(set(range(n_items)) - set(covered))
        raise ValueError(f"the {what} groups {[str(p) for p in paths]} cover {len(covered)} of {n_items} "
                         f"{what} (missing {missing[:5]}, or some twice, or out of order): were they "
                         "written with another number of groups or block size? Rerun them")
    return parts


def _open_cell_group(path):
    root = zarr.open_group(str(path), mode="r")
    if not root.attrs.get("complete"):
        raise ValueError(f"cell group {path} is incomplete (its job was interrupted): rerun it")
    return root, list(root.attrs["blocks"])


def _window(lo, hi, origin) -> tuple[slice, ...]:
    """The box [lo, hi) in the coordinates of an array that starts at ``origin``."""
    return tuple(slice(int(a - o), int(b - o)) for a, b, o in zip(lo, hi, origin, strict=True))


def merge_cell_groups(out, plan: BlockPlan, paths, threads: int | None = None) -> int:
    """Write the cells of the groups ``paths`` (:func:`write_cell_group`, in group order) into the
    label volume ``out`` (zeros on entry), numbered in block order as
    :func:`~tangle.sem.blocks.segment_blockwise` numbers them; returns the cell count.

    The same labels as writing the blocks one after another with
    :func:`~tangle.sem.blocks.write_owned` (a voxel keeps the first block's cell that claims it),
    built tile by tile instead: each tile of ``out``'s chunks (two chunks a side) is put together
    in memory from the blocks that reach into it and written once, without reading ``out`` back;
    tiles on ``threads`` threads (:func:`tangle.threads.map_in_threads`).
    """
    if tuple(out.shape) != plan.shape:
        raise ValueError(f"out has shape {tuple(out.shape)}, the block plan {plan.shape}")
    roots = _read_groups(paths, len(plan.cores), "blocks", _open_cell_group)
    owned = [root[f"b{block}"] for root in roots for block in root.attrs["blocks"]]
    owned = [a for a in owned if a.size]
    starts = np.array([a.attrs["start"] for a in owned], dtype=np.int64).reshape(-1, 3)
    stops = starts + np.array([a.shape for a in owned], dtype=np.int64).reshape(-1, 3)
    if any("cells" not in a.attrs for a in owned):
        raise ValueError(f"the cell groups {[str(p) for p in paths]} were written by an older tangle "
                         "(no cell counts): rerun them")
    counts = np.array([a.attrs["cells"] for a in owned], dtype=np.int64)
    first = np.cumsum(counts) - counts
    side = [2 * c for c in getattr(out, "chunks", out.shape)]
    grid = [math.ceil(n / d) for n, d in zip(plan.shape, side, strict=True)]
    tiles = [tuple(slice(i * d, min((i + 1) * d, n))
                   for i, d, n in zip(corner, side, plan.shape, strict=True)) for corner in np.ndindex(*grid)]

    def merge_tile(tile):
        lo = np.array([t.start for t in tile])
        hi = np.array([t.stop for t in tile])
        buf = np.zeros(tuple(hi - lo), dtype=np.int32)
        for k in np.flatnonzero(np.all((starts < hi) & (stops > lo), axis=1)):
            a, b = np.maximum(starts[k], lo), np.minimum(stops[k], hi)
            write_owned(buf, OwnedCells(tuple(a - lo), np.asarray(owned[k][_window(a, b, starts[k])])),
                        int(first[k]))
        out[tile] = buf

    for _ in track(map_in_threads(merge_tile, tiles, threads), total=len(tiles),
                   desc="merging segmentation tiles"):
        pass
    return int(counts.sum())


def labels_from_groups(out, plan: BlockPlan, paths, params: SegmentParams, source: str) -> SegmentationRecord:
    """The label volume ``out`` merged from cell groups (:func:`merge_cell_groups`) and its
    segmentation record; a ValueError naming ``source`` when the groups hold no cell. The per-cell
    table is not scanned here: the contact groups sum the same per-block moments
    (:func:`write_contact_group`) and :func:`chain_from_groups` makes the table from them."""
    n = merge_cell_groups(out, plan, paths)
    sigma = look_smooth_um(params.smooth_um, plan.appearance, plan.voxel_um)
    record = SegmentationRecord(n, sigma, plan.low, plan.high, plan.gains, plan.appearance)
    require_cells(record, params, source)
    return record


# ---- stage 2: shapes, contacts, bonds and branches ------------------------------------------------
def write_contact_group(labels, image, record: SegmentationRecord, voxel_um, reach_um: float,
                        core_voxels: int, group: int, n_groups: int, path) -> None:
    """The moment sums and contact face sums of the blocks of group ``group``, written to the
    ``.npz`` file ``path`` (atomically)."""
    gains = record_gains(record)
    blocks = block_group(labels.shape, core_voxels, (0, 0, 0), group, n_groups).tolist()
    sums = shape_sums(labels, voxel_um, record.n_cells, core_voxels, blocks)
    faces = block_contact_sums(labels, image, gains, voxel_um, record.smooth_um, reach_um, core_voxels,
                               record.appearance, blocks)
    with io.atomic_path(path) as tmp:
        with open(tmp, "wb") as fh:
            np.savez(fh, blocks=np.asarray(list(blocks), dtype=np.int64), block=sums.block, label=sums.label,
                     moments=sums.moments, box=sums.box,
                     **{f"face_{c}": faces[c].to_numpy(**({} if len(faces) else {"dtype": np.float64}))
                        for c in SUM_COLUMNS})  # a group without contacts: typed empty columns


def _open_contact_group(path):
    with np.load(path) as f:
        sums = ShapeSums(f["block"], f["label"], f["moments"], f["box"])
        faces = pd.DataFrame({c: f[f"face_{c}"] for c in SUM_COLUMNS})
        return (sums, faces), f["blocks"].tolist()


def chain_from_groups(paths, labels, image, record: SegmentationRecord, voxel_um, model: BondModel,
                      core_voxels: int) -> tuple[ChainResult, np.ndarray]:
    """Shapes, contacts (bud-scar rings sampled here), bonds and branches from the contact groups
    ``paths`` (:func:`write_contact_group`, in group order): as
    :func:`~tangle.sem.blockwise_chain.chain_from_label_store`, bit for bit."""
    parts = _read_groups(paths, block_count(labels.shape, core_voxels), "blocks", _open_contact_group)
    sums = ShapeSums.concat([s for s, _ in parts])
    found = [f for _, f in parts if len(f)]
    faces = pd.concat(found, ignore_index=True) if found else parts[0][1]
    return chain_from_sums(sums, faces, labels, image, record, voxel_um, model, core_voxels)


def save_chain(result: ChainResult, box: np.ndarray, path) -> None:
    """Write a blockwise chain result (without its label volume) and the cell boxes as a pickle."""
    with io.atomic_path(path) as tmp:
        with open(tmp, "wb") as fh:
            pickle.dump({"shapes": result.shapes, "pairs": result.pairs, "bonds": result.bonds,
                         "branch": result.branch, "appearance": result.appearance, "box": box}, fh)


def load_chain(path, labels) -> tuple[ChainResult, np.ndarray]:
    """The chain result of :func:`save_chain` on the label volume ``labels``, and the cell boxes."""
    with open(path, "rb") as fh:
        d = pickle.load(fh)
    result = ChainResult(labels, d["shapes"], d["pairs"], d["bonds"], d["branch"], None)
    result.appearance = d["appearance"]
    return result, d["box"]


# ---- stage 3: branch geometry ---------------------------------------------------------------------
def geometry_share(branch: np.ndarray, params: BranchGeometryParams, group: int,
                   n_groups: int) -> np.ndarray:
    """The kept branches (:func:`~tangle.sem.branches.kept_branches`) group ``group`` meshes:
    consecutive shares of nearly equal cell count."""
    kept = kept_branches(branch, params)
    if not 0 <= group < n_groups:
        raise ValueError(f"group={group} must be in 0..{n_groups - 1}")
    cells = np.bincount(np.asarray(branch, dtype=np.int64))[kept]
    return kept[weighted_groups(cells, n_groups)[group]]


def write_geometry_group(labels, chain: ChainResult, box: np.ndarray, voxel_um,
                         params: BranchGeometryParams, group: int, n_groups: int, path) -> int:
    """Mesh the branches of group ``group`` (:func:`geometry_share`) from label crops and pickle
    their geometries to ``path`` (atomically); returns how many."""
    share = geometry_share(chain.branch, params, group, n_groups)
    geoms = branch_geometries_from_crops(labels, chain.branch, box, voxel_um, params, only=share)
    cache_mesh_properties(geoms)
    with io.atomic_path(path) as tmp:
        with open(tmp, "wb") as fh:
            pickle.dump({"share": share.tolist(), "geoms": geoms}, fh)
    return len(geoms)


def read_geometry_groups(paths, chain: ChainResult, params: BranchGeometryParams) -> list[BranchGeometry]:
    """The geometries of the groups ``paths`` (:func:`write_geometry_group`, in group order), in
    branch order, checked to cover every kept branch once."""
    position = {int(b): k for k, b in enumerate(kept_branches(chain.branch, params))}

    def read(path):
        with open(path, "rb") as fh:
            d = pickle.load(fh)
        return d["geoms"], [position.get(int(b), -1) for b in d["share"]]

    parts = _read_groups(paths, len(position), "kept branches", read)
    return [g for part in parts for g in part]
