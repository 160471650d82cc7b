#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for running and testing eva's
# sweeps under a real scheduler (Debian's slurm-wlm and munge, installed by
# scripts/setup.sh):
#
#   scripts/slurm/local_cluster.sh start    # munged, slurmctld, slurmd; waits for the node
#   export SLURM_CONF=$(scripts/slurm/local_cluster.sh conf)
#   sbatch ... ; squeue ; sacct -c ...     # jobs (sacct -c: from the completion log)
#   scripts/slurm/local_cluster.sh status
#   scripts/slurm/local_cluster.sh stop     # ends exactly the daemons it started
#
# Everything lives in a state folder the script owns (EVA_SLURM_STATE,
# default out/slurm-local): the configuration (one node with this machine's
# CPUs and memory, proctrack/linuxproc, task/none, no accounting database:
# finished jobs are written to jobcomp.txt, which `sacct -c` reads), a munge
# key and socket of its own, spool folders, logs and PID files. Ports
# EVA_SLURM_PORT (default 16817) and the next one. Needs root (the daemons
# run as root, as on a test machine). `start` fails, printing the daemons'
# logs, if the node is not idle within EVA_SLURM_START_TIMEOUT seconds
# (default 60). Exit 0 on success, 1 on failure, 2 on bad usage.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
state="${EVA_SLURM_STATE:-$root/out/slurm-local}"
port="${EVA_SLURM_PORT:-16817}"
timeout_s="${EVA_SLURM_START_TIMEOUT:-60}"
conf="$state/slurm.conf"
daemons="slurmd slurmctld munged"  # The order in which they are stopped.

usage() {
  echo "usage: scripts/slurm/local_cluster.sh start|stop|status|conf" >&2
  exit 2
}
[ $# -eq 1 ] || usage

say() { echo "local_cluster: $*" >&2; }

# The PID a daemon wrote, if that process still runs.
running_pid() {
  local file="$state/$1.pid" pid
  [ -f "$file" ] || return 1
  pid="$(cat "$file" 2>/dev/null || true)"
  [[ "$pid" =~ ^[0-9]+$ ]] && kill -0 "$pid" 2>/dev/null && echo "$pid"
}

show_logs() {
  for d in munged slurmctld slurmd; do
    if [ -f "$state/$d.log" ]; then
      echo "---- $state/$d.log (last 30 lines)" >&2
      tail -n 30 "$state/$d.log" >&2
    fi
  done
}

write_config() {
  local node cpus memory_mb
  node="$(hostname -s)"
  cpus="$(nproc)"
  memory_mb="$(awk '/MemTotal/ {print int($2 / 1024 * 0.9)}' /proc/meminfo)"
  mkdir -p "$state/ctld" "$state/d"
  chmod 0700 "$state"
  cat > "$conf" << EOF
# Written by scripts/slurm/local_cluster.sh; rewritten on every start.
ClusterName=eva-local
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$state/munge.socket
StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/d
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/slurmctld.log
SlurmdLogFile=$state/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
DependencyParameters=kill_invalid_depend
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/filetxt
JobCompLoc=$state/jobcomp.txt
MinJobAge=600
SlurmctldTimeout=30
SlurmdTimeout=30
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$memory_mb State=UNKNOWN
PartitionName=debug Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
}

start() {
  if [ "$(id -u)" -ne 0 ]; then
    say "needs root (munged, slurmctld and slurmd run as root here)"
    exit 1
  fi
  for tool in munged slurmctld slurmd sinfo; do
    command -v "$tool" > /dev/null || {
      say "$tool is not installed (scripts/setup.sh installs slurm-wlm and munge)"
      exit 1
    }
  done
  for d in $daemons; do
    if pid="$(running_pid "$d")"; then
      say "$d already runs (pid $pid); stop the cluster first"
      exit 1
    fi
  done
  mkdir -p "$state"
  write_config
  if [ ! -f "$state/munge.key" ]; then
    dd if=/dev/urandom of="$state/munge.key" bs=1024 count=1 status=none
  fi
  chmod 0400 "$state/munge.key"
  munged --force --key-file="$state/munge.key" --socket="$state/munge.socket" \
    --pid-file="$state/munged.pid" --log-file="$state/munged.log" \
    --seed-file="$state/munge.seed" || {
    say "munged did not start"
    show_logs
    exit 1
  }
  # -c: no jobs from an earlier start; -i: ignore what state there is.
  SLURM_CONF="$conf" slurmctld -c -i -f "$conf" || {
    say "slurmctld did not start"
    show_logs
    exit 1
  }
  SLURM_CONF="$conf" slurmd -c -f "$conf" || {
    say "slurmd did not start"
    show_logs
    exit 1
  }
  local waited=0 node_state=""
  while [ "$waited" -lt "$timeout_s" ]; do
    node_state="$(SLURM_CONF="$conf" sinfo -h -o %t 2> /dev/null | head -n 1 || true)"
    if [ "$node_state" = "idle" ]; then
      say "up: one node, $(nproc) CPUs, partition debug (export SLURM_CONF=$conf)"
      return 0
    fi
    sleep 1
    waited=$((waited + 1))
  done
  say "the node is not idle after $timeout_s s (state '${node_state:-none}')"
  show_logs
  stop
  exit 1
}

stop() {
  local pid stopped=""
  for d in $daemons; do
    if pid="$(running_pid "$d")"; then
      kill "$pid"
      for _ in $(seq 1 100); do
        kill -0 "$pid" 2> /dev/null || break
        sleep 0.1
      done
      if kill -0 "$pid" 2> /dev/null; then
        kill -9 "$pid"
      fi
      stopped="$stopped $d($pid)"
    fi
    rm -f "$state/$d.pid"
  done
  say "stopped:${stopped:- nothing was running}"
}

status() {
  local any=1 pid
  for d in munged slurmctld slurmd; do
    if pid="$(running_pid "$d")"; then
      echo "$d: running (pid $pid)"
      any=0
    else
      echo "$d: not running"
    fi
  done
  if [ "$any" -eq 0 ] && [ -f "$conf" ]; then
    SLURM_CONF="$conf" sinfo 2>&1 || true
  fi
  return "$any"
}

case "$1" in
  start) start ;;
  stop) stop ;;
  status) status ;;
  conf) echo "$conf" ;;
  *) usage ;;
esac
