"""kfgrade: an autograder for the keyframe-animation assignment (keyframe_sample.cpp)."""

from .pipeline import grade_submission
from .result import Diagnosis, PartResult, Report, Status

__all__ = ["Diagnosis", "PartResult", "Report", "Status", "grade_submission"]
