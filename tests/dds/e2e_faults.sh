#!/usr/bin/env bash
# Faults on the wire (docs/reliability.md, "Faults"): 10 % of the DATA messages dropped on UDP by
# Fast DDS's test transport (--fault-drop-data).
#   1. Sim and commander both losing 10 %: ten commands, each accepted, the last one in the state.
#   2. A batch sim whose sends lose 10 %: every row reaches a lossless echo, or (the open finding
#      of docs/reliability.md: the reliable stream stalls) the sim says so and exits 1, never 0.
# Not here: a real-time echo's CSV under loss equals the sim's in most runs, but in about one run
# of five the echo gets nothing (docs/reliability.md); a test that fails one run in five would
# only make CI red.
# Usage: e2e_faults.sh SIM ECHO CMD
SIM=$1 ECHO=$2 CMD=$3
DOMAIN_OFFSET=139
source "$(dirname "$0")/e2e_lib.sh"
common=(--domain "$DOMAIN" --vehicle "$VEHICLE")


"$SIM" --realtime --dds --allow-remote-commands --law vnhc-attract "${common[@]}" --duration 600 \
  --fault-drop-data 10 >"$WORK/sim2.out" 2>&1 &
SIM_PID=$!; PIDS+=("$SIM_PID")
for i in 1 2 3 4 5 6 7 8 9 10; do
  "$CMD" "${common[@]}" --timeout 20 --fault-drop-data 10 gains --k-z "$i" >"$WORK/cmd.out" 2>&1 \
    || { cat "$WORK/cmd.out"; fail "command $i: exit $?"; }
  grep -q accepted "$WORK/cmd.out" || { cat "$WORK/cmd.out"; fail "command $i not accepted"; }
done
"$ECHO" "${common[@]}" --count 1 --timeout 20 >"$WORK/state.out" 2>&1 || fail "no state after the commands"
grep -q "k_z 10 " "$WORK/state.out" || { cat "$WORK/state.out"; fail "the state does not carry the last command"; }
kill -INT "$SIM_PID"; wait_pid "$SIM_PID" 20
PIDS=()
echo "1. 10 commands accepted under 10 % loss both ways"

"$ECHO" "${common[@]}" --count 1001 --timeout 40 --csv "$WORK/echo_b.csv" >/dev/null 2>&1 &
ECHO_PID=$!; PIDS+=("$ECHO_PID")
"$SIM" --dds --wait-readers 1 --wait-readers-timeout 30 "${common[@]}" --duration 1 -q --csv "$WORK/sim_b.csv" \
  --fault-drop-data 10 >"$WORK/sim_b.out" 2>&1; rc=$?
if [ "$rc" -eq 0 ]; then  # every sample acknowledged: the echo writes its last rows and exits
  wait_pid "$ECHO_PID" 40
else
  kill -TERM "$ECHO_PID" 2>/dev/null; wait "$ECHO_PID" 2>/dev/null
fi
PIDS=()
if cmp -s "$WORK/sim_b.csv" "$WORK/echo_b.csv"; then
  [ "$rc" -eq 0 ] || fail "batch: every row arrived, yet the sim exited $rc"
  echo "2. batch: every row arrived (the finding no longer reproduces: update docs/reliability.md)"
else
  [ "$rc" -eq 1 ] || { cat "$WORK/sim_b.out"; fail "batch: rows were lost and the sim exited $rc, not 1"; }
  grep -q "had not acknowledged every sample" "$WORK/sim_b.out" || { cat "$WORK/sim_b.out"; fail "batch: no message"; }
  echo "2. batch: rows lost, and the sim said so (exit 1)"
fi
check_shm
echo PASS
