"""The workflow's confinement area (Figure 2b-e, Figure S1): drag and agitation of segmented branches.

A *target* branch is moved relative to its neighbours (bodies built from the SEM chain's branch
meshes, lengths in um). Drag: the target is translated along evenly spread directions and the
first-contact distance recorded (Fig 2c). Agitation: hard-rejection Monte Carlo of the target with
0, 1, 2 and all interacting neighbours; MSD, D_eff / D0 and the fraction of replicates that moved
at least one cell length (Fig 2d, 2e; Fig S1 for a second target). A move is rejected when it
would grow the overlap volume beyond its starting value by more than ``rejection_volume_um3``:
segmented branches touch where bonds broke, and the engine's yes/no test (which calls gaps below
half a voxel collisions) would reject every move of a touching branch. Distances are reported in
cell lengths (``cell_length_um``, 12.8 um from the paper's D0 = (0.4 um / 12.8 um)^2).

Steps (rule ``confinement_<step>``): ``select`` (which branches Figure 2b-e shows: the key that
chooses them lives here, with the consumer), ``drag``, ``agitation``, ``paper_rows``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from tangle.config import AreaConfig, Step
from tangle.geometry.bodies import Body
from tangle.geometry.hull import penetration_depth
from tangle.motion import AgitationParams, DragParams, Scene, agitate, drag
from tangle.paper import Reproduced, input_kind, judge
from tangle.progress import track

_BODIES = ("body_spacing_um",)
_AGITATION = ("cell_length_um", "agitation_steps", "agitation_replicates", "translation_um",
              "rotation_deg", "fit_fraction", "rejection_volume_um3")


@dataclass(frozen=True)
class ConfinementConfig(AreaConfig):
    """Every ``confinement.*`` key; lengths in um unless named in cell lengths."""

    SECTION = "confinement"
    STEPS = {
        "select": Step(("figure_branch_cells",)),
        "drag": Step(_BODIES + ("cell_length_um", "drag_directions", "drag_step_cell_lengths",
                                "drag_max_cell_lengths", "contact_threshold_um3")),
        "agitation": Step(_BODIES + _AGITATION + ("caged_replicates",), seeded=True),
        "paper_rows": Step(("cell_length_um", "translation_um")),
    }

    cell_length_um: float = 12.8
    body_spacing_um: float = 0.4
    drag_directions: int = 1000
    drag_step_cell_lengths: float = 0.03
    drag_max_cell_lengths: float = 1.3
    contact_threshold_um3: float = 1.0
    agitation_steps: int = 3000
    agitation_replicates: int = 100
    translation_um: float = 0.4
    rotation_deg: float = 2.0
    fit_fraction: float = 0.1
    caged_replicates: int = 50
    rejection_volume_um3: float = 0.01
    figure_branch_cells: float = 20.0

    def __post_init__(self):
        positive = ("cell_length_um", "body_spacing_um", "drag_step_cell_lengths",
                    "drag_max_cell_lengths", "translation_um")
        for name in positive:
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be > 0, got {getattr(self, name)!r}")
        for name in ("drag_directions", "agitation_steps", "agitation_replicates", "caged_replicates"):
            if int(getattr(self, name)) != getattr(self, name) or getattr(self, name) < 1:
                raise ValueError(f"{name} must be a positive integer, got {getattr(self, name)!r}")
        if self.rejection_volume_um3 < 0:
            raise ValueError(f"rejection_volume_um3 must be >= 0, got {self.rejection_volume_um3}")
        if self.contact_threshold_um3 < 0:
            raise ValueError(f"contact_threshold_um3 must be >= 0, got {self.contact_threshold_um3}")
        if not 0 <= self.rotation_deg <= 180:
            raise ValueError(f"rotation_deg must be in [0, 180], got {self.rotation_deg}")
        if not 1 <= self.figure_branch_cells <= 1e4:
            raise ValueError(f"figure_branch_cells={self.figure_branch_cells} must be in [1, 10000] cells")

    @property
    def free_diffusion(self) -> float:
        """D0 in cell lengths^2 per step: the squared translation step."""
        return (self.translation_um / self.cell_length_um) ** 2

    def drag_parameters(self) -> DragParams:
        return DragParams(
            n_directions=self.drag_directions,
            step=self.drag_step_cell_lengths * self.cell_length_um,
            max_distance=self.drag_max_cell_lengths * self.cell_length_um,
            threshold_volume=self.contact_threshold_um3,
        )

    def agitation_parameters(self, replicates: int | None = None) -> AgitationParams:
        return AgitationParams(
            n_steps=self.agitation_steps,
            translation_length=self.translation_um,
            rotation_deg=self.rotation_deg,
            n_replicates=self.agitation_replicates if replicates is None else replicates,
            fit_fraction=self.fit_fraction,
            escape_distance=self.cell_length_um,
            rejection_volume=self.rejection_volume_um3,
        )


def load_bodies(meshes: Path, spacing_um: float) -> dict[int, Body]:
    """Engine bodies of every branch mesh ``branch_<id>.ply`` in ``meshes``, keyed by branch id."""
    files = sorted(Path(meshes).glob("branch_*.ply"))
    if not files:
        raise FileNotFoundError(f"no branch meshes (branch_*.ply) in {meshes}")
    return {int(f.stem.split("_")[1]): Body.from_mesh(f, spacing_um) for f in files}


def neighbours_by_depth(bodies: dict[int, Body], target: int) -> list[int]:
    """Branches whose hulls the target penetrates or that penetrate its hull, deepest first."""
    t = bodies[target]
    t_points, t_hull = t.solid_points(), t.hull()
    depth = {}
    for b, body in bodies.items():
        if b == target:
            continue
        d = max(penetration_depth(t_points, body.hull()), penetration_depth(body.solid_points(), t_hull))
        if d > 0:
            depth[b] = d
    return sorted(depth, key=lambda b: -depth[b])


@dataclass(frozen=True)
class Selection:
    """A target branch and the neighbour sets of its scenes (scene name -> branch ids)."""

    target: int
    scenes: dict

    @property
    def labels(self) -> dict:
        return {name: len(ids) for name, ids in self.scenes.items()}


def select_scenes(bodies: dict[int, Body], target: int, ordered: list[int], all_others: bool) -> Selection:
    """Scenes with 0, 1, 2 neighbours (the first of ``ordered``) and a last one: every other
    branch (``all_others``, Fig 2) or the first three neighbours (Fig S1)."""
    if len(ordered) < 2:
        raise ValueError(f"target branch {target} interacts with {len(ordered)} branches; "
                         "the confinement scenes need at least 2")
    last = [b for b in bodies if b != target] if all_others else ordered[:3]
    scenes = {"free": [], "one": ordered[:1], "two": ordered[:2], "all" if all_others else "three": last}
    return Selection(target, scenes)


def drag_table(bodies: dict[int, Body], target: int, partners: list[int], cfg: ConfinementConfig):
    """First-contact distance (cell lengths, NaN = no contact) per direction, and the overlap
    curve of the median-contact direction (distance in cell lengths, overlap in um^3)."""
    scene = Scene(f"drag-{target}-{'-'.join(map(str, partners))}",
                  (bodies[target], *[bodies[p] for p in partners]), {"drag"})
    result = drag(scene, cfg.drag_parameters())
    first = result.first_contact / cfg.cell_length_um
    contacts = pd.DataFrame({
        "direction": np.arange(len(first)), "dx": result.directions[:, 0],
        "dy": result.directions[:, 1], "dz": result.directions[:, 2], "first_contact_cell_lengths": first,
    })
    finite = np.flatnonzero(np.isfinite(first))
    example = (finite[np.argsort(first[finite])[len(finite) // 2]] if len(finite)
               else int(np.argmax(result.overlaps.max(axis=1))))
    curve = pd.DataFrame({
        "distance_cell_lengths": result.distances / cfg.cell_length_um,
        "overlap_um3": result.overlaps[example],
        "net_overlap_um3": result.overlaps[example] - result.overlaps[example, 0],
        "direction": example,
    })
    return contacts, curve


def agitation_tables(bodies: dict[int, Body], selection: Selection, cfg: ConfinementConfig,
                     seed: int, replicates: int | None = None):
    """MSD per lag per scene (cell lengths^2) and a summary per scene: D_eff (cell lengths^2 per
    step) with its standard error, D_eff / D0, escape fraction, accepted moves, never-moved count."""
    agit = cfg.agitation_parameters(replicates)
    msd_rows, summary = [], []
    for name, ids in track(selection.scenes.items(), desc=f"agitation scenes of branch {selection.target}"):
        effects = {"translate", "rotate"} | ({"collide_reject_volume"} if ids else set())
        scene = Scene(f"agitate-{selection.target}-{name}",
                      (bodies[selection.target], *[bodies[b] for b in ids]), effects)
        res = agitate(scene, agit, seed, progress=f"chunks of replicates of scene {name}")
        scale = cfg.cell_length_um ** 2
        lags = np.arange(len(res.msd))
        msd_rows.append(pd.DataFrame({"scene": name, "n_interactions": len(ids), "lag_steps": lags,
                                      "msd_cell_lengths2": res.msd / scale,
                                      "msd_sem_cell_lengths2": res.msd_sem / scale}))
        summary.append({
            "target": selection.target, "scene": name, "n_interactions": len(ids),
            "neighbours": " ".join(map(str, ids)),
            "d_eff_cell_lengths2_per_step": res.d_eff / scale,
            "d_eff_sem": res.d_eff_sem / scale,
            "d_eff_over_d0": res.d_eff / scale / cfg.free_diffusion,
            "fraction_moved_one_cell_length": res.fraction_escaped,
            "accepted_moves_mean": float(res.accepted.mean()),
            "replicates_never_moved": int(res.never_moved.sum()),
            "replicates": len(res.accepted), "steps": agit.n_steps,
        })
    return pd.concat(msd_rows, ignore_index=True), pd.DataFrame(summary)


def caged_table(bodies: dict[int, Body], cfg: ConfinementConfig, seed: int) -> pd.DataFrame:
    """The branch with the most interacting neighbours, agitated among all of them for
    ``caged_replicates`` replicates: accepted moves per replicate (the paper: 0 for a branch
    entangled with 16 others, 50 x 3000 steps)."""
    counts = {b: neighbours_by_depth(bodies, b) for b in bodies}
    target = max(counts, key=lambda b: (len(counts[b]), -b))
    selection = Selection(target, {"all_neighbours": counts[target]})
    _, summary = agitation_tables(bodies, selection, cfg, seed, cfg.caged_replicates)
    return summary


def figure2_selection(bodies: dict[int, Body], roles: pd.DataFrame) -> Selection:
    """Figure 2's scenes from the panel-b roles table (columns branch, role: target, partner,
    third): free, with the partner, with partner and third, and with every other branch."""
    by_role = dict(zip(roles["role"], roles["branch"], strict=True))
    missing = {"target", "partner", "third"} - set(by_role)
    if missing:
        raise ValueError(f"panel-b selection lacks roles {sorted(missing)}; the stack has too few "
                         "entangled branches for Figure 2c-e")
    return select_scenes(bodies, int(by_role["target"]),
                         [int(by_role["partner"]), int(by_role["third"])], all_others=True)


def second_target_selection(bodies: dict[int, Body], exclude: int) -> Selection:
    """Figure S1's scenes: the branch (other than ``exclude``) with most interacting neighbours,
    with 0, 1, 2 and 3 of them, deepest interpenetration first."""
    counts = {b: neighbours_by_depth(bodies, b) for b in bodies if b != exclude}
    if not counts:
        raise ValueError("the stack has no second branch for Figure S1")
    target = max(counts, key=lambda b: (len(counts[b]), -b))
    return select_scenes(bodies, target, counts[target], all_others=False)


def _drag_rows(contacts: pd.DataFrame, source: str, note: str) -> list[Reproduced]:
    rows = []
    for pieces, key_none, key_median in ((2, "fig2c_two_no_contact", "fig2c_two_median"),
                                         (3, "fig2c_three_no_contact", "fig2c_three_median")):
        first = contacts.loc[contacts["pieces"] == pieces, "first_contact_cell_lengths"].to_numpy()
        none = int(np.isnan(first).sum())
        rows.append(judge(key_none, round(none * 1000.0 / len(first), 1), input=source,
                          note=f"{none} of {len(first)} directions without contact (scaled to 1000); {note}"))
        hit = first[np.isfinite(first)]
        rows.append(judge(key_median, float(np.median(hit)) if len(hit) else float("nan"), input=source,
                          note=f"median over directions with contact; {note}"))
    return rows


def _diffusion_rows(summary: pd.DataFrame, cfg: ConfinementConfig, source: str,
                    note: str) -> list[Reproduced]:
    by_scene = summary.set_index("scene")
    free, one = by_scene.loc["free"], by_scene.loc["one"]
    rows = [judge("fig2e_D0", float(free["d_eff_cell_lengths2_per_step"]), float(free["d_eff_sem"]),
                  input=source, note=f"free diffusion must equal (translation/cell length)^2 = "
                                     f"{cfg.free_diffusion:.4g}; over {int(free['replicates'])} replicates"),
            judge("fig2e_D_one", float(one["d_eff_cell_lengths2_per_step"]), float(one["d_eff_sem"]),
                  input=source, note=note),
            judge("fig2e_D_one_ratio", float(one["d_eff_over_d0"]), input=source, note=note),
            judge("fig2e_caged", float(by_scene.loc[["two", "all"], "d_eff_over_d0"].max()), input=source,
                  note="largest D_eff/D0 of the two-neighbour and all-branch scenes")]
    if summary["fraction_moved_one_cell_length"].std() > 0 and summary["d_eff_over_d0"].std() > 0:
        r = float(np.corrcoef(summary["d_eff_over_d0"], summary["fraction_moved_one_cell_length"])[0, 1])
        rows.append(judge("fig2e_pearson", r, input=source, note=f"over the {len(summary)} scenes of Fig 2e"))
    return rows


def paper_rows(contacts: pd.DataFrame, summary: pd.DataFrame, summary_s1: pd.DataFrame,
               caged: pd.DataFrame, cfg: ConfinementConfig, synthetic: bool) -> list[Reproduced]:
    """tangle's values for the Figure 2c, 2e, S1 and most-confined-branch entries of the paper.

    Parameters
    ----------
    contacts, summary, summary_s1, caged : DataFrame
        The tables of steps ``drag`` (first contacts) and ``agitation`` (Fig 2e, Fig S1 and the
        most-confined branch).
    cfg : ConfinementConfig
    synthetic : bool
        Whether the branches come from the synthetic stack (else from the user's).
    """
    source = input_kind(synthetic)
    note = ("branch geometry from a synthetic stack: the numbers depend on the generated branches, "
            "so agreement is not expected") if synthetic else "your stack"
    rows = _drag_rows(contacts, source, note) + _diffusion_rows(summary, cfg, source, note)
    s1 = summary_s1.set_index("scene")
    rows.append(judge("figS1_flattening", float(s1.loc["two", "d_eff_over_d0"]), input=source,
                      note=f"target branch {int(summary_s1['target'].iloc[0])} with two neighbours"))
    c = caged.iloc[0]
    rows.append(judge("fig2_sixteen_neighbours", float(c["accepted_moves_mean"]), input=source,
                      note=f"branch {int(c['target'])} among its {int(c['n_interactions'])} neighbours, "
                           f"{int(c['replicates'])} x {int(c['steps'])} steps: mean accepted moves per "
                           "replicate"))
    return rows
