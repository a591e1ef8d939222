"""numba kernels of the rigid-body experiments: agitation, drag, push-and-jiggle.

Random numbers are drawn beforehand (``tangle.rng`` generators) and passed in as arrays. The
collision test reads a :class:`tangle.geometry.kernels_collision.CollisionArrays` bundle (or
``None``: no test, every move accepted) and the overlap volume an
:class:`tangle.geometry.kernels_field.OverlapArrays` bundle, both built by
``tangle.geometry.queries``. Replicates and drag directions run on all threads
(:func:`tangle.threads.run_chunks`); each is independent, so results do not depend on
the thread count.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from tangle.geometry.kernels_collision import collides
from tangle.geometry.kernels_field import estimate
from tangle.geometry.kernels_pose import quat_from_axis_angle, quat_to_matrix, rotate_about
from tangle.threads import run_chunks


@njit(cache=True, inline="always")
def _com(q, t, com_body):
    return quat_to_matrix(q) @ com_body + t


@njit(cache=True, inline="always")
def propose(q, t, c, axis, angle_rad, translation):
    """A random move: rotation by ``angle_rad`` about ``axis`` through ``c``, then ``translation``."""
    q_new, t_new = rotate_about(q, t, c, quat_from_axis_angle(axis, angle_rad))
    return q_new, t_new + translation


@njit(cache=True)
def _accepts(q_new, t_new, coll):
    if coll is None:
        return True
    return not collides(quat_to_matrix(q_new), t_new, coll)


@njit(cache=True)
def agitate_one(q0, t0, com_body, translations, axes, angle_rad, coll):
    """One agitation run (a move is rejected when it collides; ``coll`` None: never); returns
    (COM trajectory (n + 1, 3), accepted-move count)."""
    n = translations.shape[0]
    traj = np.empty((n + 1, 3))
    q = q0.copy()
    t = t0.copy()
    c = _com(q, t, com_body)
    traj[0] = c
    accepted = 0
    for s in range(n):
        q_new, t_new = propose(q, t, c, axes[s], angle_rad, translations[s])
        if _accepts(q_new, t_new, coll):
            q = q_new
            t = t_new
            c = c + translations[s]
            accepted += 1
        traj[s + 1] = c
    return traj, accepted


@njit(cache=True, nogil=True)
def _agitate_range(lo, hi, q0, t0, com_body, translations, axes, angle_rad, coll, trajs,
                   accepted):
    for r in range(lo, hi):
        trajs[r], accepted[r] = agitate_one(q0, t0, com_body, translations[r], axes[r],
                                            angle_rad, coll)


def agitate_many(q0, t0, com_body, translations, axes, angle_rad, coll):
    """Independent replicates over the first axis of ``translations`` / ``axes`` (threaded);
    returns (trajectories (n_rep, n_steps + 1, 3), accepted moves (n_rep,))."""
    nrep = translations.shape[0]
    trajs = np.empty((nrep, translations.shape[1] + 1, 3))
    accepted = np.zeros(nrep, dtype=np.int64)
    run_chunks(_agitate_range, nrep, q0, t0, com_body, translations, axes, angle_rad, coll,
               trajs, accepted)
    return trajs, accepted


@njit(cache=True)
def agitate_one_volume(q0, t0, com_body, translations, axes, angle_rad, tolerance, ov):
    """One agitation run that rejects a move when the overlap volume would exceed the starting
    overlap by more than ``tolerance`` (length^3); returns (COM trajectory, accepted-move count)."""
    n = translations.shape[0]
    traj = np.empty((n + 1, 3))
    q = q0.copy()
    t = t0.copy()
    c = _com(q, t, com_body)
    traj[0] = c
    limit = estimate(quat_to_matrix(q), t, ov) + tolerance
    accepted = 0
    for s in range(n):
        q_new, t_new = propose(q, t, c, axes[s], angle_rad, translations[s])
        if estimate(quat_to_matrix(q_new), t_new, ov) <= limit:
            q = q_new
            t = t_new
            c = c + translations[s]
            accepted += 1
        traj[s + 1] = c
    return traj, accepted


@njit(cache=True, nogil=True)
def _agitate_volume_range(lo, hi, q0, t0, com_body, translations, axes, angle_rad, tolerance, ov,
                          trajs, accepted):
    for r in range(lo, hi):
        trajs[r], accepted[r] = agitate_one_volume(q0, t0, com_body, translations[r], axes[r],
                                                   angle_rad, tolerance, ov)


def agitate_many_volume(q0, t0, com_body, translations, axes, angle_rad, tolerance, ov):
    """Replicates of :func:`agitate_one_volume` over the first axis of ``translations``
    (threaded); returns (trajectories, accepted moves)."""
    nrep = translations.shape[0]
    trajs = np.empty((nrep, translations.shape[1] + 1, 3))
    accepted = np.zeros(nrep, dtype=np.int64)
    run_chunks(_agitate_volume_range, nrep, q0, t0, com_body, translations, axes, angle_rad,
               tolerance, ov, trajs, accepted)
    return trajs, accepted


@njit(cache=True, nogil=True)
def _drag_range(lo, hi, rot, t0, directions, distances, ov, out):
    t = np.empty(3)
    for k in range(lo, hi):
        for j in range(distances.shape[0]):
            for i in range(3):
                t[i] = t0[i] + distances[j] * directions[k, i]
            out[k, j] = estimate(rot, t, ov)


def drag_overlaps(rot, t0, directions, distances, ov):
    """Overlap volume at t0 + distance * direction for every direction (threaded) and distance;
    (n_directions, n_distances)."""
    out = np.empty((directions.shape[0], distances.shape[0]))
    run_chunks(_drag_range, directions.shape[0], rot, t0, directions, distances, ov, out)
    return out


@njit(cache=True)
def step_towards(rot, t, com_body, target, step):
    """One push step of the pose (rot, t): the translation ``step`` closer to ``target`` and
    whether the centre is already within one step of it (then the translation is ``t``)."""
    c = rot @ com_body + t
    d = target - c
    dist = np.sqrt(d[0] ** 2 + d[1] ** 2 + d[2] ** 2)
    if dist <= step:
        return t, True
    return t + d * (step / dist), False


@njit(cache=True)
def anneal_accepts(dv, u, temperature, counts):
    """The annealed kick rule: accept a kick that changes the overlap by ``dv`` if it does not
    grow it, else if ``u < exp(-dv / temperature)``; counts = [accepted, uphill, uphill accepted]
    updated in place."""
    if dv > 0.0:
        counts[1] += 1
    if dv <= 0.0 or u < np.exp(-dv / temperature):
        if dv > 0.0:
            counts[2] += 1
        counts[0] += 1
        return True
    return False


@njit(cache=True)
def push(q, t, com_body, target, step, max_steps, coll):
    """Translate towards ``target`` in steps until the next step would collide or the centre is
    within one step of it; returns the translation."""
    rot = quat_to_matrix(q)
    t = t.copy()
    for _ in range(max_steps):
        t_try, arrived = step_towards(rot, t, com_body, target, step)
        if arrived or collides(rot, t_try, coll):
            break
        t = t_try
    return t


@njit(cache=True)
def _jiggle_cycle(q, t, v, com_body, kicks, m, translations, axes, angle_rad, uniforms,
                  temperature, ov, counts):
    """``kicks`` annealed kicks from (q, t) with overlap v; counts = [accepted, uphill,
    uphill accepted] updated in place; returns (q, t, v)."""
    for _ in range(kicks):
        c = _com(q, t, com_body)
        q_new, t_new = propose(q, t, c, axes[m], angle_rad, translations[m])
        v_new = estimate(quat_to_matrix(q_new), t_new, ov)
        if anneal_accepts(v_new - v, uniforms[m], temperature, counts):
            q = q_new
            t = t_new
            v = v_new
        m += 1
    return q, t, v


@njit(cache=True)
def push_and_jiggle(q0, t0, com_body, target, push_step, max_push_steps, n_cycles, kicks,
                    translations, axes, angle_rad, uniforms, temperature, coll, ov):
    """Push, then ``n_cycles`` x (``kicks`` annealed kicks, push); returns (distance after the
    initial push and after every cycle (n_cycles + 1,), accepted kicks, overlap after every cycle,
    kicks that would grow the overlap, and how many of those were accepted)."""
    q = q0.copy()
    t = push(q, t0, com_body, target, push_step, max_push_steps, coll)
    dist = np.empty(n_cycles + 1)
    vol = np.empty(n_cycles + 1)
    dist[0] = np.sqrt(np.sum((_com(q, t, com_body) - target) ** 2))
    v = estimate(quat_to_matrix(q), t, ov)
    vol[0] = v
    counts = np.zeros(3, dtype=np.int64)
    for cyc in range(n_cycles):
        q, t, v = _jiggle_cycle(q, t, v, com_body, kicks, cyc * kicks, translations, axes,
                                angle_rad, uniforms, temperature, ov, counts)
        t = push(q, t, com_body, target, push_step, max_push_steps, coll)
        v = estimate(quat_to_matrix(q), t, ov)
        dist[cyc + 1] = np.sqrt(np.sum((_com(q, t, com_body) - target) ** 2))
        vol[cyc + 1] = v
    return dist, counts[0], vol, counts[1], counts[2]
