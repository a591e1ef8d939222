import numpy as np
import pytest

from tangle.geometry.alpha import alpha_shape, alpha_shape_body, critical_alpha
from tangle.geometry.bodies import Body
from tangle.geometry.branches import BranchShape, synthetic_branch
from tangle.geometry.hull import convex_hull, penetrates
from tangle.geometry.pose import Pose
from tangle.rng import generator


def test_alpha_shape_limits():
    rng = np.random.default_rng(4)
    pts = rng.normal(size=(300, 3))
    big = alpha_shape(pts, 1e6)
    assert big.volume == pytest.approx(convex_hull(pts).volume, rel=1e-9)
    small = alpha_shape(pts, 0.05)
    assert small.volume < 0.05 * big.volume
    q = rng.normal(size=(500, 3)) * 0.5
    assert np.array_equal(big.contains(q), convex_hull(pts).contains(q, tol=1e-12))
    with pytest.raises(ValueError, match="alpha"):
        alpha_shape(pts, 0.0)
    with pytest.raises(ValueError, match="coplanar"):
        alpha_shape(np.c_[rng.random((20, 2)), np.zeros(20)], 1.0)


def test_alpha_shape_of_two_balls_fills_the_neck():
    union = Body.from_spheres([[0, 0, 0], [3.4, 0, 0]], 2.0, 0.2)
    a = alpha_shape(union.points, 2.5)
    assert a.volume > union.volume  # the crevice at the neck is filled
    assert a.volume < convex_hull(union.points).volume
    body = alpha_shape_body(union.points, 2.5, 0.2)
    assert body.volume == pytest.approx(a.volume, rel=0.03)


def test_alpha_shape_of_a_branch_exceeds_union_of_cells():
    cells = synthetic_branch(BranchShape(n_cells=5), generator(0, "alpha-test"))
    b = Body.from_ellipsoids(*cells[:2], 0.5, rotations=cells[2])
    a = alpha_shape(b.points, 4.0)  # about a cell radius (cells 12.8 x 6.4 um)
    assert 1.05 * b.volume < a.volume < convex_hull(b.points).volume
    # the boundary samples lie on the union's surface, none buried inside another cell
    c, ax, r = cells
    for e in range(len(c)):
        d = (b.points - c[e]) @ r[e]
        assert np.all(np.sum((d / ax[e]) ** 2, axis=1) > 1 - 1e-6)


def test_hull_penetration_between_bodies():
    ring = Body.from_spheres([[np.cos(t) * 4, np.sin(t) * 4, 0] for t in np.linspace(0, 6, 12)],
                             1.0, 0.25)
    core = Body.from_spheres([[0, 0, 0]], 1.0, 0.25)
    assert penetrates(core.solid_points(), ring.hull(), tol=0.5)
    far = core.with_pose(Pose(translation=[20, 0, 0]))
    assert not penetrates(far.solid_points(), ring.hull(), tol=0.0)
    assert np.allclose(far.centre_of_mass_world, [20, 0, 0], atol=1e-9)


def test_boundary_faces_close_the_shape_outward():
    rng = np.random.default_rng(7)
    pts = rng.normal(size=(400, 3))
    for alpha in (0.6, 1.0, np.inf):
        a = alpha_shape(pts, alpha)
        f = a.boundary_faces()
        p = a.points
        # divergence theorem: sum of signed tetrahedra (origin, face) = enclosed volume
        signed = np.einsum("ij,ij->i", p[f[:, 0]], np.cross(p[f[:, 1]], p[f[:, 2]])).sum() / 6
        assert signed == pytest.approx(a.volume, rel=1e-9)
        # every edge of a closed surface is used an even number of times
        edges = np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), axis=1)
        _, counts = np.unique(edges, axis=0, return_counts=True)
        assert np.all(counts % 2 == 0)


def test_critical_alpha_of_a_cubic_lattice_is_half_the_cube_diagonal():
    g = np.arange(4.0)
    pts = np.stack(np.meshgrid(g, g, g, indexing="ij"), -1).reshape(-1, 3)
    pts = pts + np.random.default_rng(0).normal(scale=1e-6, size=pts.shape)  # break ties
    crit = critical_alpha(pts)
    assert crit == pytest.approx(np.sqrt(3) / 2, rel=1e-4)

    def kept_points(alpha):
        a = alpha_shape(pts, alpha)
        return len(np.unique(a.delaunay.simplices[a.kept]))

    assert kept_points(crit * (1 + 1e-9)) == len(pts)  # every point kept at the critical radius
    assert kept_points(crit * (1 - 1e-6)) < len(pts)  # and not below it


def test_boundary_of_degenerate_points_encloses_the_hull():
    # an exact cubic lattice: every cube's eight points are cospherical, Qhull leaves flat
    # tetrahedra, and their orientation is rounding noise
    g = np.arange(4.0)
    pts = np.stack(np.meshgrid(g, g, g, indexing="ij"), -1).reshape(-1, 3)
    a = alpha_shape(pts, np.inf)
    f = a.boundary_faces()
    signed = np.einsum("ij,ij->i", pts[f[:, 0]], np.cross(pts[f[:, 1]], pts[f[:, 2]])).sum() / 6
    assert signed == pytest.approx(27.0, rel=1e-12)
    assert alpha_shape_body(pts, np.inf, 0.25, 2).volume == pytest.approx(27.0, rel=1e-6)


@pytest.mark.parametrize("alpha", [0.8, 1.5, 3.0, np.inf])
def test_joggled_alpha_volume_matches_qhulls_merged_triangulation_on_lattice_vertices(alpha):
    # marching-cubes vertices of a voxel mask lie on a half-voxel lattice: the degenerate input
    # the joggle is for. Reference: Qhull's own triangulation of the unmoved points (merged facets)
    from scipy.spatial import Delaunay
    from skimage.measure import marching_cubes

    from tangle.geometry.alpha import _circumradii

    z, y, x = np.mgrid[:24, :24, :30]
    left_ball = (z - 11.5) ** 2 + (y - 11.5) ** 2 + (x - 9) ** 2 < 49
    right_ball = (z - 12) ** 2 + (y - 12) ** 2 + (x - 20) ** 2 < 30
    mask = left_ball | right_ball
    v = marching_cubes(np.pad(mask, 1).astype(np.float32), 0.5, spacing=(0.25, 0.25, 0.25))[0]
    d = Delaunay(v)
    p = v[d.simplices[_circumradii(v, d.simplices) <= alpha]]
    reference = np.abs(np.linalg.det(p[:, 1:] - p[:, :1])).sum() / 6.0
    shape = alpha_shape(v, alpha)
    assert shape.volume == pytest.approx(reference, rel=1e-9)
    assert np.array_equal(alpha_shape(v, alpha).delaunay.simplices, shape.delaunay.simplices)
