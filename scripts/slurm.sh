#!/usr/bin/env bash
# A single-node Slurm on this machine, for CI's round trip (scripts/slurm-roundtrip.sh):
# Debian's slurm-wlm and munge, one node with this machine's cores and memory, one
# partition. Everything it writes but the packages lives under $SLURM_STATE.
#   scripts/slurm.sh install  Debian's packages, if missing (CI runs it beside the build)
#   scripts/slurm.sh up     install if missing, write slurm.conf, start munged, slurmctld, slurmd
#   scripts/slurm.sh down   cancel every job, shut Slurm down, stop munged
# Clients need SLURM_CONF=$SLURM_STATE/slurm.conf (`up` prints it).
set -euo pipefail
STATE="${SLURM_STATE:-/tmp/gradcaps-slurm}"
CONF="$STATE/slurm.conf"
export SLURM_CONF="$CONF"
# Debian 12's versions (the round trip was verified with these).
SLURM_VERSION="22.05.8-4+deb12u3"

as_root() { if [ "$(id -u)" = 0 ]; then "$@"; else sudo "$@"; fi; }

install() {
  if command -v slurmctld >/dev/null && command -v slurmd >/dev/null && command -v munged >/dev/null; then return; fi
  local pkgs=(slurm-wlm munge)
  # The pinned version where the registry still has it, else the release's current one.
  if apt-cache policy slurm-wlm 2>/dev/null | grep -q "$SLURM_VERSION"; then pkgs=("slurm-wlm=$SLURM_VERSION" munge); fi
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${pkgs[@]}" >/dev/null ||
    { as_root apt-get update >/dev/null && as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends slurm-wlm munge >/dev/null; }
}

up() {
  install
  mkdir -p "$STATE"/{state,spool,log}
  local node cpus mem
  node="$(hostname -s)"
  cpus="$(nproc)"
  mem=$(( $(awk '/MemTotal/ {print int($2 / 1024)}' /proc/meminfo) - 1024 ))
  cat >"$CONF" <<CONF
ClusterName=gradcaps-ci
SlurmctldHost=$node
AuthType=auth/munge
SlurmUser=$(id -un)
StateSaveLocation=$STATE/state
SlurmdSpoolDir=$STATE/spool
SlurmctldPidFile=$STATE/slurmctld.pid
SlurmdPidFile=$STATE/slurmd.pid
SlurmctldLogFile=$STATE/log/slurmctld.log
SlurmdLogFile=$STATE/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
# Finished jobs stay visible to squeue for an hour (status reads their end state).
MinJobAge=3600
NodeName=$node CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=ci Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
  if ! pgrep -x munged >/dev/null; then
    [ -s /etc/munge/munge.key ] || as_root mungekey --create --keyfile /etc/munge/munge.key
    as_root mkdir -p /run/munge /var/log/munge /var/lib/munge
    as_root chown munge:munge /run/munge /var/log/munge /var/lib/munge /etc/munge/munge.key 2>/dev/null || true
    as_root runuser -u munge -- /usr/sbin/munged
  fi
  # A fresh cluster every time: whatever an earlier, interrupted round trip left
  # (daemons, job steps, saved jobs that would be requeued and hold the node) is
  # stopped and forgotten, so the node comes up idle with an empty queue.
  stop_daemons
  rm -rf "$STATE/state" "$STATE/spool"
  mkdir -p "$STATE"/{state,spool}
  slurmctld -f "$CONF" -c -i
  slurmd -f "$CONF" -c
  for _ in $(seq 1 60); do
    if sinfo -h -o %t 2>/dev/null | grep -qx idle; then
      echo "slurm: node $node idle ($cpus CPUs, $mem MiB); export SLURM_CONF=$CONF"
      return
    fi
    sleep 0.5
  done
  echo "slurm: the node did not come up idle; logs in $STATE/log" >&2
  sinfo >&2 || true
  squeue >&2 || true
  tail -n 20 "$STATE/log/slurmctld.log" "$STATE/log/slurmd.log" >&2 || true
  exit 1
}

# Stops slurmctld, slurmd and any job step still running, and waits until they are gone.
stop_daemons() {
  local names=(slurmctld slurmd slurmstepd)
  for name in "${names[@]}"; do pkill -x "$name" 2>/dev/null || true; done
  pkill -f "$STATE/spool/" 2>/dev/null || true
  for _ in $(seq 1 20); do
    local left=0
    for name in "${names[@]}"; do pgrep -r R,S,D -x "$name" >/dev/null && left=1; done
    [ "$left" = 0 ] && return
    sleep 0.5
  done
  for name in "${names[@]}"; do pkill -9 -x "$name" 2>/dev/null || true; done
  sleep 0.5
}

down() {
  scancel --user="$(id -un)" 2>/dev/null || true
  for _ in $(seq 1 20); do
    [ -z "$(squeue -h -t running,completing 2>/dev/null)" ] && break
    sleep 0.5
  done
  scontrol shutdown 2>/dev/null || true
  pkill -x slurmd 2>/dev/null || true
  as_root pkill -x munged 2>/dev/null || true
  echo "slurm: shut down"
}

case "${1:-}" in
  install) install ;;
  up) up ;;
  down) down ;;
  *) echo "usage: $0 install|up|down" >&2; exit 2 ;;
esac
