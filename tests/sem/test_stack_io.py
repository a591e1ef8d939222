"""Label volumes are exported as TIFFs that Fiji and napari open (the stack files a user brings
that the chain refuses are tested in tests/reliability/test_bad_inputs.py)."""

import numpy as np
import pytest
import tifffile

from tangle.sem.stack_io import create_zarr, read_stack, write_label_tiff


@pytest.mark.parametrize(("n_labels", "dtype"), [(300, np.uint16), (70_000, np.float32)])
def test_label_tiff_round_trips_with_its_voxel_size(tmp_path, n_labels, dtype):
    rng = np.random.default_rng(2)
    labels = rng.integers(0, n_labels + 1, (5, 6, 7)).astype(np.int32)
    labels[0, 0, 0] = n_labels
    store = create_zarr(tmp_path / "l.zarr", labels.shape, np.int32, (0.5, 0.25, 0.2))
    store[...] = labels
    assert write_label_tiff(tmp_path / "l.tif", store, (0.5, 0.25, 0.2), n_labels) == np.dtype(dtype)
    back = read_stack(tmp_path / "l.tif")
    assert back.read().dtype == dtype
    np.testing.assert_array_equal(back.read().astype(np.int64), labels)
    np.testing.assert_allclose(back.voxel_um, (0.5, 0.25, 0.2), rtol=1e-6)
    with tifffile.TiffFile(tmp_path / "l.tif") as tif:
        assert tif.is_imagej and tif.imagej_metadata["unit"] == "um"
    with pytest.raises(ValueError, match="2\\^24"):
        write_label_tiff(tmp_path / "x.tif", store, 0.5, 2**24)
