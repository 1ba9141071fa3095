#!/usr/bin/env bash
# Peers killed with SIGKILL (docs/reliability.md, "Faults"): no goodbye, so DDS learns of it only
# when the peer's 10 s lease ends.
#   A reader killed mid-stream: a real-time sim's step lateness p99 afterwards (the median of its
#   one-second values) stays within 2x the value before (taken as at least 0.125 ms; the sim runs
#   with --rt-priority where allowed).
#   A lossless reader of a batch sim (--wait-readers 1) killed mid-run: the sim waits for it until
#   its lease ends, then goes on, writes its whole CSV, says a reader left early, and exits 0.
#   The sim killed: `sightline --connect` prints that it is lost within 3 s, and that it is back
#   once a sim with the same vehicle id starts again (no restart of the GUI); an echo with
#   --timeout exits 5.
# Usage: e2e_kill.sh SIM ECHO COMMANDER [GUI] [sanitized]
SIM=$1 ECHO=$2 COMMANDER=$3 GUI=${4:-} SANITIZED=${5:-}
DOMAIN_OFFSET=163
source "$(dirname "$0")/e2e_lib.sh"
common=(--domain "$DOMAIN" --vehicle "$VEHICLE")

# --- a reader killed under a real-time sim ----------------------------------------------------
"$SIM" --realtime --rt-priority 10 --dds --allow-remote-commands --law vnhc-attract "${common[@]}" --duration 600 --quiet \
  >"$WORK/sim.out" 2>&1 &
SIM_PID=$!; PIDS+=("$SIM_PID")
"$COMMANDER" "${common[@]}" --rate 0.2 --seconds 7 --report-every 1 --mix storm >"$WORK/before.out" 2>&1 \
  || { cat "$WORK/before.out"; fail "no sim to measure"; }
before=$(p99s "$WORK/before.out" 3 | median)
"$ECHO" "${common[@]}" --csv "$WORK/reader.csv" >"$WORK/reader.out" 2>&1 &
READER=$!; PIDS+=("$READER")
wait_lines "$WORK/reader.csv" . 2000 30
kill -KILL "$READER"; wait "$READER" 2>/dev/null
# Within the dead reader's lease: the sim still sends to it.
"$COMMANDER" "${common[@]}" --rate 0.2 --seconds 8 --report-every 1 --mix storm >"$WORK/after.out" 2>&1 \
  || { cat "$WORK/after.out"; fail "the sim stopped answering after the reader was killed"; }
# The median of the seconds after, as before: a sim held up by the dead reader is late in every
# second of its lease; one slow second is the host's (CI saw one on a shared machine).
after=$(p99s "$WORK/after.out" 2 | median)
echo "lateness p99: ${before} ms before, ${after} ms after a reader was killed" \
  "(per second: $(p99s "$WORK/after.out" 2 | tr '\n' ' '))"
check_lateness "$before" "$after" "after a reader was killed" "$WORK/sim.out" "$SANITIZED"
kill -INT "$SIM_PID"; wait_pid "$SIM_PID" 20
[ "$WAIT_RC" -eq 0 ] || { cat "$WORK/sim.out"; fail "real-time sim exit $WAIT_RC"; }
PIDS=()

# --- a lossless reader killed under a batch sim -----------------------------------------------
"$ECHO" "${common[@]}" --csv "$WORK/lossless.csv" >"$WORK/lossless.out" 2>&1 &
READER=$!; PIDS+=("$READER")
"$SIM" --dds --wait-readers 1 --wait-readers-timeout 30 "${common[@]}" --duration 15 --csv "$WORK/batch.csv" \
  --quiet >"$WORK/batch.out" 2>&1 &
SIM_PID=$!; PIDS+=("$SIM_PID")
wait_lines "$WORK/lossless.csv" . 2000 30
kill -KILL "$READER"; wait "$READER" 2>/dev/null
killed_at=$(date +%s.%N)
wait_pid "$SIM_PID" 60  # the lease (10 s), then the rest of the run
took=$(awk -v a="$killed_at" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
[ "$WAIT_RC" -eq 0 ] || { cat "$WORK/batch.out"; fail "batch sim exit $WAIT_RC after its reader was killed"; }
grep -q "1 reader(s) of sightline/state left before the end of the run" "$WORK/batch.out" \
  || { cat "$WORK/batch.out"; fail "the batch sim did not say that its reader left"; }
[ "$(wc -l <"$WORK/batch.csv")" -eq 15002 ] || fail "the batch CSV is not whole: $(wc -l <"$WORK/batch.csv") lines"
echo "batch sim: finished ${took} s after its lossless reader was killed, CSV whole, exit 0"
PIDS=()

# --- the sim killed: the GUI and an echo ------------------------------------------------------
start_sim() {
  "$SIM" --realtime --dds --law vnhc-attract "${common[@]}" --duration 600 --quiet >"$WORK/sim$1.out" 2>&1 &
  SIM_PID=$!; PIDS+=("$SIM_PID")
}
start_sim 1
"$ECHO" "${common[@]}" --count 100000000 --timeout 12 >"$WORK/echo.out" 2>&1 &
ECHO_PID=$!; PIDS+=("$ECHO_PID")
if [ -n "$GUI" ]; then
  "$GUI" --headless --connect "${common[@]}" --fps 20 --frames 600 --size 320x240 \
    --screenshot "$WORK/gui.png" >"$WORK/gui.out" 2>&1 &
  GUI_PID=$!; PIDS+=("$GUI_PID")
fi
wait_lines "$WORK/echo.out" "seq=" 500 30
sleep 2  # the GUI has been drawing the sim for a while
kill -KILL "$SIM_PID"; wait "$SIM_PID" 2>/dev/null
killed_at=$(date +%s.%N)
if [ -n "$GUI" ]; then
  wait_lines "$WORK/gui.out" "lost: no sample" 1 10
  lost_after=$(awk -v a="$killed_at" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
  grep "lost: no sample" "$WORK/gui.out"
  awk -v s="$lost_after" 'BEGIN { exit !(s <= 3.0) }' || fail "the GUI said the sim was lost ${lost_after} s after the kill"
  wait_pid "$ECHO_PID" 30
  [ "$WAIT_RC" -eq 5 ] || { cat "$WORK/echo.out"; fail "echo --timeout after the sim was killed: exit $WAIT_RC, not 5"; }
  echo "echo --timeout 12: exit 5 after the sim was killed"
  start_sim 2
  wait_lines "$WORK/gui.out" "is back: following it again" 1 30
  echo "the GUI said the sim was lost (within ${lost_after} s) and follows the new one"
  wait_pid "$GUI_PID" 90
  [ "$WAIT_RC" -eq 0 ] || { cat "$WORK/gui.out"; fail "GUI exit $WAIT_RC"; }
  grep -q "sim time" "$WORK/gui.out" || { cat "$WORK/gui.out"; fail "the GUI's last frame shows no sim"; }
  kill -INT "$SIM_PID"; wait_pid "$SIM_PID" 20
else
  wait_pid "$ECHO_PID" 30
  [ "$WAIT_RC" -eq 5 ] || { cat "$WORK/echo.out"; fail "echo --timeout after the sim was killed: exit $WAIT_RC, not 5"; }
  echo "echo --timeout 12: exit 5 after the sim was killed"
fi
PIDS=()
# A killed process cannot remove its shared-memory files, and Fast DDS 2.9's `fastdds shm clean`
# counts its ports as in use: remove the new files no live process uses. (The other DDS tests
# check that a process that exits removes its own.)
sleep 0.2
for f in $(comm -13 <(echo "$SHM_BEFORE") <(shm_list)); do
  shm_in_use "$f" || rm -f "/dev/shm/$f"
done
echo PASS
