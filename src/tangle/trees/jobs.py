"""How tree ensembles are split into workflow jobs: phase-map cells and replicate blocks.

A cell name is ``lam<Lambda>_th<theta_deg>`` (``%g`` formatting); replicate block k of an ensemble
of n with block size m holds replicates [k m, min((k + 1) m, n)). Seeds depend on the replicate
index only, so the split never changes the numbers.
"""

from __future__ import annotations

import re

_CELL = re.compile(r"^lam(?P<lam>[0-9.eE+-]+)_th(?P<th>[0-9.eE+-]+)$")


def cell_name(lam: float, theta_deg: float) -> str:
    """The wildcard value of one (Lambda, theta) cell."""
    return f"lam{float(lam):g}_th{float(theta_deg):g}"


def parse_cell(cell: str) -> tuple[float, float]:
    """(Lambda, theta_deg) of a cell name made by :func:`cell_name`."""
    m = _CELL.match(cell)
    if m is None:
        raise ValueError(f"cell={cell!r} is not of the form lam<Lambda>_th<theta_deg>")
    return float(m["lam"]), float(m["th"])


def phase_cells(lambdas, thetas_deg) -> list[str]:
    """Every (Lambda, theta) cell of the phase map, Lambda-major."""
    return [cell_name(lam, th) for lam in lambdas for th in thetas_deg]


def block_ids(n: int, block_size: int) -> list[int]:
    """Indices of the replicate blocks covering ``n`` replicates."""
    if n < 0 or block_size < 1:
        raise ValueError(f"n={n}, block_size={block_size}; need n >= 0 and block_size >= 1")
    return list(range(-(-n // block_size)))


def block_range(block: int, n: int, block_size: int) -> tuple[int, int]:
    """The replicate range [start, stop) of ``block``."""
    ids = block_ids(n, block_size)
    if int(block) not in ids:
        raise ValueError(f"block={block}; allowed 0..{len(ids) - 1} for n={n}, size {block_size}")
    start = int(block) * block_size
    return start, min(start + block_size, n)
