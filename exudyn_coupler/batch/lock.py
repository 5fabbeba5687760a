"""One process at a time per study folder: an advisory lock with the holder's identity.

The lock is ``<folder>/.lock``, held with ``fcntl.flock`` for the whole run, so
the kernel releases it when its holder ends however it ends (SIGKILL too): a
dead holder's lock is simply taken over.  The file names the holder (pid, the
process start time, host, command line), so a second process is told who holds
it.  Where ``flock`` is not available (some network file systems) the pid and
start time in the file decide whether the holder is still alive.

The lock file is opened without following symlinks (``O_NOFOLLOW``): a ``.lock`` that is a symlink
is refused, so taking the lock never truncates or writes the file a link points to. Runs
(``exudyn-coupler run`` and ``train``) lock their output folder the same way.
"""

from __future__ import annotations

import contextlib
import errno
import json
import logging
import os
import socket
import sys
import time
from pathlib import Path

from ..errors import OutputError
from ..results.folders import prepare_output_dir
from .entries import StudyError

__all__ = ["FolderLock", "LOCK_FILE", "process_start_time", "open_no_follow"]

log = logging.getLogger(__name__)

LOCK_FILE = ".lock"

try:
    import fcntl
except ImportError:  # pragma: no cover - not POSIX
    fcntl = None

#: open() flag that refuses a symlink as the last part of a path (0 where the platform has none)
_NOFOLLOW = getattr(os, "O_NOFOLLOW", 0)


def open_no_follow(path: str | Path, mode: str = "a"):
    """A text file opened for appending (``a``) or writing (``w``) without following a symlink at ``path``.

    Raises
    ------
    OutputError
        ``path`` is a symbolic link (the package does not write through links), or cannot be opened.
    """
    flags = os.O_WRONLY | os.O_CREAT | _NOFOLLOW | (os.O_APPEND if mode == "a" else os.O_TRUNC)
    try:
        fd = os.open(path, flags, 0o666)
    except OSError as exc:
        if exc.errno == errno.ELOOP or Path(path).is_symlink():
            raise OutputError(f"{path} is a symbolic link; the package does not write through links: remove it",
                              str(path)) from None
        raise OutputError(f"cannot open {path}: {exc.strerror or exc}", str(path)) from None
    return os.fdopen(fd, mode)


def process_start_time(pid: int) -> float | None:
    """Start time of a process in clock ticks since boot (Linux ``/proc``), None if unknown or gone.

    With the pid it identifies a process: a pid reused by a later process has another start time.
    """
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    return float(stat.rsplit(")", 1)[1].split()[19])   # field 22, after the command name in parentheses


def _alive(rec: dict) -> bool:
    """Whether the process recorded in a lock file still runs (another host's: assumed so)."""
    pid = rec.get("pid")
    if not isinstance(pid, int):
        return False
    if rec.get("host") != socket.gethostname():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        pass
    start = process_start_time(pid)
    return start is None or rec.get("start_time") in (None, start)


class FolderLock:
    """Exclusive use of a study folder by this process (a context manager).

    Raises
    ------
    StudyError
        While another live process holds the folder; the message names it and how long it has held it.
    """

    def __init__(self, folder: str | Path, what: str = "study", error: type[Exception] = StudyError):
        self.folder, self.what, self.error = Path(folder), what, error
        self.path = self.folder / LOCK_FILE
        self._fd: int | None = None

    def _holder_message(self, rec: dict) -> str:
        since = rec.get("since")
        when = time.strftime("%Y-%m-%d %H:%M:%S", time.localtime(since)) if isinstance(since, (int, float)) else "?"
        return (f"the {self.what} folder {self.folder} is in use by process {rec.get('pid')} on {rec.get('host')} "
                f"(since {when}: {rec.get('command', '?')}); wait for it to end or stop it, or use another --out "
                "folder")

    def _read(self, fd: int | None = None) -> dict:
        """The holder's record (read through ``fd``, or by opening the lock file without following links)."""
        try:
            own = fd is None
            if own:
                fd = os.open(self.path, os.O_RDONLY | _NOFOLLOW)
            try:
                text = os.pread(fd, 1 << 16, 0).decode("utf-8", "replace")
            finally:
                if own:
                    os.close(fd)
            rec = json.loads(text or "{}")
        except (OSError, ValueError):
            return {}
        return rec if isinstance(rec, dict) else {}

    def _open(self) -> int:
        """The lock file's descriptor, opened without following a symlink (a link is refused)."""
        try:
            return os.open(self.path, os.O_RDWR | os.O_CREAT | _NOFOLLOW, 0o666)
        except OSError as exc:
            if exc.errno == errno.ELOOP or self.path.is_symlink():
                raise OutputError(f"{self.path} is a symbolic link; the lock of a {self.what} folder must be a plain "
                                  "file of its own (the package does not write through links): remove the link",
                                  str(self.path)) from None
            raise OutputError(f"cannot open the lock file {self.path}: {exc.strerror or exc}", str(self.path)) from None

    def acquire(self) -> "FolderLock":
        # the folder is made and probed for writing before anything runs: an existing file, a path
        # below a file or a read-only or full disk fails here with an OutputError, not a traceback
        prepare_output_dir(self.folder)
        fd = self._open()
        try:
            self._lock(fd)
        except BaseException:
            os.close(fd)
            raise
        previous = self._read(fd)
        if previous.get("pid") not in (None, os.getpid()):
            log.info("took over the lock of %s from process %s, which has ended", self.folder, previous.get("pid"))
        rec = {"pid": os.getpid(), "start_time": process_start_time(os.getpid()), "host": socket.gethostname(),
               "since": time.time(), "command": " ".join(sys.argv) or sys.executable}
        try:
            os.ftruncate(fd, 0)
            os.pwrite(fd, json.dumps(rec).encode(), 0)
        except OSError as exc:
            self._fd = fd
            self.release()
            raise OutputError(f"cannot write the lock file {self.path}: {exc.strerror or exc}", str(self.path)) from None
        self._fd = fd
        return self

    def _lock(self, fd: int) -> None:
        if fcntl is None:
            return self._check_record(fd)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise self.error(self._holder_message(self._read(fd))) from None
        except OSError as exc:
            if exc.errno not in (errno.ENOLCK, errno.EOPNOTSUPP, errno.ENOSYS):
                raise
            self._check_record(fd)

    def _check_record(self, fd: int | None = None) -> None:
        """Without flock: the recorded holder decides."""
        rec = self._read(fd)
        if rec.get("pid") not in (None, os.getpid()) and _alive(rec):
            raise self.error(self._holder_message(rec))

    @property
    def held(self) -> bool:
        """Whether this lock holds its folder now (acquired and not released)."""
        return self._fd is not None

    def release(self) -> None:
        if self._fd is None:
            return
        with contextlib.suppress(OSError):
            os.ftruncate(self._fd, 0)
        os.close(self._fd)              # closing the descriptor releases the flock
        self._fd = None

    def __enter__(self) -> "FolderLock":
        return self.acquire()

    def __exit__(self, *exc) -> None:
        self.release()
