# Applied automatically to every run (disable with --workflow-profile none).
show-failed-logs: true
rerun-incomplete: true
