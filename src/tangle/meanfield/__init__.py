"""The radial mean-field model of growth through barriers (equation 1; Figure 4a, 4b).

Modules: :mod:`~tangle.meanfield.model` (parameters, closed forms), :mod:`~tangle.meanfield.grid`
(finite volumes in r), :mod:`~tangle.meanfield.solver` (the bounded time integrator, kernels in
:mod:`~tangle.meanfield._kernels`), :mod:`~tangle.meanfield.growth` (growing clusters and barriers),
:mod:`~tangle.meanfield.push` (scenario "push"), :mod:`~tangle.meanfield.tunnel` (scenario "tunnel",
traversal times), :mod:`~tangle.meanfield.study` (the workflow's Figure 4, accuracy and paper-row
studies from the ``meanfield`` config section).
"""

from tangle.meanfield.grid import RadialGrid
from tangle.meanfield.growth import Grown, Seed, grow
from tangle.meanfield.model import Model
from tangle.meanfield.push import Push, closest_approach, push_through_threshold
from tangle.meanfield.solver import BoundError, Discretisation, Probe, Solution, integrate
from tangle.meanfield.tunnel import (
    ResolutionWarning,
    Tunnel,
    grow_through,
    resolution,
    step_barrier,
    traversal_table,
)

__all__ = [
    "BoundError",
    "Discretisation",
    "Grown",
    "Model",
    "Probe",
    "Push",
    "RadialGrid",
    "ResolutionWarning",
    "Seed",
    "Solution",
    "Tunnel",
    "closest_approach",
    "grow",
    "grow_through",
    "integrate",
    "push_through_threshold",
    "resolution",
    "step_barrier",
    "traversal_table",
]
