"""Support for the workflow's thin script adapters (``workflow/scripts/*.py``).

``with job(snakemake) as ctx:`` sends the script's stderr and logging to the rule's log, makes numba
honour the rule's ``threads``, times the job and offers ``ctx.provenance(...)`` for outputs.
"""

from __future__ import annotations

import contextlib
import logging
import sys
import time
from dataclasses import dataclass, field

from tangle import provenance


@dataclass
class JobContext:
    """What a script needs from its Snakemake job: config, seed, threads, log and timing."""

    config: dict
    seed: int
    threads: int
    inputs: list[str]
    started: float = field(default_factory=time.perf_counter)
    log: logging.Logger = field(default_factory=lambda: logging.getLogger("tangle"))

    def provenance(self, parameters=None, **extra) -> dict:
        """Provenance of this job's outputs: parameters, seed, inputs (hashed), wall time so far."""
        return provenance.record(
            parameters=parameters, seed=self.seed, inputs=self.inputs,
            wall_time_s=time.perf_counter() - self.started, **extra,
        )


@contextlib.contextmanager
def job(smk):
    """Context for one Snakemake ``script:`` job; ``smk`` is the injected ``snakemake`` object."""
    log_file = open(smk.log[0], "w", buffering=1) if smk.log else sys.stderr
    old_stderr = sys.stderr
    sys.stderr = log_file
    handler = logging.StreamHandler(log_file)
    handler.setFormatter(logging.Formatter("%(asctime)s %(levelname)s %(message)s"))
    root = logging.getLogger()
    root.addHandler(handler)
    root.setLevel(logging.INFO)
    try:
        import numba

        numba.set_num_threads(max(1, min(int(smk.threads), numba.config.NUMBA_NUM_THREADS)))
        ctx = JobContext(config=dict(smk.config), seed=int(smk.config["seed"]),
                         threads=int(smk.threads), inputs=[str(p) for p in smk.input])
        ctx.log.info("rule %s, threads %d", smk.rule, ctx.threads)
        yield ctx
        ctx.log.info("done in %.2f s", time.perf_counter() - ctx.started)
    except Exception:
        logging.getLogger("tangle").exception("job failed")
        raise
    finally:
        root.removeHandler(handler)
        sys.stderr = old_stderr
        if log_file is not old_stderr:
            log_file.close()
