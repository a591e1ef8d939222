"""Writing and reading tables and figures atomically, each with a provenance sidecar.

Every output ``X`` gets ``X.provenance.json`` beside it (see :mod:`tangle.provenance`). Writes go to
a temporary file in the same folder and are renamed into place, so a failure never leaves a
half-written output behind.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path

import pandas as pd

from tangle.provenance import to_json


@contextlib.contextmanager
def atomic_path(path: str | Path):
    """Yield a temporary path beside ``path``; rename it onto ``path`` only if the block succeeds."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=path.suffix, dir=path.parent)
    os.close(fd)
    try:
        yield Path(tmp)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def provenance_path(path: str | Path) -> Path:
    path = Path(path)
    return path.with_name(path.name + ".provenance.json")


def write_provenance(path: str | Path, prov: dict) -> None:
    """Write the provenance sidecar of ``path``."""
    with atomic_path(provenance_path(path)) as tmp:
        tmp.write_text(to_json(prov))


def write_csv(table: pd.DataFrame, path: str | Path, prov: dict | None = None) -> None:
    """Write ``table`` as CSV atomically, and its provenance sidecar when given."""
    with atomic_path(path) as tmp:
        table.to_csv(tmp, index=False)
    if prov is not None:
        write_provenance(path, prov)


def read_csv(path: str | Path) -> pd.DataFrame:
    """Read a table written by :func:`write_csv`, with a clear error when it is missing or empty."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"table {path} does not exist")
    try:
        return pd.read_csv(path)
    except pd.errors.EmptyDataError as err:
        raise ValueError(f"table {path} is empty") from err


def save_figure(fig, paths: list[str | Path], prov: dict | None = None, title_metadata: str = "") -> None:
    """Save a matplotlib figure to every path (format from the suffix), atomically, with provenance
    embedded in PNG/PDF metadata and written as sidecars."""
    for path in paths:
        path = Path(path)
        fmt = path.suffix.lstrip(".")
        metadata = {"Title": title_metadata} if title_metadata else {}
        if prov is not None and fmt == "png":
            metadata["Description"] = to_json(prov)
        elif prov is not None and fmt == "pdf":
            metadata["Subject"] = to_json(prov)
        with atomic_path(path) as tmp:
            fig.savefig(tmp, format=fmt, metadata=metadata, dpi=150 if fmt == "png" else None)
        if prov is not None:
            write_provenance(path, prov)
