#!/usr/bin/env bash
# Three sims on one domain (a fleet): an echo of all vehicles sees all three, each line naming
# its vehicle; a command reaches only the vehicle it names (gains on one, pause on another, the
# third untouched).
# Usage: e2e_fleet.sh SIM CMD ECHO
SIM=$1 CMD=$2 ECHO=$3
DOMAIN_OFFSET=5
source "$(dirname "$0")/e2e_lib.sh"

for v in a b c; do
  "$SIM" --realtime --dds --allow-remote-commands --law vnhc-level --domain "$DOMAIN" --vehicle-id "$VEHICLE-$v" \
    --duration 600 -q >"$WORK/sim-$v.out" 2>&1 &
  PIDS+=("$!")
done

# state V: vehicle V's current state (a fresh echo starts with it; for a paused sim it is the
# "update" line the sim sends to a reader that joins)
state() { "$ECHO" --domain "$DOMAIN" --vehicle "$VEHICLE-$1" --count 1 --timeout 20 | tail -1; }

# Each sim up and publishing (a condition, not a sleep).
for v in a b c; do
  [ -n "$(state $v)" ] || fail "no state from $VEHICLE-$v"
done
# An echo of all vehicles: lines from each of the three, each line naming its vehicle.
"$ECHO" --domain "$DOMAIN" --vehicle "" >"$WORK/all.out" 2>"$WORK/all.err" &
ALL_PID=$!; PIDS+=("$ALL_PID")
for v in a b c; do wait_lines "$WORK/all.out" "^vehicle=$VEHICLE-$v t=" 100 30; done
kill -TERM "$ALL_PID"; wait_pid "$ALL_PID" 20; PIDS=("${PIDS[@]:0:3}")  # the sims only
[ "$WAIT_RC" -eq 0 ] || fail "the echo of all vehicles exited $WAIT_RC after SIGTERM"
for v in a b c; do echo "echo of all vehicles: $(grep -c "^vehicle=$VEHICLE-$v t=" "$WORK/all.out") lines of $VEHICLE-$v"; done
grep -v "^vehicle=$VEHICLE-[abc] " "$WORK/all.out" | head -3 | grep . && fail "a line of the echo names no vehicle of ours"

before_a=$(state a); before_c=$(state c)
echo "$before_a" | grep -q "k_z 7.5 " && fail "vehicle a already flies k_z 7.5 (pick another test value)"
"$CMD" --domain "$DOMAIN" --vehicle "$VEHICLE-b" --timeout 10 gains --k-z 7.5 || fail "gains on b: exit $?"
"$CMD" --domain "$DOMAIN" --vehicle "$VEHICLE-c" --timeout 10 pause || fail "pause on c: exit $?"
# (accepted = applied: every state published after the ack carries the command)
sa=$(state a); sb=$(state b); sc=$(state c)
printf 'a: %s\nb: %s\nc: %s\n' "$sa" "$sb" "$sc"
echo "$sb" | grep -q "gains=(k_z 7.5 " || fail "b does not fly the k_z it was sent"
echo "$sb" | grep -q " paused" && fail "b was paused by a command for c"
echo "$sc" | grep -q " paused" || fail "c is not paused"
echo "$sc" | grep -q "gains=(k_z 7.5 " && fail "c took the gains sent to b"
echo "$sa" | grep -q "gains=(k_z 7.5 \| paused" && fail "a took a command for another vehicle"
# a kept its gains (the part of the line between gains=( and the next ')').
ga=$(echo "$sa" | sed 's/.*gains=(\([^)]*\)).*/\1/'); g0=$(echo "$before_a" | sed 's/.*gains=(\([^)]*\)).*/\1/')
[ "$ga" = "$g0" ] || fail "a's gains changed: '$g0' -> '$ga'"
# Every sim still running (none was stopped or sent out of the regular set by another's command).
for p in "${PIDS[@]}"; do kill -0 "$p" 2>/dev/null || fail "sim $p exited"; done
# An echo with --csv and no vehicle is refused (the CSV has no vehicle column).
"$ECHO" --domain "$DOMAIN" --vehicle "" --csv - >/dev/null 2>"$WORK/err"; rc=$?
[ "$rc" -eq 2 ] && grep -q "one --vehicle" "$WORK/err" || fail "echo --csv with all vehicles: exit $rc"
cleanup; trap - EXIT
check_shm
echo "PASS"
