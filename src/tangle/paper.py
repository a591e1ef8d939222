"""The paper's reported numbers and claims, and their side-by-side comparison with tangle's.

Every number or claim the paper reports is one :class:`Reported` entry in :data:`REPORTED`, keyed by
a stable ``key``. A workflow area that reproduces some of them writes a rows table (one
:class:`Reproduced` per key it covers, see :func:`write_rows`); the ``paper`` rule joins all rows
tables with :data:`REPORTED` (:func:`comparison_table`), so an entry nobody reproduced is listed as
"not yet reproduced" rather than silently missing.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from pathlib import Path

import pandas as pd

VERDICTS = ("agrees", "differs", "not yet reproduced")


@dataclass(frozen=True)
class Reported:
    """One number or claim as the paper reports it.

    ``value`` is a float for numbers and a short sentence for qualitative claims; ``uncertainty`` is
    the paper's +- (as printed; usually a standard deviation) or None where it gives none.
    """

    key: str
    figure: str
    quantity: str
    value: float | str
    uncertainty: float | None = None
    unit: str = ""


@dataclass(frozen=True)
class Reproduced:
    """tangle's value for one :class:`Reported` key, with its uncertainty and verdict.

    ``uncertainty`` is what the value's error bar means in ``note`` (e.g. "95% CI half-width",
    "standard deviation of the ensemble"); ``input`` says where the data came from (simulated,
    synthetic, user data).
    """

    key: str
    value: float | str
    uncertainty: float | None
    verdict: str
    input: str
    note: str = ""

    def __post_init__(self):
        if self.key not in REPORTED_BY_KEY:
            raise ValueError(f"unknown paper key {self.key!r}; known keys: {sorted(REPORTED_BY_KEY)}")
        if self.verdict not in VERDICTS:
            raise ValueError(f"verdict {self.verdict!r} is not one of {VERDICTS}")
        if self.input not in ("simulated", "synthetic", "user data"):
            raise ValueError(f"input {self.input!r} is not simulated, synthetic or user data")


def verdict_numbers(
    paper_value: float,
    paper_uncertainty: float | None,
    value: float,
    uncertainty: float | None,
    rel_tol: float = 0.0,
    z: float = 2.0,
) -> str:
    """'agrees' when the two numbers differ by at most ``z`` combined uncertainties (plus ``rel_tol``
    of the paper's value), else 'differs'. Missing uncertainties count as zero."""
    if not (math.isfinite(paper_value) and math.isfinite(value)):
        return "differs"
    combined = math.hypot(paper_uncertainty or 0.0, uncertainty or 0.0)
    return "agrees" if abs(value - paper_value) <= z * combined + rel_tol * abs(paper_value) else "differs"


def write_rows(rows: list[Reproduced], path: str | Path) -> None:
    """Write an area's reproduced rows as CSV (atomically)."""
    from tangle.io import write_csv

    write_csv(pd.DataFrame([asdict(r) for r in rows], columns=list(Reproduced.__dataclass_fields__)), path)


def comparison_table(rows_tables: list[pd.DataFrame]) -> pd.DataFrame:
    """Every :data:`REPORTED` entry beside tangle's row for it (or 'not yet reproduced')."""
    rows = pd.concat(rows_tables, ignore_index=True) if rows_tables else pd.DataFrame(columns=["key"])
    duplicated = rows["key"][rows["key"].duplicated()].tolist()
    if duplicated:
        raise ValueError(f"paper keys reproduced by more than one rows table: {duplicated}")
    unknown = sorted(set(rows["key"]) - set(REPORTED_BY_KEY))
    if unknown:
        raise ValueError(f"rows for unknown paper keys: {unknown}")
    by_key = {r["key"]: r for r in rows.to_dict("records")}
    out = []
    for rep in REPORTED:
        r = by_key.get(rep.key)
        out.append(
            {
                "figure": rep.figure,
                "key": rep.key,
                "quantity": rep.quantity,
                "paper_value": rep.value,
                "paper_uncertainty": rep.uncertainty,
                "unit": rep.unit,
                "tangle_value": None if r is None else r["value"],
                "tangle_uncertainty": None if r is None else r["uncertainty"],
                "verdict": "not yet reproduced" if r is None else r["verdict"],
                "input": "" if r is None else r["input"],
                "note": "" if r is None else r["note"],
            }
        )
    return pd.DataFrame(out)


def _number(value):
    """``value`` as a float when it is one (CSV round trips turn mixed columns into strings)."""
    if isinstance(value, str):
        try:
            return float(value)
        except ValueError:
            return value
    return value


def _fmt(value, uncertainty) -> str:
    value, uncertainty = _number(value), _number(uncertainty)
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return ""
    if isinstance(value, str):
        return value
    text = f"{value:.4g}"
    if uncertainty is not None and not (isinstance(uncertainty, float) and math.isnan(uncertainty)):
        text += f" ± {uncertainty:.2g}"
    return text


def comparison_markdown(table: pd.DataFrame) -> str:
    """The comparison as a Markdown document, one table per figure, with a verdict count."""
    counts = table["verdict"].value_counts()
    lines = [
        "# Paper vs tangle",
        "",
        "Every number and claim of *Entanglement in living systems*, beside tangle's reproduction.",
        "Input 'synthetic' means tangle's generated stand-in for the paper's unpublished data.",
        "",
        ", ".join(f"{counts.get(v, 0)} {v}" for v in VERDICTS),
        "",
    ]
    for figure, group in table.groupby("figure", sort=False):
        lines += [f"## {figure}", "", "| quantity | paper | tangle | verdict | input | note |",
                  "|---|---|---|---|---|---|"]
        for r in group.to_dict("records"):
            paper = _fmt(r["paper_value"], r["paper_uncertainty"]) + (f" {r['unit']}" if r["unit"] else "")
            mine = _fmt(r["tangle_value"], r["tangle_uncertainty"])
            note = str(r["note"] or "").replace("|", "/")
            lines.append(f"| {r['quantity']} | {paper} | {mine} | {r['verdict']} | {r['input']} | {note} |")
        lines.append("")
    return "\n".join(lines)


R = Reported
REPORTED: tuple[Reported, ...] = (
    # Figure 2: SEM branches, drag, agitation, coordination
    R("fig2a_vortex", "Fig 2a", "group-size distribution kept after medium vortexing",
      "distribution maintained"),
    R("fig2c_two_no_contact", "Fig 2c", "drag, two branches: directions without contact (of 1000)", 35, None,
      "directions"),
    R("fig2c_two_median", "Fig 2c", "drag, two branches: median first-contact distance", 0.20, None,
      "cell lengths"),
    R("fig2c_three_no_contact", "Fig 2c", "drag, three branches: directions without contact (of 1000)", 0,
      None, "directions"),
    R("fig2c_three_median", "Fig 2c", "drag, three branches: median first-contact distance", 0.13, None,
      "cell lengths"),
    R("fig2e_D0", "Fig 2e", "free diffusion constant D0 of the target branch", 9.77e-4, 1e-6,
      "cell lengths^2 / step"),
    R("fig2e_D_one", "Fig 2e", "D_eff with one interacting branch", 3.21e-4, 1e-6, "cell lengths^2 / step"),
    R("fig2e_D_one_ratio", "Fig 2e", "D_eff / D0 with one interacting branch", 0.33, None, ""),
    R("fig2e_caged", "Fig 2e", "D_eff with two or more interacting branches",
      "approaches zero (caged)"),
    R("fig2e_pearson", "Fig 2e", "Pearson r between D_eff and fraction moving >= 1 cell length", 0.86),
    R("figS1_flattening", "Fig S1", "second branch: MSD flattens for another target",
      "MSD flattens on adding the second interaction"),
    R("fig2_sixteen_neighbours", "Fig 2", "branch entangled with 16 others: accepted moves in 50 x 3000",
      0, None, "moves"),
    R("fig2f_n_branches", "Fig 2f", "branches identified in the sub-volume", 38, None, "branches"),
    R("fig2f_mean_z", "Fig 2f", "mean coordination number <z> (± sd)", 4.2, 2.7, ""),
    R("fig2f_share_z2", "Fig 2f", "share of branches penetrating >= 2 other hulls", 0.92, None, ""),
    R("fig2f_all_z1", "Fig 2f", "share of branches penetrating >= 1 other hull", 1.0, None, ""),
    # Figure 3: branched trees
    R("fig3_tree_diameter", "Fig 3", "mean tree diameter (Lambda=4, theta=45)", 107.9, 0.3, "sim. units"),
    R("fig3_L0", "Fig 3d", "agitated pairs: mean closest COM distance L0 (N=188)", 96.1, 8.8, "sim. units"),
    R("fig3_grown", "Fig 3d", "grown-nearby pairs: mean COM distance (N=134)", 55.2, 4.6, "sim. units"),
    R("fig3_grown_over_L0", "Fig 3d", "grown-nearby mean distance / L0", 0.57, None, ""),
    R("fig3_z", "Fig 3d", "z statistic, grown vs agitated", 8.9, None, ""),
    R("fig3_closest_agitated", "Fig 3d", "closest agitated pair", 72.8, None, "sim. units"),
    R("fig3_grown_beyond_closest", "Fig 3d", "grown pairs farther apart than the closest agitated pair", 1,
      None, "of 134"),
    R("fig3_control", "Fig 3d", "grown pairs separated to 2 L0 and re-pushed: mean distance", 87.5, 8.1,
      "sim. units"),
    R("fig3_control_over_L0", "Fig 3d", "re-pushed mean distance / L0", 0.91, None, ""),
    R("fig3_control_p", "Fig 3d", "p value, re-pushed vs agitated (z-test)", 0.29, None, ""),
    R("fig3_control_z", "Fig 3d", "z statistic, re-pushed vs agitated", -1.06, None, ""),
    R("fig3_control_reach", "Fig 3d", "re-pushed pairs as close as when grown", 0, None, "of 134"),
    R("fig3_anneal_reject", "Methods", "share of overlap-increasing moves rejected at T=10", 0.64, None, ""),
    R("fig3f_monotone_B", "Fig 3f,g", "entanglement probability vs B for entangling geometries",
      "rises monotonically"),
    R("fig3f_sweet_spot", "Fig 3f", "B=3 sweet spot",
      "sparser (larger Lambda), intermediate theta (120 deg)"),
    R("fig3f_saturation", "Fig 3f,g", "probability at B=6", "saturates towards 1 for most geometries"),
    R("fig3f_dense", "Fig 3f", "very dense geometries", "never entangle"),
    R("figS3_die", "Fig S3", "'die' rule: grown pairs closer than pushed", "grown closer"),
    R("figS3_deflect45", "Fig S3", "45-degree rule: grown pairs closer than pushed", "grown closer"),
    R("figS4_plateau", "Fig S4", "closest distance vs push-jiggle cycle", "plateaus by cycle 25"),
    R("figS4_kicks", "Fig S4", "100 instead of 25 kicks per cycle", "does not change the result"),
    # Figure 4: mean-field model and porous blocks
    R("fig4a_push_blocked", "Fig 4a", "push: barrier stops where the sum first reaches phi_max",
      "stops at a finite closest approach"),
    R("fig4a_tunnel", "Fig 4a", "growth tunnels through a barrier with sigma0 < phi_max", "always"),
    R("fig4b_diverges_sigma", "Fig 4b", "traversal time as sigma0 -> phi_max", "diverges"),
    R("fig4b_width", "Fig 4b", "traversal time vs barrier width", "does not diverge"),
    R("fig4b_gray", "Fig 4b", "region where pushing through is impossible",
      "sigma0 + phi_s > phi_max (gray)"),
    R("fig4d_superlinear", "Fig 4d", "porous traversal time vs density", "increases superlinearly"),
    R("fig4d_pc", "Fig 4d", "bond percolation threshold used to scale density", 0.7530),
    # Figure 5 and S5: fluorescence and geometry experiments
    R("fig5b_50rpm", "Fig 5b", "entangled share at 50 rpm (N=273)", 0.26, None, ""),
    R("fig5b_150rpm", "Fig 5b", "entangled share at 150 rpm (N=299)", 0.33, None, ""),
    R("fig5b_250rpm", "Fig 5b", "entanglement at 250 rpm", "rare"),
    R("fig5b_control", "Fig 5b", "algorithm error n_e (no-entanglement control)", 0.033, None, ""),
    R("fig5b_growth_vs_saline", "Fig 5b", "growth vs saline controls", "growth higher, p < 0.001"),
    R("fig5c_mac_factor", "Fig 5c", "mac: mean group diameter factor", 14.9, None, ""),
    R("fig5d_rsr1_mac_factor", "Fig 5d", "rsr1 + mac: mean group diameter factor", 18.3, None, ""),
    R("figS5_ace2_angle", "Fig S5", "ace2 bud polar angle", 34, 17, "deg"),
    R("figS5_rsr1_angle", "Fig S5", "ace2 rsr1 bud polar angle", 57, 31, "deg"),
    R("figS5_t", "Fig S5", "two-sample t, polar angles (df=40)", 2.94, None, ""),
    R("figS5_cell_ace2", "Methods", "ace2 cell diameter", 7.0, 0.8, "um"),
    R("figS5_cell_rsr1", "Methods", "rsr1 cell diameter", 6.6, 0.3, "um"),
)
del R

REPORTED_BY_KEY: dict[str, Reported] = {r.key: r for r in REPORTED}
