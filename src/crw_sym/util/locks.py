"""An exclusive lock on an open file, held until the file is closed or the process ends
(however it ends: the system releases it), on POSIX and on Windows.

POSIX: ``flock`` on the whole file. Windows: ``msvcrt.locking`` of one byte far beyond
any data (``_WINDOWS_OFFSET``), so that the lock never covers the bytes SQLite reads and
locks itself (Windows locks are mandatory: a lock on the data would block its readers).
"""
import os
import time

#: Where the Windows lock's byte lies: beyond any store's end and SQLite's lock bytes (1 GiB).
_WINDOWS_OFFSET = 2**40
#: Seconds between two tries of a waiting writer on Windows (msvcrt has no blocking wait).
_WINDOWS_RETRY = 0.2


def try_lock(file) -> bool:
    """Take the exclusive lock on the open binary ``file`` if it is free; True if taken."""
    if os.name == "nt":
        import msvcrt
        file.seek(_WINDOWS_OFFSET)
        try:
            msvcrt.locking(file.fileno(), msvcrt.LK_NBLCK, 1)
        except OSError:
            return False
        return True
    import fcntl
    try:
        fcntl.flock(file, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        return False
    return True


def lock(file, on_wait=None) -> None:
    """Take the exclusive lock on the open binary ``file``, waiting for it if another
    process holds it (``on_wait()`` is called once before waiting)."""
    if try_lock(file):
        return
    if on_wait:
        on_wait()
    if os.name == "nt":
        while not try_lock(file):
            time.sleep(_WINDOWS_RETRY)
        return
    import fcntl
    fcntl.flock(file, fcntl.LOCK_EX)
