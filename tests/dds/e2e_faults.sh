#!/usr/bin/env bash
# Faults on the wire (docs/reliability.md, "Faults"): 10 % of the DATA messages dropped on UDP by
# Fast DDS's test transport (--fault-drop-data).
#   Sim and commander both losing 10 % and then 30 %: every command accepted, the last one in
#   the state.
#   A batch sim losing 10 % and then 30 %: a lossless echo's CSV equals the sim's, byte for byte.
# Usage: e2e_faults.sh SIM ECHO CMD
SIM=$1 ECHO=$2 CMD=$3
DOMAIN_OFFSET=139
source "$(dirname "$0")/e2e_lib.sh"
common=(--domain "$DOMAIN" --vehicle "$VEHICLE")


for pct in 10 30; do
  "$ECHO" "${common[@]}" --count 2001 --timeout 60 --csv "$WORK/echo$pct.csv" >"$WORK/echo.out" 2>&1 &
  ECHO_PID=$!; PIDS=("$ECHO_PID")
  "$SIM" --dds --wait-readers 1 --wait-readers-timeout 30 "${common[@]}" --duration 2 \
    --csv "$WORK/sim$pct.csv" --fault-drop-data "$pct" >"$WORK/sim.out" 2>&1 \
    || { cat "$WORK/sim.out"; fail "batch sim at $pct % loss: exit $?"; }
  wait_pid "$ECHO_PID" 60
  [ "$WAIT_RC" -eq 0 ] || { cat "$WORK/echo.out"; fail "echo at $pct % loss: exit $WAIT_RC"; }
  cmp "$WORK/sim$pct.csv" "$WORK/echo$pct.csv" || fail "at $pct % loss the echo's CSV differs from the sim's"
  [ "$(wc -l <"$WORK/echo$pct.csv")" -eq 2002 ] || fail "at $pct % loss: not 2001 rows"
  echo "batch, $pct % of the sim's data dropped: the echo's 2001 rows equal the sim's"
done

for pct in 10 30; do
  "$SIM" --realtime --dds --allow-remote-commands --law vnhc-attract "${common[@]}" --duration 600 \
    --fault-drop-data "$pct" >"$WORK/sim2.out" 2>&1 &
  SIM_PID=$!; PIDS=("$SIM_PID")
  for i in 1 2 3 4 5 6 7 8 9 10; do
    "$CMD" "${common[@]}" --timeout 30 --fault-drop-data "$pct" gains --k-z "$i" >"$WORK/cmd.out" 2>&1 \
      || { cat "$WORK/cmd.out"; fail "$pct %: command $i: exit $?"; }
    grep -q accepted "$WORK/cmd.out" || { cat "$WORK/cmd.out"; fail "$pct %: command $i not accepted"; }
  done
  "$ECHO" "${common[@]}" --count 1 --timeout 30 >"$WORK/state.out" 2>&1 || fail "$pct %: no state after the commands"
  grep -q "k_z 10 " "$WORK/state.out" || { cat "$WORK/state.out"; fail "$pct %: the state does not carry the last command"; }
  kill -INT "$SIM_PID"; wait_pid "$SIM_PID" 20
  PIDS=()
  echo "10 commands accepted under $pct % loss both ways"
done

check_shm
echo PASS
