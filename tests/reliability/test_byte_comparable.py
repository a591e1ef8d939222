"""Tables of two runs can be compared byte for byte: wall and CPU times live in the benchmark files
and the provenance sidecars, never in a result table (the audit found a ``seconds`` column). The one
exception is the accuracy study (``results/accuracy/``), whose subject is what accuracy costs in
time: its ``cost`` column is measured, and no other table reads it."""

from __future__ import annotations

import re

import pandas as pd
import pytest

pytestmark = pytest.mark.workflow

# timing names (seconds, cpu_s, wall_time_s, elapsed, ...), not the "second" colour or tree of a table
TIMING = re.compile(r"(^|_)(seconds|elapsed|runtime|duration)(_|$)"
                    r"|(^|_)(wall|cpu)(_time)?(_s)?$|(^|_)time_s$", re.IGNORECASE)


def test_no_result_table_has_a_timing_column(smoke_run):
    results = smoke_run / "results"
    not_results = ("logs", "benchmarks", "accuracy")
    tables = [p for p in results.rglob("*.csv") if p.relative_to(results).parts[0] not in not_results]
    assert len(tables) > 50
    timed = {str(p.relative_to(results)): [c for c in pd.read_csv(p, nrows=0).columns if TIMING.search(c)]
             for p in tables}
    assert {name: columns for name, columns in timed.items() if columns} == {}


def test_sidecars_record_the_wall_time_instead(smoke_run):
    sidecar = smoke_run / "results/meanfield/traversal_scans.csv.provenance.json"
    assert '"wall_time_s"' in sidecar.read_text()
