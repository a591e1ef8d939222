"""Snowflake-yeast clusters grown by budding with steric rejection, then fractured into branches.

Rules (the first author's public cluster simulator and the lab's published source data): a cell
buds its first daughter at the distal pole (polar angle within ``first_bud_max_deg``) with
probability ``first_bud_pole_prob``, later daughters at ``later_bud_polar_deg``; the daughter's long
axis is the mother's surface normal at the bud site; no bud closer than ``scar_exclusion_um``
(scaled with the mother's diameter) to an existing scar; no daughter may overlap any cell but its
mother. Cells are prolate spheroids with volume ~ ``volume_um3`` and aspect ratio ~
``aspect_ratio``. All points and vectors are in array order (z, y, x), in um.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tangle.sem._kernels import grid_neighbours, spheroid_overlaps


@dataclass(frozen=True)
class ClusterParams:
    """Cell shape and budding rules (um, degrees)."""

    volume_um3: float = 110.0
    volume_sd_um3: float = 15.0
    aspect_ratio: float = 2.85
    aspect_ratio_sd: float = 0.66
    aspect_ratio_min: float = 1.3
    first_bud_pole_prob: float = 0.8
    first_bud_max_deg: float = 10.0
    later_bud_polar_deg: float = 45.0
    scar_exclusion_um: float = 1.17
    neck_overlap_um: float = 0.6
    max_daughters: int = 6
    bud_attempts: int = 8
    overlap_shrink: float = 0.97

    def __post_init__(self):
        _positive(self, "volume_um3", "volume_sd_um3", "aspect_ratio", "scar_exclusion_um")
        if self.volume_sd_um3 >= self.volume_um3:
            raise ValueError(f"volume_sd_um3={self.volume_sd_um3} must be < volume_um3")
        if not 1.0 <= self.aspect_ratio_min <= self.aspect_ratio:
            raise ValueError(f"aspect_ratio_min={self.aspect_ratio_min} must be in [1, aspect_ratio]")
        if self.aspect_ratio_sd < 0:
            raise ValueError(f"aspect_ratio_sd={self.aspect_ratio_sd} must be >= 0")
        if not 0.0 <= self.first_bud_pole_prob <= 1.0:
            raise ValueError(f"first_bud_pole_prob={self.first_bud_pole_prob} must be in [0, 1]")
        for name in ("first_bud_max_deg", "later_bud_polar_deg"):
            if not 0.0 <= getattr(self, name) < 90.0:
                raise ValueError(f"{name}={getattr(self, name)} must be in [0, 90) degrees")
        if not 0.0 <= self.neck_overlap_um < 2.0:
            raise ValueError(f"neck_overlap_um={self.neck_overlap_um} must be in [0, 2) um")
        if self.max_daughters < 1 or self.bud_attempts < 1:
            raise ValueError("max_daughters and bud_attempts must be >= 1")
        if not 0.5 < self.overlap_shrink <= 1.0:
            raise ValueError(f"overlap_shrink={self.overlap_shrink} must be in (0.5, 1]")

    @property
    def mean_diameter_um(self) -> float:
        """Diameter of the mean cell: V = pi L d^2 / 6 with L = AR d."""
        return (6.0 * self.volume_um3 / (math.pi * self.aspect_ratio)) ** (1.0 / 3.0)

    @property
    def mean_length_um(self) -> float:
        return self.aspect_ratio * self.mean_diameter_um


def _positive(obj, *names):
    for name in names:
        value = getattr(obj, name)
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
            raise ValueError(f"{name}={value!r} must be a positive finite number")


@dataclass
class Cells:
    """A grown population: spheroids, their mother-daughter tree and which bonds are broken.

    ``mother[i]`` is the index of cell i's mother (-1 for a founder); ``site[i]`` the bud site on
    the mother (the birth scar); ``broken[i]`` whether the bond to the mother is broken;
    ``cluster[i]`` the founder's index.
    """

    centre: np.ndarray
    axis: np.ndarray
    half_length: np.ndarray
    half_width: np.ndarray
    mother: np.ndarray
    site: np.ndarray
    broken: np.ndarray
    cluster: np.ndarray

    @property
    def n(self) -> int:
        return int(self.centre.shape[0])

    @property
    def volume_um3(self) -> np.ndarray:
        return 4.0 / 3.0 * np.pi * self.half_length * self.half_width**2


def _unit(v):
    return v / np.linalg.norm(v)


def _frame(u):
    """Two unit vectors orthogonal to u (three floats) and to each other, as float triples."""
    tx, ty, tz = (0.0, -u[2], u[1]) if abs(u[0]) < 0.9 else (u[2], 0.0, -u[0])
    norm = math.sqrt(tx * tx + ty * ty + tz * tz)
    v = (tx / norm, ty / norm, tz / norm)
    w = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
    return v, w


def _bud_site(c, u, a, b, polar_rad, azimuth_rad):
    """Point on the spheroid's distal half at parametric polar angle, and the outward normal
    (scalar arithmetic: this runs for every bud attempt)."""
    v, w = _frame(u)
    ca, sa = math.cos(azimuth_rad), math.sin(azimuth_rad)
    cp, sp = math.cos(polar_rad), math.sin(polar_rad)
    radial = [ca * v[k] + sa * w[k] for k in range(3)]
    point = np.array([c[k] + a * cp * u[k] + b * sp * radial[k] for k in range(3)])
    normal = [cp / a * u[k] + sp / b * radial[k] for k in range(3)]
    norm = math.sqrt(normal[0] ** 2 + normal[1] ** 2 + normal[2] ** 2)
    return point, np.array(normal) / norm


def _near_scar(point, scars, exclusion: float) -> bool:
    """Whether ``point`` lies closer than ``exclusion`` (um) to any of ``scars``."""
    limit = exclusion * exclusion
    return any(
        (point[0] - q[0]) ** 2 + (point[1] - q[1]) ** 2 + (point[2] - q[2]) ** 2 < limit for q in scars
    )


def _draw_shape(rng, p: ClusterParams):
    """Half-length and half-width (um) of a new cell from the volume and aspect distributions."""
    volume = max(p.volume_um3 + p.volume_sd_um3 * rng.standard_normal(), 0.3 * p.volume_um3)
    aspect = max(p.aspect_ratio + p.aspect_ratio_sd * rng.standard_normal(), p.aspect_ratio_min)
    diameter = (6.0 * volume / (math.pi * aspect)) ** (1.0 / 3.0)
    return 0.5 * aspect * diameter, 0.5 * diameter


def unit_ball_probe(count: int = 96) -> np.ndarray:
    """Deterministic probe points for the overlap test: a Fibonacci sphere plus the axis."""
    k = np.arange(count, dtype=np.float64) + 0.5
    polar = np.arccos(1.0 - 2.0 * k / count)
    azim = np.pi * (1.0 + 5.0**0.5) * k
    surface = np.stack([np.cos(polar), np.sin(polar) * np.cos(azim), np.sin(polar) * np.sin(azim)], 1)
    axis = np.zeros((7, 3))
    axis[:, 0] = np.linspace(-0.9, 0.9, 7)
    return np.ascontiguousarray(np.concatenate([surface, axis]))


def grow(
    params: ClusterParams,
    rng: np.random.Generator,
    box_um: np.ndarray,
    n_founders: int,
    target_volume_um3: float,
    max_generations: int = 60,
) -> Cells:
    """Grow ``n_founders`` clusters inside the box [0, box_um) until their cells' total volume
    reaches ``target_volume_um3`` or no cell can bud any more.

    Founders sit at uniform random positions with random orientation; every generation each cell
    with fewer than ``max_daughters`` daughters tries to bud once (``bud_attempts`` azimuths).
    Daughters whose centre leaves the box are rejected.
    """
    box_um = np.asarray(box_um, dtype=np.float64)
    if box_um.shape != (3,) or np.any(box_um <= 0):
        raise ValueError(f"box_um={box_um!r} must be three positive lengths (um)")
    if n_founders < 1:
        raise ValueError(f"n_founders={n_founders} must be >= 1")
    cap = int(target_volume_um3 / (0.3 * params.volume_um3)) + n_founders + 16
    centre = np.zeros((cap, 3))
    axis = np.zeros((cap, 3))
    half_length = np.zeros(cap)
    half_width = np.zeros(cap)
    mother = np.full(cap, -1, dtype=np.int64)
    site = np.zeros((cap, 3))
    cluster = np.zeros(cap, dtype=np.int64)
    scars: list[list[np.ndarray]] = []
    n_daughters = np.zeros(cap, dtype=np.int64)
    probe = unit_ball_probe()
    n = 0
    total = 0.0
    # cells filed by centre in a grid of about one cell length, so a test visits only neighbours
    cell_um = params.mean_length_um
    dims = np.maximum(np.ceil(box_um / cell_um).astype(np.int64), 1)
    head = np.full(int(np.prod(dims)), -1, dtype=np.int64)
    nxt = np.full(cap, -1, dtype=np.int64)
    near = np.empty(cap, dtype=np.int64)
    longest = 0.0

    bz, by, bx = box_um.tolist()

    def fits(c, u, a, b, skip):
        if not (0.0 <= c[0] < bz and 0.0 <= c[1] < by and 0.0 <= c[2] < bx):
            return False
        count = grid_neighbours(c, a + longest, head, nxt, cell_um, dims, near)
        return not spheroid_overlaps(
            c,
            u,
            a,
            b,
            n,
            centre,
            axis,
            half_length,
            half_width,
            near[:count],
            skip,
            probe,
            params.overlap_shrink,
        )

    def file_cell(i):
        g = np.minimum((centre[i] // cell_um).astype(np.int64), dims - 1)
        k = (g[0] * dims[1] + g[1]) * dims[2] + g[2]
        nxt[i] = head[k]
        head[k] = i

    for f in range(n_founders):
        for _ in range(50):
            a, b = _draw_shape(rng, params)
            c = rng.uniform(0.0, 1.0, 3) * box_um
            u = _unit(rng.standard_normal(3))
            if fits(c, u, a, b, -1):
                break
        else:
            continue
        centre[n], axis[n], half_length[n], half_width[n] = c, u, a, b
        site[n] = c - a * u
        cluster[n] = f
        scars.append([c - a * u])
        file_cell(n)
        longest = max(longest, a)
        n += 1
        total += 4.0 / 3.0 * np.pi * a * b * b
    d_ref = params.mean_diameter_um
    for _ in range(max_generations):
        budded = False
        for m in rng.permutation(n):
            if total >= target_volume_um3 or n >= cap:
                break
            if n_daughters[m] >= params.max_daughters:
                continue
            first = n_daughters[m] == 0
            if first and rng.random() < params.first_bud_pole_prob:
                polar = math.radians(params.first_bud_max_deg) * math.sqrt(rng.random())
            else:
                polar = math.radians(params.later_bud_polar_deg)
            exclusion = params.scar_exclusion_um * (2.0 * half_width[m]) / d_ref
            a, b = _draw_shape(rng, params)
            mother_centre, mother_axis = centre[m].tolist(), axis[m].tolist()
            for _attempt in range(params.bud_attempts):
                point, normal = _bud_site(
                    mother_centre,
                    mother_axis,
                    half_length[m],
                    half_width[m],
                    polar,
                    rng.uniform(0.0, 2.0 * np.pi),
                )
                if _near_scar(point, scars[m], exclusion):
                    continue
                c = point + (a - params.neck_overlap_um) * normal
                if fits(c, normal, a, b, m):
                    centre[n], axis[n], half_length[n], half_width[n] = c, normal, a, b
                    mother[n], site[n], cluster[n] = m, point, cluster[m]
                    scars[m].append(point)
                    scars.append([point])
                    n_daughters[m] += 1
                    file_cell(n)
                    longest = max(longest, a)
                    n += 1
                    total += 4.0 / 3.0 * np.pi * a * b * b
                    budded = True
                    break
        if not budded or total >= target_volume_um3 or n >= cap:
            break
    return Cells(
        centre[:n].copy(),
        axis[:n].copy(),
        half_length[:n].copy(),
        half_width[:n].copy(),
        mother[:n].copy(),
        site[:n].copy(),
        np.zeros(n, dtype=bool),
        cluster[:n].copy(),
    )


def fracture(cells: Cells, rng: np.random.Generator, branch_cells: float, spread: float = 0.5) -> None:
    """Break bonds so every tree falls into branches of about ``branch_cells`` cells (in place).

    Post-order over each tree: once a subtree holds at least its drawn target size (uniform in
    ``branch_cells * [1 - spread, 1 + spread]``), the bond to its mother breaks.
    """
    if branch_cells < 1:
        raise ValueError(f"branch_cells={branch_cells} must be >= 1")
    if not 0.0 <= spread < 1.0:
        raise ValueError(f"spread={spread} must be in [0, 1)")
    n = cells.n
    children: list[list[int]] = [[] for _ in range(n)]
    for i in range(n):
        if cells.mother[i] >= 0:
            children[cells.mother[i]].append(i)
    size = np.ones(n, dtype=np.int64)
    target = branch_cells * rng.uniform(1.0 - spread, 1.0 + spread, n)
    # daughters always have larger indices than their mothers: reverse index order is a post-order
    for i in range(n - 1, -1, -1):
        for ch in children[i]:
            if not cells.broken[ch]:
                size[i] += size[ch]
        if cells.mother[i] >= 0 and size[i] >= target[i]:
            cells.broken[i] = True
