"""The grading service: `kfgrade serve`, an HTTP API and pages over a persisted job queue."""

from .app import ServiceConfig, create_app
from .jobs import JobState, JobStore, NewJob, QueueFull
from .workers import Grading, WorkerPool

__all__ = ["Grading", "JobState", "JobStore", "NewJob", "QueueFull", "ServiceConfig", "WorkerPool", "create_app"]
