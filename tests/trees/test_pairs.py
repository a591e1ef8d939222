"""Tree pairs: seeding rules, determinism, and the growth-time (B) prefix property."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from tangle.trees.growth import GrowthParams, tree_obstacle
from tangle.trees.pairs import apart_pair, centre_distance, nearby_pair, phase_pair

P = GrowthParams(n_branchings=3)


def test_nearby_seed_is_at_distance_and_free():
    first, second, redraws = nearby_pair(P, 5, 0, seed_distance_units=20.0)
    seed_point = second.centreline[0] - second.directions[0]  # first deposit is 1 unit out
    assert np.linalg.norm(seed_point - first.centre_of_mass()) == pytest.approx(20.0, abs=1e-9)
    assert not tree_obstacle(first).hits(seed_point, P.contact_units)
    assert redraws >= 0
    assert second.n_rejected > 0  # seeded inside the first tree's reach: tips deflect


def test_nearby_deterministic_and_replicates_differ():
    a = nearby_pair(P, 5, 3)
    b = nearby_pair(P, 5, 3)
    c = nearby_pair(P, 5, 4)
    np.testing.assert_array_equal(a[1].centreline, b[1].centreline)
    assert centre_distance(a[0], a[1]) != centre_distance(c[0], c[1])


def test_apart_pair_trees_independent():
    a, b = apart_pair(P, 1, 0)
    assert not np.array_equal(a.centreline, b.centreline)
    np.testing.assert_allclose(a.centreline[:6], b.centreline[:6])  # both start at the origin


def test_phase_pair_b_is_growth_time():
    cell = replace(P, branch_length_diameters=3.0, branching_angle_deg=90.0)
    f3, s3 = phase_pair(replace(cell, n_branchings=3), 2, 7)
    f4, s4 = phase_pair(replace(cell, n_branchings=4), 2, 7)
    np.testing.assert_array_equal(f3.centreline, f4.centreline)
    assert len(s4.centreline) > len(s3.centreline)
    np.testing.assert_array_equal(s4.centreline[:len(s3.centreline)], s3.centreline)
    seed = s3.centreline[0] - s3.directions[0]
    assert np.linalg.norm(seed - f3.centre_of_mass()) == pytest.approx(f3.r_max(), rel=1e-12)


def test_negative_seed_distance_rejected():
    with pytest.raises(ValueError, match="seed_distance_units"):
        nearby_pair(P, 1, 0, seed_distance_units=-1.0)
