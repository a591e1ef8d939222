"""The own-data route through the snakemake command line, on small stacks these tests draw with numpy
(no code of the renderer): ``sem_cells`` and ``sem_branches`` on a stack of every look, given
through ``sem.input`` and ``sem.voxel_um``, the look detected each time: four yeast-like cells of
one branch with bright walls on dark resin (TIFF with ImageJ metadata, in memory; the run finishes
with its tables although coordination numbers need two branches), and chains of spheres in the
other five looks: walls as dark as the resin (HDF5, blockwise: cells told by their septa), filled
cells on bright resin (TIFF without metadata: inverted, slices left unscaled), filled cells on dark
resin (HDF5, blockwise), dark walls on bright resin (TIFF, in memory) and bright walls on bright
resin (HDF5, in memory: walls as dark as the resin once inverted). A stack the preflight refuses
is stopped before any output (in process: the step's first call). The runs go two at a time, each
in its own copy of the workflow (the outputs have fixed paths)."""

import json
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import h5py
import numpy as np
import pytest
import tifffile
from scipy import ndimage
from workflow_helpers import REPO, copy_workflow, snakemake

from tangle import io
from tangle.config import load_yaml, prepare_config
from tangle.sem import PreflightError, read_stack, write_tiff
from tangle.sem.appearance import Appearance
from tangle.sem.quality import cell_scores
from tangle.workflow import areas
from tangle.workflow.sem import SemConfig, segment_input

sys.path.insert(0, str(Path(__file__).parent))
from test_independent_stacks import LOOKS, VOXEL_UM, WALL_UM, draw_stack, sphere_chains  # noqa: E402

SHAPE = (56, 72, 72)  # 14 x 18 x 18 um at 0.25 um: 22 cells in 6 chains of spheres
SMOKE = ("--cores", "2", "--configfile", "config/smoke.yaml", "own.yaml")
# calibration on one small stack (the user stack's voxel size, its look): enough for the route
OWN = {"calibration_stacks": 1, "min_branch_cells": 3}
SPHERES = {"cell_volume_um3": 30.0, "calibration_side_um": 16.0, "voxel_um": [VOXEL_UM]}
# look -> (file name, keys): HDF5 through the blockwise path (one block: a small stack), TIFF
# without metadata in memory
SPHERE_RUNS = {
    ("dark_walls", "dark"): ("stack.h5", {"max_in_memory_voxels": 0}),
    ("filled", "bright"): ("stack.tif", {}),
    ("filled", "dark"): ("stack.h5", {"max_in_memory_voxels": 0}),
    ("dark_walls", "bright"): ("stack.tif", {}),
    ("bright_walls", "bright"): ("stack.h5", {}),
}
# one xdist worker runs the module: its fixture's workflow runs once
pytestmark = pytest.mark.xdist_group("sem_own_data")
YEAST_LOOK = ("bright_walls", "dark")
YEAST_VOXEL_UM = 0.5
YEAST_SHAPE = (36, 44, 112)


def yeast_chain(n: int, seed: int):
    """``n`` prolate cells (half-length ~6 um, half-width ~2.1 um: ~110 um^3) budding pole to
    pole along x, each tilted up to 12 degrees from its mother, the bud 0.6 um into the mother:
    (centre, unit axis, half-length, half-width) in um."""
    rng = np.random.default_rng(seed)
    axis = np.array([0.05, 0.08, 1.0]) / np.linalg.norm([0.05, 0.08, 1.0])
    a, b = 5.95 * rng.uniform(0.9, 1.1), 2.1 * rng.uniform(0.9, 1.1)
    cells = [(np.array([9.0, 11.0, 1.0 + a]), axis, a, b)]
    for _ in range(n - 1):
        centre, axis, a_mother, _b = cells[-1]
        tilt = rng.normal(size=3)
        tilt -= tilt.dot(axis) * axis
        angle = np.radians(12.0) * rng.uniform(0.3, 1.0)
        new_axis = np.cos(angle) * axis + np.sin(angle) * tilt / np.linalg.norm(tilt)
        a, b = 5.95 * rng.uniform(0.9, 1.1), 2.1 * rng.uniform(0.9, 1.1)
        cells.append((centre + a_mother * axis + (a - 0.6) * new_axis, new_axis, a, b))
    return cells


def draw_yeast(cells, look, shape=YEAST_SHAPE, wall_um=0.25, seed=0):
    """Image (uint8) and labels (cell index + 1) of prolate cells: a voxel goes to the cell of
    least approximate signed surface distance (rho - 1) * half-width, rho the ellipsoidal radius;
    walls ``wall_um`` thick along every surface and septum; Gaussian blur 0.6 voxel, noise sd 8."""
    resin, cytoplasm, wall = look
    grid = (np.indices(shape).reshape(3, -1).T + 0.5) * YEAST_VOXEL_UM
    best = np.full((2, len(grid)), np.inf)
    owner = np.full((2, len(grid)), -1)
    for i, (centre, axis, a, b) in enumerate(cells):
        d = grid - centre
        along = d @ axis
        across = np.linalg.norm(d - along[:, None] * axis, axis=1)
        dist = (np.sqrt((along / a) ** 2 + (across / b) ** 2) - 1.0) * b
        first = dist < best[0]
        second = ~first & (dist < best[1])
        best[1, first], owner[1, first] = best[0, first], owner[0, first]
        best[0, first], owner[0, first] = dist[first], i
        best[1, second], owner[1, second] = dist[second], i
    inside = best[0] < 0
    septum = inside & (best[1] < 0) & (0.5 * (best[1] - best[0]) < wall_um)
    image = np.full(len(grid), float(resin))
    image[inside] = cytoplasm
    image[inside & ((-best[0] < wall_um) | septum)] = wall
    image = ndimage.gaussian_filter(image.reshape(shape), 0.6)
    image += np.random.default_rng(seed).normal(0.0, 8.0, shape)
    labels = np.where(inside, owner[0] + 1, 0).reshape(shape).astype(np.int32)
    return np.clip(np.rint(image), 0, 255).astype(np.uint8), labels


def _prepare(work: Path, name: str, image: np.ndarray, voxel_um: float, keys: dict) -> None:
    """Write ``image`` as the user stack ``name`` of a workflow copy and its override file: HDF5
    (dataset ``em/raw``) or TIFF, with ImageJ metadata unless ``keys`` set ``voxel_um``."""
    if name.endswith(".h5"):
        with h5py.File(work / name, "w") as f:
            f.create_dataset("em/raw", data=image)
        keys = {**keys, "dataset": "em/raw"}
    elif keys.get("voxel_um"):
        tifffile.imwrite(work / name, image)  # no voxel size in the file: the config gives it
    else:
        write_tiff(work / name, image, voxel_um)  # ImageJ metadata carry the voxel size
    (work / "own.yaml").write_text(json.dumps({"sem": {"input": name, **OWN, **keys}}))


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """look -> (workflow copy, truth labels, completed snakemake process)."""
    root = tmp_path_factory.mktemp("own")
    centres, radii, _ = sphere_chains(seed=0, shape=SHAPE, n_chains=10)
    jobs = {}
    for k, (look, (name, keys)) in enumerate(SPHERE_RUNS.items()):
        image, truth = draw_stack(centres, radii, LOOKS[look], shape=SHAPE, seed=k)
        work = copy_workflow(root / "_".join(look))
        _prepare(work, name, image, VOXEL_UM, {**SPHERES, **keys})
        jobs[look] = (work, truth, ("sem_branches",))
    image, truth = draw_yeast(yeast_chain(4, seed=2), LOOKS[YEAST_LOOK])
    work = copy_workflow(root / "one_branch")
    _prepare(work, "chain.tif", image, YEAST_VOXEL_UM, {"calibration_side_um": 24.0})
    jobs[YEAST_LOOK] = (work, truth, ("sem_branches", "results/paper_rows/sem.csv"))

    def run(look):
        work, truth, targets = jobs[look]
        return look, (work, truth, snakemake(work, *targets, *SMOKE, check=False))

    with ThreadPoolExecutor(max_workers=2) as pool:
        return dict(pool.map(run, list(jobs)))


def _succeeded(run):
    work, truth, proc = run
    assert proc.returncode == 0, f"{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}"
    return work / "results", truth


def _check_look(r: Path, look, shape, voxel_um: float, source: str, path: str) -> dict:
    """The look detected and in the provenance of every output (the preflight's findings with the
    cells), the log of sem_cells saying what it saw, the bond model calibrated on that look, and
    the tables of sem_branches consistent; returns the preflight record."""
    walls, resin = look
    prov = io.read_provenance(r / "sem/cells.csv")
    assert (prov["appearance"]["walls"], prov["appearance"]["resin"]) == look, prov["appearance"]
    pre = prov["preflight"]
    assert pre["shape"] == list(shape) and pre["dtype"] == "uint8" and pre["voxel_um"] == [voxel_um] * 3
    assert pre["appearance"].split(" on ")[1] == f"{resin} resin (detected)"  # walls: see with_septa
    log = (r / "logs/sem_cells.log").read_text()
    assert f"preflight of {source}: {'x'.join(map(str, shape))} voxels" in log
    assert f"appearance {walls} on {resin} resin (detected)" in log and path in log
    assert "labelled at a smoothing of 0.2 um" in log  # drawn cells are smooth, not textured
    model = io.read_provenance(r / "sem/bond_model.pkl")["appearance"]
    assert (model["walls"], model["resin"]) == look and "sem_cells" in model["from"]
    labels = tifffile.imread(r / "sem/labels.tif")
    cells = io.read_csv(r / "sem/cells.csv")
    cell_branches = io.read_csv(r / "sem/cell_branches.csv")
    assert cell_branches.label.tolist() == cells.label.tolist() == list(range(1, labels.max() + 1))
    assert len(io.read_csv(r / "sem/bonds.csv")) == len(cells) - cell_branches.branch.nunique()
    for table in ("bonds", "branches", "penetrations", "cell_branches"):
        assert io.read_provenance(r / f"sem/{table}.csv")["appearance"]["walls"] == walls
    return pre


@pytest.mark.workflow
@pytest.mark.parametrize("look", list(SPHERE_RUNS), ids=["_".join(k) for k in SPHERE_RUNS])
def test_spheres_get_their_cells_bonds_and_branches(runs, look):
    """The drawn cells found (AP at IoU 0.5 >= 0.95 in the TIFF export), the look detected and
    recorded, every table of sem_branches written."""
    r, truth = _succeeded(runs[look])
    scores = cell_scores(truth, tifffile.imread(r / "sem/labels.tif").astype(np.int32), int(8 / VOXEL_UM**3))
    assert scores["ap50"] >= 0.95, scores
    name, keys = SPHERE_RUNS[look]
    pre = _check_look(r, look, SHAPE, VOXEL_UM, name, "blockwise" if keys else "in memory")
    # the spheres' radii are 1.6 to 2.2 um; walls as dark as the resin are not in the cells' phase
    inner = WALL_UM if Appearance(*look).oriented_walls == "dark" else 0.0
    assert 1.6 - inner - 0.3 < pre["cell_half_width_um"] < 2.2 + 0.1 - inner
    io.read_csv(r / "figures/fig2/panel_f_coordination.csv")


@pytest.mark.workflow
def test_a_stack_with_one_branch_finishes_with_its_tables(runs):
    """Four yeast-like cells budding pole to pole, bright walls on dark resin (detected): the
    cells and the three bonds are found, one branch of four cells gets its geometry, the
    coordination table is empty and says why, and so do the paper rows."""
    r, truth = _succeeded(runs[YEAST_LOOK])
    _check_look(r, YEAST_LOOK, YEAST_SHAPE, YEAST_VOXEL_UM, "chain.tif", "in memory")
    labels = tifffile.imread(r / "sem/labels.tif").astype(np.int32)
    assert cell_scores(truth, labels, int(8 / YEAST_VOXEL_UM**3))["ap50"] == 1.0
    assert len(io.read_csv(r / "sem/bonds.csv")) == 3
    branches = io.read_csv(r / "sem/branches.csv")
    assert branches.cells.tolist() == [4] and branches.z.isna().all() and branches.watertight.all()
    assert io.read_csv(r / "figures/fig2/panel_f_coordination.csv").empty
    note = io.read_provenance(r / "figures/fig2/panel_f_coordination.csv")["note"]
    assert "coordination numbers need at least 2 branches of >= 3 cells" in note and "has 1" in note
    rows = io.read_csv(r / "paper_rows/sem.csv")
    assert float(rows.value[0]) == 1.0 and rows.verdict.tolist()[1:] == ["not yet reproduced"] * 3
    assert rows.input.eq("user data").all()
    assert io.read_provenance(r / "paper_rows/sem.csv")["appearance"]["walls"] == "bright_walls"


def test_a_stack_the_preflight_refuses_stops_before_any_output(tmp_path):
    """Noise has no cells: step cells stops with the preflight's message (what it found, what the
    chain expects) before the segmentation starts or the label volume is created."""
    noise = np.random.default_rng(1).normal(120.0, 20.0, (40, 48, 48)).clip(0, 255).astype(np.uint8)
    tifffile.imwrite(tmp_path / "noise.tif", noise)
    raw = load_yaml(REPO / "config" / "config.yaml")
    raw["sem"].update(input=str(tmp_path / "noise.tif"), voxel_um=[VOXEL_UM])
    cfg = SemConfig.from_config(prepare_config(raw, REPO / "workflow" / "schemas", areas())["sem"])
    stack = read_stack(tmp_path / "noise.tif", cfg.voxel_um)
    with pytest.raises(PreflightError, match=r"structures are about .* the chain needs cells at least 6"):
        segment_input(cfg, 0, stack, tmp_path / "labels.zarr")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["noise.tif"]
