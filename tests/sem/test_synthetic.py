"""Synthetic stacks: budding rules, steric rejection, fracture into branches, rendering, truth."""

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import ndimage

from tangle.rng import generator
from tangle.sem.bonds import branches
from tangle.sem.cluster import Cells, ClusterParams, fracture, grow
from tangle.sem.render import RenderParams, render_into, touching_pairs
from tangle.sem.stack_io import read_stack
from tangle.sem.synthetic import SyntheticParams, generate, generate_zarr, toy_params


def _inside(points, c, u, a, b):
    d = points - c
    s = d @ u
    r = np.linalg.norm(d - s[:, None] * u, axis=1)
    return (s / a) ** 2 + (r / b) ** 2 < 1.0


@pytest.fixture(scope="module")
def grown():
    p = ClusterParams()
    cells = grow(p, generator(5, "grow-test"), np.full(3, 40.0), 3, 0.3 * 40.0**3)
    return p, cells


def test_daughters_sit_on_their_mothers_along_the_normal(grown):
    p, c = grown
    d = np.flatnonzero(c.mother >= 0)
    assert d.size > 20
    m = c.mother[d]
    # the bud site lies on the mother's surface
    rel = c.site[d] - c.centre[m]
    s = np.einsum("ij,ij->i", rel, c.axis[m])
    r = np.linalg.norm(rel - s[:, None] * c.axis[m], axis=1)
    np.testing.assert_allclose((s / c.half_length[m]) ** 2 + (r / c.half_width[m]) ** 2, 1.0, atol=1e-9)
    # the daughter's axis is the mother's outward surface normal there
    normal = s[:, None] / c.half_length[m, None] ** 2 * c.axis[m] + (
        (rel - s[:, None] * c.axis[m]) / c.half_width[m, None] ** 2
    )
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    np.testing.assert_allclose(np.einsum("ij,ij->i", normal, c.axis[d]), 1.0, atol=1e-9)
    # and its proximal pole reaches neck_overlap_um into the mother
    pole = c.centre[d] - c.half_length[d, None] * c.axis[d]
    np.testing.assert_allclose(np.linalg.norm(pole - c.site[d], axis=1), p.neck_overlap_um, atol=1e-9)


def test_budding_angles_and_scar_exclusion(grown):
    p, c = grown
    d = np.flatnonzero(c.mother >= 0)
    m = c.mother[d]
    rel = c.site[d] - c.centre[m]
    s = np.einsum("ij,ij->i", rel, c.axis[m])
    polar = np.degrees(np.arccos(np.clip(s / c.half_length[m], -1, 1)))  # parametric angle
    first = np.array([np.flatnonzero(c.mother == mm)[0] == dd for dd, mm in zip(d, m, strict=True)])
    later = ~first
    assert np.all(
        (polar[later] > p.later_bud_polar_deg - 1e-6) & (polar[later] < p.later_bud_polar_deg + 1e-6)
    )
    assert np.all(
        (polar[first] <= p.first_bud_max_deg + 1e-6) | (np.abs(polar[first] - p.later_bud_polar_deg) < 1e-6)
    )
    d_ref = p.mean_diameter_um
    for mother in np.unique(m):
        scars = np.vstack([c.site[mother : mother + 1], c.site[d[m == mother]]])
        excl = p.scar_exclusion_um * 2 * c.half_width[mother] / d_ref
        dist = np.linalg.norm(scars[:, None] - scars[None], axis=-1)
        assert np.all(dist[np.triu_indices(len(scars), 1)] >= excl - 1e-9)


def test_first_buds_mostly_at_the_distal_pole():
    """Sparse growth (little rejection): about first_bud_pole_prob = 0.8 of first buds at the
    pole."""
    p = ClusterParams()
    shares = []
    for seed in range(4):
        c = grow(p, generator(seed, "sparse"), np.full(3, 200.0), 1, 40 * p.volume_um3)
        d = np.flatnonzero(c.mother >= 0)
        m = c.mother[d]
        s = np.einsum("ij,ij->i", c.site[d] - c.centre[m], c.axis[m])
        polar = np.degrees(np.arccos(np.clip(s / c.half_length[m], -1, 1)))
        first = np.array([np.flatnonzero(c.mother == mm)[0] == dd for dd, mm in zip(d, m, strict=True)])
        shares.extend(polar[first] <= p.first_bud_max_deg + 1e-6)
    assert len(shares) >= 60
    assert 0.6 < np.mean(shares) < 0.95


def test_no_cell_overlaps_another_but_its_mother(grown):
    p, c = grown
    rng = np.random.default_rng(0)
    ball = rng.normal(size=(400, 3))
    ball *= (rng.random(400) ** (1 / 3) / np.linalg.norm(ball, axis=1))[:, None]
    shrink = 0.9  # the probe test runs at 0.97; a deeper overlap would show here
    for i in range(c.n):
        u = c.axis[i]
        t = np.array([0.0, -u[2], u[1]]) if abs(u[0]) < 0.9 else np.array([u[2], 0.0, -u[0]])
        v = t / np.linalg.norm(t)
        w = np.cross(u, v)
        pts = c.centre[i] + shrink * (
            c.half_length[i] * ball[:, :1] * u + c.half_width[i] * (ball[:, 1:2] * v + ball[:, 2:] * w)
        )
        for j in range(c.n):
            if j == i or c.mother[i] == j or c.mother[j] == i:
                continue
            if np.linalg.norm(c.centre[i] - c.centre[j]) > c.half_length[i] + c.half_length[j]:
                continue
            assert not _inside(
                pts, c.centre[j], c.axis[j], shrink * c.half_length[j], shrink * c.half_width[j]
            ).any(), (i, j)


def _tree(n, rng):
    mother = np.array([-1] + [int(rng.integers(0, i)) for i in range(1, n)])
    z = np.zeros((n, 3))
    return Cells(z, z, np.ones(n), np.ones(n), mother, z, np.zeros(n, bool), np.zeros(n, int))


@given(st.integers(1, 300), st.floats(1.0, 40.0), st.integers(0, 1000))
@settings(max_examples=40, deadline=None)
def test_fracture_gives_one_branch_per_broken_bond(n, size, seed):
    rng = np.random.default_rng(seed)
    cells = _tree(n, rng)
    fracture(cells, rng, size)
    intact = np.flatnonzero((cells.mother >= 0) & ~cells.broken)
    branch = branches(n, pd.DataFrame({"mother": cells.mother[intact] + 1, "child": intact + 1}))
    assert branch.max() + 1 == 1 + cells.broken.sum()
    # every intact bond stays inside one branch, every broken one separates two
    d = np.flatnonzero(cells.mother >= 0)
    same = branch[d] == branch[cells.mother[d]]
    np.testing.assert_array_equal(same, ~cells.broken[d])


def test_stack_ground_truth_is_consistent(toy_stack):
    s = toy_stack
    assert s.image.dtype == np.uint8 and s.image.shape == s.labels.shape == (56, 56, 56)
    counts = np.bincount(s.labels.ravel(), minlength=s.grown.n + 1)
    np.testing.assert_array_equal(counts[s.cells.label], s.cells.voxels)
    assert set(np.flatnonzero(counts[1:]) + 1) == set(s.cells.label)
    assert 0.2 < s.packing < 0.5
    # brightness: resin dark, cells brighter
    assert s.image[s.labels == 0].mean() + 40 < s.image[s.labels > 0].mean()
    # no intact visible bond joins two true branches
    branch = dict(zip(s.cells.cell, s.cells.branch, strict=True))
    for m, d, broken in zip(s.bonds.mother, s.bonds.daughter, s.bonds.broken, strict=True):
        if not broken:
            assert branch[m] == branch[d]


def test_generation_is_reproducible_and_replicates_differ():
    p = toy_params(side_um=16.0, voxel_um=1.0)
    a, b = generate(p, 9, 0, "r"), generate(p, 9, 0, "r")
    np.testing.assert_array_equal(a.image, b.image)
    c = generate(p, 9, 1, "r")
    assert not np.array_equal(a.labels, c.labels)


def test_fracture_gap_separates_broken_neighbours():
    """A wide fracture gap leaves resin between a daughter and its mother; an intact neck fuses."""
    c = np.array([[5.0, 5.0, 4.0], [5.0, 5.0, 4.0]])
    u = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, 1.0]])
    a = np.array([2.5, 2.5])
    b = np.array([1.5, 1.5])
    site = c[0] + a[0] * u[0]
    c[1] = site + (a[1] - 0.5) * u[1]
    for broken, gap in ((False, 0.0), (True, 1.0)):
        cells = Cells(
            c.copy(),
            u,
            a,
            b,
            np.array([-1, 0]),
            np.vstack([c[0] - a[0] * u[0], site]),
            np.array([False, broken]),
            np.zeros(2, int),
        )
        labels = np.empty((40, 40, 60), dtype=np.int32)
        _, pairs = render_into(
            cells,
            np.array([0.0, gap]),
            np.full(3, 0.125),
            np.full(3, 0.25),
            RenderParams(noise_sd=0, drift_sd=0),
            generator(0, "g"),
            np.empty(labels.shape, dtype=np.uint8),
            labels,
        )
        touching = ndimage.binary_dilation(labels == 1) & (labels == 2)
        assert touching.any() != broken
        assert ([1, 2] in pairs.tolist()) != broken


def test_touching_pairs_equal_a_brute_force_count():
    rng = np.random.default_rng(2)
    labels = rng.integers(0, 5, (7, 6, 5)).astype(np.int32)
    found = set()
    for z, y, x in np.ndindex(labels.shape):
        for dz, dy, dx in ((1, 0, 0), (0, 1, 0), (0, 0, 1)):
            if z + dz < 7 and y + dy < 6 and x + dx < 5:
                a, b = labels[z, y, x], labels[z + dz, y + dy, x + dx]
                if a and b and a != b:
                    found.add((min(a, b), max(a, b)))
    assert set(map(tuple, touching_pairs(labels).tolist())) == found


def test_intact_bonds_are_visible_where_their_cells_touch(toy_stack):
    """Ground truth: an intact bond is in the block exactly when its two cells share a voxel face
    there (the neck is visible), whether or not the bud site itself lies inside."""
    s = toy_stack
    pairs = set(map(tuple, touching_pairs(s.labels).tolist()))
    visible = set(s.cells.cell)
    intact = s.bonds[~s.bonds.broken]
    assert len(intact) > 20
    for m, d in zip(intact.mother, intact.daughter, strict=True):
        assert (min(m, d) + 1, max(m, d) + 1) in pairs
    shown = set(zip(intact.mother, intact.daughter, strict=True))
    g = s.grown
    for d in range(g.n):
        m = g.mother[d]
        if m >= 0 and not g.broken[d] and m in visible and d in visible and (m, d) not in shown:
            assert (min(m, d) + 1, max(m, d) + 1) not in pairs


def test_parameter_validation_names_the_parameter():
    with pytest.raises(ValueError, match="packing"):
        SyntheticParams(packing=0.9)
    with pytest.raises(ValueError, match="first_bud_pole_prob"):
        ClusterParams(first_bud_pole_prob=1.5)
    with pytest.raises(ValueError, match="fracture_gap"):
        RenderParams(fracture_gap_min_um=0.5, fracture_gap_max_um=0.1)


def test_slab_render_into_zarr_gives_the_same_stack(tmp_path):
    """Rendered in z-slabs of 3 slices (blur halo crossing every slab edge) into Zarr: the same
    pixels, labels, ground truth and packing as the in-memory render."""
    params = toy_params(side_um=20.0, voxel_um=0.25)  # 80^3, blur sigma 0.6 voxels
    whole = generate(params, 4, 1, "slabs")
    n = params.shape[1] * params.shape[2]
    slabbed = generate_zarr(params, 4, 1, "slabs", tmp_path / "image.zarr", tmp_path / "labels.zarr", 3 * n)
    np.testing.assert_array_equal(np.asarray(slabbed.image[...]), whole.image)
    np.testing.assert_array_equal(np.asarray(slabbed.labels[...]), whole.labels)
    pd.testing.assert_frame_equal(slabbed.cells, whole.cells)
    pd.testing.assert_frame_equal(slabbed.bonds, whole.bonds)
    assert slabbed.packing == whole.packing
    assert whole.image.std() > 10 and whole.labels.max() > 10
    stored = read_stack(tmp_path / "image.zarr")
    np.testing.assert_allclose(stored.voxel_um, 0.25)
