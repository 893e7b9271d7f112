"""Batches of runs through a concurrent.futures-style executor (anything with ``submit``).

Locally a thread pool over every core (the kernel releases the GIL); a process pool or
a dask.distributed client's executor plugs in unchanged, since the tasks are
module-level functions of plain data. Each run depends only on its own inputs, so the
results are the same whatever the executor or the number of workers.
"""
import asyncio
import logging
import os
from concurrent.futures import CancelledError, ThreadPoolExecutor, as_completed
from contextlib import contextmanager
from pathlib import Path

from . import checks


def run_batches(task, items, args=(), *, workers=None, executor=None, batch_size=None,
                max_batch=16):
    """Yield ``task(batch, *args)`` for batches of ``items`` as they finish.

    Batches hold ``batch_size`` items (default: enough for about eight batches per
    worker, at most ``max_batch``), so that scheduling costs little. Closing the
    generator (an interruption) cancels what has not started. ``workers`` and
    ``batch_size`` (integers >= 1, or None) are checked at the call, before any batch.

    Raises
    ------
    TypeError, ValueError
        A ``workers`` or ``batch_size`` that is not an integer >= 1 (checks.integer).
    """
    workers = (os.cpu_count() or 1) if workers is None else checks.integer("workers", workers, 1)
    size = (max(1, min(max_batch, len(items) // (8 * workers))) if batch_size is None
            else checks.integer("batch_size", batch_size, 1))
    return _batches(task, items, args, executor, size, workers)


def _batches(task, items, args, executor, size, workers):
    own = executor is None
    pool = ThreadPoolExecutor(max_workers=workers) if own else executor
    futures = [pool.submit(task, items[i:i + size], *args) for i in range(0, len(items), size)]
    try:
        for future in as_completed(futures):
            yield _result(future, executor)
    finally:
        for future in futures:
            future.cancel()
        if own:
            pool.shutdown(wait=True, cancel_futures=True)


def _result(future, executor):
    """A batch's result. Under a remote ``executor`` (None: the local pool), a batch
    cancelled under it, failing while the executor's dask client no longer runs, or
    failing in distributed's own code rather than in the batch's, is its scheduler lost.
    As the client loses the scheduler its futures end neither finished nor cancelled;
    distributed's executor then unpacks such a future's result as an exception triple
    and raises "too many values to unpack", at times before the client's status says
    the scheduler is gone. A local pool cancels only when the generator is closed."""
    try:
        return future.result()
    except CancelledError:
        if executor is None:
            raise
        raise _lost() from None
    except Exception as error:
        if executor is None or (_running(executor) and not _raised_by_dask(error)):
            raise
        raise _lost() from None


def _raised_by_dask(error: BaseException) -> bool:
    """Whether ``error`` arose in dask.distributed's own code (its innermost frame), not
    in the batch's: a batch's error comes back with the batch's frames innermost."""
    tb = error.__traceback__
    while tb is not None and tb.tb_next is not None:
        tb = tb.tb_next
    return tb is not None and "distributed" in Path(tb.tb_frame.f_code.co_filename).parts


def _running(executor) -> bool:
    """Whether a remote executor still reaches its scheduler: a dask ClientExecutor's
    client in the status "running" (any other executor is taken to)."""
    client = getattr(executor, "_client", None)
    return client is None or getattr(client, "status", "running") == "running"


def _lost() -> "SchedulerError":
    return SchedulerError("the dask scheduler was lost mid-run (its tasks were cancelled); "
                          "a sweep keeps what finished: run it again to resume")


#: Seconds to wait for a dask.distributed scheduler to answer, by default.
CONNECT_TIMEOUT = 10.0


class SchedulerError(RuntimeError):
    """A dask.distributed scheduler that cannot be used."""


@contextmanager
def scheduler(address: str | None, timeout: float = CONNECT_TIMEOUT):
    """The executor of a dask.distributed client of the scheduler at ``address``, closed
    on leaving; None (the local threads) without an address. The client exchanges
    pickled data with the scheduler, which can run code: the scheduler must be trusted.

    Parameters
    ----------
    address : str or None
        The scheduler's address (tcp://host:port).
    timeout : float
        Seconds to wait for it to answer.

    Raises
    ------
    SchedulerError
        dask.distributed is not installed, no scheduler answers at ``address``, or it
        has no worker within ``timeout``.
    """
    if not address:
        yield None
        return
    try:
        from dask.distributed import Client
    except ImportError:
        raise SchedulerError("--scheduler needs dask.distributed: "
                             "pip install 'crw-sym[dask]'") from None
    try:
        client = Client(address, timeout=f"{timeout}s")
    except (OSError, TimeoutError, ValueError) as e:
        raise SchedulerError(f"--scheduler = {address!r}: no scheduler reached at it "
                             f"within --connect-timeout = {timeout:g} s ({e}); it must be the "
                             "address of a running scheduler, tcp://HOST:PORT") from None
    # A lost scheduler is said in one line (SchedulerError), not in dask's pages of logged
    # tracebacks of the reconnection.
    # (dask configures a level of its own for each of its loggers: only disabling reaches
    # them all.)
    previous = logging.root.manager.disable
    logging.disable(logging.CRITICAL)
    try:
        try:
            client.wait_for_workers(1, timeout=timeout)
        except (OSError, TimeoutError, asyncio.TimeoutError):
            raise SchedulerError(f"--scheduler = {address!r}: has no worker after "
                                 f"--connect-timeout = {timeout:g} s; start one with "
                                 f"`dask worker {address}`") from None
        yield client.get_executor()
    finally:
        client.close(timeout=timeout)
        logging.disable(previous)
