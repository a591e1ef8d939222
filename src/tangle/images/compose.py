"""Placing cluster shapes in a field and rasterising them with their ground truth.

A truth *object* is what a perfect segmentation of the image should find: one cluster, or two
clusters drawn as one object (an entangled pair, or a pair lying on top of each other). Every
object gets an integer id; the truth label image holds, per pixel, the id of the object drawn last
there; the truth area is that of the object's own hole-filled silhouette (hidden parts included).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from tangle.images.masks import fill_holes
from tangle.images.shapes import ClusterShape, rasterise


@dataclass
class Part:
    """One cluster of an object: its shape, centre (um, y x), focal depth (um) and brightness per
    fluorescence channel (empty for brightfield)."""

    shape: ClusterShape
    centre_um: np.ndarray
    z_um: float = 0.0
    brightness: dict = field(default_factory=dict)


@dataclass
class Obj:
    """A truth object: its parts and free attributes (class, kind, group, ...) for the truth table."""

    parts: list
    attributes: dict = field(default_factory=dict)


@dataclass
class Rendered:
    """Rasterised objects: ``layers`` (rows, cols) uint16 cells per pixel; ``labels`` int32 truth ids
    (0 background); ``truth`` one row per object (``object``, attributes, ``area_um2``,
    ``diameter_um``, ``touches_border``); ``parts`` per part (object id, slices, local cell counts)."""

    layers: np.ndarray
    labels: np.ndarray
    truth: pd.DataFrame
    parts: list


def extent_um(shape: ClusterShape) -> float:
    """Radius (um) of the disc about the shape's centre that holds every cell silhouette."""
    return float(np.max(np.hypot(shape.centre_um[:, 0], shape.centre_um[:, 1]) + shape.major_um))


def _box(centre_um, radius_um, pixel_um):
    lo = np.floor((np.asarray(centre_um) - radius_um) / pixel_um).astype(int) - 1
    hi = np.ceil((np.asarray(centre_um) + radius_um) / pixel_um).astype(int) + 2
    return lo, hi


def render_objects(
    objects: list[Obj], grid: tuple[int, int], pixel_um: float, supersample: int = 3
) -> Rendered:
    """Rasterise ``objects`` into a (rows, cols) field of ``pixel_um`` pixels (pixel (i, j) centred
    at (i, j) * pixel_um). Truth areas come from a ``supersample`` times finer grid, so they do not
    share the image's pixelisation."""
    if supersample < 1:
        raise ValueError(f"supersample={supersample} must be >= 1")
    layers = np.zeros(grid, dtype=np.uint16)
    labels = np.zeros(grid, dtype=np.int32)
    rows, parts = [], []
    for oid, obj in enumerate(objects, start=1):
        centres = np.array([p.centre_um for p in obj.parts])
        radius = max(
            extent_um(p.shape) + float(np.hypot(*(p.centre_um - centres.mean(0)))) for p in obj.parts
        )
        lo, hi = _box(centres.mean(axis=0), radius, pixel_um)
        local = tuple(int(v) for v in hi - lo)
        mask = np.zeros(local, dtype=bool)
        src = tuple(slice(max(0, -lo[k]), local[k] - max(0, hi[k] - grid[k])) for k in range(2))
        dst = tuple(slice(max(0, lo[k]), min(grid[k], hi[k])) for k in range(2))
        for p in obj.parts:
            counts = rasterise(_shifted(p.shape, p.centre_um), lo * pixel_um, pixel_um, local)
            mask |= counts > 0
            layers[dst] += counts[src]
            parts.append((oid, p, dst, counts[src]))
        filled = fill_holes(mask)
        labels[dst][filled[src]] = oid
        inside = filled[src]
        touches = bool(
            filled.sum() != inside.sum()
            or inside[0].any()
            or inside[-1].any()
            or inside[:, 0].any()
            or inside[:, -1].any()
        )
        area = _fine_area(obj, lo * pixel_um, pixel_um / supersample, tuple(supersample * v for v in local))
        rows.append(
            {
                "object": oid,
                **obj.attributes,
                "area_um2": area,
                "diameter_um": 2.0 * math.sqrt(area / math.pi),
                "touches_border": touches,
                "y_um": float(centres[:, 0].mean()),
                "x_um": float(centres[:, 1].mean()),
            }
        )
    return Rendered(layers, labels, pd.DataFrame(rows), parts)


def _fine_area(obj: Obj, origin_um, step_um: float, grid) -> float:
    """Hole-filled silhouette area (um^2) of an object on a fine grid."""
    mask = np.zeros(grid, dtype=bool)
    for p in obj.parts:
        mask |= rasterise(_shifted(p.shape, p.centre_um), origin_um, step_um, grid) > 0
    return float(fill_holes(mask).sum()) * step_um * step_um


def _shifted(shape: ClusterShape, centre_um) -> ClusterShape:
    return ClusterShape(
        shape.centre_um + np.asarray(centre_um),
        shape.major_um,
        shape.minor_um,
        shape.angle_rad,
        shape.mother,
        shape.area_um2,
    )


def contact_offset(
    a: ClusterShape, b: ClusterShape, direction, pixel_um: float, overlap_px: int = 3
) -> np.ndarray:
    """Offset (um, y x) of ``b``'s centre from ``a``'s along unit ``direction`` at which the two
    silhouettes first share at least ``overlap_px`` pixels (bisection on the distance)."""
    direction = np.asarray(direction, dtype=np.float64)
    direction = direction / np.linalg.norm(direction)
    far = extent_um(a) + extent_um(b)
    lo, hi = _box(np.zeros(2), far + extent_um(b), pixel_um)
    grid = tuple(int(v) for v in hi - lo)
    mask_a = rasterise(a, lo * pixel_um, pixel_um, grid) > 0

    def overlap(d):
        return int(
            (mask_a & (rasterise(_shifted(b, d * direction), lo * pixel_um, pixel_um, grid) > 0)).sum()
        )

    near_d, far_d = 0.0, far
    for _ in range(12):
        mid = 0.5 * (near_d + far_d)
        near_d, far_d = (mid, far_d) if overlap(mid) >= overlap_px else (near_d, mid)
    return near_d * direction


class CrowdedField(ValueError):
    """The discs do not fit the field at the requested spacing."""


def place_discs(
    radii_um, field_um, rng: np.random.Generator, gap: float = 0.05, attempts: int = 400, restarts: int = 50
) -> np.ndarray:
    """Centres (um, y x) for discs of ``radii_um`` inside the field, no two closer than
    (r_i + r_j)(1 + gap): random sequential placement, largest first, ``attempts`` draws per disc;
    when a disc finds no room the placement starts again (at most ``restarts`` times: a few large
    discs fit only where the first ones left room, near the corners). Raises
    :class:`CrowdedField` when no placement fits."""
    radii = np.asarray(radii_um, dtype=np.float64)
    field_um = np.asarray(field_um, dtype=np.float64)
    if radii.size and np.any(2 * radii.max() >= field_um):
        raise ValueError(f"a disc of radius {radii.max():.1f} um does not fit a field of {field_um} um")
    for _ in range(restarts + 1):
        centres = _sequential_placement(radii, field_um, rng, gap, attempts)
        if centres is not None:
            return centres
    raise CrowdedField(
        f"field of {field_um} um too crowded to place {radii.size} discs in {restarts + 1} tries; "
        "use more fields or a lower coverage"
    )


def _sequential_placement(radii, field_um, rng, gap: float, attempts: int) -> np.ndarray | None:
    """One random sequential placement (see :func:`place_discs`), or None if a disc found no room."""
    centres = np.full((radii.size, 2), np.nan)
    placed_c, placed_r = np.empty((0, 2)), np.empty(0)
    for i in np.argsort(-radii):
        r = radii[i]
        for _ in range(attempts):
            c = r + rng.random(2) * (field_um - 2 * r)
            if placed_r.size == 0 or np.all(np.hypot(*(placed_c - c).T) >= (placed_r + r) * (1 + gap)):
                break
        else:
            return None
        centres[i] = c
        placed_c, placed_r = np.vstack([placed_c, c]), np.append(placed_r, r)
    return centres


def edge_position(
    radius_um: float, field_um: float, centres_um, radii_um, rng: np.random.Generator, attempts: int = 100
) -> np.ndarray | None:
    """A centre on the field's edge (a square of side ``field_um``) for a disc of ``radius_um`` that
    keeps clear of the placed discs (``centres_um`` (n, 2), ``radii_um``); None if none is found."""
    centres_um, radii_um = np.asarray(centres_um, float).reshape(-1, 2), np.asarray(radii_um, float)
    for _ in range(attempts):
        t = rng.uniform(0.1, 0.9) * field_um
        c = np.array([(0.0, t), (field_um, t), (t, 0.0), (t, field_um)][int(rng.integers(4))])
        if radii_um.size == 0 or np.all(np.hypot(*(centres_um - c).T) >= radii_um + radius_um):
            return c
    return None
