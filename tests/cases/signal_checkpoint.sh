#!/bin/bash
# A checkpoint on SIGTERM, and the restart from it (tests/cases/restart.cmake,
# case.restart_couette_sigterm): runs `talus ARGS` in OUT, sends SIGTERM to its ranks once the
# time series holds two steps, expects "Checkpoint written" and "Stopped by a signal" in the
# log and a checkpoint, restarts from it to the end, and checks that time_series.csv (column
# step), segregation.csv and tracked_grains.csv (column t) never repeat or go back; restarts
# from the same checkpoint again into the finished directory, which must drop the rows after
# the checkpoint's time and end with the same files.
# Usage: signal_checkpoint.sh "mpiexec ... talus" OUT talus-args...
set -u
launcher=$1 out=$2
shift 2
rm -rf "$out" && mkdir -p "$out"
# shellcheck disable=SC2086
$launcher "$@" -output_dir "$out" > "$out/stopped.log" 2>&1 &
pid=$!
for _ in $(seq 1200); do
  [ -f "$out/time_series.csv" ] && [ "$(wc -l < "$out/time_series.csv")" -ge 3 ] && break
  kill -0 $pid 2> /dev/null || break
  sleep 0.1
done
# As a batch system does (Slurm signals every task of the job step): SIGTERM to each rank,
# the children of mpiexec. (SIGTERM to mpiexec alone makes Open MPI kill the ranks; it forwards
# SIGUSR1, which Talus takes the same way.)
ranks=$(pgrep -P $pid)
[ -n "$ranks" ] || { echo "FAIL: the run ended before the signal"; cat "$out/stopped.log"; exit 1; }
# shellcheck disable=SC2086
kill -TERM $ranks
wait $pid
status=$?
[ $status -eq 0 ] || { cat "$out/stopped.log"; echo "FAIL: the signalled run exited with $status"; exit 1; }
cat "$out/stopped.log"
grep -q "Checkpoint written at step" "$out/stopped.log" || { echo "FAIL: no checkpoint written on SIGTERM"; exit 1; }
grep -q "Stopped by a signal" "$out/stopped.log" || { echo "FAIL: no stop message"; exit 1; }
[ -f "$out/checkpoint.h5" ] || { echo "FAIL: $out/checkpoint.h5 missing"; exit 1; }
cp "$out/checkpoint.h5" "$out/stopped.h5"
# shellcheck disable=SC2086
$launcher "$@" -output_dir "$out" -restart "$out/stopped.h5" > "$out/restarted.log" 2>&1
status=$?
cat "$out/restarted.log"
[ $status -eq 0 ] || { echo "FAIL: the restarted run failed ($status)"; exit 1; }
grep -q "^Done:" "$out/restarted.log" || { echo "FAIL: the restarted run did not finish"; exit 1; }
# Strictly increasing first-named column, every step of the time series present once.
check_increasing() {  # file column-number
  awk -F, -v c="$2" 'NR > 1 { if (NR > 2 && $c + 0 < last + 0) { print FILENAME ": row " NR " goes back"; bad = 1 } last = $c }
                     END { exit bad }' "$1"
}
check_increasing "$out/time_series.csv" 1 || exit 1
awk -F, 'NR > 1 && $1 != NR - 1 { print "time_series.csv: row " NR " is step " $1; bad = 1 } END { exit bad }' \
  "$out/time_series.csv" || exit 1
check_increasing "$out/tracked_grains.csv" 1 || exit 1
awk -F, 'NR > 2 && $1 + 0 <= last + 0 { print "segregation.csv: row " NR " repeats or goes back"; bad = 1 } { last = $1 }
         END { exit bad }' "$out/segregation.csv" || exit 1
# Restarted once more from the same checkpoint into the finished directory: the rows after the
# checkpoint's time are dropped first, so the files come out the same as after the first restart.
for f in time_series segregation tracked_grains; do cp "$out/$f.csv" "$out/$f.first.csv"; done
# shellcheck disable=SC2086
$launcher "$@" -output_dir "$out" -restart "$out/stopped.h5" > "$out/again.log" 2>&1 || { cat "$out/again.log"; echo "FAIL: second restart"; exit 1; }
grep "dropped" "$out/again.log"
grep -q "time_series.csv: dropped" "$out/again.log" || { echo "FAIL: no rows dropped on the second restart"; exit 1; }
for f in time_series segregation tracked_grains; do
  cmp "$out/$f.csv" "$out/$f.first.csv" || { echo "FAIL: $f.csv differs after the second restart"; exit 1; }
done
echo "PASS: checkpoint on SIGTERM, restart to the end, $(($(wc -l < "$out/time_series.csv") - 1)) steps once each"
