"""Time integration of equation 1 on a :class:`~tangle.meanfield.grid.RadialGrid`.

The scheme (see :mod:`tangle.meanfield._kernels`): finite volumes in r, Strang splitting of an exact
logistic step and an L-stable backward-Euler step of the paper's D(r) Lap rho form with D lagged,
tridiagonal solve, and step halving whenever a step would lift the total density above phi_max.
Densities stay >= 0 by construction (M-matrix solve, exact logistic map).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tangle.meanfield import _kernels
from tangle.meanfield.grid import RadialGrid
from tangle.meanfield.model import Model


@dataclass(frozen=True)
class Discretisation:
    """Grid and time step: ``n_cells`` cells on [0, ``radius``] (length units), nominal step
    ``dt_time_units``; a step is halved on rejection down to ``dt_min_time_units``."""

    radius: float = 2.5
    n_cells: int = 2000
    dt_time_units: float = 0.01
    dt_min_time_units: float = 1e-9

    def __post_init__(self):
        RadialGrid(self.radius, self.n_cells)
        for name in ("dt_time_units", "dt_min_time_units"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
        if self.dt_min_time_units > self.dt_time_units:
            raise ValueError(
                f"dt_min_time_units={self.dt_min_time_units!r} exceeds "
                f"dt_time_units={self.dt_time_units!r}"
            )

    @property
    def grid(self) -> RadialGrid:
        return RadialGrid(self.radius, self.n_cells)


@dataclass(frozen=True)
class Probe:
    """Watch field ``field`` at radius ``r`` (length units) for the first time it reaches
    ``threshold`` (density); ``stop`` ends the run there."""

    field: int
    r: float
    threshold: float
    stop: bool = False


@dataclass(frozen=True)
class Solution:
    """Result of :func:`integrate`: final densities (n_fields, n_cells), snapshots at
    ``snapshot_times`` (n_snaps, n_fields, n_cells), probe crossing time (inf if never), time
    reached, accepted and rejected steps."""

    rho: np.ndarray
    snapshot_times: np.ndarray
    snapshots: np.ndarray
    crossing_time: float
    time_reached: float
    n_steps: int
    n_rejected: int


class BoundError(RuntimeError):
    """The phi_max bound could not be kept even with the smallest allowed time step."""


def check_state(model: Model, rho: np.ndarray, static: np.ndarray, n_cells: int) -> None:
    """Raise ValueError unless densities are finite, >= 0 and sum to at most phi_max everywhere."""
    if rho.ndim != 2 or rho.shape[1] != n_cells:
        raise ValueError(f"rho0 must have shape (n_fields, {n_cells}), got {rho.shape}")
    if static.shape != (n_cells,):
        raise ValueError(f"static must have shape ({n_cells},), got {static.shape}")
    for name, a in (("rho0", rho), ("static", static)):
        if not np.all(np.isfinite(a)):
            raise ValueError(f"{name} contains non-finite values")
        if np.any(a < 0):
            raise ValueError(f"{name} has negative densities (min {a.min():.3g}); allowed: >= 0")
    total = rho.sum(axis=0) + static
    if total.max() > model.phi_max * (1 + _kernels.BOUND_RTOL):
        j = int(total.argmax())
        raise ValueError(
            f"total density {total[j]!r} in cell {j} exceeds phi_max={model.phi_max}; "
            "allowed: sum of all densities <= phi_max"
        )


def integrate(
    model: Model,
    disc: Discretisation,
    rho0,
    t_end_time_units: float,
    static=None,
    snapshot_times=(),
    probe: Probe | None = None,
) -> Solution:
    """Integrate equation 1 from the cell averages ``rho0`` (n_fields, n_cells) for
    ``t_end_time_units``, with immobile densities ``static`` (n_cells, default none)."""
    grid = disc.grid
    rho = np.array(rho0, dtype=np.float64, ndmin=2, copy=True, order="C")
    static = (
        np.zeros(grid.n_cells) if static is None else np.ascontiguousarray(static, dtype=np.float64)
    )
    check_state(model, rho, static, grid.n_cells)
    if not (math.isfinite(t_end_time_units) and t_end_time_units >= 0):
        raise ValueError(f"t_end_time_units must be finite and >= 0, got {t_end_time_units!r}")
    snap_t = np.asarray(snapshot_times, dtype=np.float64).ravel()
    if snap_t.size and (
        np.any(np.diff(snap_t) < 0) or snap_t[0] < 0 or snap_t[-1] > t_end_time_units
    ):
        raise ValueError(f"snapshot_times must be sorted within [0, {t_end_time_units}]")
    if probe is None:
        probe_arr, threshold, stop = np.array([0.0, 0.0, 0.0, 0.0]), math.inf, False
    else:
        if not 0 <= probe.field < rho.shape[0]:
            raise ValueError(f"probe.field must be in [0, {rho.shape[0] - 1}], got {probe.field!r}")
        a, b, w = grid.probe(probe.r)
        probe_arr = np.array([probe.field, a, b, w], dtype=np.float64)
        threshold, stop = float(probe.threshold), bool(probe.stop)
    snaps = np.zeros((snap_t.size, rho.shape[0], grid.n_cells))
    w_lo, w_hi = grid.laplacian_weights
    t_cross, t_reached, n_steps, n_rejected, status = _kernels.integrate(
        rho,
        static,
        float(model.growth_rate),
        float(model.diffusivity),
        float(model.phi_s),
        float(model.phi_max),
        float(disc.dt_time_units),
        float(disc.dt_min_time_units),
        float(t_end_time_units),
        w_lo,
        w_hi,
        snap_t,
        snaps,
        probe_arr,
        threshold,
        stop,
    )
    if status == _kernels.STATUS_STEP_UNDERFLOW:
        raise BoundError(
            f"the phi_max bound needs a step below dt_min_time_units="
            f"{disc.dt_min_time_units} at t={t_reached:.6g}"
        )
    return Solution(
        rho=rho,
        snapshot_times=snap_t,
        snapshots=snaps,
        crossing_time=math.inf if t_cross < 0 else float(t_cross),
        time_reached=float(t_reached),
        n_steps=int(n_steps),
        n_rejected=int(n_rejected),
    )
