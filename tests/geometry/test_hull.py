import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial import Delaunay

from tangle.geometry import kernels_hull as kh
from tangle.geometry.hull import convex_hull, penetrates, penetration_depth


def test_cube_volume_and_depth():
    corners = np.array([[i, j, k] for i in (0, 2) for j in (0, 2) for k in (0, 2)], float)
    h = convex_hull(np.vstack([corners, [[1, 1, 1]]]))
    assert h.dimension == 3 and abs(h.volume - 8.0) < 1e-12
    assert abs(penetration_depth([[1, 1, 0.3]], h) - 0.3) < 1e-12
    assert abs(penetration_depth([[1, 1, 1]], h) - 1.0) < 1e-12
    assert penetration_depth([[3, 1, 1]], h) < 0


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 10_000), st.floats(1e-6, 1e3))
def test_contains_matches_delaunay_reference(seed, scale):
    rng = np.random.default_rng(seed)
    pts = rng.normal(size=(30, 3)) * scale
    h = convex_hull(pts)
    q = rng.normal(size=(200, 3)) * scale
    ref = Delaunay(pts).find_simplex(q) >= 0
    got = h.contains(q)
    # only points within rounding of a face may disagree
    near = np.abs(h.excess(q)) < 1e-9 * scale
    assert np.all((got == ref) | near)
    assert h.volume == pytest.approx(_del_volume(pts), rel=1e-9)


def _del_volume(pts):
    d = Delaunay(pts)
    t = pts[d.simplices]
    return np.abs(np.linalg.det(t[:, 1:] - t[:, :1])).sum() / 6


def test_kernel_matches_numpy_reference():
    rng = np.random.default_rng(3)
    h = convex_hull(rng.random((40, 3)))
    q = rng.random((100, 3)) * 1.4 - 0.2
    ref = (q @ h.normals.T + h.offsets).max(axis=1)
    assert np.allclose(kh.plane_excess(q, h.normals, h.offsets), ref, atol=1e-14)
    for depth in (0.0, 0.05, 0.2, 0.6):
        assert kh.any_deeper(q, h.normals, h.offsets, depth) == bool(np.any(ref <= -depth))


def test_coplanar_points():
    rng = np.random.default_rng(0)
    xy = rng.random((50, 2))
    a = np.array([1.0, 2.0, 0.5]) / np.linalg.norm([1.0, 2.0, 0.5])
    b = np.cross(a, [0, 0, 1.0])
    b /= np.linalg.norm(b)
    c = np.cross(a, b)
    pts = 3.0 + xy[:, :1] * b + xy[:, 1:] * c
    h = convex_hull(pts)
    assert h.dimension == 2 and h.volume == 0.0
    assert h.contains(pts, tol=1e-9).all()
    mid = pts.mean(axis=0)
    assert h.contains(mid, tol=1e-9)[0]
    assert not h.contains(mid + 1e-3 * a)[0]
    assert h.contains(mid + 1e-3 * a, tol=2e-3)[0]
    assert not penetrates(pts, h, tol=1e-6)  # a flat hull has no inside to penetrate


def test_collinear_single_and_tiny_points():
    h = convex_hull([[0, 0, 0], [1, 1, 1], [2, 2, 2], [0.5, 0.5, 0.5]])
    assert h.dimension == 1
    assert list(h.contains([[0.5, 0.5, 0.5], [3, 3, 3], [-1e-3, 0, 0]], tol=1e-9)) == [
        True, False, False]
    p = convex_hull([[1.0, 2.0, 3.0]] * 4)
    assert p.dimension == 0 and p.contains([1, 2, 3])[0] and not p.contains([1, 2, 3.1])[0]
    rng = np.random.default_rng(1)
    tiny = rng.random((20, 3)) * 1e-8 + 5.0
    t = convex_hull(tiny)
    assert t.dimension == 3 and t.volume == pytest.approx(_del_volume(tiny - 5.0), rel=1e-6)
    with pytest.raises(ValueError, match="points"):
        convex_hull(np.zeros((0, 3)))


def test_penetration_tolerance():
    rng = np.random.default_rng(2)
    h = convex_hull(rng.normal(size=(200, 3)))
    inside = np.array([[0.0, 0.0, 0.0]])
    d = penetration_depth(inside, h)
    assert penetrates(inside, h, tol=0.9 * d)
    assert not penetrates(inside, h, tol=1.1 * d)
    with pytest.raises(ValueError, match="tol"):
        penetrates(inside, h, tol=-1)
