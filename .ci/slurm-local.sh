#!/usr/bin/env bash
# For maintainers: a real single-node Slurm on this machine (slurmctld, slurmd, slurmdbd on MariaDB,
# munge), then a workflow target sent through the Slurm profile, checked with sacct. Not run by CI.
#
#   sudo .ci/slurm-local.sh start                  # install (Debian 12 packages) and start the daemons
#   .ci/slurm-local.sh run [TARGET ...]            # a scratch copy of the workflow through sbatch
#   sudo .ci/slurm-local.sh stop                   # stop every daemon it started
#
# `run` copies Snakefile, workflow/ and config/ to $SLURMTEST_BASE/work, runs the targets
# (default: the trees and mean-field fan-outs at toy scale) with
#   snakemake --workflow-profile workflow/profiles/slurm --configfile config/smoke.yaml
#     --default-resources slurm_account=root slurm_partition=debug
# and prints sacct's record of the jobs. SLURMTEST_BASECONFIG replaces config/smoke.yaml (e.g.
# config/config.yaml) and SLURMTEST_CONFIG, YAML text, is added after it, e.g. the SEM chain fanned
# out into group jobs:
#   SLURMTEST_CONFIG=$'sem:\n  block_jobs: 4\n  max_in_memory_voxels: 0\n' .ci/slurm-local.sh run sem_branches
# SLURMTEST_STACK_FROM, a workflow folder of an earlier run of the same config (e.g. a run folder
# kept by `benchmarks/bench_sem_jobs.py --keep`), lends its synthetic stack and bond model (copied
# with their times, and Snakemake's code trigger left out, so Snakemake takes them as built);
# SLURMTEST_TIMEOUT (seconds, default 3600)
# bounds the run. The account and partition come from the command line, so
# the tracked profile stays untouched. Findings behind the choices (slurm.conf at
# /etc/slurm/slurm.conf, slurmdbd needed by the plugin's defaults, SIGINT to stop snakemake):
# shared/notes/slurm-single-node.md.
set -euo pipefail

BASE=${SLURMTEST_BASE:-/tmp/tangle-slurm}
REPO=$(cd "$(dirname "$0")/.." && pwd)
DB_PASS=tangle-local-only

write_configs() {
    mkdir -p /etc/slurm "$BASE"/{state/ctld,state/d,run,log,mysql}
    cat > /etc/slurm/slurm.conf <<EOF
ClusterName=ci
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
MpiDefault=none
MailProg=/bin/true
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
AccountingStorageType=accounting_storage/slurmdbd
AccountingStorageHost=localhost
AccountingStoragePort=6819
JobAcctGatherType=jobacct_gather/linux
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
SchedulerType=sched/backfill
ReturnToService=2
MinJobAge=300
StateSaveLocation=$BASE/state/ctld
SlurmdSpoolDir=$BASE/state/d
SlurmctldPidFile=$BASE/run/slurmctld.pid
SlurmdPidFile=$BASE/run/slurmd.pid
SlurmctldLogFile=$BASE/log/slurmctld.log
SlurmdLogFile=$BASE/log/slurmd.log
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=$(( $(free -m | awk '/Mem:/{print $2}') - 2000 )) State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
    cat > /etc/slurm/slurmdbd.conf <<EOF
AuthType=auth/munge
DbdHost=localhost
DbdPort=6819
SlurmUser=root
LogFile=$BASE/log/slurmdbd.log
PidFile=$BASE/run/slurmdbd.pid
StorageType=accounting_storage/mysql
StorageHost=127.0.0.1
StoragePort=3306
StorageUser=slurm
StoragePass=$DB_PASS
StorageLoc=slurm_acct_db
EOF
    chmod 600 /etc/slurm/slurmdbd.conf
}

wait_for() {  # wait_for SECONDS COMMAND...: retry until the command succeeds
    local deadline=$((SECONDS + $1)); shift
    until "$@" >/dev/null 2>&1; do
        (( SECONDS < deadline )) || { echo "timed out waiting for: $*" >&2; return 1; }
        sleep 1
    done
}

start() {
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm slurmdbd munge mariadb-server >/dev/null
    write_configs
    mkdir -p /run/munge && chown munge:munge /run/munge
    pgrep -x munged >/dev/null || runuser -u munge -- /usr/sbin/munged
    if [ ! -d "$BASE/mysql/mysql" ]; then
        chown -R mysql:mysql "$BASE/mysql"
        mariadb-install-db --user=mysql --datadir="$BASE/mysql" --auth-root-authentication-method=socket >/dev/null
    fi
    mkdir -p /run/mysqld && chown mysql:mysql /run/mysqld
    pgrep -x mariadbd >/dev/null || setsid -f mariadbd --user=mysql --datadir="$BASE/mysql" \
        --bind-address=127.0.0.1 --port=3306 --innodb-buffer-pool-size=512M --innodb-lock-wait-timeout=900 \
        >"$BASE/log/mariadb.log" 2>&1
    wait_for 60 mariadb -e "select 1"
    mariadb -e "CREATE USER IF NOT EXISTS 'slurm'@'127.0.0.1' IDENTIFIED BY '$DB_PASS';
                GRANT ALL ON slurm_acct_db.* TO 'slurm'@'127.0.0.1'; FLUSH PRIVILEGES;"
    pgrep -x slurmdbd >/dev/null || slurmdbd
    wait_for 60 sacctmgr -n list cluster
    pgrep -x slurmctld >/dev/null || slurmctld
    pgrep -x slurmd >/dev/null || slurmd -N localhost
    wait_for 60 bash -c "sinfo -h -o %t | grep -q idle"
    srun -N1 hostname >/dev/null
    echo "Slurm is up: $(sinfo -h -o '%P %a %D %t')"
}

run() {
    local targets=("$@")
    [ ${#targets[@]} -gt 0 ] || targets=(results/figures/fig3/panel_d_summary.csv results/figures/fig4/panel_b_traversal_times.csv)
    rm -rf "$BASE/work" && mkdir -p "$BASE/work"
    cp -r "$REPO/Snakefile" "$REPO/workflow" "$REPO/config" "$BASE/work/"
    cd "$BASE/work"
    if [ -n "${SLURMTEST_STACK_FROM:-}" ]; then  # the files bench_sem_jobs.py's share_stack copies
        for f in sem/synthetic sem/bond_model.pkl benchmarks/sem_synthetic_stack.tsv benchmarks/sem_calibrate.tsv; do
            mkdir -p "results/$(dirname "$f")"
            cp -a "$SLURMTEST_STACK_FROM/results/$f" "results/$f"
        done
    fi
    local triggers=()  # a lent stack has no code record here: Snakemake's code trigger would rebuild it
    [ -z "${SLURMTEST_STACK_FROM:-}" ] || triggers=(--rerun-triggers mtime params input software-env)
    local configs=("${SLURMTEST_BASECONFIG:-config/smoke.yaml}")
    if [ -n "${SLURMTEST_CONFIG:-}" ]; then
        printf '%s' "$SLURMTEST_CONFIG" > extra.yaml
        configs+=(extra.yaml)
    fi
    local start_time; start_time=$(date -u +%Y-%m-%dT%H:%M:%S)
    timeout -s INT -k 30 "${SLURMTEST_TIMEOUT:-3600}" snakemake "${targets[@]}" --workflow-profile workflow/profiles/slurm "${triggers[@]}" \
        --configfile "${configs[@]}" \
        --default-resources slurm_account=root slurm_partition=debug \
        --slurm-init-seconds-before-status-checks 5
    sacct -X -P -S "$start_time" -o JobID,JobName,State,Elapsed,NCPUS,ReqMem
}

stop() {
    for pid in "$BASE"/run/slurmd.pid "$BASE"/run/slurmctld.pid "$BASE"/run/slurmdbd.pid; do
        [ -f "$pid" ] && kill "$(cat "$pid")" 2>/dev/null || true
    done
    pkill -x mariadbd 2>/dev/null || true
    pkill -x munged 2>/dev/null || true
    echo "stopped"
}

case "${1:-}" in
    start) start ;;
    run) shift; run "$@" ;;
    stop) stop ;;
    *) sed -n '2,23p' "$0"; exit 2 ;;
esac
