#!/usr/bin/env bash
# A single-node SLURM cluster on this machine, for tests/test_slurm.py (Debian's slurm-wlm and munge).
#
#   tests/slurm/cluster.sh start   install the packages if missing, start munged, slurmctld and slurmd
#   tests/slurm/cluster.sh stop    stop exactly the daemons that `start` started (by their process ids)
#
# No systemd: slurmctld and slurmd run in the foreground (-D) as background jobs of this script, munged
# daemonizes itself; their pids go to $STATE. The cluster's slurm.conf is written to /etc/slurm/slurm.conf
# (job steps started by srun inside jobs read it there); an existing one is saved and restored on stop.
# Needs root (as CI and the development machines run).
set -euo pipefail
STATE=${SQUEAL_SLURM_STATE:-/tmp/squeal-slurm}
CONF=/etc/slurm/slurm.conf

start() {
    if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
        echo "installing slurm-wlm and munge (Debian packages)"
        apt-get update -qq
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null
    fi
    rm -rf "$STATE/state" "$STATE/spool"
    mkdir -p "$STATE/state" "$STATE/spool"
    : > "$STATE/pids"
    # munge: a key, a socket directory and a log the munge user owns
    [ -s /etc/munge/munge.key ] || mungekey --create --keyfile=/etc/munge/munge.key
    chown munge:munge /etc/munge/munge.key && chmod 0400 /etc/munge/munge.key
    mkdir -p /run/munge /var/log/munge /var/lib/munge
    chown munge:munge /run/munge /var/log/munge /var/lib/munge
    [ -e /var/log/munge/munged.log ] && chown munge:munge /var/log/munge/munged.log
    if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
        runuser -u munge -- /usr/sbin/munged
        for _ in $(seq 50); do [ -s /run/munge/munged.pid ] && break; sleep 0.1; done
        echo "munged $(cat /run/munge/munged.pid)" >> "$STATE/pids"
    fi
    local host
    host=$(hostname)
    mkdir -p /etc/slurm
    if [ -e "$CONF" ] && [ ! -e "$STATE/slurm.conf.saved" ]; then cp "$CONF" "$STATE/slurm.conf.saved"; fi
    cat > "$CONF" <<EOF
# written by squeal-delay's tests/slurm/cluster.sh; restored on stop
ClusterName=squeal
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$STATE/state
SlurmdSpoolDir=$STATE/spool
SlurmctldPidFile=$STATE/slurmctld.pid
SlurmdPidFile=$STATE/slurmd.pid
SlurmctldLogFile=$STATE/slurmctld.log
SlurmdLogFile=$STATE/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
MpiDefault=none
ReturnToService=2
MinJobAge=3600
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=$host CPUs=$(nproc) RealMemory=4000 State=UNKNOWN
PartitionName=local Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
    slurmctld -D -i > "$STATE/slurmctld.out" 2>&1 &
    echo "slurmctld $!" >> "$STATE/pids"
    sleep 1
    slurmd -D > "$STATE/slurmd.out" 2>&1 &
    echo "slurmd $!" >> "$STATE/pids"
    for _ in $(seq 60); do
        if sinfo -h -o %T 2>/dev/null | grep -q idle; then
            echo "SLURM cluster up: $(sinfo -h -o '%P %D %T' | head -1)"
            return 0
        fi
        sleep 0.5
    done
    echo "SLURM did not come up; see $STATE/*.out and $STATE/*.log" >&2
    stop
    return 1
}

stop() {
    if [ -e "$STATE/pids" ]; then
        tac "$STATE/pids" | while read -r name pid; do
            kill "$pid" 2>/dev/null && echo "stopped $name ($pid)" || true
        done
        rm -f "$STATE/pids"
    fi
    if [ -e "$STATE/slurm.conf.saved" ]; then
        mv "$STATE/slurm.conf.saved" "$CONF"
    else
        rm -f "$CONF"
    fi
}

case "${1:-}" in
    start) start ;;
    stop) stop ;;
    *) echo "usage: $0 start|stop" >&2; exit 2 ;;
esac
