# workflow/rules/sem.smk: SEM stacks -> cells -> bonds -> branches -> coordination (Figure 2b, 2f)
# Targets by name: sem_cells (cells only: labels, per-cell table, slice check), sem_branches.
from tangle.workflow.sem import group_job_resource

PAPER_ROWS.append("results/paper_rows/sem.csv")
ACCURACY_TABLES.append("results/accuracy/sem.csv")

SEM_SYNTHETIC = config["sem"]["input"] == "synthetic"
SEM_STACK = "results/sem/synthetic/image.zarr" if SEM_SYNTHETIC else config["sem"]["input"]
# a user stack's bond model is calibrated on the look its segmentation found, so after sem_cells
# (whose preflight is the first to read the stack); the quality stacks (synthetic look) get their own
SEM_CALIBRATE_INPUT = (
    {"stack": SEM_STACK}
    if SEM_SYNTHETIC
    else {"stack": SEM_STACK, "labels": "results/sem/labels.zarr"}
)
SEM_QUALITY_MODEL = (
    "results/sem/bond_model.pkl" if SEM_SYNTHETIC else "results/sem/quality/bond_model.pkl"
)
# sem.block_jobs > 1: the blockwise chain fans out into that many group jobs per stage (cells,
# contacts, branch geometry), each followed by one merge; the results equal the one-job chain's
SEM_GROUPS = range(config["sem"]["block_jobs"])
SEM_FANS_OUT = len(SEM_GROUPS) > 1
SEM_CELLS_TABLE = "results/sem/cells.csv"
SEM_CELLS_INPUT = (
    {
        "stack": SEM_STACK,
        "plan": "results/sem/blocks/plan.json",
        "groups": expand("results/sem/blocks/cells_{group}.zarr", group=SEM_GROUPS),
    }
    if SEM_FANS_OUT
    else {"stack": SEM_STACK}
)
SEM_BRANCHES_INPUT = (
    {
        "stack": SEM_STACK,
        "labels": "results/sem/labels.zarr",
        "chain": "results/sem/blocks/chain.pkl",
        "geometry": expand("results/sem/blocks/geometry_{group}.pkl", group=SEM_GROUPS),
        "plan": "results/sem/blocks/plan.json",  # for the job's resources
    }
    if SEM_FANS_OUT
    else {
        "stack": SEM_STACK,
        "labels": "results/sem/labels.zarr",
        "model": "results/sem/bond_model.pkl",
    }
)


SEM_QUALITY = expand(
    "results/sem/quality/stack_{replicate}.csv", replicate=range(config["sem"]["quality_stacks"])
)


rule sem_synthetic_stack:
    output:
        image=directory("results/sem/synthetic/image.zarr"),
        labels=directory("results/sem/synthetic/true_labels.zarr"),
        cells="results/sem/synthetic/true_cells.csv",
        bonds="results/sem/synthetic/true_bonds.csv",
    log:
        log_path("sem_synthetic_stack"),
    benchmark:
        benchmark_path("sem_synthetic_stack")
    threads: 2
    resources:
        mem_mb=4000,
        runtime=20,
    params:
        **step_params("sem", "synthetic_stack"),
    message:
        "Growing and rendering the default synthetic SEM stack with its ground truth"
    script:
        "../scripts/sem_synthetic_stack.py"


rule sem_calibrate:
    input:
        **SEM_CALIBRATE_INPUT,
    output:
        model="results/sem/bond_model.pkl",
    log:
        log_path("sem_calibrate"),
    benchmark:
        benchmark_path("sem_calibrate")
    threads: 2
    resources:
        mem_mb=4000,
        runtime=30,
    params:
        **step_params("sem", "calibrate"),
    message:
        "Calibrating the bond model on synthetic stacks of the look and voxel size of {input.stack}"
    script:
        "../scripts/sem_calibrate.py"


rule sem_quality_calibrate:
    output:
        model="results/sem/quality/bond_model.pkl",
    log:
        log_path("sem_quality_calibrate"),
    benchmark:
        benchmark_path("sem_quality_calibrate")
    threads: 2
    resources:
        mem_mb=4000,
        runtime=30,
    params:
        **step_params("sem", "quality_calibrate"),
    message:
        "Calibrating the bond model of the quality stacks (synthetic look, user input)"
    script:
        "../scripts/sem_quality_calibrate.py"


rule sem_cells:
    input:
        **SEM_CELLS_INPUT,
    output:
        # fanned out, sem_branches writes the per-cell table from the contact groups' sums
        **({} if SEM_FANS_OUT else {"cells": SEM_CELLS_TABLE}),
        labels=directory("results/sem/labels.zarr"),
        tiff="results/sem/labels.tif",
        slices="results/sem/cell_slices.png",
    log:
        log_path("sem_cells"),
    benchmark:
        benchmark_path("sem_cells")
    threads: 2
    resources:
        # fanned out, the merge's from the job plan; in one job, the whole chain of cells
        mem_mb=(
            group_job_resource("cells: merge", "mem_mb", SEM_GROUPS.stop) if SEM_FANS_OUT else 8000
        ),
        runtime=(
            group_job_resource("cells: merge", "runtime", SEM_GROUPS.stop) if SEM_FANS_OUT else 60
        ),
    params:
        **step_params("sem", "cells"),
    message:
        "Preflight and cells of {input.stack}: label volume, TIFF export, per-cell table, slice check"
    script:
        "../scripts/sem_cells.py"


rule sem_branches:
    input:
        **SEM_BRANCHES_INPUT,
    output:
        **({"cells": SEM_CELLS_TABLE} if SEM_FANS_OUT else {}),
        cell_branches="results/sem/cell_branches.csv",
        bonds="results/sem/bonds.csv",
        branches="results/sem/branches.csv",
        penetrations="results/sem/penetrations.csv",
        meshes=directory("results/sem/meshes"),
        coordination="results/figures/fig2/panel_f_coordination.csv",
    log:
        log_path("sem_branches"),
    benchmark:
        benchmark_path("sem_branches")
    threads: 2
    resources:
        # fanned out, the last merge's from the job plan; in one job, contacts to coordination
        mem_mb=group_job_resource("tables", "mem_mb", SEM_GROUPS.stop) if SEM_FANS_OUT else 8000,
        runtime=group_job_resource("tables", "runtime", SEM_GROUPS.stop) if SEM_FANS_OUT else 60,
    params:
        **step_params("sem", "branches"),
    message:
        "Bonds, branches, meshes and coordination numbers of the cells of {input.stack}"
    script:
        "../scripts/sem_branches.py"


if SEM_FANS_OUT:

    rule sem_cells_plan:
        input:
            stack=SEM_STACK,
        output:
            plan="results/sem/blocks/plan.json",
        log:
            log_path("sem_cells_plan"),
        benchmark:
            benchmark_path("sem_cells_plan")
        # the slabs of the drift gains and the sample blocks of the thresholds on the job's threads
        threads: 2
        resources:
            mem_mb=4000,
            runtime=30,
        params:
            **step_params("sem", "cells_plan"),
        message:
            "Preflight and block plan of {input.stack} for {SEM_GROUPS.stop} cell group jobs"
        script:
            "../scripts/sem_cells_plan.py"

    rule sem_cells_group:
        input:
            stack=SEM_STACK,
            plan=rules.sem_cells_plan.output.plan,
        output:
            cells=directory("results/sem/blocks/cells_{group}.zarr"),
        log:
            log_path("sem_cells_group", "group"),
        benchmark:
            benchmark_path("sem_cells_group", "group")
        wildcard_constraints:
            group=r"\d+",
        threads: 1
        resources:
            mem_mb=group_job_resource("cells: block groups", "mem_mb", SEM_GROUPS.stop),
            runtime=group_job_resource("cells: block groups", "runtime", SEM_GROUPS.stop),
        params:
            **step_params("sem", "cells_group"),
        message:
            "Cells of block group {wildcards.group} of {input.stack}"
        script:
            "../scripts/sem_cells_group.py"

    rule sem_contacts_group:
        input:
            stack=SEM_STACK,
            labels=rules.sem_cells.output.labels,
            plan=rules.sem_cells_plan.output.plan,
        output:
            sums="results/sem/blocks/contacts_{group}.npz",
        log:
            log_path("sem_contacts_group", "group"),
        benchmark:
            benchmark_path("sem_contacts_group", "group")
        wildcard_constraints:
            group=r"\d+",
        threads: 1
        resources:
            mem_mb=group_job_resource("shapes and contacts", "mem_mb", SEM_GROUPS.stop),
            runtime=group_job_resource("shapes and contacts", "runtime", SEM_GROUPS.stop),
        params:
            **step_params("sem", "contacts_group"),
        message:
            "Cell moments and contact sums of block group {wildcards.group}"
        script:
            "../scripts/sem_contacts_group.py"

    rule sem_bonds:
        input:
            stack=SEM_STACK,
            labels=rules.sem_cells.output.labels,
            model=rules.sem_calibrate.output.model,
            plan=rules.sem_cells_plan.output.plan,
            sums=expand(rules.sem_contacts_group.output.sums, group=SEM_GROUPS),
        output:
            chain="results/sem/blocks/chain.pkl",
        log:
            log_path("sem_bonds"),
        benchmark:
            benchmark_path("sem_bonds")
        # the bud-scar rings are sampled block by block on the job's threads
        threads: 2
        resources:
            mem_mb=group_job_resource("bud-scar", "mem_mb", SEM_GROUPS.stop),
            runtime=group_job_resource("bud-scar", "runtime", SEM_GROUPS.stop),
        params:
            **step_params("sem", "bonds"),
        message:
            "Shapes and contacts merged from {SEM_GROUPS.stop} groups, bud-scar rings, bonds, branches"
        script:
            "../scripts/sem_bonds.py"

    rule sem_geometry_group:
        input:
            labels=rules.sem_cells.output.labels,
            chain=rules.sem_bonds.output.chain,
            plan=rules.sem_cells_plan.output.plan,
        output:
            geometry="results/sem/blocks/geometry_{group}.pkl",
        log:
            log_path("sem_geometry_group", "group"),
        benchmark:
            benchmark_path("sem_geometry_group", "group")
        wildcard_constraints:
            group=r"\d+",
        threads: 1
        resources:
            mem_mb=group_job_resource("branch geometry", "mem_mb", SEM_GROUPS.stop),
            runtime=group_job_resource("branch geometry", "runtime", SEM_GROUPS.stop),
        params:
            **step_params("sem", "geometry_group"),
        message:
            "Surfaces, hulls and alpha shapes of branch group {wildcards.group}"
        script:
            "../scripts/sem_geometry_group.py"


rule sem_plan:
    input:
        **({} if SEM_SYNTHETIC else {"stack": SEM_STACK}),
    output:
        plan="results/sem/plan.md",
    log:
        log_path("sem_plan"),
    benchmark:
        benchmark_path("sem_plan")
    localrule: True
    params:
        **step_params("sem", "plan"),
    message:
        "Jobs, memory and projected time of the blockwise SEM chain (and of 2048^3 and 4000^3 cubes)"
    script:
        "../scripts/sem_plan.py"


rule sem_quality_stack:
    input:
        model=SEM_QUALITY_MODEL,
    output:
        table="results/sem/quality/stack_{replicate}.csv",
    log:
        log_path("sem_quality_stack", "replicate"),
    benchmark:
        benchmark_path("sem_quality_stack", "replicate")
    wildcard_constraints:
        replicate=r"\d+",
    threads: 2
    resources:
        mem_mb=4000,
        runtime=30,
    params:
        **step_params("sem", "quality_stack"),
    message:
        "Scoring the SEM chain against ground truth on synthetic stack {wildcards.replicate}"
    script:
        "../scripts/sem_quality_stack.py"


rule sem_quality:
    input:
        tables=SEM_QUALITY,
    output:
        table="results/sem/quality.csv",
    log:
        log_path("sem_quality"),
    benchmark:
        benchmark_path("sem_quality")
    localrule: True
    params:
        **step_params("sem", "quality"),
    message:
        "Collecting the SEM chain's quality on the synthetic quality stacks"
    script:
        "../scripts/sem_quality.py"


rule sem_accuracy:
    output:
        table="results/accuracy/sem.csv",
    log:
        log_path("sem_accuracy"),
    benchmark:
        benchmark_path("sem_accuracy")
    threads: 2
    resources:
        mem_mb=4000,
        runtime=60,
    params:
        **step_params("sem", "accuracy"),
    message:
        "Segmentation accuracy: branch partition against voxel size; cells, bonds, branches per look"
    script:
        "../scripts/sem_accuracy.py"


rule sem_paper_rows:
    input:
        branches=rules.sem_branches.output.branches,
    output:
        table="results/paper_rows/sem.csv",
    log:
        log_path("sem_paper_rows"),
    benchmark:
        benchmark_path("sem_paper_rows")
    localrule: True
    params:
        **step_params("sem", "paper_rows"),
    message:
        "Figure 2f rows for the paper comparison"
    script:
        "../scripts/sem_paper_rows.py"
