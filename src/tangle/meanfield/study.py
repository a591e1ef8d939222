"""The Figure 4a/4b, paper-comparison and accuracy studies of the mean-field model, built from the
workflow's ``meanfield`` config section (:class:`MeanFieldStudy`). Each function returns tables;
plotting reads them.
"""

from __future__ import annotations

import math
import time
import warnings
from dataclasses import dataclass

import numpy as np
import pandas as pd

from tangle.config import parameters_from
from tangle.meanfield.growth import Seed, grow
from tangle.meanfield.model import Model
from tangle.meanfield.push import closest_approach, push_through_threshold
from tangle.meanfield.solver import Discretisation
from tangle.meanfield.tunnel import ResolutionWarning, Tunnel, grow_through, traversal_table

PANEL = "mean-field traversal time (sigma0 = {s}, w = {w})"


@dataclass(frozen=True)
class MeanFieldStudy:
    """Every key of the ``meanfield`` config section (units and meaning in config/README.md)."""

    growth_rate: float = 1.0
    diffusivity: float = 0.01
    phi_s: float = 0.3
    phi_max: float = 0.5
    radius: float = 2.5
    n_cells: int = 2500
    dt_time_units: float = 0.01
    seed_radius: float = 0.05
    seed_density: float = 0.01
    barrier_centre: float = 1.0
    probe_offset: float = 0.05
    threshold_fraction: float = 0.1
    t_max_time_units: float = 200.0
    min_cells_per_decay_length: float = 4.0
    barrier_densities: tuple[float, ...] = (0.0, 0.1, 0.2, 0.3, 0.4, 0.45, 0.49, 0.499)
    barrier_widths: tuple[float, ...] = (0.1, 0.2, 0.3, 0.4, 0.5, 0.6)
    centre_fraction: float = 0.99
    push_radius: float = 5.0
    push_n_cells: int = 2500
    push_positions: int = 5
    fig4a_barrier_seed_radius: float = 0.15
    fig4a_barrier_seed_density: float = 0.25
    fig4a_barrier_centre_fraction: float = 0.9
    fig4a_t_max_time_units: float = 40.0
    fig4a_snapshots: int = 9
    divergence_densities: tuple[float, ...] = (0.45, 0.47, 0.49, 0.495, 0.499, 0.4995, 0.4999)
    divergence_widths: tuple[float, ...] = (0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6)
    divergence_width: float = 0.3
    divergence_n_cells: int = 10000
    divergence_t_max_time_units: float = 1000.0
    accuracy_density: float = 0.49
    accuracy_width: float = 0.3
    accuracy_n_cells: tuple[int, ...] = (312, 625, 1250, 2500, 5000)
    accuracy_dt_time_units: tuple[float, ...] = (0.08, 0.04, 0.02, 0.01, 0.005, 0.0025)
    accuracy_reference_n_cells: int = 10000

    def __post_init__(self):
        # building the parameter objects validates every value they hold
        self.model, self.disc, self.tunnel  # noqa: B018
        for name in ("barrier_densities", "barrier_widths", "divergence_densities",
                     "divergence_widths", "accuracy_n_cells", "accuracy_dt_time_units"):
            if len(getattr(self, name)) == 0:
                raise ValueError(f"{name} must not be empty")
        if self.n_cells not in self.accuracy_n_cells:
            raise ValueError(f"accuracy_n_cells {self.accuracy_n_cells} must contain the default "
                             f"n_cells={self.n_cells} (it is marked on the accuracy curve)")
        if self.dt_time_units not in self.accuracy_dt_time_units:
            raise ValueError(f"accuracy_dt_time_units {self.accuracy_dt_time_units} must contain "
                             f"the default dt_time_units={self.dt_time_units}")
        if max(self.accuracy_n_cells) > self.accuracy_reference_n_cells:
            raise ValueError("accuracy_reference_n_cells must be the largest grid of the study")
        for name in ("push_positions", "fig4a_snapshots"):
            if getattr(self, name) < 2:
                raise ValueError(f"{name} must be >= 2, got {getattr(self, name)!r}")

    @classmethod
    def from_config(cls, section: dict) -> MeanFieldStudy:
        return parameters_from(cls, section, section="meanfield")

    @property
    def model(self) -> Model:
        return Model(self.growth_rate, self.diffusivity, self.phi_s, self.phi_max)

    @property
    def disc(self) -> Discretisation:
        return Discretisation(self.radius, self.n_cells, self.dt_time_units)

    @property
    def tunnel(self) -> Tunnel:
        return Tunnel(self.barrier_centre, Seed(self.seed_radius, self.seed_density),
                      self.probe_offset, self.threshold_fraction, self.t_max_time_units,
                      self.min_cells_per_decay_length)


def grown_cluster(study: MeanFieldStudy):
    """The cluster of scenario "push", grown in free space on the push domain."""
    disc = Discretisation(study.push_radius, study.push_n_cells, study.dt_time_units)
    seed = Seed(study.seed_radius, study.seed_density)
    return disc, grow(study.model, disc, seed, centre_fraction=study.centre_fraction,
                      n_snapshots=study.fig4a_snapshots)


def push_panel(study: MeanFieldStudy) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Figure 4a top: (profiles, summary). Profiles on the line through both centres, long format
    (x, curve, position, density): the grown cluster's growth ("growth", position = time) and the
    second grown cluster ("barrier") at ``push_positions`` centre distances from far to the closest
    approach (the last). Summary: closest approach, growth time and the push-through threshold."""
    disc, grown = grown_cluster(study)
    r = disc.grid.centres
    push = closest_approach(r, grown.profile, grown.profile, study.phi_max)
    rows = []
    x = push.x
    keep = np.abs(x) <= disc.radius + 2 * disc.radius  # whole sampled line
    for t, snap in zip(grown.snapshot_times, grown.snapshots, strict=True):
        rows.append(pd.DataFrame({"x": x[keep], "curve": "growth", "position": t,
                                  "density": np.interp(np.abs(x[keep]), r, snap, right=0.0)}))
    far = 2.0 * push.distance
    for d in np.linspace(far, push.distance, study.push_positions):
        rows.append(pd.DataFrame({"x": x[keep], "curve": "barrier", "position": d,
                                  "density": np.interp(np.abs(x[keep] - d), r, grown.profile,
                                                       right=0.0)}))
    summary = pd.DataFrame([{
        "closest_approach": push.distance, "passes_through": push.passes_through,
        "growth_time_units": grown.time_units, "centre_density": grown.profile[0],
        "push_through_threshold": push_through_threshold(grown.profile, study.phi_max),
        "phi_s": study.phi_s, "phi_max": study.phi_max}])
    return pd.concat(rows, ignore_index=True), summary


def tunnel_panel(study: MeanFieldStudy) -> pd.DataFrame:
    """Figure 4a bottom: a barrier shell grown at barrier_centre to fig4a_barrier_centre_fraction
    phi_s, frozen, then the cluster growing through it. Long format (r, curve, time_units, density)
    with curve "barrier" (time_units 0) and "cluster" snapshots."""
    model, disc, tunnel = study.model, study.disc, study.tunnel
    shell = grow(model, disc, Seed(study.fig4a_barrier_seed_radius,
                                   study.fig4a_barrier_seed_density),
                 centre=study.barrier_centre, centre_fraction=study.fig4a_barrier_centre_fraction)
    run_tunnel = Tunnel(tunnel.barrier_centre, tunnel.seed, tunnel.probe_offset,
                        tunnel.threshold_fraction, study.fig4a_t_max_time_units,
                        tunnel.min_cells_per_decay_length)
    times, snaps = grow_through(model, disc, run_tunnel, shell.profile, study.fig4a_snapshots)
    r = disc.grid.centres
    rows = [pd.DataFrame({"r": r, "curve": "barrier", "time_units": 0.0, "density": shell.profile})]
    for t, snap in zip(times, snaps, strict=True):
        rows.append(pd.DataFrame({"r": r, "curve": "cluster", "time_units": t, "density": snap}))
    return pd.concat(rows, ignore_index=True)


def traversal_grid(study: MeanFieldStudy) -> pd.DataFrame:
    """Figure 4b: traversal times over barrier_densities x barrier_widths, with the push-through
    threshold of the grown cluster (column push_through_threshold) and whether each barrier could
    be pushed through (pushable)."""
    table = traversal_table(study.model, study.disc, study.tunnel, study.barrier_densities,
                            study.barrier_widths)
    _, grown = grown_cluster(study)
    threshold = push_through_threshold(grown.profile, study.phi_max)
    table["push_through_threshold"] = threshold
    table["pushable"] = table["barrier_density"] <= threshold
    return table


def divergence_scans(study: MeanFieldStudy) -> pd.DataFrame:
    """Long integrations on a fine grid for the paper rows: traversal time against sigma0 at
    divergence_width (scan "density"), and against width at accuracy_density (scan "width")."""
    disc = Discretisation(study.radius, study.divergence_n_cells, study.dt_time_units)
    t = study.tunnel
    tunnel = Tunnel(t.barrier_centre, t.seed, t.probe_offset, t.threshold_fraction,
                    study.divergence_t_max_time_units, t.min_cells_per_decay_length)
    density = traversal_table(study.model, disc, tunnel, study.divergence_densities,
                              [study.divergence_width])
    width = traversal_table(study.model, disc, tunnel, [study.accuracy_density],
                            study.divergence_widths)
    return pd.concat([density.assign(scan="density"), width.assign(scan="width")],
                     ignore_index=True)


def _solve_time(model, disc, tunnel, density, width) -> tuple[float, float]:
    start = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ResolutionWarning)
        t = traversal_table(model, disc, tunnel, [density], [width])
    return float(t["traversal_time_units"].iloc[0]), time.perf_counter() - start


def accuracy_rows(study: MeanFieldStudy) -> list[dict]:
    """Traversal-time error against cost for the representative barrier (accuracy_density,
    accuracy_width): grid cells N at the finest time step (error against the reference grid at that
    step), and time step dt on the reference grid (error against the Richardson extrapolation
    dt -> 0, the scheme being first order in dt). Rows for :func:`tangle.accuracy.accuracy_table`."""
    model, tunnel = study.model, study.tunnel
    s, w = study.accuracy_density, study.accuracy_width
    dt_fine = min(study.accuracy_dt_time_units)
    n_ref = study.accuracy_reference_n_cells
    # warm up the compiled kernels so wall times measure solving only
    _solve_time(model, Discretisation(study.radius, 50, study.dt_time_units), tunnel, 0.0, 0.0)
    t_ref_grid, _ = _solve_time(model, Discretisation(study.radius, n_ref, dt_fine), tunnel, s, w)
    t_half, _ = _solve_time(model, Discretisation(study.radius, n_ref, dt_fine / 2), tunnel, s, w)
    t_ref = 2 * t_half - t_ref_grid
    panel = PANEL.format(s=s, w=w)
    common = {"panel": panel, "error_label": "relative error of traversal time",
              "cost_label": "wall time per solve (s, 1 thread)"}
    rows = []
    for n in study.accuracy_n_cells:
        t, cost = _solve_time(model, Discretisation(study.radius, n, dt_fine), tunnel, s, w)
        rows.append({**common, "knob": f"grid cells N (dt = {dt_fine:g})", "knob_value": n,
                     "error": abs(t - t_ref_grid) / t_ref_grid if math.isfinite(t) else math.nan,
                     "cost": cost, "is_default": n == study.n_cells,
                     "note": f"reference N = {n_ref} at the same dt: t = {t_ref_grid:.6g}"})
    for dt in study.accuracy_dt_time_units:
        t, cost = _solve_time(model, Discretisation(study.radius, n_ref, dt), tunnel, s, w)
        rows.append({**common, "knob": f"time step dt (N = {n_ref})", "knob_value": dt,
                     "error": abs(t - t_ref) / t_ref if math.isfinite(t) else math.nan,
                     "cost": cost, "is_default": dt == study.dt_time_units,
                     "note": f"reference: Richardson dt -> 0 on N = {n_ref}: t = {t_ref:.6g}"})
    return rows
