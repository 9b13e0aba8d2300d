#!/usr/bin/env bash
# The whole test suite: set up, check the reference against its goldens, run pytest.
set -euo pipefail
cd "$(dirname "$0")/.."
ci/setup.sh
.venv/bin/kfgrade reference --check
.venv/bin/pytest -q "$@"
