"""Alpha shapes of point sets (the union of Delaunay tetrahedra with circumradius <= alpha).

``alpha`` is a radius in the points' length unit, as in MATLAB's ``alphaShape`` (which the paper
used): alpha -> infinity gives the convex hull, small alpha carves crevices. An alpha shape of a
branch's surface points with alpha near a cell radius fills the necks between cells, so its volume
exceeds the union of cells; :func:`alpha_shape_body` makes it a :class:`Body` so a scene can choose
either representation. :func:`critical_alpha` is MATLAB's default radius, the smallest that keeps
every point in the shape.

Points that come from a lattice (marching-cubes vertices of a voxel mask) are full of cospherical
and coplanar quadruples, which Qhull resolves by merging facets, slowly. The triangulation is
therefore taken of the points joggled by at most ``JOGGLE`` of their extent (a fixed pseudo-random
move, so the same points always give the same triangulation, whatever job computes it), Qhull's own
remedy ('QJ') at a size that leaves it no precision retries; radii, volumes and faces are computed
on the given points. A joggled triangulation is a Delaunay triangulation of the given points up to
the ties that the joggle breaks (alpha volumes 2.1-2.6x faster on branch surfaces,
Qhull's 'QJ' 1.2-1.4x; volumes unchanged there).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import Delaunay, QhullError

from tangle.geometry.bodies import Body
from tangle.geometry.solid import solid_from_mesh
from tangle.geometry.surface import Surface
from tangle.rng import generator

JOGGLE = 1e-7  # largest move of a coordinate before triangulating, as a fraction of the extent


def _volumes6(pts: np.ndarray, tets: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Six times the signed volume of every tetrahedron, and whether it is flat (|6 V| below 1e-10
    of the cube of its longest edge from the first vertex; coplanar disk points make many), when
    the sign and the circumsphere are left to rounding."""
    p = pts[tets]
    a, b, c = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0], p[:, 3] - p[:, 0]
    det = np.einsum("ij,ij->i", a, np.cross(b, c))
    edge = np.sqrt(np.max([np.sum(a * a, 1), np.sum(b * b, 1), np.sum(c * c, 1)], axis=0))
    return det, np.abs(det) <= 1e-10 * edge**3


def _circumradii(pts: np.ndarray, tets: np.ndarray) -> np.ndarray:
    """Circumradius of every tetrahedron; inf for flat ones."""
    p = pts[tets]
    a, b, c = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0], p[:, 3] - p[:, 0]
    num = (np.sum(a * a, 1)[:, None] * np.cross(b, c) + np.sum(b * b, 1)[:, None] * np.cross(c, a)
           + np.sum(c * c, 1)[:, None] * np.cross(a, b))
    det, flat = _volumes6(pts, tets)
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.linalg.norm(num, axis=1) / np.abs(2.0 * det)
    return np.where(np.isfinite(r) & ~flat, r, np.inf)


@dataclass(frozen=True, eq=False)  # holds arrays: identity comparison
class AlphaShape:
    """Kept Delaunay tetrahedra of ``points`` for radius ``alpha`` (length units); ``delaunay``
    is the triangulation of the joggled points (see the module docstring)."""

    points: np.ndarray
    alpha: float
    delaunay: Delaunay
    kept: np.ndarray

    @property
    def volume(self) -> float:
        p = self.points[self.delaunay.simplices[self.kept]]
        return float(np.abs(np.linalg.det(p[:, 1:] - p[:, :1])).sum() / 6.0)

    def boundary_faces(self) -> np.ndarray:
        """(m, 3) point indices of the triangles that bound the kept tetrahedra, oriented outward
        (faces shared by two kept tetrahedra dropped; flat ones, of no volume and no reliable
        orientation, left out: they leave pairs of opposite faces that enclose nothing)."""
        tets = self.delaunay.simplices[self.kept]
        det, flat = _volumes6(self.points, tets)
        tets = tets[~flat].copy()
        neg = det[~flat] < 0
        tets[neg] = tets[neg][:, [1, 0, 2, 3]]  # positively oriented
        faces = np.concatenate([tets[:, [1, 2, 3]], tets[:, [0, 3, 2]], tets[:, [0, 1, 3]],
                                tets[:, [0, 2, 1]]])
        _, inverse, counts = np.unique(np.sort(faces, axis=1), axis=0, return_inverse=True,
                                       return_counts=True)
        return faces[counts[inverse.ravel()] == 1]

    def contains(self, query) -> np.ndarray:
        """Boolean per query point: inside a kept tetrahedron."""
        q = np.asarray(query, dtype=np.float64).reshape(-1, 3)
        s = self.delaunay.find_simplex(q)
        out = s >= 0
        out[out] = self.kept[s[out]]
        return out


def _joggled(points: np.ndarray) -> np.ndarray:
    """``points`` moved by at most ``JOGGLE`` x their extent per coordinate, the same move for the
    same number of points."""
    extent = float(np.ptp(points, axis=0).max())
    move = generator(0, "alpha shape joggle", len(points)).uniform(-1.0, 1.0, points.shape)
    return points + move * (JOGGLE * extent)


def alpha_shape(points, alpha: float) -> AlphaShape:
    """The alpha shape of ``points`` ((n, 3), not all coplanar) for radius ``alpha`` > 0."""
    p = np.ascontiguousarray(points, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3 or len(p) < 4:
        raise ValueError(f"points must have shape (n, 3) with n >= 4, got {p.shape}")
    if np.isnan(alpha) or alpha <= 0:
        raise ValueError(f"alpha must be a positive length (inf: the convex hull), got {alpha!r}")
    spread = np.linalg.svd(p - p.mean(axis=0), compute_uv=False)
    if spread[-1] <= 1e-9 * spread[0]:  # the joggle would hide it from Qhull
        raise ValueError("points are coplanar or degenerate: an alpha shape has no volume")
    try:
        d = Delaunay(_joggled(p))
    except QhullError as err:
        raise ValueError("points are coplanar or degenerate: an alpha shape has no volume") from err
    kept = _circumradii(p, d.simplices) <= alpha
    return AlphaShape(p, float(alpha), d, kept)


def critical_alpha(points) -> float:
    """The smallest alpha whose shape keeps every point of ``points`` (MATLAB's default, its
    ``criticalAlpha(shp, 'all-points')``): the largest, over points, of the smallest circumradius
    of a Delaunay tetrahedron at the point."""
    shape = alpha_shape(points, np.inf)
    r = _circumradii(shape.points, shape.delaunay.simplices)
    smallest = np.full(len(shape.points), np.inf)
    for k in range(4):
        np.minimum.at(smallest, shape.delaunay.simplices[:, k], r)
    return float(smallest.max())


def alpha_shape_body(points, alpha: float, spacing, supersample: int = 2,
                     name: str = "alpha shape") -> Body:
    """A :class:`Body` whose solid is the alpha shape of ``points``, voxelised at ``spacing``
    with ``supersample^2`` z-lines per voxel through its oriented boundary."""
    shape = alpha_shape(points, alpha)
    if not shape.kept.any():
        raise ValueError(f"alpha={alpha!r} keeps no tetrahedron; choose a larger alpha")
    faces = shape.boundary_faces()
    solid = solid_from_mesh(shape.points, faces, spacing, supersample)
    return Body(solid, shape.points, name, surface=Surface.from_mesh(shape.points, faces))
