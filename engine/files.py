"""File helpers: atomic writes so a crash or a full disk never leaves a half-written file."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


class WriteError(OSError):
    """A result file could not be written (full disk, a parent that is a file, no permission);
    the message names the file. The old file, if any, is untouched."""


def write_atomic(path: Path | str, data: bytes | str) -> None:
    """Write `data` to `path` via a temporary file in the same folder and an atomic rename, with
    the permissions the umask gives a new file; raises WriteError naming the file."""
    path = Path(path)
    try:
        _write(path, data)
    except WriteError:
        raise
    except OSError as exc:
        raise WriteError(f"cannot write {path}: {exc.strerror or exc}") from None


def _write(path: Path, data: bytes | str) -> None:
    raw = data.encode("utf-8") if isinstance(data, str) else data
    if path.exists() and not path.is_file():
        # a device or a pipe (`--out /dev/null`, /dev/stdout): written to, never replaced
        if path.is_dir():
            raise WriteError(f"cannot write {path}: it is a folder")
        with open(path, "wb") as fh:
            fh.write(raw)
            fh.flush()
        return
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        os.fchmod(fd, 0o666 & ~_umask())  # mkstemp's 0600 would survive the rename
        with os.fdopen(fd, "wb") as fh:
            fh.write(raw)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def read_text(path: Path | str, what: str) -> str:
    """A UTF-8 text file; ValueError naming the file and the first bad byte otherwise (`what`
    says what the file should hold, e.g. 'a villa game log (JSON lines)')."""
    data = Path(path).read_bytes()
    skip = 3 if data.startswith(b"\xef\xbb\xbf") else 0  # a byte-order mark (Windows editors)
    try:
        return data[skip:].decode("utf-8")
    except UnicodeDecodeError as exc:
        at = exc.start + skip
        raise ValueError(
            f"{path}: not UTF-8 text (byte {at} is 0x{data[at]:02x}); expected {what}"
        ) from None
