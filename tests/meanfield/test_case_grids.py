"""Each traversal case on the coarsest grid that resolves it (TunnelParams.coarsen_per_case)."""

import math
from dataclasses import replace

import numpy as np
import pytest

from tangle.meanfield import DiscretisationParams, ModelParams, TunnelParams, case_cells, traversal_times

MODEL = ModelParams()
DISC = DiscretisationParams(2.5, 1000, 0.08, start_ramp_time_units=1.0, implicit_diffusivity=True)
TUNNEL = TunnelParams(t_max_time_units=120.0, extrapolate_dt=True, dt_levels=3, extrapolate_h=True,
                      coarsen_per_case=True)
DENSITIES = [0.2, 0.45, 0.49]


def qualifies(n: int, density: float, width: float, tunnel: TunnelParams) -> bool:
    """The rule of case_cells restated point by point: even, every length resolved by
    min_cells_per_decay_length cells, two cells across the barrier, faces on the half grid."""
    h = DISC.radius / n
    decay = MODEL.decay_length(density) if density > 0 and width > 0 else math.inf
    front = math.sqrt(MODEL.diffusivity / MODEL.growth_rate)
    faces = [tunnel.seed.radius, tunnel.barrier_centre - width / 2, tunnel.barrier_centre + width / 2]
    on_half_grid = all(abs(f / (2 * h) - round(f / (2 * h))) < 1e-6 for f in faces)
    return (n % 2 == 0 and min(decay, front) / h >= tunnel.min_cells_per_decay_length
            and (width == 0 or width >= 2 * h) and on_half_grid)


@pytest.mark.parametrize("density", [0.0, 0.2, 0.35, 0.45, 0.49, 0.499])
@pytest.mark.parametrize("width", [0.1, 0.3, 0.6])
def test_case_grid_is_the_coarsest_that_resolves_the_case(density, width):
    """Against a scan of every grid up to the finest; a case no coarser grid resolves (0.499 needs
    about 1820 cells) keeps the finest."""
    found = case_cells(MODEL, DISC, TUNNEL, density, width)
    coarsest = next((n for n in range(3, DISC.n_cells) if qualifies(n, density, width, TUNNEL)),
                    DISC.n_cells)
    assert found == coarsest
    assert case_cells(MODEL, DISC, replace(TUNNEL, coarsen_per_case=False), density, width) == DISC.n_cells


def test_more_cells_per_length_give_finer_case_grids():
    strict = replace(TUNNEL, min_cells_per_decay_length=8.0)
    for density in DENSITIES:
        assert case_cells(MODEL, DISC, strict, density, 0.3) > case_cells(MODEL, DISC, TUNNEL, density, 0.3)


def test_coarsened_cases_equal_runs_on_their_own_grids():
    """Bit for bit: grouping the cases by grid changes nothing in any case's runs."""
    mixed = traversal_times(MODEL, DISC, TUNNEL, DENSITIES, [0.3])
    assert len(set(mixed.n_cells.tolist())) == 3 and mixed.n_cells.max() < DISC.n_cells
    for c, density in enumerate(DENSITIES):
        alone = traversal_times(MODEL, replace(DISC, n_cells=int(mixed.n_cells[c])),
                                replace(TUNNEL, coarsen_per_case=False), [density], [0.3])
        assert mixed.time_units[c] == alone.time_units[0]
        assert mixed.n_steps[c] == alone.n_steps[0] and mixed.status[c] == alone.status[0]


def test_statuses_of_different_grids_keep_their_names():
    short = replace(TUNNEL, t_max_time_units=30.0)  # 0.2 crosses near t = 19, 0.49 near t = 72
    result = traversal_times(MODEL, DISC, short, [0.2, 0.49], [0.3])
    assert result.status == ["traversed", "not_reached"]
    assert math.isinf(result.time_units[1])


def test_coarsened_times_stay_within_a_tenth_of_a_percent_of_the_finest_grid_at_a_fraction_of_the_cost():
    coarse = traversal_times(MODEL, DISC, TUNNEL, DENSITIES, [0.1, 0.3])
    fine = traversal_times(MODEL, DISC, replace(TUNNEL, coarsen_per_case=False), DENSITIES, [0.1, 0.3])
    assert np.max(np.abs(coarse.time_units - fine.time_units) / fine.time_units) < 1e-3
    work = (coarse.n_cells * coarse.n_steps).sum() / (fine.n_cells * fine.n_steps).sum()
    assert work < 0.5
