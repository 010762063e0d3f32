#!/usr/bin/env bash
# `shakebox study` under the real mpirun (1 master + 2 workers) against the
# serial run of the same small study (2 packings, 4 runs of 120 grains).
#   study_mpi.sh MODE MPIRUN_WITH_FLAGS... NUMPROC_FLAG -- SHAKEBOX DIR
# MODE serial:  the serial reference, DIR/serial (a ctest fixture).
#      same:    -np 3: results.csv and summary.csv byte for byte, every
#               trajectory (h5diff) as the serial run's; each job run once,
#               on a worker rank (cache/ranks.tsv).
#      dies:    a worker is killed (SIGKILL) while its run is shaking, past a
#               checkpoint: non-zero exit naming the run and its rank; the
#               same command again resumes it from its checkpoint and ends
#               with the serial run's results, each job run once in all.
#      single:  -np 1 (rank 0 runs the one job left itself) and the refusals:
#               --jobs with mpirun, a cache no rank can write, --ranks
#               without --plan; --plan --ranks N.
set -uo pipefail
mode=$1
shift
mpirun=()
while [ "$1" != "--" ]; do mpirun+=("$1"); shift; done
shift
shakebox=$1 dir=$2
here=$(cd "$(dirname "$0")" && pwd)
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
mpi() {  # mpi NP COMMAND...
  local np=$1
  shift
  "${mpirun[@]}" "$np" "$@"
}

same_results() {  # same_results OUT: OUT's results against the serial run's
  local out=$1 f
  for f in results.csv summary.csv; do
    cmp -s "$dir/serial/$f" "$out/$f" || { fail "$out/$f differs from the serial run's"; diff "$dir/serial/$f" "$out/$f" | head -5; }
  done
  local n=0
  for f in "$dir"/serial/cache/*.h5; do
    n=$((n + 1))
    h5diff -q "$f" "$out/cache/$(basename "$f")" >/dev/null 2>&1 || fail "$(basename "$f") differs from the serial run's (h5diff)"
  done
  [ "$n" -eq 6 ] || fail "the serial cache holds $n trajectories, not 6"
}

once_each() {  # once_each OUT: ranks.tsv names every job once, ok, on a worker
  local tsv=$1/cache/ranks.tsv
  [ -f "$tsv" ] || { fail "no $tsv"; return; }
  local rows distinct bad
  rows=$(tail -n +2 "$tsv" | wc -l)
  distinct=$(tail -n +2 "$tsv" | cut -f1 | sort -u | wc -l)
  bad=$(tail -n +2 "$tsv" | awk -F'\t' -v want="$2" '$2 != "ok" || $3 !~ want' | wc -l)
  [ "$rows" -eq 6 ] && [ "$distinct" -eq 6 ] || fail "$tsv: $rows rows for $distinct jobs, not 6 once each"
  [ "$bad" -eq 0 ] || { fail "$tsv: $bad jobs not ok or not on ranks $2"; cat "$tsv"; }
}

case $mode in
serial)
  rm -rf "$dir"
  mkdir -p "$dir"
  cp "$here/study_mpi.toml" "$dir/study.toml"
  "$shakebox" study "$dir/study.toml" -o "$dir/serial" --jobs 1 >"$dir/serial.log" 2>&1 ||
    { cat "$dir/serial.log"; fail "the serial run failed"; }
  ;;
same)
  rm -rf "$dir/mpi"
  mpi 3 "$shakebox" study "$dir/study.toml" -o "$dir/mpi" >"$dir/mpi.log" 2>&1
  rc=$?
  cat "$dir/mpi.log"
  [ "$rc" -eq 0 ] || fail "mpirun -np 3 shakebox study exited $rc"
  grep -q "on 3 MPI ranks" "$dir/mpi.log" || fail "the log does not say it runs on 3 ranks"
  same_results "$dir/mpi"
  once_each "$dir/mpi" '^[12]$'
  ;;
dies)
  out=$dir/dies
  rm -rf "$out"
  # mpirun itself in the background (not through a function: $! would be a
  # subshell), so that its children are the ranks.
  "${mpirun[@]}" 3 "$shakebox" study "$dir/study.toml" -o "$out" >"$dir/dies1.log" 2>&1 &
  launcher=$!
  # A run shaking past a checkpoint later than the first (saved as shaking
  # starts; then one every 0.05 s of wall time, each a new file renamed into
  # place): the worker that holds its trajectory open is the victim. Looked
  # for without pause: on an idle machine a run of this study shakes for
  # well under a second.
  checkpoint="" victim="" first_inode=""
  for _ in $(seq 3000); do
    if [ -z "$victim" ]; then
      for c in "$out"/cache/frequency_hz=*.partial.checkpoint; do  # a run, not a packing
        [ -f "$c" ] || continue
        for p in $(pgrep -P "$launcher"); do
          ls -l "/proc/$p/fd" 2>/dev/null | grep -qF "${c%.checkpoint}" && checkpoint=$c victim=$p
        done
        [ -n "$victim" ] && first_inode=$(stat -c %i "$c" 2>/dev/null) && break
      done
    elif ! ls -l "/proc/$victim/fd" 2>/dev/null | grep -qF "${checkpoint%.checkpoint}"; then
      checkpoint="" victim=""  # that run ended first: look for the next
    elif [ "$(stat -c %i "$checkpoint" 2>/dev/null)" != "$first_inode" ]; then
      break  # a later checkpoint is in place
    fi
    sleep 0.01
  done
  if [ -n "$victim" ] && [ "$(stat -c %i "$checkpoint" 2>/dev/null)" = "$first_inode" ]; then
    victim=""  # never past its first checkpoint
  fi
  partial=${checkpoint%.checkpoint}
  if [ -z "$checkpoint" ] || [ -z "$victim" ]; then
    fail "found no worker shaking a run past its checkpoint to kill (${checkpoint:-no checkpoint})"
    kill "$launcher"
    wait "$launcher"
  else
    job=$(basename "$partial" | sed -E 's/-[0-9a-f]{16}\.h5\.partial$//')
    echo "killing pid $victim (rank $(tr '\0' '\n' <"/proc/$victim/environ" | sed -n 's/^OMPI_COMM_WORLD_RANK=//p')) while it runs $job"
    kill -KILL "$victim"
  fi
  wait "$launcher"
  rc=$?
  cat "$dir/dies1.log"
  [ "$rc" -ne 0 ] || fail "the study exited 0 although a worker was killed"
  [ -n "${job:-}" ] && { grep -q "while these tasks ran: .*$job on rank [12]" "$dir/dies1.log" || fail "no line names $job and its rank as the run was stopped"; }
  [ -f "$out/results.csv" ] && fail "results.csv was written although a run was lost"
  echo "--- the same command again"
  mpi 3 "$shakebox" study "$dir/study.toml" -o "$out" >"$dir/dies2.log" 2>&1
  rc=$?
  cat "$dir/dies2.log"
  [ "$rc" -eq 0 ] || fail "the second invocation exited $rc"
  [ -n "${job:-}" ] && { grep -E "finished $job in .*resumed from its checkpoint" "$dir/dies2.log" >/dev/null || fail "$job was not resumed from its checkpoint"; }
  same_results "$out"
  once_each "$out" '^[12]$'
  ;;
single)
  out=$dir/single
  rm -rf "$out"
  mkdir -p "$out"
  cp -r "$dir/serial/cache" "$out/cache"
  rm -f "$out"/cache/ranks.tsv "$out"/cache/speed.tsv
  last=$(ls "$out"/cache/*.h5 | grep -v packing | tail -1)
  rm "$last"
  mpi 1 "$shakebox" study "$dir/study.toml" -o "$out" >"$dir/single.log" 2>&1
  rc=$?
  cat "$dir/single.log"
  [ "$rc" -eq 0 ] || fail "-np 1 exited $rc"
  grep -q "on 1 MPI rank" "$dir/single.log" || fail "-np 1 does not say that rank 0 runs the jobs"
  [ "$(tail -n +2 "$out/cache/ranks.tsv" | cut -f1,3 | tr '\t' ' ')" = "$(basename "$last" | sed -E 's/-[0-9a-f]{16}\.h5$//') 0" ] ||
    fail "-np 1: ranks.tsv should name the one job left, on rank 0"
  for f in results.csv summary.csv; do cmp -s "$dir/serial/$f" "$out/$f" || fail "-np 1: $f differs"; done
  h5diff -q "$dir/serial/cache/$(basename "$last")" "$last" >/dev/null || fail "-np 1: $(basename "$last") differs (h5diff)"

  echo "--- --jobs under mpirun"
  out2=$(mpi 3 "$shakebox" study "$dir/study.toml" -o "$dir/jobs" --jobs 2 2>&1)
  rc=$?
  echo "$out2"
  [ "$rc" -eq 2 ] || fail "--jobs under mpirun exited $rc, not 2"
  [ "$(grep -c "error: --jobs 2 is for one machine" <<<"$out2")" -eq 1 ] || fail "--jobs under mpirun: not one clear error line"
  [ -e "$dir/jobs" ] && fail "--jobs under mpirun wrote $dir/jobs"

  echo "--- a cache folder no rank can write (root ignores modes: a link into /proc)"
  rm -rf "$dir/unwritable"
  mkdir -p "$dir/unwritable"
  ln -s /proc "$dir/unwritable/cache"
  out2=$(mpi 3 "$shakebox" study "$dir/study.toml" -o "$dir/unwritable" 2>&1)
  rc=$?
  echo "$out2"
  [ "$rc" -eq 2 ] || fail "an unwritable cache exited $rc, not 2"
  for r in 0 1 2; do
    grep -q "rank $r (host .*) cannot write the cache folder" <<<"$out2" || fail "rank $r did not say it cannot write the cache"
  done
  grep -q "start " <<<"$out2" && fail "a job started although the cache is not writable"
  [ -e "$dir/unwritable/results.csv" ] && fail "results.csv written with an unwritable cache"

  echo "--- --plan --ranks"
  out2=$("$shakebox" study "$dir/study.toml" -o "$dir/plan" --plan --ranks 3 2>&1)
  rc=$?
  echo "$out2"
  [ "$rc" -eq 0 ] || fail "--plan --ranks 3 exited $rc"
  grep -q "on 3 MPI rank(s), 2 running jobs" <<<"$out2" || fail "--plan --ranks 3: no prediction for 3 ranks"
  grep -qE "predicted makespan [0-9:]+ \([0-9.e+]+ particle-steps\), [0-9.]+ x the ideal total/2" <<<"$out2" ||
    fail "--plan --ranks 3: no makespan against the ideal"
  out2=$("$shakebox" study "$dir/study.toml" -o "$dir/plan" --ranks 3 2>&1)
  rc=$?
  [ "$rc" -eq 2 ] && grep -q "needs --plan" <<<"$out2" || fail "--ranks without --plan: exit $rc, $out2"
  ;;
*)
  echo "usage: study_mpi.sh serial|same|dies|single MPIRUN... -- SHAKEBOX DIR"
  exit 2
  ;;
esac
if [ "$failures" -ne 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "ok: $mode"
