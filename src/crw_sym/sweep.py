"""The sweep engine: every missing point of a procedure, in parallel, into a store.

Work goes through executors.run_batches (any concurrent.futures-style executor;
threads on every core by default), the task ``run_batch`` being a module-level
function of plain data; the stored results are identical whatever the executor.
"""
import json
from contextlib import closing
from dataclasses import asdict


from . import __version__
from .descriptors import STEP_FIELDS, classify, describe
from .executors import run_batches
from .kernel import CODE_VERSION
from .params import Params
from .progress import Progress
from .simulate import simulate
from .store import Store

#: What a store's code version is: the kernel's hash and the package version.
STORE_VERSION = f"{CODE_VERSION}+{__version__}"

#: Kernel status of a run that recorded all its steps, as the store names it.
_STATUS = {"step_limit": "walking", "walking": "too_slow"}

#: Longest a recorded step may take [s] before the run is called too slow.
MAX_STEP_TIME = 10.0


def recorded_run(params, t_transient, n_steps, rtol, x0=None, t0=0.0):
    """The simulation of procedure A2-A3 / B2-B3: from Eq (27) (or ``x0`` at ``t0``),
    ``t_transient`` seconds, then ``n_steps`` recorded steps, each within MAX_STEP_TIME
    (status "step_limit" when all were recorded)."""
    return simulate(params, t0 + t_transient + MAX_STEP_TIME * n_steps, x0=x0, t0=t0,
                    t_record=t0 + t_transient, max_steps=n_steps, rtol=rtol, atol=rtol)


def run_point(params, t_transient, n_steps, rtol, x0=None, t0=0.0):
    """recorded_run as plain data: its status, entrainment and step descriptors."""
    run = recorded_run(params, t_transient, n_steps, rtol, x0, t0)
    d = describe(run)
    ent = classify(d["t_impact"], params.f_c)
    rows = [tuple(int(d[f][k]) if f == "n_tc" else float(d[f][k]) for f in STEP_FIELDS)
            for k in range(len(run.steps))]
    return {"params": json.dumps(asdict(params), sort_keys=True),
            "status": _STATUS.get(run.status, run.status), "t_final": float(run.t_final),
            "entrainment": ent.kind, "n": ent.n, "m": ent.m, "steps_total": int(run.n_steps),
            "nfev": int(run.nfev), "steps": rows}


def outcome(result):
    """A run_point result as one label: its entrainment if it walked, else its status."""
    return result["entrainment"] if result["status"] == "walking" else result["status"]


def run_batch(points, t_transient, n_steps, rtol):
    """run_point over a batch of (m_c, value, params dict): the unit of work sent
    to an executor, sized so that scheduling costs little."""
    return [(m_c, value, run_point(Params(**p), t_transient, n_steps, rtol))
            for m_c, value, p in points]


def open_store(path, procedure, base=None):
    """The store for ``procedure`` at ``path``: created, or checked to be this sweep's."""
    return Store(path, procedure.identity(base), STORE_VERSION)


def run_sweep(procedure, path, *, masses, base=None, rtol=1e-9, workers=None, executor=None,
              batch_size=None, progress=True):
    """Run every point of ``procedure`` (for each m_c in ``masses``) that the store at
    ``path`` does not hold yet, committing each run as it finishes.

    An interrupted sweep (Ctrl-C, kill) restarted with the same arguments
    resumes: finished runs are kept and not recomputed. A wider or finer grid,
    or more masses, computes only the new points. Returns the number of runs
    computed now.
    """
    points = procedure.points(masses, base)
    with open_store(path, procedure, base) as store:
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

