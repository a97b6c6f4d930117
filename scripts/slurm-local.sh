#!/usr/bin/env bash
# Starts a one-node Slurm cluster on this machine from Debian's packages (slurmctld, slurmd,
# munge), runs a small flexgrip sweep through it in the two ways docs/design.md describes, checks
# that both give the serial sweep's table, and stops the cluster again.
#
#   sudo bash scripts/slurm-local.sh [build/app/flexgrip] [sweep file]
#
#   1. a job array: each task solves its slice of the cases into a shared cache
#      (flexgrip sweep --slice $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT), and a job that
#      depends on the array gathers them into the table (every case from the cache);
#   2. one job of two tasks started by srun over PMIx: flexgrip's MPI build hands the cases out.
#
# Root only (the daemons run as root here); the packages are installed with apt-get when missing.
# Everything lives in a scratch folder (default /tmp/flexgrip-slurm, or $FLEXGRIP_SLURM_DIR).
set -euo pipefail

exe=$(realpath "${1:-build/app/flexgrip}")
sweep=$(realpath "${2:-$(dirname "$0")/../examples/sweep-slurm.toml}")
dir=${FLEXGRIP_SLURM_DIR:-/tmp/flexgrip-slurm}

if [ "$(id -u)" -ne 0 ]; then
  echo "slurm-local.sh: run as root (it starts slurmctld, slurmd and munged)" >&2
  exit 1
fi
if [ ! -x "$exe" ]; then
  echo "slurm-local.sh: $exe: no flexgrip executable (build it first, or give its path)" >&2
  exit 1
fi
if ! command -v slurmctld > /dev/null || ! command -v munged > /dev/null; then
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends slurm-wlm munge
fi

rm -rf "$dir"
mkdir -p "$dir"/{state,spool,log,cache,munge}
host=$(hostname -s)
cpus=$(nproc)
memory=$(awk '/MemTotal/ { print int($2 / 1024) - 512 }' /proc/meminfo)

# munge: the cluster's authentication, with a key of its own
mungekey --create --keyfile "$dir/munge/munge.key" --force > /dev/null
chmod 600 "$dir/munge/munge.key"
munged --force --key-file "$dir/munge/munge.key" --socket "$dir/munge/munge.socket" \
  --pid-file "$dir/munge/munged.pid" --log-file "$dir/log/munged.log" --seed-file "$dir/munge/seed"

cat > "$dir/slurm.conf" << EOF
ClusterName=flexgrip-local
SlurmctldHost=$host
SlurmUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldPort=6917
SlurmdPort=6918
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
JobCompType=jobcomp/none
NodeName=$host CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$dir/slurm.conf

stop() {
  scancel --quiet --user root 2> /dev/null || true
  for pid in "$dir/slurmd.pid" "$dir/slurmctld.pid" "$dir/munge/munged.pid"; do
    [ -f "$pid" ] && kill "$(cat "$pid")" 2> /dev/null || true
  done
}
trap stop EXIT

slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for _ in $(seq 60); do
  sinfo --noheader --states=idle 2> /dev/null | grep -q local && break
  sleep 1
done
sinfo

# the wait for a job: until squeue no longer lists it; its state from sacct-less scontrol
wait_for() {
  while squeue --noheader --jobs "$1" 2> /dev/null | grep -q .; do sleep 1; done
}

cd "$dir"
start=$(date +%s.%N)
# 1. a job array of two tasks, then the gathering job after both succeeded
array=$(sbatch --parsable --array=0-1 --ntasks=1 --cpus-per-task=1 --output="$dir/log/slice-%a.out" \
  --wrap "$exe --quiet sweep --sweep $sweep --threads 1 --cache-dir $dir/cache --slice \$SLURM_ARRAY_TASK_ID/\$SLURM_ARRAY_TASK_COUNT")
gather=$(sbatch --parsable --dependency=afterok:"$array" --ntasks=1 --output="$dir/log/gather.out" \
  --wrap "$exe --quiet --out $dir/array-out sweep --sweep $sweep --cache-dir $dir/cache")
wait_for "$array"
wait_for "$gather"
array_seconds=$(echo "$(date +%s.%N) - $start" | bc)
cat "$dir"/log/slice-*.out
head -3 "$dir/log/gather.out"

# 2. two MPI tasks started by srun (PMIx); a fresh cache so that every case is solved under MPI
start=$(date +%s.%N)
mpi=$(sbatch --parsable --ntasks=2 --cpus-per-task=1 --output="$dir/log/mpi.out" \
  --wrap "srun --mpi=pmix $exe --quiet --out $dir/mpi-out sweep --sweep $sweep --no-cache --cache-dir $dir/cache-mpi")
wait_for "$mpi"
mpi_seconds=$(echo "$(date +%s.%N) - $start" | bc)
head -3 "$dir/log/mpi.out"

# the serial sweep, outside Slurm, for the comparison
"$exe" --quiet --out "$dir/serial-out" sweep --sweep "$sweep" --no-cache --threads 1 --cache-dir "$dir/cache-serial" > /dev/null

status=0
for run in array mpi; do
  if cmp -s "$dir/$run-out/sweep.csv" "$dir/serial-out/sweep.csv"; then
    echo "slurm-local.sh: the $run run's table equals the serial sweep's"
  else
    echo "slurm-local.sh: the $run run's table differs from the serial sweep's (or is missing): see $dir/log" >&2
    status=1
  fi
done
printf 'slurm-local.sh: job array + gather %.1f s, srun MPI (2 tasks) %.1f s, on %s (%s CPUs)\n' "$array_seconds" "$mpi_seconds" "$host" "$cpus"
exit $status
