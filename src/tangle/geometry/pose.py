"""Rigid poses (rotation + translation) that compose without drift, and the paper's random moves.

A :class:`Pose` maps body coordinates to world coordinates, ``x_world = R @ x_body + t``. The
rotation is stored as a unit quaternion that is renormalised after every composition, so a million
composed 2-degree rotations stay orthonormal to 1e-12.

Random moves follow the paper's Methods: a translation is a vector drawn uniformly from the cube
``[-0.5, 0.5]^3`` and normalised to the step length; a rotation axis is drawn the same way and
normalised to 1 (the draw is repeated in the measure-zero event of a vector shorter than 1e-12).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from tangle.geometry import kernels_pose as _k


def _as_vector(value, name: str, size: int) -> np.ndarray:
    arr = np.asarray(value, dtype=np.float64)
    if arr.shape != (size,) or not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be {size} finite numbers, got {value!r}")
    return arr


@dataclass(frozen=True, eq=False)  # holds arrays: identity comparison
class Pose:
    """Rotation (unit quaternion (w, x, y, z)) and ``translation`` (length units)."""

    quaternion: np.ndarray = field(default_factory=lambda: np.array([1.0, 0.0, 0.0, 0.0]))
    translation: np.ndarray = field(default_factory=lambda: np.zeros(3))

    def __post_init__(self) -> None:
        q = _as_vector(self.quaternion, "quaternion", 4)
        norm = float(np.linalg.norm(q))
        if norm < 1e-12:
            raise ValueError(f"quaternion must be non-zero, got {self.quaternion!r}")
        q = _k.quat_normalize(q)
        t = _as_vector(self.translation, "translation", 3).copy()
        q.flags.writeable = False
        t.flags.writeable = False
        object.__setattr__(self, "quaternion", q)
        object.__setattr__(self, "translation", t)

    @classmethod
    def identity(cls) -> Pose:
        """The pose that leaves every point where it is."""
        return cls()

    @classmethod
    def from_axis_angle(cls, axis, angle_deg: float, translation=(0.0, 0.0, 0.0)) -> Pose:
        """Rotation by ``angle_deg`` degrees about ``axis`` (normalised), then ``translation``."""
        a = _as_vector(axis, "axis", 3)
        n = float(np.linalg.norm(a))
        if n < 1e-12:
            raise ValueError(f"axis must be non-zero, got {axis!r}")
        q = _k.quat_from_axis_angle(a / n, np.deg2rad(float(angle_deg)))
        return cls(q, translation)

    @property
    def matrix(self) -> np.ndarray:
        """The 3x3 rotation matrix R."""
        return _k.quat_to_matrix(self.quaternion)

    def apply(self, points) -> np.ndarray:
        """World coordinates of body-frame ``points`` (shape (n, 3) or (3,))."""
        p = np.asarray(points, dtype=np.float64)
        if p.ndim == 1:
            return self.matrix @ p + self.translation
        if p.ndim != 2 or p.shape[1] != 3:
            raise ValueError(f"points must have shape (n, 3), got {p.shape}")
        return _k.transform_points(np.ascontiguousarray(p), self.matrix, self.translation)

    def compose(self, other: Pose) -> Pose:
        """The pose ``self ∘ other``: apply ``other`` first, then ``self``."""
        q = _k.quat_multiply(self.quaternion, other.quaternion)
        t = self.matrix @ other.translation + self.translation
        return Pose(q, t)

    def inverse(self) -> Pose:
        """The pose that undoes this one."""
        qi = self.quaternion * np.array([1.0, -1.0, -1.0, -1.0])
        return Pose(qi, -(_k.quat_to_matrix(qi) @ self.translation))

    def translated(self, delta) -> Pose:
        """This pose followed by a world-frame translation ``delta``."""
        return Pose(self.quaternion, self.translation + _as_vector(delta, "delta", 3))

    def rotated_about(self, centre, axis, angle_deg: float) -> Pose:
        """This pose, then a rotation by ``angle_deg`` about ``axis`` through world ``centre``."""
        dq = Pose.from_axis_angle(axis, angle_deg).quaternion
        q, t = _k.rotate_about(
            self.quaternion, self.translation, _as_vector(centre, "centre", 3), dq
        )
        return Pose(q, t)


def _cube_normalised(rng: np.random.Generator, n: int) -> np.ndarray:
    """``n`` unit vectors, each uniform in [-0.5, 0.5]^3 then normalised (the paper's Methods)."""
    out = rng.uniform(-0.5, 0.5, size=(n, 3))
    norms = np.linalg.norm(out, axis=1)
    bad = norms < 1e-12
    while np.any(bad):
        out[bad] = rng.uniform(-0.5, 0.5, size=(int(bad.sum()), 3))
        norms = np.linalg.norm(out, axis=1)
        bad = norms < 1e-12
    return out / norms[:, None]


def random_translations(rng: np.random.Generator, n: int, length: float) -> np.ndarray:
    """``(n, 3)`` translations of length ``length`` (length units), directions as in the Methods."""
    if not isinstance(rng, np.random.Generator):
        raise TypeError(f"rng must be a numpy.random.Generator, got {type(rng).__name__}")
    if int(n) != n or n < 0:
        raise ValueError(f"n must be a non-negative integer, got {n!r}")
    if not np.isfinite(length) or length < 0:
        raise ValueError(f"length must be finite and >= 0, got {length!r}")
    return _cube_normalised(rng, int(n)) * float(length)


def random_axes(rng: np.random.Generator, n: int) -> np.ndarray:
    """``(n, 3)`` unit rotation axes drawn as in the Methods (uniform cube, normalised to 1)."""
    return random_translations(rng, n, 1.0)
