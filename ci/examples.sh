#!/usr/bin/env bash
# The main job on the bundled examples: set up, then grade the template, the model
# answer and each example submission in examples/.
set -euo pipefail
cd "$(dirname "$0")/.."
ci/setup.sh
for f in student_template/keyframe_sample.cpp reference/keyframe_sample.cpp examples/*.cpp; do
  echo "== $f"
  .venv/bin/kfgrade grade "$f"
  echo
done
