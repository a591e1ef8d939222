"""Draw Figure 4 (panels a and b) from the mean-field tables."""

from tangle import io
from tangle.figures import fig4
from tangle.script import job

with job(snakemake) as ctx:  # noqa: F821 (injected by Snakemake)
    inp = snakemake.input  # noqa: F821
    fig = fig4.draw(io.read_csv(inp.push_profiles), io.read_csv(inp.push_summary),
                    io.read_csv(inp.tunnel_profiles), io.read_csv(inp.grid))
    io.save_figure(fig, snakemake.output, ctx.provenance(), "tangle: Figure 4a,b")  # noqa: F821
