"""From the per-job ensemble tables to the figures' panel tables and the paper-comparison rows.

Distances are centre-of-mass distances in simulation units; L0 is the mean closest distance of
the agitated pairs ('A': grown apart, pushed and jiggled with the first kick count), and
``distance_over_L0`` scales by it as Figure 3 does. The closest distance of a push-and-jiggle run
is the minimum over the distances recorded after the first push and after every cycle.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from tangle.paper import REPORTED_BY_KEY, Reproduced, verdict_numbers
from tangle.trees.setup import TreesSetup
from tangle.trees.summary import (
    distance_summary,
    monotone_in_b,
    paper_z,
    phase_probabilities,
    sweet_spot,
    welch_t,
)

PAPER_N = {"A": 188, "G": 134, "control": 134}


def closest(trajectories: pd.DataFrame) -> pd.DataFrame:
    """Closest distance per run: min over cycles >= 0, per (kind, rule, kicks, replicate)."""
    t = trajectories[trajectories["cycle"] >= 0]
    keys = ["kind", "rule", "kicks_per_cycle", "replicate"]
    return t.groupby(keys, as_index=False)["distance_units"].min()


def distance_tables(nearby: pd.DataFrame, push: pd.DataFrame, control: pd.DataFrame,
                    setup: TreesSetup) -> dict[str, pd.DataFrame]:
    """Panel tables: Figure 3d distances and summary, Figure S3 distances, Figure S4 tables."""
    k0 = setup.kicks_per_cycle[0]
    runs = closest(push)
    a = runs[(runs["kicks_per_cycle"] == k0) & (runs["replicate"] < setup.n_agitated)]
    l0 = float(a["distance_units"].mean())
    parts = [pd.DataFrame(dict(kind="A", rule="none", replicate=a["replicate"],
                               distance_units=a["distance_units"]))]
    parts.append(pd.DataFrame(dict(kind="G", rule=nearby["rule"], replicate=nearby["replicate"],
                                   distance_units=nearby["distance_units"])))
    c = closest(control[control["kind"] == "control"])
    parts.append(pd.DataFrame(dict(kind="control", rule=c["rule"], replicate=c["replicate"],
                                   distance_units=c["distance_units"])))
    allkinds = pd.concat(parts, ignore_index=True)
    allkinds["distance_over_L0"] = allkinds["distance_units"] / l0
    main = allkinds[allkinds["rule"].isin(["none", "deflect90"])].reset_index(drop=True)
    rows = []
    for (kind, rule), grp in allkinds.groupby(["kind", "rule"], sort=False):
        s = distance_summary(grp["distance_units"])
        rows.append(dict(kind=kind, rule=rule, L0_units=l0, **s, mean_over_L0=s["mean"] / l0))
    summary = pd.DataFrame(rows)
    s4 = push[push["cycle"] >= 0][["kicks_per_cycle", "replicate", "cycle", "distance_units",
                                   "overlap_units3", "accepted_kicks", "uphill_kicks",
                                   "uphill_accepted"]].reset_index(drop=True)
    s4_closest = runs[["kicks_per_cycle", "replicate", "distance_units"]].reset_index(drop=True)
    return dict(distances=main, summary=summary, distances_s3=allkinds, trajectories=s4,
                closest=s4_closest)


def phase_tables(instances: pd.DataFrame, setup: TreesSetup) -> dict[str, pd.DataFrame]:
    """Figure 3f probabilities per cell and the Figure 3g geometries (those present in the grid)."""
    probs = phase_probabilities(instances)
    chosen = pd.DataFrame([dict(**{"lambda": float(lam)}, theta_deg=float(th))
                           for lam, th in setup.phase.chosen])
    have = set(zip(probs["lambda"], probs["theta_deg"], strict=True))
    chosen = chosen[[(r["lambda"], r["theta_deg"]) in have for _, r in chosen.iterrows()]]
    return dict(phase=probs, chosen=chosen.reset_index(drop=True))


def _mean_row(key: str, values, paper_n: int, note: str, rel_tol: float = 0.0) -> Reproduced:
    """A mean with its 95% CI half-width; verdict on the difference of means (paper SD / sqrt N,
    plus ``rel_tol`` of the paper's value)."""
    rep = REPORTED_BY_KEY[key]
    s = distance_summary(values)
    paper_se = (rep.uncertainty or 0.0) / math.sqrt(paper_n)
    verdict = verdict_numbers(rep.value, paper_se, s["mean"], s["ci95_half"] / 1.96,
                              rel_tol=rel_tol)
    return Reproduced(key, s["mean"], s["ci95_half"], verdict, "simulated",
                      f"95% CI half-width of the mean; SD {s['sd']:.3g}, N={s['n']}. " + note)


def _value_row(key: str, value: float, note: str, rel_tol: float = 0.1,
               uncertainty: float | None = None) -> Reproduced:
    rep = REPORTED_BY_KEY[key]
    verdict = verdict_numbers(rep.value, None, value, uncertainty, rel_tol=rel_tol)
    tol = f" Verdict: within {rel_tol:.0%} of the paper's value" + (
        " or 2 uncertainties." if uncertainty is not None else ".")
    return Reproduced(key, float(value), uncertainty, verdict, "simulated", note + tol)


def _claim_row(key: str, holds: bool, value: str, note: str) -> Reproduced:
    return Reproduced(key, value, None, "agrees" if holds else "differs", "simulated", note)


def paper_rows(dist: dict[str, pd.DataFrame], phase: dict[str, pd.DataFrame],
               diameters, setup: TreesSetup) -> list[Reproduced]:
    """Every Figure 3 / S3 / S4 number and claim tangle reproduces."""
    d = dist["distances_s3"]
    a = d[d["kind"] == "A"]["distance_units"].to_numpy()
    g = d[(d["kind"] == "G") & (d["rule"] == "deflect90")]["distance_units"].to_numpy()
    c = d[(d["kind"] == "control") & (d["rule"] == "deflect90")]
    l0 = float(a.mean())
    rows = [_mean_row("fig3_tree_diameter", diameters, PAPER_N["A"],
                      "Tree diameter = largest distance between two disk points; d = "
                      f"{setup.growth.diameter_units} units calibrated to it (verdict within 1%).",
                      rel_tol=0.01),
            _mean_row("fig3_L0", a, PAPER_N["A"],
                      "Tubes of diameter d, engine push-and-jiggle with the Methods' moves."),
            _mean_row("fig3_grown", g, PAPER_N["G"], "Seed 50 units from the first tree's COM.")]
    rows.append(_value_row("fig3_grown_over_L0", g.mean() / l0, f"L0 = {l0:.4g} units (ours)."))
    z_g, _ = paper_z(l0, g)
    t_g, p_g = welch_t(a, g)
    rows.append(_value_row("fig3_z", -z_g, "Paper's z = (L0 - mean_G) / SD_G; Welch t = "
                           f"{t_g:.3g}, p = {p_g:.2g}.", rel_tol=0.25))
    rows.append(_value_row("fig3_closest_agitated", a.min(), "Minimum over the A pairs."))
    beyond = int((g > a.min()).sum())
    rows.append(_value_row("fig3_grown_beyond_closest", beyond,
                           f"of {len(g)} grown pairs.", rel_tol=0.0,
                           uncertainty=math.sqrt(max(beyond, 1))))
    if len(c):
        cd = c["distance_units"].to_numpy()
        rows.append(_mean_row("fig3_control", cd, PAPER_N["control"],
                              f"Separated to {setup.push.control_separation_units} units."))
        rows.append(_value_row("fig3_control_over_L0", cd.mean() / l0, f"L0 = {l0:.4g} units."))
        z_c, p_c = paper_z(l0, cd)
        t_c, p_w = welch_t(cd, a)
        rows.append(_value_row("fig3_control_z", z_c, "Paper's z = (mean_C - L0) / SD_C; Welch "
                               f"t = {t_c:.3g}, p = {p_w:.2g}.", rel_tol=0.5))
        rows.append(_value_row("fig3_control_p", p_c, "Two-sided normal p of the paper's z.",
                               rel_tol=0.5))
        grown_by_rep = dict(zip(_grown_replicates(d), g, strict=True))
        reach = int(sum(v <= grown_by_rep[r] for r, v in zip(c["replicate"], cd, strict=True)
                        if r in grown_by_rep))
        rows.append(_value_row("fig3_control_reach", reach,
                               f"re-pushed pairs at or below their grown distance, of {len(cd)}.",
                               rel_tol=0.0, uncertainty=math.sqrt(max(reach, 1))))
    rows += _phase_claims(phase["phase"])
    for rule, key in (("die", "figS3_die"), ("deflect45", "figS3_deflect45")):
        gr = d[(d["kind"] == "G") & (d["rule"] == rule)]["distance_units"].to_numpy()
        if len(gr) < 2:
            continue
        t, p = welch_t(a, gr)
        holds = gr.mean() < a.mean() and p < 0.05
        rows.append(_claim_row(key, holds, "grown closer" if holds else "not closer",
                               f"grown {gr.mean():.4g} vs pushed {a.mean():.4g} units; "
                               f"Welch t = {t:.3g}, p = {p:.2g}."))
    rows += _s4_claims(dist["trajectories"], dist["closest"], setup, l0)
    rows.append(_uphill_row(dist["trajectories"], setup))
    return rows


def _uphill_row(traj: pd.DataFrame, setup: TreesSetup) -> Reproduced:
    """Share of overlap-increasing kicks rejected by the annealed acceptance (Methods: 64%)."""
    runs = traj[traj["kicks_per_cycle"] == setup.kicks_per_cycle[0]].drop_duplicates("replicate")
    proposed, accepted = int(runs["uphill_kicks"].sum()), int(runs["uphill_accepted"].sum())
    if proposed == 0:
        return Reproduced("fig3_anneal_reject", "no uphill kick proposed", None, "differs",
                          "simulated", f"{len(runs)} agitated runs")
    share = 1.0 - accepted / proposed
    half = 1.96 * math.sqrt(share * (1.0 - share) / proposed)
    return _value_row("fig3_anneal_reject", share,
                      f"{proposed - accepted} of {proposed} uphill kicks rejected over {len(runs)} "
                      f"agitated runs (T = {setup.push.temperature_units3} units^3); ± 95% "
                      "binomial half-width.", rel_tol=0.15, uncertainty=half)


def _grown_replicates(d: pd.DataFrame) -> np.ndarray:
    """Replicate indices of the Figure 3 grown-nearby pairs, in table order."""
    return d[(d["kind"] == "G") & (d["rule"] == "deflect90")]["replicate"].to_numpy()


def _phase_claims(probs: pd.DataFrame) -> list[Reproduced]:
    rows = []
    mono = monotone_in_b(probs)
    rows.append(_claim_row(
        "fig3f_monotone_B", mono["significant_decreases"] == 0,
        "rises with B" if mono["significant_decreases"] == 0 else "not monotone",
        f"{mono['geometries']} entangling geometries; {mono['raw_decreases']} decreases between "
        f"consecutive B, {mono['significant_decreases']} beyond 1.96 SE."))
    bs = sorted(probs["branchings"].unique())
    spots = [_sweet_spot_at(probs, b) for b in bs]
    first_any = next((sp for sp in spots if sp["any"]), None)
    note = ("Holds when some geometry entangles at the shortest growth time, the theta of highest "
            "mean probability is interior to the theta range and the best Lambda is in the "
            "sparser half.")
    if first_any is not None and first_any["B"] != bs[0]:
        note += f" First B with any entanglement: {first_any['text']}."
    rows.append(_claim_row("fig3f_sweet_spot", spots[0]["holds"], spots[0]["text"], note))
    b_last = bs[-1]
    last = probs[(probs["branchings"] == b_last) & ~probs["dense"]]
    share = float((last["probability"] >= 0.8).mean()) if len(last) else 0.0
    rows.append(_claim_row(
        "fig3f_saturation", share >= 0.5,
        f"B={b_last}: {share:.0%} of entangling geometries have P >= 0.8",
        "Holds when at least half of the geometries that ever entangle reach P >= 0.8."))
    dense = probs[probs["dense"]][["lambda", "theta_deg"]].drop_duplicates()
    names = ", ".join(f"({r['lambda']:g}, {r['theta_deg']:g})" for _, r in dense.iterrows())
    rows.append(_claim_row(
        "fig3f_dense", len(dense) > 0,
        f"{len(dense)} geometries never entangle"
        + (f": (Lambda, theta) = {names}" if names else ""),
        "A geometry never entangles when no instance entangles at any B."))
    return rows


def _sweet_spot_at(probs: pd.DataFrame, b: int) -> dict:
    """Where the probability peaks at growth time ``b`` (by cell and by mean over theta, Lambda)."""
    sub = probs[probs["branchings"] == b]
    best = sweet_spot(probs, b)
    by_theta = sub.groupby("theta_deg")["probability"].mean()
    theta_best = by_theta.idxmax()
    narrow = by_theta[by_theta.index <= 90]
    theta_narrow = narrow.idxmax() if len(narrow) else float("nan")
    lam_best = sub.groupby("lambda")["probability"].mean().idxmax()
    anything = bool(sub["probability"].max() > 0)
    interior = sub["theta_deg"].min() < theta_best < sub["theta_deg"].max()
    sparse = lam_best >= np.median(sub["lambda"].unique())
    text = (f"B={b}: best cell Lambda={best['lambda_']:g}, theta={best['theta_deg']:g} deg "
            f"(P={best['probability']:.2f}); theta of highest mean P {theta_best:g} deg over "
            f"{by_theta.index.min():g}-{by_theta.index.max():g} deg, {theta_narrow:g} deg within "
            f"15-90 deg; Lambda of highest mean P {lam_best:g}")
    if not anything:
        text = f"B={b}: no instance entangles"
    return dict(B=b, any=anything, holds=bool(anything and interior and sparse), text=text)


def _s4_claims(traj: pd.DataFrame, closest_runs: pd.DataFrame, setup: TreesSetup,
               l0: float) -> list[Reproduced]:
    rows = []
    k0 = setup.kicks_per_cycle[0]
    t = traj[traj["kicks_per_cycle"] == k0].sort_values(["replicate", "cycle"])
    running = t.groupby("replicate")["distance_units"].cummin()
    mean_running = running.groupby(t["cycle"]).mean()
    n_cyc = int(mean_running.index.max())
    if n_cyc >= 5:
        late = float(mean_running.loc[n_cyc - n_cyc // 5] - mean_running.loc[n_cyc])
        early = float(mean_running.loc[0] - mean_running.loc[n_cyc // 5])
        holds = late < 0.02 * l0 and late < early
        rows.append(_claim_row(
            "figS4_plateau", holds, f"closest-so-far falls {early:.3g} units over the first fifth "
            f"of the cycles and {late:.3g} units over the last fifth",
            "Holds when the last-fifth decrease is below 2% of L0 and below the first-fifth one."))
    if len(setup.kicks_per_cycle) > 1:
        k1 = setup.kicks_per_cycle[1]
        x0 = closest_runs[closest_runs["kicks_per_cycle"] == k0]["distance_units"].to_numpy()
        x1 = closest_runs[closest_runs["kicks_per_cycle"] == k1]["distance_units"].to_numpy()
        if len(x0) > 1 and len(x1) > 1:
            tt, p = welch_t(x1, x0)
            diff = float(x1.mean() - x0.mean())
            holds = abs(diff) < 0.05 * l0
            rows.append(_claim_row(
                "figS4_kicks", holds, f"closest mean {x1.mean():.4g} ({k1} kicks) vs "
                f"{x0.mean():.4g} ({k0} kicks) units",
                f"Holds when the means differ by less than 5% of L0; Welch t = {tt:.3g}, "
                f"p = {p:.2g}."))
    return rows
