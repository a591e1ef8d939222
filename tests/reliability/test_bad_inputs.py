"""Bad input files are refused where they are read, with a message that names the file and the
problem: a truncated TIFF, a 2-D image where a stack belongs, NaN and infinite voxels (the audit's
messages said "must be a 3-D grey-level array ... got shape (48, 48)" and "autodetected range of
[nan, nan] is not finite")."""

import numpy as np
import pytest
import tifffile

from tangle.sem.stack_io import check_finite, create_zarr, read_stack, write_tiff


def test_truncated_tiff_is_named(tmp_path):
    img = np.random.default_rng(0).integers(0, 255, (48, 48, 48), dtype=np.uint8)
    write_tiff(tmp_path / "full.tif", img, 0.5)
    data = (tmp_path / "full.tif").read_bytes()
    with tifffile.TiffFile(tmp_path / "full.tif") as tif:
        end = tif.series[0].dataoffset + tif.series[0].nbytes  # the pixels end here, page tags follow
    for cut in (len(data) // 2, end - 100):
        (tmp_path / "cut.tif").write_bytes(data[:cut])
        with pytest.raises(ValueError, match=r"cut.tif is truncated: .*(should end at byte|announce 48)"):
            read_stack(tmp_path / "cut.tif")
    np.testing.assert_array_equal(read_stack(tmp_path / "full.tif").read(), img)


def test_a_two_dimensional_image_is_named(tmp_path):
    tifffile.imwrite(tmp_path / "flat.tif", np.zeros((30, 40), np.uint8))
    with pytest.raises(ValueError, match=r"flat.tif is a 2-D image of shape \(30, 40\); the SEM chain needs "
                                         r"one 3-D grey-level stack"):
        read_stack(tmp_path / "flat.tif", voxel_um=0.5)


@pytest.mark.parametrize(("value", "counts"),
                         [(np.nan, "3 NaN and 0 infinite"), (np.inf, "0 NaN and 3 infinite")])
def test_non_finite_voxels_are_named(tmp_path, value, counts):
    img = np.random.default_rng(1).random((70, 8, 9)).astype(np.float32)
    img[66, 2, 3] = img[66, 2, 4] = img[69, 0, 0] = value  # beyond the first slab of 64
    create_zarr(tmp_path / "s.zarr", img.shape, img.dtype, 0.5)[...] = img
    stack = read_stack(tmp_path / "s.zarr")
    with pytest.raises(ValueError, match=rf"has {counts} voxels \(the first at z, y, x = \(66, 2, 3\)\)"):
        check_finite(stack)
    img[~np.isfinite(img)] = 0
    create_zarr(tmp_path / "ok.zarr", img.shape, img.dtype, 0.5)[...] = img
    check_finite(read_stack(tmp_path / "ok.zarr"))  # finite: no error
