"""Mean-field accuracy against cost: traversal-time error across grid sizes and time steps."""

from tangle import io
from tangle.accuracy import accuracy_table
from tangle.meanfield.study import MeanFieldStudy, accuracy_rows
from tangle.script import job

with job(snakemake) as ctx:  # noqa: F821 (injected by Snakemake)
    study = MeanFieldStudy.from_config(snakemake.params.meanfield)  # noqa: F821
    table = accuracy_table(accuracy_rows(study))
    io.write_csv(table, snakemake.output.table, ctx.provenance(study))  # noqa: F821
