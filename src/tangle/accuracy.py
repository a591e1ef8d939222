"""The accuracy-vs-cost table that every accuracy study writes and the ``accuracy`` target draws.

One row per setting of one knob. Columns:

``panel``        panel title, e.g. "mean-field traversal time" (one panel per distinct value)
``knob``         the accuracy knob varied, with its unit, e.g. "grid cells N" (one curve per knob)
``knob_value``   the knob's value in that row
``error``        the error at that setting (>= 0; NaN where the setting failed, explained in note)
``error_label``  what ``error`` is, e.g. "relative error of traversal time"
``cost``         what the setting costs (> 0)
``cost_label``   what ``cost`` is, e.g. "wall time per solve (s)"
``is_default``   True for the setting the default config uses (marked on the curve)
``note``         free text (why a setting failed, what the reference was)
"""

from __future__ import annotations

import pandas as pd

COLUMNS = ("panel", "knob", "knob_value", "error", "error_label", "cost", "cost_label", "is_default",
           "note")


def accuracy_table(rows: list[dict]) -> pd.DataFrame:
    """Build and check an accuracy table from row dicts (``note`` optional)."""
    table = pd.DataFrame([{"note": "", **r} for r in rows], columns=list(COLUMNS))
    check_table(table)
    return table


def check_table(table: pd.DataFrame) -> None:
    """Raise ValueError if ``table`` is not a well-formed accuracy table."""
    missing = [c for c in COLUMNS if c not in table.columns]
    if missing:
        raise ValueError(f"accuracy table lacks columns {missing}; required: {list(COLUMNS)}")
    if table.empty:
        raise ValueError("accuracy table has no rows")
    if (table["error"].dropna() < 0).any():
        raise ValueError("accuracy table: error must be >= 0")
    if not (table["cost"] > 0).all():
        raise ValueError("accuracy table: cost must be > 0 in every row")
    for (panel, knob), group in table.groupby(["panel", "knob"]):
        if group["is_default"].astype(bool).sum() > 1:
            raise ValueError(f"accuracy table: knob {knob!r} of panel {panel!r} has several defaults")
