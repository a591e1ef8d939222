"""The engine's readings of the push-and-jiggle protocol: point membership, push stops, back-off,
kick rules; numba kernels against plain-Python twins; today's default as before (decisions bit for bit)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import ndimage

from tangle.geometry.bodies import Body
from tangle.geometry.field import StaticField
from tangle.geometry.pose import Pose, random_axes, random_translations
from tangle.geometry.queries import collides, overlap_volume
from tangle.motion import JiggleParams, Scene, push_and_jiggle
from tangle.motion import kernels_motion as km
from tangle.motion import kernels_protocol as kp
from tangle.motion.jiggle import protocol_rules
from tangle.motion.membership import point_arrays, points_inside
from tangle.trees.growth import GrowthParams
from tangle.trees.push import PushParams, apart_trajectories, control_trajectories

SMALL = GrowthParams(n_branchings=2)


def _spheres(gap: float, spacing: float = 0.25):
    """A static unit ball at the origin and a moving one whose centre is 2 + gap away along x."""
    static = Body.from_spheres([[0.0, 0.0, 0.0]], 1.0, spacing, name="static")
    moving = Body.from_spheres([[0.0, 0.0, 0.0]], 1.0, spacing, name="moving",
                               points=np.random.default_rng(0).uniform(-1, 1, (400, 3)))
    return static, moving.with_pose(Pose(translation=[2.0 + gap, 0.0, 0.0]))


# ---- point membership ------------------------------------------------------------------------------
@settings(max_examples=15, deadline=None)
@given(st.floats(-1.5, 1.5), st.floats(-1.0, 1.0), st.integers(0, 2**31 - 1))
def test_points_inside_matches_trilinear_occupancy_of_scipy(dx, dy, seed):
    static, moving = _spheres(0.0)
    field = StaticField.from_bodies([static])
    pose = Pose(translation=[dx, dy, 0.3])
    world = pose.apply(moving.points)
    solid = field.solid
    occ = solid.occupancy
    coords = ((world - solid.origin) / solid.spacing).T
    ref = ndimage.map_coordinates(occ, coords, order=1, mode="constant", cval=0.0) >= kp.INSIDE
    assert points_inside(moving, field, pose) == int(ref.sum())


def test_points_inside_counts_nothing_apart_and_everything_deep_inside():
    static, moving = _spheres(5.0)
    field = StaticField.from_bodies([static])
    assert points_inside(moving, field) == 0
    inner = Body(moving.solid, 0.3 * np.random.default_rng(1).uniform(-1, 1, (50, 3)), "inner")
    assert points_inside(inner, field, Pose.identity()) == 50


def test_point_arrays_groups_cover_every_point_once():
    _, moving = _spheres(0.0)
    pts = point_arrays(moving.points, StaticField.from_bodies([_spheres(0.0)[0]]))
    assert pts.group_start[-1] == len(moving.points)
    assert np.all(np.diff(pts.group_start) > 0)
    d = np.linalg.norm(pts.points - np.repeat(pts.group_centre, np.diff(pts.group_start), axis=0), axis=1)
    assert np.all(d <= np.repeat(pts.group_radius, np.diff(pts.group_start)) + 1e-12)


# ---- the rules, one at a time on two balls -------------------------------------------------------
def _bundles(static, moving, points=False):
    field = StaticField.from_bodies([static])
    scene = Scene("t", (static, moving), {"translate", "rotate", "push", "collide_anneal"}, moving=1)
    coll = scene.collision_arguments()
    ov = scene.overlap_arguments("trilinear")
    pts = point_arrays(moving.points if points else np.zeros((0, 3)), field)
    return coll, ov, pts


def _rules(**kw):
    base = dict(push_stop=kp.PUSH_CONTACT, push_threshold=0.0, backoff=False, kick_rule=kp.KICK_ANNEAL,
                measure=kp.MEASURE_VOLUME, point_volume=1.0, temperature=10.0, push_step=0.05,
                max_push_steps=1000)
    return kp.ProtocolRules(**{**base, **kw})


def _push(static, moving, rules, points=False):
    coll, ov, pts = _bundles(static, moving, points)
    q, t = np.array(moving.pose.quaternion), np.array(moving.pose.translation)
    return kp.push_rule(q, t, moving.centre_of_mass, static.centre_of_mass_world, coll, ov, pts,
                        rules), (coll, ov, pts)


def test_contact_push_stops_one_step_before_the_yes_no_test_reports_contact():
    static, moving = _spheres(1.0)
    t, (coll, ov, pts) = _push(static, moving, _rules())
    rot = np.eye(3)
    assert not kp._hits(rot, t, coll)
    assert kp._hits(rot, t + np.array([-0.05, 0, 0]), coll)


def test_volume_push_stops_before_the_first_step_over_the_threshold():
    static, moving = _spheres(1.0)
    rules = _rules(push_stop=kp.PUSH_VOLUME, push_threshold=0.5)
    t, (coll, ov, pts) = _push(static, moving, rules)
    rot = np.eye(3)
    assert kp.measure(rot, t, ov, pts, rules) <= 0.5 < kp.measure(rot, t + np.array([-0.05, 0, 0]), ov, pts,
                                                                  rules)
    # it goes deeper than the contact push
    t_contact, _ = _push(static, moving, _rules())
    assert t[0] < t_contact[0]


def test_points_measure_is_the_point_volume_times_the_points_inside():
    static, moving = _spheres(-0.6)
    coll, ov, pts = _bundles(static, moving, points=True)
    rules = _rules(measure=kp.MEASURE_POINTS, point_volume=0.25)
    p = moving.pose
    n = points_inside(moving, StaticField.from_bodies([static]))
    assert n > 0
    assert kp.measure(p.matrix, p.translation, ov, pts, rules) == pytest.approx(0.25 * n)


def test_back_off_moves_away_along_the_line_of_centres_to_zero_overlap():
    static, moving = _spheres(-0.5)
    coll, ov, pts = _bundles(static, moving)
    q, t = np.array(moving.pose.quaternion), np.array(moving.pose.translation)
    for rules, clear in ((_rules(), lambda t: not kp._hits(np.eye(3), t, coll)),
                         (_rules(push_stop=kp.PUSH_VOLUME),
                          lambda t: kp.measure(np.eye(3), t, ov, pts, _rules()) == 0.0)):
        out = kp.back_off(q, t, moving.centre_of_mass, static.centre_of_mass_world, coll, ov, pts, rules)
        assert clear(out)
        steps = (out[0] - t[0]) / rules.push_step
        assert steps > 0 and steps == pytest.approx(round(steps), abs=1e-9)
        assert out[1:] == pytest.approx(t[1:])
        assert not clear(out - np.array([rules.push_step, 0, 0]))  # the first clear step, no more


@pytest.mark.parametrize("kick_rule", [kp.KICK_ANNEAL, kp.KICK_HARD])
def test_a_kick_into_the_other_body_is_rejected_only_by_the_hard_rule_when_t_is_huge(kick_rule):
    static, moving = _spheres(0.02)
    coll, ov, pts = _bundles(static, moving)
    rules = _rules(kick_rule=kick_rule, temperature=1e9)
    q, t = np.array(moving.pose.quaternion), np.array(moving.pose.translation)
    v = kp.measure(np.eye(3), t, ov, pts, rules)
    counts = np.zeros(3, dtype=np.int64)
    into = np.array([[-0.3, 0.0, 0.0]])
    axis = np.array([[0.0, 0.0, 1.0]])
    q2, t2, _ = kp._kicks(q, t, v, moving.centre_of_mass, 1, 0, into, axis, 0.0, np.array([0.5]), coll,
                          ov, pts, rules, counts)
    assert counts[1] == 1  # uphill: it grows the overlap / collides
    if kick_rule == kp.KICK_HARD:
        assert counts[0] == 0 and np.array_equal(t2, t)
    else:
        assert counts[0] == 1 and counts[2] == 1 and t2[0] == pytest.approx(t[0] - 0.3)


def test_anneal_accepts_uphill_with_the_boltzmann_probability():
    static, moving = _spheres(-0.4)
    coll, ov, pts = _bundles(static, moving)
    q, t = np.array(moving.pose.quaternion), np.array(moving.pose.translation)
    rules = _rules(temperature=0.05)
    v = kp.measure(np.eye(3), t, ov, pts, rules)
    into = np.array([[-0.05, 0.0, 0.0]])
    dv = kp.measure(np.eye(3), t + into[0], ov, pts, rules) - v
    p = math.exp(-dv / rules.temperature)
    for u, accepted in ((0.999 * p, 1), (min(1.001 * p, 1.0), 0)):
        counts = np.zeros(3, dtype=np.int64)
        kp._kicks(q, t, v, moving.centre_of_mass, 1, 0, into, np.array([[0.0, 0, 1]]), 0.0, np.array([u]),
                  coll, ov, pts, rules, counts)
        assert counts[0] == accepted


# ---- the whole kernel against a plain-Python twin -----------------------------------------------
def _twin(q0, t0, com, target, n_cycles, kicks, tr, ax, angle, u, coll, ov, pts, r):
    """Plain-Python push-and-jiggle by the rules (the primitives are the kernels' own)."""
    def push(q, t):
        rot = km.quat_to_matrix(q)
        for _ in range(r.max_push_steps):
            d = target - (rot @ com + t)
            dist = float(np.sqrt(d @ d))
            if dist <= r.push_step or kp.blocked(rot, t + d * (r.push_step / dist), coll, ov, pts, r):
                break
            t = t + d * (r.push_step / dist)
        return t

    def meas(q, t):
        return kp.measure(km.quat_to_matrix(q), t, ov, pts, r)

    q, t = q0.copy(), push(q0, t0.copy())
    dist, vol, v, m = [np.linalg.norm(km._com(q, t, com) - target)], [meas(q, t)], meas(q, t), 0
    counts = [0, 0, 0]
    for _ in range(n_cycles):
        for _ in range(kicks):
            qn, tn = km.propose(q, t, km._com(q, t, com), ax[m], angle, tr[m])
            if r.kick_rule == kp.KICK_HARD:
                hit = kp._hits(km.quat_to_matrix(qn), tn, coll)
                counts[1] += hit
                if not hit:
                    q, t, counts[0] = qn, tn, counts[0] + 1
            else:
                dv = meas(qn, tn) - v
                counts[1] += dv > 0
                if dv <= 0 or u[m] < math.exp(-dv / r.temperature):
                    counts[2] += dv > 0
                    q, t, v, counts[0] = qn, tn, v + dv, counts[0] + 1
            m += 1
        if r.backoff:
            t = kp.back_off(q, t, com, target, coll, ov, pts, r)
        t = push(q, t)
        v = meas(q, t)
        dist.append(np.linalg.norm(km._com(q, t, com) - target))
        vol.append(v)
    return np.array(dist), counts[0], np.array(vol), counts[1], counts[2]


@pytest.mark.parametrize("rules", [
    _rules(), _rules(kick_rule=kp.KICK_HARD), _rules(backoff=True),
    _rules(push_stop=kp.PUSH_VOLUME, push_threshold=0.2, backoff=True),
    _rules(measure=kp.MEASURE_POINTS, point_volume=0.01, temperature=0.05),
], ids=["today", "hard", "backoff", "volume_backoff", "points"])
def test_protocol_kernel_matches_its_plain_python_twin(rules):
    static, moving = _spheres(2.0)
    coll, ov, pts = _bundles(static, moving, points=rules.measure == kp.MEASURE_POINTS)
    rng = np.random.default_rng(5)
    n_cycles, kicks = 3, 6
    tr = random_translations(rng, n_cycles * kicks, 0.15)
    ax = random_axes(rng, n_cycles * kicks)
    u = rng.random(n_cycles * kicks)
    args = (np.array(moving.pose.quaternion), np.array(moving.pose.translation), moving.centre_of_mass,
            static.centre_of_mass_world, n_cycles, kicks, tr, ax, math.radians(5.0), u, coll, ov, pts, rules)
    got = kp.push_and_jiggle_protocol(*args)
    ref = _twin(*args)
    np.testing.assert_allclose(got[0], ref[0], rtol=0, atol=1e-12)
    np.testing.assert_allclose(got[2], ref[2], rtol=0, atol=1e-12)
    assert got[1] == ref[1] and got[3] == ref[3] and got[4] == ref[4]


def test_protocol_kernel_with_todays_rules_is_the_legacy_kernel_bit_for_bit():
    static, moving = _spheres(2.0)
    coll, ov, pts = _bundles(static, moving)
    rng = np.random.default_rng(9)
    tr, ax, u = random_translations(rng, 20, 0.15), random_axes(rng, 20), rng.random(20)
    head = (np.array(moving.pose.quaternion), np.array(moving.pose.translation), moving.centre_of_mass,
            static.centre_of_mass_world)
    new = kp.push_and_jiggle_protocol(*head, 4, 5, tr, ax, 0.1, u, coll, ov, pts, _rules(temperature=0.02))
    old = km.push_and_jiggle(*head, 0.05, 1000, 4, 5, tr, ax, 0.1, u, 0.02, coll, ov)
    assert np.array_equal(new[0], old[0]) and np.array_equal(new[2], old[2])
    assert new[1] == old[1] and new[3] == old[3] and new[4] == old[4]


# ---- scenes and today's default -------------------------------------------------------------------
def test_scene_refuses_two_pushes_and_a_backoff_without_push():
    static, moving = _spheres(2.0)
    with pytest.raises(ValueError, match="one push rule"):
        Scene("s", (static, moving), {"push", "push_volume", "collide_anneal"}, moving=1)
    with pytest.raises(ValueError, match="needs a push effect"):
        Scene("s", (static, moving), {"push_backoff", "collide_anneal"}, moving=1)
    with pytest.raises(ValueError, match="exclude each other"):
        Scene("s", (static, moving), {"push", "collide_anneal", "collide_anneal_points"}, moving=1)


def test_protocol_rules_of_a_scene():
    static, moving = _spheres(2.0)
    scene = Scene("s", (static, moving), {"push_volume", "push_backoff", "collide_anneal_points"}, moving=1)
    r = protocol_rules(scene, JiggleParams(push_threshold=3.0, point_volume=0.5, temperature=7.0))
    assert (r.push_stop, r.backoff, r.kick_rule, r.measure) == (kp.PUSH_VOLUME, True, kp.KICK_ANNEAL,
                                                               kp.MEASURE_POINTS)
    assert (r.push_threshold, r.point_volume, r.temperature) == (3.0, 0.5, 7.0)
    res = push_and_jiggle(scene, JiggleParams(n_cycles=1, kicks_per_cycle=2, push_threshold=3.0,
                                              translation_length=0.1, push_step=0.1), seed=1)
    assert len(res.distances) == 2


# numbers of main's engine before the readings existed (computed with /work/main at merge time)
TODAY_APART = [65.50000000000102, 58.64749751990655, 57.497564217522154, 53.89479380432197,
               41.00000000000007, 42.215655080908164, 39.36699060059801, 35.65611558177387]
TODAY_OVERLAPS = [0.029548202105738528, 0.0772150161844482, 3.886256958567939, 0.06744024099653824,
                  0.2364009155543161, 0.037279138572404696, 0.09338861016133049, 0.05507738111899898]
TODAY_CONTROL = [21.139035302206754, 41.6999999999988, 40.47116537783587, 37.497643838857755]


def test_todays_default_equals_the_engine_before_the_readings():
    df = apart_trajectories(SMALL, PushParams(), 7, 0, 2, 3, 4)
    assert df["distance_units"].tolist() == TODAY_APART
    # the overlaps' last bits depend on the CPU (numpy's vectorised maths differ by an ulp between
    # AVX2 and AVX-512); every accept/reject decision is bit for bit the same
    np.testing.assert_allclose(df["overlap_units3"], TODAY_OVERLAPS, rtol=1e-12)
    assert df[["accepted_kicks", "uphill_kicks", "uphill_accepted"]].drop_duplicates().to_numpy().tolist() \
        == [[11, 6, 5], [12, 5, 5]]
    c = control_trajectories(SMALL, PushParams(), 7, 0, 1, 2, 3, 20.0)
    assert c["distance_units"].tolist() == TODAY_CONTROL


def test_overlap_and_collision_queries_are_unchanged_by_the_new_effects():
    static, moving = _spheres(-0.3)
    field = StaticField.from_bodies([static])
    assert overlap_volume(moving, field) > 0 and collides(moving, field)
