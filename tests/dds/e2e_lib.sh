# Shared by the end-to-end DDS scripts: a test-unique domain, a scratch dir, bounded waits and
# the /dev/shm leftover check. Sourced, not run.
set -u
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
# another live process still maps are that process's (a concurrent suite, another Fast DDS
# user): only the new files nobody maps any more count as ours, left behind.
check_shm() {
  local left="" f
  sleep 0.2
  for f in $(comm -13 <(echo "$SHM_BEFORE") <(shm_list)); do
    [ -e "/dev/shm/$f" ] || continue
    grep -qs "/dev/shm/$f" /proc/[0-9]*/maps || left="$left $f"
  done
  [ -z "$left" ] || fail "left in /dev/shm:$left"
}
