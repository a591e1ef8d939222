"""Geometry of every branch of a branch label volume: a watertight surface (marching cubes on a
coarser remesh grid, the analogue of the paper's Blender voxel remesh), its convex hull and alpha
shape (:mod:`tangle.geometry`), PLY files, and coordination numbers (how many other branches'
convex hulls each branch penetrates)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
import trimesh
from scipy import ndimage
from scipy.spatial import cKDTree
from skimage.measure import marching_cubes

from tangle.geometry.alpha import alpha_shape
from tangle.geometry.hull import ConvexHull, convex_hull, penetrates
from tangle.progress import track
from tangle.sem.segment import check_voxel


@dataclass(frozen=True)
class BranchGeometryParams:
    """Remesh grid (um), alpha radius (um), hull penetration tolerance (um), smallest branch
    kept (cells)."""

    remesh_um: float = 1.0
    alpha_um: float = 3.0
    penetration_tol_um: float = 0.25
    min_branch_cells: int = 5

    def __post_init__(self):
        for name in ("remesh_um", "alpha_um", "penetration_tol_um"):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"{name}={getattr(self, name)} must be finite (um)")
        if not 0.0 < self.remesh_um <= 10.0:
            raise ValueError(f"remesh_um={self.remesh_um} must be in (0, 10] um")
        if not 0.0 < self.alpha_um <= 1000.0:
            raise ValueError(f"alpha_um={self.alpha_um} must be in (0, 1000] um")
        if not 0.0 <= self.penetration_tol_um <= 10.0:
            raise ValueError(f"penetration_tol_um={self.penetration_tol_um} must be in [0, 10] um")
        if self.min_branch_cells < 1:
            raise ValueError(f"min_branch_cells={self.min_branch_cells} must be >= 1")


@dataclass
class BranchGeometry:
    """One branch: its surface mesh (um, z y x), convex hull and alpha-shape volume."""

    branch: int
    cells: int
    mesh: trimesh.Trimesh
    hull: ConvexHull
    alpha_volume_um3: float


def surface(mask: np.ndarray, voxel_um, remesh_um: float, origin_um=(0.0, 0.0, 0.0)) -> trimesh.Trimesh:
    """Watertight marching-cubes surface of a boolean mask (voxel 0 centred at ``origin_um``),
    sampled every ``remesh_um / voxel`` voxels (at least 1), or every voxel where the coarser
    sampling leaves the surface open.

    Parameters
    ----------
    mask : ndarray of bool, shape (nz, ny, nx)
    voxel_um : float or sequence of 3 floats
        Voxel size (um, z y x).
    remesh_um : float
        Sampling step of the surface (um, > 0).
    origin_um : sequence of 3 floats
        Position (um) of voxel (0, 0, 0).

    Returns
    -------
    trimesh.Trimesh
        Vertices in um, (z, y, x) order.
    """
    voxel = check_voxel(voxel_um)
    if np.ndim(mask) != 3:
        raise ValueError(f"mask must be 3-D (z, y, x), got shape {np.shape(mask)}")
    if not (math.isfinite(remesh_um) and remesh_um > 0):
        raise ValueError(f"remesh_um={remesh_um} must be a positive length (um)")
    if not mask.any():
        raise ValueError("mask is empty: no surface")
    coarse = max(1, int(round(remesh_um / float(voxel.min()))))
    for step in dict.fromkeys((coarse, 1)):  # a coarse step can leave holes: fall back to 1
        padded = np.pad(mask.astype(np.float32), step + 1)
        v, f, _, _ = marching_cubes(
            padded, level=0.5, spacing=tuple(voxel), step_size=step, allow_degenerate=False
        )
        v = v - (step + 1) * voxel + np.asarray(origin_um, dtype=np.float64)
        mesh = trimesh.Trimesh(v, f, process=True)
        mesh.fix_normals()
        if mesh.is_watertight:
            return mesh
    raise ValueError(f"marching cubes gave no watertight surface for a mask of {int(mask.sum())} voxels")


def _geometry(b: int, cells: int, mask: np.ndarray, origin_um, voxel, params) -> BranchGeometry:
    mesh = surface(mask, voxel, params.remesh_um, origin_um)
    v = np.asarray(mesh.vertices)
    return BranchGeometry(b, cells, mesh, convex_hull(v), alpha_shape(v, params.alpha_um).volume)


def branch_geometries(
    branch_labels: np.ndarray, cells_per_branch: np.ndarray, voxel_um, params: BranchGeometryParams
) -> list[BranchGeometry]:
    """Geometry of every branch with at least ``params.min_branch_cells`` cells.

    Parameters
    ----------
    branch_labels : ndarray of int, shape (nz, ny, nx)
        Branch b as label b + 1 (0 = resin).
    cells_per_branch : ndarray of int, shape (n_branches,)
        Cells of branch b.
    voxel_um : float or sequence of 3 floats
        Voxel size (um, z y x).
    params : BranchGeometryParams

    Returns
    -------
    list of BranchGeometry
        In branch order.
    """
    voxel = check_voxel(voxel_um)
    if np.ndim(branch_labels) != 3:
        raise ValueError(f"branch_labels must be 3-D (z, y, x), got shape {np.shape(branch_labels)}")
    out = []
    for b, sl in enumerate(track(ndimage.find_objects(branch_labels), desc="branch surfaces")):
        if sl is None or b >= len(cells_per_branch) or cells_per_branch[b] < params.min_branch_cells:
            continue
        origin = np.array([s.start for s in sl]) * voxel
        out.append(_geometry(b, int(cells_per_branch[b]), branch_labels[sl] == b + 1, origin, voxel, params))
    return out


def kept_branches(branch: np.ndarray, params: BranchGeometryParams) -> np.ndarray:
    """The branches given geometry: those with at least ``params.min_branch_cells`` cells, in
    branch order (``branch``: the branch of each cell)."""
    return np.flatnonzero(np.bincount(np.asarray(branch, dtype=np.int64)) >= params.min_branch_cells)


def branch_geometries_from_crops(
    labels, branch: np.ndarray, cell_box: np.ndarray, voxel_um, params: BranchGeometryParams, only=None
) -> list[BranchGeometry]:
    """:func:`branch_geometries` from a cell label volume read one branch bounding box at a time.

    Parameters
    ----------
    labels : zarr.Array or ndarray of int, shape (nz, ny, nx)
        Cell labels 1..n (0 = resin).
    branch : ndarray of int, shape (n,)
        Branch of each cell (index label - 1).
    cell_box : ndarray of int, shape (n, 6)
        Voxel bounding box of each cell (z0 y0 x0 z1 y1 x1, stop exclusive; z1 = 0 for an empty
        label).
    voxel_um : float or sequence of 3 floats
        Voxel size (um, z y x).
    params : BranchGeometryParams
    only : sequence of int, optional
        The branches to take among those kept (default all; see :func:`kept_branches`).

    Returns
    -------
    list of BranchGeometry
        In branch order.
    """
    voxel = check_voxel(voxel_um)
    branch = np.asarray(branch, dtype=np.int64)
    if np.shape(cell_box) != (len(branch), 6):
        raise ValueError(f"cell_box has shape {np.shape(cell_box)}, expected ({len(branch)}, 6)")
    cells_per_branch = np.bincount(branch)
    lut = np.concatenate([[0], branch + 1])
    present = cell_box[:, 3] > 0
    out = []
    kept = kept_branches(branch, params)
    for b in track(kept if only is None else np.intersect1d(kept, only), desc="branch surfaces"):
        members = (branch == b) & present
        if not members.any():
            continue
        lo = cell_box[members, :3].min(axis=0)
        hi = cell_box[members, 3:].max(axis=0)
        crop = np.asarray(labels[tuple(slice(int(a), int(c)) for a, c in zip(lo, hi, strict=True))])
        mask = (lut == b + 1)[crop]  # a bool gather: no int64 copy of the crop
        out.append(_geometry(int(b), int(cells_per_branch[b]), mask, lo * voxel, voxel, params))
    return out


def overlapping_boxes(lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Pairs of closed axis-aligned boxes that overlap, found through a k-d tree of their centres
    (two boxes overlap only if their centres are at most the sum of their half-diagonals apart,
    at most twice the larger one: each pair is sought from its larger box), so the cost grows
    with the pairs, not with the square of the boxes.

    Parameters
    ----------
    lo, hi : ndarray, shape (n, 3)
        The boxes' low and high corners.

    Returns
    -------
    ndarray of int64, shape (k, 2)
        The pairs (i, j), i < j, in lexicographic order.
    """
    lo, hi = np.asarray(lo, dtype=np.float64), np.asarray(hi, dtype=np.float64)
    if len(lo) < 2:
        return np.empty((0, 2), dtype=np.int64)
    centre = (lo + hi) / 2
    half = np.linalg.norm(hi - lo, axis=1) / 2
    reach = 2 * half * (1 + 1e-9) + 1e-9 * (1 + np.abs(centre).max())  # rounding kept inside
    found = cKDTree(centre).query_ball_point(centre, reach)
    i = np.repeat(np.arange(len(lo)), [len(f) for f in found])
    j = np.concatenate([np.asarray(f, dtype=np.int64) for f in found])
    keep = (i != j) & (half[j] <= half[i])
    i, j = i[keep], j[keep]
    keep = np.all((lo[i] <= hi[j]) & (lo[j] <= hi[i]), axis=1)
    return np.unique(np.sort(np.stack([i[keep], j[keep]], axis=1), axis=1), axis=0)


def penetration_matrix(geoms: list[BranchGeometry], tol_um: float) -> np.ndarray:
    """Which branch's surface enters which other branch's convex hull.

    A solid enters a convex set only if its surface does; only pairs whose bounding boxes overlap
    are tested (:func:`overlapping_boxes`: no point of i can be inside the hull of j otherwise).

    Parameters
    ----------
    geoms : list of BranchGeometry
    tol_um : float
        Depth (um, >= 0) a vertex must reach inside the hull to count.

    Returns
    -------
    ndarray of bool, shape (n, n)
        P[i, j]: branch i enters the hull of branch j (diagonal False).
    """
    if not (math.isfinite(tol_um) and tol_um >= 0):
        raise ValueError(f"tol_um={tol_um} must be a depth >= 0 um")
    n = len(geoms)
    p = np.zeros((n, n), dtype=bool)
    lo = np.array([np.asarray(g.mesh.vertices).min(axis=0) for g in geoms]).reshape(n, 3)
    hi = np.array([np.asarray(g.mesh.vertices).max(axis=0) for g in geoms]).reshape(n, 3)
    for a, b in overlapping_boxes(lo, hi):
        p[a, b] = penetrates(np.asarray(geoms[a].mesh.vertices), geoms[b].hull, tol_um)
        p[b, a] = penetrates(np.asarray(geoms[b].mesh.vertices), geoms[a].hull, tol_um)
    return p


def coordination(geoms: list[BranchGeometry], tol_um: float) -> np.ndarray:
    """Coordination numbers: how many other branches' convex hulls each branch penetrates.

    Parameters
    ----------
    geoms : list of BranchGeometry
    tol_um : float
        Penetration depth (um), as in :func:`penetration_matrix`.

    Returns
    -------
    ndarray of int64, shape (n,)
    """
    return penetration_matrix(geoms, tol_um).sum(axis=1).astype(np.int64)


def branch_table(geoms: list[BranchGeometry], z: np.ndarray | None) -> pd.DataFrame:
    """One row per branch: cells, surface volume and area, hull and alpha-shape volume, and the
    coordination number.

    Parameters
    ----------
    geoms : list of BranchGeometry
    z : ndarray of int, shape (n,), or None
        Coordination numbers; None (fewer than two branches) gives missing values.

    Returns
    -------
    DataFrame
        ``branch``, ``cells``, ``volume_um3``, ``area_um2``, ``watertight``, ``vertices``,
        ``hull_volume_um3``, ``alpha_volume_um3``, ``z``.
    """
    if z is not None and np.shape(z) != (len(geoms),):
        raise ValueError(f"z has shape {np.shape(z)}, expected ({len(geoms)},)")
    return pd.DataFrame(
        {
            "branch": [g.branch for g in geoms],
            "cells": [g.cells for g in geoms],
            "volume_um3": [float(g.mesh.volume) for g in geoms],
            "area_um2": [float(g.mesh.area) for g in geoms],
            "watertight": [bool(g.mesh.is_watertight) for g in geoms],
            "vertices": [len(g.mesh.vertices) for g in geoms],
            "hull_volume_um3": [g.hull.volume for g in geoms],
            "alpha_volume_um3": [g.alpha_volume_um3 for g in geoms],
            "z": (pd.array([pd.NA] * len(geoms), dtype="Int64") if z is None
                  else np.asarray(z, dtype=np.int64)),
        }
    )


def mesh_name(branch: int) -> str:
    """File name of a branch's surface in the folder of :func:`write_meshes`.

    Parameters
    ----------
    branch : int
        Branch id (>= 0).

    Returns
    -------
    str
        ``branch_<id>.ply`` with the id zero-padded to four digits.
    """
    if int(branch) < 0:
        raise ValueError(f"branch={branch} must be a branch id >= 0")
    return f"branch_{int(branch):04d}.ply"


# the trimesh cache entries of the properties cache_mesh_properties computes (volume is kept as
# "mass_properties")
CACHED_MESH_PROPERTIES = ("mass_properties", "area", "is_watertight", "convex_hull")


def cache_mesh_properties(geoms: list[BranchGeometry]) -> None:
    """Compute the surface properties :func:`branch_table` and :func:`write_meshes` read (volume,
    area, watertightness, convex hull) into each mesh's trimesh cache, which travels with the
    mesh when it is pickled: the group jobs of the fanned-out chain pay for them, not the merge.
    The intermediates trimesh caches on the way (triangles, edges, face areas: six times the
    vertices and faces) are dropped, so the pickles and the merge's memory stay near the meshes'
    own size."""
    for g in geoms:
        _ = (g.mesh.volume, g.mesh.area, g.mesh.is_watertight, g.mesh.convex_hull)
        cache = g.mesh._cache  # trimesh's property cache; it has no public handle
        for key in [k for k in cache.cache if k not in CACHED_MESH_PROPERTIES]:
            cache.delete(key)


def write_meshes(geoms: list[BranchGeometry], folder: str | Path) -> list[Path]:
    """Write every branch's surface (:func:`mesh_name`; um, vertex order x y z) and its convex
    hull (``hull_<id>.ply``, trimesh's ``convex_hull`` of the surface) into ``folder``.

    Parameters
    ----------
    geoms : list of BranchGeometry
    folder : str or Path
        Created if missing.

    Returns
    -------
    list of Path
        The surface files, in the order of ``geoms``.
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for g in geoms:
        p = folder / mesh_name(g.branch)
        for mesh, path in ((g.mesh, p), (g.mesh.convex_hull, folder / f"hull_{g.branch:04d}.ply")):
            # z y x -> x y z: reversing the vertex order keeps the faces outward
            trimesh.Trimesh(np.asarray(mesh.vertices)[:, ::-1], np.asarray(mesh.faces)[:, ::-1],
                            process=False).export(path)
        paths.append(p)
    return paths
