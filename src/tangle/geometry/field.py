"""Static fields (one or several posed solids merged on one world lattice) and the argument
bundles of the engine's kernels, built here and only here.

:class:`StaticField` merges static solids and builds, only when first asked, the sparse node field
of overlap volumes (:class:`tangle.geometry.kernels_field.FieldArrays`) and the exact surface
index of the yes/no test (:class:`tangle.geometry.kernels_collision.SurfaceArrays`).
:func:`moving_arrays` groups a moving solid's occupancy bricks for the overlap kernel.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

from tangle.geometry import kernels_collision as _kc
from tangle.geometry import kernels_field as _kf
from tangle.geometry.pose import Pose
from tangle.geometry.solid import BRICK, EMPTY, FULL, VoxelSolid, lattice_grid
from tangle.geometry.surface import Surface

GROUP = 4  # bricks per chunk side, chunks per super-chunk side


def _posed_world_solid(solid: VoxelSolid, pose: Pose, spacing: np.ndarray) -> VoxelSolid:
    """The solid on the world lattice of ``spacing``; an exact copy when no resampling is needed
    (identity rotation, translation by whole bricks of the lattice)."""
    same_h = np.allclose(solid.spacing, spacing, rtol=1e-12)
    if same_h and np.allclose(pose.quaternion, [1, 0, 0, 0], atol=0):
        shift = (solid.phase + pose.translation) / (BRICK * spacing)
        if np.allclose(shift, np.round(shift), atol=1e-9):
            return VoxelSolid(spacing, np.zeros(3), solid.brick_lo + np.round(shift).astype(int),
                              solid.top, solid.bricks)
    n = np.array(solid.shape)
    corners = np.array([[a, b, c] for a in (0, 1) for b in (0, 1) for c in (0, 1)]) * (n - 1)
    world = pose.apply(solid.origin + corners * solid.spacing)
    i0, shape, h = lattice_grid(world.min(axis=0), world.max(axis=0), spacing)
    occ = _kf.resample(solid.occupancy, solid.origin, solid.spacing, pose.matrix,
                       pose.translation, i0 * h, h, np.array(shape))
    return VoxelSolid.from_dense(i0 * h, h, np.clip(occ, 0.0, 1.0))


def merge_solids(solids: list[VoxelSolid]) -> VoxelSolid:
    """Union of solids on one lattice (same spacing and phase): occupancies added, capped at 1."""
    h, phase = solids[0].spacing, solids[0].phase
    for s in solids[1:]:
        if not (np.allclose(s.spacing, h, rtol=1e-12) and np.allclose(s.phase, phase, atol=1e-9)):
            raise ValueError("solids to merge must share spacing and lattice phase")
    if len(solids) == 1:
        return solids[0]
    lo = np.min([s.brick_lo for s in solids], axis=0)
    hi = np.max([s.brick_lo + s.top.shape for s in solids], axis=0)
    dense_top = np.full(tuple(hi - lo), EMPTY, dtype=np.int32)
    acc = []  # stored bricks of the union, built by numpy sums per brick position
    index = {}
    for s in solids:
        off = s.brick_lo - lo
        for pos in np.argwhere(s.top != EMPTY):
            key = tuple(pos + off)
            b = s.top[tuple(pos)]
            if dense_top[key] == FULL:
                continue
            if b == FULL:
                dense_top[key] = FULL
                continue
            if key not in index:
                index[key] = len(acc)
                acc.append(np.zeros((BRICK,) * 3))
            acc[index[key]] += s.bricks[b]
    stored = []
    for key, i in index.items():
        if dense_top[key] == FULL:
            continue
        blk = np.minimum(acc[i], 1.0)
        if blk.min() == 1.0:
            dense_top[key] = FULL
            continue
        dense_top[key] = len(stored)
        stored.append(blk)
    bricks = np.array(stored) if stored else np.zeros((0, BRICK, BRICK, BRICK))
    return VoxelSolid(h, phase, lo, dense_top, bricks)


def field_arrays(solid: VoxelSolid) -> _kf.FieldArrays:
    """The sparse node field of ``solid`` (see :mod:`tangle.geometry.kernels_field`), padded by
    one uniform-zero brick on every side."""
    top = np.pad(solid.top, 1, constant_values=EMPTY)
    nonempty = top != EMPTY
    notfull = top != FULL
    box = np.ones((3, 3, 3), bool)
    mixed = ndimage.binary_dilation(nonempty, box) & ndimage.binary_dilation(notfull, box)
    cand = np.argwhere(mixed).astype(np.int64)
    nodes, state = _kf.node_bricks(top, solid.bricks, cand)
    ftop = np.where(top == FULL, _kf.UNIFORM_ONE, _kf.UNIFORM_ZERO).astype(np.int32)
    keep = state == 0
    ftop[tuple(cand[state == _kf.UNIFORM_ONE].T)] = _kf.UNIFORM_ONE
    ftop[tuple(cand[state == _kf.UNIFORM_ZERO].T)] = _kf.UNIFORM_ZERO
    ftop[tuple(cand[keep].T)] = np.arange(int(keep.sum()), dtype=np.int32)
    side = BRICK * solid.spacing
    stored = ftop >= 0
    near = (ndimage.distance_transform_edt(~stored, sampling=side) if stored.any()
            else np.full(ftop.shape, np.inf))
    near32 = near.astype(np.float32)
    near32 = np.where(near32 > near, np.nextafter(near32, np.float32(0)), near32)
    origin = solid.phase + (solid.brick_lo - 1) * side
    return _kf.FieldArrays(
        ftop, np.ascontiguousarray(nodes[keep]), np.ascontiguousarray(near32), origin,
        solid.spacing.copy(), 1.0 / solid.spacing, origin + side,
        origin + (np.array(ftop.shape) - 1) * side,
    )


def _balls(points: np.ndarray, first: np.ndarray, n_total: int, weights: np.ndarray):
    """Bounding balls (centre, radius) and total weight of consecutive groups of points."""
    starts = np.r_[first, n_total]
    lo = np.minimum.reduceat(points, first, axis=0)
    hi = np.maximum.reduceat(points, first, axis=0)
    centre = 0.5 * (lo + hi)
    owner = np.repeat(np.arange(len(first)), np.diff(starts))
    radius = np.sqrt(np.maximum.reduceat(np.sum((points - centre[owner]) ** 2, axis=1), first))
    return centre, radius, np.add.reduceat(weights, first)


def moving_arrays(solid: VoxelSolid) -> _kf.MovingArrays:
    """The moving-body bundle of ``solid``: its non-empty bricks sorted into chunks and
    super-chunks of ``GROUP``^3, each with a bounding ball (body frame) and its volume."""
    pos = np.argwhere(solid.top != EMPTY)
    if len(pos) == 0:
        raise ValueError("a moving body needs at least one occupied voxel")
    keys = [pos // (GROUP * GROUP), pos // GROUP]
    order = np.lexsort(tuple(k[:, d] for k in ([pos] + keys[::-1]) for d in (2, 1, 0)))
    pos = pos[order]
    keys = [k[order] for k in keys]
    h = solid.spacing
    b_occ = solid.top[tuple(pos.T)].astype(np.int64)
    vv = solid.voxel_volume
    weight = np.where(b_occ == FULL, BRICK**3 * vv,
                      solid.bricks.sum(axis=(1, 2, 3))[np.maximum(b_occ, 0)] * vv)
    first_voxel = solid.origin + pos * BRICK * h
    centre = first_voxel + 0.5 * (BRICK - 1) * h
    radius = np.full(len(pos), 0.5 * (BRICK - 1) * float(np.linalg.norm(h)))
    sup, chk = (np.flatnonzero(np.r_[True, np.any(k[1:] != k[:-1], axis=1)]) for k in keys)
    # chunk and super balls bound their bricks' balls
    cc, cr, cw = _balls(centre, chk, len(pos), weight)
    cr = cr + radius[0]
    sc, sr, sw = _balls(centre, sup, len(pos), weight)
    sr = sr + radius[0]
    c_start = np.r_[chk, len(pos)].astype(np.int64)
    s_start = np.r_[np.searchsorted(chk, sup), len(chk)].astype(np.int64)
    return _kf.MovingArrays(
        np.ascontiguousarray(solid.bricks), b_occ, np.ascontiguousarray(first_voxel),
        np.ascontiguousarray(centre), radius, weight, c_start, cc, cr, cw, s_start, sc, sr, sw,
        h.copy(),
    )


class StaticField:
    """Posed static solids merged into one world grid at the spacing of the first solid.

    Parameters
    ----------
    solids : list of VoxelSolid
        The static solids (body frames).
    poses : list of Pose, optional
        Their poses (default: identity). A rotated pose, or a translation off the brick lattice,
        is resampled trilinearly onto the world lattice; otherwise the solid is copied exactly.
    surfaces : list of Surface, optional
        Their exact surfaces (body frames), needed by the yes/no test (:meth:`from_bodies` passes
        them).
    """

    def __init__(self, solids, poses=None, surfaces=None):
        solids = list(solids)
        if len(solids) == 0:
            raise ValueError("solids must hold at least one VoxelSolid")
        for s in solids:
            if not isinstance(s, VoxelSolid):
                raise TypeError(f"solids must be VoxelSolid objects, got {type(s).__name__}")
        poses = [Pose.identity()] * len(solids) if poses is None else list(poses)
        if len(poses) != len(solids):
            raise ValueError(f"poses has {len(poses)} entries for {len(solids)} solids")
        for p in poses:
            if not isinstance(p, Pose):
                raise TypeError(f"poses must be Pose objects, got {type(p).__name__}")
        if surfaces is not None:
            surfaces = list(surfaces)
            if len(surfaces) != len(solids) or not all(isinstance(x, Surface) for x in surfaces):
                raise ValueError("surfaces must hold one Surface per solid")
            surfaces = [x.posed(p.matrix, p.translation) for x, p in zip(surfaces, poses,
                                                                          strict=True)]
        h = solids[0].spacing
        self.solid = merge_solids([_posed_world_solid(s, p, h) for s, p in zip(solids, poses,
                                                                                strict=True)])
        self.surfaces = surfaces
        self._arrays = None
        self._surface = {}
        self._refs = None

    @classmethod
    def from_bodies(cls, bodies) -> StaticField:
        """The field of posed bodies (their solids, poses and, where all have one, surfaces)."""
        bodies = list(bodies)
        surfaces = [b.surface for b in bodies]
        return cls([b.solid for b in bodies], [b.pose for b in bodies],
                   surfaces if all(x is not None for x in surfaces) else None)

    @property
    def arrays(self) -> _kf.FieldArrays:
        """The overlap-volume bundle (built on first use)."""
        if self._arrays is None:
            self._arrays = field_arrays(self.solid)
        return self._arrays

    @property
    def has_overlap_arrays(self) -> bool:
        """Whether the overlap bundle has been built (a scene builds only what it needs)."""
        return self._arrays is not None

    def surface_arrays(self, gap: float) -> _kc.SurfaceArrays:
        """The yes/no test's surface index for hit distance ``gap`` (built on first use)."""
        if self.surfaces is None:
            raise ValueError("the yes/no test needs the static bodies' exact surfaces: build the "
                             "field with StaticField.from_bodies from bodies that have one")
        key = float(gap)
        if key not in self._surface:
            world = self.surfaces[0] if len(self.surfaces) == 1 else Surface(
                np.concatenate([x.triangles for x in self.surfaces]),
                np.concatenate([x.centres for x in self.surfaces]),
                np.concatenate([x.semi_axes for x in self.surfaces]),
                np.concatenate([x.rotations for x in self.surfaces]))
            self._surface[key] = surface_arrays(world, self.arrays, key)
        return self._surface[key]

    @property
    def has_surface_arrays(self) -> bool:
        """Whether a yes/no surface index has been built."""
        return bool(self._surface)

    @property
    def reference_points(self) -> np.ndarray:
        """(n, 3) world containment references, one per component (see
        :func:`reference_points`)."""
        if self._refs is None:
            self._refs = reference_points(self.solid)
        return self._refs


def _grouped(points: np.ndarray, spacing: np.ndarray):
    """Points sorted into cells of one voxel, chunks of BRICK^3 cells and super-chunks of GROUP^3
    chunks, with the index arrays and bounding balls of every level (finest first)."""
    side = spacing
    cell = np.floor(points / side).astype(np.int64)
    keys = [cell // (BRICK * GROUP), cell // BRICK, cell]
    order = np.lexsort(tuple(k[:, d] for k in keys[::-1] for d in (2, 1, 0)))
    pts = np.ascontiguousarray(points[order])
    keys = [k[order] for k in keys]
    sup, chk, brk = (np.flatnonzero(np.r_[True, np.any(k[1:] != k[:-1], axis=1)]) for k in keys)
    ones = np.ones(len(pts))
    levels = [_balls(pts, first, len(pts), ones)[:2] for first in (brk, chk, sup)]
    b_start = np.r_[brk, len(pts)].astype(np.int64)
    c_start = np.r_[np.searchsorted(brk, chk), len(brk)].astype(np.int64)
    s_start = np.r_[np.searchsorted(chk, sup), len(chk)].astype(np.int64)
    return pts, (b_start, c_start, s_start), levels


def sample_arrays(points: np.ndarray, spacing: np.ndarray) -> _kc.SampleArrays:
    """The moving-body bundle of surface samples ``points`` ((n, 3), body frame)."""
    if len(points) == 0:
        raise ValueError("a moving body needs at least one surface sample")
    pts, (b, c, s), ((bc, br), (cc, cr), (sc, sr)) = _grouped(points, spacing)
    return _kc.SampleArrays(pts, b, bc, br, c, cc, cr, s, sc, sr, np.full(1, -1, dtype=np.int64))


def reference_points(solid: VoxelSolid) -> np.ndarray:
    """(n, 3) one point per connected component of the solid's non-empty bricks: the centre of
    its full brick farthest from any non-full brick, or, without full bricks, the centre of its
    fullest voxel (length units, the solid's frame)."""
    nonempty = solid.top != EMPTY
    labels, n = ndimage.label(nonempty, structure=np.ones((3, 3, 3), bool))
    depth = ndimage.distance_transform_edt(solid.top == FULL)
    side = BRICK * solid.spacing
    refs = []
    for comp in range(1, n + 1):
        inside = labels == comp
        if np.any(inside & (solid.top == FULL)):
            pos = np.array(np.unravel_index(np.argmax(np.where(inside, depth, -1.0)), depth.shape))
            refs.append(solid.origin + pos * side + 0.5 * (BRICK - 1) * solid.spacing)
            continue
        best, where = -1.0, None
        for pos in np.argwhere(inside):
            blk = solid.bricks[solid.top[tuple(pos)]]
            k = np.unravel_index(np.argmax(blk), blk.shape)
            if blk[k] > best:
                best, where = blk[k], pos * BRICK + np.array(k)
        refs.append(solid.origin + where * solid.spacing)
    return np.ascontiguousarray(np.array(refs).reshape(-1, 3))


def surface_arrays(surface: Surface, lattice: _kf.FieldArrays, gap: float) -> _kc.SurfaceArrays:
    """The static surface index on the brick lattice of ``lattice`` (a static field's bundle):
    per brick the primitives within ``gap + |spacing|`` of it, and node distance bounds."""
    h = lattice.spacing
    reach = float(gap + np.linalg.norm(h))
    shape = np.array(lattice.top.shape, dtype=np.int64)
    empty_i = np.zeros((1, 1, 1), dtype=np.int32)
    empty_f = np.zeros((1, 1, 1), dtype=np.float32)
    geom = dict(triangles=surface.triangles, centres=surface.centres, semi_axes=surface.semi_axes,
                rotations=surface.rotations, forms=surface.forms, gap=float(gap), reach=reach)
    probe = _kc.SurfaceArrays(empty_i, np.zeros((0, 5, 5, 5), np.float32), np.zeros(1, np.int64),
                              np.zeros(0, np.int64), empty_f, lattice.origin, h, lattice.inner_lo,
                              lattice.inner_hi, **geom)
    start, index = _kc.primitive_lists(probe, shape, reach)
    counts = np.diff(start)
    listed = np.flatnonzero(counts > 0)
    top = np.full(int(np.prod(shape)), _kc.NONE, dtype=np.int32)
    top[listed] = np.arange(len(listed), dtype=np.int32)
    top = top.reshape(tuple(shape))
    sub_start = np.r_[0, np.cumsum(counts[listed])].astype(np.int64)
    sub_index = np.ascontiguousarray(np.concatenate([index[start[q]:start[q + 1]] for q in listed])
                                     if len(listed) else np.zeros(0, np.int64))
    bricks = np.ascontiguousarray(np.column_stack(np.unravel_index(listed, tuple(shape))))
    nodes = _kc.node_distances(probe, bricks.astype(np.int64), sub_start, sub_index, reach)
    stored = top != _kc.NONE
    near = (ndimage.distance_transform_edt(~stored, sampling=BRICK * h) if stored.any()
            else np.full(top.shape, np.inf))
    near32 = (near * (1.0 - 3e-7)).astype(np.float32)
    return _kc.SurfaceArrays(top, nodes, sub_start, sub_index, near32, lattice.origin, h,
                             lattice.inner_lo, lattice.inner_hi, **geom)
