import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numba import njit

from tangle.geometry import kernels_pose as kp
from tangle.geometry.directions import fibonacci_directions
from tangle.geometry.pose import Pose, random_axes, random_translations
from tangle.rng import generator


def _rodrigues(axis, angle_rad):
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + np.sin(angle_rad) * k + (1 - np.cos(angle_rad)) * k @ k


@njit
def _compose_many(dq, n):
    q = np.array([1.0, 0.0, 0.0, 0.0])
    for _ in range(n):
        q = kp.quat_normalize(kp.quat_multiply(dq, q))
    return q


def test_million_composed_rotations_stay_orthonormal():
    dq = kp.quat_from_axis_angle(np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8]),
                                 np.deg2rad(2.0))
    q = _compose_many(dq, 1_000_000)
    r = kp.quat_to_matrix(q)
    assert np.abs(r @ r.T - np.eye(3)).max() < 1e-12
    assert abs(np.linalg.det(r) - 1.0) < 1e-12
    # 1e6 * 2 deg = 5555.55.. turns: the residual angle is 200 deg (1e6*2 mod 360)
    expected = _rodrigues([0.3, -0.5, 0.8], np.deg2rad((2.0 * 1_000_000) % 360))
    assert np.abs(r - expected).max() < 1e-6


@settings(max_examples=40, deadline=None)
@given(
    st.lists(st.floats(-1, 1), min_size=3, max_size=3).filter(lambda v: np.linalg.norm(v) > 1e-3),
    st.floats(-360, 360),
    st.lists(st.floats(-10, 10), min_size=3, max_size=3),
)
def test_pose_matches_rodrigues_and_inverse(axis, angle, t):
    p = Pose.from_axis_angle(axis, angle, t)
    assert np.allclose(p.matrix, _rodrigues(axis, np.deg2rad(angle)), atol=1e-12)
    x = np.array([[1.0, 2.0, -3.0], [0.5, 0.0, 4.0]])
    assert np.allclose(p.inverse().apply(p.apply(x)), x, atol=1e-10)
    assert np.allclose(p.compose(p.inverse()).matrix, np.eye(3), atol=1e-12)


def test_compose_order_and_rotate_about_centre():
    a = Pose.from_axis_angle([0, 0, 1], 90)
    b = Pose.identity().translated([1, 0, 0])
    x = np.zeros(3)
    assert np.allclose(a.compose(b).apply(x), [0, 1, 0])  # b first, then a
    c = np.array([2.0, 3.0, -1.0])
    p = Pose.identity().translated([5, 0, 0]).rotated_about(c, [0.2, 1, 0.3], 37)
    # the rotation centre stays put
    assert np.allclose(p.apply(c - [5, 0, 0]), c)


def test_random_draws_follow_methods():
    rng = generator(1, "pose-test")
    t = random_translations(rng, 20000, 0.4)
    assert np.allclose(np.linalg.norm(t, axis=1), 0.4)
    # reference: same stream, uniform cube then normalised
    ref = generator(1, "pose-test").uniform(-0.5, 0.5, size=(20000, 3))
    assert np.allclose(t, 0.4 * ref / np.linalg.norm(ref, axis=1)[:, None])
    # symmetric: <u> = 0 and <u_x^2> = 1/3 within sampling error
    u = t / 0.4
    assert np.abs(u.mean(axis=0)).max() < 0.02
    assert np.abs((u**2).mean(axis=0) - 1 / 3).max() < 0.01
    a = random_axes(generator(2), 5)
    assert np.allclose(np.linalg.norm(a, axis=1), 1.0)
    with pytest.raises(ValueError, match="length"):
        random_translations(rng, 3, -1.0)


def test_fibonacci_directions_even():
    d = fibonacci_directions(1000)
    assert np.allclose(np.linalg.norm(d, axis=1), 1)
    assert np.abs(d.mean(axis=0)).max() < 2e-3
    # nearest-neighbour angles nearly uniform
    cos = d @ d.T
    np.fill_diagonal(cos, -1)
    nn = np.arccos(cos.max(axis=1))
    assert nn.std() / nn.mean() < 0.15
    with pytest.raises(ValueError, match="n must"):
        fibonacci_directions(0)


def test_pose_validation():
    with pytest.raises(ValueError, match="quaternion"):
        Pose(np.zeros(4))
    with pytest.raises(ValueError, match="translation"):
        Pose(translation=[1, 2])
