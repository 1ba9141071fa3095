# Shared by the end-to-end DDS scripts: a test-unique domain, a scratch dir, bounded waits and
# the /dev/shm leftover check. Sourced, not run.
set -u
# As root, each script runs with a /dev/shm of its own (a private mount namespace and tmpfs): its
# processes share Fast DDS's shared memory with each other and with no other test, so scripts
# run side by side and check_shm sees only what this one left. (Side by side on one /dev/shm,
# Fast DDS left other tests' port semaphores behind.) Without root: the machine's /dev/shm.
if [ -z "${SIGHTLINE_E2E_OWN_SHM:-}" ] && [ "$(id -u)" = 0 ] && command -v unshare >/dev/null; then
  export SIGHTLINE_E2E_OWN_SHM=1
  exec unshare --mount --propagation private bash -c \
    'mount -t tmpfs -o size=512m,mode=1777 sightline-e2e /dev/shm && exec bash "$0" "$@"' "$0" "$@"
fi
DOMAIN=$(( 10 + ( $$ * 7 + ${DOMAIN_OFFSET:-0} ) % 220 ))
VEHICLE="e2e-$$"
WORK=$(mktemp -d)
PIDS=()
shm_list() { ls /dev/shm 2>/dev/null | grep -E '^(sem\.)?fastrtps_' | sort; }
SHM_BEFORE=$(shm_list)
fail() { echo "FAIL: $*" >&2; exit 1; }
cleanup() {
  for p in "${PIDS[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${PIDS[@]}"; do wait "$p" 2>/dev/null || true; done
  rm -rf "$WORK"
}
trap cleanup EXIT
# wait_pid PID SECONDS: waits for PID to exit (bounded), sets WAIT_RC.
wait_pid() {
  local pid=$1 limit=$2 t=0
  while kill -0 "$pid" 2>/dev/null; do
    sleep 0.1; t=$((t + 1))
    if [ "$t" -ge $((limit * 10)) ]; then kill -KILL "$pid" 2>/dev/null; wait "$pid" 2>/dev/null; fail "pid $pid did not exit within ${limit}s"; fi
  done
  wait "$pid"; WAIT_RC=$?
}
# wait_lines FILE PATTERN N SECONDS: waits until FILE has N lines matching PATTERN (grep -E);
# fails after SECONDS. A condition to wait for, not a time: a loaded machine only takes longer.
wait_lines() {
  local file=$1 pattern=$2 n=$3 limit=$4 t=0
  local count
  until count=$(grep -cE -- "$pattern" "$file" 2>/dev/null); [ "${count:-0}" -ge "$n" ]; do
    sleep 0.1; t=$((t + 1))
    [ "$t" -lt $((limit * 10)) ] || fail "$file: fewer than $n lines matching '$pattern' after ${limit}s"
  done
}
# Every /dev/shm/fastrtps_* created during the test must be gone (participants deleted). Files
# another live process still maps, or holds open (a segment's `_el` lock file is open, not
# mapped), are that process's (a concurrent suite, another Fast DDS user): only the new files
# no process uses any more count as ours, left behind.
shm_in_use() { grep -qs "/dev/shm/$1" /proc/[0-9]*/maps || ls -l /proc/[0-9]*/fd 2>/dev/null | grep -qF "/dev/shm/$1"; }
# Looked at twice, a second apart: a test running beside this one may be between unmapping a
# segment and removing it (only a file still there and unused the second time is ours).
check_shm() {
  local left="" f
  sleep 0.2
  for f in $(comm -13 <(echo "$SHM_BEFORE") <(shm_list)); do
    [ -e "/dev/shm/$f" ] || continue
    shm_in_use "$f" || left="$left $f"
  done
  [ -n "$left" ] || return 0
  sleep 1
  local still=""
  for f in $left; do
    [ -e "/dev/shm/$f" ] && ! shm_in_use "$f" && still="$still $f"
  done
  [ -z "$still" ] || fail "left in /dev/shm:$still"
}

# Step lateness, as soak_commander reports it (dds.e2e_storm, dds.e2e_kill).
# p99s FILE FROM: the lateness_p99_max_ms of FILE's report lines from t >= FROM s, one a line.
p99s() {
  awk -v from="$2" 'match($0, /t=[0-9]+s/) { t = substr($0, RSTART + 2, RLENGTH - 3) + 0 }
    t >= from && match($0, /lateness_p99_max_ms=[0-9.]+/) { print substr($0, RSTART + 20) + 0 }' "$1"
}
median() { sort -g | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }
# check_lateness QUIET MEASURED WHAT SIM_LOG SANITIZED: fails unless MEASURED <= 2 x QUIET, the
# quiet value taken as at least 0.125 ms (an eighth of a 1 ms step: below it the p99 is the
# kernel's wake-up jitter). Not checked under a sanitizer, nor where SIM_LOG says the sim was
# refused --rt-priority (its thread then shares the cores with its own DDS threads).
check_lateness() {
  local quiet=$1 measured=$2 what=$3 log=$4 sanitized=$5
  if grep -q "rt-priority" "$log"; then
    echo "not checked: $(grep rt-priority "$log")"
  elif [ -z "$sanitized" ]; then
    awk -v q="$quiet" -v m="$measured" 'BEGIN { if (q < 0.125) q = 0.125; exit !(m <= 2 * q) }' \
      || fail "$what: lateness p99 ${measured} ms, more than twice the quiet ${quiet} ms"
  fi
}
