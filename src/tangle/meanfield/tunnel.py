"""Scenario "tunnel" (Figure 4a bottom, Figure 4b): a cluster grows through an immobile barrier.

Geometry: the cluster is seeded at r = 0 (a compact ball, :class:`~tangle.meanfield.growth.SeedParams`);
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

Accuracy: the solver is first order in dt and second order in h, with regular error expansions
(given the graded start, :class:`~tangle.meanfield.solver.DiscretisationParams`, and grids whose
faces fall on the barrier's faces). :class:`TunnelParams` can Richardson-extrapolate the traversal
time in dt over ``dt_levels`` steps dt, 2 dt, 4 dt, ... (order ``dt_levels``) and in h from
n_cells and n_cells / 2 (removing the h^2 term); the size of the last corrections is reported as
an error estimate.

Failure is reported, never a wrong time: status "blocked" when a barrier cell sits at phi_max
(D = 0 there, nothing can pass: the exact answer is inf), "not_reached" when the probe stays below
threshold until t_max, "underflow" when the tunnelled density at the probe is not even
representable in double precision (below 1e-300, where the solver flushes densities to 0 rather
than compute with subnormals) at t_max, so that no time can be resolved. All give time inf.
A barrier is "resolved" when the grid has at least ``min_cells_per_decay_length`` cells per decay
length inside it and at least two cells across it; otherwise a :class:`ResolutionWarning` is issued.

Only as fine as a case needs: the decay length shrinks to 0 as sigma0 -> phi_max, so the densest
barriers set the grid, while a barrier with sigma0 <= phi_s needs only the growth front's width
sqrt(D0/K). With ``coarsen_per_case`` each case runs on the coarsest grid that resolves it
(:func:`case_cells`), n_cells being the finest; its time is the one a run on that grid alone gives.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, replace

import numba
import numpy as np
import pandas as pd

from tangle.meanfield import kernels_radial as kr
from tangle.meanfield.growth import SeedParams
from tangle.meanfield.model import ModelParams
from tangle.meanfield.solver import DiscretisationParams, check_state, integrate, kernel_arguments

STATUSES = ("traversed", "blocked", "not_reached", "underflow")


class ResolutionWarning(UserWarning):
    """The grid does not resolve a barrier (its decay length or its width)."""


@dataclass(frozen=True)
class TunnelParams:
    """Set-up of the tunnelling scenario; lengths in length_units, times in time_units.

    Parameters
    ----------
    barrier_centre : float
        Radius of the barrier shell's mid-surface.
    seed : SeedParams
        The cluster's seed at r = 0.
    probe_offset : float
        Distance of the probe beyond the barrier's far face.
    threshold_fraction : float
        Probe threshold as a fraction of phi_s, in (0, 1].
    t_max_time_units : float
        Total integration time (the normalisation of the traversal time).
    min_cells_per_decay_length : float
        Resolution below which a barrier is flagged (and a ResolutionWarning issued).
    extrapolate_dt : bool
        Richardson-extrapolate traversal times in dt over ``dt_levels`` runs.
    dt_levels : int
        Runs at dt, 2 dt, ..., 2^(dt_levels - 1) dt when ``extrapolate_dt`` (2: t = 2 t(dt) -
        t(2 dt), 1.5 times the cost of one run; 3: third order, 1.75 times).
    extrapolate_h : bool
        Also run on n_cells / 2 cells and remove the h^2 term, t = (4 t(h) - t(2 h)) / 3 (1.5
        times the cost). Needs an even n_cells; the barrier faces should fall on faces of both
        grids (a ResolutionWarning otherwise).
    coarsen_per_case : bool
        Run each (sigma0, w) case on the coarsest grid that resolves it (:func:`case_cells`)
        instead of every case on n_cells, which is then the finest grid.
    """

    barrier_centre: float = 1.0
    seed: SeedParams = SeedParams()
    probe_offset: float = 0.05
    threshold_fraction: float = 0.1
    t_max_time_units: float = 200.0
    min_cells_per_decay_length: float = 4.0
    extrapolate_dt: bool = False
    dt_levels: int = 2
    extrapolate_h: bool = False
    coarsen_per_case: bool = False

    def __post_init__(self):
        for name in ("extrapolate_dt", "extrapolate_h", "coarsen_per_case"):
            if not isinstance(getattr(self, name), bool):
                raise TypeError(f"{name} must be a bool, got {getattr(self, name)!r}")
        if isinstance(self.dt_levels, bool) or self.dt_levels not in (1, 2, 3, 4):
            raise ValueError(f"dt_levels must be 1, 2, 3 or 4, got {self.dt_levels!r}")
        if not isinstance(self.seed, SeedParams):
            raise TypeError(f"seed must be a SeedParams, got {type(self.seed).__name__}")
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

    @property
    def n_dt_runs(self) -> int:
        """Runs per grid: dt_levels when extrapolating in dt, else 1."""
        return self.dt_levels if self.extrapolate_dt else 1


def _check_barrier(
    model: ModelParams, tunnel: TunnelParams, disc: DiscretisationParams, density: float, width: float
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


def step_barrier(
    disc: DiscretisationParams, tunnel: TunnelParams, density: float, width: float
) -> np.ndarray:
    """Cell averages of the square barrier shell.

    Parameters
    ----------
    disc : DiscretisationParams
    tunnel : TunnelParams
    density : float
        sigma0 (volume fraction).
    width : float
        w (length_units), the shell being |r - barrier_centre| <= w/2.

    Returns
    -------
    ndarray, shape (n_cells,), float64
        Exact cell averages (volume fractions).
    """
    c = tunnel.barrier_centre
    return density * disc.grid.shell_average(c - 0.5 * width, c + 0.5 * width)


def resolution(
    model: ModelParams, disc: DiscretisationParams, tunnel: TunnelParams, density: float, width: float
) -> tuple[float, float, bool]:
    """How well ``disc``'s grid resolves a barrier.

    Returns
    -------
    (decay length (length_units), cells per decay length, resolved)
    """
    lam = model.decay_length(density) if width > 0 else math.inf
    cells = lam / disc.grid.h
    resolved = (
        width == 0
        or density == 0
        or (cells >= tunnel.min_cells_per_decay_length and width >= 2 * disc.grid.h)
    )
    return lam, cells, resolved


def _richardson(times: np.ndarray, ratio_power: int, start_order: int) -> tuple[float, float]:
    """Richardson table of ``times`` (coarsening by 2 along the array) for an error expansion in
    powers start_order, start_order + ratio_power, ...: (extrapolated value, size of the last
    correction)."""
    column = [float(t) for t in times]
    correction = 0.0
    order = start_order
    while len(column) > 1:
        factor = 2.0**order
        nxt = [(factor * column[i] - column[i + 1]) / (factor - 1) for i in range(len(column) - 1)]
        correction = abs(nxt[0] - column[0])
        column = nxt
        order += ratio_power
    return column[0], correction


def _aligned(disc: DiscretisationParams, tunnel: TunnelParams, widths, coarsening: int = 2) -> bool:
    """Whether every barrier face and the seed's edge fall on faces of the n_cells/coarsening grid."""
    h2 = coarsening * disc.radius / disc.n_cells
    points = [tunnel.seed.radius] + [tunnel.barrier_centre + s * 0.5 * w for w in widths
                                     for s in (-1, 1)]
    return all(abs(p / h2 - round(p / h2)) < 1e-6 for p in points)


def case_cells(model: ModelParams, disc: DiscretisationParams, tunnel: TunnelParams, density: float,
               width: float) -> int:
    """The cells of the grid one case runs on.

    ``disc.n_cells`` unless ``tunnel.coarsen_per_case``; then the fewest cells N <= n_cells with at
    least ``min_cells_per_decay_length`` cells per decay length of the barrier (:func:`resolution`)
    and per width sqrt(D0/K) of the growth front, at least two cells across the barrier, and the
    barrier's faces and the seed's edge on cell faces (of the N/2 grid too, N even, with
    ``extrapolate_h``); n_cells when no coarser grid qualifies.

    Parameters
    ----------
    model, disc, tunnel
        As for :func:`traversal_times`; ``disc`` holds the finest grid.
    density, width : float
        sigma0 (volume fraction) and w (length_units) of the case.

    Returns
    -------
    int
        Cells on [0, disc.radius].
    """
    if not tunnel.coarsen_per_case:
        return disc.n_cells
    front = math.sqrt(model.diffusivity / model.growth_rate)
    lam = min(resolution(model, disc, tunnel, density, width)[0], front)
    need = max(tunnel.min_cells_per_decay_length * disc.radius / lam,
               2 * disc.radius / width if width > 0 else 0.0)
    step = 2 if tunnel.extrapolate_h else 1
    for n in range(max(step * 2, step * math.floor(need / step)), disc.n_cells, step):
        coarse = replace(disc, n_cells=n)
        if (resolution(model, coarse, tunnel, density, width)[2]
                and front / coarse.grid.h >= tunnel.min_cells_per_decay_length
                and _aligned(coarse, tunnel, [width], step)):
            return n
    return disc.n_cells


@dataclass(frozen=True)
class _Cases:
    """The (sigma0, w) cases of a table, their barriers and probe cells on one grid."""

    densities: np.ndarray
    widths: np.ndarray
    statics: np.ndarray
    probes: np.ndarray
    seed: np.ndarray


def _build_cases(model, disc, tunnel, cases) -> _Cases:
    grid = disc.grid
    seed = tunnel.seed.profile(grid)
    statics = np.empty((len(cases), grid.n_cells))
    probes = np.empty((len(cases), 3))
    for c, (s, w) in enumerate(cases):
        statics[c] = step_barrier(disc, tunnel, s, w)
        check_state(model, seed[None, :], statics[c], grid.n_cells)
        probes[c] = grid.probe(tunnel.barrier_centre + 0.5 * w + tunnel.probe_offset)
    dens = np.array([s for s, _ in cases])
    wid = np.array([w for _, w in cases])
    return _Cases(dens, wid, statics, probes, seed)


def _run_levels(model, disc, tunnel, cases: _Cases) -> np.ndarray:
    """Every case at every dt level on one grid, in parallel: (n_levels, n_cases, N_OUT)."""
    grid = disc.grid
    n_cases, levels = len(cases.densities), tunnel.n_dt_runs
    model_args, grid_args, schedule = kernel_arguments(model, disc, grid, tunnel.t_max_time_units)
    dts = np.repeat(disc.dt_time_units * 2.0 ** np.arange(levels), n_cases)
    # longest first (tunnelling time grows like w / lambda, steps like 1/dt), one case at a time
    lam = np.array([max(model.decay_length(s), 1e-300) for s in cases.densities])
    cost = np.tile(cases.widths / lam + 1.0, levels) / dts
    order = np.argsort(cost, kind="stable")[::-1]
    rho0 = np.ascontiguousarray(np.broadcast_to(cases.seed, (len(order), grid.n_cells)))
    thresholds = np.full(len(order), tunnel.threshold_fraction * model.phi_s)
    out = np.zeros((len(order), kr.N_OUT))
    with numba.parallel_chunksize(1):
        kr.integrate_many(rho0, np.tile(cases.statics, (levels, 1))[order], model_args, grid_args,
                          dts[order], schedule, np.tile(cases.probes, (levels, 1))[order],
                          thresholds, out)
    result = np.empty_like(out)
    result[order] = out
    return result.reshape(levels, n_cases, kr.N_OUT)


@dataclass(frozen=True)
class TraversalTimes:
    """Result of :func:`traversal_times`, one entry per case (arrays of shape (n_cases,)).

    Attributes
    ----------
    densities, widths : ndarray
        sigma0 (volume fraction) and w (length_units) of each case.
    time_units : ndarray
        Traversal time (time_units), extrapolated as configured; inf when not traversed.
    error_estimate_time_units : ndarray
        Size of the last Richardson corrections in dt and h (0 without extrapolation).
    status : list of str
        One of STATUSES.
    extrapolated : ndarray of bool
        Whether the configured extrapolation was applied (every run crossed).
    n_steps, n_rejected : ndarray of int
        Accepted and rejected steps, summed over all runs of the case.
    n_cells : ndarray of int
        Cells of the (finer) grid the case ran on (:func:`case_cells`).
    """

    densities: np.ndarray
    widths: np.ndarray
    time_units: np.ndarray
    error_estimate_time_units: np.ndarray
    status: list
    extrapolated: np.ndarray
    n_steps: np.ndarray
    n_rejected: np.ndarray
    n_cells: np.ndarray


def _status(fine: np.ndarray, static: np.ndarray, phi_max: float) -> str:
    if fine[kr.OUT_CROSSING] >= 0:
        return "traversed"
    if static.max() >= phi_max:
        return "blocked"
    return "underflow" if fine[kr.OUT_PROBE_END] < kr.FLUSH_DENSITY else "not_reached"


def _combine(runs: list[np.ndarray], c: int, extrapolate_h: bool) -> tuple[float, float, bool]:
    """(time, error estimate, extrapolated) of case ``c`` from its runs on each grid."""
    crossings = [grid_runs[:, c, kr.OUT_CROSSING] for grid_runs in runs]
    if any(np.any(x < 0) for x in crossings):
        t = float(crossings[0][0])
        return (t if t >= 0 else math.inf), 0.0, False
    per_grid = [_richardson(x, 1, 1) for x in crossings]
    t, error = per_grid[0]
    if extrapolate_h:
        t_coarse = per_grid[1][0]
        t_h = (4.0 * t - t_coarse) / 3.0
        error, t = error + abs(t_h - t), t_h
    return t, error, len(crossings[0]) > 1 or extrapolate_h


def traversal_times(
    model: ModelParams, disc: DiscretisationParams, tunnel: TunnelParams, densities, widths
) -> TraversalTimes:
    """Traversal times for every (sigma0, w) pair of ``densities`` x ``widths``, in parallel.

    Parameters
    ----------
    model : ModelParams
    disc : DiscretisationParams
        The finest grid and step of the runs.
    tunnel : TunnelParams
        Scenario and extrapolation settings.
    densities : array_like, shape (n_densities,)
        Barrier densities sigma0 in [0, phi_max].
    widths : array_like, shape (n_widths,)
        Barrier widths w (length_units) >= 0 that keep the barrier between seed and probe.

    Returns
    -------
    TraversalTimes
        Cases in the order (densities[0], widths[0]), (densities[0], widths[1]), ...

    Raises
    ------
    ValueError
        On an empty list, a density or width out of range, or an odd n_cells with extrapolate_h.
    RuntimeError
        When the phi_max bound needed a step below dt_min_time_units.
    """
    cases = [(float(s), float(w)) for s in np.atleast_1d(densities) for w in np.atleast_1d(widths)]
    if not cases:
        raise ValueError("need at least one barrier density and one width")
    for s, w in cases:
        _check_barrier(model, tunnel, disc, s, w)
    if tunnel.extrapolate_h and disc.n_cells % 2:
        raise ValueError(f"extrapolate_h needs an even n_cells, got {disc.n_cells}")
    _warn_unresolved(model, disc, tunnel, cases)
    cells = np.array([case_cells(model, disc, tunnel, s, w) for s, w in cases])
    parts = {int(n): _times_on_grid(model, replace(disc, n_cells=int(n)), tunnel,
                                    [cases[c] for c in np.flatnonzero(cells == n)])
             for n in np.unique(cells)[::-1]}  # finest grid first: the longest runs
    where = {n: np.flatnonzero(cells == n) for n in parts}
    fields = {}
    for name in TraversalTimes.__dataclass_fields__:
        first = getattr(parts[int(cells[0])], name)
        values = np.empty(len(cases), dtype=object if name == "status" else np.asarray(first).dtype)
        for n, part in parts.items():
            values[where[n]] = getattr(part, name)
        fields[name] = values.tolist() if name == "status" else values
    return TraversalTimes(**fields)


def _times_on_grid(model, disc, tunnel, cases) -> TraversalTimes:
    """Traversal times of the ``cases`` (checked) on ``disc``'s grid (and its half grid)."""
    discs = [disc]
    if tunnel.extrapolate_h:
        discs.append(replace(disc, n_cells=disc.n_cells // 2))
    built = [_build_cases(model, d, tunnel, cases) for d in discs]
    runs = [_run_levels(model, d, tunnel, b) for d, b in zip(discs, built, strict=True)]
    n = len(cases)
    time_units, error, extrapolated = np.empty(n), np.empty(n), np.zeros(n, dtype=bool)
    status = []
    for c in range(n):
        fine = runs[0][0, c]
        if any(grid_runs[:, c, kr.OUT_STATUS].max() != kr.STATUS_OK for grid_runs in runs):
            raise RuntimeError(
                f"barrier (sigma0={cases[c][0]}, w={cases[c][1]}): the phi_max bound needed a "
                f"step below dt_min_time_units={disc.dt_min_time_units}"
            )
        status.append(_status(fine, built[0].statics[c], model.phi_max))
        time_units[c], error[c], extrapolated[c] = _combine(runs, c, tunnel.extrapolate_h)
    steps = sum(r[:, :, kr.OUT_STEPS].sum(axis=0) for r in runs).astype(int)
    rejected = sum(r[:, :, kr.OUT_REJECTED].sum(axis=0) for r in runs).astype(int)
    return TraversalTimes(built[0].densities, built[0].widths, time_units, error, status,
                          extrapolated, steps, rejected, np.full(n, disc.n_cells))


def _warn_unresolved(model, disc, tunnel, cases) -> None:
    unresolved = [(s, w) for s, w in cases if not resolution(model, disc, tunnel, s, w)[2]]
    if unresolved:
        warnings.warn(
            f"{len(unresolved)} barrier(s) not resolved by h={disc.grid.h:.3g} (fewer than "
            f"{tunnel.min_cells_per_decay_length} cells per decay length or 2 cells "
            f"across), e.g. (sigma0, w)={unresolved[0]}",
            ResolutionWarning,
            stacklevel=3,
        )
    if tunnel.extrapolate_h and not _aligned(disc, tunnel, [w for _, w in cases]):
        warnings.warn(
            f"barrier faces or the seed edge are not on faces of the {disc.n_cells // 2}-cell grid: "
            "the extrapolation in h assumes they are",
            ResolutionWarning,
            stacklevel=3,
        )


def traversal_table(
    model: ModelParams, disc: DiscretisationParams, tunnel: TunnelParams, densities, widths
) -> pd.DataFrame:
    """:func:`traversal_times` as a table, one row per (sigma0, w) pair.

    Returns
    -------
    DataFrame
        Columns: barrier_density, barrier_width, traversal_time_units (inf when not traversed),
        normalised_time (t / t_max), status, decay_length, n_cells (of the case's grid,
        :func:`case_cells`), cells_per_decay_length, resolved,
        extrapolated (the configured extrapolation applied), error_estimate_time_units, n_steps,
        n_rejected (of all runs).
    """
    times = traversal_times(model, disc, tunnel, densities, widths)
    rows = []
    for c, (s, w) in enumerate(zip(times.densities, times.widths, strict=True)):
        case_disc = replace(disc, n_cells=int(times.n_cells[c]))
        lam, cells, resolved = resolution(model, case_disc, tunnel, float(s), float(w))
        t = float(times.time_units[c])
        rows.append({
            "barrier_density": float(s),
            "barrier_width": float(w),
            "traversal_time_units": t,
            "normalised_time": t / tunnel.t_max_time_units,
            "status": times.status[c],
            "decay_length": lam,
            "n_cells": int(times.n_cells[c]),
            "cells_per_decay_length": cells,
            "resolved": resolved,
            "extrapolated": bool(times.extrapolated[c]),
            "error_estimate_time_units": float(times.error_estimate_time_units[c]),
            "n_steps": int(times.n_steps[c]),
            "n_rejected": int(times.n_rejected[c]),
        })
    return pd.DataFrame(rows)


def grow_through(
    model: ModelParams,
    disc: DiscretisationParams,
    tunnel: TunnelParams,
    barrier: np.ndarray,
    n_snapshots: int,
) -> tuple[np.ndarray, np.ndarray]:
    """Grow the seeded cluster in the presence of an immobile barrier for t_max (Figure 4a,
    bottom).

    Parameters
    ----------
    barrier : ndarray, shape (n_cells,)
        Cell averages of the barrier (volume fractions).
    n_snapshots : int
        Evenly spaced snapshots over [0, t_max], >= 2.

    Returns
    -------
    (times (n_snapshots,) in time_units, cluster snapshots (n_snapshots, n_cells))
    """
    if isinstance(n_snapshots, bool) or not isinstance(n_snapshots, (int, np.integer)) or n_snapshots < 2:
        raise ValueError(f"n_snapshots must be an integer >= 2, got {n_snapshots!r}")
    times = np.linspace(0.0, tunnel.t_max_time_units, n_snapshots)
    seed = tunnel.seed.profile(disc.grid)[None, :]
    run = integrate(
        model, disc, seed, tunnel.t_max_time_units, static=barrier, snapshot_times=times
    )
    return times, run.snapshots[:, 0]


# the pre-issue-10 name, still imported by study.py until the workflow layer replaces it
