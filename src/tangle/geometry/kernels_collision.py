"""numba kernels of the yes/no collision test: exact distances from the moving body's surface
samples to the static body's surface (triangles and ellipsoids), with conservative culling.

Bundles (NamedTuples, built in :mod:`tangle.geometry.field`):

* :class:`SurfaceArrays` (static): the surface primitives (triangles, ellipsoids) and, per brick
  of the field lattice (``BRICK`` cells), the primitives whose surface may come within ``reach``
  of the brick's cube (``prim_start``/``prim_index``, CSR, over the bricks listed in ``top``), and
  at the brick's nodes min(``reach``, exact distance to the listed primitives).
  A sample x hits when it lies within ``gap`` of a listed primitive of its brick (a triangle, or
  an ellipsoid as a solid, which a sample inside is a true overlap): so a hit means a gap below
  ``gap`` or an overlap. Culling bounds Q(x), the smallest distance from x to any primitive's
  surface (1-Lipschitz): node values are min(``reach``, lower bounds of the distances to the
  listed primitives' surfaces) <= Q, since unlisted surfaces are farther than ``reach``; where
  the surfaces of the two bodies cross, Q = 0 and the nearest sample has Q <= cover < ``gap``, so
  no cull drops it.
  ``near[T]`` is the distance from brick T's centre to the nearest listed brick's centre.
* :class:`SampleArrays` (moving): surface samples (body frame) grouped into bricks, chunks and
  super-chunks with bounding balls, and the witness: the sample that hit in the last colliding
  pose, tried first (a pose near the last one usually hits at the same place, as in a Monte Carlo
  walk's rejected moves). It orders the work, never the verdict: a hit is a hit whichever sample
  finds it, and a sample found is one the full traversal would not cull.
* :class:`CollisionArrays`: both, plus the containment references (one point per connected
  component, deepest voxel) and the two bodies' node fields (:class:`FieldArrays`).

A sample x is a hit when its exact distance to the static surface is below ``gap`` (for ellipsoids
the distance to the solid: 0 inside). Culling never drops a hit: the distance d to the surface is
1-Lipschitz, so with trilinear weights w_c of x's cell, d(x) >= sum_c w_c d_c - sum_c w_c |x - c|
>= I(x) - sqrt(sum_a h_a^2 f_a (1 - f_a)) (Jensen), with d_c the stored node lower bounds.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit, prange

from tangle.geometry.kernels_field import BRICK, FieldArrays, field_value, xf
from tangle.threads import run_chunks

NONE = -1


class SurfaceArrays(NamedTuple):
    """Static surface index (see the module docstring); world frame, length units."""

    top: np.ndarray          # (nb0, nb1, nb2) int32: NONE or index of the brick's list / nodes
    nodes: np.ndarray        # (m, BRICK + 1, BRICK + 1, BRICK + 1) float32 distance lower bounds
    prim_start: np.ndarray   # (m + 1,) int64
    prim_index: np.ndarray   # (k,) int64: < n_triangles a triangle, else an ellipsoid
    near: np.ndarray         # (nb0, nb1, nb2) float32
    origin: np.ndarray       # (3,) centre of node 0 of brick top[0, 0, 0]
    spacing: np.ndarray      # (3,)
    inner_lo: np.ndarray     # (3,)
    inner_hi: np.ndarray     # (3,)
    triangles: np.ndarray    # (nt, 3, 3)
    centres: np.ndarray      # (ne, 3)
    semi_axes: np.ndarray    # (ne, 3)
    rotations: np.ndarray    # (ne, 3, 3)
    forms: np.ndarray        # (ne, 3, 3)
    gap: float               # hit distance (length units)
    reach: float             # listing distance (> gap + the cell groups' radius)


class SampleArrays(NamedTuple):
    """A moving body's surface samples and their groups (body frame)."""

    points: np.ndarray
    brick_start: np.ndarray
    brick_centre: np.ndarray
    brick_radius: np.ndarray
    chunk_start: np.ndarray
    chunk_centre: np.ndarray
    chunk_radius: np.ndarray
    super_start: np.ndarray
    super_centre: np.ndarray
    super_radius: np.ndarray
    witness: np.ndarray   # (1,) int64: the sample that hit last, tried first (-1: none yet)


class CollisionArrays(NamedTuple):
    """Everything :func:`collides` reads."""

    samples: SampleArrays
    surface: SurfaceArrays
    static_field: FieldArrays
    moving_field: FieldArrays
    static_refs: np.ndarray   # (p, 3) world
    moving_refs: np.ndarray   # (q, 3) body frame


# ---- exact distances ---------------------------------------------------------------------------
@njit(cache=True)
def point_triangle_distance(p, tri):
    """Euclidean distance from point p (3,) to the triangle tri (3, 3) (Ericson's closest point)."""
    a, b, c = tri[0], tri[1], tri[2]
    ab = b - a
    ac = c - a
    ap = p - a
    d1 = ab @ ap
    d2 = ac @ ap
    if d1 <= 0.0 and d2 <= 0.0:
        return np.sqrt(ap @ ap)
    bp = p - b
    d3 = ab @ bp
    d4 = ac @ bp
    if d3 >= 0.0 and d4 <= d3:
        return np.sqrt(bp @ bp)
    vc = d1 * d4 - d3 * d2
    if vc <= 0.0 and d1 >= 0.0 and d3 <= 0.0:
        q = a + ab * (d1 / (d1 - d3))
        return np.sqrt((p - q) @ (p - q))
    cp = p - c
    d5 = ab @ cp
    d6 = ac @ cp
    if d6 >= 0.0 and d5 <= d6:
        return np.sqrt(cp @ cp)
    vb = d5 * d2 - d1 * d6
    if vb <= 0.0 and d2 >= 0.0 and d6 <= 0.0:
        q = a + ac * (d2 / (d2 - d6))
        return np.sqrt((p - q) @ (p - q))
    va = d3 * d6 - d5 * d4
    if va <= 0.0 and (d4 - d3) >= 0.0 and (d5 - d6) >= 0.0:
        q = b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)))
        return np.sqrt((p - q) @ (p - q))
    denom = 1.0 / (va + vb + vc)
    q = a + ab * (vb * denom) + ac * (vc * denom)
    return np.sqrt((p - q) @ (p - q))


@njit(cache=True)
def point_ellipsoid_distance(p, centre, semi_axes, rotation):
    """Distance from p to the solid ellipsoid (0 inside): the root t >= 0 of
    sum_i (a_i y_i / (t + a_i^2))^2 = 1 by Newton from t = 0 (monotone for this convex,
    decreasing function), y the point in the ellipsoid's axes (Eberly)."""
    d = p - centre
    y = np.abs(rotation.T @ d)
    a2 = semi_axes * semi_axes
    q = (y[0] * y[0]) / a2[0] + (y[1] * y[1]) / a2[1] + (y[2] * y[2]) / a2[2]
    if q <= 1.0:
        return 0.0
    t = 0.0
    for _ in range(100):
        f = -1.0
        df = 0.0
        for i in range(3):
            r = semi_axes[i] * y[i] / (t + a2[i])
            f += r * r
            df -= 2.0 * r * r / (t + a2[i])
        step = -f / df
        t += step
        if step <= 1e-15 * (t + a2.max()):
            break
    z = a2 * y / (t + a2)
    return np.sqrt(((y - z) ** 2).sum())


@njit(cache=True, inline="always")
def primitive_distance(surface, k, p):
    """Exact distance from p to primitive k of the surface (a triangle, or a solid ellipsoid:
    0 inside, where a sample of the moving body is a true overlap)."""
    nt = surface.triangles.shape[0]
    if k < nt:
        return point_triangle_distance(p, surface.triangles[k])
    e = k - nt
    return point_ellipsoid_distance(p, surface.centres[e], surface.semi_axes[e],
                                    surface.rotations[e])


@njit(cache=True, inline="always")
def within(surface, k, p, gap):
    """Whether p lies within ``gap`` of primitive k (exact); for an ellipsoid the bounds
    (q - 1) a_min <= distance <= (q - 1) a_max (q the scaled radius) decide most points before the
    exact distance is needed."""
    nt = surface.triangles.shape[0]
    if k >= nt:
        e = k - nt
        d = p - surface.centres[e]
        q2 = d @ surface.forms[e] @ d
        if q2 <= 1.0:
            return True
        q1 = np.sqrt(q2) - 1.0
        if q1 * surface.semi_axes[e].min() >= gap:
            return False
        if q1 * surface.semi_axes[e].max() < gap:
            return True
    return primitive_distance(surface, k, p) < gap


@njit(cache=True, inline="always")
def surface_distance_bound(surface, k, p):
    """A lower bound of the distance from p to primitive k's surface: exact for triangles and
    for points outside an ellipsoid, (1 - q) a_min inside it (q the point's scaled radius)."""
    nt = surface.triangles.shape[0]
    if k < nt:
        return point_triangle_distance(p, surface.triangles[k])
    e = k - nt
    d = p - surface.centres[e]
    q2 = d @ surface.forms[e] @ d
    if q2 < 1.0:
        return (1.0 - np.sqrt(q2)) * surface.semi_axes[e].min()
    return point_ellipsoid_distance(p, surface.centres[e], surface.semi_axes[e],
                                    surface.rotations[e])


# ---- culling and the narrow phase --------------------------------------------------------------
@njit(cache=True, inline="always")
def _far_from_surface(surface, y0, y1, y2, r):
    """True if no point within r of y lies in a brick with listed primitives."""
    d2 = 0.0
    for a, y in ((0, y0), (1, y1), (2, y2)):
        g = max(surface.inner_lo[a] - y, y - surface.inner_hi[a], 0.0)
        d2 += g * g
    if d2 > r * r:
        return True
    top = surface.top
    side0 = BRICK * surface.spacing[0]
    side1 = BRICK * surface.spacing[1]
    side2 = BRICK * surface.spacing[2]
    bi = min(max(int(np.floor((y0 - surface.origin[0]) / side0)), 0), top.shape[0] - 1)
    bj = min(max(int(np.floor((y1 - surface.origin[1]) / side1)), 0), top.shape[1] - 1)
    bk = min(max(int(np.floor((y2 - surface.origin[2]) / side2)), 0), top.shape[2] - 1)
    c0 = y0 - (surface.origin[0] + (bi + 0.5) * side0)
    c1 = y1 - (surface.origin[1] + (bj + 0.5) * side1)
    c2 = y2 - (surface.origin[2] + (bk + 0.5) * side2)
    half = 0.5 * np.sqrt(side0 * side0 + side1 * side1 + side2 * side2)
    free = surface.near[bi, bj, bk] - half - r
    return free > 0.0 and free * free > c0 * c0 + c1 * c1 + c2 * c2


@njit(cache=True, inline="always")
def lower_bound(surface, x0, x1, x2):
    """(brick list index or NONE, a lower bound of D at x): the trilinear interpolation of the
    node bounds minus sqrt(sum_a h_a^2 f_a (1 - f_a)) (see the module docstring); (NONE, inf)
    where no primitive is listed."""
    u0 = (x0 - surface.origin[0]) / surface.spacing[0]
    u1 = (x1 - surface.origin[1]) / surface.spacing[1]
    u2 = (x2 - surface.origin[2]) / surface.spacing[2]
    if u0 < 0.0 or u1 < 0.0 or u2 < 0.0:
        return NONE, surface.reach
    i, j, k = int(u0), int(u1), int(u2)
    bi, bj, bk = i // BRICK, j // BRICK, k // BRICK
    top = surface.top
    if bi >= top.shape[0] or bj >= top.shape[1] or bk >= top.shape[2]:
        return NONE, surface.reach
    b = top[bi, bj, bk]
    if b == NONE:
        return NONE, surface.reach
    f0, f1, f2 = u0 - i, u1 - j, u2 - k
    li, lj, lk = i - bi * BRICK, j - bj * BRICK, k - bk * BRICK
    nd = surface.nodes[b]
    interp = 0.0
    for a in range(2):
        wa = f0 if a else 1.0 - f0
        for c in range(2):
            wc = wa * (f1 if c else 1.0 - f1)
            for e in range(2):
                interp += wc * (f2 if e else 1.0 - f2) * nd[li + a, lj + c, lk + e]
    h = surface.spacing
    slack = np.sqrt(h[0] ** 2 * f0 * (1 - f0) + h[1] ** 2 * f1 * (1 - f1) + h[2] ** 2 * f2 * (1 - f2))
    return b, interp - slack


@njit(cache=True)
def sample_hits(surface, x):
    """True if world point x (3,) lies within ``surface.gap`` of a listed primitive of its brick
    (exact distances, after the lower-bound cull)."""
    b, bound = lower_bound(surface, x[0], x[1], x[2])
    if b == NONE or bound >= surface.gap:
        return False
    for q in range(surface.prim_start[b], surface.prim_start[b + 1]):
        if within(surface, surface.prim_index[q], x, surface.gap):
            return True
    return False


@njit(cache=True)
def surface_hit(rot, t, samples, surface):
    """True if a posed surface sample lies within ``surface.gap`` of the static surface: the
    witness first, then every group, culled by :func:`_far_from_surface` (super-chunks, chunks)
    and by the lower bound at their centre (one-voxel cells); one loop nest, so no bundle is
    passed per group. A hit becomes the witness."""
    gap = surface.gap
    x = np.empty(3)
    w = samples.witness[0]
    if 0 <= w < samples.points.shape[0]:
        x[0], x[1], x[2] = xf(rot, t, samples.points[w])
        if sample_hits(surface, x):
            return True
    for g in range(samples.super_centre.shape[0]):
        w0, w1, w2 = xf(rot, t, samples.super_centre[g])
        if _far_from_surface(surface, w0, w1, w2, samples.super_radius[g]):
            continue
        for c in range(samples.super_start[g], samples.super_start[g + 1]):
            y0, y1, y2 = xf(rot, t, samples.chunk_centre[c])
            if _far_from_surface(surface, y0, y1, y2, samples.chunk_radius[c]):
                continue
            for b in range(samples.chunk_start[c], samples.chunk_start[c + 1]):
                z0, z1, z2 = xf(rot, t, samples.brick_centre[b])
                _, bound = lower_bound(surface, z0, z1, z2)
                if bound - samples.brick_radius[b] >= gap:
                    continue
                for p in range(samples.brick_start[b], samples.brick_start[b + 1]):
                    x[0], x[1], x[2] = xf(rot, t, samples.points[p])
                    brick, lb = lower_bound(surface, x[0], x[1], x[2])
                    if brick == NONE or lb >= gap:
                        continue
                    for q in range(surface.prim_start[brick], surface.prim_start[brick + 1]):
                        if within(surface, surface.prim_index[q], x, gap):
                            samples.witness[0] = p
                            return True
    return False


@njit(cache=True)
def contained(rot, t, coll):
    """True if a component's reference point lies in a cell whose eight voxels are all full in
    the other body (a sure overlap): the moving body's references in the static field, and the
    static references, pulled back by the inverse pose, in the moving body's field."""
    for q in range(coll.moving_refs.shape[0]):
        x0, x1, x2 = xf(rot, t, coll.moving_refs[q])
        if field_value(coll.static_field, 0, x0, x1, x2) >= 1.0:
            return True
    for q in range(coll.static_refs.shape[0]):
        d0 = coll.static_refs[q, 0] - t[0]
        d1 = coll.static_refs[q, 1] - t[1]
        d2 = coll.static_refs[q, 2] - t[2]
        b0 = rot[0, 0] * d0 + rot[1, 0] * d1 + rot[2, 0] * d2
        b1 = rot[0, 1] * d0 + rot[1, 1] * d1 + rot[2, 1] * d2
        b2 = rot[0, 2] * d0 + rot[1, 2] * d1 + rot[2, 2] * d2
        if field_value(coll.moving_field, 0, b0, b1, b2) >= 1.0:
            return True
    return False


@njit(cache=True)
def collides(rot, t, coll):
    """Yes/no collision of the moving body posed by (rot, t) with the static body: a surface
    sample within ``gap`` of the static surface (early exit), or a sure containment."""
    return surface_hit(rot, t, coll.samples, coll.surface) or contained(rot, t, coll)


@njit(cache=True, nogil=True)
def _collides_range(lo, hi, rots, ts, coll, out):
    for i in range(lo, hi):
        out[i] = collides(rots[i], ts[i], coll)


def collides_many(rots, ts, coll):
    """:func:`collides` for poses (rots[i], ts[i]) on all threads; (n,) bool."""
    out = np.empty(rots.shape[0], dtype=np.bool_)
    run_chunks(_collides_range, rots.shape[0], rots, ts, coll, out)
    return out


# ---- building the static index -----------------------------------------------------------------
@njit(cache=True, inline="always")
def _bbox(surface, k, reach):
    nt = surface.triangles.shape[0]
    lo = np.empty(3)
    hi = np.empty(3)
    if k < nt:
        for a in range(3):
            lo[a] = min(surface.triangles[k, 0, a], surface.triangles[k, 1, a],
                        surface.triangles[k, 2, a]) - reach
            hi[a] = max(surface.triangles[k, 0, a], surface.triangles[k, 1, a],
                        surface.triangles[k, 2, a]) + reach
    else:
        e = k - nt
        r = surface.rotations[e]
        ax = surface.semi_axes[e]
        for a in range(3):
            half = np.sqrt((r[a, 0] * ax[0]) ** 2 + (r[a, 1] * ax[1]) ** 2 + (r[a, 2] * ax[2]) ** 2)
            lo[a] = surface.centres[e, a] - half - reach
            hi[a] = surface.centres[e, a] + half + reach
    return lo, hi


@njit(cache=True, inline="always")
def _brick_range(surface, k, reach, shape):
    """Brick index ranges (i0 (3,), i1 (3,), inclusive) met by primitive k's grown bbox."""
    lo, hi = _bbox(surface, k, reach)
    i0 = np.empty(3, dtype=np.int64)
    i1 = np.empty(3, dtype=np.int64)
    for a in range(3):
        side = BRICK * surface.spacing[a]
        i0[a] = max(0, int(np.floor((lo[a] - surface.origin[a]) / side)))
        i1[a] = min(shape[a] - 1, int(np.floor((hi[a] - surface.origin[a]) / side)))
    return i0, i1


@njit(cache=True, inline="always")
def _listed(surface, k, bi, bj, bk, reach):
    """Whether brick (bi, bj, bk) may come within ``reach`` of primitive k: always for a
    triangle in range; for an ellipsoid, unless a lower bound of the distance from the brick's
    centre to its surface, |q - 1| a_min (q the centre's scaled radius), exceeds ``reach`` plus
    half the brick's diagonal."""
    nt = surface.triangles.shape[0]
    if k < nt:
        return True
    e = k - nt
    side = BRICK * surface.spacing
    d = np.empty(3)
    d[0] = surface.origin[0] + (bi + 0.5) * side[0] - surface.centres[e, 0]
    d[1] = surface.origin[1] + (bj + 0.5) * side[1] - surface.centres[e, 1]
    d[2] = surface.origin[2] + (bk + 0.5) * side[2] - surface.centres[e, 2]
    q = np.sqrt(d @ surface.forms[e] @ d)
    half = 0.5 * np.sqrt(side[0] ** 2 + side[1] ** 2 + side[2] ** 2)
    return abs(q - 1.0) * surface.semi_axes[e].min() <= reach + half


@njit(cache=True)
def _pairs(surface, shape, reach, counts, cursor, index, fill):
    """Count (fill=False) or write (fill=True) the (brick, primitive) pairs."""
    for k in range(surface.triangles.shape[0] + surface.centres.shape[0]):
        i0, i1 = _brick_range(surface, k, reach, shape)
        for bi in range(i0[0], i1[0] + 1):
            for bj in range(i0[1], i1[1] + 1):
                for bk in range(i0[2], i1[2] + 1):
                    if not _listed(surface, k, bi, bj, bk, reach):
                        continue
                    q = (bi * shape[1] + bj) * shape[2] + bk
                    if fill:
                        index[cursor[q]] = k
                        cursor[q] += 1
                    else:
                        counts[q] += 1


@njit(cache=True)
def primitive_lists(surface, shape, reach):
    """Per brick of the lattice (``shape`` bricks from ``surface.origin``), the primitives whose
    bounding box grown by ``reach`` meets the brick's cube: (start (nb + 1,), index) in CSR form,
    bricks numbered (bi * shape[1] + bj) * shape[2] + bk."""
    nb = shape[0] * shape[1] * shape[2]
    counts = np.zeros(nb, dtype=np.int64)
    dummy = np.empty(0, dtype=np.int64)
    _pairs(surface, shape, reach, counts, dummy, dummy, False)
    start = np.zeros(nb + 1, dtype=np.int64)
    for q in range(nb):
        start[q + 1] = start[q] + counts[q]
    index = np.empty(start[-1], dtype=np.int64)
    _pairs(surface, shape, reach, counts, start[:-1].copy(), index, True)
    return start, index


@njit(cache=True, parallel=True)
def node_distances(surface, bricks, start, index, reach):
    """min(reach, exact distance to the listed primitives) at the (BRICK + 1)^3 nodes of each
    listed brick (``bricks`` (m, 3) brick indices; ``start``/``index`` their CSR lists); each
    primitive is measured only from the nodes inside its bounding box grown by ``reach``."""
    m = bricks.shape[0]
    n = BRICK + 1
    out = np.empty((m, n, n, n), dtype=np.float32)
    for q in prange(m):
        dist = np.full((n, n, n), reach)
        p = np.empty(3)
        lo_n = np.empty(3, dtype=np.int64)
        hi_n = np.empty(3, dtype=np.int64)
        for s in range(start[q], start[q + 1]):
            k = index[s]
            lo, hi = _bbox(surface, k, reach)
            for a in range(3):
                base = surface.origin[a] + bricks[q, a] * BRICK * surface.spacing[a]
                lo_n[a] = max(0, int(np.ceil((lo[a] - base) / surface.spacing[a])))
                hi_n[a] = min(BRICK, int(np.floor((hi[a] - base) / surface.spacing[a])))
            for i in range(lo_n[0], hi_n[0] + 1):
                for j in range(lo_n[1], hi_n[1] + 1):
                    for kk in range(lo_n[2], hi_n[2] + 1):
                        p[0] = surface.origin[0] + (bricks[q, 0] * BRICK + i) * surface.spacing[0]
                        p[1] = surface.origin[1] + (bricks[q, 1] * BRICK + j) * surface.spacing[1]
                        p[2] = surface.origin[2] + (bricks[q, 2] * BRICK + kk) * surface.spacing[2]
                        dist[i, j, kk] = min(dist[i, j, kk], surface_distance_bound(surface, k, p))
        for i in range(n):
            for j in range(n):
                for kk in range(n):
                    out[q, i, j, kk] = np.float32(dist[i, j, kk] * (1.0 - 3e-7))  # rounded down
    return out
