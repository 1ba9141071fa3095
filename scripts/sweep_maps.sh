#!/usr/bin/env bash
# Heat maps of a sightline-sweep runs.csv (docs/sweeps.md). Needs Debian's python3-matplotlib;
# calls /usr/bin/python3, as figures.sh does, so a python3 earlier on PATH without it is not used.
#   scripts/sweep_maps.sh RUNS.csv [--x AXIS] [--y AXIS] [--facet AXIS] [--metric COLUMN] [--out PNG]
set -euo pipefail
exec /usr/bin/python3 "$(dirname "${BASH_SOURCE[0]}")/sweep_maps.py" "$@"
