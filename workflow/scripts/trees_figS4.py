"""Draw Figure S4 from its table."""

from tangle import io
from tangle.figures import figS4
from tangle.script import job

with job(snakemake) as ctx:  # noqa: F821 (injected by Snakemake)
    fig = figS4.draw(io.read_csv(snakemake.input.trajectories))  # noqa: F821
    io.save_figure(fig, snakemake.output, ctx.provenance(), "tangle: Figure S4")  # noqa: F821
