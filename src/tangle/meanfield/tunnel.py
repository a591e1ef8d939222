"""Scenario "tunnel" (Figure 4a bottom, Figure 4b): a cluster grows through an immobile barrier.

Geometry: the cluster is seeded at r = 0 (a compact ball, :class:`~tangle.meanfield.growth.Seed`);
the barrier is the spherical shell |r - barrier_centre| <= w/2 around it (barrier_centre = 1, the
paper's "distance 1 from the centre of the barrier"), of uniform density sigma0 (a square barrier),
entered into every sum of equation 1 but not evolving itself.

Traversal time: the first time the cluster density at r = barrier_centre + w/2 + probe_offset (just
beyond the barrier's far face) reaches threshold_fraction * phi_s. A dense barrier absorbs, so the
far side keeps a depleted layer of width ~ sqrt(D0/K) next to it (at 0.05 beyond a sigma0 = 0.49
barrier the steady density is ~0.12, below phi_s/2); the default offset (0.05) and fraction (0.1)
put the threshold below that steady density, so it is reached for every sigma0 < phi_max.
Normalised traversal time is t / t_max with t_max the total integration time (the paper's
normalisation).

Failure is reported, never a wrong time: status "blocked" when a barrier cell sits at phi_max
(D = 0 there, nothing can pass: the exact answer is inf), "not_reached" when the probe stays below
threshold until t_max, "underflow" when the tunnelled density at the probe is not even
representable in double precision (below 1e-300, where the solver flushes densities to 0 rather
than compute with subnormals) at t_max, so that no time can be resolved. All give time inf.
A barrier is "resolved" when the grid has at least ``min_cells_per_decay_length`` cells per decay
length inside it and at least two cells across it; otherwise a :class:`ResolutionWarning` is issued.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numba
import numpy as np
import pandas as pd

from tangle.meanfield import _kernels
from tangle.meanfield.growth import Seed
from tangle.meanfield.model import Model
from tangle.meanfield.solver import Discretisation, check_state, integrate

STATUSES = ("traversed", "blocked", "not_reached", "underflow")


class ResolutionWarning(UserWarning):
    """The grid does not resolve a barrier (its decay length or its width)."""


@dataclass(frozen=True)
class Tunnel:
    """Set-up of the tunnelling scenario; lengths in length units, times in time_units.

    ``extrapolate_dt``: traversal times Richardson-extrapolated to dt -> 0 from runs at the nominal
    step and at twice it, t = 2 t(dt) - t(2 dt) (the scheme is first order in dt), for 1.5 times
    the cost of one run."""

    barrier_centre: float = 1.0
    seed: Seed = Seed()
    probe_offset: float = 0.05
    threshold_fraction: float = 0.1
    t_max_time_units: float = 200.0
    min_cells_per_decay_length: float = 4.0
    extrapolate_dt: bool = False

    def __post_init__(self):
        if not isinstance(self.extrapolate_dt, bool):
            raise TypeError(f"extrapolate_dt must be a bool, got {self.extrapolate_dt!r}")
        if not isinstance(self.seed, Seed):
            raise TypeError(f"seed must be a Seed, got {type(self.seed).__name__}")
        checks = (
            ("barrier_centre", self.barrier_centre, 0.0, math.inf),
            ("probe_offset", self.probe_offset, 0.0, math.inf),
            ("threshold_fraction", self.threshold_fraction, 0.0, 1.0),
            ("t_max_time_units", self.t_max_time_units, 0.0, math.inf),
            ("min_cells_per_decay_length", self.min_cells_per_decay_length, 0.0, math.inf),
        )
        for name, value, lo, hi in checks:
            if not (isinstance(value, (int, float)) and lo < value <= hi and math.isfinite(value)):
                raise ValueError(f"{name} must be in ({lo}, {hi}], got {value!r}")
        if self.seed.radius >= self.barrier_centre:
            raise ValueError(
                f"seed radius {self.seed.radius} must be below barrier_centre {self.barrier_centre}"
            )


def _check_barrier(
    model: Model, tunnel: Tunnel, disc: Discretisation, density: float, width: float
) -> None:
    if not 0 <= density <= model.phi_max:
        raise ValueError(
            f"barrier density must be in [0, phi_max={model.phi_max}], got {density!r}"
        )
    inner = tunnel.barrier_centre - 0.5 * width
    outer = tunnel.barrier_centre + 0.5 * width + tunnel.probe_offset
    if not (width >= 0 and inner > tunnel.seed.radius and outer < disc.radius):
        raise ValueError(
            f"barrier width must keep the barrier between the seed (r > {tunnel.seed.radius}) and "
            f"the probe inside the domain (r + probe_offset < {disc.radius}), got {width!r}"
        )


def step_barrier(disc: Discretisation, tunnel: Tunnel, density: float, width: float) -> np.ndarray:
    """Cell averages of the square barrier of ``density`` and ``width`` (length units)."""
    c = tunnel.barrier_centre
    return density * disc.grid.shell_average(c - 0.5 * width, c + 0.5 * width)


def resolution(
    model: Model, disc: Discretisation, tunnel: Tunnel, density: float, width: float
) -> tuple[float, float, bool]:
    """(decay length, cells per decay length, resolved) of a barrier on ``disc``'s grid."""
    lam = model.decay_length(density) if width > 0 else math.inf
    cells = lam / disc.grid.h
    resolved = (
        width == 0
        or density == 0
        or (cells >= tunnel.min_cells_per_decay_length and width >= 2 * disc.grid.h)
    )
    return lam, cells, resolved


def traversal_table(
    model: Model, disc: Discretisation, tunnel: Tunnel, densities, widths
) -> pd.DataFrame:
    """Traversal times for every (sigma0, w) pair of ``densities`` x ``widths``, one row each, run
    in parallel (numba threads). Columns: barrier_density, barrier_width, traversal_time_units (inf
    when not traversed), normalised_time (t / t_max), status, decay_length, cells_per_decay_length,
    resolved, extrapolated (Richardson in dt applied), n_steps, n_rejected (of all runs)."""
    densities = [float(s) for s in np.atleast_1d(densities)]
    widths = [float(w) for w in np.atleast_1d(widths)]
    grid = disc.grid
    cases = [(s, w) for s in densities for w in widths]
    if not cases:
        raise ValueError("need at least one barrier density and one width")
    seed = tunnel.seed.profile(grid)
    statics = np.empty((len(cases), grid.n_cells))
    probes = np.empty((len(cases), 4))
    unresolved = []
    for c, (s, w) in enumerate(cases):
        _check_barrier(model, tunnel, disc, s, w)
        statics[c] = step_barrier(disc, tunnel, s, w)
        check_state(model, seed[None, :], statics[c], grid.n_cells)
        a, b, wb = grid.probe(tunnel.barrier_centre + 0.5 * w + tunnel.probe_offset)
        probes[c] = (0, a, b, wb)
        if not resolution(model, disc, tunnel, s, w)[2]:
            unresolved.append((s, w))
    if unresolved:
        warnings.warn(
            f"{len(unresolved)} barrier(s) not resolved by h={grid.h:.3g} (fewer than "
            f"{tunnel.min_cells_per_decay_length} cells per decay length or 2 cells "
            f"across), e.g. (sigma0, w)={unresolved[0]}",
            ResolutionWarning,
            stacklevel=2,
        )
    rho0 = np.ascontiguousarray(np.broadcast_to(seed, statics.shape))
    thresholds = np.full(len(cases), tunnel.threshold_fraction * model.phi_s)
    # longest first (tunnelling time grows like w / lambda), handed out one case at a time
    cost = [w / max(model.decay_length(s), 1e-300) for s, w in cases]
    order = np.argsort(cost, kind="stable")[::-1]
    w_lo, w_hi = grid.laplacian_weights

    def run(dt):
        out = np.zeros((len(cases), 6))
        with numba.parallel_chunksize(1):
            _kernels.integrate_many(
                rho0[order], statics[order], float(model.growth_rate), float(model.diffusivity),
                float(model.phi_s), float(model.phi_max), float(dt), float(disc.dt_min_time_units),
                float(tunnel.t_max_time_units), w_lo, w_hi, probes[order], thresholds[order], out)
        out[order] = out.copy()
        return out

    out = run(disc.dt_time_units)
    coarse = run(2 * disc.dt_time_units) if tunnel.extrapolate_dt else None
    rows = []
    for c, (s, w) in enumerate(cases):
        t_cross, _, n_steps, n_rejected, status, probe_end = out[c]
        if status != _kernels.STATUS_OK:
            raise RuntimeError(
                f"barrier (sigma0={s}, w={w}): the phi_max bound needed a step below "
                f"dt_min_time_units={disc.dt_min_time_units}"
            )
        extrapolated = coarse is not None and t_cross >= 0 and coarse[c, 0] >= 0
        if coarse is not None:
            n_steps += coarse[c, 2]
            n_rejected += coarse[c, 3]
        if t_cross >= 0:
            state = "traversed"
            t = 2 * float(t_cross) - float(coarse[c, 0]) if extrapolated else float(t_cross)
        elif statics[c].max() >= model.phi_max:
            state, t = "blocked", math.inf
        else:
            underflow = probe_end < _kernels.FLUSH_DENSITY
            state, t = ("underflow" if underflow else "not_reached"), math.inf
        lam, cells, resolved = resolution(model, disc, tunnel, s, w)
        rows.append(
            {
                "barrier_density": s,
                "barrier_width": w,
                "traversal_time_units": t,
                "normalised_time": t / tunnel.t_max_time_units,
                "status": state,
                "decay_length": lam,
                "cells_per_decay_length": cells,
                "resolved": resolved,
                "extrapolated": extrapolated,
                "n_steps": int(n_steps),
                "n_rejected": int(n_rejected),
            }
        )
    return pd.DataFrame(rows)


def grow_through(
    model: Model, disc: Discretisation, tunnel: Tunnel, barrier: np.ndarray, n_snapshots: int
) -> tuple[np.ndarray, np.ndarray]:
    """Grow the seeded cluster in the presence of the immobile ``barrier`` (cell averages) for
    t_max; returns (snapshot times, cluster snapshots (n_snapshots, n_cells)) (Figure 4a,
    bottom)."""
    if n_snapshots < 2:
        raise ValueError(f"n_snapshots must be >= 2, got {n_snapshots!r}")
    times = np.linspace(0.0, tunnel.t_max_time_units, n_snapshots)
    seed = tunnel.seed.profile(disc.grid)[None, :]
    run = integrate(
        model, disc, seed, tunnel.t_max_time_units, static=barrier, snapshot_times=times
    )
    return times, run.snapshots[:, 0]
