"""The SEM chain from cells to branches on label volumes larger than memory, with peak memory set
by the block, not the stack.

Cells are segmented blockwise into a Zarr label volume (:mod:`tangle.sem.blocks`). One pass over
blocks accumulates per-cell voxel moments and bounding boxes (:func:`scan_shapes`); another the
per-contact sums over the interface faces whose lower voxel lies in each block's core (so every
face counts once), reading labels with a halo of ``reach_um`` plus two voxels and the image with
the smoothing radius on top; a last pass over the image samples the bud-scar ring of every
contact in the block whose core holds the contact's centroid (:func:`scan_contacts`). Every block
of the image is seen as the segmentation saw it: scaled by the record's slice gains, smoothed and
oriented by its appearance. Bonds and branches work on the (small) tables; branch geometry reads
one branch bounding box at a time (:func:`~tangle.sem.branches.branch_geometries_from_crops`).
Given the same labels, every result equals the in-memory chain's up to the round-off of the
summed moments. The per-block sums (:class:`ShapeSums`, :func:`block_contact_sums`) are kept per
block and added in block order (:func:`chain_from_sums`), so any subset of blocks can be summed by
a separate job (:mod:`tangle.sem.block_jobs`) with bit-identical totals.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from tangle.progress import track
from tangle.sem.appearance import Appearance
from tangle.sem.blocks import core_blocks, with_halo
from tangle.sem.bonds import BondModel
from tangle.sem.chain import ChainResult, SegmentationRecord, bond_forest
from tangle.sem.contacts import (
    MOMENTS,
    RING_RADII_UM,
    SUM_COLUMNS,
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
from tangle.sem.segment import check_voxel, oriented_smooth
from tangle.threads import map_in_threads


def _check_scan(labels, image, voxel_um, core_voxels: int):
    voxel = check_voxel(voxel_um)
    shape = tuple(int(s) for s in labels.shape)
    if image is not None and tuple(int(s) for s in image.shape) != shape:
        raise ValueError(f"image has shape {tuple(image.shape)}, the labels {shape}")
    if core_voxels < 8:
        raise ValueError(f"core_voxels={core_voxels} must be >= 8")
    return voxel, shape


@dataclass(frozen=True)
class ShapeSums:
    """Per-block moment sums (:func:`~tangle.sem.contacts.moment_sums`) of the labels present in
    each block's core, kept sparse and in block order so that any split of the blocks into jobs
    adds up to the same floating-point totals: ``block`` (block index of each row), ``label``,
    ``moments`` (rows, 10) and the bounding boxes ``box`` (n_cells, 6) of the cells seen."""

    block: np.ndarray
    label: np.ndarray
    moments: np.ndarray
    box: np.ndarray

    @classmethod
    def concat(cls, parts: list[ShapeSums]) -> ShapeSums:
        """The sums of several block sets, in the order given (box: the union)."""
        box = parts[0].box.copy()
        for part in parts[1:]:
            seen, mine = part.box[:, 3] > 0, box[:, 3] > 0
            both = seen & mine
            box[both, :3] = np.minimum(box[both, :3], part.box[both, :3])
            box[both, 3:] = np.maximum(box[both, 3:], part.box[both, 3:])
            box[seen & ~mine] = part.box[seen & ~mine]
        return cls(*(np.concatenate([getattr(p, f) for p in parts]) for f in ("block", "label", "moments")),
                   box)

    def totals(self) -> np.ndarray:
        """(n_cells + 1, 10) moment sums of the whole stack, added in block order."""
        out = np.zeros((len(self.box) + 1, self.moments.shape[1]))
        order = np.argsort(self.block, kind="stable")
        for blk in np.unique(self.block):
            rows = order[self.block[order] == blk]
            out[self.label[rows]] += self.moments[rows]
        return out


def shape_sums(labels, voxel_um, n_cells: int, core_voxels: int = 192, blocks=None) -> ShapeSums:
    """:class:`ShapeSums` of the blocks ``blocks`` (indices into :func:`core_blocks`; default
    all) of a label volume read one block at a time."""
    voxel, shape = _check_scan(labels, None, voxel_um, core_voxels)
    cores = list(core_blocks(shape, (core_voxels,) * 3))
    blocks = range(len(cores)) if blocks is None else blocks
    box = np.zeros((n_cells, 6), dtype=np.int64)
    box[:, :3] = np.iinfo(np.int64).max
    parts = []
    for blk in track(list(blocks), desc="cell shape blocks"):
        lab = np.asarray(labels[cores[blk]])
        start = np.array([c.start for c in cores[blk]])
        sums = moment_sums(lab, voxel, n_cells, start)
        present = np.flatnonzero(sums[:, 0] > 0)
        parts.append((np.full(len(present), blk, dtype=np.int64), present, sums[present]))
        found = bounding_boxes(lab, n_cells)
        here = found[:, 3] > 0
        box[here, :3] = np.minimum(box[here, :3], found[here, :3] + start)
        box[here, 3:] = np.maximum(box[here, 3:], found[here, 3:] + start)
    box[box[:, 3] == 0, :3] = 0
    if not parts:
        return ShapeSums(np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros((0, len(MOMENTS))), box)
    return ShapeSums(*(np.concatenate(col) for col in zip(*parts, strict=True)), box)


def scan_shapes(labels, voxel_um, n_cells: int, core_voxels: int = 192) -> tuple[pd.DataFrame, np.ndarray]:
    """Shapes and voxel bounding boxes of the cells 1..``n_cells`` of a label volume read one
    block at a time.

    Parameters
    ----------
    labels : zarr.Array or ndarray of int, shape (nz, ny, nx)
        Cell labels (0 = resin).
    voxel_um : float or sequence of 3 floats
        Voxel size (um, z y x).
    n_cells : int
        The largest label.
    core_voxels : int
        Side of the blocks read (voxels, >= 8).

    Returns
    -------
    shapes : DataFrame
        As :func:`~tangle.sem.contacts.cell_shapes` (moments summed over blocks, so equal to it
        up to round-off).
    cell_box : ndarray of int64, shape (n_cells, 6)
        z0 y0 x0 z1 y1 x1 (stop exclusive) of each cell; zeros for an empty label.
    """
    sums = shape_sums(labels, voxel_um, n_cells, core_voxels)
    return shapes_and_boxes(sums, voxel_um, labels.shape)


def shapes_and_boxes(sums: ShapeSums, voxel_um, shape) -> tuple[pd.DataFrame, np.ndarray]:
    """The cell shapes and boxes of :func:`scan_shapes` from the :class:`ShapeSums` of every block
    of a stack of ``shape``."""
    voxel = check_voxel(voxel_um)
    return with_truncation(shapes_from_moments(sums.totals(), voxel), sums.box, tuple(shape)), sums.box


def scan_contacts(
    labels,
    image,
    gains: np.ndarray,
    wall_level: float,
    voxel_um,
    shapes: pd.DataFrame,
    smooth_um: float,
    reach_um: float,
    core_voxels: int = 192,
    appearance: Appearance | None = None,
) -> pd.DataFrame:
    """The contacts of the cells of a label volume, read one block at a time.

    Parameters
    ----------
    labels : zarr.Array or ndarray of int, shape (nz, ny, nx)
        Cell labels (0 = resin).
    image : zarr.Array, h5py.Dataset or ndarray, shape (nz, ny, nx)
        The raw stack: brightness and bud-scar rings are taken from it drift-corrected by
        ``gains``, smoothed by ``smooth_um`` and oriented by ``appearance`` as in segmentation.
    gains : ndarray of float32, shape (nz,)
        Per-slice gains.
    wall_level : float
        The intensity contact brightness is measured in.
    voxel_um : float or sequence of 3 floats
        Voxel size (um, z y x).
    shapes : DataFrame
        :func:`scan_shapes` of ``labels``.
    smooth_um : float
        Gaussian smoothing (um).
    reach_um : float
        Cells are grown by this much (um) before contacts are taken.
    core_voxels : int
    appearance : Appearance or None
        The appearance the cells were segmented with (None: the image is not reoriented).

    Returns
    -------
    DataFrame
        As :func:`~tangle.sem.contacts.contacts`, with ``ring_brightness``.
    """
    sums = block_contact_sums(labels, image, gains, voxel_um, smooth_um, reach_um, core_voxels, appearance)
    table = contacts_from_sums(sums, wall_level)
    ring = scan_ring_brightness(image, gains, voxel_um, smooth_um, table, shapes, wall_level, core_voxels,
                                appearance)
    return table.assign(ring_brightness=ring)


def block_contact_sums(labels, image, gains: np.ndarray, voxel_um, smooth_um: float, reach_um: float,
                       core_voxels: int = 192, appearance: Appearance | None = None,
                       blocks=None) -> pd.DataFrame:
    """The per-contact face sums (:func:`~tangle.sem.contacts.contact_sums`) of the blocks
    ``blocks`` (indices into :func:`core_blocks`; default all), one table per block concatenated
    in block order, so that any split of the blocks into jobs gives the same table; arguments as
    :func:`scan_contacts`."""
    voxel, shape = _check_scan(labels, image, voxel_um, core_voxels)
    if np.shape(gains) != (shape[0],):
        raise ValueError(f"gains has shape {np.shape(gains)}, expected one per z-slice ({shape[0]},)")
    reach = (int(np.ceil(reach_um / voxel.min())) + 2,) * 3
    blur = tuple(int(np.ceil(4.0 * smooth_um / v)) + 1 if smooth_um > 0 else 0 for v in voxel)
    cores = list(core_blocks(shape, (core_voxels,) * 3))
    parts = [pd.DataFrame(columns=list(SUM_COLUMNS))]
    for blk in track(list(range(len(cores)) if blocks is None else blocks), desc="contact blocks"):
        core = cores[blk]
        region = with_halo(core, reach, shape)
        lab = np.asarray(labels[region])
        offset = np.array([r.start for r in region])
        local = tuple(slice(c.start - o, c.stop - o) for c, o in zip(core, offset, strict=True))
        wide = with_halo(region, blur, shape)
        smooth = oriented_smooth(image[wide], voxel, smooth_um, gains[wide[0]], appearance)
        inner = tuple(slice(r.start - w.start, r.stop - w.start) for r, w in zip(region, wide, strict=True))
        parts.append(contact_sums(lab, smooth[inner], voxel, reach_um, offset, local))
        del lab, smooth
    found = [p for p in parts if len(p)]
    return pd.concat(found, ignore_index=True) if found else parts[0]


def scan_ring_brightness(
    image,
    gains: np.ndarray,
    voxel_um,
    smooth_um: float,
    contact_table: pd.DataFrame,
    shapes: pd.DataFrame,
    wall_level: float,
    core_voxels: int = 192,
    appearance: Appearance | None = None,
    threads: int | None = None,
) -> np.ndarray:
    """:func:`~tangle.sem.contacts.ring_brightness` of every contact, block by block: each
    contact is sampled in the block whose core holds its centroid, with the ring radius plus a
    voxel of halo, and the image smoothed over the smoothing radius on top and oriented by
    ``appearance``; blocks on ``threads`` threads (:func:`tangle.threads.map_in_threads`; the
    values do not depend on them)."""
    voxel = check_voxel(voxel_um)
    shape = tuple(int(s) for s in image.shape)
    out = np.zeros(len(contact_table))
    if len(contact_table) == 0:
        return out
    centre = contact_table[["z_um", "y_um", "x_um"]].to_numpy(dtype=np.float64)
    home = np.clip(np.rint(centre / voxel).astype(np.int64), 0, np.asarray(shape) - 1)
    reach = tuple(int(np.ceil(max(RING_RADII_UM) / v)) + 2 for v in voxel)
    blur = tuple(int(np.ceil(4.0 * smooth_um / v)) + 1 if smooth_um > 0 else 0 for v in voxel)

    def sample(core):
        inside = np.all([(home[:, k] >= c.start) & (home[:, k] < c.stop) for k, c in enumerate(core)], axis=0)
        if not inside.any():
            return inside, np.zeros(0)
        wide = with_halo(with_halo(core, reach, shape), blur, shape)
        smooth = oriented_smooth(image[wide], voxel, smooth_um, gains[wide[0]], appearance)
        samples = sample_smooth(smooth, ring_points(contact_table[inside], shapes), voxel,
                                [w.start for w in wide])
        return inside, ring_brightness(samples, wall_level)

    cores = list(core_blocks(shape, (core_voxels,) * 3))
    for inside, brightness in track(map_in_threads(sample, cores, threads), total=len(cores),
                                    desc="bud-scar ring blocks"):
        out[inside] = brightness
    return out


def chain_from_label_store(
    labels, image, record: SegmentationRecord, voxel_um, reach_um: float, model: BondModel,
    core_voxels: int = 192,
) -> tuple[ChainResult, np.ndarray]:
    """:func:`~tangle.sem.chain.chain_from_labels` of a label volume larger than memory.

    Parameters
    ----------
    labels : zarr.Array or ndarray of int32, shape (nz, ny, nx)
        Cell labels 1..n (0 = resin), read one block at a time.
    image : zarr.Array, h5py.Dataset or ndarray, shape (nz, ny, nx)
        The raw stack the cells were segmented from.
    record : SegmentationRecord
        Of the segmentation (with its slice gains, and its appearance that orients the image).
    voxel_um : float or sequence of 3 floats
        Voxel size (um, z y x).
    reach_um : float
        Cells are grown by this much (um) before contacts are taken.
    model : BondModel
    core_voxels : int

    Returns
    -------
    result : ChainResult
        ``labels`` is the given volume, ``branch_labels`` None.
    cell_box : ndarray of int64, shape (n, 6)
        Voxel bounding box of every cell (see :func:`scan_shapes`).
    """
    gains = record_gains(record)
    sums = shape_sums(labels, voxel_um, record.n_cells, core_voxels)
    faces = block_contact_sums(labels, image, gains, voxel_um, record.smooth_um, reach_um, core_voxels,
                               record.appearance)
    return chain_from_sums(sums, faces, labels, image, record, voxel_um, model, core_voxels)


def record_gains(record: SegmentationRecord) -> np.ndarray:
    """The slice gains of a segmentation record (a ValueError when it has none)."""
    gains = record.gain_array()
    if gains is None:
        raise ValueError("the blockwise chain needs the slice gains of the segmentation record (a "
                         "blockwise segmentation, or one that left the slices unscaled)")
    return gains


def chain_from_sums(sums: ShapeSums, faces: pd.DataFrame, labels, image, record: SegmentationRecord,
                    voxel_um, model: BondModel, core_voxels: int = 192) -> tuple[ChainResult, np.ndarray]:
    """:func:`chain_from_label_store` from the block sums of every block: the :class:`ShapeSums`
    and the contact face sums (:func:`block_contact_sums`), both in block order; the bud-scar rings
    are sampled here (:func:`scan_ring_brightness`). Arguments and returns as
    :func:`chain_from_label_store`."""
    gains = record_gains(record)
    shapes, box = shapes_and_boxes(sums, voxel_um, labels.shape)
    table = contacts_from_sums(faces, record.high)
    ring = scan_ring_brightness(image, gains, voxel_um, record.smooth_um, table, shapes, record.high,
                                core_voxels, record.appearance)
    pairs = pair_features(table.assign(ring_brightness=ring), shapes)
    bonds, branch = bond_forest(pairs, len(shapes), model)
    return ChainResult(labels, shapes, pairs, bonds, branch, None), box
