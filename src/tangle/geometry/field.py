"""Static fields (one or several posed solids merged on one world grid) and moving-body samples.

:class:`StaticField` builds, only when first asked, what a query needs: the overlap-volume arrays
(fractional occupancy with culling distances) or the collision arrays (flags of the cells where
the occupancy dilated by one voxel interpolates to a positive value, which makes the yes/no test
conservative: any overlap of positive volume is reported, see
:func:`tangle.geometry.queries.collides`). :class:`MovingSamples` holds a moving solid's sample
points (voxel centres with volume weights) grouped into bricks of 4^3 and chunks of 16^3 voxels.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from tangle.geometry import kernels_field as _kf
from tangle.geometry.pose import Pose
from tangle.geometry.solid import VoxelSolid, lattice_grid

BRICK_VOXELS = 4
CHUNK_VOXELS = 16


def _edt(mask: np.ndarray, spacing: np.ndarray) -> np.ndarray:
    """Culling grid: distance from every ``CULL_STRIDE``-th voxel centre (per axis) that is True to
    the nearest False voxel centre (inf when there is none), float32 rounded down."""
    st = _kf.CULL_STRIDE
    if mask.all():
        return np.full(tuple(-(-n // st) for n in mask.shape), np.inf, dtype=np.float32)
    d = ndimage.distance_transform_edt(mask, sampling=spacing)[::st, ::st, ::st]
    d32 = d.astype(np.float32)
    return np.where(d32 > d, np.nextafter(d32, np.float32(0)), d32)


def cell_mask(positive: np.ndarray) -> np.ndarray:
    """uint8 flags of the cells between voxel centres with at least one positive corner, after
    dilating ``positive`` by one voxel (26-neighbourhood)."""
    dil = ndimage.binary_dilation(positive, structure=np.ones((3, 3, 3), bool))
    out = np.zeros(tuple(n - 1 for n in dil.shape), dtype=bool)
    for a in (0, 1):
        for b in (0, 1):
            for c in (0, 1):
                out |= dil[a:dil.shape[0] - 1 + a, b:dil.shape[1] - 1 + b, c:dil.shape[2] - 1 + c]
    return out.astype(np.uint8)


def _posed_world_solid(solid: VoxelSolid, pose: Pose, spacing: np.ndarray) -> VoxelSolid:
    """The solid on the world lattice of ``spacing``; exact copy when no resampling is needed."""
    steps = solid.origin / spacing
    aligned = np.allclose(steps, np.round(steps), atol=1e-9) and np.allclose(
        solid.spacing, spacing, rtol=1e-12
    )
    if aligned and np.allclose(pose.quaternion, [1, 0, 0, 0], atol=0):
        shift = pose.translation / spacing
        if np.allclose(shift, np.round(shift), atol=1e-9):
            return VoxelSolid(solid.origin + np.round(shift) * spacing, spacing, solid.occupancy)
    n = np.array(solid.occupancy.shape)
    corners = np.array([[a, b, c] for a in (0, 1) for b in (0, 1) for c in (0, 1)]) * (n - 1)
    world = pose.apply(solid.origin + corners * solid.spacing)
    origin, shape, h = lattice_grid(world.min(axis=0), world.max(axis=0), spacing)
    occ = _kf.resample(
        solid.occupancy, solid.origin, solid.spacing, pose.matrix, pose.translation,
        origin, h, np.array(shape),
    )
    return VoxelSolid(origin, h, np.clip(occ, 0.0, 1.0))


class StaticField:
    """Posed solids merged into one world grid at the spacing of the first solid."""

    def __init__(self, solids: list[VoxelSolid], poses: list[Pose] | None = None):
        if len(solids) == 0:
            raise ValueError("solids must hold at least one VoxelSolid")
        poses = [Pose.identity()] * len(solids) if poses is None else list(poses)
        if len(poses) != len(solids):
            raise ValueError(f"poses has {len(poses)} entries for {len(solids)} solids")
        h = solids[0].spacing
        world = [_posed_world_solid(s, p, h) for s, p in zip(solids, poses, strict=True)]
        lo = np.min([w.origin for w in world], axis=0)
        hi = np.max([w.origin + (np.array(w.occupancy.shape) - 1) * h for w in world], axis=0)
        idx_lo = np.round(lo / h).astype(np.int64)
        shape = tuple(int(v) for v in np.round((hi - lo) / h).astype(np.int64) + 1)
        occ = np.zeros(shape)
        for w in world:
            off = np.round(w.origin / h).astype(np.int64) - idx_lo
            sl = tuple(slice(o, o + n) for o, n in zip(off, w.occupancy.shape, strict=True))
            occ[sl] += w.occupancy
        self._init(VoxelSolid(idx_lo * h, h, np.minimum(occ, 1.0)))

    def _init(self, solid: VoxelSolid) -> None:
        self.solid = solid
        self._overlap = None
        self._collision = None
        self._coarse = None

    @property
    def coarse(self) -> StaticField:
        """The field at twice the spacing (exact 2x2x2 block averages), built on first use."""
        if self._coarse is None:
            coarse = StaticField.__new__(StaticField)
            coarse._init(self.solid.coarsened())
            self._coarse = coarse
        return self._coarse

    @property
    def overlap_arrays(self) -> tuple:
        """(occ, dist_out, dist_in, origin, spacing), built on first use."""
        if self._overlap is None:
            s = self.solid
            occ = s.occupancy
            self._overlap = (
                occ, _edt(occ == 0.0, s.spacing), _edt(occ >= 1.0, s.spacing), s.origin, s.spacing
            )
        return self._overlap

    @property
    def collision_arrays(self) -> tuple:
        """(cell flags, dist_out, origin, spacing, component reference points); built lazily."""
        if self._collision is None:
            s = self.solid
            positive = s.occupancy > 0.0
            dil = ndimage.binary_dilation(positive, structure=np.ones((3, 3, 3), bool))
            labels, n = ndimage.label(positive, structure=np.ones((3, 3, 3), bool))
            refs = np.array(
                ndimage.maximum_position(s.occupancy, labels, index=np.arange(1, n + 1)),
                dtype=np.float64,
            ).reshape(-1, 3)
            self._collision = (
                cell_mask(positive), _edt(~dil, s.spacing), s.origin, s.spacing,
                np.ascontiguousarray(s.origin + refs * s.spacing),
            )
        return self._collision


@dataclass(frozen=True)
class MovingSamples:
    """Body-frame sample points with volume weights, grouped into bricks and chunks."""

    points: np.ndarray
    weights: np.ndarray
    brick_start: np.ndarray
    brick_centre: np.ndarray
    brick_radius: np.ndarray
    brick_weight: np.ndarray
    chunk_start: np.ndarray
    chunk_centre: np.ndarray
    chunk_radius: np.ndarray
    chunk_weight: np.ndarray

    @classmethod
    def from_solid(cls, solid: VoxelSolid, mask: np.ndarray) -> MovingSamples:
        """Samples at the centres of the voxels in ``mask``; weight = occupancy x voxel volume."""
        idx = np.argwhere(mask)
        if len(idx) == 0:
            raise ValueError("a moving body needs at least one occupied voxel")
        brick = idx // BRICK_VOXELS
        chunk = idx // CHUNK_VOXELS
        order = np.lexsort((brick[:, 2], brick[:, 1], brick[:, 0],
                            chunk[:, 2], chunk[:, 1], chunk[:, 0]))
        idx, brick, chunk = idx[order], brick[order], chunk[order]
        points = np.ascontiguousarray(solid.origin + idx * solid.spacing)
        weights = solid.occupancy[tuple(idx.T)] * solid.voxel_volume
        b_new = np.r_[True, np.any(brick[1:] != brick[:-1], axis=1)]
        c_new = np.r_[True, np.any(chunk[1:] != chunk[:-1], axis=1)]
        b_start = np.r_[np.flatnonzero(b_new), len(idx)]
        p_chunk_start = np.flatnonzero(c_new)
        c_start = np.r_[np.searchsorted(b_start[:-1], p_chunk_start), len(b_start) - 1]

        def balls(starts):
            n = len(starts) - 1
            centre = np.empty((n, 3))
            radius = np.empty(n)
            weight = np.empty(n)
            for g in range(n):
                p = points[starts[g]:starts[g + 1]]
                centre[g] = 0.5 * (p.min(axis=0) + p.max(axis=0))
                radius[g] = np.sqrt(((p - centre[g]) ** 2).sum(axis=1).max())
                weight[g] = weights[starts[g]:starts[g + 1]].sum()
            return centre, radius, weight

        bc, br, bw = balls(b_start)
        cc, cr, cw = balls(np.r_[p_chunk_start, len(idx)])
        return cls(points, np.ascontiguousarray(weights), b_start.astype(np.int64), bc, br, bw,
                   c_start.astype(np.int64), cc, cr, cw)
