#!/bin/bash
# A real Slurm test on one machine (as root, Debian 12): installs slurm-wlm and munge if missing,
# writes a single-node slurm.conf for this host in a temporary folder, starts munged, slurmctld
# and slurmd (private socket, ports and state folder), submits two split renders with
# scripts/slurm/submit.sh (4 array tasks + the dependent merge job each: the fourier integrator's
# coefficient buffer and the spectral integrator's RGB film), waits, checks that each merged image
# equals the single-process render bit for bit (hydra-fourier compare --exact), and stops the
# daemons it started. Exit status 0 when both match.
#
#   bash scripts/slurm/test_local_cluster.sh [path/to/hydra-fourier]     (default ./build/tools/hydra-fourier)
# Environment: HF_SLURM_KEEP=1 keeps the temporary folder (configuration, logs, images).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
exe="${1:-$root/${HF_BUILD_DIR:-build}/tools/hydra-fourier}"
[[ -x "$exe" ]] || { echo "test_local_cluster: $exe not built (bash scripts/build.sh)" >&2; exit 1; }
exe="$(cd "$(dirname "$exe")" && pwd)/$(basename "$exe")"
[[ $(id -u) == 0 ]] || { echo "test_local_cluster: needs root (it installs packages and starts slurmd)" >&2; exit 1; }
t0=$(date +%s)

if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  echo "== installing slurm-wlm and munge (Debian packages)"
  # No service is started by the packages' scripts (policy-rc.d), only the daemons started below.
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends slurm-wlm munge >/dev/null
fi

work=$(mktemp -d -t hydra-fourier-slurm.XXXXXX)
chmod 755 "$work"
pids=()
cleanup() {
  local status=$?
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
  if (( status != 0 )); then
    echo "== test_local_cluster FAILED; logs:" >&2
    for f in "$work"/*.log "$work"/munge/munged.log "$work"/run/*/*.parts/*.log; do
      [[ -f "$f" ]] && { echo "--- $f" >&2; tail -20 "$f" >&2; }
    done
  fi
  if [[ "${HF_SLURM_KEEP:-}" == 1 ]]; then echo "kept $work"; else rm -rf "$work"; fi
  exit $status
}
trap cleanup EXIT

echo "== munged (private key and socket in $work/munge)"
mkdir -p "$work/munge" "$work/munge-key"
chown munge:munge "$work/munge" "$work/munge-key"
chmod 755 "$work/munge"
chmod 700 "$work/munge-key"
runuser -u munge -- mungekey --create --keyfile="$work/munge-key/munge.key"
runuser -u munge -- munged --socket="$work/munge/munge.socket" --key-file="$work/munge-key/munge.key" \
  --pid-file="$work/munge/munged.pid" --log-file="$work/munge/munged.log" --seed-file="$work/munge-key/munged.seed"
for _ in $(seq 50); do [[ -s "$work/munge/munged.pid" ]] && break; sleep 0.1; done
pids+=("$(cat "$work/munge/munged.pid")")
munge --socket="$work/munge/munge.socket" -n | unmunge --socket="$work/munge/munge.socket" >/dev/null

host=$(hostname -s)
node=$(slurmd -C | head -1)  # "NodeName=<host> CPUs=... RealMemory=..."
# Two free ports on this machine for the controller and the node daemon.
free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
for _ in $(seq 100); do
  port=$(( 20000 + RANDOM % 20000 ))
  free "$port" && free $((port + 1)) && break
done
mkdir -p "$work/state" "$work/spool" "$work/run"
cat > "$work/slurm.conf" <<CONF
ClusterName=hflocal
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$work/munge/munge.socket
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$work/slurm.conf"

echo "== slurmctld and slurmd ($host, ports $port/$((port + 1)))"
slurmctld -D -i -f "$SLURM_CONF" >"$work/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" >"$work/slurmd.out" 2>&1 &
pids+=($!)
for i in $(seq 120); do
  state=$(sinfo -h -N -o '%T' 2>/dev/null | head -1 || true)
  [[ "$state" == idle* ]] && break
  (( i == 120 )) && { echo "the node did not become idle (state '$state')" >&2; exit 1; }
  sleep 0.5
done
echo "node $host: $state"

# Two renders, each split into 4 array tasks and merged, against one process.
scene="$root/scenes/fourier/scene2_peaks.xml"
status=0
run_case() {
  local name=$1; shift
  local dir="$work/run/$name"
  mkdir -p "$dir"
  echo "== $name: single process"
  "$exe" "$@" -spp 64 -out "$dir/single.exr" --quiet
  echo "== $name: Slurm, 4 array tasks + merge"
  bash "$here/submit.sh" -n 4 -spp 64 -out "$dir/split.exr" --exe "$exe" --wait -- "$@"
  echo "== $name: compare"
  if "$exe" compare "$dir/single.exr" "$dir/split.exr" --exact; then
    echo "$name: the merged image equals the single-process render bit for bit"
  else
    echo "$name: MISMATCH" >&2
    status=1
  fi
  if [[ -f "$dir/single.coeffs.exr" ]]; then
    "$exe" compare "$dir/single.coeffs.exr" "$dir/split.coeffs.exr" --exact || status=1
  fi
}
run_case fourier -in "$scene" -integrator fourier -D write_coefficients=true -D color=series -width 96 -height 64
run_case spectral -in "$scene" -integrator spectral -width 96 -height 64
echo "== test_local_cluster: $( ((status == 0)) && echo passed || echo FAILED ) in $(( $(date +%s) - t0 )) s"
exit $status
