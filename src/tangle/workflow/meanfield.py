"""The workflow's mean-field area (Figure 4a, 4b): its config object, steps, tables, accuracy rows
and paper rows, built on the domain package :mod:`tangle.meanfield`.

Steps (rule ``meanfield_<step>``, script ``workflow/scripts/meanfield_<step>.py``): ``push`` and
``tunnel`` (Figure 4a), ``traversal_grid`` (Figure 4b), ``scans`` (long scans for the paper
rows), ``accuracy`` (error against cost), ``paper_rows``. :attr:`MeanfieldConfig.STEPS` lists the
keys each reads. The model is deterministic: no step draws random numbers.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace

import numpy as np
import pandas as pd

from tangle.config import AreaConfig, Step
from tangle.meanfield.growth import SeedParams, grow
from tangle.meanfield.model import ModelParams
from tangle.meanfield.push import closest_approach, push_through_threshold
from tangle.meanfield.solver import DiscretisationParams
from tangle.meanfield.tunnel import (
    TunnelParams,
    case_cells,
    grow_through,
    traversal_table,
    traversal_times,
)
from tangle.paper import Reproduced, judge, not_reproduced
from tangle.progress import track

PANEL = "mean-field traversal time (sigma0 = {s}, w = {w})"


_MODEL = ("growth_rate", "diffusivity", "phi_s", "phi_max")
_DISC = ("radius", "n_cells", "dt_time_units", "start_ramp_time_units", "implicit_diffusivity")
_TUNNEL = ("barrier_centre", "seed_radius", "seed_density", "probe_offset", "threshold_fraction",
           "t_max_time_units", "min_cells_per_decay_length", "extrapolate_dt", "dt_levels",
           "extrapolate_h", "coarsen_per_case")
_GROWN = ("push_radius", "push_n_cells", "growth_dt_time_units", "seed_radius", "seed_density",
          "centre_fraction", "fig4a_snapshots", *_MODEL)


@dataclass(frozen=True)
class MeanfieldConfig(AreaConfig):
    """Every key of the ``meanfield`` config section (units and meaning in config/README.md)."""

    SECTION = "meanfield"
    STEPS = {
        "push": Step(_GROWN + ("push_positions",)),
        "tunnel": Step(_MODEL + _DISC + _TUNNEL + ("growth_dt_time_units",

            "fig4a_barrier_seed_radius", "fig4a_barrier_seed_density",
            "fig4a_barrier_centre_fraction", "fig4a_t_max_time_units", "fig4a_snapshots")),
        "traversal_grid": Step(_DISC + _TUNNEL + _GROWN + ("barrier_densities", "barrier_widths")),
        "scans": Step(_MODEL + _TUNNEL + (
            "radius", "dt_time_units", "start_ramp_time_units", "implicit_diffusivity",
            "divergence_n_cells", "divergence_t_max_time_units",
            "divergence_densities", "divergence_width", "divergence_widths", "accuracy_density")),
        "accuracy": Step(_MODEL + _DISC + _TUNNEL + (
            "accuracy_density", "accuracy_width",
            "accuracy_n_cells", "accuracy_dt_time_units", "accuracy_reference_n_cells")),
        "paper_rows": Step(_MODEL + (
            "push_radius", "push_n_cells", "centre_fraction", "t_max_time_units",
            "divergence_width", "accuracy_density")),
    }

    growth_rate: float = 1.0
    diffusivity: float = 0.01
    phi_s: float = 0.3
    phi_max: float = 0.5
    radius: float = 2.5
    n_cells: int = 2000
    dt_time_units: float = 0.08
    growth_dt_time_units: float = 0.01
    start_ramp_time_units: float = 1.0
    implicit_diffusivity: bool = True
    seed_radius: float = 0.05
    seed_density: float = 0.01
    barrier_centre: float = 1.0
    probe_offset: float = 0.05
    threshold_fraction: float = 0.1
    t_max_time_units: float = 200.0
    min_cells_per_decay_length: float = 4.0
    extrapolate_dt: bool = True
    dt_levels: int = 3
    extrapolate_h: bool = True
    coarsen_per_case: bool = True
    barrier_densities: tuple[float, ...] = (
        0.0,
        0.05,
        0.1,
        0.15,
        0.2,
        0.25,
        0.3,
        0.35,
        0.4,
        0.45,
        0.47,
        0.49,
        0.495,
        0.499,
    )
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
    accuracy_n_cells: tuple[int, ...] = (250, 500, 1000, 2000, 4000)
    accuracy_dt_time_units: tuple[float, ...] = (0.32, 0.16, 0.08, 0.04, 0.02)
    accuracy_reference_n_cells: int = 8000

    def __post_init__(self):
        # building the parameter objects validates every value they hold
        _ = (self.model, self.disc, self.tunnel)
        for name in (
            "barrier_densities",
            "barrier_widths",
            "divergence_densities",
            "divergence_widths",
            "accuracy_n_cells",
            "accuracy_dt_time_units",
        ):
            if len(getattr(self, name)) == 0:
                raise ValueError(f"{name} must not be empty")
        if max(*self.accuracy_n_cells, self.n_cells) > self.accuracy_reference_n_cells:
            raise ValueError("accuracy_reference_n_cells must be the largest grid of the study "
                             "(>= n_cells and every accuracy_n_cells)")
        if self.extrapolate_h:
            odd = {name: getattr(self, name) for name in ("n_cells", "divergence_n_cells",
                                                          "accuracy_reference_n_cells")
                   if getattr(self, name) % 2}
            odd.update({"accuracy_n_cells": [n for n in self.accuracy_n_cells if n % 2]}
                       if any(n % 2 for n in self.accuracy_n_cells) else {})
            if odd:
                raise ValueError(f"extrapolate_h halves the grid, so cell counts must be even: {odd}")
        for name in ("push_positions", "fig4a_snapshots"):
            if getattr(self, name) < 2:
                raise ValueError(f"{name} must be >= 2, got {getattr(self, name)!r}")
        densities = (*self.barrier_densities, *self.divergence_densities, self.accuracy_density)
        bad = [s for s in densities if not 0 <= s <= self.phi_max]
        if bad:
            raise ValueError(f"barrier densities {bad} are outside [0, phi_max={self.phi_max}]")
        widths = (*self.barrier_widths, *self.divergence_widths, self.divergence_width,
                  self.accuracy_width)
        lo = 2 * (self.barrier_centre - self.seed_radius)
        hi = 2 * (self.radius - self.probe_offset - self.barrier_centre)
        bad = [w for w in widths if not 0 <= w < min(lo, hi)]
        if bad:
            raise ValueError(f"barrier widths {bad} must be in [0, {min(lo, hi):g}) so that the "
                             "barrier clears the seed and the probe stays inside the domain")

    @property
    def model(self) -> ModelParams:
        return ModelParams(self.growth_rate, self.diffusivity, self.phi_s, self.phi_max)

    @property
    def disc(self) -> DiscretisationParams:
        """The traversal runs' grid and step (graded start, end-of-step D as configured)."""
        return DiscretisationParams(self.radius, self.n_cells, self.dt_time_units,
                                    start_ramp_time_units=self.start_ramp_time_units,
                                    implicit_diffusivity=self.implicit_diffusivity)

    @property
    def growth_disc(self) -> DiscretisationParams:
        """The grid and step on which Figure 4a's barrier shell is grown."""
        return DiscretisationParams(self.radius, self.n_cells, self.growth_dt_time_units)

    @property
    def tunnel(self) -> TunnelParams:
        return TunnelParams(
            self.barrier_centre,
            SeedParams(self.seed_radius, self.seed_density),
            self.probe_offset,
            self.threshold_fraction,
            self.t_max_time_units,
            self.min_cells_per_decay_length,
            self.extrapolate_dt,
            self.dt_levels,
            self.extrapolate_h,
            self.coarsen_per_case,
        )


def grown_cluster(cfg: MeanfieldConfig):
    """The cluster of scenario "push", grown in free space on the push domain."""
    disc = DiscretisationParams(cfg.push_radius, cfg.push_n_cells, cfg.growth_dt_time_units)
    seed = SeedParams(cfg.seed_radius, cfg.seed_density)
    return disc, grow(
        cfg.model,
        disc,
        seed,
        centre_fraction=cfg.centre_fraction,
        n_snapshots=cfg.fig4a_snapshots,
    )


def push_panel(cfg: MeanfieldConfig) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Figure 4a top: (profiles, summary). Profiles on the line through both centres, long format
    (x, curve, position, density) on 1201 points: the grown cluster's growth ("growth", position =
    time) and the second grown cluster ("barrier") at ``push_positions`` centre distances from twice
    the closest approach to the closest approach (the last). Summary: closest approach, growth
    time and the push-through threshold."""
    disc, grown = grown_cluster(cfg)
    r = disc.grid.centres
    push = closest_approach(r, grown.profile, grown.profile, cfg.phi_max)
    far = 2.0 * push.distance
    x = np.linspace(-disc.radius, far + disc.radius, 1201)
    rows = []
    for t, snap in zip(grown.snapshot_times, grown.snapshots, strict=True):
        rows.append(
            pd.DataFrame(
                {
                    "x": x,
                    "curve": "growth",
                    "position": t,
                    "density": np.interp(np.abs(x), r, snap, right=0.0),
                }
            )
        )
    for d in np.linspace(far, push.distance, cfg.push_positions):
        rows.append(
            pd.DataFrame(
                {
                    "x": x,
                    "curve": "barrier",
                    "position": d,
                    "density": np.interp(np.abs(x - d), r, grown.profile, right=0.0),
                }
            )
        )
    summary = pd.DataFrame(
        [
            {
                "closest_approach": push.distance,
                "passes_through": push.passes_through,
                "growth_time_units": grown.time_units,
                "centre_density": grown.profile[0],
                "push_through_threshold": push_through_threshold(grown.profile, cfg.phi_max),
                "phi_s": cfg.phi_s,
                "phi_max": cfg.phi_max,
            }
        ]
    )
    return pd.concat(rows, ignore_index=True), summary


def tunnel_panel(cfg: MeanfieldConfig) -> pd.DataFrame:
    """Figure 4a bottom: a barrier shell grown at barrier_centre to fig4a_barrier_centre_fraction
    phi_s, frozen, then the cluster growing through it. Long format (r, curve, time_units, density)
    with curve "barrier" (time_units 0) and "cluster" snapshots."""
    model, disc, tunnel = cfg.model, cfg.disc, cfg.tunnel
    shell = grow(
        model,
        cfg.growth_disc,
        SeedParams(cfg.fig4a_barrier_seed_radius, cfg.fig4a_barrier_seed_density),
        centre=cfg.barrier_centre,
        centre_fraction=cfg.fig4a_barrier_centre_fraction,
    )
    run_tunnel = replace(tunnel, t_max_time_units=cfg.fig4a_t_max_time_units)
    times, snaps = grow_through(model, disc, run_tunnel, shell.profile, cfg.fig4a_snapshots)
    r = disc.grid.centres
    rows = [pd.DataFrame({"r": r, "curve": "barrier", "time_units": 0.0, "density": shell.profile})]
    for t, snap in zip(times, snaps, strict=True):
        rows.append(pd.DataFrame({"r": r, "curve": "cluster", "time_units": t, "density": snap}))
    return pd.concat(rows, ignore_index=True)


def traversal_grid(cfg: MeanfieldConfig) -> pd.DataFrame:
    """Figure 4b: traversal times over barrier_densities x barrier_widths, with the push-through
    threshold of the grown cluster (column push_through_threshold) and whether each barrier could
    be pushed through (pushable)."""
    table = pd.concat(
        [traversal_table(cfg.model, cfg.disc, cfg.tunnel, [s], cfg.barrier_widths)
         for s in track(cfg.barrier_densities, desc="barrier densities of the traversal grid")],
        ignore_index=True,
    )
    _, grown = grown_cluster(cfg)
    threshold = push_through_threshold(grown.profile, cfg.phi_max)
    table["push_through_threshold"] = threshold
    table["pushable"] = table["barrier_density"] <= threshold
    return table


def divergence_scans(cfg: MeanfieldConfig) -> pd.DataFrame:
    """Long integrations on a fine grid for the paper rows: traversal time against sigma0 at
    divergence_width (scan "density"), and against width at accuracy_density (scan "width")."""
    disc = DiscretisationParams(cfg.radius, cfg.divergence_n_cells, cfg.dt_time_units,
                                start_ramp_time_units=cfg.start_ramp_time_units,
                                implicit_diffusivity=cfg.implicit_diffusivity)
    tunnel = replace(cfg.tunnel, t_max_time_units=cfg.divergence_t_max_time_units)
    scans = {"density": (cfg.divergence_densities, [cfg.divergence_width]),
             "width": ([cfg.accuracy_density], cfg.divergence_widths)}
    return pd.concat(
        [traversal_table(cfg.model, disc, tunnel, densities, widths).assign(scan=scan)
         for scan, (densities, widths) in track(scans.items(), total=2, desc="divergence scans")],
        ignore_index=True,
    )


def _solve_time(model, disc, tunnel, density, width) -> tuple[float, float]:
    """Traversal time of one barrier and the CPU time (s, all threads) of computing it; CPU time
    is robust against other load on the machine."""
    start = time.process_time()
    result = traversal_times(model, disc, tunnel, [density], [width])
    return float(result.time_units[0]), time.process_time() - start


def accuracy_rows(cfg: MeanfieldConfig) -> list[dict]:
    """Traversal-time error against cost for the representative barrier (accuracy_density,
    accuracy_width), three knobs: grid cells N at the default step, and the time step dt on the
    default grid, both with the default scheme (graded start, end-of-step D, Richardson
    extrapolation in dt over ``dt_levels`` runs and in h as configured); and, for contrast, dt with
    every extrapolation off (first order). The reference is the default scheme on
    ``accuracy_reference_n_cells`` cells at half the smallest step. The defaults are marked; with
    ``coarsen_per_case`` the default grid is the one the barrier's case runs on
    (:func:`~tangle.meanfield.tunnel.case_cells`), and every solve here is on the grid it names.
    Rows for :func:`tangle.accuracy.accuracy_table`."""
    model, tunnel = cfg.model, replace(cfg.tunnel, coarsen_per_case=False)
    s, w = cfg.accuracy_density, cfg.accuracy_width
    n_default = case_cells(model, cfg.disc, cfg.tunnel, s, w)
    disc = replace(cfg.disc, n_cells=n_default)
    dts = sorted({*cfg.accuracy_dt_time_units, cfg.dt_time_units}, reverse=True)
    _solve_time(model, replace(disc, n_cells=40), tunnel, 0.0, 0.0)  # compile before timing
    ref_disc = replace(disc, n_cells=cfg.accuracy_reference_n_cells, dt_time_units=dts[-1] / 2)
    t_ref, _ = _solve_time(model, ref_disc, tunnel, s, w)
    plain = replace(tunnel, extrapolate_dt=False, extrapolate_h=False)
    common = {"panel": PANEL.format(s=s, w=w), "error_label": "relative error of traversal time",
              "cost_label": "CPU time per solve (s)"}
    note = (f"reference: default scheme, N = {cfg.accuracy_reference_n_cells}, dt = {dts[-1] / 2:g}: "
            f"t = {t_ref:.6g} time units")

    def row(knob, value, d, tun, default):
        t, cost = _solve_time(model, d, tun, s, w)
        error = abs(t - t_ref) / t_ref if math.isfinite(t) else math.nan
        return {**common, "knob": knob, "knob_value": value, "error": error, "cost": cost,
                "is_default": default, "note": note}

    solves = [(f"grid cells N (default scheme, dt = {cfg.dt_time_units:g})", n,
               replace(disc, n_cells=n), tunnel, n == n_default)
              for n in sorted({*cfg.accuracy_n_cells, n_default})]
    solves += [(f"time step dt (default scheme, N = {n_default})", dt,
                replace(disc, dt_time_units=dt), tunnel, dt == cfg.dt_time_units) for dt in dts]
    solves += [(f"time step dt, no extrapolation (N = {n_default})", dt,
                replace(disc, dt_time_units=dt), plain, False) for dt in dts]
    return [row(*solve) for solve in track(solves, desc="accuracy solves")]


def _loglog_slope(x, y) -> float:
    return float(np.polyfit(np.log(x), np.log(y), 1)[0])


def _push_blocked_row(cfg: MeanfieldConfig, push: pd.Series) -> Reproduced:
    h_push = cfg.push_radius / cfg.push_n_cells
    return judge(
        "fig4a_push_blocked", float(push["closest_approach"]), h_push,
        holds=bool(not push["passes_through"] and push["closest_approach"] > 0),
        note=f"closest centre distance (length units) of two clusters grown to {cfg.centre_fraction} "
             "phi_s at their centre; uncertainty: one push-grid cell")


def _tunnel_row(cfg: MeanfieldConfig, grid: pd.DataFrame, scans: pd.DataFrame) -> Reproduced:
    below = pd.concat([grid, scans])
    below = below[below["barrier_density"] < cfg.phi_max]
    long = scans[scans["barrier_density"] < cfg.phi_max]
    failed = long[long["status"] != "traversed"]
    lost = below[below["status"].isin(["underflow", "blocked"])]
    short = grid[(grid["status"] == "not_reached") & (grid["barrier_density"] < cfg.phi_max)]
    return judge(
        "fig4a_tunnel",
        f"{(long['status'] == 'traversed').sum()} of {len(long)} long-scan barriers traversed "
        f"(sigma0 up to {long['barrier_density'].max():g})",
        holds=failed.empty and lost.empty,
        note=f"{len(short)} Figure 4b grid barriers not traversed within t_max = "
             f"{cfg.t_max_time_units:g} (integration time, not a failure)")


def _divergence_row(cfg: MeanfieldConfig, scans: pd.DataFrame) -> Reproduced:
    """Local exponent d ln t / d ln(phi_max - sigma0) at the three densest traversed barriers."""
    dens = scans[(scans["scan"] == "density") & (scans["status"] == "traversed")]
    dens = dens.sort_values("barrier_density").tail(3)
    gap = cfg.phi_max - dens["barrier_density"].to_numpy()
    t = dens["traversal_time_units"].to_numpy()
    if len(dens) < 3 or not np.all(gap > 0):
        return not_reproduced("fig4b_diverges_sigma", "fewer than 3 traversed scan barriers")
    exponent = _loglog_slope(gap, t)
    spread = abs(_loglog_slope(gap[:2], t[:2]) - _loglog_slope(gap[1:], t[1:])) / 2
    lam = np.array([cfg.model.decay_length(s) for s in dens["barrier_density"]])
    slope_b = float(np.polyfit(1 / lam, t, 1)[0])
    return judge(
        "fig4b_diverges_sigma", exponent, spread,
        holds=bool(np.all(np.diff(t) > 0) and exponent < -0.25),
        note=f"t ~ (phi_max - sigma0)^exponent from sigma0 = "
             f"{', '.join(f'{s:g}' for s in dens['barrier_density'])} (w = {cfg.divergence_width:g}; "
             f"t = {', '.join(f'{x:.4g}' for x in t)} time units); mean-field expectation -1/2 "
             f"(t - t0 ~ w/lambda, slope dt/d(1/lambda) = {slope_b:.3g}); uncertainty: half the "
             "spread of the two local slopes")


def _width_row(cfg: MeanfieldConfig, scans: pd.DataFrame) -> Reproduced:
    """Traversal time against width: finite, and linear (slope, max relative residual)."""
    wid = scans[(scans["scan"] == "width") & (scans["barrier_width"] > 0)]
    if len(wid) < 3:
        return not_reproduced("fig4b_width", "fewer than 3 widths > 0 in the width scan")
    if not wid["status"].eq("traversed").all():
        return judge("fig4b_width", "not all width-scan barriers traversed", holds=False)
    w, t = wid["barrier_width"].to_numpy(), wid["traversal_time_units"].to_numpy()
    coef = np.polyfit(w, t, 1)
    resid = float(np.max(np.abs(np.polyval(coef, w) - t) / t))
    lam_w = cfg.model.decay_length(cfg.accuracy_density)
    return judge(
        "fig4b_width", float(coef[0]), holds=resid < 0.05,
        note=f"dt/dw (time units per unit width) at sigma0 = {cfg.accuracy_density:g}: finite and "
             f"linear for w up to {w.max():g} (max relative residual {resid:.2%}); "
             f"1/(K lambda) = {1 / (cfg.growth_rate * lam_w):.3g}")


def _gray_row(cfg: MeanfieldConfig, push: pd.Series) -> Reproduced:
    threshold = float(push["push_through_threshold"])
    shortfall = (1 - cfg.centre_fraction) * cfg.phi_s + 1e-9
    return judge(
        "fig4b_gray", threshold,
        holds=abs(threshold - (cfg.phi_max - cfg.phi_s)) <= shortfall,
        note=f"densest square barrier that can be pushed through the grown cluster, phi_max - "
             f"max(cluster); the paper's boundary phi_max - phi_s = {cfg.phi_max - cfg.phi_s:g} "
             f"(the cluster is grown to {cfg.centre_fraction} phi_s)")


def paper_rows(cfg: MeanfieldConfig, push_summary: pd.DataFrame, grid: pd.DataFrame,
               scans: pd.DataFrame) -> list[Reproduced]:
    """tangle's values for the paper's Figure 4a/4b statements, judged by :func:`tangle.paper.judge`.

    Parameters
    ----------
    cfg : MeanfieldConfig
    push_summary, grid, scans : DataFrame
        The tables of steps ``push`` (summary), ``traversal_grid`` and ``scans``.
    """
    push = push_summary.iloc[0]
    return [_push_blocked_row(cfg, push), _tunnel_row(cfg, grid, scans), _divergence_row(cfg, scans),
            _width_row(cfg, scans), _gray_row(cfg, push)]
