#!/usr/bin/env bash
# Sets up, builds and runs every test: Release (all labels; the e2e and docs labels three
# more times with one core kept busy by a busy loop this script starts and stops), then AddressSanitizer +
# UndefinedBehaviorSanitizer (whole suite), then ThreadSanitizer (label tsan), then the libFuzzer
# targets of tests/fuzz (clang, ASan + UBSan) for SIGHTLINE_FUZZ_SECONDS (60) each.
# SIGHTLINE_SKIP_SANITIZERS=1 runs the Release pass only.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
jobs="${SIGHTLINE_JOBS:-$(nproc)}"
export CTEST_OUTPUT_ON_FAILURE=1

echo "== Release build and tests"
"$root/scripts/build.sh" "$root/build" -DCMAKE_BUILD_TYPE=Release
(cd "$root/build" && ctest -j "$jobs" --timeout 300)

# The end-to-end tests and the documented sessions wait for conditions, never for time: they
# must pass on a loaded machine too. Three more passes, with one core kept busy meanwhile.
echo "== e2e and docs, three more passes, one core kept busy"
bash -c 'while :; do :; done' &
load_pid=$!
trap 'kill "$load_pid" 2>/dev/null || true' EXIT
(cd "$root/build" && ctest -L "e2e|docs" --repeat until-fail:3 --timeout 300)
kill "$load_pid"; wait "$load_pid" 2>/dev/null || true
trap - EXIT

[ "${SIGHTLINE_SKIP_SANITIZERS:-0}" = 1 ] && exit 0

echo "== AddressSanitizer + UndefinedBehaviorSanitizer"
"$root/scripts/build.sh" "$root/build-asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DSIGHTLINE_SANITIZE=address,undefined -DSIGHTLINE_WITH_BENCH=OFF
logs="$root/build-asan/sanitizer-logs"; rm -rf "$logs"; mkdir -p "$logs"
# Fast DDS's writer destructor trips new-delete-type-mismatch (DESIGN.md, sanitizer facts).
export ASAN_OPTIONS="new_delete_type_mismatch=0:detect_leaks=1:abort_on_error=1:log_path=$logs/asan"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:log_path=$logs/ubsan"
# Every test but five long flights whose value is their numbers, not memory safety: vnhc-station's
# four 600 s goal flights and the figures (which fly the same 600 s cases) take 5-20 minutes each
# under ASan + UBSan (about 115x Release). The same code runs here in the shorter station tests.
# And the soak: its promise is flat RSS, and under ASan RSS is the allocator's quarantine filling.
(cd "$root/build-asan" && ctest -j "$jobs" --timeout 600 \
   -E '^(VnhcStation\.(HoldsPointingAltitudeAndRadiusInTheReadmesWind|HoldsThemInTwiceThatWind|RecoversFromTheVerticalKick|KeepsTheCalmOrbitToRoundOff)|docs\.figures_up_to_date|soak\.two_minutes)$')
if compgen -G "$logs/*" >/dev/null; then echo "sanitizer reports:"; cat "$logs"/*; exit 1; fi
unset ASAN_OPTIONS UBSAN_OPTIONS

echo "== ThreadSanitizer (label tsan)"
"$root/scripts/build.sh" "$root/build-tsan" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DSIGHTLINE_SANITIZE=thread -DSIGHTLINE_WITH_BENCH=OFF
tlogs="$root/build-tsan/sanitizer-logs"; rm -rf "$tlogs"; mkdir -p "$tlogs"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:log_path=$tlogs/tsan${SIGHTLINE_TSAN_SUPPRESSIONS:+:suppressions=$SIGHTLINE_TSAN_SUPPRESSIONS}"
(cd "$root/build-tsan" && ctest -j "$jobs" -L tsan --timeout 600)
if compgen -G "$tlogs/*" >/dev/null; then echo "sanitizer reports:"; cat "$tlogs"/*; exit 1; fi
unset TSAN_OPTIONS

seconds="${SIGHTLINE_FUZZ_SECONDS:-60}"
echo "== libFuzzer: scenario YAML and Command CDR, ${seconds} s each (clang, ASan + UBSan)"
fuzz="$root/build-fuzz"
CC=clang CXX=clang++ cmake -S "$root" -B "$fuzz" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DSIGHTLINE_FUZZ=ON -DSIGHTLINE_SANITIZE=address,undefined -DSIGHTLINE_WITH_GUI=OFF \
  -DSIGHTLINE_WITH_BENCH=OFF >/dev/null
ninja -C "$fuzz" -j "$jobs" fuzz_scenario_yaml fuzz_command_cdr make_command_seeds
export ASAN_OPTIONS="new_delete_type_mismatch=0:detect_leaks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
(cd "$fuzz" && ctest -L fuzz --timeout 120)   # the regression inputs, replayed
scratch="$(mktemp -d)"; trap 'rm -rf "$scratch"' EXIT
mkdir -p "$scratch"/{seeds,corpus}/{scenario_yaml,command_cdr} "$scratch/cwd" "$fuzz/artifacts"
cp "$root"/scenarios/*.yaml "$root"/tests/fuzz/seeds/scenario_yaml/* "$scratch/seeds/scenario_yaml/"
"$fuzz/bin/make_command_seeds" "$scratch/seeds/command_cdr"
for name in scenario_yaml command_cdr; do
  # In an empty working directory: a fuzzed reset resolves YAML paths relative to it.
  if ! (cd "$scratch/cwd" && "$fuzz/bin/fuzz_$name" -max_total_time="$seconds" -timeout=10 -print_final_stats=1 \
          -artifact_prefix="$fuzz/artifacts/$name-" "$scratch/corpus/$name" "$scratch/seeds/$name" \
          >"$fuzz/fuzz_$name.log" 2>&1); then
    tail -40 "$fuzz/fuzz_$name.log"
    echo "fuzz_$name found a failing input (in $fuzz/artifacts/); fix it, then keep the input in" \
         "tests/fuzz/regressions/$name/"
    exit 1
  fi
  grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb|Done [0-9]+ runs" "$fuzz/fuzz_$name.log" | sed "s/^/fuzz_$name: /"
done
echo "== all test passes green"
