"""The store's one-writer lock (crw_sym.util.locks): exclusive between processes, released
when its holder dies, and on Windows a byte range beyond the data (msvcrt, stood in for
here by a recording fake: no Windows on this project's machines)."""
import subprocess
import sys
import types

import pytest

from crw_sym.util import locks

HOLD = """
import sys, time
from crw_sym.util import locks
f = open(sys.argv[1], "ab")
locks.lock(f)
print("held", flush=True)
time.sleep(float(sys.argv[2]))
"""


def test_a_second_process_waits_for_the_lock_until_its_holder_ends(tmp_path):
    path = tmp_path / "A.sqlite"
    path.write_bytes(b"data")
    holder = subprocess.Popen([sys.executable, "-c", HOLD, str(path), "30"],
                              stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "held"
        with open(path, "ab") as f:
            assert not locks.try_lock(f)              # held elsewhere
            waited = []
            holder.kill()                             # however it ends, the system frees it
            holder.wait()
            locks.lock(f, on_wait=lambda: waited.append(1))
            assert len(waited) <= 1
        assert path.read_bytes() == b"data"           # the lock never touches the data
    finally:
        holder.kill()


def test_on_windows_the_lock_is_one_byte_beyond_any_data(tmp_path, monkeypatch):
    calls = []
    fake = types.SimpleNamespace(LK_NBLCK=2, locking=lambda fd, mode, n: calls.append(
        (fd, mode, n)))
    monkeypatch.setitem(sys.modules, "msvcrt", fake)
    monkeypatch.setattr(locks.os, "name", "nt")
    with open(tmp_path / "A.sqlite", "ab") as f:
        assert locks.try_lock(f)
        assert calls == [(f.fileno(), 2, 1)] and f.tell() == 2**40

        def refuse(*_):
            raise OSError("locked")
        fake.locking = refuse
        assert not locks.try_lock(f)


@pytest.mark.parametrize("busy", [0, 2])
def test_on_windows_a_waiting_writer_retries_until_it_is_free(tmp_path, monkeypatch, busy):
    tries = []

    def locking(fd, mode, n):
        tries.append(mode)
        if len(tries) <= busy:
            raise OSError("locked")
    monkeypatch.setitem(sys.modules, "msvcrt", types.SimpleNamespace(LK_NBLCK=2,
                                                                      locking=locking))
    monkeypatch.setattr(locks.os, "name", "nt")
    monkeypatch.setattr(locks, "_WINDOWS_RETRY", 0.0)
    waited = []
    with open(tmp_path / "A.sqlite", "ab") as f:
        locks.lock(f, on_wait=lambda: waited.append(1))
    assert len(tries) == busy + 1 and len(waited) == (1 if busy else 0)
