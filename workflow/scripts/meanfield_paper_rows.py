"""Figure 4a/4b statements of the paper against the mean-field tables."""

from tangle import io, paper
from tangle.meanfield.study import MeanFieldStudy, paper_rows
from tangle.script import job

with job(snakemake) as ctx:  # noqa: F821 (injected by Snakemake)
    inp = snakemake.input  # noqa: F821
    study = MeanFieldStudy.from_config(snakemake.params.meanfield)  # noqa: F821
    rows = paper_rows(study, io.read_csv(inp.push_summary), io.read_csv(inp.grid),
                      io.read_csv(inp.scans))
    paper.write_rows(rows, snakemake.output.table)  # noqa: F821
    io.write_provenance(snakemake.output.table, ctx.provenance(study))  # noqa: F821
