"""Grading a whole class from Moodle's "download all submissions": the download's
intake, the SQLite store that makes a batch resumable, the grading in parallel, the
outputs Moodle and other graders read back (worksheet, feedback zip, JSON), the class
summary and the check of the report PDF. `kfgrade batch` is command.run."""
