"""Convex hulls robust to coplanar, collinear, coincident and tiny inputs, and hull penetration.

A hull is stored as half-spaces ``n_i . x + d_i <= 0`` with unit normals, so for a point inside
``-max_i(n_i . x + d_i)`` is its exact distance to the hull boundary (length units of the input).
The affine dimension of the input is found from its principal extents (an extent below
``1e-9`` of the largest counts as flat). Full-dimensional input goes to qhull after centring and
scaling to unit size (so micrometre- and nanometre-sized inputs behave alike); flat input (a
polygon, a segment or a single point) gets the half-spaces of its lower-dimensional hull plus the
two planes bounding its thickness, so point-in-hull with a tolerance still works; its volume is 0.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import ConvexHull as _QHull
from scipy.spatial import QhullError

from tangle.geometry import kernels_hull as _k

FLAT_RELATIVE_EXTENT = 1e-9


@dataclass(frozen=True, eq=False)  # holds arrays: identity comparison
class ConvexHull:
    """Half-space form of a convex hull (length units of the input points)."""

    normals: np.ndarray
    offsets: np.ndarray
    vertices: np.ndarray
    volume: float
    dimension: int

    def excess(self, points) -> np.ndarray:
        """max_i(n_i . p + d_i) per point: <= 0 inside; minus it is the depth inside."""
        p = _points(points, "points")
        return _k.plane_excess(p, self.normals, self.offsets)

    def contains(self, points, tol: float = 0.0) -> np.ndarray:
        """Boolean per point: inside the hull or within ``tol`` of a face plane (tol >= 0)."""
        _check_tol(tol, "tol")
        return self.excess(points) <= tol


def _points(points, name: str) -> np.ndarray:
    p = np.asarray(points, dtype=np.float64)
    if p.ndim == 1 and p.shape == (3,):
        p = p[None, :]
    if p.ndim != 2 or p.shape[1] != 3 or p.shape[0] == 0:
        raise ValueError(f"{name} must have shape (n, 3) with n >= 1, got {p.shape}")
    if not np.all(np.isfinite(p)):
        raise ValueError(f"{name} must be finite")
    return np.ascontiguousarray(p)


def _check_tol(tol: float, name: str) -> None:
    if not np.isfinite(tol) or tol < 0:
        raise ValueError(f"{name} must be finite and >= 0, got {tol!r}")


def _slab(axis: np.ndarray, proj: np.ndarray, centre: np.ndarray):
    """Two half-spaces bounding projections ``proj`` (relative to ``centre``) along ``axis``."""
    normals = np.array([axis, -axis])
    offsets = np.array([-proj.max() - axis @ centre, proj.min() + axis @ centre])
    return normals, offsets


def convex_hull(points) -> ConvexHull:
    """The convex hull of ``points`` ((n, 3), n >= 1), whatever their affine dimension."""
    p = _points(points, "points")
    centre = p.mean(axis=0)
    x = p - centre
    scale = float(np.abs(x).max())
    if scale == 0.0:
        axes = np.eye(3)
        extents = np.zeros(3)
    else:
        _, _, vt = np.linalg.svd(x / scale, full_matrices=False)
        axes = vt if vt.shape[0] == 3 else np.linalg.qr(np.vstack([vt, np.eye(3)]).T)[0].T[:3]
        proj = x @ axes.T
        extents = proj.max(axis=0) - proj.min(axis=0)
    dim = int(np.sum(extents > FLAT_RELATIVE_EXTENT * max(extents.max(), 1e-300)))
    if dim == 3:
        y = x / scale
        try:
            qh = _QHull(y)
        except QhullError:
            qh = _QHull(y, qhull_options="QJ")
        eq = qh.equations
        normals = eq[:, :3] / np.linalg.norm(eq[:, :3], axis=1, keepdims=True)
        offsets = eq[:, 3] * scale / np.linalg.norm(eq[:, :3], axis=1) - normals @ centre
        verts = p[qh.vertices]
        return ConvexHull(normals, offsets, verts, float(qh.volume) * scale**3, 3)
    proj = x @ axes.T
    normals_list, offsets_list = [], []
    for k in range(dim, 3):
        n, d = _slab(axes[k], proj[:, k], centre)
        normals_list.append(n)
        offsets_list.append(d)
    if dim == 2:
        y = proj[:, :2] / scale
        try:
            qh = _QHull(y)
        except QhullError:
            qh = _QHull(y, qhull_options="QJ")
        eq = qh.equations
        nrm = np.linalg.norm(eq[:, :2], axis=1)
        n3 = (eq[:, :2] / nrm[:, None]) @ axes[:2]
        normals_list.append(n3)
        offsets_list.append(eq[:, 2] * scale / nrm - n3 @ centre)
        verts = p[qh.vertices]
    elif dim == 1:
        n, d = _slab(axes[0], proj[:, 0], centre)
        normals_list.append(n)
        offsets_list.append(d)
        verts = p[[int(np.argmin(proj[:, 0])), int(np.argmax(proj[:, 0]))]]
    else:
        verts = p[:1]
    normals = np.ascontiguousarray(np.vstack(normals_list))
    offsets = np.ascontiguousarray(np.concatenate(offsets_list))
    return ConvexHull(normals, offsets, verts, 0.0, dim)


def penetration_depth(solid_points, hull: ConvexHull) -> float:
    """Largest depth (length units) of ``solid_points`` inside ``hull``; < 0 if none is inside."""
    return float(-hull.excess(solid_points).min())


def penetrates(solid_points, hull: ConvexHull, tol: float = 0.0) -> bool:
    """True if some of body A's solid (sampled by ``solid_points``) lies deeper than ``tol``
    (length units, e.g. um) inside ``hull`` (the hull of body B). Early exit on the first one.
    """
    _check_tol(tol, "tol")
    p = _points(solid_points, "solid_points")
    return bool(_k.any_deeper(p, hull.normals, hull.offsets, float(tol) + 1e-300))
