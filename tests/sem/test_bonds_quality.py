"""Bond model, optimal branching, branches, and the quality metrics against references."""

import itertools

import networkx as nx
import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tangle.sem.bonds import BondModel, BoostedTrees, Logistic, branches, optimal_bonds
from tangle.sem.quality import adjusted_rand_index, average_precision, match_cells, partition_scores


def test_logistic_recovers_known_coefficients():
    rng = np.random.default_rng(4)
    x = rng.normal(size=(20_000, 2))
    t = 1.5 * x[:, 0] - 2.0 * x[:, 1] + 0.5
    y = rng.random(20_000) < 1 / (1 + np.exp(-t))
    table = pd.DataFrame({"f0": x[:, 0], "f1": x[:, 1]})
    m = Logistic.fit(table, y, ("f0", "f1"), l2=1e-3)
    coef = np.asarray(m.coef) / np.asarray(m.scale)
    intercept = m.intercept - float(np.sum(coef * np.asarray(m.mean)))
    np.testing.assert_allclose(coef, [1.5, -2.0], atol=0.08)
    assert intercept == pytest.approx(0.5, abs=0.06)
    np.testing.assert_allclose(m.log_odds(table), t, atol=0.25)


def test_logistic_log_odds_have_the_same_bits_on_any_blas_thread_count():
    """Bond weights must not depend on the job's threads (a one-job and a fanned-out run gave one
    bond weight a different last bit at 1024^3 through BLAS's threaded matrix product): the log
    odds are row sums in feature order, as a plain-Python twin adds them, whatever the threads."""
    from threadpoolctl import threadpool_limits

    rng = np.random.default_rng(7)
    names = tuple(f"f{j}" for j in range(5))
    table = pd.DataFrame(rng.normal(size=(300_001, 5)) * 10.0 ** rng.integers(-3, 4, 5), columns=names)
    m = Logistic(names, tuple(rng.normal(size=5)), tuple(rng.uniform(0.5, 2, 5)), tuple(rng.normal(size=5)),
                 0.3)
    got = {}
    for n in (1, 2):
        with threadpool_limits(limits=n):
            got[n] = m.log_odds(table)
    np.testing.assert_array_equal(got[1], got[2])
    x = table.to_numpy()
    for i in [*rng.integers(0, len(x), 200), *range(len(x) - 50, len(x))]:
        twin = 0.0
        for j in range(5):
            twin += (x[i, j] - m.mean[j]) / m.scale[j] * m.coef[j]
        assert got[1][i] == twin + m.intercept


def test_logistic_rejects_one_class():
    table = pd.DataFrame({"f": [0.0, 1.0]})
    with pytest.raises(ValueError, match="both classes"):
        Logistic.fit(table, [1, 1], ("f",))


def _brute_force_branching(edges):
    """Best total weight over all edge subsets that form a branching (numpy/itertools reference)."""
    best = 0.0
    pos = [e for e in edges if e[2] > 0]
    for k in range(len(pos) + 1):
        for subset in itertools.combinations(pos, k):
            g = nx.DiGraph()
            g.add_weighted_edges_from(subset)
            if all(d <= 1 for _, d in g.in_degree()) and nx.is_directed_acyclic_graph(g):
                best = max(best, sum(w for _, _, w in subset))
    return best


@given(st.integers(0, 10_000))
@settings(max_examples=25, deadline=None)
def test_optimal_bonds_is_the_best_branching(seed):
    rng = np.random.default_rng(seed)
    n = 5
    pairs = [(a, b) for a in range(1, n + 1) for b in range(1, n + 1) if a != b]
    chosen = [pairs[i] for i in rng.choice(len(pairs), size=7, replace=False)]
    edges = pd.DataFrame(
        {
            "mother": [a for a, _ in chosen],
            "child": [b for _, b in chosen],
            "weight": rng.normal(0.5, 1.0, len(chosen)),
        }
    )
    bonds = optimal_bonds(edges)
    assert bonds.child.is_unique  # at most one mother per cell
    g = nx.DiGraph(list(zip(bonds.mother, bonds.child, strict=True)))
    assert nx.is_directed_acyclic_graph(g)
    assert bonds.weight.sum() == pytest.approx(
        _brute_force_branching(list(edges.itertuples(index=False, name=None))), abs=1e-9
    )
    b = branches(n, bonds)
    assert b.max() + 1 == n - len(bonds)  # a forest: components = nodes - edges


def _xor_table(n, seed):
    """Bonded where two features share a sign: an interaction no logistic model can follow."""
    rng = np.random.default_rng(seed)
    x = rng.uniform(-1, 1, (n, 2))
    return pd.DataFrame({"a": np.arange(n), "b": np.arange(n) + n, "f0": x[:, 0], "f1": x[:, 1]}), (
        x[:, 0] * x[:, 1] > 0
    )


def test_boosted_trees_follow_an_interaction_a_logistic_cannot():
    table, y = _xor_table(4000, 1)
    test, y_test = _xor_table(2000, 2)
    trees = BoostedTrees.fit(table, y, ("f0", "f1"))
    linear = Logistic.fit(table, y, ("f0", "f1"))
    assert np.mean((trees.log_odds(test) > 0) == y_test) > 0.95
    assert np.mean((linear.log_odds(test) > 0) == y_test) < 0.65
    # a function of the data alone
    again = BoostedTrees.fit(table, y, ("f0", "f1"))
    np.testing.assert_array_equal(again.log_odds(test), trees.log_odds(test))


def test_bond_model_round_trip(tmp_path):
    table, y = _xor_table(500, 3)
    table["g"] = 0.0
    model = BondModel(BoostedTrees.fit(table, y, ("f0", "f1")), Logistic(("g",), (0.0,), (1.0,), (1.0,), 0.0))
    model.save(tmp_path / "m.pkl")
    loaded = BondModel.load(tmp_path / "m.pkl")
    w = model.edge_weights(table)
    pd.testing.assert_frame_equal(loaded.edge_weights(table), w)
    # p_dir = 0.5 both ways: both directions weigh logit(p_pair)
    np.testing.assert_allclose(w.weight[: len(table)], model.pair.log_odds(table))
    np.testing.assert_allclose(w.weight[len(table) :], model.pair.log_odds(table))
    with pytest.raises(FileNotFoundError):
        BondModel.load(tmp_path / "none.pkl")
    (tmp_path / "bad.pkl").write_text("not a model")
    with pytest.raises(ValueError, match="not a tangle bond model"):
        BondModel.load(tmp_path / "bad.pkl")


def _ari_reference(a, b):
    """ARI by explicit pair counting (Hubert and Arabie)."""
    n = len(a)
    same_a = np.array([[a[i] == a[j] for j in range(n)] for i in range(n)])
    same_b = np.array([[b[i] == b[j] for j in range(n)] for i in range(n)])
    iu = np.triu_indices(n, 1)
    both = np.sum(same_a[iu] & same_b[iu])
    sa, sb, total = same_a[iu].sum(), same_b[iu].sum(), len(iu[0])
    expected = sa * sb / total
    top = 0.5 * (sa + sb) - expected
    return 1.0 if top == 0 else (both - expected) / top


@given(st.lists(st.integers(0, 4), min_size=2, max_size=25), st.integers(0, 1000))
@settings(max_examples=60, deadline=None)
def test_ari_matches_pair_counting(a, seed):
    rng = np.random.default_rng(seed)
    b = rng.integers(0, 4, len(a))
    assert adjusted_rand_index(np.array(a), b) == pytest.approx(_ari_reference(a, list(b)), abs=1e-12)
    perm = rng.permutation(5)
    assert adjusted_rand_index(np.array(a), perm[np.array(a)]) == pytest.approx(1.0)


def test_average_precision_and_matching():
    truth = np.zeros((10, 10, 10), np.int32)
    truth[:5] = 1
    truth[5:] = 2
    assert average_precision(truth, truth, 1)[0] == 1.0
    merged = (truth > 0).astype(np.int32)
    ap, tp, fp, fn = average_precision(truth, merged, 1)
    assert (tp, fp, fn) == (0, 1, 2) and ap == 0.0
    m = match_cells(truth, merged)
    assert m.iou.iloc[0] == pytest.approx(0.5)


def test_partition_scores_leave_out_slivers_and_count_exact_branches():
    """True cells 1-2-3 bonded (3 a sliver below the voxel floor) and 4-5 bonded; 6 alone. The
    sliver is left out, so {1, 2} must come out as one branch; a prediction splitting 4 from 5
    recovers two of the three true branches exactly."""
    cells = pd.DataFrame({"label": [1, 2, 3, 4, 5, 6], "voxels": [900, 800, 20, 700, 600, 500]})
    bonds = pd.DataFrame({"mother": [0, 1, 3], "daughter": [1, 2, 4], "broken": [False, False, False]})
    match = pd.DataFrame({"label": [1, 2, 3, 4, 5], "true_label": [1, 2, 4, 5, 6], "iou": 0.9})
    right = partition_scores(cells, bonds, match, np.array([0, 0, 1, 1, 2]), 100)
    assert right["branches_true"] == 3 and right["branches_exact_share"] == 1.0 and right["ari"] == 1.0
    split = partition_scores(cells, bonds, match, np.array([0, 0, 1, 2, 3]), 100)
    assert split["branches_exact_share"] == pytest.approx(2 / 3) and split["ari"] < 1.0
    # with the sliver counted (floor 10 voxels), {1, 2, 3} cannot be recovered: 3 has no prediction
    strict = partition_scores(cells, bonds, match, np.array([0, 0, 1, 1, 2]), 10)
    assert strict["branches_exact_share"] == pytest.approx(2 / 3)
