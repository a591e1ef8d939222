"""Panel tables, paper rows and the three figures from a tiny real ensemble."""

from __future__ import annotations

from dataclasses import replace

import matplotlib.pyplot as plt
import pandas as pd
import pytest

from tangle.figures import fig3, figS3, figS4
from tangle.paper import REPORTED_BY_KEY
from tangle.trees.ensembles import nearby_table
from tangle.trees.entanglement import phase_instances
from tangle.trees.push import apart_trajectories, control_trajectories
from tangle.trees.renders import render_tables
from tangle.trees.setup import PhaseSetup, TreesSetup
from tangle.trees.tables import closest, distance_tables, paper_rows, phase_tables


@pytest.fixture(scope="module")
def tiny():
    setup = TreesSetup(growth=replace(TreesSetup().growth, n_branchings=2), n_grown=3,
                       n_agitated=3, n_trajectories=3, kicks_per_cycle=(2, 4), cycles=5,
                       phase=PhaseSetup(lambdas=(3, 5), thetas_deg=(90,), branchings=(2, 3),
                                        first_branchings=2, n_instances=2,
                                        chosen=((3, 90), (5, 90), (9, 9))))
    g, push = setup.growth, setup.push
    nearby = pd.concat([nearby_table(replace(g, rule=r), 1, 0, 3, 30.0) for r in setup.rules])
    pushes = pd.concat([apart_trajectories(g, push, 1, 0, 3, setup.cycles, k)
                        for k in setup.kicks_per_cycle])
    control = pd.concat([control_trajectories(replace(g, rule=r), push, 1, 0, 3, setup.cycles, 2,
                                              30.0) for r in setup.rules])
    phase = pd.concat([phase_instances(lam, 90.0, (2, 3), g, 1, 0, 2, 2, setup.phase.drag)
                       for lam in (3, 5)])
    dist = distance_tables(nearby, pushes, control, setup)
    ph = phase_tables(phase, setup)
    rows = paper_rows(dist, ph, nearby["first_diameter_units"], setup)
    return setup, dist, ph, rows, pushes


def test_distance_tables_scale_by_l0(tiny):
    setup, dist, _, _, pushes = tiny
    a = dist["distances"][dist["distances"]["kind"] == "A"]
    mins = pushes[pushes["kicks_per_cycle"] == 2].groupby("replicate")["distance_units"].min()
    pd.testing.assert_series_equal(a.set_index("replicate")["distance_units"], mins,
                                   check_names=False)
    assert a["distance_over_L0"].mean() == pytest.approx(1.0, abs=1e-12)
    assert set(dist["distances_s3"]["rule"]) == {"none", *setup.rules}
    assert len(closest(pushes)) == 6


def test_paper_rows_cover_figure3_keys(tiny):
    _, _, ph, rows, _ = tiny
    keys = {r.key for r in rows}
    assert all(k in REPORTED_BY_KEY for k in keys)
    for k in ("fig3_L0", "fig3_grown", "fig3_z", "fig3_control", "fig3f_monotone_B",
              "figS3_die", "figS3_deflect45", "figS4_plateau", "figS4_kicks"):
        assert k in keys
    assert list(ph["chosen"].itertuples(index=False)) == [(3.0, 90.0), (5.0, 90.0)]


def test_figures_draw_from_tables(tiny):
    setup, dist, ph, _, _ = tiny
    r = render_tables(setup, 1)
    f = fig3.draw(r["points_b"], r["points_c"], dist["distances"], r["points_e"], ph["phase"],
                  ph["chosen"])
    assert len(f.axes) >= 15
    assert "simulation" in f._suptitle.get_text()
    f2 = figS3.draw(dist["distances_s3"])
    assert [a.get_title() for a in f2.axes][:2] == [figS3.TITLES["die"], figS3.TITLES["deflect45"]]
    f3 = figS4.draw(dist["trajectories"])
    assert len(f3.axes) == 3
    plt.close("all")
