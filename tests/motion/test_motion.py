import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tangle.geometry.bodies import Body
from tangle.geometry.exact import sphere_lens_volume
from tangle.geometry.pose import Pose, random_axes, random_translations
from tangle.geometry.queries import collides, overlap_volume
from tangle.motion import (
    AgitationParams,
    DragParams,
    JiggleParams,
    Scene,
    agitate,
    drag,
    fit_slope,
    msd_all_lags,
    push_and_jiggle,
)
from tangle.motion.agitation import draw_moves
from tangle.motion.drag import first_contact
from tangle.rng import generator

H = 0.25
ROD = Body.from_spheres([[0, 0, 0], [1.6, 0, 0]], 1.0, H, name="rod")
BALL = Body.from_spheres([[0, 0, 0]], 1.0, H, name="ball")


def _msd_brute(x):
    n = len(x)
    return np.array([np.mean(np.sum((x[k:] - x[: n - k]) ** 2, axis=1)) for k in range(n)])


@settings(max_examples=20, deadline=None)
@given(st.integers(1, 60), st.integers(0, 1000))
def test_msd_fft_matches_brute_force(n, seed):
    x = np.random.default_rng(seed).normal(size=(n + 1, 3)).cumsum(axis=0)
    assert np.allclose(msd_all_lags(x), _msd_brute(x), rtol=1e-9, atol=1e-9)


def test_fit_slope_exact_line_and_validation():
    m = 0.37 * np.arange(11.0)
    assert fit_slope(m, 10) == pytest.approx(0.37)
    with pytest.raises(ValueError, match="tau_fit"):
        fit_slope(m, 11)


def test_free_diffusion_d_equals_step_squared():
    a = 0.4 / 12.8
    params = AgitationParams(n_steps=400, translation_length=a, n_replicates=60,
                                 fit_fraction=0.1, escape_distance=1.0)
    scene = Scene("free", (ROD,), {"translate", "rotate"})
    res = agitate(scene, params, seed=3)
    d0 = a * a  # 9.77e-4 cell lengths^2 per step
    assert abs(res.d_eff - d0) < 4 * res.d_eff_sem
    assert res.d_eff_sem < 0.1 * d0
    assert np.all(res.accepted == 400)
    assert "field" not in scene._cache  # free diffusion builds no collision structure
    # rotation is about the centre of mass: each step moves the COM by exactly a
    steps = np.linalg.norm(np.diff(res.trajectories, axis=1), axis=2)
    assert np.allclose(steps, a, rtol=1e-9)


def test_agitation_kernel_matches_python_reference():
    wall = Body.from_spheres([[0.0, 2.25, 0.0]], 1.0, H, name="wall")  # 0.25 apart
    scene = Scene("pair", (ROD, wall), {"translate", "rotate", "collide_reject"})
    params = AgitationParams(n_steps=150, translation_length=0.15, rotation_deg=5.0,
                                 n_replicates=2)
    res = agitate(scene, params, seed=11)
    assert 0 < res.accepted.min() and res.accepted.max() < 150  # some rejections happened
    field = scene.static_field
    for r in range(2):
        tr, ax = draw_moves(11, scene, params, r)
        pose = ROD.pose
        com = ROD.centre_of_mass_world
        traj = [com]
        for s in range(params.n_steps):
            trial = pose.rotated_about(com, ax[s], params.rotation_deg).translated(tr[s])
            if not collides(ROD, field, trial):
                pose = trial
                com = com + tr[s]
            traj.append(com)
        assert np.allclose(res.trajectories[r], np.array(traj), atol=1e-9)


def test_replicate_without_accepted_move_and_zero_steps():
    overlapping = Scene("stuck", (BALL, ROD), {"translate", "rotate", "collide_reject"})
    params = AgitationParams(n_steps=50, translation_length=0.1, n_replicates=3)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        res = agitate(overlapping, params, seed=1)
    assert np.all(res.accepted == 0) and np.all(res.never_moved)
    assert abs(res.d_eff) < 1e-30 and res.fraction_escaped == 0.0  # FFT round-off only
    assert np.all(res.msd < 1e-30)
    zero = agitate(Scene("free0", (BALL,), {"translate"}),
                   AgitationParams(n_steps=0, n_replicates=2), seed=1)
    assert zero.trajectories.shape == (2, 1, 3) and np.isnan(zero.d_eff)


def test_agitation_reproducible_and_split_independent():
    scene = Scene("free", (BALL,), {"translate", "rotate"})
    params = AgitationParams(n_steps=30, translation_length=0.2, n_replicates=4)
    whole = agitate(scene, params, seed=5)
    part = agitate(scene, params, seed=5, replicates=range(2, 4))
    assert np.array_equal(whole.trajectories[2:], part.trajectories)
    other = agitate(scene, params, seed=6)
    assert not np.array_equal(whole.trajectories, other.trajectories)


def test_agitation_with_progress_runs_in_chunks_with_the_same_results():
    scene = Scene("caged", (BALL, Body.from_spheres([[1.6, 0, 0]], 1.0, H, name="neighbour")),
                  {"translate", "rotate", "collide_reject_volume"})
    params = AgitationParams(n_steps=20, translation_length=0.3, n_replicates=13)
    whole = agitate(scene, params, seed=5)
    chunked = agitate(scene, params, seed=5, progress="replicates")  # 13 in chunks of >= 4
    assert np.array_equal(whole.trajectories, chunked.trajectories)
    assert np.array_equal(whole.accepted, chunked.accepted) and 0 < whole.accepted.sum() < 13 * 20


def test_drag_sphere_first_contact_closed_form():
    big = Body.from_spheres([[0, 0, 0]], 2.0, 0.2)
    probe = Body.from_spheres([[0, 0, 0]], 1.0, 0.2).with_pose(Pose(translation=[3.5, 0, 0]))
    scene = Scene("drag", (probe, big), {"drag"})
    params = DragParams(n_directions=50, step=0.05, max_distance=1.5, threshold_volume=0.2)
    res = drag(scene, params)
    assert not scene.static_field.has_surface_arrays  # volumes only
    # closed form: overlap along direction u is the lens at |c + s u|
    c = np.array([3.5, 0, 0])
    for k in range(0, 50, 7):
        exact = np.array([sphere_lens_volume(2, 1, np.linalg.norm(c + s * res.directions[k]))
                          for s in res.distances])
        assert np.allclose(res.overlaps[k], exact, atol=0.02 + 0.01 * exact)
    ref = first_contact(np.array([[sphere_lens_volume(2, 1, np.linalg.norm(c + s * u))
                                   for s in res.distances] for u in res.directions]),
                        res.distances, 0.2)
    agree = (np.isnan(ref) & np.isnan(res.first_contact)) | (
        np.abs(ref - res.first_contact) <= params.step + 1e-9)
    assert agree.all()
    assert 0 < res.fraction_without_contact < 1


def test_first_contact_uses_net_overlap_and_reports_none():
    d = np.array([0.0, 1.0, 2.0, 3.0])
    v = np.array([[0.5, 0.6, 2.0, 3.0], [0.0, 0.0, 0.0, 0.0], [0.0, 2.0, 0.0, 0.0]])
    fc = first_contact(v, d, 1.0)
    assert fc[0] == 2.0 and np.isnan(fc[1]) and fc[2] == 1.0


def _jiggle_reference(scene, params, seed, rep):
    """Plain-Python push-and-jiggle with the library's yes/no test and overlap volume."""
    rng = generator(seed, scene.name, "jiggle", float(params.translation_length),
                    float(params.rotation_deg), float(params.temperature), int(rep))
    n = params.n_cycles * params.kicks_per_cycle
    tr = random_translations(rng, n, params.translation_length)
    ax = random_axes(rng, n)
    u = rng.random(n)
    body, field = scene.moving_body, scene.static_field
    target = scene.static_bodies[0].centre_of_mass_world

    def push(pose):
        for _ in range(params.max_push_steps):
            c = body.with_pose(pose).centre_of_mass_world
            d = target - c
            if np.linalg.norm(d) <= params.push_step:
                break
            trial = pose.translated(d / np.linalg.norm(d) * params.push_step)
            if collides(body, field, trial):
                break
            pose = trial
        return pose

    pose = push(body.pose)
    v = overlap_volume(body, field, pose, estimator="trilinear")
    dist = [np.linalg.norm(body.with_pose(pose).centre_of_mass_world - target)]
    m = uphill = uphill_accepted = 0
    for _ in range(params.n_cycles):
        for _ in range(params.kicks_per_cycle):
            c = body.with_pose(pose).centre_of_mass_world
            trial = pose.rotated_about(c, ax[m], params.rotation_deg).translated(tr[m])
            vn = overlap_volume(body, field, trial, estimator="trilinear")
            uphill += vn > v
            if vn - v <= 0 or u[m] < np.exp(-(vn - v) / params.temperature):
                uphill_accepted += vn > v
                pose, v = trial, vn
            m += 1
        pose = push(pose)
        v = overlap_volume(body, field, pose, estimator="trilinear")
        dist.append(np.linalg.norm(body.with_pose(pose).centre_of_mass_world - target))
    return np.array(dist), uphill, uphill_accepted


def test_push_and_jiggle_matches_reference_and_gets_closer():
    a = Body.from_spheres([[0, 0, 0], [0, 1.6, 0]], 1.0, H)
    b = Body.from_spheres([[0, 0, 0], [1.6, 0, 0]], 1.0, H).with_pose(Pose(translation=[6, 0, 0]))
    scene = Scene("trees", (b, a), {"push", "collide_anneal"})
    params = JiggleParams(n_cycles=4, kicks_per_cycle=10, translation_length=0.3,
                              rotation_deg=5.0, temperature=0.05, push_step=0.1)
    res = push_and_jiggle(scene, params, seed=2)
    ref, uphill, uphill_accepted = _jiggle_reference(scene, params, 2, 0)
    assert np.allclose(res.distances, ref, atol=1e-9)
    assert (res.uphill_proposed, res.uphill_accepted) == (uphill, uphill_accepted)
    assert res.uphill_proposed > 0
    start = np.linalg.norm(b.centre_of_mass_world - a.centre_of_mass_world)
    assert res.distances[0] < start - 1.0  # the first push closed most of the gap
    assert res.distances.shape == (5,)


def test_scene_effects_validation():
    with pytest.raises(ValueError, match="allowed effects are"):
        Scene("bad", (BALL,), {"translate", "wiggle"})
    with pytest.raises(ValueError, match="exclude each other"):
        Scene("bad", (BALL, ROD), {"collide_reject", "collide_anneal"})
    with pytest.raises(ValueError, match="static body"):
        Scene("bad", (BALL,), {"drag"})
    with pytest.raises(ValueError, match="drag"):
        drag(Scene("nodrag", (BALL, ROD), {"translate"}), DragParams())
    with pytest.raises(ValueError, match="translation_length"):
        AgitationParams(translation_length=-1.0)


def test_volume_rejection_matches_python_reference_and_never_grows_the_overlap():
    touching = Body.from_spheres([[0.0, 2.0, 0.0]], 1.0, H, name="touching")  # BALL-like contact
    ball = Body.from_spheres([[0.0, 0.0, 0.0]], 1.0, H, name="ball")
    scene = Scene("touch", (ball, touching), {"translate", "rotate", "collide_reject_volume"})
    params = AgitationParams(n_steps=120, translation_length=0.1, rotation_deg=5.0,
                                 n_replicates=2, rejection_volume=0.01)
    res = agitate(scene, params, seed=4)
    yes_no = agitate(Scene("touch", (ball, touching), {"translate", "rotate", "collide_reject"}),
                     params, seed=4)
    assert yes_no.accepted.sum() < res.accepted.sum() / 2  # the conservative test sees contact as hits
    assert not scene.static_field.has_surface_arrays  # volume rejection builds no yes/no index
    field = scene.static_field
    start = overlap_volume(ball, field)
    for r in range(2):
        tr, ax = draw_moves(4, scene, params, r)
        pose, com, traj = ball.pose, ball.centre_of_mass_world, [ball.centre_of_mass_world]
        for s in range(params.n_steps):
            trial = pose.rotated_about(com, ax[s], params.rotation_deg).translated(tr[s])
            if overlap_volume(ball, field, trial) <= start + params.rejection_volume:
                pose, com = trial, com + tr[s]
            traj.append(com)
        np.testing.assert_allclose(res.trajectories[r], np.array(traj), atol=1e-9)
    closest = np.linalg.norm(res.trajectories - np.array([0.0, 2.0, 0.0]), axis=2).min()
    # the true overlap of every accepted pose stays within the tolerance plus the estimator's
    # error near tangential contact (the yes/no test would have kept the centres >= 2 apart)
    assert sphere_lens_volume(1.0, 1.0, closest) < params.rejection_volume + 0.02
    assert 0 < res.accepted.min() and res.accepted.max() < params.n_steps


def test_collision_rules_exclude_each_other():
    with pytest.raises(ValueError, match="exclude each other"):
        Scene("x", (BALL, ROD), {"translate", "collide_reject", "collide_reject_volume"})
    with pytest.raises(ValueError, match="rejection_volume"):
        AgitationParams(rejection_volume=-1.0)
