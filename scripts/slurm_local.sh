#!/usr/bin/env bash
# A one-node Slurm on this machine, for testing rac's `sweep --emit slurm` for real:
#   bash scripts/slurm_local.sh start     install (apt) and start munge, slurmctld and slurmd;
#                                         waits until `sinfo` shows the node idle
#   bash scripts/slurm_local.sh stop      stop the three daemons again
#   bash scripts/slurm_local.sh status    sinfo and squeue
# Idempotent: `start` on a running cluster only checks it. Debian's packages (slurm-wlm 22.05,
# munge), no network beyond the package registry.
#
# Files it writes outside the repository (and nothing else):
#   /etc/slurm/slurm.conf        this host as the one node (its real cores and memory), one
#                                partition `debug` (default, no time limit of its own), requeue
#                                allowed, proctrack/linuxproc and task/none (no cgroups needed)
#   /etc/slurm/cgroup.conf       empty (slurmd reads it even when cgroups are not used)
#   /etc/munge/munge.key         the munge key, made once by the package (left in place)
#   /var/spool/slurmctld, /var/spool/slurmd, /var/log/slurm   the daemons' state and logs
#   /run/munge                   munged's socket
set -euo pipefail

cmd=${1:-}
conf=/etc/slurm/slurm.conf

need_root() {
  [ "$(id -u)" -eq 0 ] || { echo "slurm_local.sh: run as root (it installs packages and starts daemons)" >&2; exit 2; }
}

install() {
  if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null || ! command -v munged >/dev/null; then
    echo "slurm_local.sh: installing slurm-wlm and munge"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null
  fi
}

write_conf() {
  local host cpus mem
  host=$(hostname -s)
  cpus=$(nproc)
  # RealMemory in MB, 95% of the total (slurmd refuses a node that claims more than it has).
  mem=$(awk '/MemTotal/ {printf "%d", $2 / 1024 * 0.95}' /proc/meminfo)
  mkdir -p /etc/slurm /var/spool/slurmctld /var/spool/slurmd /var/log/slurm
  chown -R slurm:slurm /var/spool/slurmctld /var/log/slurm 2>/dev/null || true
  cat > "$conf" <<EOF
# Written by rac's scripts/slurm_local.sh: a one-node cluster for tests.
ClusterName=rac-local
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
SlurmctldPidFile=/run/slurmctld.pid
SlurmdPidFile=/run/slurmd.pid
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobRequeue=1
KillWait=30
MinJobAge=600
# Requeued tasks may start again at once (the default holds them back 60 s or more).
SchedulerParameters=nohold_on_prolog_fail
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=$host CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
EOF
  echo "# rac-local: no cgroups (proctrack/linuxproc, task/none)" > /etc/slurm/cgroup.conf
}

start() {
  need_root
  install
  write_conf
  mkdir -p /run/munge && chown munge:munge /run/munge 2>/dev/null || true
  if ! pgrep -x munged >/dev/null; then
    [ -f /etc/munge/munge.key ] || { mungekey --create 2>/dev/null || /usr/sbin/create-munge-key -f; }
    chown munge:munge /etc/munge/munge.key 2>/dev/null || true
    chmod 400 /etc/munge/munge.key
    runuser -u munge -- /usr/sbin/munged --force
  fi
  pgrep -x slurmctld >/dev/null || slurmctld
  pgrep -x slurmd >/dev/null || slurmd
  for _ in $(seq 1 60); do
    state=$(sinfo -h -N -o '%T' 2>/dev/null | head -1)
    case "$state" in
      idle|mixed|allocated) echo "slurm_local.sh: node $(hostname -s) is $state"; return 0 ;;
      down*|drain*) scontrol update nodename="$(hostname -s)" state=resume 2>/dev/null || true ;;
    esac
    sleep 1
  done
  echo "slurm_local.sh: the node did not come up idle (sinfo: ${state:-nothing}); see /var/log/slurm/" >&2
  exit 1
}

stop() {
  need_root
  for d in slurmd slurmctld; do
    pkill -x "$d" 2>/dev/null || true
  done
  pkill -x munged 2>/dev/null || true
  for _ in $(seq 1 30); do
    pgrep -x slurmd >/dev/null || pgrep -x slurmctld >/dev/null || pgrep -x munged >/dev/null || { echo "slurm_local.sh: stopped"; return 0; }
    sleep 1
  done
  echo "slurm_local.sh: a daemon is still running (pgrep slurmd slurmctld munged)" >&2
  exit 1
}

case "$cmd" in
  start) start ;;
  stop) stop ;;
  status) sinfo; squeue ;;
  *) echo "usage: bash scripts/slurm_local.sh start|stop|status" >&2; exit 2 ;;
esac
