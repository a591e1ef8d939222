"""The numba kernels against plain numpy references on small inputs."""

import numpy as np
import pytest

from tangle.meanfield import _kernels
from tangle.meanfield.grid import RadialGrid


def logistic_reference(rho, static, k, phi_s, dt):
    """Exact logistic map of the summed evolving density, written out per cell."""
    out = rho.copy()
    for j in range(rho.shape[1]):
        s0 = rho[:, j].sum()
        if s0 == 0:
            continue
        a = k * (1 - static[j] / phi_s)
        c = phi_s - static[j]  # carrying capacity of the evolving sum
        if a == 0:
            s = s0 / (1 + s0 * k * dt / phi_s)
        elif a > 0:
            s = c * s0 / (c * np.exp(-a * dt) + s0 * (1 - np.exp(-a * dt)))
        else:
            s = c * s0 * np.exp(a * dt) / (c + s0 * (np.exp(a * dt) - 1))
        out[:, j] *= s / s0
    return out


def diffusion_reference(rho, static, d0, phi_max, dt, grid):
    """Backward Euler with a dense matrix: (I - dt diag(D) L) x = rho for every field."""
    n = grid.n_cells
    w_lo, w_hi = grid.laplacian_weights
    lap = np.zeros((n, n))
    for j in range(n):
        if j > 0:
            lap[j, j - 1] += w_lo[j]
            lap[j, j] -= w_lo[j]
        if j < n - 1:
            lap[j, j + 1] += w_hi[j]
            lap[j, j] -= w_hi[j]
    d = np.clip(d0 * (1 - (rho.sum(axis=0) + static) / phi_max), 0, None)
    m = np.eye(n) - dt * d[:, None] * lap
    return np.linalg.solve(m, rho.T).T


def step_reference(rho, static, k, d0, phi_s, phi_max, dt, grid):
    half = logistic_reference(rho, static, k, phi_s, dt / 2)
    return logistic_reference(
        diffusion_reference(half, static, d0, phi_max, dt, grid), static, k, phi_s, dt / 2
    )


def random_state(rng, n_fields, n, phi_max=0.5):
    static = rng.uniform(0, 0.45, n) * (rng.random(n) < 0.5)
    static[rng.integers(n)] = 0.3  # a cell with a = 0 exactly
    rho = rng.uniform(0, 1, (n_fields, n)) * (rng.random((n_fields, n)) < 0.8)
    room = (phi_max - static) * rng.uniform(0.2, 1.0, n)
    rho *= room / np.maximum(rho.sum(axis=0), 1e-300)
    return rho, static


def fused_step(rho, static, k, d0, phi_s, phi_max, dt, grid):
    n = grid.n_cells
    num, den, gain = np.empty(n), np.empty(n), np.empty(n)
    _kernels.logistic_factors(static, k, phi_s, dt / 2, num, den, gain)
    w_lo, w_hi = grid.laplacian_weights
    out = rho.copy()
    ok = _kernels.strang_step(out, np.empty_like(rho), static, num, den, gain, d0, phi_max, dt,
                              w_lo, w_hi, np.empty(n))
    return ok, out


@pytest.mark.parametrize("n_fields", [1, 3])
def test_step_without_diffusion_is_the_exact_logistic_map(n_fields):
    """D0 = 0: the two logistic half steps compose to the exact map over dt."""
    rng = np.random.default_rng(1)
    grid = RadialGrid(1.0, 40)
    rho, static = random_state(rng, n_fields, 40)
    for dt in (1e-3, 0.3, 7.0, 1e3):
        ok, got = fused_step(rho, static, 2.0, 0.0, 0.3, 0.5, dt, grid)
        assert ok
        np.testing.assert_allclose(got, logistic_reference(rho, static, 2.0, 0.3, dt), rtol=1e-12,
                                   atol=1e-300)


@pytest.mark.parametrize("n_fields", [1, 2])
def test_step_without_growth_is_the_dense_backward_euler_solve(n_fields):
    rng = np.random.default_rng(2)
    grid = RadialGrid(1.5, 30)
    rho, static = random_state(rng, n_fields, 30)
    rho *= 0.5  # room below phi_max, so no step is rejected
    for dt in (1e-4, 0.05, 10.0):
        ok, got = fused_step(rho, static, 0.0, 0.7, 0.3, 0.5, dt, grid)
        assert ok
        np.testing.assert_allclose(got, diffusion_reference(rho, static, 0.7, 0.5, dt, grid),
                                   rtol=1e-10, atol=1e-14)
        assert got.min() >= 0


def test_step_that_would_break_phi_max_is_refused():
    grid = RadialGrid(1.0, 20)
    static = np.where(np.arange(20) == 10, 0.45, 0.0)
    rho = np.where(np.arange(20) < 10, 0.3, 0.0)[None, :]
    ok, _ = fused_step(rho, static, 1.0, 1.0, 0.3, 0.5, 5.0, grid)
    assert not ok
    ok, got = fused_step(rho, static, 1.0, 1.0, 0.3, 0.5, 1e-4, grid)
    assert ok and (got.sum(axis=0) + static).max() <= 0.5


def test_laplacian_weights_are_the_spherical_laplacian():
    """On r^2 the spherical Laplacian is 6 everywhere; the finite-volume weights reproduce it
    exactly in the interior and the no-flux/regularity rows conserve mass."""
    grid = RadialGrid(2.0, 50)
    w_lo, w_hi = grid.laplacian_weights
    f = grid.centres**2
    lap = np.zeros(50)
    lap[1:] += w_lo[1:] * (f[:-1] - f[1:])
    lap[:-1] += w_hi[:-1] * (f[1:] - f[:-1])
    # cell-centre r^2 differs from the cell average by O(h^2), so the FV Laplacian of centre values
    # is 6 up to a term that vanishes in the interior as h^2 / r^2
    np.testing.assert_allclose(lap[5:-1], 6.0, rtol=2e-3)
    # total mass sum_j V_j (Lap f)_j is zero: no flux through r = 0 or the outer radius
    assert abs(np.sum(grid.volumes * lap)) < 1e-9 * np.sum(grid.volumes * np.abs(lap))


def test_one_integrator_step_matches_reference():
    rng = np.random.default_rng(3)
    grid = RadialGrid(1.0, 25)
    rho, static = random_state(rng, 2, 25)
    # keep totals well below phi_max so the step is accepted
    rho *= 0.5
    w_lo, w_hi = grid.laplacian_weights
    got = rho.copy()
    out = _kernels.integrate(
        got,
        static,
        1.5,
        0.02,
        0.3,
        0.5,
        0.01,
        1e-9,
        0.01,
        w_lo,
        w_hi,
        np.empty(0),
        np.empty((0, 2, 25)),
        np.zeros(4),
        np.inf,
        False,
    )
    assert out[2] == 1 and out[3] == 0
    np.testing.assert_allclose(
        got, step_reference(rho, static, 1.5, 0.02, 0.3, 0.5, 0.01, grid), rtol=1e-10, atol=1e-15
    )


def test_integrate_many_equals_single_runs():
    grid = RadialGrid(2.0, 60)
    w_lo, w_hi = grid.laplacian_weights
    rho0 = np.zeros((3, 60))
    rho0[:, :3] = 0.02
    statics = np.zeros((3, 60))
    statics[1, 30:36] = 0.35
    statics[2, 30:36] = 0.45
    probes = np.array([[0, 40, 41, 0.25]] * 3, dtype=float)
    thresholds = np.full(3, 0.03)
    out = np.zeros((3, 6))
    _kernels.integrate_many(
        rho0, statics, 1.0, 0.02, 0.3, 0.5, 0.05, 1e-9, 80.0, w_lo, w_hi, probes, thresholds, out
    )
    for c in range(3):
        rho = rho0[c][None, :].copy()
        single = _kernels.integrate(
            rho,
            statics[c],
            1.0,
            0.02,
            0.3,
            0.5,
            0.05,
            1e-9,
            80.0,
            w_lo,
            w_hi,
            np.empty(0),
            np.empty((0, 1, 60)),
            probes[c],
            0.03,
            True,
        )
        assert out[c, 0] == single[0] and out[c, 2] == single[2]
        assert out[c, 0] > 0
    # denser barrier, later crossing
    assert out[0, 0] < out[1, 0] < out[2, 0]
