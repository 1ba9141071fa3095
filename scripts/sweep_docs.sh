#!/usr/bin/env bash
# Regenerates the maps docs/sweeps.md shows: the three sweeps of scenarios/sweeps/, then their
# heat maps into docs/sweeps/ (about 4 s on two cores). Prints each sweep's wall time.
#   scripts/sweep_docs.sh [BUILD_DIR [OUT_DIR]]   # defaults: build, docs/sweeps
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-build}"; out="${2:-$root/docs/sweeps}"
sweep="$build/bin/sightline-sweep"
[ -x "$sweep" ] || { echo "sweep_docs.sh: no executable $sweep (build it first, e.g. scripts/build.sh build)" >&2; exit 2; }
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
mkdir -p "$out"
for s in kick yaw-lambda wind; do
  start=$(date +%s%N)
  "$sweep" "$root/scenarios/sweeps/$s.yaml" --out "$tmp/$s" -q
  echo "sweep $s: $(( $(wc -l <"$tmp/$s/runs.csv") - 1 )) runs in $(( ($(date +%s%N) - start) / 1000000 )) ms"
done
maps="$root/scripts/sweep_maps.sh"
"$maps" "$tmp/kick/runs.csv" --x initial.orbit.vertical_speed --y gains.k_z --facet law --metric exit_time \
  --out "$out/kick_exit_time.png" --title "The vertical kick, 20 s: when each law leaves the regular set"
"$maps" "$tmp/yaw-lambda/runs.csv" --x initial.orbit.yaw_offset_deg --y gains.lambda_yaw --facet law \
  --metric t_settle --out "$out/yaw_t_settle.png" --title "The yaw offset, 20 s: the time after which e_pt and e_z stay below 1e-6"
"$maps" "$tmp/wind/runs.csv" --x "disturbance.wind[0]" --y law --metric exit_time \
  --out "$out/wind_exit_time.png" --title "A steady wind along x [N], 600 s: regular to the end?"
"$maps" "$tmp/wind/runs.csv" --x "disturbance.wind[0]" --y law --metric radius_max \
  --out "$out/wind_radius_max.png" --title "A steady wind along x [N], 600 s: the largest horizontal radius [m]"
cp "$tmp"/kick/runs.csv "$out/kick_runs.csv"; cp "$tmp"/yaw-lambda/runs.csv "$out/yaw_runs.csv"; cp "$tmp"/wind/runs.csv "$out/wind_runs.csv"
