#!/usr/bin/env bash
# Soak: MINUTES of everything at once on one DDS domain, with the numbers once a minute.
#   - a real-time sim (--dds, and --ros2 when the sim has it), vnhc-attract, --rt-priority 10
#     (where refused, it warns in the sim log and runs at normal priority);
#   - a headless GUI (--connect, 10 frames a second; when BINDIR has the GUI);
#   - an echo restarted every 3 s (discovery churn) and a lossless echo that stays, whose every
#     line is checked: a step index (seq) skipped is a sample lost;
#   - soak_commander: a command every 100 ms (random valid gains, kicks, resets, pauses, speeds,
#     and invalid ones), counting the answers.
# Each minute it prints the RSS of every process, the samples lost by the lossless echo, the
# commands sent and answered, the sim's step lateness p99 (the largest it reported in that
# minute), and what could have made it late that is not the sim's doing: the sim's major page
# faults, the host's steal, the machine's kernel time and the kernel's own memory work. Exit 1 if a long-lived process's RSS grows by more than 2 MB after the first minute,
# if a sample is lost, if a command is unanswered or if a process dies; 2 for bad arguments.
# Usage: scripts/soak.sh MINUTES [BINDIR]   (BINDIR default: build/bin; docs/reliability.md)
set -u
usage() { echo "usage: scripts/soak.sh MINUTES [BINDIR]  (MINUTES: a whole number >= 2)" >&2; exit 2; }
[ $# -ge 1 ] && [ $# -le 2 ] || usage
MINUTES=$1
[[ "$MINUTES" =~ ^[0-9]+$ ]] && [ "$MINUTES" -ge 2 ] || { echo "soak.sh: MINUTES must be a whole number >= 2, got '$MINUTES'" >&2; usage; }
BIN=${2:-build/bin}
[ -d "$BIN" ] || { echo "soak.sh: BINDIR '$BIN' is not a directory" >&2; exit 2; }
BIN=$(cd "$BIN" && pwd)
for tool in sightline-sim sightline-echo soak_commander; do
  [ -x "$BIN/$tool" ] || { echo "soak.sh: $BIN/$tool not found (build first: scripts/build.sh build)" >&2; exit 2; }
done
DOMAIN=$(( 150 + $$ % 60 ))
VEHICLE="soak_$$"
WORK=$(mktemp -d)
SECONDS_TOTAL=$(( MINUTES * 60 ))
common=(--domain "$DOMAIN" --vehicle "$VEHICLE")
PIDS=()
cleanup() {
  [ -n "${CHURN_PID:-}" ] && kill -TERM "$CHURN_PID" 2>/dev/null
  for p in "${PIDS[@]}"; do kill -TERM "$p" 2>/dev/null; done
  wait 2>/dev/null
  rm -rf "$WORK"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

ros2=()
"$BIN/sightline-sim" --help | grep -q -- '--ros2 ' && ros2=(--ros2)
# The orbit for as long as the soak lasts, also after a reset: resets name this file, which the
# sim resolves in its working directory (a built-in's own duration, 10 s, would end the run).
printf 'sim: {duration: 1.0e7, law: vnhc-attract}\n' >"$WORK/soak.yaml"
(cd "$WORK" && exec "$BIN/sightline-sim" --realtime --rt-priority 10 --dds "${ros2[@]}" --allow-remote-commands --scenario soak.yaml \
   "${common[@]}" --quiet >"$WORK/sim.out" 2>&1) &
SIM=$!; PIDS+=("$SIM")
sleep 1; grep -h warning "$WORK/sim.out" || true  # --rt-priority refused

# The lossless echo: every sample of the followed vehicle, in order. seq counts steps since the
# last reset, so it goes up by one per step, stays on an update, and drops back on a reset.
mkfifo "$WORK/echo.fifo"
awk -v stats="$WORK/echo.stats" '
  function dump() { printf "lines=%d lost=%d resets=%d\n", lines, lost, resets > stats; close(stats) }
  match($0, / seq=[0-9]+/) {
    seq = substr($0, RSTART + 5, RLENGTH - 5) + 0; lines++
    if (lines > 1) { if (seq > prev + 1) lost += seq - prev - 1; else if (seq < prev) resets++ }
    prev = seq
    if (lines % 1000 == 0) dump()
  }
  END { dump() }' <"$WORK/echo.fifo" &
CHECKER=$!; PIDS+=("$CHECKER")
"$BIN/sightline-echo" "${common[@]}" >"$WORK/echo.fifo" 2>"$WORK/echo.err" &
ECHO=$!; PIDS+=("$ECHO")

GUI=""
if [ -x "$BIN/sightline" ]; then
  "$BIN/sightline" --headless --connect "${common[@]}" --fps 10 --size 320x240 \
    --frames $(( (SECONDS_TOTAL + 30) * 10 )) --screenshot "$WORK/soak.png" >"$WORK/gui.out" 2>&1 &
  GUI=$!; PIDS+=("$GUI")
fi

# (SIGTERM: a background job of a script ignores SIGINT until the echo installs its handler.)
# Stopped with SIGTERM, the loop stops the echo it started last (and its sleep) before it exits:
# killing the loop alone left that echo running forever on the domain.
( child=""; nap=""
  trap 'kill -TERM $child $nap 2>/dev/null; wait $child $nap 2>/dev/null; exit 0' TERM
  while :; do
    "$BIN/sightline-echo" "${common[@]}" >/dev/null 2>&1 &
    child=$!; echo "$child" >"$WORK/churn.pid"
    sleep 3 & nap=$!; wait "$nap"; nap=""
    kill -TERM "$child" 2>/dev/null; wait "$child"; child=""
  done ) &
CHURN_PID=$!

"$BIN/soak_commander" "${common[@]}" --rate 10 --seconds $(( SECONDS_TOTAL + 30 )) --report-every 10 \
  --reset soak.yaml >"$WORK/cmd.out" 2>"$WORK/cmd.err" &
CMD=$!; PIDS+=("$CMD")

rss() { awk '/^VmRSS/ { print $2 }' "/proc/$1/status" 2>/dev/null || echo 0; }
# What can stall a real-time sim that is not the sim's doing, for the lateness column: the sim's
# major page faults (code or data read back from disk: this machine's kernel pages out file
# pages idle for about a second, DAMON's pageout) and the CPU time the host took (steal).
majflt() { awk '{ print $12 }' "/proc/$1/stat" 2>/dev/null || echo 0; }
# steal, kernel time (system, irq, softirq) and all time, in clock ticks of every CPU: a minute
# in which some process worked hard in the kernel (writing gigabytes through the page cache, a
# compiler faulting in its memory) is late even for a SCHED_FIFO sim, on a PREEMPT_NONE kernel.
steal() { awk '/^cpu / { print $9, $4 + $7 + $8, $2 + $3 + $4 + $5 + $6 + $7 + $8 + $9 }' /proc/stat; }
# And the kernel's own memory work (clock ticks): DAMON's pageout, kswapd, kcompactd. A kernel
# without full preemption finishes such work before a woken real-time thread runs.
kernel_mm_ticks() {
  local f t=0 c
  for f in /proc/[0-9]*/stat; do
    c=$(awk '$2 ~ /^\((kdamond|kswapd|kcompactd)/ { print $14 + $15 }' "$f" 2>/dev/null) && t=$(( t + ${c:-0} ))
  done
  echo "$t"
}
churn_rss() { local p; p=$(cat "$WORK/churn.pid" 2>/dev/null); [ -n "$p" ] && [ -e "/proc/$p" ] && rss "$p" || echo -; }
stat_of() { grep -oE "(^| )$1=[0-9.]+" "$2" 2>/dev/null | tail -1 | cut -d= -f2; }
# The largest step lateness p99 the sim reported in the last minute (six 10 s report lines).
lateness_of_minute() { sed -n 's/.* lateness_p99_max_ms=\([0-9.]*\).*/\1/p' "$1" | tail -6 | sort -g | tail -1; }
declare -A base
names=(sim echo commander); pids=("$SIM" "$ECHO" "$CMD")
[ -n "$GUI" ] && names+=(gui) && pids+=("$GUI")
failed=0
echo "soak: $MINUTES min on domain $DOMAIN, vehicle $VEHICLE${ros2:+ (with --ros2)}; RSS in kB"
started=$(date +%s)
last_majflt=$(majflt "$SIM"); read -r last_steal last_sys last_total < <(steal); last_kmm=$(kernel_mm_ticks)
for minute in $(seq 1 "$MINUTES"); do
  # On the clock, not 60 s after the last report: the reports' own time would add up.
  sleep $(( started + minute * 60 - $(date +%s) )) & wait $!
  line="minute $minute:"
  for i in "${!names[@]}"; do
    r=$(rss "${pids[$i]}")
    [ "$r" = 0 ] && { echo "soak: ${names[$i]} (pid ${pids[$i]}) is gone" >&2; failed=1; }
    line+=" ${names[$i]}=$r"
    if [ "$minute" -eq 1 ]; then base[${names[$i]}]=$r
    elif [ $(( r - ${base[${names[$i]}]} )) -gt 2048 ]; then
      echo "soak: ${names[$i]}'s RSS grew from ${base[${names[$i]}]} to $r kB since minute 1" >&2; failed=1
    fi
  done
  line+=" churn_echo=$(churn_rss)"
  line+=" | lossless: $(cat "$WORK/echo.stats" 2>/dev/null || echo 'lines=0 lost=0')"
  line+=" | commands: sent=$(stat_of sent "$WORK/cmd.out") answered=$(stat_of answered "$WORK/cmd.out")"
  line+=" | lateness p99 $(lateness_of_minute "$WORK/cmd.out") ms"
  m=$(majflt "$SIM"); read -r st sy tot < <(steal)
  pct() { awk -v a="$1" -v b=$(( tot - last_total )) 'BEGIN { printf "%.2f", (b > 0 ? 100 * a / b : 0) }'; }
  line+=" | sim major faults $(( m - last_majflt )), steal $(pct $(( st - last_steal ))) %, kernel time $(pct $(( sy - last_sys ))) %"
  k=$(kernel_mm_ticks)
  line+=", kernel memory work $(( (k - last_kmm) * 10 )) ms"
  last_majflt=$m; last_steal=$st; last_sys=$sy; last_total=$tot; last_kmm=$k
  echo "$line"
done

wait "$CMD"; cmd_rc=$?
kill -TERM "$CHURN_PID" 2>/dev/null; wait "$CHURN_PID" 2>/dev/null; CHURN_PID=""
if [ -n "$GUI" ]; then wait "$GUI"; gui_rc=$?; else gui_rc=0; fi
kill -INT "$SIM"; wait "$SIM"; sim_rc=$?
sleep 2; kill -TERM "$ECHO" 2>/dev/null; wait "$ECHO"; wait "$CHECKER"
PIDS=()
final=$(grep final "$WORK/cmd.out")
echo "commands: ${final#commander: final }"
echo "lossless echo: $(cat "$WORK/echo.stats")"
[ -n "$GUI" ] && echo "gui: $(tail -1 "$WORK/gui.out")"
[ "$cmd_rc" -eq 0 ] || { echo "soak: commands unanswered (soak_commander exit $cmd_rc)" >&2; cat "$WORK/cmd.err" >&2; failed=1; }
[ "$sim_rc" -eq 0 ] || { echo "soak: the sim exited $sim_rc" >&2; cat "$WORK/sim.out" >&2; failed=1; }
[ "$gui_rc" -eq 0 ] || { echo "soak: the GUI exited $gui_rc" >&2; cat "$WORK/gui.out" >&2; failed=1; }
lost=$(stat_of lost "$WORK/echo.stats"); lines=$(stat_of lines "$WORK/echo.stats")
[ "${lost:-1}" -eq 0 ] || { echo "soak: the lossless echo lost $lost samples" >&2; failed=1; }
# The sim steps at 1 kHz except while paused (a pause lasts 100 ms, one command in twenty).
[ "${lines:-0}" -ge $(( SECONDS_TOTAL * 800 )) ] || { echo "soak: the lossless echo printed only $lines lines" >&2; failed=1; }
[ "$failed" -eq 0 ] && echo "soak: PASS" || echo "soak: FAIL" >&2
exit "$failed"
