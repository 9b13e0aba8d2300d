#!/bin/bash
# kfgrade for Moodle VPL: the debug action, the same build as run.
exec bash ./vpl_run.sh "$@"
