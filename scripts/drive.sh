#!/usr/bin/env bash
# Drive a vehicle yourself among the CAVs (issue #8): the graph in real time with sumo-gui
# (CAVs coloured by role, radar range drawn), game markers and a bag, and the teleop keys in
# this terminal (w/s accelerate/brake, a/d lane left/right, space coast, q quit).
# Bootstraps first (idempotent). Arguments go to `rampgame drive`, e.g. --vehicle ramp.7,
# --penetration 1, --no-gui (needs no display); output in results/drive (metrics.json, bag/).
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo"
scripts/bootstrap.sh >&2
# shellcheck disable=SC1091
source scripts/env.sh
rampgame_exec --replace rampgame_bringup rampgame drive "$@"
