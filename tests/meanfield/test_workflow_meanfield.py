"""The mean-field part of the smoke workflow: tables, paper rows, accuracy table, figure."""

import json

import numpy as np
import pandas as pd
import pytest

from tangle.accuracy import check_table
from tangle.meanfield.tunnel import STATUSES

pytestmark = pytest.mark.workflow


def test_traversal_grid_table(smoke_run):
    grid = pd.read_csv(smoke_run / "results/figures/fig4/panel_b_traversal_times.csv")
    assert len(grid) == 4 * 2  # smoke: 4 densities x 2 widths
    assert set(grid["status"]) <= set(STATUSES)
    done = grid[grid["status"] == "traversed"]
    assert np.all((done["normalised_time"] > 0) & (done["normalised_time"] <= 1))
    # denser barriers take longer at every width
    for _, g in done.groupby("barrier_width"):
        assert np.all(np.diff(g.sort_values("barrier_density")["traversal_time_units"]) > 0)
    assert grid["push_through_threshold"].nunique() == 1
    fig4 = smoke_run / "results/figures/fig4"
    assert (fig4 / "panel_b_traversal_times.csv.provenance.json").is_file()


def test_profiles_are_bounded(smoke_run):
    push = pd.read_csv(smoke_run / "results/figures/fig4/panel_a_push_profiles.csv")
    tunnel = pd.read_csv(smoke_run / "results/figures/fig4/panel_a_tunnel_profiles.csv")
    for t in (push, tunnel):
        assert t["density"].between(0, 0.5).all()
    pivot = tunnel.pivot_table(index="r", columns=["curve", "time_units"], values="density")
    barrier = pivot["barrier"].iloc[:, 0].to_numpy()
    for t in pivot["cluster"].columns:
        assert np.all(pivot["cluster"][t].to_numpy() + barrier <= 0.5 + 1e-12)


def test_paper_rows_cover_figure_4(smoke_run):
    rows = pd.read_csv(smoke_run / "results/paper_rows/meanfield.csv")
    assert set(rows["key"]) == {"fig4a_push_blocked", "fig4a_tunnel", "fig4b_diverges_sigma",
                                "fig4b_width", "fig4b_gray"}
    assert rows["verdict"].eq("agrees").all(), rows[["key", "verdict", "note"]]
    gray = float(rows.set_index("key").loc["fig4b_gray", "value"])
    assert abs(gray - 0.2) < 0.01


def test_accuracy_table_marks_the_defaults(smoke_run):
    table = pd.read_csv(smoke_run / "results/accuracy/meanfield.csv")
    check_table(table)
    defaults = table.groupby("knob")["is_default"].sum()
    # the default grid, and the default step on the curve of the default time treatment
    assert defaults.max() == 1 and defaults.sum() == 2
    assert table["knob"].nunique() == 3
    for knob, curve in table.groupby("knob"):
        err = curve.sort_values("knob_value")["error"].to_numpy()
        # finer grids (larger N) and smaller steps (smaller dt) are more accurate
        assert (err[-1] < err[0]) if knob.startswith("grid") else (err[0] < err[-1])


def test_figure_has_provenance(smoke_run):
    for ext in ("png", "pdf"):
        path = smoke_run / f"results/figures/fig4.{ext}"
        assert path.stat().st_size > 10_000
        prov = json.loads((smoke_run / f"results/figures/fig4.{ext}.provenance.json").read_text())
        assert "tangle_version" in json.dumps(prov) or "version" in json.dumps(prov)
