"""Moodle VPL: grading inside VPL's jail (evaluate.py) and the activity's files (bundle.py).

VPL runs an action's script (vpl_evaluate.sh) with the submitted files and the
activity's execution files in one folder, then runs the vpl_execution it left and
reads the grade and comments from that program's stdout. The bundle's evaluate
script grades right away, while the execution files that are secret (an
instructor's own model answer, the seed of the random scenarios) are still there,
deletes them, and leaves a vpl_execution that only prints the finished result.
"""

from .bundle import write_bundle
from .evaluate import SECRET_FILES, SUBMISSION, VplAnswer, VplEnvironment, evaluate, find_submission, submitted_secrets

__all__ = ["SECRET_FILES", "SUBMISSION", "VplAnswer", "VplEnvironment", "evaluate", "find_submission", "submitted_secrets",
           "write_bundle"]
