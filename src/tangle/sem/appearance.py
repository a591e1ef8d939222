"""What a stack looks like: which phase is the cells, whether their walls show, and how bright.

Appearances (names as in ``sem.appearance``): ``bright_walls`` (walls brighter than the cytoplasm,
e.g. backscatter as recorded), ``dark_walls`` (walls darker than the cytoplasm, heavy-metal stain
shown inverted) and ``filled`` (cells of one grey level, no visible walls, e.g. fluorescence); the
resin (background) is ``dark`` or ``bright``.

Detection on a normalised, smoothed stack: Otsu's threshold splits it in two phases; the cells are
the phase whose boundary is convex (the mean, over the voxels on both sides of the boundary, of
the phase's indicator blurred over about a cell radius is below one half for a union of convex
cells and above for the resin around them). The stack is then *oriented* (inverted about a high
percentile when the resin is bright) so the cells are brighter than the resin. In that
orientation, walls brighter than the cytoplasm show as a boundary band of the cells brighter than
their interior. Walls on the resin's side of the cytoplasm (dark walls on dark resin, bright walls
on bright resin) have no contrast against the resin: they cannot be told from filled cells by
intensity; they show only as dark septa between touching cells. Cells segmented as filled whose
close pairs hardly ever touch (:func:`touching_share`: a fused neck, not a septum broken by noise
in spots) are taken to have walls on the resin's side, and are grown by the wall thickness.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np
from scipy import ndimage
from skimage.filters import threshold_otsu

APPEARANCES = ("bright_walls", "dark_walls", "filled")
RESIN_POLARITIES = ("dark", "bright")

# Detection constants: a boundary band brighter than the interior by this share of the
# cell-resin contrast means walls on the far side of the cytoplasm from the resin (bright once
# oriented); the blur radius (um) of the convexity test.
BRIGHT_BAND_CONTRAST = 0.15
# cells without bright walls of which fewer than this share of the close pairs touch (the others
# are parted by dark septa: walls as dark as the resin) have walls on the resin's side; a pair
# touches where at least TOUCH_AREA_UM2 and TOUCH_RATIO of its contact (the faces between the cells
# grown by SEPTUM_REACH_UM) have no background between. Measured: fused necks (filled cells, drawn
# and rendered, 0.25 and 0.5 um voxels) give shares of 0.29 to 0.70, septa that noise breaks in
# spots 0.00 (by area alone, 1 um^2, they gave up to 0.38 and filled cells 0.42).
TOUCHING_SHARE = 0.15
SEPTUM_REACH_UM = 0.75
TOUCH_AREA_UM2 = 1.0
TOUCH_RATIO = 0.2
CONVEXITY_SIGMA_UM = 1.0


@dataclass(frozen=True)
class Appearance:
    """How a stack looks: ``walls`` (an entry of :data:`APPEARANCES`), ``resin`` ("dark" or
    "bright"), ``top`` (the stack is inverted as ``top - intensity`` when the resin is bright),
    ``source`` ("detected" or "configured"; a configured appearance still carries the detected
    statistics) and ``stats`` (the numbers detection used, for the log and provenance)."""

    walls: str
    resin: str
    top: float = 0.0
    source: str = "detected"
    stats: dict = field(default_factory=dict, compare=False)

    def __post_init__(self):
        if self.walls not in APPEARANCES:
            raise ValueError(f"appearance {self.walls!r} is not one of {APPEARANCES}")
        if self.resin not in RESIN_POLARITIES:
            raise ValueError(f"resin {self.resin!r} is not one of {RESIN_POLARITIES}")

    @property
    def invert(self) -> bool:
        """Whether :func:`orient` inverts the stack (bright resin)."""
        return self.resin == "bright"

    @property
    def oriented_walls(self) -> str:
        """Wall polarity once oriented (cells brighter than resin): "bright" (walls brighter than
        the cytoplasm), "dark" (walls as dark as the resin) or "none"."""
        if self.walls == "filled":
            return "none"
        return "bright" if (self.walls == "bright_walls") != self.invert else "dark"

    def describe(self) -> str:
        """One line for the log, e.g. ``dark_walls on bright resin (detected)``."""
        return f"{self.walls} on {self.resin} resin ({self.source})"

    def as_dict(self) -> dict:
        """Plain values for provenance (and :meth:`from_dict`)."""
        return {k: v for k, v in asdict(self).items()}

    @classmethod
    def from_dict(cls, values) -> Appearance:
        """The appearance of :meth:`as_dict` (a ValueError naming a missing entry)."""
        missing = sorted({"walls", "resin", "top", "source"} - set(values))
        if missing:
            raise ValueError(f"appearance record lacks {missing}")
        return cls(str(values["walls"]), str(values["resin"]), float(values["top"]), str(values["source"]),
                   dict(values.get("stats", {})))


def orient(smooth: np.ndarray, appearance: Appearance) -> np.ndarray:
    """The stack with cells brighter than resin: ``top - smooth`` on bright resin, else itself."""
    if not appearance.invert:
        return smooth
    return np.float32(appearance.top) - smooth


def central_crop(shape, max_side: int) -> tuple[slice, ...]:
    """Slices of the central block of at most ``max_side`` voxels per axis."""
    starts = [max(0, (s - max_side) // 2) for s in shape]
    return tuple(slice(a, a + min(s, max_side)) for a, s in zip(starts, shape, strict=True))


def convexity(mask: np.ndarray, voxel_um, sigma_um: float = CONVEXITY_SIGMA_UM) -> float:
    """Mean of the blurred indicator of ``mask`` over the voxels on either side of its boundary:
    below 0.5 where ``mask`` is a union of convex bodies, above for its complement; nan for a mask
    without boundary."""
    voxel = _voxel(voxel_um)
    blurred = ndimage.gaussian_filter(mask.astype(np.float32), sigma_um / voxel, mode="nearest")
    edge = mask ^ ndimage.binary_erosion(mask, border_value=1)
    edge |= ~mask & ndimage.binary_dilation(mask)
    return float(blurred[edge].mean()) if edge.any() else float("nan")


def cell_phase(smooth: np.ndarray, voxel_um, threshold: float) -> tuple[np.ndarray, str, dict]:
    """The cells' phase of a two-phase split at ``threshold`` (the convex one), the resin
    polarity, and the two convexities."""
    high = smooth > threshold
    c_high = convexity(high, voxel_um)
    c_low = convexity(~high, voxel_um)
    resin = "dark" if c_high <= c_low else "bright"
    cells = high if resin == "dark" else ~high
    return cells, resin, {"convexity_high": c_high, "convexity_low": c_low}


def wall_statistics(oriented: np.ndarray, cells: np.ndarray, voxel_um) -> dict:
    """Levels of an oriented stack: resin (median outside ``cells``), cytoplasm (median of the
    cell voxels deeper than the band) and the band peak: the largest mean over the one-voxel
    depth layers of the cells within max(1 um, 2 voxels) of their boundary. ``band_contrast`` is
    (peak - cytoplasm) / |cytoplasm - resin|: well above 0 for bright walls, near or below 0
    (partial volume at the boundary) for filled cells and walls on the resin's side."""
    voxel = _voxel(voxel_um)
    step = float(voxel.min())
    layers = max(2, int(np.ceil(1.0 / step)))
    depth = np.rint(ndimage.distance_transform_edt(cells, sampling=voxel) / step).astype(np.int64)
    deep = depth > layers + 1
    inner = cells & (depth <= layers)
    profile = np.bincount(depth[inner], weights=oriented[inner], minlength=layers + 1)[1:]
    counts = np.bincount(depth[inner], minlength=layers + 1)[1:]
    means = profile[counts > 0] / counts[counts > 0]
    resin = float(np.median(oriented[~cells])) if (~cells).any() else float("nan")
    cytoplasm = float(np.median(oriented[deep])) if deep.any() else float("nan")
    peak = float(means.max()) if means.size else float("nan")
    spread = float(np.std(oriented[deep])) if deep.any() else float("nan")
    return {
        "resin_level": resin,
        "cytoplasm_level": cytoplasm,
        "band_peak": peak,
        "band_contrast": (peak - cytoplasm) / max(abs(cytoplasm - resin), 1e-9),
        "deep_share": float(deep.mean()),
        "interior_contrast": abs(cytoplasm - resin) / max(spread, 1e-9),
    }


def _voxel(voxel_um) -> np.ndarray:
    return np.broadcast_to(np.asarray(voxel_um, dtype=np.float64).reshape(-1), (3,)).copy()


def _ellipsoid(radius) -> np.ndarray:
    """Boolean ellipsoid of semi-axes ``radius`` (voxels, z y x)."""
    grids = np.ogrid[tuple(slice(-r, r + 1) for r in radius)]
    return sum((g / max(r, 1)) ** 2 for g, r in zip(grids, radius, strict=True)) <= 1.0


def detect_appearance(
    smooth: np.ndarray, voxel_um, rng: np.random.Generator, sample: int = 2_000_000, max_side: int = 160
) -> Appearance:
    """Detect the :class:`Appearance` of a normalised, smoothed stack (z, y, x; float) of voxel
    size ``voxel_um`` (um) from its central block of at most ``max_side`` voxels per axis (module
    docstring). Raises ValueError for a stack of constant intensity or without two phases."""
    flat = smooth.reshape(-1)
    if flat.size > sample:
        flat = flat[rng.integers(0, flat.size, sample)]
    lo, hi = float(np.min(flat)), float(np.max(flat))
    if not hi > lo:
        raise ValueError("the stack has constant intensity: no cells to segment")
    threshold = float(threshold_otsu(flat))
    top = float(np.percentile(flat, 99.9))
    crop = smooth[central_crop(smooth.shape, max_side)]
    cells, resin, stats = cell_phase(crop, voxel_um, threshold)
    if not cells.any() or cells.all():
        raise ValueError("the stack's centre holds only one phase: no cells against a background")
    probe = Appearance("filled", resin, top)
    stats.update(wall_statistics(orient(crop, probe), cells, voxel_um))
    stats.update({"threshold": threshold, "foreground_share": float(cells.mean())})
    if stats["band_contrast"] > BRIGHT_BAND_CONTRAST:
        walls = "bright_walls" if resin == "dark" else "dark_walls"
    else:
        walls = "filled"
    return Appearance(walls, resin, top, "detected", stats)


def touching_share(labels: np.ndarray, smooth: np.ndarray, voxel_um) -> float:
    """Share of the pairs of cells closer than twice :data:`SEPTUM_REACH_UM` that touch: at least
    :data:`TOUCH_AREA_UM2` and :data:`TOUCH_RATIO` of the faces between them (cells grown by the
    reach) with no background between. About a third or more for filled cells, whose
    mother-daughter necks fuse; near 0 for cells parted by septa, where noise breaks a septum
    only in spots; nan without such pairs."""
    from tangle.sem.contacts import contact_sums

    sums = contact_sums(labels, smooth, _voxel(voxel_um), SEPTUM_REACH_UM)
    if len(sums) == 0:
        return float("nan")
    direct = sums["direct_um2"].to_numpy()
    touch = (direct >= TOUCH_AREA_UM2) & (direct >= TOUCH_RATIO * sums["face_um2"].to_numpy())
    return float(np.mean(touch))


def with_septa(appearance: Appearance, share: float) -> Appearance:
    """The detected ``filled`` appearance turned into walls on the resin's side (dark walls on dark
    resin, bright walls on bright resin) when ``share`` (:func:`touching_share`) is below
    :data:`TOUCHING_SHARE`; any other appearance unchanged but for the statistic."""
    stats = dict(appearance.stats, touching_share=share)
    walls = appearance.walls
    if appearance.source == "detected" and walls == "filled" and share < TOUCHING_SHARE:
        walls = "dark_walls" if appearance.resin == "dark" else "bright_walls"
    return Appearance(walls, appearance.resin, appearance.top, appearance.source, stats)


def resolve_appearance(
    smooth: np.ndarray,
    voxel_um,
    rng: np.random.Generator,
    appearance: str = "auto",
    resin: str = "auto",
) -> Appearance:
    """The detected appearance, with ``appearance`` and ``resin`` overriding what is not
    "auto" (the result's ``source`` is then "configured" and ``stats`` keep what was seen)."""
    if appearance != "auto" and appearance not in APPEARANCES:
        raise ValueError(f"appearance={appearance!r} must be 'auto' or one of {APPEARANCES}")
    if resin != "auto" and resin not in RESIN_POLARITIES:
        raise ValueError(f"resin={resin!r} must be 'auto' or one of {RESIN_POLARITIES}")
    seen = detect_appearance(smooth, voxel_um, rng)
    if appearance == "auto" and resin == "auto":
        return seen
    stats = dict(seen.stats, detected=seen.describe())
    walls = seen.walls if appearance == "auto" else appearance
    return Appearance(walls, seen.resin if resin == "auto" else resin, seen.top, "configured", stats)
