"""numba kernels for point queries against a convex hull given as half-spaces n.x + d <= 0."""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def plane_excess(points, normals, offsets):
    """max_i (n_i . p + d_i) for every point p: <= 0 inside, its negative is the depth inside."""
    n = points.shape[0]
    m = normals.shape[0]
    out = np.empty(n)
    for k in range(n):
        best = -np.inf
        for i in range(m):
            v = (
                normals[i, 0] * points[k, 0]
                + normals[i, 1] * points[k, 1]
                + normals[i, 2] * points[k, 2]
                + offsets[i]
            )
            if v > best:
                best = v
        out[k] = best
    return out


@njit(cache=True)
def any_deeper(points, normals, offsets, depth):
    """True as soon as one point lies at least ``depth`` inside every half-space (early exit)."""
    n = points.shape[0]
    m = normals.shape[0]
    for k in range(n):
        inside = True
        for i in range(m):
            v = (
                normals[i, 0] * points[k, 0]
                + normals[i, 1] * points[k, 1]
                + normals[i, 2] * points[k, 2]
                + offsets[i]
            )
            if v > -depth:
                inside = False
                break
        if inside:
            return True
    return False
