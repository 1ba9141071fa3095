#!/usr/bin/env bash
# Runs a Fast DDS sim with --ros2 and the Cyclone DDS reader of its ROS 2 topics (interop_ros2,
# with this directory's own ros2_msgs.idl) against it; first, the sim's refusals of bad ROS flags.
# Usage: interop_ros2.sh SIM READER [default|namespaced]
#   default:    --ros2                                   (NS sightline, 100 Hz)
#   namespaced: --ros2 --ros2-rate 40 --ros-namespace lab/quad
SIM=$1 READER=$2 VARIANT=${3:-default}
case "$VARIANT" in
  default)    DOMAIN_OFFSET=113; NS=sightline; HZ=100; ROS_FLAGS=(--ros2) ;;
  namespaced) DOMAIN_OFFSET=127; NS=lab/quad;  HZ=40;  ROS_FLAGS=(--ros2 --ros2-rate 40 --ros-namespace lab/quad) ;;
  *) echo "usage: interop_ros2.sh SIM READER [default|namespaced]" >&2; exit 2 ;;
esac
source "$(dirname "$0")/../dds/e2e_lib.sh"
# A vehicle id that is also a valid ROS name token (e2e_lib's "e2e-PID" has a '-', which ROS 2
# names do not allow); it becomes a topic name component and the frame ids "ID/base_link".
VEHICLE="e2e_$$"

# The refusals: exit 2, and stderr names the flag. (--dds, our domain and vehicle: a sim that
# wrongly accepts one runs a second of batch mode here, and the test fails on its exit code.)
refuse() {
  local flag=$1; shift
  timeout 30 "$SIM" --dds --domain "$DOMAIN" --vehicle-id "$VEHICLE" "$@" >"$WORK/refuse.out" 2>"$WORK/refuse.err"
  local rc=$?
  if [ "$rc" -ne 2 ]; then
    cat "$WORK/refuse.out" "$WORK/refuse.err"; fail "'$*' exited with $rc, not 2"
  fi
  grep -qF -- "$flag" "$WORK/refuse.err" || { cat "$WORK/refuse.err"; fail "'$*': stderr does not name $flag"; }
}
refuse --ros2-rate --ros2 --ros2-rate 0 --duration 1
refuse --ros2-rate --ros2 --ros2-rate nan --duration 1
refuse --ros-namespace --ros2 --ros-namespace 'bad//ns' --duration 1
refuse --ros-namespace --ros2 --ros-namespace '1abc' --duration 1
echo "refusals: ok"

"$SIM" --realtime --dds "${ROS_FLAGS[@]}" --domain "$DOMAIN" --vehicle-id "$VEHICLE" --duration 600 \
  >"$WORK/sim.out" 2>&1 &
SIM_PID=$!; PIDS+=("$SIM_PID")
# At most 20 s for the streams to start, 8 s of reading, 5 s for the late joiner.
timeout 90 "$READER" "$DOMAIN" "$NS" "$VEHICLE" "$HZ" 8; rc=$?
kill -INT "$SIM_PID"; wait_pid "$SIM_PID" 20
PIDS=()
[ "$rc" -eq 0 ] || { cat "$WORK/sim.out"; fail "interop_ros2 exited with $rc"; }
[ "$WAIT_RC" -eq 0 ] || { cat "$WORK/sim.out"; fail "sim exited with $WAIT_RC after SIGINT"; }
check_shm
echo PASS
