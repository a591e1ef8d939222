"""numba kernels for unit quaternions (w, x, y, z) and rigid transforms of flat point arrays."""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def quat_multiply(a, b):
    """Hamilton product a*b of two quaternions (w, x, y, z); applying a*b rotates by b, then a."""
    out = np.empty(4)
    out[0] = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3]
    out[1] = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2]
    out[2] = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1]
    out[3] = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]
    return out


@njit(cache=True)
def quat_normalize(q):
    """q / |q|, with the sign fixed so that w >= 0 (q and -q are the same rotation)."""
    n = np.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    s = 1.0 / n if q[0] >= 0.0 else -1.0 / n
    out = np.empty(4)
    for i in range(4):
        out[i] = q[i] * s
    return out


@njit(cache=True)
def quat_from_axis_angle(axis, angle_rad):
    """Unit quaternion of a rotation by ``angle_rad`` about the unit vector ``axis``."""
    h = 0.5 * angle_rad
    s = np.sin(h)
    out = np.empty(4)
    out[0] = np.cos(h)
    out[1] = axis[0] * s
    out[2] = axis[1] * s
    out[3] = axis[2] * s
    return out


@njit(cache=True)
def quat_to_matrix(q):
    """3x3 rotation matrix of the unit quaternion q."""
    w, x, y, z = q[0], q[1], q[2], q[3]
    m = np.empty((3, 3))
    m[0, 0] = 1.0 - 2.0 * (y * y + z * z)
    m[0, 1] = 2.0 * (x * y - w * z)
    m[0, 2] = 2.0 * (x * z + w * y)
    m[1, 0] = 2.0 * (x * y + w * z)
    m[1, 1] = 1.0 - 2.0 * (x * x + z * z)
    m[1, 2] = 2.0 * (y * z - w * x)
    m[2, 0] = 2.0 * (x * z - w * y)
    m[2, 1] = 2.0 * (y * z + w * x)
    m[2, 2] = 1.0 - 2.0 * (x * x + y * y)
    return m


@njit(cache=True)
def rotate_about(q, t, centre, dq):
    """Pose (q, t) followed by the rotation dq about the world point ``centre``: (dq*q, t')."""
    r = quat_to_matrix(dq)
    t_new = np.empty(3)
    for i in range(3):
        acc = centre[i]
        for j in range(3):
            acc += r[i, j] * (t[j] - centre[j])
        t_new[i] = acc
    return quat_normalize(quat_multiply(dq, q)), t_new


@njit(cache=True)
def transform_points(points, rot, t):
    """rot @ p + t for every row p of the (n, 3) array ``points``."""
    n = points.shape[0]
    out = np.empty((n, 3))
    for k in range(n):
        for i in range(3):
            out[k, i] = (
                rot[i, 0] * points[k, 0] + rot[i, 1] * points[k, 1] + rot[i, 2] * points[k, 2]
                + t[i]
            )
    return out
