"""The paper registry and the comparison table."""

import pandas as pd
import pytest

from tangle.paper import (
    REPORTED,
    REPORTED_BY_KEY,
    Reproduced,
    comparison_markdown,
    comparison_table,
    verdict_numbers,
)


def test_keys_unique_and_figures_named():
    assert len(REPORTED_BY_KEY) == len(REPORTED)
    assert all(r.figure for r in REPORTED)


def test_verdict_numbers_uses_combined_uncertainty():
    assert verdict_numbers(96.1, 8.8, 100.0, 1.0) == "agrees"
    assert verdict_numbers(96.1, 0.1, 100.0, 0.1) == "differs"
    assert verdict_numbers(1.0, None, 1.04, None, rel_tol=0.05) == "agrees"
    assert verdict_numbers(1.0, None, float("nan"), None) == "differs"


def test_comparison_lists_every_reported_entry_and_marks_the_rest():
    rows = pd.DataFrame([
        {"key": "fig3_L0", "value": 95.0, "uncertainty": 1.2, "verdict": "agrees",
         "input": "simulated", "note": "95% CI"},
    ])
    table = comparison_table([rows])
    assert len(table) == len(REPORTED)
    row = table.set_index("key").loc["fig3_L0"]
    assert row["paper_value"] == 96.1 and row["tangle_value"] == 95.0 and row["verdict"] == "agrees"
    assert (table["verdict"] == "not yet reproduced").sum() == len(REPORTED) - 1
    md = comparison_markdown(table)
    assert "95 ± 1.2" in md and "96.1 ± 8.8 sim. units" in md


def test_duplicate_and_unknown_keys_are_errors():
    row = {"key": "fig3_L0", "value": 1.0, "uncertainty": None, "verdict": "agrees",
           "input": "simulated", "note": ""}
    with pytest.raises(ValueError, match="more than one"):
        comparison_table([pd.DataFrame([row]), pd.DataFrame([row])])
    with pytest.raises(ValueError, match="unknown paper keys"):
        comparison_table([pd.DataFrame([{**row, "key": "nope"}])])


def test_reproduced_validates():
    with pytest.raises(ValueError, match="unknown paper key"):
        Reproduced("nope", 1.0, None, "agrees", "simulated")
    with pytest.raises(ValueError, match="verdict"):
        Reproduced("fig3_L0", 1.0, None, "fine", "simulated")
