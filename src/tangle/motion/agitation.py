"""Agitation Monte Carlo: random translations and rotations about the centre of mass of the moving
body, rejected when they collide (if the scene declares ``collide_reject``: the yes/no test,
which calls gaps below the scene's ``collision_gap`` collisions) or when they grow the overlap
volume by more than ``rejection_volume`` (if it declares ``collide_reject_volume``), over
replicates.

Each move: rotation by ``rotation_deg`` about an axis drawn as in the Methods (uniform cube,
normalised) through the current centre of mass, then a translation of ``translation_length``
(bodies' length unit) in a direction drawn the same way. Rejected moves leave the body where it was
(the step still counts as a time step). Replicate r draws from
``tangle.rng.generator(seed, scene.name, "agitation", translation_length, rotation_deg, r)``.
MSD and D_eff follow :mod:`tangle.motion.msd`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np

from tangle.geometry.pose import random_axes, random_translations
from tangle.geometry.queries import check_estimator
from tangle.motion import kernels_motion as _km
from tangle.motion.msd import fit_slope, msd_all_lags
from tangle.motion.scene import Scene
from tangle.progress import track
from tangle.rng import generator


@dataclass(frozen=True)
class AgitationParams:
    """Moves per replicate, move sizes (length unit, degrees), replicates and the D_eff fit;
    ``rejection_volume`` (length unit^3) is the overlap growth that ``collide_reject_volume``
    tolerates before it rejects a move, measured with the overlap ``estimator``."""

    n_steps: int = 3000
    translation_length: float = 0.4
    rotation_deg: float = 2.0
    n_replicates: int = 100
    fit_fraction: float = 0.1
    escape_distance: float = 12.8
    rejection_volume: float = 0.0
    estimator: str = "sharpened"

    def __post_init__(self) -> None:
        for name in ("n_steps", "n_replicates"):
            v = getattr(self, name)
            if int(v) != v or v < (0 if name == "n_steps" else 1):
                raise ValueError(f"{name} must be an integer >= {0 if name == 'n_steps' else 1}, "
                                 f"got {v!r}")
        if not (np.isfinite(self.translation_length) and self.translation_length >= 0):
            raise ValueError(f"translation_length must be >= 0, got {self.translation_length!r}")
        if not (np.isfinite(self.rotation_deg) and 0 <= self.rotation_deg <= 180):
            raise ValueError(f"rotation_deg must be in [0, 180], got {self.rotation_deg!r}")
        if not 0 < self.fit_fraction <= 1:
            raise ValueError(f"fit_fraction must be in (0, 1], got {self.fit_fraction!r}")
        if not (np.isfinite(self.escape_distance) and self.escape_distance > 0):
            raise ValueError(f"escape_distance must be > 0, got {self.escape_distance!r}")
        if not (np.isfinite(self.rejection_volume) and self.rejection_volume >= 0):
            raise ValueError(f"rejection_volume must be >= 0, got {self.rejection_volume!r}")
        check_estimator(self.estimator)

    @property
    def tau_fit(self) -> int:
        """Largest lag of the D_eff fit: max(1, round(fit_fraction * n_steps))."""
        return max(1, int(round(self.fit_fraction * self.n_steps)))


@dataclass(frozen=True, eq=False)  # holds arrays: identity comparison
class AgitationResult:
    """Trajectories (n_rep, n_steps + 1, 3), accepted moves per replicate, MSD over lags
    0..n_steps (mean and standard error over replicates), per-replicate D slopes, D_eff and its
    standard error (length unit^2 per step; NaN when there are no lags), the fraction of replicates
    whose centre of mass got at least ``escape_distance`` from its start, and the replicates that
    never had an accepted move."""

    trajectories: np.ndarray
    accepted: np.ndarray
    msd: np.ndarray
    msd_sem: np.ndarray
    slopes: np.ndarray
    d_eff: float
    d_eff_sem: float
    fraction_escaped: float
    never_moved: np.ndarray


def draw_moves(seed: int, scene: Scene, params: AgitationParams, replicate: int):
    """The (translations, axes) of one replicate, each (n_steps, 3)."""
    rng = generator(seed, scene.name, "agitation", float(params.translation_length),
                    float(params.rotation_deg), int(replicate))
    length = params.translation_length if "translate" in scene.effects else 0.0
    t = random_translations(rng, params.n_steps, length)
    a = random_axes(rng, params.n_steps)
    return t, a


def agitate(scene: Scene, params: AgitationParams, seed: int,
            replicates: range | None = None, progress: str | None = None) -> AgitationResult:
    """Run the agitation replicates of ``scene``.

    Parameters
    ----------
    scene : Scene
        Declares ``translate`` and/or ``rotate``, and optionally ``collide_reject`` or
        ``collide_reject_volume``.
    params : AgitationParams
    seed : int
        Global seed; replicate r draws from ``tangle.rng.generator(seed, scene.name, ...)``.
    replicates : range, optional
        Which replicates to run (default all ``params.n_replicates``); results do not depend on
        the split.
    progress : str, optional
        Report progress (:func:`tangle.progress.track`) under this name, in chunks of replicates
        (the results are the same).

    Returns
    -------
    AgitationResult
        Trajectories of the centre of mass (n_rep, n_steps + 1, 3) in the bodies' length unit,
        MSD, D_eff (length unit^2 per step) and the other summaries.
    """
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")
    if not isinstance(params, AgitationParams):
        raise TypeError(f"params must be AgitationParams, got {type(params).__name__}")
    if int(seed) != seed:
        raise ValueError(f"seed must be an integer, got {seed!r}")
    if not scene.effects & {"translate", "rotate"}:
        raise ValueError(f"scene {scene.name!r} declares neither translate nor rotate")
    if "collide_anneal" in scene.effects:
        raise ValueError("agitation uses hard rejection (collide_reject); collide_anneal belongs "
                         "to push_and_jiggle")
    reps = range(params.n_replicates) if replicates is None else replicates
    if progress is None:
        trajs, accepted = _run_replicates(scene, params, seed, reps)
    else:  # in chunks of replicates, each chunk threaded, logged as it finishes
        size = max(2 * numba.get_num_threads(), -(-len(reps) // 10))
        chunks = [reps[i:i + size] for i in range(0, len(reps), size)]
        parts = [_run_replicates(scene, params, seed, c) for c in track(chunks, desc=progress)]
        trajs, accepted = (np.concatenate([p[k] for p in parts]) for k in (0, 1))
    return summarise(trajs, accepted, params)


def _run_replicates(scene: Scene, params: AgitationParams, seed: int, reps: range):
    """Trajectories and accepted-move counts of the replicates ``reps`` (threaded kernels)."""
    draws = [draw_moves(seed, scene, params, r) for r in reps]
    tr = np.ascontiguousarray(np.array([d[0] for d in draws]).reshape(len(reps), -1, 3))
    ax = np.ascontiguousarray(np.array([d[1] for d in draws]).reshape(len(reps), -1, 3))
    body = scene.moving_body
    angle = np.deg2rad(params.rotation_deg) if "rotate" in scene.effects else 0.0
    q0, t0 = np.array(body.pose.quaternion), np.array(body.pose.translation)
    com = np.ascontiguousarray(body.centre_of_mass)
    if "collide_reject_volume" in scene.effects:
        return _km.agitate_many_volume(q0, t0, com, tr, ax, float(angle), float(params.rejection_volume),
                                       scene.overlap_arguments(params.estimator))
    return _km.agitate_many(q0, t0, com, tr, ax, float(angle), scene.collision_arguments())


def summarise(trajs: np.ndarray, accepted: np.ndarray, params: AgitationParams):
    """MSD, D_eff, escape fraction and never-moved flags from trajectories."""
    msds = np.array([msd_all_lags(x) for x in trajs])
    n_rep = len(trajs)
    sem = msds.std(axis=0, ddof=1) / np.sqrt(n_rep) if n_rep > 1 else np.full(msds.shape[1], np.nan)
    if params.n_steps >= 1:
        slopes = np.array([fit_slope(m, params.tau_fit) for m in msds])
        d_eff = float(slopes.mean())
        d_sem = float(slopes.std(ddof=1) / np.sqrt(n_rep)) if n_rep > 1 else float("nan")
    else:
        slopes = np.full(n_rep, np.nan)
        d_eff = d_sem = float("nan")
    travel = np.linalg.norm(trajs - trajs[:, :1, :], axis=2).max(axis=1)
    return AgitationResult(trajs, accepted, msds.mean(axis=0), sem, slopes, d_eff, d_sem,
                           float(np.mean(travel >= params.escape_distance)), accepted == 0)
