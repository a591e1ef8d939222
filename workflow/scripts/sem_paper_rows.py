"""Figure 2f rows (branch count, mean z, shares with z >= 1 and >= 2) for the paper comparison."""

from tangle import io, paper
from tangle.script import job
from tangle.sem.jobs import paper_rows

with job(snakemake) as ctx:  # noqa: F821 (injected by Snakemake)
    coordination = io.read_csv(snakemake.input.coordination)  # noqa: F821
    rows = paper_rows(coordination, synthetic=bool(snakemake.params.synthetic))  # noqa: F821
    paper.write_rows(rows, snakemake.output.table)  # noqa: F821
