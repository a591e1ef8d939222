"""Issue 10 refactor: the kernels split into named steps with argument bundles give the states of
the pre-refactor kernels (digests and step counts recorded from the old ``_kernels.integrate`` on
these fixed inputs). Step counts and crossing times are compared bit for bit; states whose last
bits depend on the CPU (numpy's vectorised exp and log differ between AVX2 and AVX-512 machines by
an ulp) through moments to 1e-12. Crossing times changed deliberately (interpolation
in log density instead of density within the crossing step): new reference numbers, and the old
ones within O(dt^2) of them."""

import hashlib
import warnings

import numpy as np

from tangle.meanfield import (
    DiscretisationParams,
    ModelParams,
    ProbeParams,
    TunnelParams,
    integrate,
    step_barrier,
    traversal_table,
)


def digest(a):
    return hashlib.sha256(np.ascontiguousarray(a, dtype=np.float64).tobytes()).hexdigest()


def moments(a):
    """Sum, weighted sum and sum of squares over the last axis of 120 cells."""
    return [a.sum(), (a * np.linspace(1.0, 2.0, a.shape[-1])).sum(), (a**2).sum()]


def test_integrate_matches_the_old_kernel():
    disc = DiscretisationParams(radius=2.0, n_cells=120, dt_time_units=0.05)
    r = disc.grid.centres
    rho0 = np.vstack([np.where(r < 0.1, 0.02, 0.0), np.where(r < 0.2, 0.01, 0.0)])
    static = step_barrier(disc, TunnelParams(), 0.42, 0.3)
    sol = integrate(ModelParams(growth_rate=1.3, diffusivity=0.02), disc, rho0, 30.0,
                    static=static, snapshot_times=[0.0, 0.7, 5.0, 12.5, 30.0],
                    probe=ProbeParams(1, 1.25, 0.02))
    # recorded on an AVX2 machine; on the AVX-512 machine of the refactor the digests were
    # fa1b0061... (rho) and 4738e40a... (snapshots)
    np.testing.assert_allclose(moments(sol.rho), [27.91231700693218, 41.967013473219815, 5.212727307226939],
                               rtol=1e-12)
    np.testing.assert_allclose(moments(sol.snapshots),
                               [46.889358249215526, 65.09039280199131, 7.950591765580684], rtol=1e-12)
    assert (sol.n_steps, sol.n_rejected, sol.time_reached) == (601, 0, 30.0)
    assert sol.crossing_time == float.fromhex("0x1.9eb9524facfe7p+3")
    assert abs(sol.crossing_time - float.fromhex("0x1.9eb7c68f86bb2p+3")) < 0.05**2


def test_rejected_steps_are_bit_identical_to_the_old_kernel():
    disc = DiscretisationParams(radius=1.0, n_cells=20, dt_time_units=5.0, dt_min_time_units=1e-12)
    r = disc.grid.centres
    static = np.where((r > 0.5) & (r < 0.6), 0.45, 0.0)
    sol = integrate(ModelParams(growth_rate=1.0, diffusivity=1.0), disc,
                    np.where(r < 0.5, 0.3, 0.0)[None], 20.0, static=static)
    assert digest(sol.rho) == "16e64141ea694dd15a4a72dde4c08600c1f0dee27379bd13176e5baec7ebf9db"
    assert (sol.n_steps, sol.n_rejected) == (106, 9)


def test_traversal_table_matches_the_old_one():
    old = ["0x1.7e8fb78a3cf9fp+3", "0x1.8c9bca4d78b9ep+3", "0x1.d84825816058ap+3",
           "0x1.3a7031dac7998p+4", "0x1.2afb51a17daccp+4", "0x1.b2acbce7c3112p+4"]
    new = ["0x1.7e90609c6aa9fp+3", "0x1.8c9c93d85aab1p+3", "0x1.d848436347557p+3",
           "0x1.3a70a33b0b469p+4", "0x1.2afb91460e8cdp+4", "0x1.b2ad161d4d40ap+4"]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        t = traversal_table(ModelParams(), DiscretisationParams(2.0, 400, 0.04),
                            TunnelParams(t_max_time_units=80.0), [0.0, 0.35, 0.45], [0.1, 0.3])
    assert t["n_steps"].tolist() == [299, 310, 369, 492, 468, 680]
    np.testing.assert_allclose(t["traversal_time_units"], [float.fromhex(x) for x in new], rtol=1e-13)
    np.testing.assert_allclose(t["traversal_time_units"], [float.fromhex(x) for x in old],
                               atol=0.04**2)
