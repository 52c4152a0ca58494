#!/usr/bin/env bash
# All tests. Bootstraps the environment (idempotent), then runs pytest on the packages' unit tests
# (src/<pkg>/test/) and the system tests (tests/), the testpaths of pytest.ini.
# Extra arguments are passed to pytest (e.g. -k radar, -x).
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$repo/scripts/bootstrap.sh"
# shellcheck source=scripts/env.sh
source "$repo/scripts/env.sh"
cd "$repo"
exec python -m pytest "$@"
