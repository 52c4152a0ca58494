#!/usr/bin/env bash
# The main job. Bootstraps the environment (idempotent), then runs the experiment.
# Extra arguments are passed to the `rampgame` command.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$repo/scripts/bootstrap.sh"
# shellcheck source=scripts/env.sh
source "$repo/scripts/env.sh"
cd "$repo"
rampgame_exec rampgame_bringup rampgame smoke --out results/smoke "$@"
