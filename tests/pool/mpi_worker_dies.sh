#!/usr/bin/env bash
# A worker rank dies (SIGKILL) in the middle of its task: the job must end
# non-zero and rank 0 must name the task and its rank.
#   mpi_worker_dies.sh MPIRUN_WITH_FLAGS... -- CHECK_BINARY DIR
set -uo pipefail
args=()
while [ "$1" != "--" ]; do args+=("$1"); shift; done
shift
check=$1 dir=$2
out=$("${args[@]}" "$check" die "$dir" 2>&1)
rc=$?
printf '%s\n' "$out"
if [ "$rc" -eq 0 ]; then echo "FAIL: the job exited 0 although a rank died"; exit 1; fi
if ! grep -q "victim on rank [12]" <<<"$out"; then
  echo "FAIL: no line names the task that was running on the dead rank (victim)"; exit 1
fi
echo "ok: exit $rc, the dead rank's task named"
