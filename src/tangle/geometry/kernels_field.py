"""numba kernels: overlap volume and yes/no collision of a posed moving body with a static field.

The static field is a fractional-occupancy grid (looked up trilinearly) with two culling grids:
``dist_out[v]``, the distance from voxel centre v to the nearest voxel with occupancy > 0, and
``dist_in[v]``, the distance to the nearest voxel with occupancy < 1 (length units). The trilinear
field is zero farther than ``hdiag`` (the voxel diagonal) from every positive voxel centre, and one
wherever all eight surrounding centres are full, so for a ball of radius r around y, with v the
voxel nearest to y,

* ``dist_out[v] - |y - c_v| - hdiag > r``  means the ball sees zero occupancy, and
* ``dist_in[v] - |y - c_v| - hdiag > r``   means the ball sees full occupancy.

The moving body is a set of sample points with volume weights, grouped three levels deep
(super-chunks of chunks of bricks of points), each group with a bounding ball in the body frame.
A query transforms a group's centre and only descends into groups the field does not decide.
"""

from __future__ import annotations

import numpy as np
from numba import njit

CULL_STRIDE = 2  # the culling grids keep every CULL_STRIDE-th voxel centre per axis (cache-sized)


@njit(cache=True, inline="always")
def trilinear(occ, origin, inv_spacing, x, y, z):
    """Trilinear interpolation of voxel-centre values ``occ``; zero outside the grid."""
    u = (x - origin[0]) * inv_spacing[0]
    v = (y - origin[1]) * inv_spacing[1]
    w = (z - origin[2]) * inv_spacing[2]
    if u < 0.0 or v < 0.0 or w < 0.0:
        return 0.0
    i = int(u)
    j = int(v)
    k = int(w)
    if i + 1 >= occ.shape[0] or j + 1 >= occ.shape[1] or k + 1 >= occ.shape[2]:
        return 0.0
    fu = u - i
    fv = v - j
    fw = w - k
    c00 = occ[i, j, k] * (1.0 - fu) + occ[i + 1, j, k] * fu
    c10 = occ[i, j + 1, k] * (1.0 - fu) + occ[i + 1, j + 1, k] * fu
    c01 = occ[i, j, k + 1] * (1.0 - fu) + occ[i + 1, j, k + 1] * fu
    c11 = occ[i, j + 1, k + 1] * (1.0 - fu) + occ[i + 1, j + 1, k + 1] * fu
    c0 = c00 * (1.0 - fv) + c10 * fv
    c1 = c01 * (1.0 - fv) + c11 * fv
    return c0 * (1.0 - fw) + c1 * fw


@njit(cache=True, inline="always")
def cell_flag(mask, origin, inv_spacing, x, y, z):
    """``mask[i, j, k]`` of the cell between voxel centres (i..i+1, j..j+1, k..k+1) holding the
    point; False outside the grid."""
    u = (x - origin[0]) * inv_spacing[0]
    v = (y - origin[1]) * inv_spacing[1]
    w = (z - origin[2]) * inv_spacing[2]
    if u < 0.0 or v < 0.0 or w < 0.0:
        return False
    i = int(u)
    j = int(v)
    k = int(w)
    if i >= mask.shape[0] or j >= mask.shape[1] or k >= mask.shape[2]:
        return False
    return mask[i, j, k] != 0


@njit(cache=True, inline="always")
def _nearest(dist, origin, spacing, y0, y1, y2):
    """dist[v] and |y - c_v| for the culling-grid centre v nearest to y (clamped into the grid);
    ``spacing`` is the culling grid's."""
    i = min(max(int(np.floor((y0 - origin[0]) / spacing[0] + 0.5)), 0), dist.shape[0] - 1)
    j = min(max(int(np.floor((y1 - origin[1]) / spacing[1] + 0.5)), 0), dist.shape[1] - 1)
    k = min(max(int(np.floor((y2 - origin[2]) / spacing[2] + 0.5)), 0), dist.shape[2] - 1)
    d0 = y0 - (origin[0] + i * spacing[0])
    d1 = y1 - (origin[1] + j * spacing[1])
    d2 = y2 - (origin[2] + k * spacing[2])
    return dist[i, j, k], np.sqrt(d0 * d0 + d1 * d1 + d2 * d2)


@njit(cache=True, inline="always")
def _margin_out(dist, origin, spacing, y0, y1, y2):
    """Lower bound on the distance from y to the nearest positive voxel centre: the larger of
    dist[v] - |y - c_v| and the distance to the box of culling centres (>= |y - c_v| - half its
    diagonal); the positive centres lie within one fine voxel of that box."""
    d, dc = _nearest(dist, origin, spacing, y0, y1, y2)
    half = 0.5 * np.sqrt(spacing[0] * spacing[0] + spacing[1] * spacing[1]
                         + spacing[2] * spacing[2])
    return max(d - dc, dc - 2.0 * half)


@njit(cache=True, inline="always")
def _margin_in(dist, origin, spacing, y0, y1, y2):
    """Lower bound on the distance from y to the nearest non-full voxel centre."""
    d, dc = _nearest(dist, origin, spacing, y0, y1, y2)
    return d - dc


@njit(cache=True, inline="always")
def _xf(rot, t, p):
    return (
        rot[0, 0] * p[0] + rot[0, 1] * p[1] + rot[0, 2] * p[2] + t[0],
        rot[1, 0] * p[0] + rot[1, 1] * p[1] + rot[1, 2] * p[2] + t[1],
        rot[2, 0] * p[0] + rot[2, 1] * p[1] + rot[2, 2] * p[2] + t[2],
    )


@njit(cache=True)
def _bricks_volume(rot, t, c, points, weights, brick_start, brick_centre, brick_radius,
                   brick_weight, chunk_start, occ, dist_out, dist_in, origin, spacing, cs, inv,
                   hdiag):
    total = 0.0
    for b in range(chunk_start[c], chunk_start[c + 1]):
        z0, z1, z2 = _xf(rot, t, brick_centre[b])
        rb = brick_radius[b] + hdiag
        if _margin_out(dist_out, origin, cs, z0, z1, z2) > rb:
            continue
        if _margin_in(dist_in, origin, cs, z0, z1, z2) > rb:
            total += brick_weight[b]
            continue
        for p in range(brick_start[b], brick_start[b + 1]):
            q0 = points[p, 0]
            q1 = points[p, 1]
            q2 = points[p, 2]
            x0 = rot[0, 0] * q0 + rot[0, 1] * q1 + rot[0, 2] * q2 + t[0]
            x1 = rot[1, 0] * q0 + rot[1, 1] * q1 + rot[1, 2] * q2 + t[1]
            x2 = rot[2, 0] * q0 + rot[2, 1] * q1 + rot[2, 2] * q2 + t[2]
            total += weights[p] * trilinear(occ, origin, inv, x0, x1, x2)
    return total


@njit(cache=True)
def overlap_volume(
    rot, t,
    points, weights,
    brick_start, brick_centre, brick_radius, brick_weight,
    chunk_start, chunk_centre, chunk_radius, chunk_weight,
    super_start, super_centre, super_radius, super_weight,
    occ, dist_out, dist_in, origin, spacing,
):
    """Sum over moving sample points of weight * static occupancy at the posed point."""
    hdiag = np.sqrt(spacing[0] ** 2 + spacing[1] ** 2 + spacing[2] ** 2)
    inv = 1.0 / spacing
    cs = spacing * CULL_STRIDE
    total = 0.0
    for g in range(super_centre.shape[0]):
        w0, w1, w2 = _xf(rot, t, super_centre[g])
        rs = super_radius[g] + hdiag
        if _margin_out(dist_out, origin, cs, w0, w1, w2) > rs:
            continue
        if _margin_in(dist_in, origin, cs, w0, w1, w2) > rs:
            total += super_weight[g]
            continue
        for c in range(super_start[g], super_start[g + 1]):
            y0, y1, y2 = _xf(rot, t, chunk_centre[c])
            r = chunk_radius[c] + hdiag
            if _margin_out(dist_out, origin, cs, y0, y1, y2) > r:
                continue
            if _margin_in(dist_in, origin, cs, y0, y1, y2) > r:
                total += chunk_weight[c]
                continue
            total += _bricks_volume(rot, t, c, points, weights, brick_start, brick_centre,
                                    brick_radius, brick_weight, chunk_start, occ, dist_out,
                                    dist_in, origin, spacing, cs, inv, hdiag)
    return total


@njit(cache=True)
def _bricks_hit(rot, t, c, points, brick_start, brick_centre, brick_radius, chunk_start, cells,
                dist_out, origin, cs, inv, hdiag):
    for b in range(chunk_start[c], chunk_start[c + 1]):
        z0, z1, z2 = _xf(rot, t, brick_centre[b])
        if _margin_out(dist_out, origin, cs, z0, z1, z2) > brick_radius[b] + hdiag:
            continue
        for p in range(brick_start[b], brick_start[b + 1]):
            q0 = points[p, 0]
            q1 = points[p, 1]
            q2 = points[p, 2]
            x0 = rot[0, 0] * q0 + rot[0, 1] * q1 + rot[0, 2] * q2 + t[0]
            x1 = rot[1, 0] * q0 + rot[1, 1] * q1 + rot[1, 2] * q2 + t[1]
            x2 = rot[2, 0] * q0 + rot[2, 1] * q1 + rot[2, 2] * q2 + t[2]
            if cell_flag(cells, origin, inv, x0, x1, x2):
                return True
    return False


@njit(cache=True)
def collides(
    rot, t,
    points,
    brick_start, brick_centre, brick_radius,
    chunk_start, chunk_centre, chunk_radius,
    super_start, super_centre, super_radius,
    cells, dist_out, origin, spacing,
    ref_points, moving_cells, moving_origin, moving_spacing,
):
    """True if a moving sample point lies in a flagged static cell (early exit), or if a static
    reference point (one per static component) lies in a flagged cell of the moving body (a
    static piece wholly inside the moving body). A cell is flagged when the trilinear
    interpolation of the (dilated) occupancy is positive somewhere in it."""
    hdiag = np.sqrt(spacing[0] ** 2 + spacing[1] ** 2 + spacing[2] ** 2)
    inv = 1.0 / spacing
    cs = spacing * CULL_STRIDE
    minv = 1.0 / moving_spacing
    for g in range(super_centre.shape[0]):
        w0, w1, w2 = _xf(rot, t, super_centre[g])
        if _margin_out(dist_out, origin, cs, w0, w1, w2) > super_radius[g] + hdiag:
            continue
        for c in range(super_start[g], super_start[g + 1]):
            y0, y1, y2 = _xf(rot, t, chunk_centre[c])
            if _margin_out(dist_out, origin, cs, y0, y1, y2) > chunk_radius[c] + hdiag:
                continue
            if _bricks_hit(rot, t, c, points, brick_start, brick_centre, brick_radius,
                           chunk_start, cells, dist_out, origin, cs, inv, hdiag):
                return True
    for q in range(ref_points.shape[0]):
        # inverse pose: rot^T (x - t)
        d0 = ref_points[q, 0] - t[0]
        d1 = ref_points[q, 1] - t[1]
        d2 = ref_points[q, 2] - t[2]
        b0 = rot[0, 0] * d0 + rot[1, 0] * d1 + rot[2, 0] * d2
        b1 = rot[0, 1] * d0 + rot[1, 1] * d1 + rot[2, 1] * d2
        b2 = rot[0, 2] * d0 + rot[1, 2] * d1 + rot[2, 2] * d2
        if cell_flag(moving_cells, moving_origin, minv, b0, b1, b2):
            return True
    return False


@njit(cache=True)
def overlap_volume_brute(rot, t, points, weights, occ, origin, spacing):
    """Reference without culling: every sample point looked up."""
    inv = 1.0 / spacing
    total = 0.0
    for p in range(points.shape[0]):
        x0, x1, x2 = _xf(rot, t, points[p])
        total += weights[p] * trilinear(occ, origin, inv, x0, x1, x2)
    return total


@njit(cache=True)
def resample(src, src_origin, src_spacing, rot, t, origin, spacing, shape):
    """Occupancy on a world grid of a source grid posed by (rot, t): trilinear at pulled-back
    voxel centres."""
    out = np.zeros((shape[0], shape[1], shape[2]))
    inv = 1.0 / src_spacing
    for i in range(shape[0]):
        for j in range(shape[1]):
            for k in range(shape[2]):
                d0 = origin[0] + i * spacing[0] - t[0]
                d1 = origin[1] + j * spacing[1] - t[1]
                d2 = origin[2] + k * spacing[2] - t[2]
                b0 = rot[0, 0] * d0 + rot[1, 0] * d1 + rot[2, 0] * d2
                b1 = rot[0, 1] * d0 + rot[1, 1] * d1 + rot[2, 1] * d2
                b2 = rot[0, 2] * d0 + rot[1, 2] * d1 + rot[2, 2] * d2
                out[i, j, k] = trilinear(src, src_origin, inv, b0, b1, b2)
    return out


@njit(cache=True)
def overlap_volumes(rots, ts, args):
    """:func:`overlap_volume` for poses (rots[i], ts[i]); ``args`` is the flat-array tuple."""
    out = np.empty(rots.shape[0])
    for i in range(rots.shape[0]):
        out[i] = overlap_volume(rots[i], ts[i], *args)
    return out


@njit(cache=True)
def collides_many(rots, ts, args):
    """:func:`collides` for poses (rots[i], ts[i]); ``args`` is the flat-array tuple."""
    out = np.empty(rots.shape[0], dtype=np.bool_)
    for i in range(rots.shape[0]):
        out[i] = collides(rots[i], ts[i], *args)
    return out
