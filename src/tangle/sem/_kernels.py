"""numba kernels for synthetic stacks: ellipsoid overlap tests and rasterisation.

Cells are prolate spheroids given by flat arrays: centres ``c`` (n, 3) in um, unit long axes ``u``
(n, 3), half-lengths ``a`` and half-widths ``b`` (n,) in um. Every point and vector is in array
order (z, y, x); a voxel grid is its origin (um, centre of voxel 0) and voxel size (um).
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def _local(px, py, pz, cx, cy, cz, ux, uy, uz):
    """Axial and radial coordinate of point p in the frame of a spheroid (centre c, axis u)."""
    dx = px - cx
    dy = py - cy
    dz = pz - cz
    s = dx * ux + dy * uy + dz * uz
    rx = dx - s * ux
    ry = dy - s * uy
    rz = dz - s * uz
    return s, np.sqrt(rx * rx + ry * ry + rz * rz)


@njit(cache=True)
def spheroid_distance(s, r, a, b):
    """First-order signed distance (um) of a point at axial s, radial r from a spheroid (a, b).

    ``(q - 1) / |grad q|`` with ``q`` the normalised radius; exact on the surface, negative inside.
    """
    q = np.sqrt((s / a) ** 2 + (r / b) ** 2)
    if q < 1e-12:
        return -b
    g = np.sqrt((s / (a * a)) ** 2 + (r / (b * b)) ** 2) / q
    return (q - 1.0) / g


@njit(cache=True)
def grid_neighbours(c, reach, head, nxt, cell_um, dims, out):
    """Write to ``out`` the cells filed in the grid cells within ``reach`` um of point c (every
    cell whose centre is that close, and some farther) and return their count. The grid has
    ``dims`` cells of ``cell_um`` um from the origin; ``head[g]`` is the last cell filed in grid
    cell g (-1 for none) and ``nxt[i]`` the one filed there before cell i."""
    lo = np.empty(3, dtype=np.int64)
    hi = np.empty(3, dtype=np.int64)
    for k in range(3):
        lo[k] = min(max(int(np.floor((c[k] - reach) / cell_um)), 0), dims[k] - 1)
        hi[k] = min(max(int(np.floor((c[k] + reach) / cell_um)), 0), dims[k] - 1)
    count = 0
    for gz in range(lo[0], hi[0] + 1):
        for gy in range(lo[1], hi[1] + 1):
            for gx in range(lo[2], hi[2] + 1):
                j = head[(gz * dims[1] + gy) * dims[2] + gx]
                while j >= 0:
                    out[count] = j
                    count += 1
                    j = nxt[j]
    return count


@njit(cache=True)
def spheroid_overlaps(
    c, u, a, b, i, centres, axes, half_lengths, half_widths, candidates, skip, probe, shrink
):
    """True if spheroid i (c, u, a, b), shrunk by ``shrink``, overlaps any of the ``candidates``
    (cell indices).

    ``probe`` holds points of the unit ball (k, 3: axial, two radial) scaled onto both shapes; cell
    ``skip`` (the mother, fused at the neck by design) is ignored. Symmetric: the probes of each
    shape are tested inside the other.
    """
    # an orthonormal frame (u, v, w) for the new cell
    ux, uy, uz = u[0], u[1], u[2]
    if abs(ux) < 0.9:
        vx, vy, vz = 0.0, -uz, uy
    else:
        vx, vy, vz = uz, 0.0, -ux
    nv = np.sqrt(vx * vx + vy * vy + vz * vz)
    vx, vy, vz = vx / nv, vy / nv, vz / nv
    wx = uy * vz - uz * vy
    wy = uz * vx - ux * vz
    wz = ux * vy - uy * vx
    for jj in range(candidates.shape[0]):
        j = candidates[jj]
        if j == skip or j == i:
            continue
        dx = centres[j, 0] - c[0]
        dy = centres[j, 1] - c[1]
        dz = centres[j, 2] - c[2]
        reach = a + half_lengths[j]
        if dx * dx + dy * dy + dz * dz >= reach * reach:
            continue
        aj = half_lengths[j] * shrink
        bj = half_widths[j] * shrink
        for k in range(probe.shape[0]):
            # probe of the new cell inside cell j
            px = c[0] + shrink * (a * probe[k, 0] * ux + b * probe[k, 1] * vx + b * probe[k, 2] * wx)
            py = c[1] + shrink * (a * probe[k, 0] * uy + b * probe[k, 1] * vy + b * probe[k, 2] * wy)
            pz = c[2] + shrink * (a * probe[k, 0] * uz + b * probe[k, 1] * vz + b * probe[k, 2] * wz)
            s, r = _local(
                px,
                py,
                pz,
                centres[j, 0],
                centres[j, 1],
                centres[j, 2],
                axes[j, 0],
                axes[j, 1],
                axes[j, 2],
            )
            if (s / aj) ** 2 + (r / bj) ** 2 < 1.0:
                return True
        # probes of cell j inside the new cell
        jx, jy, jz = axes[j, 0], axes[j, 1], axes[j, 2]
        if abs(jx) < 0.9:
            qx, qy, qz = 0.0, -jz, jy
        else:
            qx, qy, qz = jz, 0.0, -jx
        nq = np.sqrt(qx * qx + qy * qy + qz * qz)
        qx, qy, qz = qx / nq, qy / nq, qz / nq
        tx = jy * qz - jz * qy
        ty = jz * qx - jx * qz
        tz = jx * qy - jy * qx
        for k in range(probe.shape[0]):
            px = centres[j, 0] + aj * probe[k, 0] * jx + bj * (probe[k, 1] * qx + probe[k, 2] * tx)
            py = centres[j, 1] + aj * probe[k, 0] * jy + bj * (probe[k, 1] * qy + probe[k, 2] * ty)
            pz = centres[j, 2] + aj * probe[k, 0] * jz + bj * (probe[k, 1] * qz + probe[k, 2] * tz)
            s, r = _local(px, py, pz, c[0], c[1], c[2], ux, uy, uz)
            if (s / (a * shrink)) ** 2 + (r / (b * shrink)) ** 2 < 1.0:
                return True
    return False


@njit(cache=True)
def rasterise_nearest_two(centres, axes, half_lengths, half_widths, origin, voxel, shape, band):
    """Nearest and second-nearest cell of every voxel by signed distance (um).

    Returns ``(lab1, d1, lab2, d2)``: labels are cell index + 1 (0 = none within ``band`` um outside
    any cell), distances float32 (``band`` where no cell is that close). Only voxels inside each
    cell's bounding box grown by ``band`` are visited.
    """
    nz, ny, nx = shape[0], shape[1], shape[2]
    lab1 = np.zeros((nz, ny, nx), dtype=np.int32)
    lab2 = np.zeros((nz, ny, nx), dtype=np.int32)
    d1 = np.full((nz, ny, nx), band, dtype=np.float32)
    d2 = np.full((nz, ny, nx), band, dtype=np.float32)
    for i in range(centres.shape[0]):
        a = half_lengths[i]
        b = half_widths[i]
        cz, cy, cx = centres[i, 0], centres[i, 1], centres[i, 2]
        uz, uy, ux = axes[i, 0], axes[i, 1], axes[i, 2]
        # axis-aligned half extents of the spheroid (z, y, x)
        ez = np.sqrt((a * uz) ** 2 + b * b * (1.0 - uz * uz)) + band
        ey = np.sqrt((a * uy) ** 2 + b * b * (1.0 - uy * uy)) + band
        ex = np.sqrt((a * ux) ** 2 + b * b * (1.0 - ux * ux)) + band
        z0 = max(0, int(np.floor((cz - ez - origin[0]) / voxel[0])))
        z1 = min(nz, int(np.ceil((cz + ez - origin[0]) / voxel[0])) + 1)
        y0 = max(0, int(np.floor((cy - ey - origin[1]) / voxel[1])))
        y1 = min(ny, int(np.ceil((cy + ey - origin[1]) / voxel[1])) + 1)
        x0 = max(0, int(np.floor((cx - ex - origin[2]) / voxel[2])))
        x1 = min(nx, int(np.ceil((cx + ex - origin[2]) / voxel[2])) + 1)
        for z in range(z0, z1):
            pz = origin[0] + z * voxel[0]
            for y in range(y0, y1):
                py = origin[1] + y * voxel[1]
                for x in range(x0, x1):
                    px = origin[2] + x * voxel[2]
                    s, r = _local(px, py, pz, cx, cy, cz, ux, uy, uz)
                    d = spheroid_distance(s, r, a, b)
                    if d >= band:
                        continue
                    if d < d1[z, y, x]:
                        d2[z, y, x] = d1[z, y, x]
                        lab2[z, y, x] = lab1[z, y, x]
                        d1[z, y, x] = d
                        lab1[z, y, x] = i + 1
                    elif d < d2[z, y, x]:
                        d2[z, y, x] = d
                        lab2[z, y, x] = i + 1
    return lab1, d1, lab2, d2


@njit(cache=True)
def scar_ring_mask(sites, normals, ring_radii, tube_um, origin, voxel, shape):
    """Voxels within ``tube_um`` of any bud-scar ring (circle of radius ``ring_radii[k]`` about
    ``sites[k]`` in the plane normal to ``normals[k]``)."""
    nz, ny, nx = shape[0], shape[1], shape[2]
    mask = np.zeros((nz, ny, nx), dtype=np.bool_)
    for k in range(sites.shape[0]):
        rr = ring_radii[k] + tube_um
        sz, sy, sx = sites[k, 0], sites[k, 1], sites[k, 2]
        nzv, nyv, nxv = normals[k, 0], normals[k, 1], normals[k, 2]
        z0 = max(0, int(np.floor((sz - rr - origin[0]) / voxel[0])))
        z1 = min(nz, int(np.ceil((sz + rr - origin[0]) / voxel[0])) + 1)
        y0 = max(0, int(np.floor((sy - rr - origin[1]) / voxel[1])))
        y1 = min(ny, int(np.ceil((sy + rr - origin[1]) / voxel[1])) + 1)
        x0 = max(0, int(np.floor((sx - rr - origin[2]) / voxel[2])))
        x1 = min(nx, int(np.ceil((sx + rr - origin[2]) / voxel[2])) + 1)
        for z in range(z0, z1):
            pz = origin[0] + z * voxel[0]
            for y in range(y0, y1):
                py = origin[1] + y * voxel[1]
                for x in range(x0, x1):
                    px = origin[2] + x * voxel[2]
                    s, r = _local(px, py, pz, sx, sy, sz, nxv, nyv, nzv)
                    if s * s + (r - ring_radii[k]) ** 2 < tube_um * tube_um:
                        mask[z, y, x] = True
    return mask
