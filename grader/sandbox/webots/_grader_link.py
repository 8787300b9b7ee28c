"""The child's end of the pipe to the grader (standard library only; see ``_grader_protocol``).

One :class:`Link` exists per controller process; the bootstrap creates it and
``controller.Robot`` uses it. It only moves numbers: it has no access to the simulation.
"""

from __future__ import annotations

import os

import _grader_protocol as proto


class Link:
    """Blocking frame I/O on two raw file descriptors."""

    def __init__(self, fd_in: int, fd_out: int) -> None:
        self.fd_in = fd_in
        self.fd_out = fd_out
        self._step_buf = bytearray(proto.STEP_FRAME.size)
        self.over = False
        # filled by read_hello()
        self.basic_time_step_ms = float(proto.BASIC_TIME_STEP_MS)
        self.seed = 0
        self.min_positions: tuple[float, ...] = (0.0,) * proto.N_MOTORS
        self.max_positions: tuple[float, ...] = (0.0,) * proto.N_MOTORS
        self.max_velocities: tuple[float, ...] = (0.0,) * proto.N_MOTORS

    def _read_exact(self, n: int) -> bytes | None:
        data = os.read(self.fd_in, n)
        if len(data) == n:
            return data
        parts = [data]
        got = len(data)
        while got < n:
            if not data:
                return None
            data = os.read(self.fd_in, n - got)
            parts.append(data)
            got += len(data)
        return b"".join(parts)

    def _write_all(self, data: bytes | bytearray) -> None:
        view = memoryview(data)
        while view:
            written = os.write(self.fd_out, view)
            view = view[written:]

    def read_hello(self) -> None:
        data = self._read_exact(proto.HELLO.size)
        if data is None:
            raise SystemExit(3)
        fields = proto.HELLO.unpack(data)
        if fields[0] != proto.MAGIC:
            raise SystemExit(3)
        self.basic_time_step_ms = fields[1]
        self.seed = fields[2]
        n = proto.N_MOTORS
        self.min_positions = fields[3 : 3 + n]
        self.max_positions = fields[3 + n : 3 + 2 * n]
        self.max_velocities = fields[3 + 2 * n :]

    def step(self, duration_ms: int, targets: list[float], velocities: list[float],
             offsets: tuple[int, int, int] = proto.NO_SAMPLE_OFFSETS
             ) -> tuple[float, ...] | None:
        """Ask for a step of ``duration_ms`` (1 .. 2**32-1) with these 10 targets and 10
        velocities (and the sensors' sample offsets, see ``_grader_protocol``). Returns
        the readings, or None when the run is over."""
        if not self.send_step(duration_ms, targets, velocities, offsets):
            return None
        return self.read_readings()

    def send_step(self, duration_ms: int, targets: list[float], velocities: list[float],
                  offsets: tuple[int, int, int] = proto.NO_SAMPLE_OFFSETS) -> bool:
        """The STEP frame alone (``stepBegin``); False when the run is over."""
        if self.over:
            return False
        proto.STEP_FRAME.pack_into(self._step_buf, 0, proto.STEP, duration_ms, *targets,
                                   *velocities, *offsets)
        try:
            self._write_all(self._step_buf)
        except BrokenPipeError:
            self.over = True
            return False
        return True

    def read_readings(self) -> tuple[float, ...] | None:
        """The answer to the STEP sent (``stepEnd``), or None when the run is over."""
        if self.over:
            return None
        data = self._read_exact(proto.TO_CHILD.size)
        if data is None:
            self.over = True
            return None
        tag, *values = proto.TO_CHILD.unpack(data)
        if tag != proto.READINGS:
            self.over = True
            return None
        return tuple(values)

    def send_text(self, tag: int, text: str) -> None:
        payload = text.encode("utf-8", "replace")[: proto.MAX_TEXT]
        try:
            self._write_all(proto.TEXT_HEADER.pack(tag, len(payload)) + payload)
        except OSError:  # the grader has gone: nothing to tell
            pass

    def send_json(self, tag: int, obj: dict) -> None:
        import json  # only on an error or sys.exit: kept out of every run's start-up

        # Trim long strings so that the JSON normally fits one frame; the grader copes
        # with a cut or malformed payload anyway.
        trimmed = {k: (v[:2000] if isinstance(v, str) else v) for k, v in obj.items()}
        self.send_text(tag, json.dumps(trimmed, ensure_ascii=False))

#: set by the bootstrap; None when ``controller`` is imported outside the grader
current: Link | None = None
