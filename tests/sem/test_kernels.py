"""numba kernels of the synthetic stacks against closed forms and plain numpy references."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tangle.sem._kernels import (
    grid_neighbours,
    rasterise_nearest_two,
    scar_ring_mask,
    spheroid_distance,
    spheroid_overlaps,
)
from tangle.sem.cluster import unit_ball_probe


def _frame(u):
    t = np.array([0.0, -u[2], u[1]]) if abs(u[0]) < 0.9 else np.array([u[2], 0.0, -u[0]])
    v = t / np.linalg.norm(t)
    return v, np.cross(u, v)


def _true_distance(s, r, a, b, n=200_000):
    """Distance from (s, r) to the ellipse s^2/a^2 + r^2/b^2 = 1 by dense sampling (numpy)."""
    t = np.linspace(0.0, np.pi, n)
    d = np.hypot(a * np.cos(t) - s, b * np.sin(t) - r).min()
    inside = (s / a) ** 2 + (r / b) ** 2 < 1.0
    return -d if inside else d


def test_sphere_distance_is_exact():
    for s, r in [(0.3, 0.4), (2.0, 1.0), (0.0, 0.0), (5.0, 0.0)]:
        expected = np.hypot(s, r) - 1.5
        assert spheroid_distance(s, r, 1.5, 1.5) == pytest.approx(expected, abs=1e-12)


@given(st.floats(0.0, np.pi), st.floats(-0.3, 0.3), st.floats(1.0, 4.0))
@settings(max_examples=40, deadline=None)
def test_spheroid_distance_first_order_near_surface(t, offset, aspect):
    """Within 0.3 um of a prolate spheroid's surface the first-order distance is within 15 %
    (plus 0.01 um) of the true distance and has the right sign."""
    a, b = 2.0 * aspect, 2.0
    s0, r0 = a * np.cos(t), b * np.sin(t)
    n = np.array([np.cos(t) / a, np.sin(t) / b])
    n /= np.linalg.norm(n)
    s, r = s0 + offset * n[0], abs(r0 + offset * n[1])
    got = spheroid_distance(s, r, a, b)
    true = _true_distance(s, r, a, b)
    assert abs(got - true) <= 0.15 * abs(true) + 0.01
    if abs(true) > 0.01:
        assert np.sign(got) == np.sign(true)


def _reference_overlap(c1, u1, a1, b1, c2, u2, a2, b2, probe, shrink):
    """Plain numpy version of the symmetric probe test."""

    def pts(c, u, a, b):
        v, w = _frame(u)
        return c + shrink * (a * probe[:, :1] * u + b * probe[:, 1:2] * v + b * probe[:, 2:] * w)

    def inside(p, c, u, a, b):
        d = p - c
        s = d @ u
        r = np.linalg.norm(d - s[:, None] * u, axis=1)
        return (s / (a * shrink)) ** 2 + (r / (b * shrink)) ** 2 < 1.0

    return bool(
        inside(pts(c1, u1, a1, b1), c2, u2, a2, b2).any() or inside(pts(c2, u2, a2, b2), c1, u1, a1, b1).any()
    )


@given(st.integers(0, 10_000))
@settings(max_examples=40, deadline=None)
def test_overlap_kernel_matches_numpy(seed):
    rng = np.random.default_rng(seed)
    probe = unit_ball_probe()
    c1, c2 = rng.uniform(0, 6, 3), rng.uniform(0, 6, 3)
    u1, u2 = rng.normal(size=3), rng.normal(size=3)
    u1, u2 = u1 / np.linalg.norm(u1), u2 / np.linalg.norm(u2)
    a1, a2 = rng.uniform(1.5, 4, 2)
    b1, b2 = a1 / rng.uniform(1, 3), a2 / rng.uniform(1, 3)
    got = spheroid_overlaps(
        c1, u1, a1, b1, 1, c2[None], u2[None], np.array([a2]), np.array([b2]), np.array([0]), -1, probe, 0.97
    )
    assert got == _reference_overlap(c1, u1, a1, b1, c2, u2, a2, b2, probe, 0.97)


def test_overlap_of_spheres_and_mother_skip():
    probe = unit_ball_probe()
    c = np.zeros((1, 3))
    u = np.array([[1.0, 0.0, 0.0]])
    args = (u[0], 1.0, 1.0, 1, c, u, np.ones(1), np.ones(1), np.array([0]))
    assert spheroid_overlaps(np.array([1.5, 0, 0]), *args, -1, probe, 1.0)
    assert not spheroid_overlaps(np.array([2.1, 0, 0]), *args, -1, probe, 1.0)
    assert not spheroid_overlaps(np.array([1.5, 0, 0]), *args, 0, probe, 1.0)  # skip = the mother


@given(st.integers(0, 10_000), st.floats(0.5, 9.0), st.floats(1.0, 5.0))
@settings(max_examples=40, deadline=None)
def test_grid_neighbours_hold_every_cell_within_reach(seed, reach, cell_um):
    rng = np.random.default_rng(seed)
    box = np.array([20.0, 13.0, 7.0])
    centres = rng.uniform(0, 1, (300, 3)) * box
    dims = np.ceil(box / cell_um).astype(np.int64)
    head = np.full(int(np.prod(dims)), -1, dtype=np.int64)
    nxt = np.full(300, -1, dtype=np.int64)
    for i, c in enumerate(centres):
        g = np.minimum((c // cell_um).astype(np.int64), dims - 1)
        k = (g[0] * dims[1] + g[1]) * dims[2] + g[2]
        nxt[i], head[k] = head[k], i
    out = np.empty(300, dtype=np.int64)
    for q in rng.uniform(-2, 1, (20, 3)) * box:
        got = out[: grid_neighbours(q, reach, head, nxt, cell_um, dims, out)]
        assert len(set(got)) == len(got)  # each cell once
        near = np.flatnonzero(np.linalg.norm(centres - q, axis=1) < reach)
        assert set(near) <= set(got)


def test_rasterise_matches_numpy_reference():
    centres = np.array([[3.0, 3.0, 2.5], [3.0, 3.0, 5.8], [1.0, 5.0, 5.0]])
    axes = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])
    a = np.array([2.0, 1.5, 1.2])
    b = np.array([1.0, 1.0, 0.8])
    origin, voxel, shape = np.array([0.1, 0.2, 0.3]), np.array([0.3, 0.25, 0.35]), (20, 26, 24)
    band = 0.8
    lab1, d1, lab2, d2 = rasterise_nearest_two(centres, axes, a, b, origin, voxel, np.array(shape), band)
    grid = np.stack(
        np.meshgrid(*[origin[k] + voxel[k] * np.arange(shape[k]) for k in range(3)], indexing="ij"),
        -1,
    ).reshape(-1, 3)
    dist = np.empty((len(grid), 3))
    for i in range(3):
        d = grid - centres[i]
        s = d @ axes[i]
        r = np.linalg.norm(d - s[:, None] * axes[i], axis=1)
        dist[:, i] = [spheroid_distance(si, ri, a[i], b[i]) for si, ri in zip(s, r, strict=True)]
    dist[dist >= band] = np.inf
    order = np.argsort(dist, axis=1, kind="stable")
    best = np.take_along_axis(dist, order, 1)
    exp_lab1 = np.where(np.isfinite(best[:, 0]), order[:, 0] + 1, 0)
    exp_lab2 = np.where(np.isfinite(best[:, 1]), order[:, 1] + 1, 0)
    np.testing.assert_array_equal(lab1.ravel(), exp_lab1)
    np.testing.assert_array_equal(lab2.ravel(), exp_lab2)
    fin = np.isfinite(best[:, 0])
    np.testing.assert_allclose(d1.ravel()[fin], best[fin, 0], atol=1e-5)
    assert np.all(d1.ravel()[~fin] == np.float32(band))


def test_scar_ring_matches_numpy_reference():
    sites = np.array([[2.0, 2.0, 2.0]])
    normals = np.array([[0.0, 0.6, 0.8]])
    origin, voxel, shape = np.zeros(3), np.full(3, 0.2), (20, 20, 20)
    mask = scar_ring_mask(sites, normals, np.array([1.0]), 0.25, origin, voxel, np.array(shape))
    g = np.stack(np.meshgrid(*[voxel[k] * np.arange(20) for k in range(3)], indexing="ij"), -1)
    d = g - sites[0]
    s = d @ normals[0]
    r = np.linalg.norm(d - s[..., None] * normals[0], axis=-1)
    np.testing.assert_array_equal(mask, s**2 + (r - 1.0) ** 2 < 0.25**2)
    assert mask.sum() > 100
