"""Clusters from a transmission (brightfield) image, as the Methods describe: flat-field correction,
threshold, hole filling, a watershed to split touching clusters, size filtering and dropping
clusters cut by the field's edge.

Steps: (1) a quadratic illumination surface is fitted to the background blocks of the image and
divided out; (2) the darkness 1 - I / I_background is smoothed and thresholded (Otsu over the
pixels near objects, or a fixed value); (3) holes are filled; (4) every connected component is
split by a marker watershed (:func:`split_touching`) on an *elevation*: by default the darkness
smoothed at ``core_scale`` x the component's equivalent radius, whose maxima are the clusters'
dark cores (light passes through the most cell layers at a snowflake's centre, and through one
layer in its branches and where two clusters touch), or the Euclidean distance to the background
(the classic choice, which splits a lobed snowflake at its branches); (5) objects below
``min_diameter_um`` are removed and objects touching the edge dropped.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage
from skimage.feature import peak_local_max
from skimage.filters import threshold_otsu
from skimage.measure import block_reduce
from skimage.morphology import disk, h_maxima, remove_small_objects
from skimage.segmentation import clear_border, relabel_sequential, watershed

from tangle.images.masks import fill_holes

ELEVATIONS = ("darkness", "distance")


@dataclass(frozen=True)
class SegmentParams:
    """Segmentation knobs.

    ``smooth_um``: Gaussian sigma before thresholding; ``threshold``: darkness threshold, or
    None for Otsu; ``elevation``: what the watershed runs on, "darkness" (cores) or "distance";
    ``core_scale``: the darkness elevation's smoothing sigma as a fraction of each component's
    equivalent radius (scale-free, so the split does not depend on the magnification);
    ``watershed_footprint``: minimum marker separation as a fraction of each component's
    equivalent radius (0 disables splitting); ``watershed_depth``: how far a marker's peak must
    rise above the saddle to a higher peak, as a fraction of the component's highest elevation (0
    disables this condition); ``min_region_fraction``: a marker whose watershed region is smaller
    than this fraction of the component's largest region is dropped (a branch tip, not a
    cluster); ``min_peak_um``: a marker's minimum distance to the background; ``absorb_um``,
    ``absorb_fraction``: an object within ``absorb_um`` of one more than 1 / ``absorb_fraction``
    times its area is taken as a piece of it cut off at the threshold (a thin bud neck at low
    magnification) and merged into it (0 = never; :func:`absorb_fragments`); ``min_diameter_um``:
    size filter on the equivalent diameter;
    ``drop_border``: drop objects touching the field's edge; ``flat_field_block_px``: block size of
    the illumination fit; ``background_k``, ``near_um``: see :func:`object_threshold`.
    """

    smooth_um: float = 0.5
    threshold: float | None = None
    elevation: str = "distance"
    core_scale: float = 0.25
    watershed_footprint: float = 0.3
    watershed_depth: float = 0.35
    min_region_fraction: float = 0.0
    min_peak_um: float = 4.0
    absorb_um: float = 0.0
    absorb_fraction: float = 0.05
    min_diameter_um: float = 6.0
    drop_border: bool = True
    flat_field_block_px: int = 32
    background_k: float = 5.0
    near_um: float = 10.0

    def __post_init__(self):
        if not 0.0 <= self.smooth_um <= 20.0:
            raise ValueError(f"smooth_um={self.smooth_um} must be in [0, 20] um")
        if self.threshold is not None and not 0.0 < self.threshold < 1.0:
            raise ValueError(f"threshold={self.threshold} must be a darkness in (0, 1) or None (Otsu)")
        if not 0.0 <= self.watershed_footprint <= 2.0:
            raise ValueError(f"watershed_footprint={self.watershed_footprint} must be in [0, 2]")
        if not 0.0 <= self.watershed_depth < 1.0:
            raise ValueError(f"watershed_depth={self.watershed_depth} must be in [0, 1)")
        if self.elevation not in ELEVATIONS:
            raise ValueError(f"elevation={self.elevation!r} must be one of {ELEVATIONS}")
        if not 0.0 < self.core_scale <= 2.0 or not 0.0 <= self.min_region_fraction < 1.0:
            raise ValueError("need core_scale in (0, 2] and min_region_fraction in [0, 1)")
        if not self.min_peak_um >= 0 or not self.min_diameter_um >= 0:
            raise ValueError("min_peak_um and min_diameter_um must be >= 0")
        if not 0.0 <= self.absorb_um <= 50.0 or not 0.0 < self.absorb_fraction < 1.0:
            raise ValueError("need absorb_um in [0, 50] um and absorb_fraction in (0, 1)")
        if not self.background_k > 0 or not self.near_um > 0:
            raise ValueError("background_k and near_um must be > 0")
        if self.flat_field_block_px < 4:
            raise ValueError(f"flat_field_block_px={self.flat_field_block_px} must be >= 4")


def flat_field(image: np.ndarray, block_px: int, iterations: int = 4) -> np.ndarray:
    """Background illumination of a brightfield image (clusters dark): a quadratic surface fitted by
    least squares to the median-block intensities, refitted ``iterations`` times without the blocks
    more than three robust standard deviations darker than the fit (the clusters)."""
    whole = tuple(n - n % block_px for n in image.shape)  # full blocks only (no padding)
    blocks = block_reduce(image[: whole[0], : whole[1]], (block_px, block_px), np.median)
    by, bx = np.indices(blocks.shape).reshape(2, -1)
    centre = (block_px - 1) / 2.0
    y = (by * block_px + centre) / image.shape[0] - 0.5
    x = (bx * block_px + centre) / image.shape[1] - 0.5
    design = np.stack([np.ones_like(y), y, x, y * y, x * y, x * x], axis=1)
    values = blocks.ravel().astype(np.float64)
    keep = np.ones(values.size, dtype=bool)
    for _ in range(iterations):
        c, *_ = np.linalg.lstsq(design[keep], values[keep], rcond=None)
        resid = values - design @ c
        sd = 1.4826 * float(np.median(np.abs(resid[keep] - np.median(resid[keep])))) + 1e-12
        keep = resid > -3.0 * sd
    yy = (np.arange(image.shape[0], dtype=np.float64)[:, None] / image.shape[0]) - 0.5
    xx = (np.arange(image.shape[1], dtype=np.float64)[None, :] / image.shape[1]) - 0.5
    surface = c[0] + c[1] * yy + c[2] * xx + c[3] * yy * yy + c[4] * xx * yy + c[5] * xx * xx
    return np.maximum(surface, 1e-6 * float(np.max(np.abs(c)))).astype(np.float32)


def darkness(transmission: np.ndarray, params: SegmentParams, pixel_um: float) -> np.ndarray:
    """1 - I / I_background, smoothed; float32 (rows, cols)."""
    image = np.asarray(transmission, dtype=np.float32)
    dark = 1.0 - image / flat_field(image, params.flat_field_block_px)
    if params.smooth_um > 0:
        dark = ndimage.gaussian_filter(dark, params.smooth_um / pixel_um)
    return dark


def object_threshold(dark: np.ndarray, params: SegmentParams, pixel_um: float) -> float:
    """Otsu's threshold of the darkness over the pixels near objects, so that sparse fields (a few
    percent clusters) are split at mid-contrast rather than in the background noise.

    Objects are first found as pixels ``background_k`` robust standard deviations above the
    background median; Otsu's threshold is then taken over the pixels within ``near_um`` of them
    (a square neighbourhood).
    """
    median = float(np.median(dark))
    sd = 1.4826 * float(np.median(np.abs(dark - median)))
    rough = dark > median + params.background_k * sd
    if not rough.any():
        raise ValueError("no pixel stands out of the background: is this an empty field?")
    near = ndimage.maximum_filter(rough, size=2 * int(round(params.near_um / pixel_um)) + 1)
    return float(threshold_otsu(dark[near]))


def split_touching(mask: np.ndarray, dark: np.ndarray, params: SegmentParams, pixel_um: float) -> np.ndarray:
    """Label ``mask``'s components and split each at a marker watershed (int32 labels out).

    Per component (equivalent radius r px): the elevation is the darkness ``dark`` smoothed by
    ``core_scale`` x r inside the component, or the (1-pixel smoothed) distance to the background;
    markers are its peaks at least ``watershed_footprint`` x r apart and ``min_peak_um`` from the
    background that rise ``watershed_depth`` x the highest elevation above the saddle to any higher
    peak (h-maxima); markers whose regions are below ``min_region_fraction`` of the largest region
    are dropped and the watershed (on the negative elevation) is rerun.
    """
    components, n = ndimage.label(mask)
    if params.watershed_footprint == 0 or n == 0:
        return components.astype(np.int32)
    out = np.zeros(mask.shape, dtype=np.int32)
    next_label = 1
    for k, box in enumerate(ndimage.find_objects(components), start=1):
        own = np.pad(components[box] == k, 1)
        split = _split_component(own, np.pad(dark[box], 1), params, pixel_um)[1:-1, 1:-1]
        inner = own[1:-1, 1:-1]
        out[box][inner] = split[inner] + next_label - 1
        next_label += int(split.max())
    return out


def _split_component(own: np.ndarray, dark: np.ndarray, params: SegmentParams, pixel_um: float) -> np.ndarray:
    """Watershed regions 1..k of one padded component mask ``own`` (see :func:`split_touching`)."""
    radius = math.sqrt(own.sum() / math.pi)
    distance = ndimage.gaussian_filter(ndimage.distance_transform_edt(own).astype(np.float32), 1.0) * own
    if params.elevation == "distance":
        elevation = distance
    else:
        sigma = max(1.0, params.core_scale * radius)
        elevation = ndimage.gaussian_filter(np.where(own, dark, 0.0).astype(np.float32), sigma) * own
    peaks = peak_local_max(
        elevation,
        min_distance=max(1, int(params.watershed_footprint * radius)),
        labels=own.astype(np.int32),
        exclude_border=False,
    )
    peaks = peaks[distance[tuple(peaks.T)] >= params.min_peak_um / pixel_um]
    peaks = _deep(peaks, elevation, params.watershed_depth)
    if len(peaks) <= 1:
        return own.astype(np.int32)
    regions = _watershed(elevation, own, peaks)
    sizes = np.bincount(regions.ravel())[1:]
    keep = sizes >= params.min_region_fraction * sizes.max()
    if not keep.all():
        return own.astype(np.int32) if keep.sum() <= 1 else _watershed(elevation, own, peaks[keep])
    return regions


def _watershed(elevation: np.ndarray, own: np.ndarray, peaks: np.ndarray) -> np.ndarray:
    markers = np.zeros(own.shape, dtype=np.int32)
    markers[tuple(peaks.T)] = np.arange(1, len(peaks) + 1)
    return watershed(-elevation, markers, mask=own)


def _deep(peaks: np.ndarray, elevation: np.ndarray, depth: float) -> np.ndarray:
    """The peaks that rise ``depth`` x max(elevation) above their saddles, one per h-maximum
    region (the first, highest, of the peaks in it)."""
    if len(peaks) <= 1 or depth == 0:
        return peaks
    deep = h_maxima(elevation, depth * float(elevation.max()))
    regions, _ = ndimage.label(deep)
    hit = regions[tuple(peaks.T)]
    _, first = np.unique(np.where(hit > 0, hit, -np.arange(1, len(hit) + 1)), return_index=True)
    keep = np.sort(first)
    return peaks[keep][hit[keep] > 0]


def absorb_fragments(labels: np.ndarray, reach_px: int, fraction: float) -> np.ndarray:
    """Merge every object into the largest object within ``reach_px`` pixels of it (a disk: across
    a gap of up to ``reach_px - 1`` background pixels) when its area is below ``fraction`` of that
    object's; chains of merges end at the largest.

    Parameters
    ----------
    labels : (rows, cols) int array
        Objects 1..n, 0 = background.
    reach_px : int
        Gap (pixels) across which a fragment belongs to a neighbour; 0 merges nothing.
    fraction : float
        Largest area ratio fragment / neighbour that is merged.

    Returns
    -------
    int32 array
        The labels after merging, relabelled 1..m in the order of their smallest old label.
    """
    labels = np.asarray(labels)
    if reach_px <= 0 or labels.max() == 0:
        return labels.astype(np.int32)
    areas = np.bincount(labels.ravel())
    host = np.arange(len(areas))
    reach = disk(reach_px).astype(bool)
    for k, box in enumerate(ndimage.find_objects(labels), start=1):
        if box is None:
            continue
        wide = tuple(slice(max(b.start - reach_px, 0), b.stop + reach_px) for b in box)
        own = labels[wide] == k
        near = np.unique(labels[wide][ndimage.binary_dilation(own, reach) & ~own])
        near = near[near > 0]
        if near.size and areas[k] < fraction * areas[near].max():
            host[k] = near[np.argmax(areas[near])]
    while not np.array_equal(host[host], host):  # a host that is itself merged passes its fragments on
        host = host[host]
    return relabel_sequential(host[labels])[0].astype(np.int32)


def segment_clusters(transmission: np.ndarray, params: SegmentParams, pixel_um: float) -> np.ndarray:
    """Cluster labels (int32, 0 = background, 1..n) of a transmission image (rows, cols).

    Parameters
    ----------
    transmission : (rows, cols) array
        Brightfield / transmitted-light intensities, clusters darker than the background.
    params : SegmentParams
    pixel_um : float
        Pixel size (um).
    """
    image = np.asarray(transmission)
    if image.ndim != 2 or min(image.shape) < 2 * params.flat_field_block_px:
        raise ValueError(
            f"transmission image must be 2-D and at least {2 * params.flat_field_block_px} "
            f"pixels a side, got shape {image.shape}"
        )
    if not pixel_um > 0:
        raise ValueError(f"pixel_um={pixel_um} must be > 0")
    dark = darkness(image, params, pixel_um)
    level = params.threshold if params.threshold is not None else object_threshold(dark, params, pixel_um)
    min_area = math.pi * (0.5 * params.min_diameter_um / pixel_um) ** 2
    mask = remove_small_objects(fill_holes(dark > level), max_size=int(min_area))
    labels = split_touching(mask, dark, params, pixel_um)
    labels = absorb_fragments(labels, int(round(params.absorb_um / pixel_um)), params.absorb_fraction)
    areas = np.bincount(labels.ravel())
    small = np.flatnonzero(areas < min_area)
    labels[np.isin(labels, small[small > 0])] = 0
    if params.drop_border:
        labels = clear_border(labels)
    return relabel_sequential(labels)[0].astype(np.int32)
