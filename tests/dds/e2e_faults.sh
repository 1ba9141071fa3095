#!/usr/bin/env bash
# Faults on the wire (docs/reliability.md, "Faults"): 10 % of the DATA messages dropped on UDP by
# Fast DDS's test transport (--fault-drop-data).
#   Sim and commander both losing 10 %: ten commands, each accepted, the last one in the state.
# Not here (docs/reliability.md, open findings): a lossless echo's CSV under loss, real time or
# batch. It equals the sim's in most runs, but not in every one: a client that has matched
# nothing for 1.5 s rebuilds its participant, and under loss discovery can take longer, so the
# rebuilt reader joins late. A test that fails one run in five would only make CI red.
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
echo "10 commands accepted under 10 % loss both ways"

check_shm
echo PASS
