"""Growing a cluster (a ball at r = 0) or a barrier (a shell around r = centre) from a compact seed
until its density at the seed's centre reaches a fraction of phi_s.

Seeds have compact support: a Gaussian seed's tail would already sit beyond any barrier and grow
there at rate K, hiding the barrier's effect.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tangle.meanfield.grid import RadialGrid
from tangle.meanfield.model import Model
from tangle.meanfield.solver import Discretisation, Probe, integrate


@dataclass(frozen=True)
class Seed:
    """A uniform seed of ``density`` within ``radius`` (length units) of its centre: a ball when
    centred at r = 0, the shell |r - centre| <= radius otherwise."""

    radius: float = 0.05
    density: float = 0.01

    def __post_init__(self):
        if not (
            isinstance(self.radius, (int, float)) and math.isfinite(self.radius) and self.radius > 0
        ):
            raise ValueError(f"seed radius must be a finite number > 0, got {self.radius!r}")
        if not (isinstance(self.density, (int, float)) and 0 < self.density <= 1):
            raise ValueError(f"seed density must be in (0, 1], got {self.density!r}")

    def profile(self, grid: RadialGrid, centre: float = 0.0) -> np.ndarray:
        """Cell averages of the seed centred at radius ``centre`` (length units)."""
        return self.density * grid.shell_average(
            max(centre - self.radius, 0.0), min(centre + self.radius, grid.radius)
        )


@dataclass(frozen=True)
class Grown:
    """A grown field: its profile (n_cells), the time it took (time_units), and snapshots
    (n_snaps, n_cells) at ``snapshot_times``."""

    profile: np.ndarray
    time_units: float
    snapshot_times: np.ndarray
    snapshots: np.ndarray


def grow(
    model: Model,
    disc: Discretisation,
    seed: Seed,
    centre: float = 0.0,
    centre_fraction: float = 0.999,
    t_limit_time_units: float = 1000.0,
    n_snapshots: int = 0,
) -> Grown:
    """Grow ``seed`` at ``centre`` in free space until its density at the centre first reaches
    ``centre_fraction`` * phi_s (logistic growth only approaches phi_s); ``n_snapshots`` evenly
    spaced snapshots are taken by rerunning to the growth time."""
    if not 0 < centre_fraction < 1:
        raise ValueError(f"centre_fraction must be in (0, 1), got {centre_fraction!r}")
    if seed.density >= centre_fraction * model.phi_s:
        raise ValueError(f"seed density {seed.density} already reaches centre_fraction * phi_s")
    grid = disc.grid
    rho0 = seed.profile(grid, centre)[None, :]
    probe = Probe(
        field=0,
        r=min(max(centre, 0.0), grid.radius),
        threshold=centre_fraction * model.phi_s,
        stop=True,
    )
    run = integrate(model, disc, rho0, t_limit_time_units, probe=probe)
    if not math.isfinite(run.crossing_time):
        raise RuntimeError(
            f"the seed did not reach {centre_fraction} phi_s at its centre within "
            f"t_limit_time_units={t_limit_time_units}"
        )
    times = np.linspace(0.0, run.time_reached, n_snapshots) if n_snapshots else np.empty(0)
    if n_snapshots:
        snaps = integrate(model, disc, rho0, run.time_reached, snapshot_times=times).snapshots[:, 0]
    else:
        snaps = np.empty((0, grid.n_cells))
    return Grown(
        profile=run.rho[0].copy(),
        time_units=run.time_reached,
        snapshot_times=times,
        snapshots=snaps,
    )
