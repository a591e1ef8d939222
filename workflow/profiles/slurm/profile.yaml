# Full ensembles on a Slurm cluster, with the same rules:
#   snakemake --workflow-profile workflow/profiles/slurm \
#       --default-resources slurm_account=YOUR_ACCOUNT slurm_partition=YOUR_PARTITION
# (or export SBATCH_ACCOUNT and SBATCH_PARTITION, which sbatch reads itself). Your account and
# partition stay out of this tracked file, so the checkout stays clean and provenance is not
# "-dirty". Needs snakemake-executor-plugin-slurm (in requirements.txt). Each rule's threads,
# mem_mb and runtime (minutes) come from the rule itself.
executor: slurm
jobs: 200
latency-wait: 60
retries: 1
show-failed-logs: true
rerun-incomplete: true
# Stacks larger than memory (sem.max_in_memory_voxels): set sem.block_jobs to fan the blockwise
# chain out into that many one-core group jobs per stage (sem_cells_group, sem_contacts_group,
# sem_geometry_group); their mem_mb and runtime come from tangle.sem.job_plan on the stack's block
# plan (twice the measured cost, plus 1 GB and 10 min), and `snakemake sem_plan` prints them with
# the projected wall time. With sem.block_jobs: 1 the chain runs inside sem_cells and sem_branches,
# which then take longer than their 60 min on a large stack: raise it here or on the command line:
# set-resources:
#   sem_branches:
#     runtime: 240
#     mem_mb: 8000
