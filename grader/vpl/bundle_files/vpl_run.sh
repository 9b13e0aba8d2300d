#!/bin/bash
# kfgrade for Moodle VPL: the run action (written by `kfgrade vpl-bundle`).
# Builds the submitted keyframe_sample.cpp with freeglut into vpl_wexecution, which
# VPL runs in its graphical (VNC) window.
. ./vpl_environment.sh

source_file=""
while IFS= read -r name; do
  lower=$(basename "$name" | tr '[:upper:]' '[:lower:]')
  if [ "$lower" = "keyframe_sample.cpp" ] && { [ -z "$source_file" ] || [ "$(basename "$name")" = "keyframe_sample.cpp" ]; }; then
    source_file=$name
  fi
done <<< "$VPL_SUBFILES"

if [ -z "$source_file" ] || [ ! -f "$source_file" ]; then
  echo "No keyframe_sample.cpp among the submitted files. / 提出ファイルに keyframe_sample.cpp がありません。"
  exit 0
fi
rm -f kfgrade_reference.cpp kfgrade_seed
g++ -std=c++17 -O2 -I. -o vpl_wexecution "$source_file" keyframe_framework.cpp -lglut -lGLU -lGL
