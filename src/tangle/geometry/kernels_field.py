"""numba kernels: overlap volume of a posed moving body with a static field.

Argument bundles (numba-compatible NamedTuples, built only in :mod:`tangle.geometry.field`):

* :class:`FieldArrays` (static): the sparse node field. The field's lattice of *nodes* (voxel
  centres) is grouped into bricks of ``BRICK`` cells; ``top[T]`` is ``UNIFORM_ZERO``,
  ``UNIFORM_ONE`` or the index of brick T's ``(BRICK + 1)^3`` nodes in ``nodes``. Each node holds
  four channels: the occupancy A and its second differences along x, y and z (Dx, Dy, Dz).
  ``near[T]`` is the distance (length units, rounded down) from brick T's centre to the nearest
  stored brick's centre; ``inner_lo``/``inner_hi`` bound the stored bricks (the outermost layer of
  bricks is always uniform zero).
* :class:`MovingArrays` (moving body): its occupancy bricks (``BRICK``^3 voxels, full or stored)
  with bounding balls and weights, grouped into chunks and super-chunks of ``GROUP``^3.

The look-up of the field at a point with fractional cell coordinates f (per axis) is, by
``mode``: ``TRILINEAR``, the trilinear interpolation of A; ``SHARPEN_UNIFORM``, of A - (Dx + Dy +
Dz) / 6 (the blur correction for samples at random sub-voxel offsets); ``SHARPEN_ADAPTIVE``, of
A - sum_a k(f_a) D_a with k(f) = 1/12 + f (1 - f) / 2: the box filters of the two solids blur by
h^2/12 each (variance per axis), and trilinear interpolation at offset f by f (1 - f) h^2, so the
bias is cancelled for every offset, including the fixed offset of a pure translation of a
grid-aligned body (see :mod:`tangle.geometry.queries`).

Culling: a ball of radius r around y (a posed group's bounding ball) that touches no stored brick
sees one uniform value (regions of uniform zero and uniform one cannot touch, as neighbouring bricks
share their boundary nodes), and is skipped (zero) or added whole (one).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit, prange

from tangle.threads import run_chunks

BRICK = 4
UNIFORM_ZERO = -1
UNIFORM_ONE = -2
TRILINEAR = 0
SHARPEN_UNIFORM = 1
SHARPEN_ADAPTIVE = 2


class FieldArrays(NamedTuple):
    """Static sparse node field (see the module docstring)."""

    top: np.ndarray        # (nb0, nb1, nb2) int32
    nodes: np.ndarray      # (n, BRICK + 1, BRICK + 1, BRICK + 1, 4) float32
    near: np.ndarray       # (nb0, nb1, nb2) float32, length units
    origin: np.ndarray     # (3,) centre of node 0 of brick top[0, 0, 0]
    spacing: np.ndarray    # (3,)
    inv_spacing: np.ndarray  # (3,) 1 / spacing
    inner_lo: np.ndarray   # (3,) lower corner of the bricks that may be stored
    inner_hi: np.ndarray   # (3,) upper corner


class MovingArrays(NamedTuple):
    """A moving body's occupancy bricks and their groups (body frame, length units)."""

    occ: np.ndarray            # (m, BRICK, BRICK, BRICK) float64, stored bricks
    brick_occ: np.ndarray      # (n,) int64: index into occ, or UNIFORM_ONE for a full brick
    brick_origin: np.ndarray   # (n, 3) centre of the brick's first voxel
    brick_centre: np.ndarray   # (n, 3)
    brick_radius: np.ndarray   # (n,)
    brick_weight: np.ndarray   # (n,) volume
    chunk_start: np.ndarray    # (n_chunks + 1,) first brick of each chunk
    chunk_centre: np.ndarray
    chunk_radius: np.ndarray
    chunk_weight: np.ndarray
    super_start: np.ndarray    # (n_supers + 1,) first chunk of each super-chunk
    super_centre: np.ndarray
    super_radius: np.ndarray
    super_weight: np.ndarray
    spacing: np.ndarray        # (3,)


class OverlapArrays(NamedTuple):
    """Everything :func:`estimate` reads: the moving body, the static field and the look-up
    mode (``TRILINEAR``, ``SHARPEN_UNIFORM`` or ``SHARPEN_ADAPTIVE``)."""

    moving: MovingArrays
    field: FieldArrays
    mode: int


@njit(cache=True, inline="always")
def xf(rot, t, p):
    """rot @ p + t as three floats."""
    return (
        rot[0, 0] * p[0] + rot[0, 1] * p[1] + rot[0, 2] * p[2] + t[0],
        rot[1, 0] * p[0] + rot[1, 1] * p[1] + rot[1, 2] * p[2] + t[1],
        rot[2, 0] * p[0] + rot[2, 1] * p[1] + rot[2, 2] * p[2] + t[2],
    )


@njit(cache=True, inline="always")
def _coefficient(mode, f):
    if mode == SHARPEN_ADAPTIVE:
        return 1.0 / 12.0 + 0.5 * f * (1.0 - f)
    if mode == SHARPEN_UNIFORM:
        return 1.0 / 6.0
    return 0.0


@njit(cache=True, inline="always")
def field_value(field, mode, x0, x1, x2):
    """The field's look-up (``mode``) at world point (x0, x1, x2); zero outside the grid."""
    u0 = (x0 - field.origin[0]) * field.inv_spacing[0]
    u1 = (x1 - field.origin[1]) * field.inv_spacing[1]
    u2 = (x2 - field.origin[2]) * field.inv_spacing[2]
    if u0 < 0.0 or u1 < 0.0 or u2 < 0.0:
        return 0.0
    i, j, k = int(u0), int(u1), int(u2)
    bi, bj, bk = i // BRICK, j // BRICK, k // BRICK
    top = field.top
    if bi >= top.shape[0] or bj >= top.shape[1] or bk >= top.shape[2]:
        return 0.0
    b = top[bi, bj, bk]
    if b == UNIFORM_ZERO:
        return 0.0
    if b == UNIFORM_ONE:
        return 1.0
    f0, f1, f2 = u0 - i, u1 - j, u2 - k
    li, lj, lk = i - bi * BRICK, j - bj * BRICK, k - bk * BRICK
    nd = field.nodes[b]
    a0 = a1 = a2 = a3 = 0.0
    for a in range(2):
        wa = f0 if a else 1.0 - f0
        for c in range(2):
            wc = wa * (f1 if c else 1.0 - f1)
            for e in range(2):
                w = wc * (f2 if e else 1.0 - f2)
                node = nd[li + a, lj + c, lk + e]
                a0 += w * node[0]
                a1 += w * node[1]
                a2 += w * node[2]
                a3 += w * node[3]
    if mode == TRILINEAR:
        return a0
    return (a0 - _coefficient(mode, f0) * a1 - _coefficient(mode, f1) * a2
            - _coefficient(mode, f2) * a3)


@njit(cache=True, inline="always")
def ball_state(field, y0, y1, y2, r):
    """-1 if the field is uniformly zero in the ball of radius r around y, +1 if uniformly one,
    else 0 (see the module docstring)."""
    d2 = 0.0
    for a, y in ((0, y0), (1, y1), (2, y2)):
        lo = field.inner_lo[a] - y
        hi = y - field.inner_hi[a]
        g = max(lo, hi, 0.0)
        d2 += g * g
    if d2 > r * r:
        return -1
    top = field.top
    side0 = BRICK * field.spacing[0]
    side1 = BRICK * field.spacing[1]
    side2 = BRICK * field.spacing[2]
    bi = min(max(int(np.floor((y0 - field.origin[0]) / side0)), 0), top.shape[0] - 1)
    bj = min(max(int(np.floor((y1 - field.origin[1]) / side1)), 0), top.shape[1] - 1)
    bk = min(max(int(np.floor((y2 - field.origin[2]) / side2)), 0), top.shape[2] - 1)
    c0 = y0 - (field.origin[0] + (bi + 0.5) * side0)
    c1 = y1 - (field.origin[1] + (bj + 0.5) * side1)
    c2 = y2 - (field.origin[2] + (bk + 0.5) * side2)
    half = 0.5 * np.sqrt(side0 * side0 + side1 * side1 + side2 * side2)
    free = field.near[bi, bj, bk] - half - r
    if free > 0.0 and free * free > c0 * c0 + c1 * c1 + c2 * c2:
        return 1 if top[bi, bj, bk] == UNIFORM_ONE else -1
    return 0


@njit(cache=True, inline="always")
def _brick_volume(rot, t, moving, b, field, mode):
    """Sum over the voxels of moving brick b of occupancy x field look-up (voxel volumes)."""
    h = moving.spacing
    p0, p1, p2 = xf(rot, t, moving.brick_origin[b])
    s = moving.brick_occ[b]
    total = 0.0
    for di in range(BRICK):
        for dj in range(BRICK):
            a0, a1 = di * h[0], dj * h[1]
            q0 = p0 + rot[0, 0] * a0 + rot[0, 1] * a1
            q1 = p1 + rot[1, 0] * a0 + rot[1, 1] * a1
            q2 = p2 + rot[2, 0] * a0 + rot[2, 1] * a1
            for dk in range(BRICK):
                w = 1.0 if s < 0 else moving.occ[s, di, dj, dk]
                if w == 0.0:
                    continue
                a2 = dk * h[2]
                total += w * field_value(field, mode, q0 + rot[0, 2] * a2, q1 + rot[1, 2] * a2,
                                         q2 + rot[2, 2] * a2)
    return total * h[0] * h[1] * h[2]


@njit(cache=True, inline="always")
def _chunk_volume(rot, t, moving, c, field, mode):
    total = 0.0
    for b in range(moving.chunk_start[c], moving.chunk_start[c + 1]):
        z0, z1, z2 = xf(rot, t, moving.brick_centre[b])
        state = ball_state(field, z0, z1, z2, moving.brick_radius[b])
        if state > 0:
            total += moving.brick_weight[b]
        elif state == 0:
            total += _brick_volume(rot, t, moving, b, field, mode)
    return total


@njit(cache=True)
def overlap_volume(rot, t, moving, field, mode):
    """Overlap volume (length units^3) of the moving body posed by (rot (3, 3), t (3,)) with the
    static field: sum over its voxels of occupancy x voxel volume x field look-up (``mode``)."""
    total = 0.0
    for g in range(moving.super_centre.shape[0]):
        w0, w1, w2 = xf(rot, t, moving.super_centre[g])
        state = ball_state(field, w0, w1, w2, moving.super_radius[g])
        if state > 0:
            total += moving.super_weight[g]
            continue
        if state < 0:
            continue
        for c in range(moving.super_start[g], moving.super_start[g + 1]):
            y0, y1, y2 = xf(rot, t, moving.chunk_centre[c])
            state = ball_state(field, y0, y1, y2, moving.chunk_radius[c])
            if state > 0:
                total += moving.chunk_weight[c]
            elif state == 0:
                total += _chunk_volume(rot, t, moving, c, field, mode)
    return total


@njit(cache=True)
def overlap_volume_brute(rot, t, moving, field, mode):
    """Reference without culling: every voxel of every moving brick looked up."""
    total = 0.0
    for b in range(moving.brick_occ.shape[0]):
        total += _brick_volume(rot, t, moving, b, field, mode)
    return total


@njit(cache=True)
def estimate(rot, t, ov):
    """:func:`overlap_volume` of the :class:`OverlapArrays` ``ov``, clipped at 0 (sharpened
    fields may undershoot)."""
    return max(0.0, overlap_volume(rot, t, ov.moving, ov.field, ov.mode))


@njit(cache=True, nogil=True)
def _overlap_range(lo, hi, rots, ts, ov, out):
    for i in range(lo, hi):
        out[i] = estimate(rots[i], ts[i], ov)


def overlap_volumes(rots, ts, ov):
    """:func:`estimate` for poses (rots[i] (3, 3), ts[i] (3,)) on all threads; (n,) float64."""
    out = np.empty(rots.shape[0])
    run_chunks(_overlap_range, rots.shape[0], rots, ts, ov, out)
    return out


@njit(cache=True)
def resample(src, src_origin, src_spacing, rot, t, origin, spacing, shape):
    """Occupancy on a world grid of a dense source grid posed by (rot, t): trilinear at
    pulled-back voxel centres (for static bodies in rotated poses)."""
    out = np.zeros((shape[0], shape[1], shape[2]))
    for i in range(shape[0]):
        for j in range(shape[1]):
            for k in range(shape[2]):
                d0 = origin[0] + i * spacing[0] - t[0]
                d1 = origin[1] + j * spacing[1] - t[1]
                d2 = origin[2] + k * spacing[2] - t[2]
                b0 = (rot[0, 0] * d0 + rot[1, 0] * d1 + rot[2, 0] * d2 - src_origin[0]) / src_spacing[0]
                b1 = (rot[0, 1] * d0 + rot[1, 1] * d1 + rot[2, 1] * d2 - src_origin[1]) / src_spacing[1]
                b2 = (rot[0, 2] * d0 + rot[1, 2] * d1 + rot[2, 2] * d2 - src_origin[2]) / src_spacing[2]
                out[i, j, k] = _trilinear_dense(src, b0, b1, b2)
    return out


@njit(cache=True, inline="always")
def _trilinear_dense(occ, u, v, w):
    """Trilinear interpolation of a dense grid at fractional index (u, v, w); 0 outside."""
    if u < 0.0 or v < 0.0 or w < 0.0:
        return 0.0
    i, j, k = int(u), int(v), int(w)
    if i + 1 >= occ.shape[0] or j + 1 >= occ.shape[1] or k + 1 >= occ.shape[2]:
        return 0.0
    fu, fv, fw = u - i, v - j, w - k
    c00 = occ[i, j, k] * (1.0 - fu) + occ[i + 1, j, k] * fu
    c10 = occ[i, j + 1, k] * (1.0 - fu) + occ[i + 1, j + 1, k] * fu
    c01 = occ[i, j, k + 1] * (1.0 - fu) + occ[i + 1, j, k + 1] * fu
    c11 = occ[i, j + 1, k + 1] * (1.0 - fu) + occ[i + 1, j + 1, k + 1] * fu
    return (c00 * (1.0 - fv) + c10 * fv) * (1.0 - fw) + (c01 * (1.0 - fv) + c11 * fv) * fw


@njit(cache=True, parallel=True)
def node_bricks(top, bricks, candidates):
    """Four-channel node values (A, Dx, Dy, Dz) of the field bricks ``candidates`` ((m, 3) brick
    indices into the padded occupancy ``top``) and whether each is uniform (0 / 1) or stored."""
    m = candidates.shape[0]
    n = BRICK + 1
    out = np.zeros((m, n, n, n, 4), dtype=np.float32)
    state = np.empty(m, dtype=np.int32)
    for q in prange(m):
        blk = np.empty((n + 2, n + 2, n + 2))  # occupancy of the nodes and a one-voxel rim
        for i in range(n + 2):
            for j in range(n + 2):
                for k in range(n + 2):
                    blk[i, j, k] = _occ(top, bricks, candidates[q, 0] * BRICK + i - 1,
                                        candidates[q, 1] * BRICK + j - 1,
                                        candidates[q, 2] * BRICK + k - 1)
        state[q] = _fill_nodes(blk, out[q])
    return out, state


@njit(cache=True, inline="always")
def _fill_nodes(blk, nodes):
    """Nodes (A, Dx, Dy, Dz) from an occupancy block with a one-voxel rim; returns the brick's
    state (UNIFORM_ZERO, UNIFORM_ONE or 0: stored)."""
    lo = 1.0
    hi = 0.0
    dmax = 0.0
    for i in range(1, blk.shape[0] - 1):
        for j in range(1, blk.shape[1] - 1):
            for k in range(1, blk.shape[2] - 1):
                a = blk[i, j, k]
                dx = blk[i + 1, j, k] + blk[i - 1, j, k] - 2.0 * a
                dy = blk[i, j + 1, k] + blk[i, j - 1, k] - 2.0 * a
                dz = blk[i, j, k + 1] + blk[i, j, k - 1] - 2.0 * a
                nodes[i - 1, j - 1, k - 1, 0] = a
                nodes[i - 1, j - 1, k - 1, 1] = dx
                nodes[i - 1, j - 1, k - 1, 2] = dy
                nodes[i - 1, j - 1, k - 1, 3] = dz
                lo = min(lo, a)
                hi = max(hi, a)
                dmax = max(dmax, abs(dx), abs(dy), abs(dz))
    if dmax == 0.0 and hi == 0.0:
        return UNIFORM_ZERO
    if dmax == 0.0 and lo == 1.0:
        return UNIFORM_ONE
    return 0


@njit(cache=True, inline="always")
def _occ(top, bricks, v0, v1, v2):
    """Occupancy of voxel (v0, v1, v2) of a sparse (top, bricks) grid; 0 outside."""
    if v0 < 0 or v1 < 0 or v2 < 0:
        return 0.0
    b0, b1, b2 = v0 // BRICK, v1 // BRICK, v2 // BRICK
    if b0 >= top.shape[0] or b1 >= top.shape[1] or b2 >= top.shape[2]:
        return 0.0
    b = top[b0, b1, b2]
    if b == UNIFORM_ZERO:
        return 0.0
    if b == UNIFORM_ONE:
        return 1.0
    return bricks[b, v0 - b0 * BRICK, v1 - b1 * BRICK, v2 - b2 * BRICK]
