"""Rigid bodies: a voxel solid, boundary points (for hulls and alpha shapes), centre of mass, pose.

Build a body from what you have: ``Body.from_mesh`` (watertight PLY/STL/OBJ file or trimesh),
``Body.from_labels`` (label volume + voxel size, anisotropic allowed), ``Body.from_spheres``
(point cloud + radius, e.g. a tree's disk points), ``Body.from_ellipsoids`` (analytic primitives and
their unions). All lengths are in one unit of your choice (um for SEM branches, simulation units
for trees); ``spacing`` is the voxel size of the solid in that unit. The solid is stored in the body
frame; ``pose`` maps it to the world.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy import ndimage
from scipy.spatial import cKDTree

from tangle.geometry.directions import fibonacci_directions
from tangle.geometry.field import MovingSamples, cell_mask
from tangle.geometry.hull import ConvexHull, convex_hull
from tangle.geometry.pose import Pose
from tangle.geometry.solid import (
    VoxelSolid,
    ellipsoid_forms,
    solid_from_ellipsoids,
    solid_from_labels,
    solid_from_mesh,
)

SURFACE_POINTS_PER_ELLIPSOID = 300


@dataclass(frozen=True, eq=False)  # holds arrays: identity comparison
class Body:
    """A rigid body. ``points`` (body frame) sample its boundary; ``solid`` is its voxel solid."""

    solid: VoxelSolid
    points: np.ndarray
    name: str = "body"
    pose: Pose = field(default_factory=Pose.identity)
    _cache: dict = field(default_factory=dict, repr=False, compare=False)

    def __post_init__(self) -> None:
        p = np.ascontiguousarray(self.points, dtype=np.float64)
        if p.ndim != 2 or p.shape[1] != 3 or len(p) == 0:
            raise ValueError(f"points must have shape (n, 3) with n >= 1, got {p.shape}")
        if self.solid.occupancy.max() <= 0:
            raise ValueError(f"body {self.name!r} has an empty solid")
        object.__setattr__(self, "points", p)

    # ---- constructors -------------------------------------------------------------------------
    @classmethod
    def from_ellipsoids(cls, centres, semi_axes, spacing, rotations=None, supersample: int = 4,
                        name: str = "ellipsoids") -> Body:
        """Union of ellipsoids: centres (n, 3), semi-axes (n, 3), optional rotations (n, 3, 3)."""
        c = np.atleast_2d(np.asarray(centres, dtype=np.float64))
        a = np.atleast_2d(np.asarray(semi_axes, dtype=np.float64))
        r = np.broadcast_to(np.eye(3), (len(c), 3, 3)) if rotations is None else np.asarray(
            rotations, dtype=np.float64)
        if r.shape != (len(c), 3, 3):
            raise ValueError(f"rotations must have shape ({len(c)}, 3, 3), got {r.shape}")
        solid = solid_from_ellipsoids(c, a, r, spacing, supersample)
        u = fibonacci_directions(SURFACE_POINTS_PER_ELLIPSOID)
        pts = (c[:, None, :] + np.einsum("nij,nj,kj->nki", r, a, u)).reshape(-1, 3)
        owner = np.repeat(np.arange(len(c)), len(u))
        m, _ = ellipsoid_forms(a, r)
        inside_other = np.zeros(len(pts), dtype=bool)
        tree = cKDTree(pts)
        for e, near in enumerate(tree.query_ball_point(c, a.max(axis=1))):
            near = np.asarray(near, dtype=np.int64)  # drop samples buried inside another cell
            d = pts[near] - c[e]
            inside = (np.einsum("ni,ij,nj->n", d, m[e], d) < 1.0 - 1e-9) & (owner[near] != e)
            inside_other[near[inside]] = True
        return cls(solid, pts[~inside_other], name)

    @classmethod
    def from_spheres(cls, centres, radius, spacing, supersample: int = 4,
                     name: str = "spheres") -> Body:
        """Union of spheres of ``radius`` (one value or one per centre) around ``centres``."""
        c = np.atleast_2d(np.asarray(centres, dtype=np.float64))
        rad = np.broadcast_to(np.asarray(radius, dtype=np.float64), (len(c),))
        if not np.all(rad > 0):
            raise ValueError(f"radius must be positive, got {radius!r}")
        return cls.from_ellipsoids(c, np.repeat(rad[:, None], 3, axis=1), spacing,
                                   supersample=supersample, name=name)

    @classmethod
    def from_mesh(cls, mesh, spacing, supersample: int = 4, name: str | None = None) -> Body:
        """A watertight triangle mesh (a trimesh.Trimesh or a PLY/STL/OBJ path)."""
        import trimesh

        if isinstance(mesh, (str, Path)):
            label = Path(mesh).stem if name is None else name
            mesh = trimesh.load(mesh, force="mesh")
        else:
            label = "mesh" if name is None else name
        if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
            raise ValueError("mesh must be a non-empty triangle mesh")
        if not mesh.is_watertight:
            raise ValueError(f"mesh {label!r} is not watertight; its inside is undefined")
        if mesh.volume < 0:
            mesh = mesh.copy()
            mesh.invert()
        solid = solid_from_mesh(mesh.vertices, mesh.faces, spacing, supersample)
        return cls(solid, np.asarray(mesh.vertices, dtype=np.float64), label)

    @classmethod
    def from_labels(cls, labels, voxel_size, label: int | None = None, origin=(0.0, 0.0, 0.0),
                    name: str | None = None) -> Body:
        """The voxels of ``label`` (or all labels > 0) of a label volume with ``voxel_size``."""
        solid = solid_from_labels(labels, voxel_size, label, origin)
        full = solid.occupancy > 0
        edge = full & ndimage.binary_dilation(~full)
        return cls(solid, solid.centres(edge), f"label {label}" if name is None else name)

    # ---- derived quantities -------------------------------------------------------------------
    def with_pose(self, pose: Pose) -> Body:
        """The same body (sharing its cached samples) at another pose."""
        if not isinstance(pose, Pose):
            raise TypeError(f"pose must be a Pose, got {type(pose).__name__}")
        out = copy.copy(self)
        object.__setattr__(out, "pose", pose)
        return out

    @property
    def volume(self) -> float:
        return self.solid.volume

    @property
    def centre_of_mass(self) -> np.ndarray:
        """Centre of mass in the body frame."""
        if "com" not in self._cache:
            self._cache["com"] = self.solid.centre_of_mass
        return self._cache["com"]

    @property
    def centre_of_mass_world(self) -> np.ndarray:
        return self.pose.apply(self.centre_of_mass)

    def hull(self) -> ConvexHull:
        """Convex hull of the posed boundary points."""
        return convex_hull(self.pose.apply(self.points))

    def solid_points(self) -> np.ndarray:
        """World centres of voxels at least half inside the solid (for hull penetration)."""
        occ = self.solid.occupancy
        mask = occ >= 0.5 if np.any(occ >= 0.5) else occ >= occ.max()
        return self.pose.apply(self.solid.centres(mask))

    @property
    def coarse(self) -> Body:
        """The body with its solid at twice the spacing (exact 2x2x2 block averages)."""
        if "coarse" not in self._cache:
            self._cache["coarse"] = Body(self.solid.coarsened(), self.points, self.name)
        return self._cache["coarse"].with_pose(self.pose)

    @property
    def volume_samples(self) -> MovingSamples:
        """Samples of the whole solid (every voxel with occupancy > 0), for overlap volumes."""
        if "volume_samples" not in self._cache:
            occ = self.solid.occupancy
            self._cache["volume_samples"] = MovingSamples.from_solid(self.solid, occ > 0,
                                                                     brick_voxels=2)
        return self._cache["volume_samples"]

    @property
    def boundary_samples(self) -> MovingSamples:
        """Samples of the boundary voxels (partly filled, or full next to empty), for collisions."""
        if "boundary_samples" not in self._cache:
            occ = self.solid.occupancy
            six = ndimage.generate_binary_structure(3, 1)
            mask = (occ > 0) & ((occ < 1) | ndimage.binary_dilation(occ == 0, structure=six))
            self._cache["boundary_samples"] = MovingSamples.from_solid(self.solid, mask)
        return self._cache["boundary_samples"]

    @property
    def collision_cells(self) -> np.ndarray:
        """Body-frame cell flags of the dilated solid (see ``field.cell_mask``), for containment."""
        if "cells" not in self._cache:
            self._cache["cells"] = cell_mask(self.solid.occupancy > 0)
        return self._cache["cells"]
