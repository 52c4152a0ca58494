#!/usr/bin/env bash
# The long safety campaign (issue #7; docs/reliability.md): the paper's grid for several seeds,
# harder layouts and demands, and degraded sensing/communication, each a `rampgame sweep` into
# $STRESS_OUT/<campaign>/, then one safety table over all of them (`rampgame safety`).
# Bootstraps first (idempotent). Settings (environment):
#   STRESS_OUT (results/stress)  STRESS_SEEDS (1,2,3,4,5)  STRESS_EXTRA_SEEDS (1,2: the other campaigns)
#   STRESS_DURATION (1800 s of demand)  STRESS_MODE (direct; ros runs the DDS graph)  STRESS_JOBS (cores)
# Usage: scripts/stress.sh [CAMPAIGN ...]   (default: all; names as in the list below)
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo"
scripts/bootstrap.sh
# shellcheck disable=SC1091
source scripts/env.sh

out=${STRESS_OUT:-results/stress}
seeds=${STRESS_SEEDS:-1,2,3,4,5}
extra_seeds=${STRESS_EXTRA_SEEDS:-1,2}
common=(--duration "${STRESS_DURATION:-1800}" --mode "${STRESS_MODE:-direct}" --jobs "${STRESS_JOBS:-$(nproc)}")
configs=src/rampgame_experiments/config/stress

campaign() {  # NAME SWEEP-ARGS...: one sweep; a failed run is reported by the sweep and the campaign goes on
  local name=$1
  shift
  echo "== $name" >&2
  (rampgame_exec --replace rampgame_bringup rampgame sweep --out "$out/$name" "${common[@]}" "$@" >/dev/null) \
    || echo "== $name: some runs failed (see $out/$name/results.csv)" >&2
}

wanted=("$@")
[ ${#wanted[@]} -gt 0 ] || wanted=(grid over_capacity short_zone three_lanes radar_noise_x3 v2v_loss_20
                                 v2v_delay_3 degraded_all)
for name in "${wanted[@]}"; do
  case $name in
    grid) campaign grid --seeds "$seeds" ;;
    over_capacity) campaign over_capacity --demands 4000,4800 --seeds "$extra_seeds" ;;
    short_zone) campaign short_zone --demands 2400,3400 --seeds "$extra_seeds" --config "$configs/short_zone.yaml" ;;
    three_lanes) campaign three_lanes --demands 5100 --seeds "$extra_seeds" --config "$configs/three_lanes.yaml" ;;
    radar_noise_x3 | v2v_loss_20 | v2v_delay_3 | degraded_all)
      campaign "$name" --demands 3400 --penetrations 0.3,0.7,1 --seeds "$extra_seeds" --config "$configs/$name.yaml" ;;
    *) echo "stress.sh: unknown campaign $name" >&2; exit 2 ;;
  esac
done
(rampgame_exec --replace rampgame_bringup rampgame safety "$out")
