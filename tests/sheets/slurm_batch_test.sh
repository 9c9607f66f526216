#!/usr/bin/env bash
# Opt-in end-to-end test of scripts/slurm-batch.sbatch: starts a single-node
# Slurm (slurmctld + slurmd, Debian package slurm-wlm) and its own munged on
# localhost, all inside a temporary folder and on non-default ports, submits a
# batch as a 3-task job array, waits for it, and checks that every image equals
# (byte for byte) the same batch rendered locally in one process.
#
#   CURVETRACE_SLURM_TEST=1 ctest -R slurm_batch_test --output-on-failure
#   CURVETRACE_SLURM_TEST=1 tests/sheets/slurm_batch_test.sh build/curvetrace .
#
# Needs: apt-get install slurm-wlm munge (slurmctld, slurmd, sbatch, munged, mungekey),
# and root, because slurmd starts job steps as the submitting user. Without
# CURVETRACE_SLURM_TEST=1 it exits 77, which CTest reports as skipped.
set -euo pipefail

if [ "${CURVETRACE_SLURM_TEST:-0}" != "1" ]; then
  echo "slurm_batch_test: skipped (set CURVETRACE_SLURM_TEST=1 to run it)"
  exit 77
fi
exe="$(realpath "${1:?usage: slurm_batch_test.sh CURVETRACE_EXE SOURCE_DIR}")"
src="$(realpath "${2:?usage: slurm_batch_test.sh CURVETRACE_EXE SOURCE_DIR}")"
for tool in slurmctld slurmd sbatch sinfo scontrol munged mungekey; do
  command -v "$tool" >/dev/null || { echo "slurm_batch_test: $tool not found; apt-get install slurm-wlm munge" >&2; exit 1; }
done
if [ "$(id -u)" != 0 ]; then
  echo "slurm_batch_test: needs root (slurmd runs job steps as the submitting user)" >&2
  exit 1
fi

dir="$(mktemp -d /tmp/ct-slurm-test.XXXXXX)"
pids=()
cleanup() {
  local status=$?
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  if [ "$status" = 0 ]; then rm -rf "$dir"; else echo "slurm_batch_test: logs kept in $dir" >&2; fi
}
trap cleanup EXIT

host="$(hostname -s)"
ncpu="$(nproc)"
mkdir -p "$dir/munge" "$dir/state" "$dir/spool" "$dir/work"
chmod 0711 "$dir/munge"

# munge: a private key and socket, so the system's munge (if any) is left alone.
mungekey --create --keyfile="$dir/munge/munge.key"
chmod 0600 "$dir/munge/munge.key"
munged -F --force --socket="$dir/munge/munge.socket" --key-file="$dir/munge/munge.key" \
  --pid-file="$dir/munge/munged.pid" --seed-file="$dir/munge/munged.seed" \
  --log-file="$dir/munge/munged.log" >"$dir/munge/munged.stdout" 2>&1 &
pids+=("$!")
for _ in $(seq 50); do [ -S "$dir/munge/munge.socket" ] && break; sleep 0.1; done

cat >"$dir/slurm.conf" <<CONF
ClusterName=curvetrace-test
SlurmctldHost=$host
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
NodeName=$host NodeAddr=127.0.0.1 CPUs=$ncpu State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$dir/slurm.conf"

slurmctld -D -i -f "$SLURM_CONF" >"$dir/slurmctld.stdout" 2>&1 &
pids+=("$!")
slurmd -D -f "$SLURM_CONF" -N "$host" >"$dir/slurmd.stdout" 2>&1 &
pids+=("$!")
state=""
for _ in $(seq 120); do
  state="$(sinfo -h -N -o %T 2>/dev/null | head -1 || true)"
  [ "$state" = idle ] && break
  sleep 0.5
done
if [ "$state" != idle ]; then
  echo "slurm_batch_test: the node did not become idle (state '$state'); see $dir/*.log" >&2
  exit 1
fi

inputs=("$src/scenes/lagrange_vs_bezier.json" "$src/scenes/natural_spline.json"
        "$src/scenes/hermite_tangents.json" "$src/scenes/uniform_bspline.json"
        "$src/scenes/sheets/boundaries.json")
args="--res 48x32 --spp 2"

# shellcheck disable=SC2086
"$exe" batch "${inputs[@]}" --out-dir "$dir/local" $args -q

export CURVETRACE="$exe" CT_OUT_DIR="$dir/slurm" CT_BATCH_ARGS="$args"
sbatch --wait --array=0-2 --cpus-per-task=1 --chdir="$dir/work" --output="$dir/task-%a.out" \
  "$src/scripts/slurm-batch.sbatch" "${inputs[@]}"

fail=0
count=0
for f in "$dir/local"/*; do
  name="$(basename "$f")"
  case "$name" in manifest*) continue ;; esac
  count=$((count + 1))
  if ! cmp -s "$f" "$dir/slurm/$name"; then
    echo "slurm_batch_test: $name differs between the local and the Slurm batch" >&2
    fail=1
  fi
done
for i in 0 1 2; do
  [ -f "$dir/slurm/manifest-$i-of-3.json" ] || { echo "slurm_batch_test: task $i wrote no manifest" >&2; fail=1; }
done
[ "$count" = "${#inputs[@]}" ] || { echo "slurm_batch_test: expected ${#inputs[@]} images, got $count" >&2; fail=1; }
for i in 0 1 2; do sed 's/^/  task '"$i"': /' "$dir/task-$i.out"; done
[ "$fail" = 0 ] && echo "slurm_batch_test: $count images from 3 array tasks equal the local batch"
exit "$fail"
