#!/usr/bin/env bash
# --ros2 with no reader costs the sim next to nothing, and publishes at its rate of sim time.
# A 5 s real-time flight at the default 100 Hz: the bridge publishes the steps at t = 0, 0.01,
# ..., 5 (501), and its thread uses under 2 % of a core (measured: 0.26 %, docs/ros2.md).
# Usage: e2e_ros2_cost.sh SIM
SIM=$1
DOMAIN_OFFSET=117
source "$(dirname "$0")/e2e_lib.sh"
VEHICLE="e2e_$$"  # a ROS 2 name part: no "-"
"$SIM" --realtime --ros2 --domain "$DOMAIN" --vehicle-id "$VEHICLE" --duration 5 >"$WORK/sim.out" 2>&1 \
  || { cat "$WORK/sim.out"; fail "sim exited with $?"; }
line=$(grep '^ros2: ' "$WORK/sim.out") || { cat "$WORK/sim.out"; fail "no ros2 line in the summary"; }
echo "$line"
steps=$(sed -E 's/^ros2: ([0-9]+) steps.*/\1/' <<<"$line")
share=$(sed -E 's/.*\(([0-9.]+) % of a core\).*/\1/' <<<"$line")
[ "$steps" -ge 495 ] && [ "$steps" -le 501 ] || fail "published $steps steps, want 501 (5 s at 100 Hz, from t = 0)"
awk -v s="$share" 'BEGIN { exit !(s < 2.0) }' || fail "the ros2 thread used $share % of a core (want < 2 %)"
check_shm
echo PASS
