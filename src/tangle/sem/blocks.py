"""Cell segmentation of stacks larger than memory, in overlapping blocks with bounded peak memory.

Pass 1 reads z-slabs for the slice medians (drift gains). Then the stack's appearance is settled
once, on its central block (:func:`sample_appearance`: detected or configured, and for cells
found without walls whether septa part them), and the two thresholds are fixed from a few sample
blocks, every block oriented by that appearance (cells brighter than resin). Pass 3 segments every
block with a halo of at least one cell length around its core
(:func:`~tangle.sem.segment.label_cells`); a cell belongs to the block whose core holds its
centroid, so (with the halo longer than any cell) every cell is segmented whole, once, and written
to the output Zarr with a global label. Peak memory is set by the block plus halo, not by the
stack. What the blocks share is settled once in a :class:`BlockPlan` (:func:`plan_blocks`); each
block's cells (:func:`owned_cells`) are written in block order (:func:`write_owned`), which is what
:mod:`tangle.sem.block_jobs` splits into separate jobs with the same labels.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, fields

import numpy as np
from scipy import ndimage

from tangle.progress import track
from tangle.sem.appearance import Appearance, central_crop, resolve_appearance, touching_share, with_septa
from tangle.sem.segment import (
    SegmentParams,
    cell_thresholds,
    cell_thresholds_of_sample,
    check_foreground,
    check_voxel,
    label_cells,
    look_smooth_um,
    normalise,
    oriented_smooth,
    slice_gains,
    uses_slice_gains,
    voxel_sample,
)
from tangle.sem.stack_io import Stack
from tangle.threads import map_in_threads

SAMPLE_SIDE_VOXELS = 160


@dataclass(frozen=True)
class BlockSegmentation:
    """What :func:`segment_blockwise` found: cell count, the per-slice gains applied (ones where
    the slices were left unscaled), the resin | cell and cytoplasm | wall thresholds (normalised,
    oriented intensity) and the appearance used."""

    n_cells: int
    gains: np.ndarray
    low: float
    high: float
    appearance: Appearance


def core_blocks(shape, core):
    """Core slices of a block grid (z, y, x)."""
    starts = [range(0, s, c) for s, c in zip(shape, core, strict=True)]
    for st in itertools.product(*starts):
        yield tuple(slice(a, min(a + c, s)) for a, c, s in zip(st, core, shape, strict=True))


def block_count(shape, core_voxels: int) -> int:
    """How many blocks of core side ``core_voxels`` tile a stack of ``shape`` (those of
    :func:`core_blocks`)."""
    return math.prod(len(range(0, int(s), core_voxels)) for s in shape)


def with_halo(core, halo, shape):
    """The core slices grown by ``halo`` voxels per axis, clipped to ``shape``."""
    return tuple(
        slice(max(c.start - h, 0), min(c.stop + h, s)) for c, h, s in zip(core, halo, shape, strict=True)
    )


def stack_gains(stack: Stack, slab: int = 64, sample_per_slice: int = 200_000, seed: int = 0) -> np.ndarray:
    """Drift gain of every z-slice from its median (a random pixel sample on large slices); the
    slabs of ``slab`` slices are read on the job's threads, their samples drawn in slab order, so
    the gains do not depend on the thread count."""
    rng = np.random.default_rng(seed)
    starts = range(0, stack.shape[0], slab)
    pixels = math.prod(stack.shape[1:])
    picks = [rng.integers(0, pixels, sample_per_slice) if pixels > sample_per_slice else None for _ in starts]

    def slab_medians(i: int) -> np.ndarray:
        z0 = starts[i]
        block = np.asarray(stack.data[z0 : z0 + slab]).reshape(min(slab, stack.shape[0] - z0), -1)
        return np.median(block if picks[i] is None else block[:, picks[i]], axis=1)

    med = np.concatenate(list(map_in_threads(slab_medians, range(len(starts)))))
    return slice_gains(med)


def sample_appearance(stack: Stack, gains: np.ndarray, params: SegmentParams, seed: int = 0
                      ) -> tuple[Appearance, np.ndarray]:
    """The appearance of ``stack`` and the slice gains to apply, from its central block of at most
    :data:`SAMPLE_SIDE_VOXELS` voxels per axis, as :func:`~tangle.sem.segment.segment_cells` settles
    them on a whole stack: detected (or configured) on the block scaled by the drift ``gains``
    (unless ``params.slice_gains`` is "none"); gains set to ones where the slices are left unscaled;
    cells found without walls labelled in the block to see whether septa part them
    (:func:`~tangle.sem.appearance.with_septa`)."""
    voxel = check_voxel(stack.voxel_um)
    region = central_crop(stack.shape, SAMPLE_SIDE_VOXELS)
    flat = np.ones(stack.shape[0], dtype=np.float32)
    block = np.asarray(stack.data[region])
    seen = flat if params.slice_gains == "none" else gains
    smooth = normalise(block, voxel, params.smooth_um, seen[region[0]])
    look = resolve_appearance(smooth, voxel, np.random.default_rng(seed), params.appearance, params.resin)
    applied = gains if uses_slice_gains(params, look) else flat
    if look.oriented_walls == "none":
        smooth = oriented_smooth(block, voxel, params.smooth_um, applied[region[0]], look)
        low, high = cell_thresholds(smooth, voxel, look, params.threshold_sample, np.random.default_rng(seed))
        labels = label_cells(smooth, voxel, look, low, high, params)
        if labels.max() > 0:
            look = with_septa(look, touching_share(labels, smooth, voxel))
    return look, applied


def _sample_thresholds(stack: Stack, cores, halo, gains, look: Appearance, params: SegmentParams, rng,
                       sample_blocks: int):
    """The resin | cell and cytoplasm | wall thresholds: medians over ``sample_blocks`` random
    blocks (with halo, oriented by ``look``) of the thresholds of each (blocks of resin only are
    skipped); the foreground share of the sampled blocks is checked against
    ``params.max_foreground``. The blocks are smoothed and thresholded on the job's threads, their
    voxel samples drawn from ``rng`` in block order, so the thresholds do not depend on the thread
    count."""
    voxel = check_voxel(stack.voxel_um)
    sigma = look_smooth_um(params.smooth_um, look, voxel)
    regions = [with_halo(cores[k], halo, stack.shape) for k in rng.permutation(len(cores))[:sample_blocks]]
    smooths = list(map_in_threads(
        lambda region: oriented_smooth(stack.data[region], voxel, sigma, gains[region[0]], look), regions))
    drawn = [voxel_sample(smooth, params.threshold_sample, rng) for smooth in smooths]  # as one thread draws

    def block_thresholds(k: int):
        try:
            lo, hi = cell_thresholds_of_sample(smooths[k], drawn[k], voxel, look)
        except ValueError:  # a block of resin only
            return None
        return lo, hi, float(np.mean(smooths[k] > lo))

    found = [t for t in map_in_threads(block_thresholds, range(len(smooths))) if t is not None]
    lows, highs, shares = ([t[i] for t in found] for i in range(3))
    if not lows:
        raise ValueError(f"stack {stack.source}: no sample block holds cells: the stack holds no cells")
    check_foreground(float(np.mean(shares)), params, look)
    return float(np.median(lows)), float(np.median(highs))


@dataclass(frozen=True)
class BlockPlan:
    """What every block of a blockwise segmentation shares, settled once before any block is
    segmented: the stack's shape and voxel size, the block grid (core side, halo in voxels per
    axis) and the segmentation's per-slice gains, thresholds and appearance. Blocks are numbered
    in the order of :func:`core_blocks`; :meth:`to_attrs` is JSON-ready and round-trips exactly, so
    separate jobs segment their blocks as one process would."""

    shape: tuple[int, int, int]
    voxel_um: tuple[float, float, float]
    core_voxels: int
    halo: tuple[int, int, int]
    gains: tuple[float, ...]
    low: float
    high: float
    appearance: Appearance

    @property
    def cores(self) -> list[tuple[slice, slice, slice]]:
        """The core slices of every block, in block order."""
        return list(core_blocks(self.shape, (self.core_voxels,) * 3))

    def gain_array(self) -> np.ndarray:
        return np.asarray(self.gains, dtype=np.float32)

    def to_attrs(self) -> dict:
        """JSON-ready attributes (floats round-trip exactly)."""
        return {"shape": list(self.shape), "voxel_um": [float(v) for v in self.voxel_um],
                "core_voxels": int(self.core_voxels), "halo": list(self.halo),
                "gains": [float(g) for g in self.gains], "low": float(self.low), "high": float(self.high),
                "appearance": self.appearance.as_dict()}

    @classmethod
    def from_attrs(cls, attrs) -> BlockPlan:
        """The plan of :meth:`to_attrs` (a ValueError naming what is missing)."""
        missing = sorted({f.name for f in fields(cls)} - set(attrs))
        if missing:
            raise ValueError(f"block plan lacks {missing}: was it written by tangle.sem.plan_blocks?")
        return cls(tuple(int(s) for s in attrs["shape"]), tuple(float(v) for v in attrs["voxel_um"]),
                   int(attrs["core_voxels"]), tuple(int(h) for h in attrs["halo"]),
                   tuple(float(g) for g in attrs["gains"]), float(attrs["low"]), float(attrs["high"]),
                   Appearance.from_dict(attrs["appearance"]))


@dataclass(frozen=True)
class OwnedCells:
    """The cells one block owns (centroid in its core): labels 1..k (0 elsewhere) on the bounding
    box of their voxels, which starts at voxel ``start`` of the stack (k = 0: an empty box)."""

    start: tuple[int, int, int]
    labels: np.ndarray

    @property
    def count(self) -> int:
        return int(self.labels.max()) if self.labels.size else 0


def plan_blocks(stack: Stack, params: SegmentParams, core_voxels: int = 192, halo_um: float = 14.0,
                sample_blocks: int = 4, seed: int = 0) -> BlockPlan:
    """Settle a blockwise segmentation of ``stack``: the drift gains (:func:`stack_gains`), the
    appearance (:func:`sample_appearance`) and the two thresholds (medians over ``sample_blocks``
    random blocks); arguments as :func:`segment_blockwise`."""
    voxel = check_voxel(stack.voxel_um)
    if core_voxels < 16:
        raise ValueError(f"core_voxels={core_voxels} must be >= 16")
    if not (math.isfinite(halo_um) and halo_um > 0):
        raise ValueError(f"halo_um={halo_um} must be > 0 um")
    if sample_blocks < 1:
        raise ValueError(f"sample_blocks={sample_blocks} must be >= 1")
    halo = tuple(int(np.ceil(halo_um / v)) for v in voxel)
    look, gains = sample_appearance(stack, stack_gains(stack, seed=seed), params, seed)
    rng = np.random.default_rng(seed)
    cores = list(core_blocks(stack.shape, (core_voxels,) * 3))
    low, high = _sample_thresholds(stack, cores, halo, gains, look, params, rng, sample_blocks)
    return BlockPlan(tuple(int(s) for s in stack.shape), tuple(float(v) for v in voxel), int(core_voxels),
                     halo, tuple(float(g) for g in gains), low, high, look)


def owned_cells(stack: Stack, plan: BlockPlan, block: int, params: SegmentParams) -> OwnedCells:
    """The cells block ``block`` of ``plan`` owns: segmented on the block with its halo
    (:func:`~tangle.sem.segment.label_cells`), kept where their centroid lies in the core."""
    if tuple(stack.shape) != plan.shape:
        raise ValueError(f"stack {stack.source} has shape {stack.shape}, the block plan {plan.shape}")
    core = plan.cores[block]
    region = with_halo(core, plan.halo, plan.shape)
    gains = plan.gain_array()[region[0]]
    sigma = look_smooth_um(params.smooth_um, plan.appearance, plan.voxel_um)
    smooth = oriented_smooth(stack.data[region], plan.voxel_um, sigma, gains, plan.appearance)
    labels = label_cells(smooth, plan.voxel_um, plan.appearance, plan.low, plan.high, params)
    del smooth
    n = int(labels.max())
    if n == 0:
        return OwnedCells((0, 0, 0), np.zeros((0, 0, 0), dtype=np.int32))
    centroids = np.array(
        ndimage.center_of_mass(np.ones_like(labels, dtype=np.uint8), labels, np.arange(1, n + 1))
    )
    absolute = centroids + np.array([r.start for r in region])
    owned = np.all([(absolute[:, k] >= core[k].start) & (absolute[:, k] < core[k].stop) for k in range(3)],
                   axis=0)
    if not owned.any():
        return OwnedCells((0, 0, 0), np.zeros((0, 0, 0), dtype=np.int32))
    lut = np.zeros(n + 1, dtype=np.int32)
    lut[1:][owned] = np.arange(1, int(owned.sum()) + 1, dtype=np.int32)
    mine = lut[labels]
    box = ndimage.find_objects((mine > 0).astype(np.uint8))[0]
    return OwnedCells(tuple(r.start + b.start for r, b in zip(region, box, strict=True)), mine[box])


def write_owned(out, owned: OwnedCells, first_label: int) -> int:
    """Write a block's cells into the label volume ``out`` as labels ``first_label + 1 ...``,
    onto voxels no earlier block has claimed; the number of cells written."""
    k = owned.count
    if k == 0:
        return 0
    region = tuple(slice(a, a + n) for a, n in zip(owned.start, owned.labels.shape, strict=True))
    mine = np.where(owned.labels > 0, owned.labels + np.int32(first_label), 0).astype(np.int32)
    current = np.asarray(out[region])
    write = (mine > 0) & (current == 0)
    current[write] = mine[write]
    out[region] = current
    return k


def segment_blockwise(
    stack: Stack,
    out,
    params: SegmentParams,
    core_voxels: int = 192,
    halo_um: float = 14.0,
    sample_blocks: int = 4,
    seed: int = 0,
) -> BlockSegmentation:
    """Segment ``stack`` block by block into ``out``.

    Parameters
    ----------
    stack : Stack
        The grey-level stack (z, y, x), read one block at a time.
    out : zarr.Array or ndarray of int32, shape ``stack.shape``
        Zeros on entry; the cell labels 1..n on return.
    params : SegmentParams
    core_voxels : int
        Side of the block cores (voxels, >= 16).
    halo_um : float
        Halo around each core (um); must exceed the longest cell.
    sample_blocks : int
        Blocks the thresholds are sampled from.
    seed : int
        Seed of the pixel and block samples.

    Returns
    -------
    BlockSegmentation
        Cell count, per-slice gains, the two thresholds and the appearance used.

    See Also
    --------
    tangle.sem.block_jobs : the same blocks segmented by separate jobs, with the same labels.
    """
    if tuple(out.shape) != stack.shape:
        raise ValueError(f"out has shape {tuple(out.shape)}, the stack {stack.shape}")
    plan = plan_blocks(stack, params, core_voxels, halo_um, sample_blocks, seed)
    n_cells = 0
    for block in track(range(len(plan.cores)), desc="segmentation blocks"):
        n_cells += write_owned(out, owned_cells(stack, plan, block, params), n_cells)
    return BlockSegmentation(n_cells, plan.gain_array(), plan.low, plan.high, plan.appearance)
