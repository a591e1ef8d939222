"""Statistics of tree ensembles: closed forms, the paper's z, phase-map claims, job splitting."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hypothesis import given
from hypothesis import strategies as st

from tangle.config import ConfigError, load_schema, validate_section
from tangle.trees.jobs import block_ids, block_range, cell_name, parse_cell, phase_cells
from tangle.trees.setup import TreesSetup
from tangle.trees.summary import (
    distance_summary,
    monotone_in_b,
    paper_z,
    phase_probabilities,
    sweet_spot,
    wilson_interval,
)


def test_wilson_closed_forms():
    lo, hi = wilson_interval(0, 100)
    z = 1.96
    assert lo == 0.0
    assert hi == pytest.approx(z * z / (100 + z * z), rel=1e-12)
    lo, hi = wilson_interval(50, 100)
    assert (lo + hi) / 2 == pytest.approx(0.5, abs=1e-12)
    assert hi - lo == pytest.approx(2 * z * math.sqrt(0.25 / 100 + z * z / 40000) /
                                    (1 + z * z / 100), rel=1e-12)
    with pytest.raises(ValueError, match="k="):
        wilson_interval(5, 4)


def test_paper_z_reproduces_the_papers_numbers():
    """A sample with the paper's grown mean and SD gives its z = 8.9 against L0 = 96.1."""
    rng = np.random.default_rng(0)
    x = rng.normal(size=134)
    x = (x - x.mean()) / x.std(ddof=1) * 4.6 + 55.2
    z, _ = paper_z(96.1, x)
    assert -z == pytest.approx(8.9, abs=0.01)
    y = (x - x.mean()) / x.std(ddof=1) * 8.1 + 87.5
    z, p = paper_z(96.1, y)
    assert z == pytest.approx(-1.06, abs=0.01)
    assert p == pytest.approx(0.29, abs=0.005)


def test_distance_summary_t_interval():
    s = distance_summary([1.0, 2.0, 3.0])
    assert s["mean"] == 2.0 and s["sd"] == 1.0
    assert s["ci95_half"] == pytest.approx(4.302652729911275 / math.sqrt(3), rel=1e-9)
    with pytest.raises(ValueError):
        distance_summary([np.nan])


def _instances(probs: dict):
    rows = []
    for (lam, th, b), p in probs.items():
        n = 20
        k = int(round(p * n))
        rows += [dict(**{"lambda": lam}, theta_deg=th, branchings=b, entangled=i < k)
                 for i in range(n)]
    return pd.DataFrame(rows)


def test_phase_probabilities_dense_monotone_sweet_spot():
    inst = _instances({(2, 15, 3): 0, (2, 15, 4): 0, (4, 90, 3): 0.3, (4, 90, 4): 0.8,
                       (6, 120, 3): 0.5, (6, 120, 4): 0.2})
    probs = phase_probabilities(inst)
    dense = probs.groupby(["lambda", "theta_deg"])["dense"].first()
    assert dense.loc[(2, 15)] and not dense.loc[(4, 90)]
    mono = monotone_in_b(probs)
    assert mono == dict(geometries=2, raw_decreases=1, significant_decreases=1)
    best = sweet_spot(probs, 3)
    assert (best["lambda_"], best["theta_deg"], best["probability"]) == (6.0, 120.0, 0.5)


@given(st.integers(0, 500), st.integers(1, 60))
def test_blocks_cover_replicates_exactly(n, size):
    covered = [r for b in block_ids(n, size) for r in range(*block_range(b, n, size))]
    assert covered == list(range(n))


def test_cell_names_round_trip():
    cells = phase_cells([2, 4.5], [15, 120])
    assert cells == ["lam2_th15", "lam2_th120", "lam4.5_th15", "lam4.5_th120"]
    assert [parse_cell(c) for c in cells] == [(2, 15), (2, 120), (4.5, 15), (4.5, 120)]
    assert cell_name(3.0, 45.0) == "lam3_th45"
    with pytest.raises(ValueError, match="cell="):
        parse_cell("lambda3")


def test_schema_defaults_equal_library_defaults_and_config_validates():
    root = Path(__file__).resolve().parents[2]
    schema = load_schema(root / "workflow/schemas/trees.schema.yaml")
    filled = validate_section({}, schema, "trees")
    assert TreesSetup.from_config(filled) == TreesSetup()
    import yaml

    with open(root / "config/config.yaml") as fh:
        section = yaml.safe_load(fh)["trees"]
    assert TreesSetup.from_config(validate_section(section, schema, "trees")) == TreesSetup()
    with pytest.raises(ConfigError, match="trees.phase"):
        validate_section({"phase": {"lambda": [2]}}, schema, "trees")
    with pytest.raises(ConfigError, match="n_agitated"):
        TreesSetup.from_config({"n_agitated": 400, "n_trajectories": 300})
