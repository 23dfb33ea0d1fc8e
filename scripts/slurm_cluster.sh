#!/bin/bash
# A one-node Slurm cluster on this machine, for the batch tests (docs/studies.md): munged with its own key and
# socket, slurmctld + slurmd (proctrack/linuxproc, task/none, no accounting), all state under one folder.
#   scripts/slurm_cluster.sh start DIR   (idempotent: a running cluster of DIR is reused)
#   scripts/slurm_cluster.sh stop DIR    (stops exactly the daemons it started, by their pid files)
#   scripts/slurm_cluster.sh env DIR     (prints export SLURM_CONF=...)
# Ports 16817/16818 on 127.0.0.1's host name (PAV_SLURM_PORT to move them).
set -euo pipefail
cmd="${1:?start|stop|env}"
D="$(mkdir -p "${2:?DIR}" && cd "$2" && pwd)"
PORT="${PAV_SLURM_PORT:-16817}"
HOST="$(hostname -s)"
CONF="$D/slurm.conf"

stop_pidfile() {  # stop_pidfile FILE: TERM the process, wait up to 10 s, then KILL
  local f="$1" pid
  [ -f "$f" ] || return 0
  pid="$(cat "$f" 2>/dev/null || true)"
  if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 1 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  fi
  rm -f "$f"
}

case "$cmd" in
  env) echo "export SLURM_CONF=$CONF"; exit 0 ;;
  stop)
    stop_pidfile "$D/slurmd.pid"
    stop_pidfile "$D/slurmctld.pid"
    stop_pidfile "$D/munged.pid"
    exit 0 ;;
  start) ;;
  *) echo "usage: $0 start|stop|env DIR" >&2; exit 2 ;;
esac

mkdir -p "$D/state" "$D/spool" "$D/log" "$D/munge"
chmod 700 "$D/munge"
if [ ! -f "$D/munge/munge.key" ]; then
  dd if=/dev/urandom of="$D/munge/munge.key" bs=1024 count=1 status=none
  chmod 400 "$D/munge/munge.key"
fi
if ! { [ -f "$D/munged.pid" ] && kill -0 "$(cat "$D/munged.pid")" 2>/dev/null; }; then
  munged --force --key-file="$D/munge/munge.key" --socket="$D/munge/munge.socket" \
         --pid-file="$D/munged.pid" --log-file="$D/log/munged.log" --seed-file="$D/munge/munge.seed"
fi
CPUS="$(nproc)"
MEM="$(awk '/MemTotal/ {print int($2 / 1024 / 2)}' /proc/meminfo)"
cat > "$CONF" <<CONF
ClusterName=pavtest
SlurmctldHost=$HOST(127.0.0.1)
SlurmctldPort=$PORT
SlurmdPort=$((PORT + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$D/munge/munge.socket
StateSaveLocation=$D/state
SlurmdSpoolDir=$D/spool
SlurmctldPidFile=$D/slurmctld.pid
SlurmdPidFile=$D/slurmd.pid
SlurmctldLogFile=$D/log/slurmctld.log
SlurmdLogFile=$D/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SwitchType=switch/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
KillWait=5
MinJobAge=300
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=$CPUS RealMemory=$MEM State=UNKNOWN
PartitionName=pav Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$CONF"
if ! { [ -f "$D/slurmctld.pid" ] && kill -0 "$(cat "$D/slurmctld.pid")" 2>/dev/null; }; then
  slurmctld -f "$CONF" -i
fi
if ! { [ -f "$D/slurmd.pid" ] && kill -0 "$(cat "$D/slurmd.pid")" 2>/dev/null; }; then
  slurmd -f "$CONF"
fi
for _ in $(seq 1 100); do
  state="$(sinfo -h -N -o '%t' 2>/dev/null | head -1 || true)"
  case "$state" in idle|mix|alloc) echo "slurm: node $HOST $state (SLURM_CONF=$CONF)"; exit 0 ;; esac
  sleep 0.3
done
echo "slurm: the node did not come up (state '${state:-none}'); logs in $D/log" >&2
tail -20 "$D/log/slurmctld.log" "$D/log/slurmd.log" >&2 || true
exit 1
