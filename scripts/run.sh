#!/usr/bin/env bash
# The main job: set up, build, then run the GUI when a display exists, otherwise the headless
# demo (the orbit scenario's CSV with a summary, and a screenshot of the GUI).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
"$root/scripts/build.sh" "$root/build" -DCMAKE_BUILD_TYPE=Release
bin="$root/build/bin"
out="$root/out"
mkdir -p "$out"
echo "== sightline-sim: the line-of-sight orbit, 10 s (CSV: $out/orbit.csv)"
"$bin/sightline-sim" --scenario orbit --csv "$out/orbit.csv"
if [ -x "$bin/sightline" ]; then
  if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
    echo "== sightline: opening the GUI"
    exec "$bin/sightline" "$@"
  fi
  echo "== sightline --headless: no display, rendering a screenshot ($out/sightline.png)"
  "$bin/sightline" --headless --frames 240 --size 1280x720 --screenshot "$out/sightline.png" "$@"
fi
