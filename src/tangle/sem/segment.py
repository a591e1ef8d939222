"""Cells from an SBF-SEM (or fluorescence-like) stack: drift correction, smoothing, the stack's
appearance (:mod:`tangle.sem.appearance`: detected or configured) and orientation (cells brighter
than resin), then one of two labellings:

- walls brighter than the cytoplasm once oriented (bright walls on dark resin, dark walls on
  bright resin): three-class thresholds (resin, cytoplasm, wall), markers deep in the cytoplasm
  and a watershed on that depth (:func:`watershed_cells`);
- no walls, or walls as dark as the resin once oriented (filled cells; dark walls on dark resin):
  Otsu's threshold, markers at the h-maxima of the depth in the cells and a watershed on the
  depth, cells grown by the wall thickness when walls are configured (:func:`interior_cells`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage
from skimage.filters import threshold_otsu
from skimage.morphology import local_maxima, reconstruction
from skimage.segmentation import expand_labels, watershed

from tangle.sem.appearance import (
    APPEARANCES,
    RESIN_POLARITIES,
    Appearance,
    orient,
    resolve_appearance,
    touching_share,
    with_septa,
)

SLICE_GAINS = ("auto", "median", "none")
# filled cells whose cytoplasm-resin contrast is under this many sds of the cytoplasm are textured
TEXTURED_CONTRAST = 4.0
# ... and are labelled at a smoothing of this many voxels (the texture's grain)
TEXTURE_SMOOTH_VOXELS = 2.0


@dataclass(frozen=True)
class SegmentParams:
    """Cell segmentation knobs (um, um^3). ``appearance`` ("auto" or one of
    :data:`~tangle.sem.appearance.APPEARANCES`) and ``resin`` ("auto", "dark", "bright") override
    detection; ``neck_ratio``: cells without bright walls are split where the depth in the
    foreground at the neck between two centres is below ``neck_ratio`` of the shallower centre's
    depth (a marker per h-maximum of the log depth, dynamic -log(neck_ratio)); ``wall_um`` the wall
    thickness (um) cells are grown by when their walls are as dark as the resin; ``slice_gains``:
    whether every z-slice is scaled to the median of all slice medians (slice-wise brightness
    drift of SBF-SEM): "median", "none" (stacks whose slice median is a background that does not
    drift, e.g. confocal fluorescence) or "auto" ("median", but "none" for stacks taken as
    filled)."""

    smooth_um: float = 0.2
    marker_depth_um: float = 0.8
    min_cell_volume_um3: float = 8.0
    max_median_cell_volume_um3: float = 5000.0
    max_foreground: float = 0.9
    threshold_sample: int = 2_000_000
    appearance: str = "auto"
    resin: str = "auto"
    neck_ratio: float = 0.85
    wall_um: float = 0.25
    slice_gains: str = "auto"

    def __post_init__(self):
        if self.appearance != "auto" and self.appearance not in APPEARANCES:
            raise ValueError(f"appearance={self.appearance!r} must be 'auto' or one of {APPEARANCES}")
        if self.resin != "auto" and self.resin not in RESIN_POLARITIES:
            raise ValueError(f"resin={self.resin!r} must be 'auto' or one of {RESIN_POLARITIES}")
        if not 0.0 < self.neck_ratio < 1.0:
            raise ValueError(f"neck_ratio={self.neck_ratio} must be in (0, 1)")
        if self.slice_gains not in SLICE_GAINS:
            raise ValueError(f"slice_gains={self.slice_gains!r} must be one of {SLICE_GAINS}")
        if not 0.0 <= self.wall_um <= 2.0:
            raise ValueError(f"wall_um={self.wall_um} must be in [0, 2] um")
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
    """Labels (int32, 0 = resin), the drift-corrected, smoothed and oriented image (cells brighter
    than resin), the resin | cell threshold ``low``, ``high`` (the cytoplasm | wall threshold where
    walls are bright once oriented, else the cytoplasm level; contacts are scaled by it), the
    appearance used, whether the z-slices were scaled by their medians (``slice_gains``; else
    left as they are) and the Gaussian sigma the cells were labelled at (``smooth_um``, um; see
    :func:`look_smooth_um`)."""

    labels: np.ndarray
    smooth: np.ndarray
    low: float
    high: float
    appearance: Appearance | None = None
    slice_gains: bool = True
    smooth_um: float = 0.0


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


def look_smooth_um(smooth_um: float, appearance: Appearance, voxel_um) -> float:
    """The Gaussian sigma (um) cells of ``appearance`` are labelled at: ``smooth_um``, but at least
    :data:`TEXTURE_SMOOTH_VOXELS` of the largest voxel side for textured filled cells: oriented
    walls "none" (no walls or septa to keep thin) and a cytoplasm whose contrast against the resin
    is under :data:`TEXTURED_CONTRAST` of its own spread (``interior_contrast`` of
    :func:`~tangle.sem.appearance.wall_statistics`; confocal nuclei score 1.3 to 1.6, smooth
    synthetic and drawn cells 10 or more)."""
    textured = appearance.stats.get("interior_contrast", math.nan) < TEXTURED_CONTRAST
    if appearance.oriented_walls == "none" and textured:
        return max(float(smooth_um), TEXTURE_SMOOTH_VOXELS * float(check_voxel(voxel_um).max()))
    return float(smooth_um)


def oriented_smooth(image: np.ndarray, voxel_um, smooth_um: float, gains, appearance: Appearance | None):
    """:func:`normalise` then :func:`~tangle.sem.appearance.orient`: the image as the segmentation
    saw it (cells brighter than resin); ``appearance`` None leaves the orientation as it is."""
    smooth = normalise(image, voxel_um, smooth_um, gains)
    return smooth if appearance is None else orient(smooth, appearance)


def voxel_sample(smooth: np.ndarray, sample: int, rng: np.random.Generator) -> np.ndarray:
    """``sample`` voxels of ``smooth`` drawn at random (with replacement), or all of them when it
    holds no more: the sample the resin | cell threshold is taken from."""
    flat = smooth.reshape(-1)
    return flat[rng.integers(0, flat.size, sample)] if flat.size > sample else flat


def thresholds(smooth: np.ndarray, voxel_um, flat: np.ndarray):
    """Resin | cell threshold (Otsu on the voxel sample ``flat``) and cytoplasm | wall threshold:
    midway between the cytoplasm level (median of voxels deeper than 1 um in the cells) and the
    wall level (99th percentile of the sampled cell voxels)."""
    low = _resin_threshold(flat)
    cytoplasm = float(np.median(smooth[_deep_foreground(smooth, low, voxel_um)]))
    wall = float(np.percentile(flat[flat > low], 99.0))
    return low, 0.5 * (cytoplasm + wall)


def _resin_threshold(flat: np.ndarray) -> float:
    if float(flat.max() - flat.min()) <= 0:
        raise ValueError("the stack has constant intensity: no cells to segment")
    return float(threshold_otsu(flat))


def _deep_foreground(smooth: np.ndarray, low: float, voxel_um) -> np.ndarray:
    deep = ndimage.distance_transform_edt(smooth > low, sampling=check_voxel(voxel_um)) > 1.0
    if not deep.any():
        raise ValueError(
            "no foreground region thicker than 2 um: the stack holds no cells (or voxel_um is wrong)"
        )
    return deep


def segment_cells(image: np.ndarray, voxel_um, params: SegmentParams, seed: int = 0) -> Segmentation:
    """Label every cell of a grey-level stack.

    The slices are scaled to a common median (unless ``params.slice_gains`` says not) and
    smoothed; the appearance is detected (:func:`~tangle.sem.appearance.resolve_appearance`)
    unless ``params`` sets it; the stack is oriented so cells are brighter than resin and labelled
    by :func:`label_cells`. Cells found without walls whose close pairs hardly touch are taken to
    have walls as dark as the resin (:func:`~tangle.sem.appearance.with_septa`) and grown by
    ``params.wall_um``.

    Parameters
    ----------
    image : ndarray, shape (nz, ny, nx)
        Grey levels (integers or floats, finite).
    voxel_um : float or sequence of 3 floats
        Voxel size (um, z y x).
    params : SegmentParams
    seed : int
        Seed of the random voxel samples the thresholds are taken from.

    Returns
    -------
    Segmentation
        Labels 1..n (int32, shape of ``image``), the oriented smoothed image (float32), the
        thresholds and the appearance used (``Segmentation.appearance``).

    Raises
    ------
    ValueError
        When the stack holds no cell of at least ``min_cell_volume_um3``, when the median cell
        exceeds ``max_median_cell_volume_um3`` (a voxel size far too large), or when more than
        ``max_foreground`` of it is foreground (wrong contrast, a mask, or no resin).
    """
    voxel = check_voxel(voxel_um)
    flat = np.ones(np.shape(image)[0], dtype=np.float32)
    smooth = normalise(image, voxel, params.smooth_um, flat if params.slice_gains == "none" else None)
    look = resolve_appearance(smooth, voxel, np.random.default_rng(seed), params.appearance, params.resin)
    scaled = uses_slice_gains(params, look)
    if not scaled and params.slice_gains == "auto":
        smooth = normalise(image, voxel, params.smooth_um, flat)
    gains = None if scaled else flat
    smooth = orient(smooth, look)
    low, high, labels = _thresholds_and_labels(smooth, voxel, look, params, seed)
    if look.oriented_walls == "none" and labels.max() > 0:
        look = with_septa(look, touching_share(labels, smooth, voxel))
        if look.oriented_walls == "dark":
            labels = grow_by_wall(labels, voxel, params.wall_um)
    sigma = look_smooth_um(params.smooth_um, look, voxel)
    if sigma != params.smooth_um:
        smooth = oriented_smooth(image, voxel, sigma, gains, look)
        low, high, labels = _thresholds_and_labels(smooth, voxel, look, params, seed)
    check_cell_sizes(labels, voxel, params)
    return Segmentation(labels, smooth, low, high, look, scaled, sigma)


def _thresholds_and_labels(smooth: np.ndarray, voxel, look: Appearance, params: SegmentParams, seed: int):
    """The two thresholds of the oriented ``smooth`` stack (foreground share checked) and its
    cell labels."""
    low, high = cell_thresholds(smooth, voxel, look, params.threshold_sample, np.random.default_rng(seed))
    check_foreground(float(np.mean(smooth > low)), params, look)
    return low, high, label_cells(smooth, voxel, look, low, high, params)


def uses_slice_gains(params: SegmentParams, appearance: Appearance) -> bool:
    """Whether the z-slices are scaled to a common median: ``params.slice_gains`` "median", or "auto"
    for a stack not taken as filled (whose slice median is a background that does not drift)."""
    if params.slice_gains == "auto":
        return appearance.walls != "filled"
    return params.slice_gains == "median"


def check_foreground(share: float, params: SegmentParams, appearance: Appearance) -> None:
    """Raise ValueError when the foreground ``share`` exceeds ``params.max_foreground``."""
    if share > params.max_foreground:
        raise ValueError(
            f"{share:.0%} of the stack is foreground (limit max_foreground="
            f"{params.max_foreground}) for {appearance.describe()}: is it a mask, without resin, or "
            "of another appearance (set appearance and resin)?"
        )


def check_cell_sizes(labels: np.ndarray, voxel_um, params: SegmentParams) -> None:
    """Raise ValueError when ``labels`` hold no cell, or their median cell exceeds
    ``params.max_median_cell_volume_um3``."""
    voxel = check_voxel(voxel_um)
    if labels.max() == 0:
        raise ValueError(
            f"no cell of at least {params.min_cell_volume_um3} um^3 found: the stack "
            f"holds no cells or voxel_um={voxel.tolist()} is wrong"
        )
    counts = np.bincount(labels.ravel())[1:]
    median_um3 = float(np.median(counts[counts > 0])) * float(np.prod(voxel))
    if median_um3 > params.max_median_cell_volume_um3:
        raise ValueError(
            f"median cell volume {median_um3:.0f} um^3 exceeds "
            f"max_median_cell_volume_um3={params.max_median_cell_volume_um3}: "
            f"is voxel_um={voxel.tolist()} too large?"
        )


def cell_thresholds(smooth: np.ndarray, voxel_um, appearance: Appearance, sample: int, rng):
    """(low, high) of an oriented stack from a :func:`voxel_sample` of ``sample`` voxels:
    :func:`cell_thresholds_of_sample`."""
    return cell_thresholds_of_sample(smooth, voxel_sample(smooth, sample, rng), voxel_um, appearance)


def cell_thresholds_of_sample(smooth: np.ndarray, flat: np.ndarray, voxel_um, appearance: Appearance):
    """(low, high) of an oriented stack given its voxel sample ``flat``: :func:`thresholds` where
    walls are bright once oriented, else :func:`interior_thresholds`. A ValueError where the
    sample is of one intensity or no foreground is thicker than 2 um."""
    if appearance.oriented_walls == "bright":
        return thresholds(smooth, voxel_um, flat)
    return interior_thresholds(smooth, voxel_um, flat)


def label_cells(
    smooth: np.ndarray, voxel_um, appearance: Appearance, low: float, high: float, params: SegmentParams
) -> np.ndarray:
    """Cell labels 1..n (int32) of an oriented stack given its :func:`cell_thresholds`:
    :func:`watershed_cells` where walls are bright once oriented, else :func:`interior_cells`
    (grown by ``wall_um`` where walls are as dark as the resin)."""
    if appearance.oriented_walls == "bright":
        return watershed_cells(smooth, voxel_um, low, high, params)
    labels = interior_cells(smooth, voxel_um, low, params)
    if appearance.oriented_walls == "dark":
        labels = grow_by_wall(labels, voxel_um, params.wall_um)
    return labels


def interior_thresholds(smooth: np.ndarray, voxel_um, flat: np.ndarray):
    """Resin | cell threshold (Otsu on the voxel sample ``flat``) and the cytoplasm level (median
    of the cell voxels deeper than 1 um) of an oriented stack without bright walls."""
    low = _resin_threshold(flat)
    return low, float(np.median(smooth[_deep_foreground(smooth, low, voxel_um)]))


def interior_cells(smooth: np.ndarray, voxel_um, low: float, params: SegmentParams) -> np.ndarray:
    """Cell labels 1..n (int32) of an oriented stack without bright walls: the foreground above
    ``low`` with enclosed holes filled, one marker per h-maximum of the log depth in it (dynamic
    -log(``neck_ratio``): a neck shallower than that share of a centre's depth splits), a
    watershed on the depth, segments below ``min_cell_volume_um3`` dropped."""
    voxel = check_voxel(voxel_um)
    foreground = ndimage.binary_fill_holes(smooth > low)
    depth = ndimage.distance_transform_edt(foreground, sampling=voxel).astype(np.float32)
    log_depth = np.log(np.maximum(depth, np.float32(0.5 * voxel.min())))
    markers = dome_markers(log_depth, -np.log(params.neck_ratio))
    labels = watershed(-depth, markers, mask=foreground).astype(np.int32)
    del markers, depth, foreground
    return drop_small(labels, params.min_cell_volume_um3 / float(np.prod(voxel)))


def grow_by_wall(labels: np.ndarray, voxel_um, wall_um: float) -> np.ndarray:
    """Cells whose walls are as dark as the resin grown into the background by ``wall_um`` plus
    half a voxel (the boundary voxel that a resin | cytoplasm threshold leaves out)."""
    voxel = check_voxel(voxel_um)
    return expand_labels(labels, distance=wall_um + 0.5 * float(voxel.min()), spacing=voxel)


def dome_markers(depth: np.ndarray, dynamic: float) -> np.ndarray:
    """Labels (int32) of the h-maxima of ``depth`` with dynamic ``dynamic``: the plateaus of its
    h-maximum transform (a reconstruction by dilation of ``depth - dynamic`` under ``depth``),
    each one connected region per dome however many equal tops it has."""
    cut = reconstruction(depth - np.float32(dynamic), depth, method="dilation").astype(np.float32)
    peaks = local_maxima(cut, connectivity=depth.ndim, allow_borders=True)
    markers, _ = ndimage.label(peaks, structure=np.ones((3,) * depth.ndim, dtype=bool))
    return markers.astype(np.int32)


def drop_small(labels: np.ndarray, min_voxels: float) -> np.ndarray:
    """Labels renumbered 1..n (int32) without those of fewer than ``min_voxels`` voxels."""
    counts = np.bincount(labels.ravel())
    keep = counts >= min_voxels
    keep[0] = False
    remap = np.zeros(counts.size, dtype=np.int32)
    remap[keep] = np.arange(1, int(keep.sum()) + 1, dtype=np.int32)
    return remap[labels]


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
    return drop_small(labels, params.min_cell_volume_um3 / float(np.prod(voxel)))
