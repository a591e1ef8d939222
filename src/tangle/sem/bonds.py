"""Mother-daughter bonds from scored contacts.

Two models, both fitted on synthetic ground truth (never by hand): ``pair`` (gradient-boosted
trees) gives the probability that a contact is an intact bond (symmetric features), ``direction``
(logistic) the probability that its first cell is the mother. A directed edge a -> b weighs
``logit(p_pair) + log(2 p_dir)``; the maximum-weight branching (Edmonds) over edges of positive
weight gives every cell at most one mother and makes the bonds a forest. Branches are the
connected components of that forest.
"""

from __future__ import annotations

import pickle
from dataclasses import dataclass
from pathlib import Path

import networkx as nx
import numpy as np
import pandas as pd
import sklearn
from scipy.optimize import minimize
from sklearn.ensemble import HistGradientBoostingClassifier

from tangle.sem.branching import maximum_branching
from tangle.sem.contacts import DIRECTION_FEATURES, PAIR_FEATURES


@dataclass(frozen=True)
class Logistic:
    """L2-regularised logistic regression on standardised features."""

    features: tuple[str, ...]
    mean: tuple[float, ...]
    scale: tuple[float, ...]
    coef: tuple[float, ...]
    intercept: float

    def __post_init__(self):
        k = len(self.features)
        if not (len(self.mean) == len(self.scale) == len(self.coef) == k):
            raise ValueError(f"mean, scale and coef must each have {k} entries ({self.features})")
        if any(s <= 0 for s in self.scale):
            raise ValueError("scale entries must be > 0")

    def design(self, table: pd.DataFrame) -> np.ndarray:
        return (_columns(table, self.features) - self.mean) / self.scale

    def log_odds(self, table: pd.DataFrame) -> np.ndarray:
        # row sums, not a BLAS matrix product: its last rows' bits depend on the BLAS thread count
        return (self.design(table) * np.asarray(self.coef)).sum(axis=1) + self.intercept

    @classmethod
    def fit(cls, table: pd.DataFrame, truth, features: tuple[str, ...], l2: float = 1.0) -> Logistic:
        """Maximum penalised likelihood (``l2`` on the standardised coefficients)."""
        y = _truth(table, truth)
        if not l2 > 0:
            raise ValueError(f"l2={l2} must be > 0")
        x = _columns(table, features)
        mean = x.mean(0)
        sd = x.std(0)
        scale = np.where(sd > 1e-12, sd, 1.0)
        z = (x - mean) / scale

        def loss(w):
            t = z @ w[:-1] + w[-1]
            p = 0.5 * (1.0 + np.tanh(0.5 * t))
            grad = np.concatenate([z.T @ (p - y) + l2 * w[:-1], [np.sum(p - y)]])
            return np.sum(np.logaddexp(0.0, t) - y * t) + 0.5 * l2 * np.sum(w[:-1] ** 2), grad

        w = minimize(loss, np.zeros(z.shape[1] + 1), jac=True, method="L-BFGS-B").x
        return cls(tuple(features), tuple(mean), tuple(scale), tuple(w[:-1]), float(w[-1]))


@dataclass(frozen=True)
class BoostedTrees:
    """Gradient-boosted decision trees (scikit-learn's histogram gradient boosting) on
    ``features``: they follow interactions a logistic model cannot, e.g. that a cell cut by the
    block face makes its pole features unreliable."""

    features: tuple[str, ...]
    estimator: HistGradientBoostingClassifier

    def log_odds(self, table: pd.DataFrame) -> np.ndarray:
        p = self.estimator.predict_proba(_columns(table, self.features))[:, 1]
        p = np.clip(p, 1e-9, 1.0 - 1e-9)
        return np.log(p) - np.log1p(-p)

    @classmethod
    def fit(cls, table: pd.DataFrame, truth, features: tuple[str, ...], l2: float = 1.0) -> BoostedTrees:
        """300 rounds of trees of at most 7 leaves at learning rate 0.1, ``l2`` on the leaf
        values; no early stopping, so the fit is a function of the data alone."""
        y = _truth(table, truth)
        estimator = HistGradientBoostingClassifier(
            max_iter=300,
            learning_rate=0.1,
            max_leaf_nodes=7,
            l2_regularization=l2,
            early_stopping=False,
            random_state=0,
        )
        return cls(tuple(features), estimator.fit(_columns(table, features), y))


def _columns(table: pd.DataFrame, features) -> np.ndarray:
    missing = [f for f in features if f not in table]
    if missing:
        raise ValueError(f"table lacks feature columns {missing}")
    return table[list(features)].to_numpy(dtype=np.float64)


def _truth(table: pd.DataFrame, truth) -> np.ndarray:
    y = np.asarray(truth, dtype=np.float64)
    if y.shape != (len(table),) or not np.all((y == 0) | (y == 1)):
        raise ValueError("truth must be one 0/1 value per row")
    if y.size == 0 or y.min() == y.max():
        raise ValueError("truth must hold both classes to calibrate on")
    return y


@dataclass(frozen=True)
class BondModel:
    """The calibrated pair and direction models."""

    pair: BoostedTrees
    direction: Logistic

    def edge_weights(self, pairs: pd.DataFrame) -> pd.DataFrame:
        """Directed candidate edges (mother, child, weight) of every contact, both ways."""
        if len(pairs) == 0:
            return pd.DataFrame({"mother": [], "child": [], "weight": []})
        w_pair = self.pair.log_odds(pairs)
        t = self.direction.log_odds(pairs)
        log_p_ab = -np.logaddexp(0.0, -t)
        log_p_ba = -np.logaddexp(0.0, t)
        a, b = pairs["a"].to_numpy(np.int64), pairs["b"].to_numpy(np.int64)
        return pd.DataFrame(
            {
                "mother": np.concatenate([a, b]),
                "child": np.concatenate([b, a]),
                "weight": np.concatenate([w_pair + np.log(2.0) + log_p_ab, w_pair + np.log(2.0) + log_p_ba]),
            }
        )

    def save(self, path: str | Path) -> None:
        """A pickle with the scikit-learn version it was made with (load only files you made)."""
        with open(path, "wb") as f:
            pickle.dump({"sklearn": sklearn.__version__, "model": self}, f)

    @classmethod
    def load(cls, path: str | Path) -> BondModel:
        path = Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"bond model {path} does not exist")
        try:
            with open(path, "rb") as f:
                saved = pickle.load(f)
        except Exception as err:
            raise ValueError(f"bond model {path} is not a tangle bond model: {err}") from err
        if not (isinstance(saved, dict) and isinstance(saved.get("model"), cls)):
            raise ValueError(f"bond model {path} is not a tangle bond model")
        if saved["sklearn"] != sklearn.__version__:
            raise ValueError(
                f"bond model {path} was made with scikit-learn {saved['sklearn']}, this is "
                f"{sklearn.__version__}: calibrate it again (delete the file and rerun)"
            )
        return saved["model"]


def fit_bond_model(pairs: pd.DataFrame, bonded, a_is_mother, l2: float = 1.0) -> BondModel:
    """Fit the bond model on contacts with known truth.

    Parameters
    ----------
    pairs : DataFrame
        Contacts with :data:`~tangle.sem.contacts.PAIR_FEATURES` and
        :data:`~tangle.sem.contacts.DIRECTION_FEATURES`.
    bonded : array_like of 0/1, shape (n_contacts,)
        Whether each contact is an intact mother-daughter bond (the pair model's truth).
    a_is_mother : array_like of 0/1, shape (n_contacts,)
        Whether cell ``a`` is the mother (the direction model's truth; used on bonded contacts).
    l2 : float
        L2 penalty of both models (> 0).

    Returns
    -------
    BondModel
    """
    if np.shape(bonded) != (len(pairs),) or np.shape(a_is_mother) != (len(pairs),):
        raise ValueError(f"bonded and a_is_mother must have one entry per contact ({len(pairs)})")
    bonded = np.asarray(bonded, dtype=bool)
    pair = BoostedTrees.fit(pairs, bonded, PAIR_FEATURES, l2)
    direction = Logistic.fit(pairs[bonded], np.asarray(a_is_mother)[bonded], DIRECTION_FEATURES, l2)
    return BondModel(pair, direction)


def optimal_bonds(edges: pd.DataFrame) -> pd.DataFrame:
    """The bonds: a maximum-weight branching over the edges of positive weight (each child at
    most one mother, no cycle; :mod:`tangle.sem.branching`).

    Parameters
    ----------
    edges : DataFrame
        Directed candidate edges ``mother``, ``child`` (labels), ``weight``
        (:meth:`BondModel.edge_weights`).

    Returns
    -------
    DataFrame
        The chosen edges (``mother``, ``child``, ``weight``), sorted by (mother, child).
    """
    missing = sorted({"mother", "child", "weight"} - set(edges))
    if missing:
        raise ValueError(f"edges lack columns {missing}")
    m = edges["mother"].to_numpy(dtype=np.int64)
    c = edges["child"].to_numpy(dtype=np.int64)
    w = edges["weight"].to_numpy(dtype=np.float64)
    n = int(max(m.max(initial=0), c.max(initial=0))) + 1
    chosen = maximum_branching(n, m, c, w)
    return pd.DataFrame({"mother": m[chosen], "child": c[chosen], "weight": w[chosen]}).sort_values(
        ["mother", "child"], ignore_index=True
    )


def branches(n_cells: int, bonds: pd.DataFrame) -> np.ndarray:
    """Branch index (0..k-1) of labels 1..n_cells: components of the bond forest, numbered by their
    lowest label."""
    g = nx.Graph()
    g.add_nodes_from(range(1, n_cells + 1))
    g.add_edges_from(zip(bonds["mother"], bonds["child"], strict=True))
    branch = np.empty(n_cells, dtype=np.int64)
    comps = sorted((min(c), sorted(c)) for c in nx.connected_components(g))
    for k, (_, comp) in enumerate(comps):
        branch[np.asarray(comp) - 1] = k
    return branch
