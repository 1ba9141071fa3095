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
  # The GUI opens a window through GLFW's X11 backend (XWayland counts): DISPLAY, not
  # WAYLAND_DISPLAY, decides. Without it, sightline renders headless by itself.
  if [ -n "${DISPLAY:-}" ]; then
    echo "== sightline: opening the GUI"
    exec "$bin/sightline" "$@"
  fi
  # The demo's defaults, each only where the caller's arguments do not set it.
  defaults=()
  given() { local f; for f in "${@:2}"; do [ "$f" = "$1" ] || [[ "$f" == "$1="* ]] && return 0; done; return 1; }
  given --frames "$@" || defaults+=(--frames 240)
  given --size "$@" || defaults+=(--size 1280x720)
  given --screenshot "$@" || defaults+=(--screenshot "$out/sightline.png")
  echo "== sightline --headless: no display (DISPLAY unset), rendering a screenshot"
  "$bin/sightline" --headless "${defaults[@]}" "$@"
fi
