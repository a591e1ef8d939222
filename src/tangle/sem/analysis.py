"""One stack from voxels to coordination numbers, in two stages that either run in memory or
blockwise with the same results: cells (:func:`find_cells`: labels into a label volume, the
per-cell table and a :class:`SegmentationRecord` of what the second stage needs), then contacts,
bonds, branches, branch geometry and coordination numbers (:func:`analyse_labels`).
:func:`analyse` runs both in memory on an image array. Also the choice of Figure 2b's mutually
entangled branches (:func:`select_figure_branches`) and the summary of coordination numbers.

A stack with fewer than two branches of ``min_branch_cells`` cells gets its cells, bonds,
branches and their geometry, but no coordination numbers (they need two):
:attr:`StackAnalysis.coordinated` says which.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from tangle.sem.blocks import segment_blockwise
from tangle.sem.blockwise_chain import chain_from_label_store, scan_shapes
from tangle.sem.bonds import BondModel
from tangle.sem.branches import (
    BranchGeometry,
    BranchGeometryParams,
    branch_geometries,
    branch_geometries_from_crops,
    branch_table,
    mesh_name,
    penetration_matrix,
)
from tangle.sem.chain import ChainParams, ChainResult, SegmentationRecord, chain_from_labels, run_chain
from tangle.sem.contacts import cell_shapes
from tangle.sem.segment import SegmentParams, check_voxel, look_smooth_um, segment_cells
from tangle.sem.stack_io import Stack, check_finite

MIN_COORDINATED_BRANCHES = 2


@dataclass
class StackAnalysis:
    """Chain result, geometry of the kept branches, the per-branch table (column ``z`` missing
    values when there are fewer than two branches) and the penetration matrix ``P[i, j]``:
    branch i's surface enters branch j's convex hull (None with fewer than two branches)."""

    chain: ChainResult
    geoms: list[BranchGeometry]
    table: pd.DataFrame
    penetrates: np.ndarray | None

    @property
    def coordinated(self) -> bool:
        """Whether coordination numbers exist (at least two branches)."""
        return self.penetrates is not None


def find_cells(stack: Stack, out, params: SegmentParams, seed: int = 0, in_memory: bool = True,
               core_voxels: int = 192) -> tuple[pd.DataFrame, SegmentationRecord]:
    """Segment the cells of ``stack`` into the label volume ``out``.

    Parameters
    ----------
    stack : Stack
        Grey-level stack (z, y, x) with finite values.
    out : zarr.Array or ndarray of int32, shape ``stack.shape``
        Zeros on entry; cell labels 1..n (0 = resin) on return.
    params : SegmentParams
    seed : int
        Seed of the segmentation's pixel (and block) samples.
    in_memory : bool
        Segment the whole stack at once (:func:`~tangle.sem.segment.segment_cells`) or block by
        block (:func:`~tangle.sem.blocks.segment_blockwise`, memory set by the block).
    core_voxels : int
        Block side of the blockwise path (voxels).

    Returns
    -------
    shapes : DataFrame
        One row per cell (:func:`~tangle.sem.contacts.cell_shapes`: label, voxels, volume_um3,
        centroid z_um y_um x_um, unit long axis, half_length_um, half_width_um, truncated).
    record : SegmentationRecord
    """
    if tuple(out.shape) != stack.shape:
        raise ValueError(f"out has shape {tuple(out.shape)}, the stack {stack.shape}")
    check_finite(stack)
    voxel = check_voxel(stack.voxel_um)
    if in_memory:
        seg = segment_cells(stack.read(), voxel, params, seed)
        out[...] = seg.labels
        gains = None if seg.slice_gains else (1.0,) * stack.shape[0]
        record = SegmentationRecord(int(seg.labels.max()), seg.smooth_um, seg.low, seg.high, gains,
                                    seg.appearance)
        return cell_shapes(seg.labels, voxel), record
    seg = segment_blockwise(stack, out, params, core_voxels=core_voxels, seed=seed)
    sigma = look_smooth_um(params.smooth_um, seg.appearance, voxel)
    record = SegmentationRecord(seg.n_cells, sigma, seg.low, seg.high, tuple(float(g) for g in seg.gains),
                                seg.appearance)
    return blockwise_shapes(out, record, voxel, core_voxels, params, stack.source), record


def blockwise_shapes(out, record: SegmentationRecord, voxel_um, core_voxels: int, params: SegmentParams,
                     source: str) -> pd.DataFrame:
    """The per-cell table of a blockwise segmentation into ``out`` (:func:`scan_shapes`); a
    ValueError naming ``source`` when it found no cell."""
    require_cells(record, params, source)
    return scan_shapes(out, voxel_um, record.n_cells, core_voxels)[0]


def require_cells(record: SegmentationRecord, params: SegmentParams, source: str) -> None:
    """A ValueError naming the stack ``source`` when its segmentation found no cell."""
    if record.n_cells == 0:
        raise ValueError(f"stack {source}: no cell of at least {params.min_cell_volume_um3} um^3 found")


def with_coordination(result: ChainResult, geoms: list[BranchGeometry],
                      geometry: BranchGeometryParams) -> StackAnalysis:
    """The chain's result with its branch geometries and, with at least two branches, their
    penetration matrix and coordination numbers.

    Parameters
    ----------
    result : ChainResult
    geoms : list of BranchGeometry
        The kept branches of ``result``.
    geometry : BranchGeometryParams
        ``penetration_tol_um``: the depth (um) inside another branch's hull that counts.

    Returns
    -------
    StackAnalysis
        Coordination numbers (how many other branches' convex hulls each branch penetrates)
        only with at least two branches; ``coordinated`` says which.
    """
    if len(geoms) < MIN_COORDINATED_BRANCHES:
        return StackAnalysis(result, geoms, branch_table(geoms, None), None)
    p = penetration_matrix(geoms, geometry.penetration_tol_um)
    return StackAnalysis(result, geoms, branch_table(geoms, p.sum(axis=1).astype(np.int64)), p)


def analyse_labels(labels, stack: Stack, record: SegmentationRecord, model: BondModel, reach_um: float,
                   geometry: BranchGeometryParams, in_memory: bool = True,
                   core_voxels: int = 192) -> StackAnalysis:
    """Contacts, bonds, branches, branch geometry and coordination numbers of segmented cells.

    Parameters
    ----------
    labels : zarr.Array or ndarray of int32, shape ``stack.shape``
        The cell labels written by :func:`find_cells`.
    stack : Stack
        The stack the cells were segmented from.
    record : SegmentationRecord
        From :func:`find_cells`.
    model : BondModel
        The calibrated bond model.
    reach_um : float
        Cells are grown by this much (um) before contacts are taken.
    geometry : BranchGeometryParams
    in_memory : bool
        Read the whole label volume (else one block or branch bounding box at a time; needs a
        ``record`` with slice gains: a blockwise one, or one that left the slices unscaled).
    core_voxels : int

    Returns
    -------
    StackAnalysis
    """
    voxel = check_voxel(stack.voxel_um)
    if tuple(labels.shape) != stack.shape:
        raise ValueError(f"labels have shape {tuple(labels.shape)}, the stack {stack.shape}")
    if in_memory:
        cells = np.asarray(labels[...])
        smooth = record.smooth(stack.read(), voxel)
        result = chain_from_labels(cells, smooth, record.high, voxel, reach_um, model)
        result.appearance = record.appearance
        del smooth
        cells_per_branch = np.bincount(result.branch, minlength=int(result.branch.max()) + 1)
        geoms = branch_geometries(result.branch_labels, cells_per_branch, voxel, geometry)
        return with_coordination(result, geoms, geometry)
    result, box = chain_from_label_store(labels, stack.data, record, voxel, reach_um, model, core_voxels)
    result.appearance = record.appearance
    geoms = branch_geometries_from_crops(labels, result.branch, box, voxel, geometry)
    return with_coordination(result, geoms, geometry)


def analyse(image: np.ndarray, voxel_um, model: BondModel, chain: ChainParams, geometry: BranchGeometryParams,
            seed: int = 0) -> StackAnalysis:
    """Cells, bonds, branches, branch geometry and coordination numbers of one stack in memory.

    Parameters
    ----------
    image : ndarray, shape (nz, ny, nx)
        Grey-level stack (integers or floats).
    voxel_um : float or sequence of 3 floats
        Voxel size (um, z y x).
    model : BondModel
    chain : ChainParams
    geometry : BranchGeometryParams
    seed : int
        Seed of the segmentation's pixel samples.

    Returns
    -------
    StackAnalysis
    """
    result = run_chain(image, voxel_um, model, chain, seed)
    cells_per_branch = np.bincount(result.branch, minlength=int(result.branch.max()) + 1)
    geoms = branch_geometries(result.branch_labels, cells_per_branch, voxel_um, geometry)
    return with_coordination(result, geoms, geometry)


def penetration_table(analysis: StackAnalysis) -> pd.DataFrame:
    """The penetration matrix of an analysis as a table of branch ids.

    Parameters
    ----------
    analysis : StackAnalysis

    Returns
    -------
    DataFrame
        Columns ``branch``, ``hull_of`` (int64): one row per pair where branch's surface enters
        the convex hull of branch ``hull_of``; empty without coordination numbers.
    """
    if not analysis.coordinated:
        empty = pd.Series([], dtype=np.int64)
        return pd.DataFrame({"branch": empty, "hull_of": empty})
    ids = np.array([g.branch for g in analysis.geoms], dtype=np.int64)
    i, j = np.nonzero(analysis.penetrates)
    return pd.DataFrame({"branch": ids[i], "hull_of": ids[j]})


def coordination_summary(z: np.ndarray) -> dict:
    """Summary of coordination numbers.

    Parameters
    ----------
    z : array_like of int, shape (n,)

    Returns
    -------
    dict
        ``branches`` (n), ``mean_z``, ``sd_z`` (sample sd, ddof 1), ``share_z1``, ``share_z2``
        (shares with z >= 1 and z >= 2); NaN where n is too small.
    """
    z = np.asarray(z, dtype=np.float64)
    if z.ndim != 1 or not np.all(np.isfinite(z)):
        raise ValueError(f"z must be a 1-D array of finite coordination numbers, got shape {z.shape}")
    return {
        "branches": int(z.size),
        "mean_z": float(z.mean()) if z.size else float("nan"),
        "sd_z": float(z.std(ddof=1)) if z.size > 1 else float("nan"),
        "share_z1": float(np.mean(z >= 1)) if z.size else float("nan"),
        "share_z2": float(np.mean(z >= 2)) if z.size else float("nan"),
    }


def select_entangled(penetrates: np.ndarray, cells: np.ndarray, size_cells: float) -> list[tuple[int, str]]:
    """Figure 2b's branches: a target and a partner that enter each other's hulls, and a third
    that enters, and is entered by, both where one exists (else the target's mutual neighbour).
    Among the candidates the branches closest to ``size_cells`` cells are taken (the paper's
    entangled branches had about 20), so a branch merged by wrong bonds is not preferred for
    being large.

    Parameters
    ----------
    penetrates : ndarray of bool, shape (n, n)
        P[i, j]: branch i enters the hull of branch j.
    cells : ndarray of int, shape (n,)
        Cells per branch.
    size_cells : float

    Returns
    -------
    list of (int, str)
        (index into the branches, role) for "target", "partner" and, where one exists, "third".
    """
    penetrates = np.asarray(penetrates, dtype=bool)
    n = len(cells)
    if penetrates.shape != (n, n):
        raise ValueError(f"penetrates has shape {penetrates.shape}, expected ({n}, {n})")
    mutual = penetrates & penetrates.T
    if not mutual.any():
        raise ValueError("no two branches enter each other's convex hulls: nothing to render")
    off = np.abs(cells - size_cells).astype(np.float64)
    score = np.where(mutual, -(off[:, None] + off[None, :]), -np.inf)
    i, j = np.unravel_index(int(np.argmax(score)), score.shape)
    rows = [(int(i), "target"), (int(j), "partner")]
    for cand in (mutual[i] & mutual[j], mutual[i].copy()):
        cand[[i, j]] = False
        if cand.any():
            rows.append((int(np.argmin(np.where(cand, off, np.inf))), "third"))
            break
    return rows


def select_figure_branches(penetrations: pd.DataFrame, branches: pd.DataFrame,
                           size_cells: float) -> pd.DataFrame:
    """The branches Figure 2b-e draw and move (:func:`select_entangled`).

    Parameters
    ----------
    penetrations : DataFrame
        Columns ``branch``, ``hull_of`` (:func:`penetration_table`; ``results/sem/penetrations.csv``).
    branches : DataFrame
        Columns ``branch``, ``cells`` (one row per analysed branch; ``results/sem/branches.csv``).
    size_cells : float
        The branch size (cells) preferred among the mutually entangled ones (> 0).

    Returns
    -------
    DataFrame
        Columns ``branch``, ``role`` ("target", "partner", "third"), ``mesh`` (the PLY file name
        in the meshes folder).

    Raises
    ------
    ValueError
        When no two branches enter each other's convex hulls, or the tables disagree.
    """
    if not (np.isfinite(size_cells) and size_cells > 0):
        raise ValueError(f"size_cells={size_cells} must be a positive number of cells")
    for table, columns in ((penetrations, ("branch", "hull_of")), (branches, ("branch", "cells"))):
        missing = sorted(set(columns) - set(table.columns))
        if missing:
            raise ValueError(f"table lacks columns {missing}")
    ids = branches["branch"].to_numpy(dtype=np.int64)
    index = {int(b): k for k, b in enumerate(ids)}
    unknown = sorted(set(penetrations["branch"]).union(penetrations["hull_of"]) - set(index))
    if unknown:
        raise ValueError(f"penetrations name branches {unknown[:5]} that the branch table lacks")
    p = np.zeros((len(ids), len(ids)), dtype=bool)
    rows = [index[int(b)] for b in penetrations["branch"]]
    p[rows, [index[int(h)] for h in penetrations["hull_of"]]] = True
    chosen = select_entangled(p, branches["cells"].to_numpy(), size_cells)
    return pd.DataFrame({"branch": [int(ids[k]) for k, _ in chosen], "role": [r for _, r in chosen],
                         "mesh": [mesh_name(int(ids[k])) for k, _ in chosen]})
