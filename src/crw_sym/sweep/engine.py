"""The sweep engine: every missing point of a procedure, in parallel, into a store; and
the order of `crw sweep`: run, export, summarise, draw.

Work goes through executors.run_batches (any concurrent.futures-style executor;
threads on every core by default), the task ``run_batch`` being a module-level
function of plain data; the stored results are identical whatever the executor.
What one run is, is recorded.run_point's business; a sweep point is one confirmed
run (confirm).
"""
import sys
from collections.abc import Sequence
from contextlib import closing
from dataclasses import asdict

from ..core.params import Params
from ..gait.lyapunov import N_STEPS
from ..gait.recorded import outcome, run_points
from ..io.store import STORE_VERSION, Store
from ..util.checks import MIN_TOL
from ..util.executors import run_batches
from ..util.progress import Progress
from .procedures import Procedure

#: The integrator tolerance of a sweep's runs.
RTOL = 1e-9

#: Each confirmation of an outcome runs this many times tighter than the last.
TIGHTER = 100.0


def confirm(params: Params, t_transient: float, n_steps: int, rtol: float) -> dict:
    """One sweep point: run_point at ``rtol`` (with the Lyapunov exponent of an unlocked
    run), its outcome confirmed at tighter tolerances.

    The point is run again at rtol / TIGHTER; where the two outcomes (recorded.outcome)
    differ, again TIGHTER times tighter, until two successive tolerances agree or the
    tightest (checks.MIN_TOL) is reached. A chaotic transient of 100 s decides a point
    at the edge between walking and failing, so its outcome at ``rtol`` may be the
    integration error's.

    Parameters
    ----------
    params : Params
        The run's parameters.
    t_transient, n_steps, rtol
        As for recorded.run_point.

    Returns
    -------
    dict
        run_point's record at ``rtol``, with ``sensitive`` (0: the outcome holds at
        rtol / TIGHTER; 1: it does not), ``confirmed_outcome`` (the outcome at which two
        successive tolerances agree; "undecided" if none do) and ``confirmed_rtol``
        (the looser of those two tolerances; the tightest tried if undecided, and
        undecided at once when ``rtol`` is already MIN_TOL).
    """
    return confirm_all([params], t_transient, n_steps, rtol)[0]


def confirm_all(params_list: list[Params], t_transient: float, n_steps: int,
                rtol: float) -> list[dict]:
    """confirm for each of ``params_list``, the points' runs at each tolerance advanced
    together (recorded.run_points): each record confirm's to the bit. Every point climbs
    the same ladder of tolerances, rtol, rtol / TIGHTER, ..., the points still undecided
    together."""
    records = run_points(params_list, t_transient, n_steps, rtol, lyapunov_steps=N_STEPS)
    previous = [outcome(r) for r in records]
    pending, tol = list(range(len(records))), rtol
    while pending and tol > MIN_TOL:
        tighter = max(tol / TIGHTER, MIN_TOL)
        now = [outcome(r) for r in run_points([params_list[i] for i in pending], t_transient,
                                              n_steps, tighter, efficiency=False)]
        undecided = []
        for i, label in zip(pending, now):
            if label == previous[i]:
                records[i].update(sensitive=int(tol != rtol), confirmed_outcome=label,
                                  confirmed_rtol=tol)
            else:
                previous[i] = label
                undecided.append(i)
        pending, tol = undecided, tighter
    for i in pending:
        records[i].update(sensitive=1, confirmed_outcome="undecided", confirmed_rtol=tol)
    return records


def run_batch(points, t_transient, n_steps, rtol):
    """confirm over a batch of (m_c, value, params dict), its runs advanced together
    (confirm_all): the unit of work sent to an executor, sized so that scheduling costs
    little."""
    records = confirm_all([Params(**p) for _, _, p in points], t_transient, n_steps, rtol)
    return [(m_c, value, record) for (m_c, value, _), record in zip(points, records)]


def open_store(path, procedure: Procedure, base: Params | None = None, **options) -> Store:
    """The store for ``procedure`` at ``path``: created, or checked to be this sweep's
    (``options`` go to Store)."""
    return Store(path, procedure.identity(base), STORE_VERSION, **options)


def _waiting(path):
    print(f"{path}: another sweep is writing it; waiting for it to finish", file=sys.stderr)


def run_sweep(procedure: Procedure, path, *, masses: Sequence[float],
              base: Params | None = None, rtol: float = RTOL, workers: int | None = None,
              executor=None, batch_size: int | None = None, progress: bool = True) -> int:
    """Run every point of ``procedure`` that the store at ``path`` does not hold yet,
    committing each run as it finishes.

    An interrupted sweep (Ctrl-C, kill) restarted with the same arguments resumes:
    finished runs are kept and not recomputed. A wider or finer grid, or more masses,
    computes only the new points. A second sweep on the same store waits for the first
    to finish, then computes what is still missing.

    Parameters
    ----------
    procedure : Procedure
        The grid and the shared settings.
    path : path-like
        The store (created if absent).
    masses : sequence of float
        The wobbling masses m_c [kg].
    base : Params, optional
        Parameters of every run before the procedure's (default Table 1).
    rtol : float
        Integrator tolerance.
    workers : int, optional
        Threads (default: every core); ignored with ``executor``.
    executor : concurrent.futures.Executor, optional
        Where to run (a dask.distributed client's executor, a process pool).
    batch_size : int, optional
        Runs per task (default: see executors.run_batches).
    progress : bool
        Draw a progress bar on stderr.

    Returns
    -------
    int
        The number of runs computed now.

    Raises
    ------
    ProcedureError
        A grid that cannot be run, or above a limit (Procedure.within_limits).
    StoreError
        The store belongs to another sweep or code version, or cannot be written.
    """
    points = procedure.within_limits().points(masses, base)
    with open_store(path, procedure, base, on_wait=lambda: _waiting(path)) as store:
        done = store.done()
        todo = [(p.m_c, getattr(p, procedure.varied), asdict(p)) for p in points
                if (p.m_c, getattr(p, procedure.varied)) not in done]
        bar = Progress(len(todo), f"procedure {procedure.name}") if progress else None
        with closing(run_batches(run_batch, todo, (procedure.t_transient, procedure.n_steps,
                                                   rtol), workers=workers, executor=executor,
                                 batch_size=batch_size)) as finished:
            for results in finished:
                for m_c, value, result in results:
                    store.add(m_c, value, result)
                    if bar:
                        bar.update()
    return len(todo)
