"""Figure 4b: traversal times over the (sigma0, w) grid of square barriers."""

from tangle import io
from tangle.meanfield.study import MeanFieldStudy, traversal_grid
from tangle.script import job

with job(snakemake) as ctx:  # noqa: F821 (injected by Snakemake)
    study = MeanFieldStudy.from_config(snakemake.params.meanfield)  # noqa: F821
    table = traversal_grid(study)
    ctx.log.info("statuses: %s", table["status"].value_counts().to_dict())
    io.write_csv(table, snakemake.output.table, ctx.provenance(study))  # noqa: F821
