"""Ensemble tables of tree experiments that need growth only: grown-nearby distances, example trees.

Each function takes the global seed and a range of replicate indices, so a job block writes exactly
the rows the full ensemble would have for those replicates. Lengths in simulation units.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pandas as pd

from tangle.rng import kernel_seed
from tangle.trees.growth import GrowthParams, Tree, grow_tree
from tangle.trees.pairs import centre_distance, nearby_pair


def check_replicates(start: int, stop: int) -> range:
    """``range(start, stop)`` after checking 0 <= start <= stop."""
    for name, v in (("replicate_start", start), ("replicate_stop", stop)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)):
            raise TypeError(f"{name}={v!r}; must be an integer")
    if not 0 <= start <= stop:
        raise ValueError(f"replicates [{start}, {stop}) must satisfy 0 <= start <= stop")
    return range(int(start), int(stop))


def nearby_table(params: GrowthParams, seed: int, start: int, stop: int,
                 seed_distance_units: float) -> pd.DataFrame:
    """Grown-nearby pairs (Figure 3c, 3d 'G'; Figure S3 per rule): one row per replicate."""
    rows = []
    for r in check_replicates(start, stop):
        first, second, redraws = nearby_pair(params, seed, r, seed_distance_units)
        rows.append(dict(rule=params.rule, replicate=r,
                         distance_units=centre_distance(first, second), seed_redraws=redraws,
                         rejected_steps=second.n_rejected, first_diameter_units=first.diameter(),
                         died_tips=second.n_died, second_points=len(second.centreline)))
    return pd.DataFrame(rows, columns=["rule", "replicate", "distance_units", "seed_redraws",
                                       "rejected_steps", "first_diameter_units", "died_tips",
                                       "second_points"])


def tree_points_table(trees: dict[str, Tree], every: int = 1) -> pd.DataFrame:
    """Centreline points of named trees for 3D renders: columns label, x, y, z, generation.

    ``every`` keeps every n-th point (renders need no more); the tube diameter is in the label's
    parameters, not repeated per row.
    """
    if every < 1:
        raise ValueError(f"every={every}; must be >= 1")
    parts = []
    for label, t in trees.items():
        c = t.centreline[::every]
        parts.append(pd.DataFrame(dict(label=label, x=c[:, 0], y=c[:, 1], z=c[:, 2],
                                       generation=t.generation[::every])))
    return pd.concat(parts, ignore_index=True)


def example_trees(params: GrowthParams, seed: int, lambdas, thetas_deg) -> dict[str, Tree]:
    """Figure 3e: one tree per Lambda (at the default theta), one per theta (default Lambda)."""
    out = {}
    for lam in lambdas:
        p = replace(params, branch_length_diameters=float(lam))
        out[f"Lambda={lam:g}, theta={params.branching_angle_deg:g} deg"] = grow_tree(
            p, np.zeros(3), kernel_seed(seed, "trees_examples", float(lam), "lambda"))
    for th in thetas_deg:
        p = replace(params, branching_angle_deg=float(th))
        out[f"Lambda={params.branch_length_diameters:g}, theta={th:g} deg"] = grow_tree(
            p, np.zeros(3), kernel_seed(seed, "trees_examples", float(th), "theta"))
    return out


def growth_stages(first: Tree, second: Tree, stages) -> dict[str, Tree]:
    """Figure 3c: the first tree, and the second truncated after each generation in ``stages``."""
    out = {"first tree": first}
    for g in stages:
        keep = second.generation <= g
        out[f"second tree, generation <= {g}"] = Tree(
            second.centreline[keep], second.directions[keep], second.generation[keep],
            second.params, second.n_rejected, second.n_died)
    return out
