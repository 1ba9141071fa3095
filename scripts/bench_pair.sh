#!/usr/bin/env bash
# Compares two builds' core_bench fairly on a machine whose speed drifts: for each law, runs the
# fleet benchmarks with BASE's binary and then with NEW's, so a drift hits both alike, and prints
# one line per benchmark: name, BASE's and NEW's vehicle-steps/s (medians of 5), the change.
# Usage: scripts/bench_pair.sh BASE/core_bench NEW/core_bench     (docs/benchmarks.md)
set -euo pipefail
[ $# -eq 2 ] && [ -x "$1" ] && [ -x "$2" ] || { echo "usage: $0 BASE/core_bench NEW/core_bench" >&2; exit 2; }
for law in 0 1 2 3 4 5 6; do
  filter="BM_Fleet/law:$law/n:1024|BM_FleetCrazyflie/law:$law/noise:(0|1)"
  for bin in "$1" "$2"; do
    "$bin" --benchmark_filter="$filter" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true 2>/dev/null |
      awk -v which="$bin" '/median/ { sub(/vehicle_steps=/, "", $7); sub(/M\/s/, "", $7); print $1, which, $7 * 1e6 }'
  done
done | awk '{ v[$1, ++n[$1]] = $3; order[$1] = NR } END {
  for (k in order) printf "%-55s %.3g %.3g %+.1f%%\n", k, v[k, 1], v[k, 2], 100 * (v[k, 2] / v[k, 1] - 1) }' | sort
