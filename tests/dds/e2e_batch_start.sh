#!/usr/bin/env bash
# A batch sim's start, as a reader sees it (docs/dds.md, "A batch run's first sample"):
#  1. a recorder (sightline-echo --csv) that is running when a batch --dds sim starts gets every
#     row, with no flag on either side: RUNS runs, each CSV equal to the sim's byte for byte, and
#     the echo says nothing of a missed start;
#  2. a recorder that joins a real-time run late says on stderr which step and time it starts
#     at, and its CSV starts there.
# Usage: e2e_batch_start.sh SIM ECHO [RUNS]
SIM=$1 ECHO=$2 RUNS=${3:-5}
source "$(dirname "$0")/e2e_lib.sh"
ROWS=5001   # 1 s at dt = 0.2 ms: the sim writes it in well under the time discovery takes

for run in $(seq 1 "$RUNS"); do
  "$ECHO" --domain "$DOMAIN" --vehicle "$VEHICLE" --count "$ROWS" --timeout 60 --csv "$WORK/echo$run.csv" \
    2>"$WORK/echo$run.err" &
  ECHO_PID=$!; PIDS+=("$ECHO_PID")
  # The echo's reader exists once it says it records (a condition, not a time).
  wait_lines "$WORK/echo$run.err" '^sightline-echo: recording' 1 30
  "$SIM" --dds --domain "$DOMAIN" --vehicle-id "$VEHICLE" --dt 0.0002 --duration 1 -q --csv "$WORK/sim$run.csv" \
    >"$WORK/sim$run.out" 2>&1 || { cat "$WORK/sim$run.out"; fail "run $run: the batch sim exited with $?"; }
  wait_pid "$ECHO_PID" 60
  [ "$WAIT_RC" -eq 0 ] || { cat "$WORK/echo$run.err"; fail "run $run: the echo exited with $WAIT_RC"; }
  rows=$(( $(wc -l <"$WORK/echo$run.csv") - 1 ))
  cmp -s "$WORK/sim$run.csv" "$WORK/echo$run.csv" \
    || fail "run $run: the echo's CSV differs from the sim's ($rows of $ROWS rows; first: $(sed -n 2p "$WORK/echo$run.csv" | cut -d, -f1))"
  ! grep -q 'first sample heard' "$WORK/echo$run.err" || fail "run $run: the echo says it missed the start: $(cat "$WORK/echo$run.err")"
  echo "run $run: $rows rows, equal to the sim's"
done

# A late recorder: the real-time run is past its first steps when the second echo's reader exists.
"$SIM" --realtime --dds --domain "$DOMAIN" --vehicle-id "$VEHICLE" --duration 30 -q >"$WORK/rt.out" 2>&1 &
SIM_PID=$!; PIDS+=("$SIM_PID")
"$ECHO" --domain "$DOMAIN" --vehicle "$VEHICLE" --count 1 --timeout 30 >"$WORK/probe.txt" 2>&1 \
  || fail "no sample of the real-time sim: $(cat "$WORK/probe.txt")"
"$ECHO" --domain "$DOMAIN" --vehicle "$VEHICLE" --count 200 --timeout 30 --csv "$WORK/late.csv" 2>"$WORK/late.err" \
  || { cat "$WORK/late.err"; fail "the late echo exited with $?"; }
kill -INT "$SIM_PID"; wait_pid "$SIM_PID" 30
line=$(grep 'first sample heard' "$WORK/late.err") || fail "the late echo did not say it missed the start: $(cat "$WORK/late.err")"
step=$(sed -n 's/.*is step \([0-9]*\) (t = \([0-9.e+-]*\) s).*/\1/p' <<<"$line")
t=$(sed -n 's/.*is step \([0-9]*\) (t = \([0-9.e+-]*\) s).*/\2/p' <<<"$line")
first_t=$(sed -n 2p "$WORK/late.csv" | cut -d, -f1)
echo "late echo: $line; first CSV row t = $first_t"
[ -n "$step" ] && [ "$step" -gt 0 ] || fail "the late echo's first step should be > 0: '$line'"
awk -v a="$t" -v b="$first_t" -v n="$step" 'BEGIN { exit !(a + 0 == b + 0 && (b - n * 0.001) ^ 2 < 1e-18) }' \
  || fail "the late echo's message (step $step, t = $t) and its first row (t = $first_t) disagree"
grep -q "steps 0 to $((step - 1))" <<<"$line" || fail "the message should name the steps it missed: '$line'"

check_shm
echo "PASS: $RUNS batch runs whole from their first row; a late reader names its first step ($step)"
