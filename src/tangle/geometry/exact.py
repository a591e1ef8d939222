"""Exact references for overlap volumes: closed forms, line integrals over unions of ellipsoids,
and manifold3d boolean intersections of meshes."""

from __future__ import annotations

import numpy as np

from tangle.geometry import kernels_exact as _ke
from tangle.geometry.solid import ellipsoid_forms


def sphere_lens_volume(r1: float, r2: float, distance: float) -> float:
    """Intersection volume of two balls of radii r1, r2 whose centres are ``distance`` apart."""
    if r1 <= 0 or r2 <= 0 or distance < 0:
        raise ValueError(f"radii must be > 0 and distance >= 0, got {r1!r}, {r2!r}, {distance!r}")
    d = float(distance)
    if d >= r1 + r2:
        return 0.0
    if d <= abs(r1 - r2):
        return 4.0 / 3.0 * np.pi * min(r1, r2) ** 3
    return (np.pi * (r1 + r2 - d) ** 2
            * (d * d + 2 * d * r1 - 3 * r1 * r1 + 2 * d * r2 + 6 * r1 * r2 - 3 * r2 * r2)
            / (12.0 * d))


def box_overlap_volume(lo_a, hi_a, lo_b, hi_b) -> float:
    """Intersection volume of two axis-aligned boxes [lo, hi]."""
    lo = np.maximum(np.asarray(lo_a, float), np.asarray(lo_b, float))
    hi = np.minimum(np.asarray(hi_a, float), np.asarray(hi_b, float))
    return float(np.prod(np.clip(hi - lo, 0.0, None)))


def ellipsoid_union_overlap_volume(a, b, line_spacing: float) -> float:
    """Overlap volume of two unions of ellipsoids, each given as (centres, semi_axes, rotations)
    in world coordinates, by exact z-intervals on lines ``line_spacing`` apart (midpoint rule)."""
    if not line_spacing > 0:
        raise ValueError(f"line_spacing must be > 0, got {line_spacing!r}")
    parts = []
    for centres, axes, rots in (a, b):
        c = np.ascontiguousarray(np.atleast_2d(centres), dtype=np.float64)
        m, half = ellipsoid_forms(np.atleast_2d(axes), np.asarray(rots).reshape(-1, 3, 3))
        parts.append((c, m, (c - half).min(axis=0), (c + half).max(axis=0)))
    lo = np.maximum(parts[0][2], parts[1][2])
    hi = np.minimum(parts[0][3], parts[1][3])
    if np.any(hi <= lo):
        return 0.0
    n = np.ceil((hi[:2] - lo[:2]) / line_spacing).astype(int)
    return float(_ke.union_overlap_lines(parts[0][0], parts[0][1], parts[1][0], parts[1][1],
                                         lo[0], lo[1], float(line_spacing), int(n[0]), int(n[1])))


def manifold_overlap_volume(vertices_a, faces_a, vertices_b, faces_b) -> float:
    """Boolean intersection volume of two closed meshes with manifold3d."""
    import manifold3d

    def manifold(v, f):
        mesh = manifold3d.Mesh(vert_properties=np.asarray(v, np.float32),
                               tri_verts=np.asarray(f, np.uint32))
        return manifold3d.Manifold(mesh)

    return float((manifold(vertices_a, faces_a) ^ manifold(vertices_b, faces_b)).volume())
