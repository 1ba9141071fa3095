#!/usr/bin/env bash
# A sim and an echo find each other through a Fast DDS Discovery Server on loopback
# (fast-discovery-server, Debian package fastdds-tools), with --discovery-server and with the
# ROS_DISCOVERY_SERVER variable; a participant that uses multicast discovery instead does not see
# the sim (so discovery did go through the server); a malformed server list exits 2.
# Usage: e2e_discovery_server.sh SIM ECHO
SIM=$1 ECHO=$2
source "$(dirname "$0")/e2e_lib.sh"
command -v fast-discovery-server >/dev/null || fail "fast-discovery-server not found (package fastdds-tools)"
PORT=$(( 20000 + ( $$ % 20000 ) ))
SERVER="127.0.0.1:$PORT"

fast-discovery-server -i 0 -l 127.0.0.1 -p "$PORT" >"$WORK/server.out" 2>&1 &
SERVER_PID=$!; PIDS+=("$SERVER_PID")
# The server is up once its UDP port is bound (clients would retry anyway; this keeps the
# first echo's --timeout for discovery, not for the server's start).
t=0
until grep -qi ":$(printf '%04X' "$PORT") " /proc/net/udp; do
  sleep 0.1; t=$((t + 1)); [ "$t" -lt 100 ] || fail "fast-discovery-server did not bind UDP port $PORT in 10 s"
done

"$SIM" --realtime --dds --domain "$DOMAIN" --vehicle-id "$VEHICLE" --duration 60 --discovery-server "$SERVER" \
  >"$WORK/sim.out" 2>&1 &
SIM_PID=$!; PIDS+=("$SIM_PID")

# 1. Through the server, by flag: 200 samples of our vehicle, seq strictly increasing.
"$ECHO" --domain "$DOMAIN" --vehicle "$VEHICLE" --count 200 --timeout 20 --discovery-server "$SERVER" \
  >"$WORK/echo1.out" 2>"$WORK/echo1.err" || { cat "$WORK/echo1.err" "$WORK/sim.out"; fail "echo via --discovery-server exited $?"; }
n=$(grep -c "^t=" "$WORK/echo1.out")
[ "$n" -eq 200 ] || fail "echo via --discovery-server printed $n samples, expected 200"
sed -n 's/^t=[^ ]* seq=\([0-9]*\) .*/\1/p' "$WORK/echo1.out" | awk 'NR > 1 && $1 <= prev { exit 1 } { prev = $1 }' \
  || fail "seq not strictly increasing"
echo "via --discovery-server: $n samples"

# 2. Through the server, by ROS_DISCOVERY_SERVER (Fast DDS reads it for every participant).
ROS_DISCOVERY_SERVER="$SERVER" "$ECHO" --domain "$DOMAIN" --vehicle "$VEHICLE" --count 50 --timeout 20 \
  >"$WORK/echo2.out" 2>"$WORK/echo2.err" || { cat "$WORK/echo2.err"; fail "echo via ROS_DISCOVERY_SERVER exited $?"; }
n=$(grep -c "^t=" "$WORK/echo2.out")
[ "$n" -eq 50 ] || fail "echo via ROS_DISCOVERY_SERVER printed $n samples, expected 50"
echo "via ROS_DISCOVERY_SERVER: $n samples"

# 3. Multicast discovery does not find a client of the server: the stream did go through it.
"$ECHO" --domain "$DOMAIN" --vehicle "$VEHICLE" --count 1 --timeout 3 >"$WORK/echo3.out" 2>&1
rc=$?
[ "$rc" -eq 5 ] || { cat "$WORK/echo3.out"; fail "an echo without the server got samples (exit $rc, expected 5 = timeout)"; }

# 4. A malformed server list is a usage error naming the flag.
out=$("$ECHO" --discovery-server "localhost" --timeout 1 2>&1); rc=$?
[ "$rc" -eq 2 ] || fail "--discovery-server localhost: exit $rc, expected 2"
echo "$out" | grep -q -- "--discovery-server" || fail "the message does not name --discovery-server: $out"

kill -INT "$SIM_PID"; wait_pid "$SIM_PID" 20
[ "$WAIT_RC" -eq 0 ] || { cat "$WORK/sim.out"; fail "sim exited with $WAIT_RC after SIGINT"; }
kill -INT "$SERVER_PID"; wait_pid "$SERVER_PID" 20
PIDS=()
check_shm
echo "PASS"
