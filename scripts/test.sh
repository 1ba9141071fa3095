#!/usr/bin/env bash
# Sets up, builds and runs every test (docs/testing.md; README, "Tests"):
#   1. Release: build, then every test;
#   2. the e2e and docs labels three more times, with one core kept busy by a busy loop this
#      script starts and stops;
#   3. AddressSanitizer + UndefinedBehaviorSanitizer: the whole suite;
#   4. ThreadSanitizer: the label tsan (its tree builds only what those tests run, with CMake's
#      default generator, Unix Makefiles, so that a generator-only bug fails here too);
#   5. libFuzzer (clang, ASan + UBSan): the kept regression inputs, then both targets for
#      SIGHTLINE_FUZZ_SECONDS (60) each, side by side.
# The three sanitizer trees build in the background, one after another, under SCHED_IDLE from
# the moment the Release tree is built: they take only the CPU the test passes leave idle (those
# wait on discovery, sleeps and other processes most of the time), so the tests see the load
# they saw before and the builds cost little wall time. After each pass no process the pass
# started may still run (check_leftovers). The stage times are printed at the end.
#   scripts/test.sh --quick            the Release build and tests only (the local loop)
#   SIGHTLINE_SKIP_SANITIZERS=1        passes 1 and 2 only
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
quick=0
case "${1:-}" in
  --quick) quick=1 ;;
  "") ;;
  *) echo "usage: scripts/test.sh [--quick]" >&2; exit 2 ;;
esac
"$root/scripts/setup.sh"
jobs="${SIGHTLINE_JOBS:-$(nproc)}"
export CTEST_OUTPUT_ON_FAILURE=1
logs_dir="$root/build/test-logs"

# --- stage times ------------------------------------------------------------------------------
t_begin=$(date +%s)
stages=()
stage_t0=0
stage() { stage_t0=$(date +%s); echo "== $*"; }
stage_done() { stages+=("$(printf '%-44s %5d s' "$1" $(( $(date +%s) - stage_t0 )))"); }
summary() {
  local rc=$?
  echo "== stage times"
  local s
  for s in "${stages[@]}"; do echo "   $s"; done
  [ -f "$logs_dir/background.times" ] && sed 's/^/   (background) /' "$logs_dir/background.times"
  echo "   total $(( $(date +%s) - t_begin )) s"
  return $rc
}

# --- processes left behind ----------------------------------------------------------------------
# Every process whose program is one of ours (a build tree's bin/) or whose command line runs a
# test or script of this checkout, other than this script, its background builds and their
# children: a test or script that started it did not stop it.
own_tree() {  # PID -> 0 if it is this script, a background build, or a descendant of either
  local p=$1 ppid stat
  # The background builds are a session of their own (setsid, its id bg_pid): any process of it
  # is theirs, whatever became of its parent (CI twice saw the ASan tree's build.sh, running,
  # reported here by the walk below).
  if [ -n "${bg_pid:-}" ] && read -r stat <"/proc/$p/stat" 2>/dev/null; then
    set -- ${stat##*) }  # after the command name: state ppid pgrp session ...
    [ "${4:-}" = "$bg_pid" ] && return 0
    p=${stat%% *}
  fi
  while [ "$p" -gt 1 ]; do
    [ "$p" = "$$" ] && return 0
    [ -n "${bg_pid:-}" ] && [ "$p" = "$bg_pid" ] && return 0
    ppid=$(awk '{ print $4 }' "/proc/$p/stat" 2>/dev/null) || return 1
    p=$ppid
  done
  return 1
}
check_leftovers() {
  local what=$1 left="" d pid exe cmd
  sleep 1  # a process that was being stopped when its test ended
  for d in /proc/[0-9]*; do
    pid=${d#/proc/}
    exe=$(readlink "$d/exe" 2>/dev/null) || continue
    cmd=$(tr '\0' ' ' <"$d/cmdline" 2>/dev/null) || continue
    case "$exe" in
      "$root"/build*/bin/*) ;;
      */bash|*/python3*) case "$cmd" in *"$root/tests/"*|*"$root/scripts/"*) ;; *) continue ;; esac ;;
      *) continue ;;
    esac
    own_tree "$pid" && continue
    left+="   pid $pid: $cmd"$'\n'
  done
  if [ -n "$left" ]; then
    echo "processes left running after $what (a test or script did not stop what it started):"
    printf '%s' "$left"
    return 1
  fi
}

trap 'summary; [ -n "${load_pid:-}" ] && kill "$load_pid" 2>/dev/null; [ -n "${bg_pid:-}" ] && kill -CONT -- -"$bg_pid" 2>/dev/null && kill -- -"$bg_pid" 2>/dev/null; true' EXIT

# --- 1. Release ---------------------------------------------------------------------------------
stage "Release build"
"$root/scripts/build.sh" "$root/build" -DCMAKE_BUILD_TYPE=Release
stage_done "Release build"
mkdir -p "$logs_dir"

# The sanitizer trees, in the background from here on (see the top of this file).
fuzz="$root/build-fuzz"
tsan_targets="core_thread_tests arrival_predictor_test dds_command_test dds_pubsub_test gui_handoff_tests ros2_test
              sightline-sweep"
# Runs in its own session under SCHED_IDLE (inherited by cmake, ninja and the compilers).
background_builds() {
  local t targets
  read -ra targets <<<"$(echo $tsan_targets)"
  rm -f "$logs_dir/background.times"
  # -O1 (and -g1, from SIGHTLINE_SANITIZE): the sanitizers' own advice, and half the compile time.
  local o1=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -DNDEBUG"
            "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -DNDEBUG")
  t=$(date +%s)
  "$root/scripts/build.sh" "$root/build-asan" "${o1[@]}" \
    -DSIGHTLINE_SANITIZE=address,undefined -DSIGHTLINE_WITH_BENCH=OFF >"$logs_dir/build-asan.log" 2>&1 || return 1
  echo "ASan + UBSan build: $(( $(date +%s) - t )) s" >>"$logs_dir/background.times"; touch "$logs_dir/asan.built"
  t=$(date +%s)
  { cmake -S "$root" -B "$root/build-tsan" "${o1[@]}" -DSIGHTLINE_SANITIZE=thread \
      -DSIGHTLINE_WITH_BENCH=OFF && cmake --build "$root/build-tsan" -j "$jobs" --target "${targets[@]}"; } \
    >"$logs_dir/build-tsan.log" 2>&1 || return 2
  echo "TSan build (Unix Makefiles, the tsan tests' targets): $(( $(date +%s) - t )) s" >>"$logs_dir/background.times"
  touch "$logs_dir/tsan.built"
  t=$(date +%s)
  { CC=clang CXX=clang++ cmake -S "$root" -B "$fuzz" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DSIGHTLINE_FUZZ=ON -DSIGHTLINE_SANITIZE=address,undefined -DSIGHTLINE_WITH_GUI=OFF -DSIGHTLINE_WITH_BENCH=OFF &&
    ninja -C "$fuzz" -j "$jobs" fuzz_scenario_yaml fuzz_command_cdr make_command_seeds; } >"$logs_dir/build-fuzz.log" 2>&1 || return 3
  echo "libFuzzer build: $(( $(date +%s) - t )) s" >>"$logs_dir/background.times"; touch "$logs_dir/fuzz.built"
}
# Label timing measures step lateness against its own quiet value: this kernel does not preempt
# its own memory work (PREEMPT_NONE), so a compiler even at SCHED_IDLE delays a SCHED_FIFO sim by
# milliseconds. Its tests run where no build runs: after the Release build when there are no
# background builds, else at the end. (Stopping the builds for them did not work: ninja starts
# each compiler in a process group of its own, out of reach of the group's SIGSTOP, and CI failed
# dds.e2e_storm with two compilers running through it.)
timing_loaded() {  # the timing tests three more times, one core kept busy
  bash -c 'while :; do :; done' &
  load_pid=$!
  (cd "$root/build" && ctest --output-on-failure -L "e2e|docs" -L timing --repeat until-fail:3 --timeout 300)
  kill "$load_pid"; wait "$load_pid" 2>/dev/null || true
  load_pid=""
}
# wait_built NAME LOG: the background chain got NAME built, or it failed (its log is shown).
wait_built() {
  local t=$(date +%s)
  while [ ! -f "$logs_dir/$1.built" ]; do
    if ! kill -0 "$bg_pid" 2>/dev/null && [ ! -f "$logs_dir/$1.built" ]; then
      tail -40 "$2"; echo "the $1 build failed (log: $2)"; exit 1
    fi
    sleep 1
  done
  echo "   (waited $(( $(date +%s) - t )) s for the $1 build)"
}
if [ "$quick" = 0 ] && [ "${SIGHTLINE_SKIP_SANITIZERS:-0}" != 1 ]; then
  rm -f "$logs_dir"/*.built
  # setsid: the chain is its own process group, so the EXIT trap stops it whole.
  export -f background_builds
  export root jobs logs_dir fuzz tsan_targets
  setsid chrt --idle 0 bash -c background_builds &
  bg_pid=$!
fi

stage "Release tests"
# Twice as many tests as cores: most of them wait (the soak, two minutes, is the longest), and
# the waits overlap (-j 4 on two cores: 154 s, -j 2: 283 s).
(cd "$root/build" && ctest --output-on-failure -j $(( 2 * jobs )) --timeout 300 -LE timing)
[ -n "${bg_pid:-}" ] || (cd "$root/build" && ctest --output-on-failure --timeout 300 -L timing)
check_leftovers "the Release tests"
stage_done "Release tests"
[ "$quick" = 1 ] && exit 0

# --- 2. e2e and docs under load ------------------------------------------------------------------
# The end-to-end tests and the documented sessions wait for conditions, never for time: they
# must pass on a loaded machine too. Three more passes, with one core kept busy meanwhile.
stage "e2e and docs, three more passes, one core kept busy"
bash -c 'while :; do :; done' &
load_pid=$!
(cd "$root/build" && ctest --output-on-failure -j "$jobs" -L "e2e|docs" -LE timing --repeat until-fail:3 --timeout 300)
kill "$load_pid"; wait "$load_pid" 2>/dev/null || true
load_pid=""
[ -n "${bg_pid:-}" ] || timing_loaded
check_leftovers "the loaded passes"
stage_done "e2e and docs under load (x3)"

[ "${SIGHTLINE_SKIP_SANITIZERS:-0}" = 1 ] && exit 0

# --- 3. ASan + UBSan ------------------------------------------------------------------------------
stage "AddressSanitizer + UndefinedBehaviorSanitizer"
wait_built asan "$logs_dir/build-asan.log"
logs="$root/build-asan/sanitizer-logs"; rm -rf "$logs"; mkdir -p "$logs"
# Fast DDS's writer destructor trips new-delete-type-mismatch (DESIGN.md, sanitizer facts).
export ASAN_OPTIONS="new_delete_type_mismatch=0:detect_leaks=1:abort_on_error=1:log_path=$logs/asan"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:log_path=$logs/ubsan"
# Every test but five long flights whose value is their numbers, not memory safety: vnhc-station's
# four 600 s goal flights and the figures (which fly the same 600 s cases) take 5-20 minutes each
# under ASan + UBSan (about 115x Release). The same code runs here in the shorter station tests.
# And the soak: its promise is flat RSS, and under ASan RSS is the allocator's quarantine filling.
(cd "$root/build-asan" && ctest --output-on-failure -j "$jobs" --timeout 600 \
   -E '^(VnhcStation\.(HoldsPointingAltitudeAndRadiusInTheReadmesWind|HoldsThemInTwiceThatWind|RecoversFromTheVerticalKick|KeepsTheCalmOrbitToRoundOff)|docs\.figures_up_to_date|soak\.two_minutes)$')
if compgen -G "$logs/*" >/dev/null; then echo "sanitizer reports:"; cat "$logs"/*; exit 1; fi
unset ASAN_OPTIONS UBSAN_OPTIONS
check_leftovers "the ASan + UBSan pass"
stage_done "ASan + UBSan tests"

# --- 4. TSan ----------------------------------------------------------------------------------------
stage "ThreadSanitizer (label tsan)"
wait_built tsan "$logs_dir/build-tsan.log"
# The tree builds only the tsan tests' targets: every test the Release tree labels tsan must be
# there (a test in a target missing from tsan_targets would be skipped without a word).
want=$(cd "$root/build" && ctest -L tsan -N | grep -c 'Test *#') || true
have=$(cd "$root/build-tsan" && ctest -L tsan -N | grep -c 'Test *#') || true
[ "$want" = "$have" ] || { echo "the TSan tree has $have tsan tests, the Release tree $want: add the missing target to tsan_targets"; exit 1; }
tlogs="$root/build-tsan/sanitizer-logs"; rm -rf "$tlogs"; mkdir -p "$tlogs"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:log_path=$tlogs/tsan${SIGHTLINE_TSAN_SUPPRESSIONS:+:suppressions=$SIGHTLINE_TSAN_SUPPRESSIONS}"
(cd "$root/build-tsan" && ctest --output-on-failure -j "$jobs" -L tsan --timeout 600)
if compgen -G "$tlogs/*" >/dev/null; then echo "sanitizer reports:"; cat "$tlogs"/*; exit 1; fi
unset TSAN_OPTIONS
check_leftovers "the TSan pass"
stage_done "TSan tests ($have)"

# --- 5. libFuzzer -----------------------------------------------------------------------------------
seconds="${SIGHTLINE_FUZZ_SECONDS:-60}"
stage "libFuzzer: scenario YAML and Command CDR, ${seconds} s each (clang, ASan + UBSan)"
wait_built fuzz "$logs_dir/build-fuzz.log"
wait "$bg_pid" || true
bg_pid=""
export ASAN_OPTIONS="new_delete_type_mismatch=0:detect_leaks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
(cd "$fuzz" && ctest --output-on-failure -L fuzz --timeout 120)   # the regression inputs, replayed
scratch="$(mktemp -d)"
mkdir -p "$scratch"/{seeds,corpus}/{scenario_yaml,command_cdr} "$scratch/cwd" "$fuzz/artifacts"
cp "$root"/scenarios/*.yaml "$root"/tests/fuzz/seeds/scenario_yaml/* "$scratch/seeds/scenario_yaml/"
"$fuzz/bin/make_command_seeds" "$scratch/seeds/command_cdr"
fuzz_pids=()
for name in scenario_yaml command_cdr; do
  # In an empty working directory: a fuzzed reset resolves YAML paths relative to it.
  (cd "$scratch/cwd" && exec "$fuzz/bin/fuzz_$name" -max_total_time="$seconds" -timeout=10 -print_final_stats=1 \
     -artifact_prefix="$fuzz/artifacts/$name-" "$scratch/corpus/$name" "$scratch/seeds/$name" \
     >"$fuzz/fuzz_$name.log" 2>&1) &
  fuzz_pids+=($!)
done
fuzz_failed=0
for i in 0 1; do
  name=$([ "$i" = 0 ] && echo scenario_yaml || echo command_cdr)
  if ! wait "${fuzz_pids[$i]}"; then
    tail -40 "$fuzz/fuzz_$name.log"
    echo "fuzz_$name found a failing input (in $fuzz/artifacts/); fix it, then keep the input in" \
         "tests/fuzz/regressions/$name/"
    fuzz_failed=1
  fi
  grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb|Done [0-9]+ runs" "$fuzz/fuzz_$name.log" | sed "s/^/fuzz_$name: /"
done
rm -rf "$scratch"
[ "$fuzz_failed" = 0 ] || exit 1
check_leftovers "the fuzzers"
stage_done "libFuzzer (2 x ${seconds} s, side by side)"

# --- 6. label timing, with no build running ----------------------------------------------------------
stage "timing tests, alone, then three passes with one core kept busy"
(cd "$root/build" && ctest --output-on-failure --timeout 300 -L timing)
timing_loaded
check_leftovers "the timing tests"
stage_done "timing tests (1 + 3 loaded)"
echo "== all test passes green"
