#!/usr/bin/env bash
# A one-node Slurm cluster for tests, no systemd and no cgroups: installs Debian's slurmctld,
# slurmd, slurm-client and munge if missing, starts munged, slurmctld and slurmd with a minimal
# slurm.conf in STATE (proctrack/linuxproc, task/none, select/cons_tres) and waits until the
# node is idle. `cluster.sh start STATE` prints `export SLURM_CONF=...` for eval;
# `cluster.sh stop STATE` stops the daemons by their pid files and waits until they have gone.
set -euo pipefail
action=$1
state=$(mkdir -p "$2" && cd "$2" && pwd)

# Sends SIGTERM and waits for each daemon to exit (slurmctld writes its state files while it
# stops, so removing STATE before it has gone races with it); SIGKILL after 30 s.
stop() {
  local pids=()
  for file in "$state"/slurmd.pid "$state"/slurmctld.pid "$state"/munged.pid; do
    [ -f "$file" ] || continue
    for pid in $(cat "$file"); do
      kill "$pid" 2>/dev/null && pids+=("$pid")
    done
  done
  for pid in "${pids[@]}"; do
    for _ in $(seq 300); do
      kill -0 "$pid" 2>/dev/null || continue 2
      sleep 0.1
    done
    echo "cluster.sh: pid $pid did not stop within 30 s; killing it" >&2
    kill -9 "$pid" 2>/dev/null || true
  done
}

if [ "$action" = stop ]; then
  stop
  exit 0
fi

if ! command -v slurmctld > /dev/null || ! command -v munged > /dev/null || ! command -v sbatch > /dev/null; then
  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
    slurmctld slurmd slurm-client munge >&2
fi
[ -s /etc/munge/munge.key ] || { mkdir -p /etc/munge; dd if=/dev/urandom of=/etc/munge/munge.key bs=128 count=1 2>/dev/null; }
chown munge:munge /etc/munge/munge.key && chmod 600 /etc/munge/munge.key
mkdir -p /run/munge /var/log/munge /var/lib/munge && chown munge:munge /run/munge /var/log/munge /var/lib/munge
# munged refuses to start as root; run it as its own user.
if ! munge -n > /dev/null 2>&1; then
  runuser -u munge -- munged < /dev/null > "$state/munged.out" 2>&1
  pgrep -u munge -x munged > "$state/munged.pid"
fi

node=$(hostname -s)
mkdir -p "$state/spool" "$state/save"
cat > "$state/slurm.conf" <<CONF
ClusterName=vibrobed-test
SlurmctldHost=$node
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$state/save
SlurmdSpoolDir=$state/spool
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/slurmctld.log
SlurmdLogFile=$state/slurmd.log
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
MailProg=/bin/true
JobCompType=jobcomp/none
$(slurmd -C | head -1) State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$state/slurm.conf
slurmctld -f "$SLURM_CONF" > "$state/slurmctld.out" 2>&1
slurmd -f "$SLURM_CONF" > "$state/slurmd.out" 2>&1
for _ in $(seq 60); do
  if sinfo -h -o %T 2>/dev/null | grep -qx idle; then
    echo "export SLURM_CONF=$SLURM_CONF"
    exit 0
  fi
  sleep 1
done
echo "cluster.sh: the node did not become idle within 60 s; sinfo says: $(sinfo 2>&1)" >&2
tail -n 20 "$state/slurmctld.log" "$state/slurmd.log" >&2 || true
stop
exit 1
