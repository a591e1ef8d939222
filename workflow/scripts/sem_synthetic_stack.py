"""Grow and render the default synthetic SEM stack with its ground truth."""

from tangle.provenance import to_json
from tangle.script import job
from tangle.sem.jobs import write_synthetic
from tangle.sem.settings import SemSettings

with job(snakemake) as ctx:  # noqa: F821 (injected by Snakemake)
    settings = SemSettings.from_config(snakemake.params.sem)  # noqa: F821
    out = snakemake.output  # noqa: F821
    summary = write_synthetic(settings, ctx.seed, out.image, out.labels, out.cells, out.bonds)
    ctx.log.info("synthetic stack: %s", to_json(summary))
