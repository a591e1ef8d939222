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
