"""Join every area's reproduced rows with the paper's reported values."""

from tangle import io, paper
from tangle.script import job

with job(snakemake) as ctx:  # noqa: F821 (injected by Snakemake)
    table = paper.comparison_table([io.read_csv(p) for p in snakemake.input.rows])  # noqa: F821
    io.write_csv(table, snakemake.output.csv, ctx.provenance())  # noqa: F821
    with io.atomic_path(snakemake.output.md) as tmp:  # noqa: F821
        tmp.write_text(paper.comparison_markdown(table))
