"""Status codes and the exception raised by every failing weft call."""

from __future__ import annotations

import enum


class Status(enum.IntEnum):
    """``enum weft_status`` (values are part of the ABI and never change)."""

    OK = 0
    NULL_ARGUMENT = 1
    INVALID_ARGUMENT = 2
    INVALID_MESH = 3
    NOT_DISK = 4
    BUFFER_TOO_SMALL = 5
    SOLVE_FAILED = 6
    IO = 7
    CANCELLED = 8
    PANIC = 9
    INVALID_CONSTRAINTS = 10
    ILL_CONDITIONED = 11
    BUSY = 12
    OUT_OF_MEMORY = 13


class WeftError(Exception):
    """A weft call failed.

    Attributes:
        status: the :class:`Status` (an ``int``; unknown future codes stay plain ints).
        message: the library's explanation, naming the vertex or face when there is one.
    """

    def __init__(self, status: int, message: str = "") -> None:
        try:
            status = Status(status)
        except ValueError:
            status = int(status)
        self.status = status
        self.message = message
        name = status.name if isinstance(status, Status) else f"status {int(status)}"
        super().__init__(f"[{name}] {message}" if message else f"[{name}]")


class LibraryNotFoundError(WeftError, OSError):
    """libweft could not be loaded (status ``IO``)."""

    def __init__(self, message: str) -> None:
        WeftError.__init__(self, Status.IO, message)
