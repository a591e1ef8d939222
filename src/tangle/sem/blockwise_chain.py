"""The SEM chain on stacks larger than memory, with peak memory set by the block, not the stack.

Cells are segmented blockwise into a Zarr label volume (:mod:`tangle.sem.blocks`). One more pass
over blocks accumulates per-cell voxel moments and bounding boxes over each block's core, and
per-contact sums over the interface faces whose lower voxel lies in the core (so every face counts
once), reading labels with a halo of ``reach_um`` plus two voxels and the image with the smoothing
radius on top. A last pass over the image samples the bud-scar ring of every contact in the block
whose core holds the contact's centroid. Bonds and branches work on the (small) tables; branch
geometry reads one branch bounding box at a time. Given the same labels, every result equals the
in-memory chain's.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from tangle.sem.analysis import StackAnalysis, with_coordination
from tangle.sem.blocks import core_blocks, segment_blockwise, with_halo
from tangle.sem.bonds import BondModel, branches, optimal_bonds
from tangle.sem.branches import (
    BranchGeometryParams,
    branch_geometries_from_crops,
)
from tangle.sem.chain import ChainParams, ChainResult
from tangle.sem.contacts import (
    RING_RADII_UM,
    bounding_boxes,
    contact_sums,
    contacts_from_sums,
    moment_sums,
    pair_features,
    ring_brightness,
    ring_points,
    sample_smooth,
    shapes_from_moments,
    with_truncation,
)
from tangle.sem.segment import check_voxel, normalise
from tangle.sem.stack_io import Stack, create_zarr


@dataclass
class LabelScan:
    """Cell shapes (as :func:`~tangle.sem.contacts.cell_shapes`), cell voxel bounding boxes
    (n, 6: z0 y0 x0 z1 y1 x1, stop exclusive, zeros for an empty label) and the contact table
    (as :func:`~tangle.sem.contacts.contacts`, with ``ring_brightness``)."""

    shapes: pd.DataFrame
    cell_box: np.ndarray
    contacts: pd.DataFrame


def scan_labels(
    labels,
    image,
    gains: np.ndarray,
    wall_level: float,
    voxel_um,
    n_cells: int,
    smooth_um: float,
    reach_um: float,
    core_voxels: int = 192,
) -> LabelScan:
    """Shapes, bounding boxes and contacts of the cells 1..``n_cells`` of ``labels`` (Zarr or
    numpy), with the brightness and bud-scar rings from ``image`` (raw stack, same shape)
    drift-corrected by ``gains`` (per z-slice) and smoothed by ``smooth_um`` (um) as in
    segmentation."""
    voxel = check_voxel(voxel_um)
    shape = tuple(int(s) for s in labels.shape)
    if tuple(int(s) for s in image.shape) != shape:
        raise ValueError(f"image has shape {tuple(image.shape)}, the labels {shape}")
    if core_voxels < 8:
        raise ValueError(f"core_voxels={core_voxels} must be >= 8")
    reach = (int(np.ceil(reach_um / voxel.min())) + 2,) * 3
    blur = tuple(int(np.ceil(4.0 * smooth_um / v)) + 1 if smooth_um > 0 else 0 for v in voxel)
    moments = np.zeros((n_cells + 1, 10))
    box = np.zeros((n_cells, 6), dtype=np.int64)
    box[:, :3] = np.iinfo(np.int64).max
    parts = []
    for core in core_blocks(shape, (core_voxels,) * 3):
        region = with_halo(core, reach, shape)
        lab = np.asarray(labels[region])
        offset = np.array([r.start for r in region])
        local = tuple(slice(c.start - o, c.stop - o) for c, o in zip(core, offset, strict=True))
        moments += moment_sums(lab, voxel, n_cells, offset, local)
        start = np.array([c.start for c in core])
        found = bounding_boxes(lab[local], n_cells)
        here = found[:, 3] > 0
        box[here, :3] = np.minimum(box[here, :3], found[here, :3] + start)
        box[here, 3:] = np.maximum(box[here, 3:], found[here, 3:] + start)
        wide = with_halo(region, blur, shape)
        smooth = normalise(image[wide], voxel, smooth_um, gains[wide[0]])
        inner = tuple(slice(r.start - w.start, r.stop - w.start) for r, w in zip(region, wide, strict=True))
        parts.append(contact_sums(lab, smooth[inner], voxel, reach_um, offset, local))
        del lab, smooth
    box[box[:, 3] == 0, :3] = 0
    found = [p for p in parts if len(p)]
    sums = pd.concat(found, ignore_index=True) if found else parts[0]
    shapes = with_truncation(shapes_from_moments(moments, voxel), box, shape)
    table = contacts_from_sums(sums, wall_level)
    ring = scan_ring_brightness(image, gains, voxel, smooth_um, table, shapes, wall_level, core_voxels)
    return LabelScan(shapes, box, table.assign(ring_brightness=ring))


def scan_ring_brightness(
    image,
    gains: np.ndarray,
    voxel_um,
    smooth_um: float,
    contact_table: pd.DataFrame,
    shapes: pd.DataFrame,
    wall_level: float,
    core_voxels: int = 192,
) -> np.ndarray:
    """:func:`~tangle.sem.contacts.ring_brightness` of every contact, block by block: each
    contact is sampled in the block whose core holds its centroid, with the ring radius plus a
    voxel of halo, and the image smoothed over the smoothing radius on top."""
    voxel = check_voxel(voxel_um)
    shape = tuple(int(s) for s in image.shape)
    out = np.zeros(len(contact_table))
    if len(contact_table) == 0:
        return out
    centre = contact_table[["z_um", "y_um", "x_um"]].to_numpy(dtype=np.float64)
    home = np.clip(np.rint(centre / voxel).astype(np.int64), 0, np.asarray(shape) - 1)
    reach = tuple(int(np.ceil(max(RING_RADII_UM) / v)) + 2 for v in voxel)
    blur = tuple(int(np.ceil(4.0 * smooth_um / v)) + 1 if smooth_um > 0 else 0 for v in voxel)
    for core in core_blocks(shape, (core_voxels,) * 3):
        inside = np.all([(home[:, k] >= c.start) & (home[:, k] < c.stop) for k, c in enumerate(core)], axis=0)
        if not inside.any():
            continue
        region = with_halo(core, reach, shape)
        wide = with_halo(region, blur, shape)
        smooth = normalise(image[wide], voxel, smooth_um, gains[wide[0]])
        points = ring_points(contact_table[inside], shapes)
        samples = sample_smooth(smooth, points, voxel, [w.start for w in wide])
        out[inside] = ring_brightness(samples, wall_level)
        del smooth
    return out


def analyse_blockwise(
    stack: Stack,
    model: BondModel,
    chain: ChainParams,
    geometry: BranchGeometryParams,
    workdir: str | Path,
    seed: int = 0,
    core_voxels: int = 192,
) -> StackAnalysis:
    """:func:`~tangle.sem.analysis.analyse` of a stack larger than memory; the cell labels go to
    ``workdir/labels.zarr`` (``chain.labels`` is that Zarr array, ``chain.branch_labels`` None)."""
    voxel = check_voxel(stack.voxel_um)
    labels = create_zarr(Path(workdir) / "labels.zarr", stack.shape, np.int32, voxel)
    seg = segment_blockwise(stack, labels, chain.segment, core_voxels=core_voxels, seed=seed)
    scan = scan_labels(
        labels,
        stack.data,
        seg.gains,
        seg.high,
        voxel,
        seg.n_cells,
        chain.segment.smooth_um,
        chain.reach_um,
        core_voxels,
    )
    pairs = pair_features(scan.contacts, scan.shapes)
    bonds = optimal_bonds(model.edge_weights(pairs))
    branch = branches(len(scan.shapes), bonds)
    geoms = branch_geometries_from_crops(labels, branch, scan.cell_box, voxel, geometry)
    return with_coordination(ChainResult(labels, scan.shapes, pairs, bonds, branch, None), geoms,
                             geometry)
