"""The yes/no collision test: never misses, and never calls a gap wider than its bound a
collision; its kernels against plain-Python references."""

import numpy as np
import pytest
import trimesh
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize_scalar

from tangle.geometry import kernels_collision as kc
from tangle.geometry.bodies import Body
from tangle.geometry.exact import manifold_overlap_volume
from tangle.geometry.field import StaticField
from tangle.geometry.pose import Pose
from tangle.geometry.queries import DEFAULT_GAP_VOXELS, collides
from tangle.geometry.surface import Surface

H = 0.2
GAP = DEFAULT_GAP_VOXELS * H


def _rotation(axis, deg):
    return Pose.from_axis_angle(axis, deg).matrix


@settings(max_examples=80, deadline=None)
@given(st.floats(0.6, 2.5), st.floats(0.6, 2.5), st.floats(-0.8, 0.8),
       st.floats(-1, 1), st.floats(-1, 1), st.floats(0, 360))
def test_two_spheres_never_missed_and_within_the_bound(r1, r2, gap, ux, uy, angle):
    """Exact reference: two balls overlap iff their centres are closer than r1 + r2; their gap is
    the centre distance minus r1 + r2."""
    a = Body.from_spheres([[0.0, 0.0, 0.0]], r1, H)
    b = Body.from_spheres([[0.0, 0.0, 0.0]], r2, H)
    u = np.array([ux, uy, 0.4])
    u /= np.linalg.norm(u)
    p = Pose.from_axis_angle([ux + 0.2, 1.0, uy], angle, (r1 + r2 + gap) * u)
    hit = collides(b, StaticField.from_bodies([a]), p)
    if gap < 0:
        assert hit
    if gap >= GAP:
        assert not hit


def _segment_distance(p0, p1, q0, q1):
    """Distance between segments [p0, p1] and [q0, q1] (closest points by clamped projection,
    checked at the end points)."""
    d1, d2, r = p1 - p0, q1 - q0, p0 - q0
    a, e, f = d1 @ d1, d2 @ d2, d2 @ r
    c, b = d1 @ r, d1 @ d2
    denom = a * e - b * b
    s = np.clip((b * f - c * e) / denom, 0, 1) if denom > 1e-15 else 0.0
    t = np.clip((b * s + f) / e, 0, 1)
    s = np.clip((b * t - c) / a, 0, 1)
    best = np.linalg.norm(p0 + s * d1 - q0 - t * d2)
    for x, (y0, y1) in ((p0, (q0, q1)), (p1, (q0, q1)), (q0, (p0, p1)), (q1, (p0, p1))):
        dy = y1 - y0
        u = np.clip((x - y0) @ dy / (dy @ dy), 0, 1)
        best = min(best, np.linalg.norm(y0 + u * dy - x))
    return best


def _mesh_distance(va, fa, vb, fb):
    """Exact distance between two disjoint triangle meshes: the smallest vertex-triangle and
    edge-edge distance (plain Python)."""
    ta, tb = va[fa], vb[fb]
    best = min(min(kc.point_triangle_distance(v, t) for t in tb) for v in va)
    best = min(best, min(min(kc.point_triangle_distance(v, t) for t in ta) for v in vb))
    ea = [(t[i], t[(i + 1) % 3]) for t in ta for i in range(3)]
    eb = [(t[i], t[(i + 1) % 3]) for t in tb for i in range(3)]
    return min(best, min(_segment_distance(*x, *y) for x in ea for y in eb))


@settings(max_examples=40, deadline=None)
@given(st.floats(-0.6, 0.6), st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1),
       st.floats(0, 60))
def test_two_boxes_against_manifold_and_exact_distance(gap, dy, dz, axis_z, angle):
    """Meshes our generators did not make (trimesh boxes): the truth is manifold3d's
    intersection volume and the exact mesh distance (vertex-triangle and edge-edge)."""
    box_a = trimesh.creation.box([2.0, 1.6, 1.2])
    box_b = trimesh.creation.box([1.0, 0.8, 1.4])
    a = Body.from_mesh(box_a, H)
    b = Body.from_mesh(box_b, H)
    rot = _rotation([0.3, 0.2, 1.0 + axis_z], angle)
    # place b beside a along x with the requested gap between their x extents (before rotation
    # of b, whose half extent along x is then the support of the rotated box)
    verts_b = box_b.vertices @ rot.T
    t = np.array([1.0 - verts_b[:, 0].min() + gap, 0.3 * dy, 0.3 * dz])
    p = Pose(Pose.from_axis_angle([0.3, 0.2, 1.0 + axis_z], angle).quaternion, t)
    moved = box_b.vertices @ rot.T + t
    overlap = manifold_overlap_volume(box_a.vertices, box_a.faces, moved, box_b.faces)
    dist = _mesh_distance(box_a.vertices, box_a.faces, moved, box_b.faces)
    hit = collides(b, StaticField.from_bodies([a]), p)
    if overlap > 1e-9:
        assert hit
    if overlap == 0.0 and dist >= GAP:
        assert not hit


def test_bound_is_tight_for_spheres():
    a = Body.from_spheres([[0.0, 0.0, 0.0]], 3.0, H)
    b = Body.from_spheres([[0.0, 0.0, 0.0]], 2.0, H)
    f = StaticField.from_bodies([a])
    assert collides(b, f, Pose(translation=[5.0 + 0.9 * GAP, 0.0, 0.0]))  # inside the bound
    assert not collides(b, f, Pose(translation=[5.0 + 1.01 * GAP, 0.0, 0.0]))
    assert collides(b, f, Pose(translation=[5.0 + 0.9 * 2 * GAP, 0.0, 0.0]), gap=2 * GAP)


def test_containment_both_ways():
    big = Body.from_spheres([[0, 0, 0]], 3.0, H)
    small = Body.from_spheres([[0, 0, 0]], 1.0, H)
    assert collides(small, StaticField.from_bodies([big]), Pose(translation=[0.2, 0.1, 0.0]))
    assert collides(big, StaticField.from_bodies([small]), Pose(translation=[0.2, 0.1, 0.0]))
    # no surface sample of the big moving body is near the small static ball: containment did it
    f = StaticField.from_bodies([small])
    coll_args = __import__("tangle.geometry.queries", fromlist=["x"]).collision_arguments(big, f)
    p = Pose(translation=[0.2, 0.1, 0.0])
    assert not kc.surface_hit(p.matrix, p.translation, coll_args.samples, coll_args.surface)
    assert kc.contained(p.matrix, p.translation, coll_args)


# ---- kernels against plain-Python references ---------------------------------------------------
def test_point_triangle_distance_matches_brute_force():
    rng = np.random.default_rng(3)
    for _ in range(60):
        tri = rng.normal(size=(3, 3))
        p = rng.normal(size=3) * 2
        uv = rng.random((20000, 2))
        flip = uv.sum(axis=1) > 1
        uv[flip] = 1 - uv[flip]
        pts = tri[0] + uv[:, :1] * (tri[1] - tri[0]) + uv[:, 1:] * (tri[2] - tri[0])
        ref = np.linalg.norm(pts - p, axis=1).min()
        got = kc.point_triangle_distance(p, tri)
        assert got <= ref + 1e-12 and got == pytest.approx(ref, abs=0.02)


def test_point_ellipsoid_distance_matches_minimisation():
    rng = np.random.default_rng(4)
    for _ in range(40):
        axes = rng.uniform(0.5, 3.0, 3)
        rot = _rotation(rng.normal(size=3), rng.uniform(0, 180))
        c = rng.normal(size=3)
        p = c + rng.normal(size=3) * 4

        def dist(angles, p=p, axes=axes, rot=rot, c=c):
            th, ph = angles
            return np.linalg.norm(c + rot @ (axes * [np.sin(th) * np.cos(ph),
                                                     np.sin(th) * np.sin(ph), np.cos(th)]) - p)

        grid = [(th, ph) for th in np.linspace(0, np.pi, 60) for ph in np.linspace(0, 2 * np.pi, 120)]
        th0, ph0 = min(grid, key=dist)
        best = dist((th0, ph0))
        for _ in range(3):  # coordinate refinement
            th0 = minimize_scalar(lambda th, ph=ph0: dist((th, ph)),
                                  bounds=(th0 - 0.1, th0 + 0.1), method="bounded").x
            ph0 = minimize_scalar(lambda ph, th=th0: dist((th, ph)),
                                  bounds=(ph0 - 0.1, ph0 + 0.1), method="bounded").x
            best = min(best, dist((th0, ph0)))
        inside = np.sum(((rot.T @ (p - c)) / axes) ** 2) <= 1
        got = kc.point_ellipsoid_distance(p, c, axes, rot)
        if inside:
            assert got == 0.0
        else:
            assert got == pytest.approx(best, abs=1e-6)


@pytest.mark.parametrize("kind", ["mesh", "ellipsoids"])
def test_surface_samples_cover_the_surface(kind):
    """Every point of the surface lies within ``cover`` of a sample (dense random points)."""
    from scipy.spatial import cKDTree

    cover = 0.15
    if kind == "mesh":
        mesh = trimesh.creation.icosphere(2, radius=1.3)
        surface = Surface.from_mesh(mesh.vertices, mesh.faces)
        dense = trimesh.sample.sample_surface(mesh, 50000, seed=0)[0]
    else:
        rot = _rotation([1, 2, 3], 30)
        c = np.array([[0.0, 0, 0], [1.5, 0.2, 0]])
        axes = np.array([[2.0, 1.0, 0.8], [1.2, 1.2, 1.2]])
        surface = Surface.from_ellipsoids(c, axes, np.stack([rot, np.eye(3)]))
        u = np.random.default_rng(0).normal(size=(50000, 3))
        u /= np.linalg.norm(u, axis=1, keepdims=True)
        dense = c[0] + (u * axes[0]) @ rot.T
        m = surface.forms[1]
        d = dense - c[1]
        dense = dense[np.einsum("ni,ij,nj->n", d, m, d) > 1]  # on the union's boundary
    d, _ = cKDTree(surface.samples(cover)).query(dense)
    assert d.max() <= cover


def test_a_body_without_surface_is_refused():
    from tangle.geometry.solid import solid_from_ellipsoids

    solid = solid_from_ellipsoids([[0, 0, 0]], [[1, 1, 1]], np.eye(3)[None], H)
    bare = Body(solid, np.zeros((1, 3)))
    f = StaticField.from_bodies([Body.from_spheres([[0, 0, 0]], 1.0, H)])
    with pytest.raises(ValueError, match="no exact surface"):
        collides(bare, f)
    with pytest.raises(ValueError, match="exact surfaces"):
        collides(Body.from_spheres([[0, 0, 0]], 1.0, H), StaticField([solid]))


def test_node_bounds_are_lower_bounds_of_the_surface_distance():
    """Plain-Python check of the static index: every stored node value is at most the exact
    distance from the node to the nearest surface (sphere surfaces: | |x - c| - r |)."""
    centres = np.array([[0.0, 0.0, 0.0], [1.4, 0.3, 0.0]])
    radii = np.array([1.0, 0.8])
    f = StaticField.from_bodies([Body.from_spheres(centres, radii, H)])
    s = f.surface_arrays(GAP)
    listed = np.argwhere(s.top != kc.NONE)
    rng = np.random.default_rng(0)
    for pos in listed[rng.choice(len(listed), 40, replace=False)]:
        b = s.top[tuple(pos)]
        idx = np.stack(np.meshgrid(*[np.arange(5)] * 3, indexing="ij"), -1).reshape(-1, 3)
        x = s.origin + (pos * 4 + idx) * s.spacing
        true = np.abs(np.linalg.norm(x[:, None] - centres, axis=2) - radii).min(axis=1)
        assert np.all(s.nodes[b].reshape(-1) <= np.minimum(true, s.reach) + 1e-6)


def test_threaded_batches_equal_single_calls():
    from tangle.geometry import kernels_field as kf
    from tangle.geometry.queries import collision_arguments, overlap_arguments

    a = Body.from_spheres([[0.0, 0.0, 0.0]], 2.0, H)
    b = Body.from_spheres([[0.0, 0.0, 0.0]], 1.0, H)
    f = StaticField.from_bodies([a])
    rng = np.random.default_rng(2)
    poses = [Pose.from_axis_angle(rng.normal(size=3), rng.uniform(0, 90), rng.normal(size=3) * 2)
             for _ in range(25)]
    rots = np.array([p.matrix for p in poses])
    ts = np.array([p.translation for p in poses])
    ov, coll = overlap_arguments(b, f), collision_arguments(b, f)
    many = kf.overlap_volumes(rots, ts, ov)
    assert np.array_equal(many, [kf.estimate(r, t, ov) for r, t in zip(rots, ts, strict=True)])
    hits = kc.collides_many(rots, ts, coll)
    assert np.array_equal(hits, [kc.collides(r, t, coll) for r, t in zip(rots, ts, strict=True)])
    assert 0 < hits.sum() < len(hits)


def test_the_witness_orders_the_work_never_the_verdict():
    """After a colliding pose the witness is a sample inside the static sphere or within the gap of
    it (checked with the exact distance in plain Python); any witness, a stale one, none, or an index out of
    range, gives every pose the verdict of a fresh search."""
    from tangle.geometry.queries import collision_arguments

    centre, radius = np.zeros(3), 2.0
    f = StaticField.from_bodies([Body.from_spheres([centre], radius, H)])
    coll = collision_arguments(Body.from_spheres([[0.0, 0.0, 0.0]], 1.0, H), f)
    rng = np.random.default_rng(8)
    poses = [Pose.from_axis_angle(rng.normal(size=3), rng.uniform(0, 90),
                                  rng.normal(size=3) / np.sqrt(3) * rng.uniform(2.6, 3.3))
             for _ in range(120)]
    witness = coll.samples.witness
    fresh = []
    for p in poses:
        witness[0] = -1
        hit = kc.collides(p.matrix, p.translation, coll)
        fresh.append(hit)
        if hit and witness[0] >= 0:
            x = p.matrix @ coll.samples.points[witness[0]] + p.translation
            assert np.linalg.norm(x - centre) - radius < GAP
    assert 10 < sum(fresh) < 110
    n = len(coll.samples.points)
    for start in (-1, 0, n // 2, n - 1, n, 10**9):
        witness[0] = start
        got = [kc.collides(p.matrix, p.translation, coll) for p in poses]  # the witness carried along
        assert got == fresh
