"""What the student printed: kept bounded for the report, shown live by ``run``.

``print`` is how students debug, and Webots shows a controller's output in its console.
The child's stdout and stderr go to a log file of bounded size (``Limits.file_size_mb``;
the report keeps ``Limits.log_bytes`` of it, head and tail). :class:`LiveOutput` relays
that log to a stream while the controller runs, each line marked as the controller's,
up to a bound, and says what it left out. :func:`bounded` cuts a text to a size for the
JSON and the report, keeping its head and its tail.
"""

from __future__ import annotations

import os
from typing import TextIO

#: each relayed line starts with this, so that the controller's words are never taken
#: for the grader's
MARK = "controller | "
#: characters of the output kept per scenario in the JSON and the report
REPORT_CHARS = 4000


def bounded(text: str, limit: int = REPORT_CHARS) -> str:
    """``text`` if it is short, else its head and tail with what was left out between."""
    if len(text) <= limit:
        return text
    half = limit // 2
    return (text[:half] + f"\n[... {len(text) - 2 * half} characters left out ...]\n"
            + text[-half:])


class LiveOutput:
    """Relay a growing log file to ``stream``, line by line, marked, at most ``limit`` bytes."""

    def __init__(self, stream: TextIO, limit: int) -> None:
        self.stream = stream
        self.limit = limit
        self.relayed = 0
        self._offset = 0
        self._partial = b""
        self._fd: int | None = None
        self._cut = False

    def attach(self, path: str | os.PathLike[str]) -> None:
        self._fd = os.open(path, os.O_RDONLY | os.O_CLOEXEC)

    def poll(self, final: bool = False) -> None:
        """Relay what was written since the last call (all of it, when ``final``)."""
        if self._fd is None or self._cut:
            return
        data = os.pread(self._fd, 65536, self._offset)
        if not data and not (final and self._partial):
            return
        self._offset += len(data)
        lines = (self._partial + data).split(b"\n")
        self._partial = b"" if final else lines.pop()
        for line in lines if not final or lines[-1:] != [b""] else lines[:-1]:
            if self.relayed + len(line) > self.limit:
                self.stream.write(f"{MARK}[... output cut: more than {self.limit} bytes; "
                                  f"the report keeps its head and tail ...]\n")
                self._cut = True
                break
            self.relayed += len(line) + 1
            self.stream.write(MARK + line.decode("utf-8", "replace") + "\n")
        self.stream.flush()

    def close(self) -> None:
        if self._fd is not None:
            self.poll(final=True)
            os.close(self._fd)
            self._fd = None
