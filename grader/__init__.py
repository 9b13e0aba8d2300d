"""kfgrade: an autograder for the keyframe-animation assignment (keyframe_sample.cpp)."""

__all__ = ["Diagnosis", "PartResult", "Report", "Status", "grade_submission"]


def __getattr__(name: str):
    # Re-exported on first use, not at import: `kfgrade grade` starts g++ before it loads
    # numpy and the pipeline (see head_start.py).
    if name == "grade_submission":
        from .pipeline import grade_submission
        return grade_submission
    if name in __all__:
        from . import result
        return getattr(result, name)
    raise AttributeError(f"module 'grader' has no attribute {name!r}")
