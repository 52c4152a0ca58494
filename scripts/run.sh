#!/usr/bin/env bash
# The main job: the paper's experiment (3 demands x 4 CAV penetrations, 30 simulated minutes
# each, seed 1) through the ROS 2 graph (its nodes composed in one process per run, over DDS), into
# results/ (results.csv, report.md, plots).
# Bootstraps the environment first (idempotent). Extra arguments go to `rampgame sweep`
# (e.g. --seeds 1,2,3 --jobs 2 --mode direct, or --graph processes: one process per node); finished runs
# are skipped unless --force.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$repo/scripts/bootstrap.sh"
# shellcheck source=scripts/env.sh
source "$repo/scripts/env.sh"
cd "$repo"
# the main job's graph is composed in one process; with another --mode (direct: no DDS graph) there is none to arrange
graph=(--graph composed)
previous=""
for arg in "$@"; do
  if { [ "$previous" = --mode ] && [ "$arg" != ros ]; } || { [[ "$arg" == --mode=* ]] && [ "$arg" != --mode=ros ]; }; then
    graph=()
  fi
  previous="$arg"
done
rampgame_exec --replace rampgame_bringup rampgame sweep --mode ros "${graph[@]}" --out results "$@"
