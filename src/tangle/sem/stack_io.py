"""Reading and writing voxel stacks: TIFF (tifffile), HDF5 (h5py, dataset path) and Zarr, with the
voxel size (um, z y x, anisotropic allowed) from config or file metadata.

Readers return a :class:`Stack` whose ``data`` is sliceable without loading the whole file (a
memory map, HDF5 dataset or Zarr array), so large stacks can be processed in blocks.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np
import tifffile
import zarr

from tangle.sem.segment import check_voxel

SUFFIXES = {
    ".tif": "tiff",
    ".tiff": "tiff",
    ".h5": "hdf5",
    ".hdf5": "hdf5",
    ".hdf": "hdf5",
    ".zarr": "zarr",
}
_UNIT_UM = {"um": 1.0, "micron": 1.0, "\\u00B5m": 1.0, "µm": 1.0, "nm": 1e-3, "mm": 1e3}


@dataclass
class Stack:
    """A 3-D stack (z, y, x) and its voxel size in um; ``data`` supports numpy slicing."""

    data: object
    voxel_um: np.ndarray
    source: str

    @property
    def shape(self) -> tuple[int, int, int]:
        return tuple(int(s) for s in self.data.shape)

    def read(self) -> np.ndarray:
        return np.asarray(self.data[...])


def stack_format(path: str | Path) -> str:
    """'tiff', 'hdf5' or 'zarr' from the file suffix."""
    suffix = Path(path).suffix.lower()
    if suffix not in SUFFIXES:
        raise ValueError(f"stack {path}: unknown suffix {suffix!r}; use one of {sorted(SUFFIXES)}")
    return SUFFIXES[suffix]


def _tiff_voxel(tif: tifffile.TiffFile) -> np.ndarray | None:
    """Voxel size (um) from ImageJ metadata (spacing, unit) and the X/Y resolution tags."""
    ij = tif.imagej_metadata or {}
    page = tif.pages[0]
    tags = page.tags
    if "XResolution" not in tags or "spacing" not in ij:
        return None
    scale = _UNIT_UM.get(str(ij.get("unit", "um")), None)
    if scale is None:
        return None
    xr = tags["XResolution"].value
    yr = tags["YResolution"].value if "YResolution" in tags else xr
    x = xr[1] / xr[0] * scale
    y = yr[1] / yr[0] * scale
    return np.array([float(ij["spacing"]) * scale, y, x])


def _resolve_voxel(path, from_file, voxel_um) -> np.ndarray:
    if voxel_um is None and from_file is None:
        raise ValueError(
            f"stack {path}: no voxel size in the file metadata; set voxel_um "
            "(um per voxel, z y x) in the config"
        )
    if voxel_um is None:
        return check_voxel(from_file)
    given = check_voxel(voxel_um)
    if from_file is not None and not np.allclose(given, from_file, rtol=0.01):
        raise ValueError(
            f"stack {path}: configured voxel_um={given.tolist()} disagrees with the "
            f"file metadata {np.round(from_file, 6).tolist()} um"
        )
    return given


def _check_3d(path, data) -> None:
    if len(data.shape) != 3 or min(data.shape) < 2:
        raise ValueError(
            f"stack {path} must be a 3-D grey-level array (z, y, x), got shape {tuple(data.shape)}"
        )
    if not (np.issubdtype(data.dtype, np.integer) or np.issubdtype(data.dtype, np.floating)):
        raise ValueError(f"stack {path} has dtype {data.dtype}; need integers or floats")


def read_stack(path: str | Path, voxel_um=None, dataset: str | None = None) -> Stack:
    """Open a TIFF, HDF5 (``dataset`` path, optional when the file holds one dataset) or Zarr
    stack. ``voxel_um`` (one or three um) overrides missing metadata and must agree with present
    metadata within 1 %. HDF5/Zarr metadata: attribute ``voxel_um`` or ``element_size_um``."""
    path = Path(path)
    fmt = stack_format(path)
    if not path.exists():
        raise FileNotFoundError(f"stack {path} does not exist")
    try:
        if fmt == "tiff":
            with tifffile.TiffFile(path) as tif:
                from_file = _tiff_voxel(tif)
            try:
                data = tifffile.memmap(path, mode="r")
            except ValueError:
                data = tifffile.imread(path)
        elif fmt == "hdf5":
            f = h5py.File(path, "r")
            if dataset is None:
                names = [k for k in f if isinstance(f[k], h5py.Dataset)]
                if len(names) != 1:
                    raise ValueError(f"stack {path}: name the dataset (one of {names})")
                dataset = names[0]
            if dataset not in f:
                raise ValueError(f"stack {path}: no dataset {dataset!r}")
            data = f[dataset]
            from_file = _attr_voxel(data.attrs)
        else:
            node = zarr.open(str(path), mode="r")
            if dataset is not None:
                node = node[dataset]
            if not isinstance(node, zarr.Array):
                raise ValueError(f"stack {path}: it is a Zarr group; name the array as dataset")
            data = node
            from_file = _attr_voxel(node.attrs)
    except (OSError, KeyError, tifffile.TiffFileError) as err:
        raise ValueError(f"cannot read stack {path} as {fmt}: {err}") from err
    _check_3d(path, data)
    return Stack(data, _resolve_voxel(path, from_file, voxel_um), str(path))


def _attr_voxel(attrs) -> np.ndarray | None:
    for key in ("voxel_um", "element_size_um"):
        if key in attrs:
            return np.broadcast_to(np.asarray(attrs[key], dtype=np.float64).reshape(-1), (3,)).copy()
    return None


def write_tiff(path: str | Path, image: np.ndarray, voxel_um) -> None:
    """ImageJ-hyperstack TIFF with the voxel size in its metadata (um)."""
    v = check_voxel(voxel_um)
    tifffile.imwrite(
        path,
        image,
        imagej=True,
        resolution=(1.0 / v[2], 1.0 / v[1]),
        metadata={"spacing": float(v[0]), "unit": "um", "axes": "ZYX"},
    )


def create_zarr(path: str | Path, shape, dtype, voxel_um, chunks=(128, 128, 128)) -> zarr.Array:
    """An empty Zarr array with its voxel size (um) as attribute ``voxel_um``."""
    arr = zarr.open_array(
        str(path),
        mode="w",
        shape=tuple(shape),
        dtype=dtype,
        chunks=tuple(min(c, s) for c, s in zip(chunks, shape, strict=True)),
    )
    arr.attrs["voxel_um"] = check_voxel(voxel_um).tolist()
    return arr


def write_hdf5(path: str | Path, image: np.ndarray, voxel_um, dataset: str = "stack") -> None:
    """HDF5 file with the stack at ``dataset`` and attribute ``element_size_um``."""
    with h5py.File(path, "w") as f:
        d = f.create_dataset(dataset, data=image, chunks=True)
        d.attrs["element_size_um"] = check_voxel(voxel_um)
