"""The synthetic generators at toy size: truth counts as designed, reproducible, and measurable."""

from dataclasses import replace

import numpy as np
import pytest

from tangle.images.cells import ScarStackParams, scar_stack
from tangle.images.compose import CrowdedField, place_discs
from tangle.images.counting import colour_clusters, truth_counts
from tangle.images.fields import (
    ColourFieldParams,
    ColourScenario,
    paper_scenarios,
    scenario_fields,
)
from tangle.images.groups import GroupCondition, GroupFieldParams, VortexStep, condition_fields
from tangle.images.measure import detection_scores, match_objects
from tangle.images.segment import SegmentParams, segment_clusters
from tangle.paper import REPORTED_BY_KEY

TOY = ColourFieldParams(field_px=384, n_shapes=4, coverage=0.15)
SCENARIO = ColourScenario("toy", 40, 0.3, 0.05, touching_share=0.1)


@pytest.fixture(scope="module")
def toy_fields():
    return scenario_fields(SCENARIO, TOY, seed=3)


def test_paper_scenarios_read_paper_values():
    sc = {s.name: s for s in paper_scenarios(REPORTED_BY_KEY)}
    assert sc["50 rpm"].n_counted == REPORTED_BY_KEY["fig5b_50rpm"].n
    assert sc["150 rpm"].n_e == REPORTED_BY_KEY["fig5b_150rpm"].value
    assert sc["control"].n_e == sc["control"].chance_n_e == REPORTED_BY_KEY["fig5b_control"].value
    c = sc["50 rpm"].counts()
    assert c["N_r"] + c["N_g"] + c["N_e"] == sc["50 rpm"].n_counted
    assert c["N_e"] / c["N_r"] == pytest.approx(sc["50 rpm"].n_e, abs=0.01)


def test_truth_counts_are_the_design(toy_fields):
    design = SCENARIO.counts()
    truth = truth_counts(pd_concat([f.truth for f in toy_fields])).iloc[0]
    assert (truth["N_r"], truth["N_g"], truth["N_e"], truth["N_unknown"]) == (
        design["N_r"],
        design["N_g"],
        design["N_e"],
        design["N_unknown"],
    )


def pd_concat(frames):
    import pandas as pd

    return pd.concat(frames, ignore_index=True)


def test_reproducible(toy_fields):
    again = scenario_fields(SCENARIO, TOY, seed=3)
    assert all(
        np.array_equal(a.green, b.green) and np.array_equal(a.truth_labels, b.truth_labels)
        for a, b in zip(toy_fields, again, strict=True)
    )
    other = scenario_fields(SCENARIO, TOY, seed=4)
    assert not np.array_equal(other[0].transmission, toy_fields[0].transmission)


def test_toy_fields_are_measured_well(toy_fields):
    tp = fp = fn = 0
    for f in toy_fields:
        labels = segment_clusters(f.transmission, SegmentParams(), f.pixel_um)
        tr = f.truth
        ignored = tr["touches_border"] | (tr["diameter_um"] < 6.0)
        s = detection_scores(
            match_objects(f.truth_labels, labels),
            tr.loc[~ignored, "object"],
            np.unique(labels[labels > 0]),
            tr.loc[ignored, "object"],
        )
        tp, fp, fn = tp + s["tp"], fp + s["fp"], fn + s["fn"]
    assert 2 * tp / (2 * tp + fp + fn) >= 0.9
    clusters = colour_clusters(
        toy_fields[0].transmission,
        toy_fields[0].green,
        toy_fields[0].red,
        TOY.pixel_um,
        SegmentParams(),
        __import__("tangle.images.colour", fromlist=["x"]).ColourParams(),
        "toy",
        0,
        toy_fields[0].truth_labels,
        toy_fields[0].truth,
    )
    matched = clusters.dropna(subset=["true_class"])
    agree = (matched["class"] == matched["true_class"]).mean()
    assert agree >= 0.85


def test_groups_vortexing_and_truth():
    cond = GroupCondition("toy", "ace2", cells_per_shape=12, vortex=(VortexStep(0.3, 3),))
    params = GroupFieldParams(field_px=256, n_shapes=3, border_objects=1)
    fields = condition_fields(cond, np.full(12, 40.0), params, seed=1)
    truth = pd_concat([f.truth for f in fields])
    assert (truth["kind"].isin(["group", "pair"])).sum() == 12
    assert (truth["kind"] == "piece").sum() > 0
    groups = truth[truth["kind"].isin(["group", "pair"]) & ~truth["touches_border"]]
    assert groups["diameter_um"].max() < 40.0 * 1.05  # vortexing only removes cells


def test_scar_stack_truth_geometry():
    p = replace(ScarStackParams(), voxel_um=(0.3, 0.15, 0.15))
    st = scar_stack(7.0, [30.0, 80.0], p, seed=1, key=("t", 0))
    assert st.a_um == pytest.approx(3.5) and st.b_um == pytest.approx(3.5 / 1.2)
    assert np.linalg.norm(st.axis) == pytest.approx(1.0)
    assert st.image.max() > 0.5 and st.image.dtype == np.float32


@pytest.mark.parametrize("seed", range(40))
def test_place_discs_fits_two_large_discs(seed):
    """Two discs of 44% of the field's side each fit only near opposite corners: random sequential
    placement from a bad first disc fails (4 of these 40 seeds without restarts), the restarts
    place every seed, and the placement keeps the discs inside and apart."""
    radii, side = np.array([896.0, 890.0]), 4096.0
    centres = place_discs(radii, (side, side), np.random.default_rng(seed))
    assert np.all(centres - radii[:, None] >= 0) and np.all(centres + radii[:, None] <= side)
    assert np.hypot(*(centres[0] - centres[1])) >= radii.sum() * 1.05


def test_place_discs_without_restarts_can_fail_and_reports_it():
    failed = 0
    for seed in range(40):
        try:
            place_discs([896.0, 890.0], (4096.0, 4096.0), np.random.default_rng(seed), restarts=0)
        except CrowdedField as err:
            assert "too crowded" in str(err)
            failed += 1
    assert failed > 0
    # five such discs never fit: their centres lie in a square of side 2304 um, where five points
    # are at most 2304 / sqrt(2) = 1629 um apart, below the 1882 um they need
    with pytest.raises(CrowdedField, match="too crowded"):
        place_discs([896.0] * 5, (4096.0, 4096.0), np.random.default_rng(0), restarts=3)
