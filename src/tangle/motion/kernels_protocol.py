"""numba kernels of the push-and-jiggle protocol's readings: point membership, rule-driven pushes,
back-off, kicks.

Argument bundles (numba-compatible NamedTuples, built only in :mod:`tangle.motion.membership` and
:mod:`tangle.motion.jiggle`):

* :class:`PointArrays`: a moving body's points (body frame) grouped in cubes with bounding balls,
  and the static field they are tested against (MATLAB's ``inShape``: a point is inside where the
  trilinear occupancy of the static field is at least one half).
* :class:`ProtocolRules`: which push stop, back-off, kick rule and overlap measure a run applies.

The overlap *measure* of a pose is either the overlap volume (:func:`tangle.geometry.kernels_field.estimate`)
or ``point_volume`` times the number of the moving body's points inside the static shape. With
the rules of today's protocol (contact push from the jiggled pose, annealed kicks on the volume)
:func:`push_and_jiggle_protocol` returns exactly what
:func:`tangle.motion.kernels_motion.push_and_jiggle` returns (tested bit for bit).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from tangle.geometry.kernels_collision import collides
from tangle.geometry.kernels_field import TRILINEAR, FieldArrays, ball_state, estimate, field_value, xf
from tangle.geometry.kernels_pose import quat_to_matrix
from tangle.motion.kernels_motion import _com, anneal_accepts, propose, step_towards

PUSH_CONTACT = 0   # stop before the step the yes/no test calls a collision
PUSH_VOLUME = 1    # stop before the step whose overlap measure exceeds push_threshold
KICK_ANNEAL = 0    # accept if the measure does not grow, else with probability exp(-dV / T)
KICK_HARD = 1      # reject every kick the yes/no test calls a collision
MEASURE_VOLUME = 0
MEASURE_POINTS = 1
INSIDE = 0.5       # trilinear occupancy at which a point counts as inside the static shape


class PointArrays(NamedTuple):
    """A moving body's points grouped for culling, and the static field (see the module doc)."""

    points: np.ndarray        # (n, 3) body frame, sorted by group
    group_start: np.ndarray   # (g + 1,) int64
    group_centre: np.ndarray  # (g, 3) body frame
    group_radius: np.ndarray  # (g,)
    field: FieldArrays


class ProtocolRules(NamedTuple):
    """The rules of one push-and-jiggle reading (codes above; lengths and volumes in the bodies'
    units; ``push_threshold`` and ``temperature`` in the measure's unit)."""

    push_stop: int
    push_threshold: float
    backoff: bool
    kick_rule: int
    measure: int
    point_volume: float
    temperature: float
    push_step: float
    max_push_steps: int


@njit(cache=True)
def points_inside(rot, t, pts):
    """Number of points of ``pts`` posed by (rot, t) where the static field is >= :data:`INSIDE`;
    groups whose ball sees a uniform field are counted (or skipped) whole."""
    count = 0
    f = pts.field
    for g in range(pts.group_centre.shape[0]):
        y0, y1, y2 = xf(rot, t, pts.group_centre[g])
        state = ball_state(f, y0, y1, y2, pts.group_radius[g])
        if state < 0:
            continue
        if state > 0:
            count += pts.group_start[g + 1] - pts.group_start[g]
            continue
        for i in range(pts.group_start[g], pts.group_start[g + 1]):
            x0, x1, x2 = xf(rot, t, pts.points[i])
            if field_value(f, TRILINEAR, x0, x1, x2) >= INSIDE:
                count += 1
    return count


@njit(cache=True)
def measure(rot, t, ov, pts, rules):
    """The overlap measure of the pose: volume, or point_volume x points inside."""
    if rules.measure == MEASURE_POINTS:
        return rules.point_volume * points_inside(rot, t, pts)
    return estimate(rot, t, ov)


@njit(cache=True)
def _hits(rot, t, coll):
    """The yes/no test; False when the run has no collision bundle (its rules never ask)."""
    if coll is None:
        return False
    return collides(rot, t, coll)


@njit(cache=True)
def blocked(rot, t, coll, ov, pts, rules):
    """Whether a push may not enter the pose (``rules.push_stop``)."""
    if rules.push_stop == PUSH_CONTACT:
        return _hits(rot, t, coll)
    return measure(rot, t, ov, pts, rules) > rules.push_threshold


@njit(cache=True)
def push_rule(q, t, com_body, target, coll, ov, pts, rules):
    """Translate towards ``target`` in push steps until the next step is :func:`blocked` or the
    centre is within one step of it; returns the translation."""
    rot = quat_to_matrix(q)
    t = t.copy()
    for _ in range(rules.max_push_steps):
        t_try, arrived = step_towards(rot, t, com_body, target, rules.push_step)
        if arrived or blocked(rot, t_try, coll, ov, pts, rules):
            break
        t = t_try
    return t


@njit(cache=True)
def back_off(q, t, com_body, target, coll, ov, pts, rules):
    """Translate away from ``target`` along the line of centres in push steps until the pose has
    zero overlap: no contact by the yes/no test (contact pushes) or a zero measure (volume pushes);
    returns the translation."""
    rot = quat_to_matrix(q)
    t = t.copy()
    for _ in range(rules.max_push_steps):
        if rules.push_stop == PUSH_CONTACT:
            clear = not _hits(rot, t, coll)
        else:
            clear = measure(rot, t, ov, pts, rules) <= 0.0
        if clear:
            break
        d = rot @ com_body + t - target
        dist = np.sqrt(d[0] ** 2 + d[1] ** 2 + d[2] ** 2)
        if dist == 0.0:
            break
        t = t + d * (rules.push_step / dist)
    return t


@njit(cache=True)
def _kicks(q, t, v, com_body, kicks, m, translations, axes, angle_rad, uniforms, coll, ov, pts,
           rules, counts):
    """``kicks`` kicks by ``rules.kick_rule`` from (q, t) with measure v; counts = [accepted,
    uphill, uphill accepted] updated in place (uphill: the measure would grow, or for hard kicks
    the yes/no test reports a collision); returns (q, t, v)."""
    for _ in range(kicks):
        c = _com(q, t, com_body)
        q_new, t_new = propose(q, t, c, axes[m], angle_rad, translations[m])
        rot = quat_to_matrix(q_new)
        if rules.kick_rule == KICK_HARD:
            if _hits(rot, t_new, coll):
                counts[1] += 1
            else:
                q = q_new
                t = t_new
                counts[0] += 1
        else:
            v_new = measure(rot, t_new, ov, pts, rules)
            if anneal_accepts(v_new - v, uniforms[m], rules.temperature, counts):
                q = q_new
                t = t_new
                v = v_new
        m += 1
    return q, t, v


@njit(cache=True)
def push_and_jiggle_protocol(q0, t0, com_body, target, n_cycles, kicks, translations, axes,
                             angle_rad, uniforms, coll, ov, pts, rules):
    """Push, then ``n_cycles`` x (``kicks`` kicks, [back off], push) by ``rules``; returns (centre
    distance after the first push and every cycle (n_cycles + 1,), accepted kicks, the measure at
    the same moments, uphill kicks, uphill kicks accepted)."""
    q = q0.copy()
    t = push_rule(q, t0, com_body, target, coll, ov, pts, rules)
    dist = np.empty(n_cycles + 1)
    vol = np.empty(n_cycles + 1)
    dist[0] = np.sqrt(np.sum((_com(q, t, com_body) - target) ** 2))
    v = measure(quat_to_matrix(q), t, ov, pts, rules)
    vol[0] = v
    counts = np.zeros(3, dtype=np.int64)
    for cyc in range(n_cycles):
        q, t, v = _kicks(q, t, v, com_body, kicks, cyc * kicks, translations, axes, angle_rad,
                         uniforms, coll, ov, pts, rules, counts)
        if rules.backoff:
            t = back_off(q, t, com_body, target, coll, ov, pts, rules)
        t = push_rule(q, t, com_body, target, coll, ov, pts, rules)
        v = measure(quat_to_matrix(q), t, ov, pts, rules)
        dist[cyc + 1] = np.sqrt(np.sum((_com(q, t, com_body) - target) ** 2))
        vol[cyc + 1] = v
    return dist, counts[0], vol, counts[1], counts[2]
