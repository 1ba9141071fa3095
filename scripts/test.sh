#!/usr/bin/env bash
# Sets up, builds and runs every test: Release (all labels), then AddressSanitizer +
# UndefinedBehaviorSanitizer (whole suite), then ThreadSanitizer (label tsan).
# SIGHTLINE_SKIP_SANITIZERS=1 runs the Release pass only.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
jobs="${SIGHTLINE_JOBS:-$(nproc)}"
export CTEST_OUTPUT_ON_FAILURE=1

echo "== Release build and tests"
"$root/scripts/build.sh" "$root/build" -DCMAKE_BUILD_TYPE=Release
(cd "$root/build" && ctest -j "$jobs" --timeout 300)

[ "${SIGHTLINE_SKIP_SANITIZERS:-0}" = 1 ] && exit 0

echo "== AddressSanitizer + UndefinedBehaviorSanitizer"
"$root/scripts/build.sh" "$root/build-asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DSIGHTLINE_SANITIZE=address,undefined -DSIGHTLINE_WITH_BENCH=OFF
logs="$root/build-asan/sanitizer-logs"; rm -rf "$logs"; mkdir -p "$logs"
# Fast DDS's writer destructor trips new-delete-type-mismatch (DESIGN.md, sanitizer facts).
export ASAN_OPTIONS="new_delete_type_mismatch=0:detect_leaks=1:abort_on_error=1:log_path=$logs/asan"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:log_path=$logs/ubsan"
(cd "$root/build-asan" && ctest -j "$jobs" --timeout 600)
if compgen -G "$logs/*" >/dev/null; then echo "sanitizer reports:"; cat "$logs"/*; exit 1; fi
unset ASAN_OPTIONS UBSAN_OPTIONS

echo "== ThreadSanitizer (label tsan)"
"$root/scripts/build.sh" "$root/build-tsan" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DSIGHTLINE_SANITIZE=thread -DSIGHTLINE_WITH_BENCH=OFF
tlogs="$root/build-tsan/sanitizer-logs"; rm -rf "$tlogs"; mkdir -p "$tlogs"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:log_path=$tlogs/tsan${SIGHTLINE_TSAN_SUPPRESSIONS:+:suppressions=$SIGHTLINE_TSAN_SUPPRESSIONS}"
(cd "$root/build-tsan" && ctest -j "$jobs" -L tsan --timeout 600)
if compgen -G "$tlogs/*" >/dev/null; then echo "sanitizer reports:"; cat "$tlogs"/*; exit 1; fi
echo "== all test passes green"
