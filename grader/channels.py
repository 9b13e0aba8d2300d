"""The channels from a run of the submission back to the grader.

The submission runs in the harness's own process, so its run folder is the
submission's to write: a file the grader opened there after the run could be a
symlink to anything the grader can read (the model answer, the seed, an instructor
token). So nothing comes back by path. Before a run the grader opens each file the
harness will write (samples, frames, pictures, the status record, a job's stdout
and stderr) as an unlinked temporary file, which no path leads to, and passes its
descriptor in; afterwards it reads its own descriptor, and never more than the
bound it set: a size the run claims is checked before anything is allocated.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from dataclasses import dataclass


class ChannelOverflow(ValueError):
    """A run wrote more to a channel than the grader asked for."""


@dataclass
class Channel:
    """One unlinked file a run writes through an inherited descriptor, and its bound."""

    bound: int  # the most the grader reads back
    file: object = None

    def __post_init__(self) -> None:
        self.file = tempfile.TemporaryFile()  # O_TMPFILE or unlinked at once: no name to replace

    @property
    def fd(self) -> int:
        """The descriptor to pass in (as a number on the harness's command line)."""
        return self.file.fileno()

    def read(self) -> bytes:
        """All that was written; ChannelOverflow if that is more than the bound."""
        size = os.fstat(self.fd).st_size
        if size > self.bound:
            raise ChannelOverflow(f"{size} bytes where at most {self.bound} were expected")
        return os.pread(self.fd, size, 0)

    def head(self) -> bytes:
        """The first ``bound`` bytes of what was written (the program's own output: more is cut)."""
        return os.pread(self.fd, min(self.bound, os.fstat(self.fd).st_size), 0)

    def text(self) -> str:
        """read(), as the ASCII the harness writes (anything else becomes '?')."""
        return self.read().decode("ascii", "replace").replace("\ufffd", "?")


class Channels(contextlib.AbstractContextManager):
    """The channels of one run, closed together."""

    def __init__(self) -> None:
        self._open: list[Channel] = []

    def open(self, bound: int) -> Channel:
        """A new channel that keeps at most ``bound`` bytes."""
        channel = Channel(bound)
        self._open.append(channel)
        return channel

    @property
    def fds(self) -> tuple[int, ...]:
        """Every channel's descriptor, for the run to inherit."""
        return tuple(c.fd for c in self._open)

    def __exit__(self, *exc) -> None:
        for channel in self._open:
            channel.file.close()
        self._open.clear()
