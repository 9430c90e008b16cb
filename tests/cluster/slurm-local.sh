#!/usr/bin/env bash
# A throw-away single-node Slurm for the tests: munged, slurmctld and slurmd
# on localhost with their own key, sockets, ports and state under DIR.
#
#   tests/cluster/slurm-local.sh start DIR   # exit 0: running (SLURM_CONF=DIR/slurm.conf); 77: cannot start here
#   tests/cluster/slurm-local.sh stop DIR    # stops the daemons it started (by their pid files)
set -uo pipefail
action=${1:?start|stop}
dir=${2:?DIR}

skip() { echo "skip: $*"; exit 77; }

stop() {
  for d in slurmd slurmctld munged; do
    [ -f "$dir/$d.pid" ] && kill "$(cat "$dir/$d.pid")" 2>/dev/null
  done
  sleep 0.5
  for d in slurmd slurmctld munged; do
    [ -f "$dir/$d.pid" ] && kill -9 "$(cat "$dir/$d.pid")" 2>/dev/null
    rm -f "$dir/$d.pid"
  done
  return 0
}

if [ "$action" = stop ]; then stop; exit 0; fi

for c in munged slurmctld slurmd sbatch sinfo; do
  command -v "$c" >/dev/null || [ -x "/usr/sbin/$c" ] || skip "$c is not installed (Debian: slurmctld slurmd slurm-client munge)"
done
[ "$(id -u)" -eq 0 ] || skip "slurmd must run as root to start jobs (this test runs as $(id -un))"
PATH=$PATH:/usr/sbin
mkdir -p "$dir/state" "$dir/spool" "$dir/munge"
chmod 700 "$dir/munge"
dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$dir/munge/munge.key"
munged --force --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.sock" \
  --pid-file="$dir/munged.pid" --log-file="$dir/munged.log" --seed-file="$dir/munge/seed" \
  || skip "munged does not start: $(tail -3 "$dir/munged.log" 2>/dev/null)"

# Ports from the process id, so that two test runs do not collide.
base=$(( 20000 + ($$ % 20000) ))
cpus=$(nproc)
cat > "$dir/slurm.conf" <<CONF
ClusterName=vidxtest
SlurmctldHost=localhost
SlurmctldPort=$base
SlurmdPort=$((base + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.sock
CredType=cred/munge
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
JobCompType=jobcomp/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
SlurmctldTimeout=30
SlurmdTimeout=30
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP OverSubscribe=YES
CONF
export SLURM_CONF=$dir/slurm.conf
slurmctld -c -i || { stop; skip "slurmctld does not start: $(tail -5 "$dir/slurmctld.log" 2>/dev/null)"; }
slurmd -N localhost || { stop; skip "slurmd does not start: $(tail -5 "$dir/slurmd.log" 2>/dev/null)"; }
for _ in $(seq 1 60); do
  if sinfo -h -N -o '%T' 2>/dev/null | grep -Eq '^(idle|mixed|allocated)'; then
    echo "slurm: up (SLURM_CONF=$SLURM_CONF)"
    exit 0
  fi
  sleep 0.5
done
state=$(sinfo -h -N -o '%T %E' 2>&1)
stop
skip "the node did not come up within 30 s ($state): $(tail -3 "$dir/slurmd.log" 2>/dev/null)"
