"""Overlap volume and yes/no collision of a posed moving body against a static field.

* :func:`overlap_volume`: sum over the moving solid's voxel samples of (occupancy x voxel volume)
  times the static field's trilinear occupancy at the posed sample. Cost grows with the overlap
  region only: regions the culling grids decide (empty or full) are skipped in bulk. This estimate
  is the exact overlap of slightly blurred bodies, biased by O(h^2) (positive for shallow contact);
  with ``extrapolate=True`` (default) the estimate at spacing h and at 2h (exact 2x2x2 block
  averages of both solids) are combined as (4 V_h - V_2h) / 3, which cancels the h^2 term
  (Richardson extrapolation; clipped at 0).
* :func:`collides`: conservative yes/no with early exit. Boundary samples of the moving body are
  looked up in the static occupancy dilated by one voxel, so any overlap of positive volume is
  reported (no missed collisions); gaps up to about 3.5 voxels (worst case; 1.5 to 3 voxels
  measured) may be reported as collisions too (see the accuracy tables). Containment counts: a
  moving body wholly inside a static one hits it with its boundary; a static component wholly
  inside the moving body is caught by its reference point.
"""

from __future__ import annotations

from tangle.geometry import kernels_field as _kf
from tangle.geometry.bodies import Body
from tangle.geometry.field import StaticField
from tangle.geometry.pose import Pose


def _check(moving, field):
    if not isinstance(moving, Body):
        raise TypeError(f"moving must be a Body, got {type(moving).__name__}")
    if not isinstance(field, StaticField):
        raise TypeError(f"field must be a StaticField, got {type(field).__name__}")


def overlap_volume(moving: Body, field: StaticField, pose: Pose | None = None,
                   extrapolate: bool = True) -> float:
    """Overlap volume (length units cubed) of ``moving`` at ``pose`` (default: its own)."""
    _check(moving, field)
    p = moving.pose if pose is None else pose
    fine = _overlap_once(moving, field, p)
    if not extrapolate:
        return fine
    return max(0.0, (4.0 * fine - _overlap_once(moving.coarse, field.coarse, p)) / 3.0)


def overlap_arguments(moving: Body, field: StaticField) -> tuple:
    """The flat arrays :func:`kernels_field.overlap_volume` takes after (rot, t), in order
    (cached on the body per field)."""
    _check(moving, field)
    key = ("overlap_arguments", field)
    if key not in moving._cache:
        moving._cache[key] = (*moving.volume_samples.group_arrays(True), *field.overlap_arrays)
    return moving._cache[key]


def _overlap_once(moving: Body, field: StaticField, p: Pose) -> float:
    return float(_kf.overlap_volume(p.matrix, p.translation, *overlap_arguments(moving, field)))


def collision_arguments(moving: Body, field: StaticField) -> tuple:
    """The flat arrays :func:`kernels_field.collides` takes after (rot, t), in order (cached on the
    body per field)."""
    _check(moving, field)
    key = ("collision_arguments", field)
    if key not in moving._cache:
        occ, dout, origin, spacing, refs = field.collision_arrays
        moving._cache[key] = (
            *moving.boundary_samples.group_arrays(False),
            occ, dout, origin, spacing,
            refs, moving.collision_cells, moving.solid.origin, moving.solid.spacing,
        )
    return moving._cache[key]


def collides(moving: Body, field: StaticField, pose: Pose | None = None) -> bool:
    """Conservative yes/no collision of ``moving`` at ``pose`` (default: its own) with ``field``."""
    p = moving.pose if pose is None else pose
    return bool(_kf.collides(p.matrix, p.translation, *collision_arguments(moving, field)))
