"""The radial mean-field model of growth through barriers (equation 1; Figure 4a, 4b).

Modules: :mod:`~tangle.meanfield.model` (parameters, closed forms), :mod:`~tangle.meanfield.grid`
(finite volumes in r), :mod:`~tangle.meanfield.solver` (the bounded time integrator, kernels in
:mod:`~tangle.meanfield.kernels_radial`), :mod:`~tangle.meanfield.growth` (growing clusters and
barriers), :mod:`~tangle.meanfield.push` (scenario "push"), :mod:`~tangle.meanfield.tunnel`
(scenario "tunnel", traversal times).

Example
-------
>>> from tangle.meanfield import DiscretisationParams, ModelParams, TunnelParams, traversal_times
>>> disc = DiscretisationParams(radius=2.5, n_cells=400, dt_time_units=0.04,
...                             start_ramp_time_units=1.0)
>>> tunnel = TunnelParams(extrapolate_dt=True, dt_levels=3, extrapolate_h=True)
>>> t = traversal_times(ModelParams(), disc, tunnel, [0.45], [0.3]).time_units[0]
>>> round(float(t), 2)  # the converged value is 27.5301
27.53
"""

from tangle.meanfield.grid import RadialGrid
from tangle.meanfield.growth import Grown, SeedParams, grow
from tangle.meanfield.model import ModelParams
from tangle.meanfield.push import Push, closest_approach, push_through_threshold
from tangle.meanfield.solver import (
    BoundError,
    DiscretisationParams,
    ProbeParams,
    Solution,
    integrate,
)
from tangle.meanfield.tunnel import (
    STATUSES,
    ResolutionWarning,
    TraversalTimes,
    TunnelParams,
    case_cells,
    grow_through,
    resolution,
    step_barrier,
    traversal_table,
    traversal_times,
)

__all__ = [
    "STATUSES",
    "BoundError",
    "DiscretisationParams",
    "Grown",
    "ModelParams",
    "ProbeParams",
    "Push",
    "RadialGrid",
    "ResolutionWarning",
    "SeedParams",
    "Solution",
    "TraversalTimes",
    "TunnelParams",
    "case_cells",
    "closest_approach",
    "grow",
    "grow_through",
    "integrate",
    "push_through_threshold",
    "resolution",
    "step_barrier",
    "traversal_table",
    "traversal_times",
]
