"""Unit directions: evenly spread on the sphere (Fibonacci lattice), or uniformly random."""

from __future__ import annotations

import numpy as np


def fibonacci_directions(n: int) -> np.ndarray:
    """``(n, 3)`` unit vectors on the golden-angle spiral; z runs evenly over (-1, 1)."""
    if int(n) != n or n < 1:
        raise ValueError(f"n must be a positive integer, got {n!r}")
    n = int(n)
    i = np.arange(n, dtype=np.float64)
    z = 1.0 - (2.0 * i + 1.0) / n
    r = np.sqrt(np.maximum(0.0, 1.0 - z * z))
    phi = i * np.pi * (3.0 - np.sqrt(5.0))
    return np.column_stack([r * np.cos(phi), r * np.sin(phi), z])


def uniform_unit(rng: np.random.Generator, dim: int = 3) -> np.ndarray:
    """A unit vector uniform on the sphere in ``dim`` dimensions (normalised Gaussian): a random
    direction for dim = 3, a uniform random rotation as a unit quaternion (w, x, y, z) for dim = 4."""
    while True:
        v = rng.normal(size=dim)
        n = float(np.linalg.norm(v))
        if n > 1e-12:
            return v / n
