# Full ensembles on a Slurm cluster, with the same rules:
#   snakemake --workflow-profile workflow/profiles/slurm
# Needs snakemake-executor-plugin-slurm (in requirements.txt). Adjust the account/partition below
# to your site; each rule's threads, mem_mb and runtime (minutes) are read from the rule itself.
executor: slurm
jobs: 200
latency-wait: 60
retries: 1
show-failed-logs: true
rerun-incomplete: true
default-resources:
  slurm_account: "your_account"
  slurm_partition: "your_partition"
  mem_mb: 2000
  runtime: 60
# Stacks larger than memory (sem.max_in_memory_voxels) take longer than the rule's 60 min: the
# chain on one synthetic 1024^3 stack took 69 min on one core (46 cells, 8 contacts, 15 branch
# geometry) with a peak of 3.8 GB (benchmarks/results/sem.md). Raise the limit here, not in the rule:
# set-resources:
#   sem_branches:
#     runtime: 240
#     mem_mb: 8000
