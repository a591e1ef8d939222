"""The ``trees:`` config section as typed parameters (``workflow/schemas/trees.schema.yaml``)."""

from __future__ import annotations

from dataclasses import dataclass, field

from tangle.config import parameters_from
from tangle.trees.entanglement import DragParams
from tangle.trees.growth import RULES, GrowthParams
from tangle.trees.push import PushParams


@dataclass(frozen=True)
class PhaseSetup:
    """Phase-map grid (Lambda, theta in degrees, B), instances per cell, traced geometries."""

    lambdas: tuple = (2, 3, 4, 5, 6)
    thetas_deg: tuple = (15, 30, 45, 60, 75, 90, 120, 150, 180)
    branchings: tuple = (3, 4, 5, 6)
    first_branchings: int = 4
    n_instances: int = 100
    chosen: tuple = ((2, 15), (3, 45), (4, 90), (5, 120), (6, 60))
    drag: DragParams = field(default_factory=DragParams)

    def __post_init__(self):
        for name in ("lambdas", "thetas_deg", "branchings"):
            if len(getattr(self, name)) == 0:
                raise ValueError(f"phase.{name} must not be empty")
        if self.n_instances < 1:
            raise ValueError(f"phase.n_instances={self.n_instances}; must be >= 1")


@dataclass(frozen=True)
class AccuracySetup:
    """Accuracy study of the entanglement test: instances, B, exact-reference line spacing."""

    n_instances: int = 2
    n_branchings: int = 6
    reference_line_units: float = 0.2


@dataclass(frozen=True)
class TreesSetup:
    """Everything the tree rules need, built from the validated ``trees:`` config section."""

    growth: GrowthParams = field(default_factory=GrowthParams)
    seed_distance_units: float = 50.0
    n_grown: int = 134
    n_agitated: int = 188
    n_trajectories: int = 300
    kicks_per_cycle: tuple = (25, 100)
    cycles: int = 25
    rules: tuple = ("deflect90", "die", "deflect45")
    block_size: int = 25
    phase: PhaseSetup = field(default_factory=PhaseSetup)
    push: PushParams = field(default_factory=PushParams)
    accuracy: AccuracySetup = field(default_factory=AccuracySetup)

    def __post_init__(self):
        if self.n_agitated > self.n_trajectories:
            raise ValueError(f"n_agitated={self.n_agitated} must be <= n_trajectories="
                             f"{self.n_trajectories} (Figure 3's pairs are Figure S4's first)")
        unknown = set(self.rules) - set(RULES)
        if unknown:
            raise ValueError(f"rules {sorted(unknown)} unknown; allowed: {sorted(RULES)}")
        if "deflect90" not in self.rules:
            raise ValueError("rules must include deflect90 (Figure 3's rule)")

    @classmethod
    def from_config(cls, section: dict) -> TreesSetup:
        s = dict(section)
        growth = parameters_from(GrowthParams, s.pop("growth", {}), section="trees.growth")
        ph = dict(s.pop("phase", {}))
        drag = parameters_from(DragParams, ph.pop("drag", {}), section="trees.phase.drag")
        phase = parameters_from(PhaseSetup, ph, section="trees.phase", drag=drag)
        push = parameters_from(PushParams, s.pop("push", {}), section="trees.push")
        acc = parameters_from(AccuracySetup, s.pop("accuracy", {}), section="trees.accuracy")
        return parameters_from(cls, s, section="trees", growth=growth, phase=phase, push=push,
                               accuracy=acc)
