"""Cells from an SBF-SEM stack: drift correction, smoothing, three-class thresholds (resin,
cytoplasm, wall), interior markers and a marker watershed on wall brightness."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage
from skimage.filters import threshold_otsu
from skimage.segmentation import watershed


@dataclass(frozen=True)
class SegmentParams:
    """Cell segmentation knobs (um, um^3)."""

    smooth_um: float = 0.2
    marker_depth_um: float = 0.8
    min_cell_volume_um3: float = 8.0
    max_median_cell_volume_um3: float = 5000.0
    max_foreground: float = 0.9
    threshold_sample: int = 2_000_000

    def __post_init__(self):
        if not 0.0 <= self.smooth_um <= 5.0:
            raise ValueError(f"smooth_um={self.smooth_um} must be in [0, 5] um")
        if not 0.0 < self.marker_depth_um <= 10.0:
            raise ValueError(f"marker_depth_um={self.marker_depth_um} must be in (0, 10] um")
        if not 0 < self.min_cell_volume_um3 < self.max_median_cell_volume_um3:
            raise ValueError(
                f"need 0 < min_cell_volume_um3={self.min_cell_volume_um3} < "
                f"max_median_cell_volume_um3={self.max_median_cell_volume_um3}"
            )
        if not 0.0 < self.max_foreground < 1.0:
            raise ValueError(f"max_foreground={self.max_foreground} must be in (0, 1)")
        if self.threshold_sample < 1000:
            raise ValueError(f"threshold_sample={self.threshold_sample} must be >= 1000")


@dataclass
class Segmentation:
    """Labels (int32, 0 = resin), the drift-corrected smoothed image, and the two thresholds."""

    labels: np.ndarray
    smooth: np.ndarray
    low: float
    high: float


def check_voxel(voxel_um) -> np.ndarray:
    """Voxel size as three positive um (z, y, x); accepts one number for isotropic voxels."""
    v = np.broadcast_to(np.asarray(voxel_um, dtype=np.float64).reshape(-1), (3,)).copy()
    if not np.all(np.isfinite(v)) or np.any(v <= 0.005) or np.any(v > 5.0):
        raise ValueError(f"voxel_um={voxel_um!r} must be positive sizes in (0.005, 5] um per voxel")
    return v


def slice_gains(medians: np.ndarray) -> np.ndarray:
    """Per-slice gain that brings every slice median to the median of all (slice drift)."""
    med = np.asarray(medians, dtype=np.float64)
    med = np.where(med > 0, med, max(float(med.max()), 1e-6))
    return (np.median(med) / med).astype(np.float32)


def normalise(image: np.ndarray, voxel_um, smooth_um: float, gains=None) -> np.ndarray:
    """Float32 image with every z-slice scaled by its gain (default: from the slices' own
    medians, see :func:`slice_gains`), then smoothed."""
    img = np.asarray(image, dtype=np.float32)
    if img.ndim != 3:
        raise ValueError(f"image must be a 3-D stack (z, y, x), got shape {img.shape}")
    if gains is None:
        gains = slice_gains(np.median(img.reshape(img.shape[0], -1), axis=1))
    img = img * np.asarray(gains, dtype=np.float32)[:, None, None]
    if smooth_um > 0:
        img = ndimage.gaussian_filter(img, sigma=smooth_um / check_voxel(voxel_um), mode="nearest")
    return img


def thresholds(smooth: np.ndarray, voxel_um, sample: int, rng: np.random.Generator):
    """Resin | cell threshold (Otsu on a random voxel sample) and cytoplasm | wall threshold: midway
    between the cytoplasm level (median of voxels deeper than 1 um in the cells) and the wall level
    (99th percentile of cell voxels)."""
    flat = smooth.reshape(-1)
    if flat.size > sample:
        flat = flat[rng.integers(0, flat.size, sample)]
    if float(flat.max() - flat.min()) <= 0:
        raise ValueError("the stack has constant intensity: no cells to segment")
    low = float(threshold_otsu(flat))
    foreground = smooth > low
    deep = ndimage.distance_transform_edt(foreground, sampling=check_voxel(voxel_um)) > 1.0
    if not deep.any():
        raise ValueError(
            "no foreground region thicker than 2 um: the stack holds no cells (or voxel_um is wrong)"
        )
    cytoplasm = float(np.median(smooth[deep]))
    wall = float(np.percentile(flat[flat > low], 99.0))
    return low, 0.5 * (cytoplasm + wall)


def segment_cells(image: np.ndarray, voxel_um, params: SegmentParams, seed: int = 0) -> Segmentation:
    """Label every cell of ``image`` (z, y, x) with voxel size ``voxel_um`` (um).

    Raises ValueError when the stack holds no cell of at least ``min_cell_volume_um3``, when the
    median cell exceeds ``max_median_cell_volume_um3`` (a voxel size far too large), or when more
    than ``max_foreground`` of it is foreground (wrong contrast, a mask, or no resin).
    """
    voxel = check_voxel(voxel_um)
    smooth = normalise(image, voxel, params.smooth_um)
    low, high = thresholds(smooth, voxel, params.threshold_sample, np.random.default_rng(seed))
    share = float(np.mean(smooth > low))
    if share > params.max_foreground:
        raise ValueError(
            f"{share:.0%} of the stack is foreground (limit max_foreground="
            f"{params.max_foreground}): is it a mask, inverted, or without resin?"
        )
    labels = watershed_cells(smooth, voxel, low, high, params)
    if labels.max() == 0:
        raise ValueError(
            f"no cell of at least {params.min_cell_volume_um3} um^3 found: the stack "
            f"holds no cells or voxel_um={voxel.tolist()} is wrong"
        )
    counts = np.bincount(labels.ravel())[1:]
    median_um3 = float(np.median(counts)) * float(np.prod(voxel))
    if median_um3 > params.max_median_cell_volume_um3:
        raise ValueError(
            f"median cell volume {median_um3:.0f} um^3 exceeds "
            f"max_median_cell_volume_um3={params.max_median_cell_volume_um3}: "
            f"is voxel_um={voxel.tolist()} too large?"
        )
    return Segmentation(labels, smooth, low, high)


def watershed_cells(
    smooth: np.ndarray, voxel_um, low: float, high: float, params: SegmentParams
) -> np.ndarray:
    """Cell labels 1..n (int32) of a normalised, smoothed image given its thresholds: markers where
    the cytoplasm is deeper than ``marker_depth_um``, a watershed on that depth within the
    foreground, segments below ``min_cell_volume_um3`` dropped."""
    voxel = check_voxel(voxel_um)
    foreground = smooth > low
    depth = ndimage.distance_transform_edt(foreground & (smooth < high), sampling=voxel)
    markers, _ = ndimage.label(depth > params.marker_depth_um)
    # flood inward depth first; walls (depth 0) go to the nearest interior, so septa split midway
    # and a cell's outer wall stays with it
    labels = watershed(-depth.astype(np.float32), markers, mask=foreground).astype(np.int32)
    del markers, depth
    counts = np.bincount(labels.ravel())
    keep = counts >= params.min_cell_volume_um3 / float(np.prod(voxel))
    keep[0] = False
    remap = np.zeros(counts.size, dtype=np.int32)
    remap[keep] = np.arange(1, int(keep.sum()) + 1, dtype=np.int32)
    return remap[labels]
