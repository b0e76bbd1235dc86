#!/usr/bin/env bash
# A single-node Slurm cluster on this machine, for testing scripts/slurm_submit.sh against a real Slurm.
#
#   eval "$(scripts/slurm_local.sh start)"   # installs slurm-wlm and munge if missing, starts munged,
#                                            # slurmctld and slurmd; prints `export SLURM_CONF=...`
#   sbatch ... / squeue / sinfo              # with SLURM_CONF set as printed
#   scripts/slurm_local.sh stop              # stops the daemons it started
#   scripts/slurm_local.sh status            # exit 0 when the node is up
#
# Needs root (or sudo) to install and to run the daemons. Debian 12's Slurm 22.05. Everything lives in
# SLURM_LOCAL_DIR (default /tmp/scarasim-slurm): slurm.conf, state, spool, logs and pid files; the
# system's /etc/slurm is not touched. The node is this host (`hostname -s`, at 127.0.0.1) with 2 CPUs,
# one partition `debug`; proctrack/linuxproc and task/none, so no cgroups are needed.
# Only the daemons this script started are stopped (by their pid files); a munged that was already
# running is left alone.
set -euo pipefail
state="${SLURM_LOCAL_DIR:-/tmp/scarasim-slurm}"
conf="$state/slurm.conf"
sudo=""; [ "$(id -u)" -eq 0 ] || sudo="sudo"
log() { echo "slurm_local: $*" >&2; }

install_missing() {
  local packages=(slurmctld slurmd slurm-client munge) missing=() p
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  ((${#missing[@]})) || return 0
  log "installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  # The packages' own services are not started (this script starts what it needs, its own way).
  local policy=/usr/sbin/policy-rc.d added_policy=0
  if [ ! -e "$policy" ]; then
    printf '#!/bin/sh\nexit 101\n' | $sudo tee "$policy" >/dev/null && $sudo chmod +x "$policy" && added_policy=1
  fi
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  [ "$added_policy" -eq 0 ] || $sudo rm -f "$policy"
}

pid_alive() { [ -s "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; }

start_munge() {
  if munge -n </dev/null 2>/dev/null | unmunge >/dev/null 2>&1; then return 0; fi  # a munged is serving already
  if [ ! -s /etc/munge/munge.key ]; then
    log "creating /etc/munge/munge.key"
    if command -v mungekey >/dev/null; then $sudo mungekey --create --keyfile=/etc/munge/munge.key
    else $sudo dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none; fi
    $sudo chown munge:munge /etc/munge/munge.key
    $sudo chmod 0400 /etc/munge/munge.key
  fi
  $sudo mkdir -p /run/munge /var/lib/munge /var/log/munge
  $sudo chown munge:munge /run/munge /var/lib/munge /var/log/munge
  $sudo chmod 0755 /run/munge
  $sudo runuser -u munge -- /usr/sbin/munged
  touch "$state/munged.ours"
  local i
  for i in $(seq 1 50); do
    munge -n </dev/null 2>/dev/null | unmunge >/dev/null 2>&1 && return 0
    sleep 0.1
  done
  log "munged did not come up"; return 1
}

write_conf() {
  local host; host="$(hostname -s)"
  mkdir -p "$state/ctld" "$state/spool"
  cat >"$conf" <<EOF
# Written by scripts/slurm_local.sh: a single-node test cluster.
ClusterName=scarasim-local
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/spool
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/slurmctld.log
SlurmdLogFile=$state/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
SwitchType=switch/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/builtin
ReturnToService=2
MinJobAge=600
SlurmctldTimeout=30
SlurmdTimeout=30
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
}

node_up() {
  local s
  s="$(SLURM_CONF="$conf" sinfo -h -N -o %T 2>/dev/null | head -n1)" || return 1
  case "$s" in idle*|mix*|alloc*|completing*) return 0 ;; *) return 1 ;; esac
}

start() {
  install_missing
  mkdir -p "$state"
  start_munge
  write_conf
  if ! pid_alive "$state/slurmctld.pid"; then
    $sudo slurmctld -f "$conf"
  fi
  if ! pid_alive "$state/slurmd.pid"; then
    $sudo slurmd -f "$conf"
  fi
  local i
  for i in $(seq 1 100); do
    if node_up; then
      log "cluster up: node $(hostname -s), partition debug (logs in $state)"
      echo "export SLURM_CONF='$conf'"
      return 0
    fi
    sleep 0.2
  done
  log "the node did not come up; see $state/slurmctld.log and $state/slurmd.log"
  return 1
}

stop_pid() {  # the daemon of a pid file this script's start wrote, by its pid
  local file="$1" pid i
  pid_alive "$file" || { rm -f "$file"; return 0; }
  pid="$(cat "$file")"
  $sudo kill "$pid" 2>/dev/null || true
  for i in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  kill -0 "$pid" 2>/dev/null && $sudo kill -9 "$pid" 2>/dev/null || true
  rm -f "$file"
}

stop() {
  stop_pid "$state/slurmd.pid"
  stop_pid "$state/slurmctld.pid"
  if [ -e "$state/munged.ours" ]; then
    stop_pid /run/munge/munged.pid
    rm -f "$state/munged.ours"
  fi
  log "stopped"
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  status) node_up ;;
  *) echo "usage: $0 start|stop|status" >&2; exit 2 ;;
esac
