#!/usr/bin/env bash
# Runs a Fast DDS sim (Sightline) and the Cyclone DDS interop client against it.
# Usage: interop_cyclone.sh SIM INTEROP
SIM=$1 INTEROP=$2
DOMAIN_OFFSET=101
source "$(dirname "$0")/../dds/e2e_lib.sh"
"$SIM" --realtime --dds --allow-remote-commands --domain "$DOMAIN" --vehicle-id "$VEHICLE" --duration 600 \
  >"$WORK/sim.out" 2>&1 &
SIM_PID=$!; PIDS+=("$SIM_PID")
timeout 60 "$INTEROP" "$DOMAIN" "$VEHICLE" 300; rc=$?
kill -INT "$SIM_PID"; wait_pid "$SIM_PID" 20
PIDS=()
[ "$rc" -eq 0 ] || { cat "$WORK/sim.out"; fail "interop client exited with $rc"; }
[ "$WAIT_RC" -eq 0 ] || { cat "$WORK/sim.out"; fail "sim exited with $WAIT_RC after SIGINT"; }
check_shm
echo PASS
