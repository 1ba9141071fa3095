#!/usr/bin/env bash
# sightline-sim --realtime --dds --csv A  and  sightline-echo --csv B  ->  A == B, row by row.
# With a third argument "batch" (the real sightline-sim), also a batch run: every row arrives.
# Usage: e2e_echo_csv.sh SIM ECHO [batch]
SIM=$1 ECHO=$2 MODE=${3:-}
source "$(dirname "$0")/e2e_lib.sh"
DURATION=0.8
ROWS=801

"$ECHO" --domain "$DOMAIN" --vehicle "$VEHICLE" --count "$ROWS" --timeout 60 --csv "$WORK/echo.csv" \
  2>"$WORK/echo.err" &
ECHO_PID=$!; PIDS+=("$ECHO_PID")
# --wait-readers 1: the sim publishes nothing until the echo's reader has matched (it waits for
# that condition, however long discovery takes on a loaded machine), so every row reaches it.
"$SIM" --realtime --dds --wait-readers 1 --wait-readers-timeout 30 --domain "$DOMAIN" --vehicle-id "$VEHICLE" \
  --duration "$DURATION" --csv "$WORK/sim.csv" >"$WORK/sim.out" 2>&1 || { cat "$WORK/sim.out"; fail "sim exited with $?"; }
wait_pid "$ECHO_PID" 60
[ "$WAIT_RC" -eq 0 ] || { cat "$WORK/echo.err"; fail "echo exited with $WAIT_RC"; }

sim_rows=$(( $(wc -l <"$WORK/sim.csv") - 1 ))
echo_rows=$(( $(wc -l <"$WORK/echo.csv") - 1 ))
echo "sim rows: $sim_rows, echo rows: $echo_rows"
[ "$sim_rows" -eq "$ROWS" ] || fail "sim wrote $sim_rows rows, expected $ROWS"
head -1 "$WORK/sim.csv" | grep -q '^t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,f,tau1,tau2,tau3,e_pt,e_z,mu_z,mu_yaw,mu_pitch,rho,s3' \
  || fail "unexpected sim header: $(head -1 "$WORK/sim.csv")"
# The sim may append more columns (DESIGN.md); compare the contract's 25.
cut -d, -f1-25 "$WORK/sim.csv" >"$WORK/sim25.csv"
cut -d, -f1-25 "$WORK/echo.csv" >"$WORK/echo25.csv"
cmp -s "$WORK/sim25.csv" "$WORK/echo25.csv" || { diff "$WORK/sim25.csv" "$WORK/echo25.csv" | head -5; fail "rows differ"; }

# Batch mode (no --realtime) runs at thousands of times real time; with --wait-readers it starts
# once the echo is matched and then waits for it, so a reader that asked for every row gets
# every row (before the fix it got a fraction and the sim exited 0).
BATCH_ROWS=20001   # 4 s at dt = 0.2 ms
if [ "$MODE" = batch ]; then
"$ECHO" --domain "$DOMAIN" --vehicle "$VEHICLE" --count "$BATCH_ROWS" --timeout 60 --csv "$WORK/echo_batch.csv" \
  2>"$WORK/echo_batch.err" &
ECHO_PID=$!; PIDS+=("$ECHO_PID")
"$SIM" --dds --wait-readers 1 --domain "$DOMAIN" --vehicle-id "$VEHICLE" --dt 0.0002 --duration 4 -q \
  --csv "$WORK/sim_batch.csv" >"$WORK/sim_batch.out" 2>&1 || { cat "$WORK/sim_batch.out"; fail "batch sim exited with $?"; }
wait_pid "$ECHO_PID" 60
[ "$WAIT_RC" -eq 0 ] || { cat "$WORK/echo_batch.err"; fail "batch echo exited with $WAIT_RC"; }
cmp -s "$WORK/sim_batch.csv" "$WORK/echo_batch.csv" \
  || { echo "sim $(wc -l <"$WORK/sim_batch.csv") lines, echo $(wc -l <"$WORK/echo_batch.csv")"; fail "batch rows differ"; }
else
  BATCH_ROWS=0
fi

check_shm
echo "PASS: $ROWS real-time rows and $BATCH_ROWS batch rows identical"
