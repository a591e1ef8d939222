"""The jobs, memory and projected time of the blockwise SEM chain on the input and larger cubes."""

from pathlib import Path

from tangle import io
from tangle.script import job
from tangle.workflow.sem import SemConfig, input_shape, log, plan_report

with job(snakemake, SemConfig) as ctx:
    shape, voxel = input_shape(ctx.config, snakemake.input.get("stack"))
    report = plan_report(ctx.config, shape, voxel)
    log.info("plan of the blockwise chain:\n%s", report)
    with io.atomic_path(snakemake.output.plan) as tmp:
        Path(tmp).write_text(report)
    io.write_provenance(snakemake.output.plan, ctx.provenance(shape=list(shape), voxel_um=voxel))
