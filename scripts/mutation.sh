#!/usr/bin/env bash
# Mutation testing of named modules against their fast tests (mutmut; tests/mutation.yaml; docs/reliability.md).
# Bootstraps first (idempotent). Usage: scripts/mutation.sh MODULE [MODULE ...] | all   [--min-score 0.85]
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$repo/scripts/bootstrap.sh"
# shellcheck source=scripts/env.sh
source "$repo/scripts/env.sh"
# the per-step kernels run interpreted, from the same source: a mutant is tested as written, not recompiled
export NUMBA_DISABLE_JIT=1
exec python "$repo/scripts/mutation.py" "$@"
