"""The growth kernels against plain-Python twins, and the split kernel against frozen outputs.

``data/growth_frozen_bc01e1b.npz`` holds trees grown by the 16-parameter ``grow_kernel`` of commit
bc01e1b (before it was split into named steps) on fixed seeds: walls and trees as obstacles, every
rule, with and without a tip cap, and one free default tree. The split kernel must reproduce them
bit for bit.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from porous.twins import Splitmix, tilt

from tangle.rng import kernel_seed
from tangle.trees import kernels_growth as kg
from tangle.trees.growth import GrowthParams, PointObstacle, grow_tree, tree_obstacle

FROZEN = Path(__file__).parent / "data" / "growth_frozen_bc01e1b.npz"


def _wall(x0=5.5, half=30.0, spacing=1.0):
    g = np.arange(-half, half + spacing / 2, spacing)
    yy, zz = np.meshgrid(g, g)
    return np.column_stack([np.full(yy.size, x0), yy.ravel(), zz.ravel()])


def _frozen_cases():
    """The cases of the frozen file, exactly as they were grown (names, parameters, obstacles)."""
    cases = []
    for rule in ("deflect90", "die", "deflect45"):
        for cap in (0, 10):
            cases.append((f"wall_{rule}_cap{cap}", dict(branch_length_diameters=2.0, diameter_units=2.0,
                          n_branchings=3, branching_angle_deg=60.0, rule=rule, max_tips=cap), "wall"))
        cases.append((f"tree_{rule}", dict(n_branchings=3, rule=rule), "tree"))
    cases.append(("free_default", {}, None))
    return cases


@pytest.mark.parametrize(("name", "kw", "obstacle"), _frozen_cases(), ids=lambda c: str(c)[:24])
def test_split_kernel_is_bit_identical_to_the_frozen_kernel(name, kw, obstacle):
    frozen = np.load(FROZEN)
    p = GrowthParams(**kw)
    if obstacle == "wall":
        obs, start = PointObstacle(_wall(), p.contact_units), [0.0, 0.3, -0.2]
    elif obstacle == "tree":
        first = grow_tree(p, [0, 0, 0], kernel_seed(20240611, "frozen-first", name))
        obs, start = tree_obstacle(first), [12.0, 9.0, -7.0]
    else:
        obs, start = None, [0.0, 0.0, 0.0]
    tree = grow_tree(p, start, kernel_seed(20240611, "frozen", name), obs)
    np.testing.assert_array_equal(tree.centreline, frozen[f"{name}__centreline"])
    np.testing.assert_array_equal(tree.directions, frozen[f"{name}__directions"])
    np.testing.assert_array_equal(tree.generation, frozen[f"{name}__generation"])
    assert [tree.n_rejected, tree.n_died] == frozen[f"{name}__counts"].tolist()


def _splitmix_reference(seed, n):
    rng = Splitmix(seed)
    return [rng.next() for _ in range(n)]


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**64 - 1))
def test_splitmix_equals_python_integers(seed):
    state = np.array([seed], dtype=np.uint64)
    assert [kg.splitmix_next(state) for _ in range(5)] == _splitmix_reference(seed, 5)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(*[st.floats(-5, 5)] * 3), min_size=1, max_size=30), st.floats(0.3, 3.0))
def test_point_hash_buckets_every_point_in_its_cell(pts, cell):
    pts = np.array(pts, dtype=float)
    h = kg.point_hash(pts, cell)
    assert sorted(h.order.tolist()) == list(range(len(pts)))
    assert h.cell_start[-1] == len(pts) and np.all(np.diff(h.cell_start) >= 0)
    for c in range(len(h.cell_start) - 1):
        for i in h.order[h.cell_start[c]:h.cell_start[c + 1]]:
            ix, iy, iz = ((pts[i] - h.origin) / cell).astype(int)
            assert (ix * h.dims[1] + iy) * h.dims[2] + iz == c
    np.testing.assert_array_equal(h.origin, pts.min(axis=0))


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(*[st.floats(-5, 5)] * 3), min_size=0, max_size=40),
       st.tuples(*[st.floats(-7, 7)] * 3), st.floats(0.1, 2.0))
def test_point_hits_equals_brute_force(pts, q, contact):
    pts = np.array(pts, dtype=float).reshape(-1, 3)
    h = kg.point_hash(np.ascontiguousarray(pts), 2.0)
    brute = bool(len(pts)) and bool((np.linalg.norm(pts - np.array(q), axis=1) < contact).any())
    assert kg.point_hits(q[0], q[1], q[2], h, contact) == brute


@settings(max_examples=50, deadline=None)
@given(st.tuples(*[st.floats(-1, 1)] * 3).filter(lambda v: np.linalg.norm(v) > 0.1),
       st.floats(0, math.pi), st.floats(0, 2 * math.pi))
def test_tilt_equals_reference_and_keeps_the_angle(v, angle, phi):
    u = np.array(v) / np.linalg.norm(v)
    got = np.array(kg.tilt(*u, math.cos(angle), math.sin(angle), phi))
    np.testing.assert_allclose(got, tilt(u, math.cos(angle), math.sin(angle), phi), atol=1e-12)
    assert got @ u == pytest.approx(math.cos(angle), abs=1e-9)
    e = np.array(kg.orthonormal_pair(*u))
    np.testing.assert_allclose([e[:3] @ u, e[3:] @ u, e[:3] @ e[3:]], 0, atol=1e-12)


def _tips(rows):
    p = np.array([r[0] for r in rows], float)
    u = np.array([r[1] for r in rows], float)
    g = np.array([r[2] for r in rows], dtype=np.int64)
    pad = lambda a: np.concatenate([a, np.zeros((2 * len(a), *a.shape[1:]), a.dtype)])  # noqa: E731
    return kg.Tips(pad(p), pad(u), pad(g))


def test_split_and_prune_equal_their_python_statement():
    rows = [([0, 0, 0], [1, 0, 0], 0), ([1, 2, 3], [0, 0, -1], 2), ([5, 5, 5], [0, 1, 0], 1)]
    rules = GrowthParams(branching_angle_deg=70.0).kernel_rules()
    tips, state = _tips(rows), np.array([99], dtype=np.uint64)
    live = kg.split_tips(tips, 3, rules, state)
    assert live == 6
    phis = [2 * math.pi * x for x in _splitmix_reference(99, 3)]
    h = math.radians(35.0)
    for t, (p, u, g) in enumerate(rows):
        u = np.array(u, float)
        np.testing.assert_allclose(tips.direction[t], tilt(u, math.cos(h), math.sin(h), phis[t]))
        np.testing.assert_allclose(tips.direction[3 + t],
                                   tilt(u, math.cos(h), math.sin(h), phis[t] + math.pi))
        np.testing.assert_array_equal(tips.position[3 + t], p)
        assert tips.generation[t] == tips.generation[3 + t] == g + 1
    expected = _prune_reference([tuple(r) for r in tips.position[:6]], 4, 7)
    live = kg.prune_tips(tips, 6, 4, np.array([7], dtype=np.uint64))
    assert live == 4
    assert [tuple(r) for r in tips.position[:4]] == expected


def _prune_reference(rows, max_tips, seed):
    """The pruning stated in Python: replace a uniformly drawn live tip by the last live one."""
    rows, draws = list(rows), iter(_splitmix_reference(seed, len(rows)))
    while len(rows) > max_tips:
        k = int(next(draws) * len(rows))
        rows[k] = rows[-1]
        rows.pop()
    return rows


def test_advance_tips_counts_and_deflects_at_a_wall():
    p = GrowthParams(branch_length_diameters=2.0, diameter_units=2.0, n_branchings=1)
    rules = p.kernel_rules()
    # one tip heading at a wall 1.5 units ahead (contact at 2 units): rejected and deflected;
    # one heading away: deposited
    tips = _tips([([0, 0, 0], [1, 0, 0], 0), ([0, 0, 0], [-1, 0, 0], 0)])
    hashed = kg.point_hash(np.ascontiguousarray(_wall(x0=2.5, half=5.0)), 2.0)
    out = kg.Deposits(np.zeros((4, 3)), np.zeros((4, 3)), np.zeros(4, dtype=np.int64))
    state = np.array([3], dtype=np.uint64)
    counts = kg.advance_tips(tips, kg.Counts(2, 0, 0, 0), out, rules, hashed, state)
    assert counts == kg.Counts(2, 1, 1, 0)
    np.testing.assert_array_equal(out.position[0], [-1, 0, 0])
    np.testing.assert_allclose(tips.position[0], [0.5, 0, 0])  # proposal 1, retreat 0.5
    assert abs(tips.direction[0] @ [1, 0, 0]) < 1e-12  # turned by 90 degrees
    phi = 2 * math.pi * _splitmix_reference(3, 1)[0]
    np.testing.assert_allclose(tips.direction[0], tilt(np.array([1.0, 0, 0]), 0.0, 1.0, phi))
