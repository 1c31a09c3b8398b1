"""Array conversion and handle ownership shared by the wrappers."""

from __future__ import annotations

import os
from ctypes import c_void_p
from typing import Any, Optional, Union

import numpy as np

from . import _lib
from ._errors import Status, WeftError

PathLike = Union[str, "os.PathLike[str]"]


def as_f64(a: Any, cols: Optional[int], name: str) -> np.ndarray:
    """``a`` as a C-contiguous float64 array with ``cols`` columns (1-D when None)."""
    try:
        arr = np.ascontiguousarray(a, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise WeftError(Status.INVALID_ARGUMENT, f"{name}: not a float array ({exc})") from None
    if cols is None:
        arr = arr.reshape(-1)
    elif arr.ndim != 2 or arr.shape[1] != cols:
        if arr.ndim == 1 and arr.size % cols == 0 and arr.size > 0:
            arr = arr.reshape(-1, cols)
        else:
            raise WeftError(
                Status.INVALID_ARGUMENT, f"{name}: expected an n x {cols} array, got shape {arr.shape}"
            )
    return arr


def as_u32(a: Any, cols: Optional[int], name: str) -> np.ndarray:
    """``a`` as a C-contiguous uint32 index array (negative or too large indices refused)."""
    try:
        raw = np.asarray(a)
        if raw.size and raw.dtype.kind not in "iub":
            if raw.dtype.kind == "f" and np.all(raw == np.floor(raw)):
                raw = raw.astype(np.int64)
            else:
                raise TypeError(f"dtype {raw.dtype}")
        wide = raw.astype(np.int64, copy=False)
    except (TypeError, ValueError) as exc:
        raise WeftError(Status.INVALID_ARGUMENT, f"{name}: not an integer array ({exc})") from None
    if wide.size:
        bad = np.flatnonzero((wide.reshape(-1) < 0) | (wide.reshape(-1) > 0xFFFFFFFF))
        if bad.size:
            i = int(bad[0])
            raise WeftError(
                Status.INVALID_ARGUMENT,
                f"{name}: index {int(wide.reshape(-1)[i])} at position {i} is not a vertex index",
            )
    arr = np.ascontiguousarray(wide, dtype=np.uint32)
    if cols is None:
        return arr.reshape(-1)
    if arr.ndim != 2 or arr.shape[1] != cols:
        if arr.ndim == 1 and arr.size % cols == 0 and arr.size > 0:
            return arr.reshape(-1, cols)
        raise WeftError(
            Status.INVALID_ARGUMENT, f"{name}: expected an n x {cols} array, got shape {arr.shape}"
        )
    return arr


def encode_path(path: PathLike) -> bytes:
    """A file path as the NUL-terminated bytes the C API takes."""
    b = os.fsencode(os.fspath(path))
    if b"\0" in b:
        raise WeftError(Status.INVALID_ARGUMENT, f"path contains a NUL byte: {path!r}")
    return b


class Handle:
    """Owns one opaque C handle, released by ``_free`` on :meth:`close` or collection."""

    _free: str = ""

    def __init__(self, handle: c_void_p) -> None:
        self._h: Optional[c_void_p] = handle

    @property
    def _handle(self) -> c_void_p:
        if self._h is None:
            raise WeftError(Status.NULL_ARGUMENT, f"{type(self).__name__} is closed")
        return self._h

    def close(self) -> None:
        """Release the C handle now (also done when the object is collected)."""
        h, self._h = self._h, None
        if h is not None and h.value:
            _lib.fn(self._free)(h)

    def __enter__(self) -> "Handle":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def __del__(self) -> None:
        try:
            self.close()
        except Exception:  # interpreter shutdown
            pass
