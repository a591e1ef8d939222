"""The workflow's images area (Figures 2a, 5, S5): its config object, steps, job split, tables,
accuracy rows and paper rows, built on the domain package :mod:`tangle.images`.

Inputs are synthetic with known truth by default (labelled "synthetic" in every row and figure),
or the user's own data where the config names it: TIFF / OME-TIFF two-colour fields per condition
(``colour.fields``), brightfield group fields per strain or tube (``groups.fields``) or a CSV of
measured group areas, radii or diameters (``groups.table``), calcofluor z-stacks per strain
(``scars.stacks``) and single-cell crops per strain (``cells.crops``).

Steps (rule ``images_<step>``, script ``workflow/scripts/images_<step>.py``;
:attr:`ImagesConfig.STEPS` lists the keys each reads):

- ``inputs`` (only when the config names user files): every user file read and checked before
  any measurement (a bad file stops the workflow with a message naming it); a table of what was
  read and the size CSV's rows lacking a group or a size;
- ``colour_condition`` (wildcard ``condition``), then ``colour``: Figure 5a, 5b;
- ``strain_groups`` (wildcard ``strain``), then ``sizes``: Figure 5c, 5d;
- ``tube_groups`` (wildcard ``tube``), then ``vortex``: Figure 2a;
- ``scars`` (wildcard ``strain``: bud scars and single-cell sizes), then ``angles``: Figure S5
  and the cell-size test;
- ``paper_rows``, ``accuracy``.

Every job works on one condition, strain or tube (``split_jobs: true``, the paper-scale default)
or on all of a study's (``split_jobs: false``, the wildcard value ``all``: fewer job start-ups at
toy sizes), and every random number comes from ``tangle.rng.generator(seed, scene, name, ...)``,
so the split into jobs changes no number.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import pandas as pd

from tangle import io
from tangle.accuracy import accuracy_table
from tangle.config import AreaConfig, Step
from tangle.images import accuracy as image_accuracy
from tangle.images import io as image_io
from tangle.images.angles import angle_distributions, angle_tests, cell_size_test, cell_table, scar_table
from tangle.images.budscars import ScarParams
from tangle.images.cells import CellCropParams, ScarStackParams
from tangle.images.colour import ColourParams
from tangle.images.counting import (
    CONDITIONS,
    colour_clusters,
    colour_counts,
    colour_tests,
    example_crops,
    threshold_sweep,
    truth_counts,
)
from tangle.images.fields import ColourFieldParams, ColourScenario, paper_scenarios
from tangle.images.groups import GroupFieldParams
from tangle.images.paper_rows import angle_rows, cell_rows, colour_rows, size_rows, vortex_rows
from tangle.images.presets import (
    BASE_SIZES_UM,
    SIZE_CONDITIONS,
    TUBES,
    size_design,
    size_specs,
    vortex_conditions,
    vortex_design,
)
from tangle.images.segment import SegmentParams
from tangle.images.sizes import group_table, size_comparisons, size_summary, vortex_comparison
from tangle.images.synthetic import cell_strain, colour_condition, group_condition, scar_strain
from tangle.paper import REPORTED_BY_KEY, Reproduced, input_kind, judge, not_reproduced, reported
from tangle.progress import track

STRAINS = tuple(SIZE_CONDITIONS)  # Figure 5c, 5d
SCAR_STRAINS = ("ace2", "ace2 rsr1")  # Figure S5 and the cell sizes
GROUPS = STRAINS + TUBES
SIZE_KINDS = ("area", "radius", "diameter")
GROUP_SEGMENT = SegmentParams(min_diameter_um=10.0, elevation="darkness", watershed_depth=0.1, absorb_um=4.0)


def slug(name: str) -> str:
    """The job (wildcard) name of a condition, strain or tube: '50 rpm' -> '50_rpm',
    'medium + strong' -> 'medium_strong'."""
    return re.sub(r"[^0-9A-Za-z]+", "_", name).strip("_")


ALL = "all"  # the one job of a study when ``split_jobs`` is false


def job_slugs(names, split: bool) -> list[str]:
    """The wildcard values of a study's jobs: one per name (``split``) or the one job ``"all"``."""
    return [slug(n) for n in names] if split else [ALL]


def job_names(value: str, names) -> tuple[str, ...]:
    """The names (conditions, strains or tubes) job ``value`` works on: all of ``names`` for
    ``"all"``, else the one whose :func:`slug` is ``value``."""
    if value == ALL:
        return tuple(names)
    for name in names:
        if slug(name) == value:
            return (name,)
    raise ValueError(f"{value!r} names none of {[slug(n) for n in names]} (nor {ALL!r})")


def job_tables(step, cfg, seed: int, names) -> dict[str, pd.DataFrame]:
    """The tables of one job: ``step(cfg, seed, name)`` for each of ``names``, joined table by
    table (each name's random numbers are its own, so the split into jobs changes no number)."""
    parts = [step(cfg, seed, name) for name in names]
    out = {}
    for key in parts[0]:
        filled = [p[key] for p in parts if len(p[key])]  # empty parts would turn numbers to objects
        out[key] = pd.concat(filled, ignore_index=True) if filled else parts[0][key]
    return out


def paper_t(key: str) -> tuple[float, int]:
    """(t, df) of a paper pooled two-sample t statistic: df = n - 2 from its entry's ``n``."""
    rep = reported(key)
    if rep.n is None or rep.n < 4:
        raise ValueError(f"paper entry {key!r} gives no sample size n >= 4 for its t statistic")
    return float(rep.value), int(rep.n) - 2


# ---- config ---------------------------------------------------------------------------------------
@dataclass(frozen=True)
class ImagesColourConfig:
    """Figure 5a, 5b: the two-colour fields (synthetic, or the user's per condition)."""

    fields: dict = field(default_factory=dict)
    channel_order: tuple[str, ...] = ("transmission", "green", "red")
    pixel_um: float = 0.0
    max_saturated: float = 0.01
    n_fraction: float = 1.0
    default_n: int = 300
    rare_n_e: float = 0.05
    synthetic_pixel_um: float = 1.0
    field_px: int = 1024
    coverage: float = 0.12
    segment: SegmentParams = field(default_factory=SegmentParams)
    classes: ColourParams = field(default_factory=ColourParams)
    sweep_thresholds: tuple[float, ...] = (0.02, 0.05, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5)
    examples: int = 3
    examples_condition: str = "50 rpm"

    def __post_init__(self):
        _check_fields("colour.fields", self.fields, CONDITIONS)
        missing = [c for c in ("transmission", "green", "red") if c not in self.channel_order]
        if missing or len(set(self.channel_order)) != len(self.channel_order):
            raise ValueError(
                f"channel_order={list(self.channel_order)} must name transmission, green and "
                "red once each (other channels are read and ignored)"
            )
        if self.examples_condition not in CONDITIONS:
            raise ValueError(
                f"examples_condition={self.examples_condition!r} is not one of {list(CONDITIONS)}"
            )
        if not self.sweep_thresholds:
            raise ValueError("sweep_thresholds must not be empty")
        _ = (self.imaging, self.scenarios)

    @property
    def synthetic(self) -> bool:
        return not self.fields

    @property
    def imaging(self) -> ColourFieldParams:
        return ColourFieldParams(
            pixel_um=self.synthetic_pixel_um, field_px=self.field_px, coverage=self.coverage
        )

    @property
    def scenarios(self) -> dict[str, ColourScenario]:
        """The synthetic conditions with the paper's truth, N scaled by ``n_fraction``."""
        out = {}
        for s in paper_scenarios(REPORTED_BY_KEY, self.default_n, self.rare_n_e):
            out[s.name] = replace(s, n_counted=max(10, int(round(self.n_fraction * s.n_counted))))
        return out


@dataclass(frozen=True)
class ImagesGroupsConfig:
    """Brightfield group fields (Figures 2a, 5c, 5d): synthetic, the user's fields per strain or
    tube, or the user's CSV of measured sizes."""

    fields: dict = field(default_factory=dict)
    channel_order: tuple[str, ...] = ("transmission",)
    pixel_um: float = 0.0
    max_saturated: float = 0.01
    table: str = ""
    group_column: str = "group"
    size_column: str = "area"
    size_kind: str = "area"
    units: str = "um"
    table_pixel_um: float = 0.0
    synthetic_pixel_um: float = 2.0
    field_px: int = 2048
    coverage: float = 0.3
    touching_share: float = 0.06
    overlap_share: float = 0.02
    segment: SegmentParams = field(default_factory=lambda: GROUP_SEGMENT)

    def __post_init__(self):
        _check_fields("groups.fields", self.fields, GROUPS)
        if self.fields and self.table:
            raise ValueError("set groups.fields (images) or groups.table (a CSV of sizes), not both")
        if "transmission" not in self.channel_order:
            raise ValueError(f"channel_order={list(self.channel_order)} must name the transmission channel")
        if self.size_kind not in SIZE_KINDS:
            raise ValueError(f"size_kind={self.size_kind!r} must be one of {SIZE_KINDS}")
        if self.units == "px" and not self.table_pixel_um > 0:
            raise ValueError("units 'px' need table_pixel_um > 0 (um per pixel)")
        if self.table and Path(self.table).suffix.lower() != ".csv":
            raise ValueError(f"table={self.table!r} must be a .csv file")
        if self.table and not Path(self.table).is_file():
            raise ValueError(f"table={self.table!r}: no such file (relative to the working directory)")
        _ = self.imaging

    @property
    def synthetic(self) -> bool:
        return not self.fields and not self.table

    @property
    def imaging(self) -> GroupFieldParams:
        return GroupFieldParams(
            pixel_um=self.synthetic_pixel_um,
            field_px=self.field_px,
            coverage=self.coverage,
            touching_share=self.touching_share,
            overlap_share=self.overlap_share,
        )


@dataclass(frozen=True)
class ImagesSizesConfig:
    """The synthetic Figure 5c, 5d designs (the paper's factors and t; the rest chosen here)."""

    n_fraction: float = 1.0
    ace2_mean_um: float = BASE_SIZES_UM["ace2"][0]
    ace2_sd_um: float = BASE_SIZES_UM["ace2"][1]
    rsr1_mean_um: float = BASE_SIZES_UM["ace2 rsr1"][0]
    rsr1_sd_um: float = BASE_SIZES_UM["ace2 rsr1"][1]

    def __post_init__(self):
        if not 0 < self.n_fraction <= 1:
            raise ValueError(f"n_fraction={self.n_fraction} must be in (0, 1]")
        for figure, (_, df) in self.t_values.items():
            if df < 4:
                raise ValueError(f"n_fraction={self.n_fraction} leaves {figure} with df = {df}; need >= 4")

    @property
    def t_values(self) -> dict:
        """(t, df) per figure: the paper's, or, for a fraction of its groups, df scaled and t
        scaled by sqrt of the group count so that the effect size is the paper's."""
        out = {}
        for figure in ("fig5c", "fig5d"):
            t, df = paper_t(f"{figure}_t")
            n = max(6, int(round(self.n_fraction * (df + 2))))
            out[figure] = (t * np.sqrt(n / (df + 2)), n - 2) if n < df + 2 else (t, df)
        return out

    @property
    def base_sizes_um(self) -> dict:
        return {
            "ace2": (self.ace2_mean_um, self.ace2_sd_um),
            "ace2 rsr1": (self.rsr1_mean_um, self.rsr1_sd_um),
        }


@dataclass(frozen=True)
class ImagesVortexConfig:
    """The synthetic Figure 2a tubes: groups before vortexing, bond breaking (choices, not the
    paper's numbers)."""

    n_groups: int = 300
    mean_um: float = 300.0
    sd_um: float = 120.0
    medium_break: float = 0.0005
    strong_break: float = 0.0002
    caged_min_cells: int = 10

    def __post_init__(self):
        if self.n_groups < 4 or not 0 < self.sd_um < self.mean_um:
            raise ValueError("need n_groups >= 4 and 0 < sd_um < mean_um")
        if not (0 <= self.medium_break <= 1 and 0 <= self.strong_break <= 1) or self.caged_min_cells < 1:
            raise ValueError("need break probabilities in [0, 1] and caged_min_cells >= 1")


@dataclass(frozen=True)
class ImagesScarsConfig:
    """Figure S5: calcofluor z-stacks of single cells (synthetic, or the user's per strain)."""

    stacks: dict = field(default_factory=dict)
    voxel_um: tuple[float, ...] = ()
    synthetic_voxel_um: tuple[float, float, float] = (0.25, 0.1, 0.1)
    measure: ScarParams = field(default_factory=ScarParams)

    def __post_init__(self):
        _check_fields("scars.stacks", self.stacks, SCAR_STRAINS)
        if len(self.voxel_um) not in (0, 1, 3):
            raise ValueError(f"voxel_um={list(self.voxel_um)} must have 0 (from the file), 1 or 3 entries")
        _ = self.imaging

    @property
    def synthetic(self) -> bool:
        return not self.stacks

    @property
    def imaging(self) -> ScarStackParams:
        return ScarStackParams(voxel_um=tuple(self.synthetic_voxel_um))


@dataclass(frozen=True)
class ImagesCellsConfig:
    """Single-cell widefield crops for the cell diameters (synthetic, or the user's per strain)."""

    crops: dict = field(default_factory=dict)
    pixel_um: float = 0.0
    synthetic_pixel_um: float = 0.16

    def __post_init__(self):
        _check_fields("cells.crops", self.crops, SCAR_STRAINS)
        _ = self.imaging

    @property
    def synthetic(self) -> bool:
        return not self.crops

    @property
    def imaging(self) -> CellCropParams:
        return CellCropParams(pixel_um=self.synthetic_pixel_um)


@dataclass(frozen=True)
class ImagesAccuracyConfig:
    """The accuracy-vs-cost study of the image knobs, on small synthetic inputs."""

    colour_pixel_um: tuple[float, ...] = (0.5, 1.0, 2.0)
    group_pixel_um: tuple[float, ...] = (1.0, 2.0, 4.0)
    footprints: tuple[float, ...] = (0.0, 0.15, 0.3, 0.5, 0.8)
    z_steps_um: tuple[float, ...] = (0.15, 0.25, 0.4)
    field_um: float = 512.0
    group_field_um: float = 2048.0
    n_groups: int = 60
    n_cells: int = 6

    def __post_init__(self):
        for name in ("colour_pixel_um", "group_pixel_um", "footprints", "z_steps_um"):
            values = getattr(self, name)
            if not values or len(set(values)) != len(values):
                raise ValueError(f"{name}={list(values)} must be non-empty and without repeats")
        if self.n_groups < 4 or self.n_cells < 1:
            raise ValueError("need n_groups >= 4 and n_cells >= 1")


def _check_fields(key: str, spec: dict, allowed) -> None:
    """A user-data mapping: known names, each a non-empty path, glob or list of them that finds at
    least one TIFF file (relative to the working directory)."""
    unknown = sorted(set(spec) - set(allowed))
    if unknown:
        raise ValueError(f"{key}: unknown name(s) {unknown}; allowed: {list(allowed)}")
    for name, patterns in spec.items():
        items = [patterns] if isinstance(patterns, str) else list(patterns)
        if not items or not all(isinstance(p, str) and p for p in items):
            raise ValueError(f"{key}.{name}: give a folder, a glob or a list of them, got {patterns!r}")
        try:
            image_io.field_paths({name: items})
        except ValueError as err:
            raise ValueError(f"{key}.{name}: {err}") from None


_COLOUR_FIELDS = ("colour.fields", "colour.channel_order", "colour.pixel_um", "colour.max_saturated")
_COLOUR_SYNTHETIC = (
    "colour.n_fraction",
    "colour.default_n",
    "colour.rare_n_e",
    "colour.synthetic_pixel_um",
    "colour.field_px",
    "colour.coverage",
)
_GROUP_INPUT = (
    "groups.fields",
    "groups.channel_order",
    "groups.pixel_um",
    "groups.max_saturated",
    "groups.table",
    "groups.group_column",
    "groups.size_column",
    "groups.size_kind",
    "groups.units",
    "groups.table_pixel_um",
)
_GROUP_SYNTHETIC = (
    "groups.synthetic_pixel_um",
    "groups.field_px",
    "groups.coverage",
    "groups.touching_share",
    "groups.overlap_share",
)
_USER = (*_COLOUR_FIELDS, *_GROUP_INPUT, "scars.stacks", "scars.voxel_um", "cells.crops", "cells.pixel_um")


@dataclass(frozen=True)
class ImagesConfig(AreaConfig):
    """Every key of the ``images`` config section (units and meaning in config/README.md)."""

    SECTION = "images"
    STEPS = {
        "inputs": Step(_USER),
        "colour_condition": Step(
            (*_COLOUR_FIELDS, *_COLOUR_SYNTHETIC, "colour.segment", "colour.classes", "colour.examples"),
            seeded=True,
        ),
        "colour": Step(
            ("colour.fields", "colour.classes", "colour.sweep_thresholds", "colour.examples_condition")
        ),
        "strain_groups": Step((*_GROUP_INPUT, *_GROUP_SYNTHETIC, "groups.segment", "sizes"), seeded=True),
        "sizes": Step(("groups.fields", "groups.table", "sizes")),
        "tube_groups": Step((*_GROUP_INPUT, *_GROUP_SYNTHETIC, "groups.segment", "vortex"), seeded=True),
        "vortex": Step(("groups.fields", "groups.table", "groups.segment.min_diameter_um")),
        "scars": Step(("scars", "cells"), seeded=True),
        "angles": Step(("scars.stacks", "cells.crops")),
        "paper_rows": Step(("colour.fields", "groups.fields", "groups.table", "scars.stacks", "cells.crops")),
        "accuracy": Step(
            (
                "colour.segment",
                "colour.classes",
                "colour.synthetic_pixel_um",
                "colour.sweep_thresholds",
                "groups.segment",
                "groups.synthetic_pixel_um",
                "scars.synthetic_voxel_um",
                "scars.measure",
                "accuracy",
            ),
            seeded=True,
        ),
    }

    colour: ImagesColourConfig = field(default_factory=ImagesColourConfig)
    groups: ImagesGroupsConfig = field(default_factory=ImagesGroupsConfig)
    sizes: ImagesSizesConfig = field(default_factory=ImagesSizesConfig)
    vortex: ImagesVortexConfig = field(default_factory=ImagesVortexConfig)
    scars: ImagesScarsConfig = field(default_factory=ImagesScarsConfig)
    cells: ImagesCellsConfig = field(default_factory=ImagesCellsConfig)
    accuracy: ImagesAccuracyConfig = field(default_factory=ImagesAccuracyConfig)
    split_jobs: bool = True

    def __post_init__(self):
        acc, c, g = self.accuracy, self.colour, self.groups
        if c.synthetic_pixel_um not in acc.colour_pixel_um:
            raise ValueError(
                f"accuracy.colour_pixel_um={list(acc.colour_pixel_um)} must include "
                f"colour.synthetic_pixel_um={c.synthetic_pixel_um} (the default, marked)"
            )
        if g.synthetic_pixel_um not in acc.group_pixel_um:
            raise ValueError(
                f"accuracy.group_pixel_um={list(acc.group_pixel_um)} must include "
                f"groups.synthetic_pixel_um={g.synthetic_pixel_um} (the default, marked)"
            )
        if self.scars.synthetic_voxel_um[0] not in acc.z_steps_um:
            raise ValueError(
                f"accuracy.z_steps_um={list(acc.z_steps_um)} must include the z step "
                f"scars.synthetic_voxel_um[0]={self.scars.synthetic_voxel_um[0]}"
            )


def user_files(section: dict) -> list[str]:
    """Every user file the ``images`` section (validated) names, for the ``inputs`` rule's input:
    the files its patterns find and the size CSV."""
    paths = []
    for sub, key in (("colour", "fields"), ("groups", "fields"), ("scars", "stacks"), ("cells", "crops")):
        spec = section[sub][key]
        if spec:
            paths += [str(p) for files in image_io.field_paths(spec).values() for p in files]
    if section["groups"]["table"]:
        paths.append(section["groups"]["table"])
    return sorted(set(paths))


# ---- step inputs: every user file read and checked ------------------------------------------------
def _field_rows(kind: str, spec: dict, read) -> tuple[list[dict], list[str]]:
    """(rows, problems) of reading every file of ``spec`` (name -> patterns) with ``read``."""
    rows, problems = [], []
    try:
        paths = image_io.field_paths(spec)
    except ValueError as err:
        return [], [str(err)]
    for name, files in paths.items():
        for path in files:
            try:
                rows.append({"kind": kind, "name": name, "path": str(path), **read(path)})
            except (ValueError, OSError) as err:
                problems.append(str(err))
    return rows, problems


def _read_colour(cfg: ImagesConfig):
    c = cfg.colour

    def read(path):
        f = image_io.read_field(
            path, c.channel_order, c.pixel_um or None, ("transmission", "green", "red"), c.max_saturated
        )
        return {
            "rows": f.channels["transmission"].shape[0],
            "cols": f.channels["transmission"].shape[1],
            "pixel_um": f.pixel_um,
        }

    return read


def _read_groups(cfg: ImagesConfig):
    g = cfg.groups

    def read(path):
        f = image_io.read_field(path, g.channel_order, g.pixel_um or None, ("transmission",), g.max_saturated)
        return {
            "rows": f.channels["transmission"].shape[0],
            "cols": f.channels["transmission"].shape[1],
            "pixel_um": f.pixel_um,
        }

    return read


def _read_stack(cfg: ImagesConfig):
    def read(path):
        stack = image_io.read_scar_stack(path, cfg.scars.voxel_um or None)
        data = np.asarray(stack.read(), dtype=np.float32)
        if not np.all(np.isfinite(data)) or float(np.ptp(data)) == 0:
            raise ValueError(f"{path}: the stack is blank (constant) or holds NaN")
        return {
            "rows": data.shape[1],
            "cols": data.shape[2],
            "planes": data.shape[0],
            "pixel_um": float(stack.voxel_um[2]),
        }

    return read


def _read_crop(cfg: ImagesConfig):
    def read(path):
        f = image_io.read_field(path, ("transmission",), cfg.cells.pixel_um or None)
        return {
            "rows": f.channels["transmission"].shape[0],
            "cols": f.channels["transmission"].shape[1],
            "pixel_um": f.pixel_um,
        }

    return read


def size_table(cfg: ImagesConfig) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The user's CSV of group sizes (``groups.table``): (sizes, rows lacking a group or a size)."""
    g = cfg.groups
    return image_io.read_size_table(
        g.table, g.group_column, g.size_column, g.size_kind, g.units, g.table_pixel_um or None, GROUPS
    )


def input_tables(cfg: ImagesConfig) -> dict[str, pd.DataFrame]:
    """Step ``inputs``: ``inputs``, one row per user file read (``kind``, ``name``, ``path``,
    ``rows``, ``cols``, ``planes``, ``pixel_um``; for the size CSV the rows read and the number
    ``missing``), or one row per study saying it is synthetic; ``missing``, the CSV's rows lacking
    a group or a size (``row``, ``condition``, ``problem``). Raises ValueError listing every bad
    file before anything is measured."""
    rows, problems, missing = [], [], pd.DataFrame(columns=["row", "condition", "problem"])
    for kind, spec, read in (
        ("colour field", cfg.colour.fields, _read_colour(cfg)),
        ("group field", cfg.groups.fields, _read_groups(cfg)),
        ("scar stack", cfg.scars.stacks, _read_stack(cfg)),
        ("cell crop", cfg.cells.crops, _read_crop(cfg)),
    ):
        if spec:
            found, bad = _field_rows(kind, spec, read)
            rows, problems = rows + found, problems + bad
        else:
            rows.append({"kind": kind, "name": "synthetic", "path": ""})
    if cfg.groups.table:
        try:
            sizes, missing = size_table(cfg)
        except (ValueError, OSError) as err:
            problems.append(str(err))
        else:
            rows.append(
                {
                    "kind": "group sizes table",
                    "name": ", ".join(sorted(set(sizes["condition"]))),
                    "path": cfg.groups.table,
                    "rows": len(sizes),
                    "missing": len(missing),
                }
            )
    if problems:
        raise ValueError(f"{len(problems)} bad input file(s):\n  " + "\n  ".join(problems))
    columns = ["kind", "name", "path", "rows", "cols", "planes", "pixel_um", "missing"]
    return {"inputs": pd.DataFrame(rows).reindex(columns=columns), "missing": missing}


# ---- step colour_condition and its join colour ----------------------------------------------------
CLUSTER_COLUMNS = [
    "condition",
    "field",
    "label",
    "area_um2",
    "diameter_um",
    "y_um",
    "x_um",
    "pixels",
    "green_fraction",
    "red_fraction",
    "colour_overlap",
    "green_threshold",
    "red_threshold",
    "class",
]
TRUTH_COLUMNS = [
    "object",
    "kind",
    "class",
    "scenario",
    "field",
    "area_um2",
    "diameter_um",
    "touches_border",
    "y_um",
    "x_um",
]


def colour_condition_tables(cfg: ImagesConfig, seed: int, condition: str) -> dict[str, pd.DataFrame]:
    """Step ``colour_condition``: the measured clusters of one Figure 5b condition, the truth
    (empty for the user's fields) and Figure 5a candidate crops (clusters classed "both")."""
    c = cfg.colour
    if c.synthetic:
        clusters, truth, fields = colour_condition(
            c.scenarios[condition], seed, c.imaging, c.segment, c.classes
        )
        images = {f.index: (f.green, f.red, f.pixel_um) for f in fields}
        crops = example_crops(images, clusters, c.examples).assign(condition=condition)
        return {"clusters": clusters, "truth": truth, "examples": crops}
    empty = pd.DataFrame(columns=TRUTH_COLUMNS)
    if condition not in c.fields:
        return {
            "clusters": pd.DataFrame(columns=CLUSTER_COLUMNS),
            "truth": empty,
            "examples": example_crops({}, pd.DataFrame(columns=CLUSTER_COLUMNS), c.examples).assign(
                condition=condition
            ),
        }
    tables, crops = [], []
    for path in track(image_io.field_paths({condition: c.fields[condition]})[condition], desc="fields"):
        f = image_io.read_field(
            path, c.channel_order, c.pixel_um or None, ("transmission", "green", "red"), c.max_saturated
        )
        ch = f.channels
        table = colour_clusters(
            ch["transmission"],
            ch["green"],
            ch["red"],
            f.pixel_um,
            c.segment,
            c.classes,
            condition,
            Path(path).name,
        )
        tables.append(table)
        found = sum(len(x["example"].unique()) for x in crops)
        if found < c.examples:
            crop = example_crops(
                {Path(path).name: (ch["green"], ch["red"], f.pixel_um)}, table, c.examples - found
            )
            crops.append(crop.assign(example=crop["example"] + found))
    return {
        "clusters": pd.concat(tables, ignore_index=True),
        "truth": empty,
        "examples": pd.concat(crops, ignore_index=True).assign(condition=condition),
    }


def _read_job_tables(paths, jobs, names, column: str) -> pd.DataFrame:
    """The tables of a study's jobs (wildcard values ``jobs``, one path each), read whole, checked
    to hold only their own names in ``column``, joined in ``names`` order."""
    out = []
    for path, job in zip(paths, jobs, strict=True):
        table = io.read_csv(path)
        mine = job_names(job, names)
        other = sorted(set(table[column].astype(str)) - set(mine)) if len(table) else []
        if other:
            raise io.CorruptTableError(f"table {path} holds {column} {other}, expected only {list(mine)}")
        out.append(table)
    table = pd.concat(out, ignore_index=True)
    if len(table):
        order = {n: k for k, n in enumerate(names)}
        table = table.sort_values(column, key=lambda c: c.map(order), kind="stable", ignore_index=True)
    return table


def read_colour_jobs(jobs, clusters, truths, examples) -> tuple[pd.DataFrame, pd.DataFrame, pd.DataFrame]:
    """The ``colour_condition`` tables of jobs ``jobs`` at the given paths, read whole:
    (clusters, truth, examples), in :data:`CONDITIONS` order."""
    return (
        _read_job_tables(clusters, jobs, CONDITIONS, "condition"),
        _read_job_tables(truths, jobs, CONDITIONS, "scenario"),
        _read_job_tables(examples, jobs, CONDITIONS, "condition"),
    )


def colour_panels(
    cfg: ImagesConfig, clusters: pd.DataFrame, truth: pd.DataFrame, crops: pd.DataFrame
) -> dict:
    """Step ``colour``: Figure 5a crops, the Figure 5b counts (with binomial intervals), tests, the
    threshold sweep (with the truth on synthetic input) and the truth's counts."""
    c = cfg.colour.classes
    present = [n for n in CONDITIONS if n in set(clusters["condition"])]
    if not present:
        raise ValueError("no clusters in any condition: nothing to count")
    clusters = clusters[clusters["condition"].isin(present)]
    counts = colour_counts(clusters)
    synthetic = len(truth) > 0
    return {
        "examples": crops[crops["condition"] == cfg.colour.examples_condition].drop(columns="condition"),
        "counts": counts,
        "tests": colour_tests(counts),
        "sweep": threshold_sweep(
            clusters,
            truth if synthetic else None,
            cfg.colour.sweep_thresholds,
            c.fraction_threshold,
            c.min_colour_overlap,
        ),
        "truth_counts": truth_counts(truth) if synthetic else pd.DataFrame(columns=counts.columns),
    }


# ---- steps strain_groups, tube_groups and their joins sizes, vortex --------------------------------
GROUP_COLUMNS = ["condition", "field", "label", "area_um2", "diameter_um"]


def _user_groups(cfg: ImagesConfig, name: str) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The groups of ``name`` from the user's fields or CSV: (groups, missing rows of the CSV)."""
    g = cfg.groups
    missing = pd.DataFrame(columns=["row", "condition", "problem"])
    if g.table:
        sizes, missing = size_table(cfg)
        mine = sizes[sizes["condition"] == name]
        groups = pd.DataFrame(
            {
                "condition": name,
                "field": Path(g.table).name,
                "label": mine["row"],
                "area_um2": mine["area_um2"],
                "diameter_um": mine["diameter_um"],
            }
        )
        return groups.reset_index(drop=True), missing[missing["condition"] == name].reset_index(drop=True)
    if name not in g.fields:
        return pd.DataFrame(columns=GROUP_COLUMNS), missing
    tables = []
    for path in track(image_io.field_paths({name: g.fields[name]})[name], desc="fields"):
        f = image_io.read_field(path, g.channel_order, g.pixel_um or None, ("transmission",), g.max_saturated)
        tables.append(group_table(f.channels["transmission"], f.pixel_um, g.segment, name, Path(path).name))
    return pd.concat(tables, ignore_index=True), missing


def strain_tables(cfg: ImagesConfig, seed: int, strain: str) -> dict[str, pd.DataFrame]:
    """Step ``strain_groups``: the measured groups of one Figure 5c, 5d strain, their truth and
    the designed diameters (both empty for user data), and the user CSV's rows of that strain that
    lack a size (``missing``)."""
    g = cfg.groups
    design = pd.DataFrame(columns=["condition", "diameter_um"])
    if not g.synthetic:
        groups, missing = _user_groups(cfg, strain)
        return {
            "groups": groups,
            "truth": pd.DataFrame(columns=TRUTH_COLUMNS),
            "design": design,
            "missing": missing,
        }
    d = size_design(REPORTED_BY_KEY, cfg.sizes.t_values, seed, strain, cfg.sizes.base_sizes_um)
    groups, truth = group_condition(SIZE_CONDITIONS[strain], d, seed, g.imaging, g.segment)
    return {
        "groups": groups,
        "truth": truth,
        "design": pd.DataFrame({"condition": strain, "diameter_um": d}),
        "missing": pd.DataFrame(columns=["row", "condition", "problem"]),
    }


def tube_tables(cfg: ImagesConfig, seed: int, tube: str) -> dict[str, pd.DataFrame]:
    """Step ``tube_groups``: the measured groups of one Figure 2a tube (see :func:`strain_tables`)."""
    g, v = cfg.groups, cfg.vortex
    if not g.synthetic:
        groups, missing = _user_groups(cfg, tube)
        return {"groups": groups, "truth": pd.DataFrame(columns=TRUTH_COLUMNS), "missing": missing}
    condition = vortex_conditions(v.medium_break, v.strong_break, v.caged_min_cells)[tube]
    d = vortex_design(seed, tube, v.n_groups, v.mean_um, v.sd_um)
    groups, truth = group_condition(condition, d, seed, g.imaging, g.segment)
    return {
        "groups": groups,
        "truth": truth,
        "missing": pd.DataFrame(columns=["row", "condition", "problem"]),
    }


def read_jobs(paths, jobs, names, column: str = "condition") -> pd.DataFrame:
    """The tables of a study's jobs (group, truth, design, scar or cell tables; wildcard values
    ``jobs``, one path each), read whole, joined in ``names`` order."""
    return _read_job_tables(paths, jobs, names, column)


def size_panels(cfg: ImagesConfig, groups: pd.DataFrame, design: pd.DataFrame) -> dict[str, pd.DataFrame]:
    """Step ``sizes``: Figure 5c, 5d mean diameters (``summary``) and the comparisons (factor,
    pooled and Welch t) of the strains present; on synthetic input (``design`` holds the designed
    diameters) each comparison also carries its design's factor and t (``factor_design``,
    ``t_design``, ``df_design``)."""
    summary = size_summary(groups)
    sizes = groups.groupby("condition").size()
    specs = [
        s
        for s in size_specs(cfg.sizes.t_values)
        if sizes.get(s["first"], 0) >= 2 and sizes.get(s["second"], 0) >= 2
    ]
    if not specs:
        raise ValueError(
            f"no Figure 5c or 5d comparison has 2 groups of each strain (groups: {sizes.to_dict()})"
        )
    comparisons = size_comparisons(groups, specs)
    if len(design):
        d = size_comparisons(design, specs).set_index("figure")
        comparisons["factor_design"] = comparisons["figure"].map(d["factor"])
        comparisons["t_design"] = comparisons["figure"].map(d["t_pooled"])
        comparisons["df_design"] = comparisons["figure"].map(d["df_pooled"])
    return {"summary": summary, "comparisons": comparisons}


def _truth_groups(truth: pd.DataFrame, min_diameter_um: float) -> pd.DataFrame:
    """The truth objects a perfect measurement would report: inside the field, above the size
    filter (``condition``, ``diameter_um``)."""
    keep = ~truth["touches_border"].astype(bool) & (truth["diameter_um"] >= min_diameter_um)
    return truth.loc[keep, ["condition", "diameter_um"]]


def vortex_panels(cfg: ImagesConfig, groups: pd.DataFrame, truth: pd.DataFrame) -> dict[str, pd.DataFrame]:
    """Step ``vortex``: Figure 2a's ``group_sizes`` (condition, field, label, diameter_um per
    group) and ``group_summary``: per tube n, mean, sd, se and median diameter (um), with the
    two-sample KS test of the tubes (``before``, ``after``, ``ks``, ``p_ks``, ``mean_ratio``,
    ``median_ratio``; the same on every row), ``input`` ("synthetic" or "user data") and, on
    synthetic input, the same test of the true diameters (``ks_truth``, ``p_ks_truth``)."""
    before, after = TUBES
    test = vortex_comparison(groups, before, after)
    summary = size_summary(groups)
    summary["median_um"] = summary["condition"].map(groups.groupby("condition")["diameter_um"].median())
    for k in ("before", "after", "n_before", "n_after", "ks", "p_ks", "mean_ratio", "median_ratio"):
        summary[k] = test[k]
    summary["input"] = input_kind(cfg.groups.synthetic)
    if len(truth):
        t = vortex_comparison(_truth_groups(truth, cfg.groups.segment.min_diameter_um), before, after)
        summary["ks_truth"], summary["p_ks_truth"] = t["ks"], t["p_ks"]
    return {"group_sizes": groups[["condition", "field", "label", "diameter_um"]], "group_summary": summary}


# ---- steps scars, cells and their join angles ----------------------------------------------------
def scar_tables(cfg: ImagesConfig, seed: int, strain: str) -> dict[str, pd.DataFrame]:
    """Step ``scars``: the scars of one strain's cells (``scars``, one row per scar, both polar
    angles), the designed bud-scar angles (``truth``, empty for the user's stacks) and the strain's
    single-cell diameters (``cells``, :func:`cell_tables`). A stack in which no birth scar and bud
    scar are found stops the job with a message naming the file."""
    return {**_scar_tables(cfg, seed, strain), **cell_tables(cfg, seed, strain)}


def _scar_tables(cfg: ImagesConfig, seed: int, strain: str) -> dict[str, pd.DataFrame]:
    s = cfg.scars
    if s.synthetic:
        scars, truth = scar_strain(
            REPORTED_BY_KEY, float(reported("figS5_t").value), seed, strain, s.imaging, s.measure
        )
        return {"scars": scars, "truth": truth}
    tables = []
    paths = image_io.field_paths({strain: s.stacks[strain]})[strain] if strain in s.stacks else []
    for k, path in enumerate(track(paths, desc="stacks")):
        stack = image_io.read_scar_stack(path, s.voxel_um or None)
        try:
            tables.append(
                scar_table(stack.read(), stack.voxel_um, strain, k, s.measure).assign(file=Path(path).name)
            )
        except ValueError as err:
            raise ValueError(f"{path}: {err}") from err
    scars = (
        pd.concat(tables, ignore_index=True) if tables else pd.DataFrame(columns=["strain", "cell", "role"])
    )
    return {"scars": scars, "truth": pd.DataFrame(columns=["strain", "cell", "angle_deg"])}


def cell_tables(cfg: ImagesConfig, seed: int, strain: str) -> dict[str, pd.DataFrame]:
    """``cells``: the maximum diameters (um) of one strain's single cells (``true_diameter_um``,
    the design, on synthetic input)."""
    c = cfg.cells
    if c.synthetic:
        t, df = paper_t("figS5_cell_t")
        return {"cells": cell_strain(REPORTED_BY_KEY, t, df, seed, strain, c.imaging)}
    if strain not in c.crops:
        return {"cells": pd.DataFrame(columns=["strain", "cell", "diameter_um"])}
    crops = [
        image_io.read_field(p, ("transmission",), c.pixel_um or None)
        for p in image_io.field_paths({strain: c.crops[strain]})[strain]
    ]
    pixel = {f.pixel_um for f in crops}
    if len(pixel) > 1:
        raise ValueError(f"cells.crops.{strain}: the crops have different pixel sizes {sorted(pixel)} um")
    return {"cells": cell_table([f.channels["transmission"] for f in crops], pixel.pop(), strain)}


def angle_panels(scars: pd.DataFrame, truth: pd.DataFrame, cells: pd.DataFrame) -> dict[str, pd.DataFrame]:
    """Step ``angles``: Figure S5's reflected-KDE PDFs and CDFs per strain (``distributions``),
    every scar (``scars``), the tests of means and spread (``tests``, with the design's t on
    synthetic input), and the cell-diameter t-test (``cell_test``, likewise)."""
    present = set(scars.loc[scars["role"] == "bud", "strain"])
    if not set(SCAR_STRAINS) <= present:
        raise ValueError(f"Figure S5 needs bud scars of {list(SCAR_STRAINS)}; found {sorted(present)}")
    tests = pd.DataFrame([angle_tests(scars)])
    if len(truth):
        design = truth.assign(
            role="bud", angle_surface_deg=truth["angle_deg"], angle_centre_deg=truth["angle_deg"]
        )
        tests["t_design"] = angle_tests(design)["t_pooled"]
    cell_test = pd.DataFrame([cell_size_test(cells)])
    if "true_diameter_um" in cells and cells["true_diameter_um"].notna().all():
        cell_test["t_design"] = cell_size_test(cells.assign(diameter_um=cells["true_diameter_um"]))[
            "t_pooled"
        ]
    return {
        "distributions": angle_distributions(scars),
        "scars": scars,
        "tests": tests,
        "cell_test": cell_test,
    }


# ---- paper rows -----------------------------------------------------------------------------------
COLOUR_KEYS = ("fig5b_50rpm", "fig5b_150rpm", "fig5b_250rpm", "fig5b_control", "fig5b_growth_vs_saline")
SIZE_KEYS = ("fig5c_mac_factor", "fig5c_t", "fig5d_rsr1_mac_factor", "fig5d_t")
ANGLE_KEYS = ("figS5_ace2_angle", "figS5_rsr1_angle", "figS5_t", "figS5_p")
CELL_KEYS = ("figS5_cell_ace2", "figS5_cell_rsr1", "figS5_cell_t", "figS5_cell_p")


def _judged(
    values: list[dict], keys, source: str, why: str, extra_notes: dict | None = None
) -> list[Reproduced]:
    """The domain's value rows judged by :func:`tangle.paper.judge`; keys without a value are
    'not yet reproduced' with ``why``."""
    by = {v["key"]: v for v in values}
    rows = []
    for key in keys:
        if key not in by:
            rows.append(not_reproduced(key, why, source))
            continue
        v = by[key]
        note = v["note"] + (extra_notes or {}).get(key, "")
        rows.append(judge(key, v["value"], v["uncertainty"], note=note, input=source, holds=v["holds"]))
    return rows


def _design_notes(comparisons: pd.DataFrame, tests: pd.DataFrame, cell_test: pd.DataFrame) -> dict:
    """Notes comparing each measured t with the t of the synthetic design it was drawn to."""
    notes = {}
    for c in comparisons.to_dict("records"):
        if "t_design" in c and np.isfinite(c["t_design"]):
            notes[f"{c['figure']}_t"] = (
                f"; synthetic design: t = {c['t_design']:.2f} (df {c['df_design']:.0f}), "
                f"factor {c['factor_design']:.2f}: the measurement moves t by "
                f"{c['t_pooled'] - c['t_design']:+.2f}"
            )
    for key, table in (("figS5_t", tests), ("figS5_cell_t", cell_test)):
        if "t_design" in table and len(table):
            t = table.iloc[0]
            notes[key] = (
                f"; synthetic design t = {t['t_design']:.3f}, measured - design = "
                f"{t['t_pooled'] - t['t_design']:+.3f}"
            )
    return notes


def paper_rows(cfg: ImagesConfig, tables: dict[str, pd.DataFrame]) -> list[Reproduced]:
    """Step ``paper_rows``: tangle's values for every Figure 2a, 5 and S5 key, judged by
    :func:`tangle.paper.judge`. ``tables`` holds the join steps' outputs: ``counts``, ``tests``,
    ``truth_counts`` (colour), ``summary``, ``comparisons`` (sizes), ``group_summary`` (vortex),
    ``scars``, ``angle_tests``, ``cells``, ``cell_test`` (angles)."""
    colour = input_kind(cfg.colour.synthetic)
    groups = input_kind(cfg.groups.synthetic)
    notes = _design_notes(tables["comparisons"], tables["angle_tests"], tables["cell_test"])
    rows = _judged(
        colour_rows(tables["counts"], tables["tests"], tables["truth_counts"]),
        COLOUR_KEYS,
        colour,
        "the condition(s) this key compares are not among the measured fields",
    )
    rows += _judged(
        size_rows(tables["summary"], tables["comparisons"]),
        SIZE_KEYS,
        groups,
        "the strains of this comparison are not among the measured groups",
        notes,
    )
    summary = tables["group_summary"].iloc[0].to_dict()
    vortex = vortex_rows(pd.DataFrame([summary]))
    if "p_ks_truth" in summary:
        vortex[0]["note"] += (
            f"; the true diameters: KS D = {summary['ks_truth']:.3f}, p = {summary['p_ks_truth']:.2g} "
            "(synthetic: the bond-breaking probabilities are a choice, so this row tests the "
            "measurement, not the yeast)"
        )
    rows += _judged(vortex, ("fig2a_vortex",), groups, "")
    rows += _judged(
        angle_rows(tables["scars"], tables["angle_tests"]),
        ANGLE_KEYS,
        input_kind(cfg.scars.synthetic),
        "",
        notes,
    )
    rows += _judged(
        cell_rows(tables["cells"], tables["cell_test"]), CELL_KEYS, input_kind(cfg.cells.synthetic), "", notes
    )
    return rows


# ---- accuracy -------------------------------------------------------------------------------------
def accuracy_rows(cfg: ImagesConfig, seed: int) -> pd.DataFrame:
    """Step ``accuracy``: error against truth and time for the image knobs, on small synthetic
    inputs: the two-colour fields' pixel size (diameter error) and watershed footprint (1 - F1),
    the brightfield group fields' pixel size (diameter error, 1 - F1), the pixel-fraction
    threshold (n_e error) and the calcofluor stacks' z step (bud-scar angle error). An accuracy
    table (:func:`tangle.accuracy.accuracy_table`)."""
    a, c, g = cfg.accuracy, cfg.colour, cfg.groups
    imaging = ColourFieldParams(pixel_um=c.synthetic_pixel_um)
    rows = image_accuracy.segmentation_rows(
        seed, a.colour_pixel_um, a.footprints, a.field_um, imaging, c.segment
    )
    rows += image_accuracy.group_pixel_rows(
        seed,
        a.group_pixel_um,
        a.group_field_um,
        a.n_groups,
        GroupFieldParams(pixel_um=g.synthetic_pixel_um),
        g.segment,
        g.synthetic_pixel_um,
    )
    rows += image_accuracy.threshold_rows(
        *image_accuracy.threshold_study(
            seed,
            c.sweep_thresholds,
            c.classes,
            replace(imaging, field_px=int(round(a.field_um / c.synthetic_pixel_um))),
            c.segment,
        )
    )
    rows += image_accuracy.angle_rows(
        seed,
        a.z_steps_um,
        a.n_cells,
        ScarStackParams(voxel_um=tuple(cfg.scars.synthetic_voxel_um)),
        cfg.scars.measure,
    )
    return accuracy_table(rows)
