"""Long, fine scans of traversal time against sigma0 -> phi_max and against width (paper rows)."""

from tangle import io
from tangle.meanfield.study import MeanFieldStudy, divergence_scans
from tangle.script import job

with job(snakemake) as ctx:  # noqa: F821 (injected by Snakemake)
    study = MeanFieldStudy.from_config(snakemake.params.meanfield)  # noqa: F821
    io.write_csv(divergence_scans(study), snakemake.output.table, ctx.provenance(study))  # noqa: F821
