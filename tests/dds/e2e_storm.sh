#!/usr/bin/env bash
# A command storm (docs/reliability.md, "Faults"): two processes send 5 kHz of commands each to
# one real-time sim, half of them invalid (negative or NaN gains, refused by the sim).
#   Every command is answered exactly once (soak_commander exits 0 only then).
#   The sim's memory stays bounded: RSS after the storm within 4 MB of before it (not checked
#   under a sanitizer).
#   Its step lateness p99 during the storm (after the first 4 s) stays within 2x the quiet value
#   measured first, taken as at least 0.125 ms (an eighth of a step: below it the p99 is the
#   kernel's wake-up jitter, 0.05-0.2 ms here); not under a sanitizer, whose run time is not ours.
# The sim runs with --rt-priority 10 (SCHED_FIFO), as a real-time sim on a shared machine should:
# without it, on two cores, the sim's own DDS threads (receiving 10 kHz of commands) delay its
# steps, to a p99 of 1-1.5 ms against a quiet 0.1 ms. Where the system refuses the priority (no
# root, CAP_SYS_NICE or rtprio limit) the sim warns and the lateness bound is not checked. The
# generators run at nice 10: they stand in for other machines.
# Usage: e2e_storm.sh SIM COMMANDER [sanitized]
SIM=$1 COMMANDER=$2 SANITIZED=${3:-}
DOMAIN_OFFSET=149
source "$(dirname "$0")/e2e_lib.sh"
common=(--domain "$DOMAIN" --vehicle "$VEHICLE")

"$SIM" --realtime --rt-priority 10 --dds --allow-remote-commands --law vnhc-attract "${common[@]}" --duration 600 \
  --quiet >"$WORK/sim.out" 2>&1 &
SIM_PID=$!; PIDS+=("$SIM_PID")
rss() { awk '/^VmRSS/ { print $2 }' "/proc/$1/status"; }

"$COMMANDER" "${common[@]}" --rate 2 --seconds 8 --report-every 1 --mix storm >"$WORK/quiet.out" 2>&1 \
  || { cat "$WORK/quiet.out"; fail "quiet: commands unanswered"; }
# The quiet value: the median of its one-second reports (a single slow second is not the quiet).
quiet=$(p99s "$WORK/quiet.out" 3 | median)
rss_before=$(rss "$SIM_PID")

# Under a sanitizer everything runs 2-3x slower: a tenth of the rate still drives every path.
rate=5000; [ -n "$SANITIZED" ] && rate=500
for i in 1 2; do
  nice -n 10 "$COMMANDER" "${common[@]}" --rate "$rate" --seconds 10 --report-every 1 --mix storm --seed "$i" \
    >"$WORK/storm$i.out" 2>&1 &
  PIDS+=($!)
done
for i in 1 2; do
  wait_pid "${PIDS[$i]}" 60
  [ "$WAIT_RC" -eq 0 ] || { cat "$WORK/storm$i.out"; fail "storm $i: commands unanswered"; }
  grep final "$WORK/storm$i.out"
  read -r sent answered < <(sed -n 's/.*final .* sent=\([0-9]*\) answered=\([0-9]*\) .*/\1 \2/p' "$WORK/storm$i.out")
  [ "${sent:-0}" -ge $(( rate * 98 / 10 )) ] && [ "$sent" -eq "$answered" ] || fail "storm $i: sent ${sent:-?}, answered ${answered:-?}"
done
rss_after=$(rss "$SIM_PID")
echo "sim RSS ${rss_before} kB before the storm, ${rss_after} kB after"
# Not under a sanitizer: there RSS is its allocator's quarantine filling up.
[ -n "$SANITIZED" ] || [ $(( rss_after - rss_before )) -le 4096 ] \
  || fail "the sim's RSS grew by $(( rss_after - rss_before )) kB in the storm"

# The storm's value is the median of its seconds too: the storm lasts all of them.
storm=$(cat <(p99s "$WORK/storm1.out" 4) <(p99s "$WORK/storm2.out" 4) | median)
echo "lateness p99: quiet ${quiet} ms, in the storm ${storm} ms" \
  "(per second: $(cat <(p99s "$WORK/storm1.out" 4) <(p99s "$WORK/storm2.out" 4) | tr '\n' ' '))"
check_lateness "$quiet" "$storm" "in the storm" "$WORK/sim.out" "$SANITIZED"
kill -INT "$SIM_PID"; wait_pid "$SIM_PID" 20
[ "$WAIT_RC" -eq 0 ] || { cat "$WORK/sim.out"; fail "sim exit $WAIT_RC"; }
PIDS=()
check_shm
echo PASS
