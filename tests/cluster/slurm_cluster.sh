#!/usr/bin/env bash
# A throw-away single-node Slurm cluster for tests (as root, no systemd):
# munged, slurmctld and slurmd with their state, logs and sockets under DIR.
#
#   tests/cluster/slurm_cluster.sh start DIR [PORT_BASE]   up and idle, or exit 1 with the logs
#   tests/cluster/slurm_cluster.sh stop DIR                stops the three daemons by their PID files
#   source DIR/env                                          SLURM_CONF for sbatch / srun / squeue
#
# The recipe and why each setting is there: ../shared/docs/CLUSTER.md (the
# cgroup plugins fail in containers; MinJobAge=4 keeps `sbatch --wait` from
# backing off to 32 s polls; two clusters on the same ports kill each other).
set -euo pipefail

usage() { echo "usage: slurm_cluster.sh start DIR [PORT_BASE] | stop DIR" >&2; exit 2; }
[[ $# -ge 2 ]] || usage
action="$1"
dir="$(mkdir -p "$2" && cd "$2" && pwd)"
port_base="${3:-$((17000 + RANDOM % 2000 * 2))}"

stop_cluster() {
  for daemon in slurmd slurmctld munged; do
    local pidfile="$dir/$daemon.pid"
    [[ -f "$pidfile" ]] || continue
    local pid
    pid="$(cat "$pidfile")"
    if kill "$pid" 2>/dev/null; then
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      kill -9 "$pid" 2>/dev/null || true
    fi
    rm -f "$pidfile"
  done
}

start_cluster() {
  for tool in munged slurmctld slurmd sinfo; do
    command -v "$tool" >/dev/null || { echo "slurm_cluster: $tool is not installed (apt-get install slurm-wlm munge)" >&2; exit 1; }
  done
  local host
  host="$(hostname -s)"
  mkdir -p "$dir/munge" "$dir/state" "$dir/spool"
  chmod 0711 "$dir/munge"
  # A fresh key per cluster: nothing outside DIR can talk to it.
  head -c 1024 /dev/urandom > "$dir/munge/munge.key"
  chmod 0400 "$dir/munge/munge.key"
  munged -f --socket="$dir/munge/munge.sock" --key-file="$dir/munge/munge.key" \
    --pid-file="$dir/munged.pid" --log-file="$dir/munged.log" --seed-file="$dir/munge/munge.seed"
  cat > "$dir/slurm.conf" <<EOF
ClusterName=wildocc-test
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.sock
SlurmctldPort=$port_base
SlurmdPort=$((port_base + 1))
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerParameters=batch_sched_delay=0
MinJobAge=4
KillWait=5
MailProg=/bin/true
ReturnToService=2
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=$(($(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 512)) State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
EOF
  echo "export SLURM_CONF=$dir/slurm.conf" > "$dir/env"
  export SLURM_CONF="$dir/slurm.conf"
  slurmctld -i
  slurmd
  for _ in $(seq 100); do
    if [[ "$(sinfo -h -o %T 2>/dev/null)" == idle ]]; then
      echo "slurm_cluster: up on $host, ports $port_base-$((port_base + 1)), SLURM_CONF=$dir/slurm.conf"
      return 0
    fi
    sleep 0.2
  done
  echo "slurm_cluster: the node did not come up idle in 20 s; logs:" >&2
  tail -n 20 "$dir"/*.log >&2 || true
  stop_cluster
  exit 1
}

case "$action" in
  start) start_cluster ;;
  stop) stop_cluster ;;
  *) usage ;;
esac
