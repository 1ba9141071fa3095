#!/usr/bin/env bash
# Regenerates the paper's Figures 1-7 (and the same experiments under vnhc-level and
# vnhc-attract), the yaw-offset recovery, the wind cases with vnhc-station and the real vehicle
# (rotors, a wrong mass, a noisy state) from sightline-sim CSVs into docs/figures/. See
# docs/figures.md.
#
#   scripts/figures.sh [BUILD_DIR [OUT_DIR]]   # defaults: build (the repo's build/), docs/figures
# (tests/docs/figures_test.cmake writes into OUT_DIR and compares with the committed figures)
#
# Needs a built sightline-sim (BUILD_DIR/bin/sightline-sim) and Debian's python3-matplotlib.
# The CSVs go to a temporary directory that is removed on exit; only the PNGs are kept.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
out="${2:-$root/docs/figures}"

sim=""
for cand in "$build/bin/sightline-sim" "$build/sightline-sim"; do
  if [[ -x "$cand" && ! -d "$cand" ]]; then sim="$cand"; break; fi
done
if [[ -z "$sim" ]]; then
  echo "figures.sh: no executable sightline-sim in '$build/bin/' (build it first, e.g. scripts/build.sh build)" >&2
  exit 1
fi

# Debian's interpreter: the python3 on PATH may be another one without matplotlib.
py=/usr/bin/python3
if [[ ! -x "$py" ]] || ! "$py" -c 'import matplotlib, numpy, PIL' 2>/dev/null; then
  echo "figures.sh: $py cannot import matplotlib/numpy; install the Debian package python3-matplotlib" \
       "(apt-get install python3-matplotlib)" >&2
  exit 1
fi

tmp="$(mktemp -d "${TMPDIR:-/tmp}/sightline-figures.XXXXXX")"
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$out"

# Every run logs every 10th step (dt = 1 ms -> one row per 10 ms; the first and the last state
# are always logged). Exit 3 = the run left the regular set: expected here, the CSV is complete
# up to the violating state. Any other non-zero exit fails the script.
every=10
runs=(
  # name           sightline-sim arguments
  "orbit          --scenario orbit"
  "kick_k0        --scenario vertical-kick --k-z 0 --duration 20"
  "kick_k5        --scenario vertical-kick --k-z 5 --duration 20"
  "kick_level     --scenario vertical-kick --law vnhc-level --duration 20"
  "kick_attract   --scenario vertical-kick --law vnhc-attract --duration 20"
  "orbit20_vnhc   --scenario orbit --law vnhc --duration 20"
  "orbit20_level  --scenario orbit --law vnhc-level --duration 20"
  "orbit20_attract --scenario orbit --law vnhc-attract --duration 20"
  "yaw_vnhc       --scenario yaw-offset --duration 20"
  "yaw_level      --scenario yaw-offset --law vnhc-level --duration 20"
  "yaw_attract    --scenario yaw-offset --law vnhc-attract --duration 20"
  "wind_level     --scenario $root/scenarios/wind.yaml --law vnhc-level --duration 120"
  "wind_attract   --scenario $root/scenarios/wind.yaml --law vnhc-attract --duration 120"
  "wind_lee       --scenario $root/scenarios/wind.yaml --law lee-se3 --duration 120"
  "wind_station   --scenario $root/scenarios/wind.yaml --law vnhc-station --duration 600"
  "wind2_station  --scenario $root/scenarios/strong-wind.yaml --law vnhc-station --duration 600"
  "kick_station   --scenario vertical-kick --law vnhc-station --duration 600"
  "orbit_station  --scenario orbit --law vnhc-station --duration 600"
  "cf_fall        --scenario $tmp/cf_fall.yaml --duration 6"
)
# A real vehicle (docs/laws.md, "A real vehicle"). The Crazyflie falling at 3 m/s on its orbit:
# more than its rotors give.
cat >"$tmp/cf_fall.yaml" <<EOF
vehicle: {preset: crazyflie}
initial: {orbit: {vertical_speed: -3.0}}
sim: {law: lee-se3}
EOF
# The vertical kick with the law believing the mass 10 % high, under each law that holds it.
{ echo "initial: {orbit: {vertical_speed: 0.2}}"; echo "law_model: {mass: 1.1}"; } >"$tmp/mass.yaml"
for law in vnhc-level vnhc-attract lee-se3 vnhc-station; do
  runs+=("mass_${law//-/_} --scenario $tmp/mass.yaml --law $law --duration 30")
done
# vnhc-station in the README's wind with a noisy velocity, across observer bandwidths: the
# observer differentiates velocity, so its bandwidth trades wind rejection against noise.
for noise in 0 0.001 0.01; do
  { cat "$root/scenarios/wind.yaml"; echo "estimate: {seed: 1, velocity_noise: $noise}"; } >"$tmp/noise_$noise.yaml"
  for bw in 5 10 20 40 80; do
    runs+=("trade_${noise}_$bw --scenario $tmp/noise_$noise.yaml --law vnhc-station --observer-bandwidth $bw --duration 30")
  done
done

echo "sightline-sim: $sim"
i=0
for spec in "${runs[@]}"; do
  i=$((i + 1))
  read -r name args <<<"$spec"
  read -r -a argv <<<"$args"
  echo "run $i/${#runs[@]} $name: sightline-sim ${argv[*]} --csv-every $every"
  if "$sim" "${argv[@]}" --csv-every "$every" --csv "$tmp/$name.csv" \
       >"$tmp/$name.log" 2>"$tmp/$name.err"; then
    rc=0
  else
    rc=$?
  fi
  case "$rc" in
    0) ;;
    3) echo "    (exit 3, expected) $(cat "$tmp/$name.err")" ;;
    *) echo "figures.sh: sightline-sim failed (exit $rc) for run $name:" >&2
       cat "$tmp/$name.err" >&2
       exit 1 ;;
  esac
  echo "$rc" >"$tmp/$name.rc"
done

"$py" "$root/scripts/figures.py" "$tmp" "$out"
echo "figures written to $out"
