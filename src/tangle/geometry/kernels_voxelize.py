"""numba kernels that voxelise solids into fractional occupancy along z lines.

Each voxel column (i, j) is sampled by ``s x s`` lines parallel to z. A solid crosses a line in
events (z, +1 on entry, -1 on exit); sweeping the sorted events gives the covered intervals exactly,
and each voxel gets the covered length inside it divided by its height, averaged over its lines.
Overlapping parts (a union of ellipsoids, a mesh made of several shells) are merged by the sweep:
a point is inside while the running event count is positive.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def _line_xy(i, j, a, b, origin, spacing, s):
    x = origin[0] + (i - 0.5 + (a + 0.5) / s) * spacing[0]
    y = origin[1] + (j - 0.5 + (b + 0.5) / s) * spacing[1]
    return x, y


@njit(cache=True)
def _ellipsoid_pass(centres, inv_forms, half_xy, origin, spacing, shape, s, counts, ez, es, fill):
    """Count (fill=False) or write (fill=True) entry/exit events of ellipsoids on every line."""
    ny = shape[1]
    for e in range(centres.shape[0]):
        c = centres[e]
        m = inv_forms[e]
        i0 = max(0, int(np.floor((c[0] - half_xy[e, 0] - origin[0]) / spacing[0] + 0.5)) - 1)
        i1 = min(shape[0] - 1, int(np.ceil((c[0] + half_xy[e, 0] - origin[0]) / spacing[0] + 0.5)))
        j0 = max(0, int(np.floor((c[1] - half_xy[e, 1] - origin[1]) / spacing[1] + 0.5)) - 1)
        j1 = min(shape[1] - 1, int(np.ceil((c[1] + half_xy[e, 1] - origin[1]) / spacing[1] + 0.5)))
        for i in range(i0, i1 + 1):
            for j in range(j0, j1 + 1):
                for a in range(s):
                    for b in range(s):
                        x, y = _line_xy(i, j, a, b, origin, spacing, s)
                        dx = x - c[0]
                        dy = y - c[1]
                        qa = m[2, 2]
                        qb = 2.0 * (m[0, 2] * dx + m[1, 2] * dy)
                        qc = m[0, 0] * dx * dx + 2.0 * m[0, 1] * dx * dy + m[1, 1] * dy * dy - 1.0
                        disc = qb * qb - 4.0 * qa * qc
                        if disc <= 0.0:
                            continue
                        line = ((i * ny + j) * s + a) * s + b
                        if fill:
                            r = np.sqrt(disc)
                            k = counts[line]
                            ez[k] = c[2] + (-qb - r) / (2.0 * qa)
                            es[k] = 1
                            ez[k + 1] = c[2] + (-qb + r) / (2.0 * qa)
                            es[k + 1] = -1
                        counts[line] += 2


@njit(cache=True)
def _edge_in(w, ex, ey):
    """Top-left tie rule so that a line through a shared edge is counted by exactly one triangle."""
    if w > 0.0:
        return True
    if w < 0.0:
        return False
    return ey > 0.0 or (ey == 0.0 and ex < 0.0)


@njit(cache=True)
def _mesh_pass(vertices, faces, origin, spacing, shape, s, counts, ez, es, fill):
    """Count or write the z-line crossings of every triangle (sign from its outward normal)."""
    ny = shape[1]
    for f in range(faces.shape[0]):
        p0 = vertices[faces[f, 0]]
        p1 = vertices[faces[f, 1]]
        p2 = vertices[faces[f, 2]]
        area2 = (p1[0] - p0[0]) * (p2[1] - p0[1]) - (p1[1] - p0[1]) * (p2[0] - p0[0])
        if area2 == 0.0:
            continue
        if area2 > 0.0:
            q0, q1, q2 = p0, p1, p2
            sign = -1
        else:
            q0, q1, q2 = p0, p2, p1
            sign = 1
        area = abs(area2)
        xmin = min(p0[0], p1[0], p2[0])
        xmax = max(p0[0], p1[0], p2[0])
        ymin = min(p0[1], p1[1], p2[1])
        ymax = max(p0[1], p1[1], p2[1])
        i0 = max(0, int(np.floor((xmin - origin[0]) / spacing[0] + 0.5)) - 1)
        i1 = min(shape[0] - 1, int(np.ceil((xmax - origin[0]) / spacing[0] + 0.5)))
        j0 = max(0, int(np.floor((ymin - origin[1]) / spacing[1] + 0.5)) - 1)
        j1 = min(shape[1] - 1, int(np.ceil((ymax - origin[1]) / spacing[1] + 0.5)))
        for i in range(i0, i1 + 1):
            for j in range(j0, j1 + 1):
                for a in range(s):
                    for b in range(s):
                        x, y = _line_xy(i, j, a, b, origin, spacing, s)
                        if x < xmin or x > xmax or y < ymin or y > ymax:
                            continue
                        e0x = q2[0] - q1[0]
                        e0y = q2[1] - q1[1]
                        w0 = e0x * (y - q1[1]) - e0y * (x - q1[0])
                        if not _edge_in(w0, e0x, e0y):
                            continue
                        e1x = q0[0] - q2[0]
                        e1y = q0[1] - q2[1]
                        w1 = e1x * (y - q2[1]) - e1y * (x - q2[0])
                        if not _edge_in(w1, e1x, e1y):
                            continue
                        e2x = q1[0] - q0[0]
                        e2y = q1[1] - q0[1]
                        w2 = e2x * (y - q0[1]) - e2y * (x - q0[0])
                        if not _edge_in(w2, e2x, e2y):
                            continue
                        line = ((i * ny + j) * s + a) * s + b
                        if fill:
                            k = counts[line]
                            ez[k] = (w0 * q0[2] + w1 * q1[2] + w2 * q2[2]) / area
                            es[k] = sign
                        counts[line] += 1


@njit(cache=True)
def _sweep(offsets, ez, es, origin_z, hz, nz, ny, s, occ):
    """Sort each line's events, sweep them and add covered lengths to the voxel column."""
    weight = 1.0 / (s * s * hz)
    nlines = offsets.shape[0] - 1
    for line in range(nlines):
        k0 = offsets[line]
        k1 = offsets[line + 1]
        if k1 - k0 < 2:
            continue
        order = np.argsort(ez[k0:k1], kind="mergesort")
        col = line // (s * s)
        i = col // ny
        j = col % ny
        depth = 0
        z_start = 0.0
        for r in range(k1 - k0):
            z = ez[k0 + order[r]]
            new_depth = depth + es[k0 + order[r]]
            if depth <= 0 and new_depth > 0:
                z_start = z
            elif depth > 0 and new_depth <= 0:
                _add_interval(occ, i, j, z_start, z, origin_z, hz, nz, weight)
            depth = new_depth


@njit(cache=True)
def _add_interval(occ, i, j, z0, z1, origin_z, hz, nz, weight):
    u0 = (z0 - origin_z) / hz + 0.5
    u1 = (z1 - origin_z) / hz + 0.5
    k0 = max(0, int(np.floor(u0)))
    k1 = min(nz - 1, int(np.floor(u1)))
    for k in range(k0, k1 + 1):
        lo = max(u0, k)
        hi = min(u1, k + 1.0)
        if hi > lo:
            occ[i, j, k] += (hi - lo) * hz * weight


def _rasterise(pass_fn, args, origin, spacing, shape, s):
    nlines = shape[0] * shape[1] * s * s
    counts = np.zeros(nlines, dtype=np.int64)
    dummy_z = np.empty(0)
    dummy_s = np.empty(0, dtype=np.int64)
    pass_fn(*args, origin, spacing, shape, s, counts, dummy_z, dummy_s, False)
    offsets = np.zeros(nlines + 1, dtype=np.int64)
    np.cumsum(counts, out=offsets[1:])
    ez = np.empty(offsets[-1])
    es = np.empty(offsets[-1], dtype=np.int64)
    cursor = offsets[:-1].copy()
    pass_fn(*args, origin, spacing, shape, s, cursor, ez, es, True)
    occ = np.zeros(shape)
    _sweep(offsets, ez, es, origin[2], spacing[2], shape[2], shape[1], s, occ)
    np.clip(occ, 0.0, 1.0, out=occ)
    return occ


def ellipsoid_occupancy(centres, inv_forms, half_xy, origin, spacing, shape, s):
    """Fractional occupancy of a union of ellipsoids {x: (x-c)^T M (x-c) <= 1}."""
    return _rasterise(_ellipsoid_pass, (centres, inv_forms, half_xy), origin, spacing, shape, s)


def mesh_occupancy(vertices, faces, origin, spacing, shape, s):
    """Fractional occupancy of the solid bounded by a closed, outward-oriented triangle mesh."""
    return _rasterise(_mesh_pass, (vertices, faces), origin, spacing, shape, s)
