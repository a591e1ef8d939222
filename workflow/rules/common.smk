# Shared helpers and registries; validates the config before any rule is defined or any job runs.
# This file holds no rules (Snakemake's lint forbids mixing rules and functions in one file).
import sys
from pathlib import Path

from tangle.config import ConfigError, validate_config

try:
    validate_config(config, Path(workflow.current_basedir).parent / "schemas")
except ConfigError as err:
    sys.exit(f"tangle: {err}")


# Registries that the area rule files append to and the target rules read.
# FIGURES: figure target names; each has results/figures/<name>.png and .pdf.
# PAPER_ROWS: tables of tangle.paper.Reproduced rows, joined by the `paper` rule.
# ACCURACY_TABLES: accuracy-vs-cost tables (columns in docs/developing.md), drawn by `accuracy`.
FIGURES = []
PAPER_ROWS = []
ACCURACY_TABLES = []


wildcard_constraints:
    replicate_block=r"\d+",


def figure_outputs(name):
    """The two files of figure target ``name``."""
    return multiext(f"results/figures/{name}", ".png", ".pdf")


def log_path(rule_name, *wildcard_names):
    """The log file of a rule, carrying the rule's wildcards."""
    suffix = "".join(f"_{{{w}}}" for w in wildcard_names)
    return f"results/logs/{rule_name}{suffix}.log"


def benchmark_path(rule_name, *wildcard_names):
    """The benchmark TSV of a rule, carrying the rule's wildcards."""
    suffix = "".join(f"_{{{w}}}" for w in wildcard_names)
    return f"results/benchmarks/{rule_name}{suffix}.tsv"
