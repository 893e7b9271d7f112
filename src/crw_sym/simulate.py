"""One run of the hybrid walker through the compiled kernel (crw_sym._kernel)."""
import math
import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from ._kernel import ffi, lib
from .params import Params

#: The run's status codes of status.h, by name.
STATUS = {i: ffi.string(lib.crw_status_name(i)).decode() for i in range(lib.CRW_N_STATUS)}


def _step_dtype():
    """numpy view of crw_step_t, with the C struct's own fields and offsets."""
    fields = ffi.typeof("crw_step_t").fields
    formats = {"double": np.float64, "int": np.int32}

    def dtype_of(ctype):
        if ctype.kind == "array":
            return (formats[ctype.item.cname], ctype.length)
        return formats[ctype.cname]

    return np.dtype({"names": [name for name, _ in fields],
                     "formats": [dtype_of(f.type) for _, f in fields],
                     "offsets": [f.offset for _, f in fields],
                     "itemsize": ffi.sizeof("crw_step_t")})


STEP_DTYPE = _step_dtype()
#: Hash of generated/ and the kernel's C sources, fixed when the kernel was built.
CODE_VERSION = ffi.string(lib.crw_code_version()).decode()
#: Steps per second of simulated time that simulate() makes room for at first.
STEPS_PER_SECOND = 20

#: Columns of Run.samples (hybrid.h, CRW_NSAMPLE).
SAMPLE_COLUMNS = ("t", "theta1", "L_c", "theta1_d", "L_c_d", "u", "lambda2", "e")


@dataclass(frozen=True)
class Run:
    """A run: its status, where it ended, and one record per recorded step
    (``n_steps`` counts every completed step, recorded or not).

    ``steps`` is a numpy structured array (STEP_DTYPE): each step runs from
    ``t_start`` (the previous impact, or the start) to its impact ``t_impact``;
    ``t_w`` is mid-stance (theta1 = phi), ``t_c[:n_tc]`` the minima of L_c,
    ``lambda2_min`` the smallest ground reaction seen in the step.
    """

    params: Params
    status: str
    t_final: float
    x_final: np.ndarray
    steps: np.ndarray
    n_steps: int
    nfev: int
    samples: np.ndarray = None

    def sample(self, name):
        """One column of the dense samples: t, theta1, L_c, theta1_d, L_c_d, u, lambda2,
        or e = L_d - L_c, the tracking error; NaN past the end of the run."""
        return self.samples[:, SAMPLE_COLUMNS.index(name)]

    @property
    def T(self):
        """Step periods, impact to impact [s] (Section 4.1)."""
        return np.diff(self.steps["t_impact"])


def simulate(params, t_end, *, x0=None, t0=0.0, rtol=1e-10, atol=1e-10, max_steps=100_000,
             t_record=None, control=True, exact_tracking=True, t_samples=None):
    """Integrate from Eq (27) (or ``x0``) at time ``t0`` until ``t_end`` or a failure.

    The steps that start at or after ``t_record`` (default ``t0``) are
    recorded; once ``max_steps`` are, the run stops with status "step_limit"
    (procedures A3, B3: 100 s of transient, then 20 steps).
    ``control`` False sets u = 0: the passive walker whose wobbling mass slides
    freely along its rail (for energy checks; the rail has no end stop).
    With the controller of Eqs (24)-(26), ``exact_tracking`` True (the fast
    path) takes L_c in closed form, since the tracking error obeys
    e'' + K_D e' + K_P e = 0 between impacts, and integrates only theta1, by
    Taylor series of the zero dynamics to the tolerance min(rtol, atol) (Run.nfev
    then counts series expansions); False integrates Eq (10) whole with DOP853
    (the general path, any u).
    ``t_samples`` (increasing, within [t0, t_end]) asks for dense output there,
    returned as ``Run.samples`` (columns SAMPLE_COLUMNS).
    """
    if not isinstance(params, Params):
        raise TypeError(f"params must be a crw_sym.Params, got {type(params).__name__}")
    if not t_end > t0:
        raise ValueError(f"t_end = {t_end!r}: must be > t0 = {t0!r}")
    for name, tol in (("rtol", rtol), ("atol", atol)):
        if not 0 < tol < 1:
            raise ValueError(f"{name} = {tol!r}: must lie in (0, 1)")
    if int(max_steps) < 1:
        raise ValueError(f"max_steps = {max_steps!r}: must be >= 1")
    t_record = t0 if t_record is None else float(t_record)
    if not t0 <= t_record <= t_end:
        raise ValueError(f"t_record = {t_record!r}: must lie in [t0, t_end] = [{t0}, {t_end}]")
    x0 = params.initial_state() if x0 is None else np.asarray(x0, dtype=float)
    if x0.shape != (4,) or not np.all(np.isfinite(x0)):
        raise ValueError(f"x0 = {x0!r}: must be 4 finite numbers (theta1, L_c, theta1_d, L_c_d)")
    ts = np.zeros(0) if t_samples is None else np.ascontiguousarray(t_samples, dtype=float)
    if ts.ndim != 1 or np.any(np.diff(ts) < 0) or (ts.size and (ts[0] < t0 or ts[-1] > t_end)):
        raise ValueError(f"t_samples must be increasing within [t0, t_end] = [{t0}, {t_end}]")
    samples = np.full((ts.size, lib.CRW_NSAMPLE), np.nan)
    mode = (lib.CRW_MODE_PASSIVE if not control else
            lib.CRW_MODE_TRACKING_EXACT if exact_tracking else lib.CRW_MODE_TRACKING)
    # Room for a generous STEPS_PER_SECOND; a run that needs more is run again
    # with room for all max_steps (the kernel is deterministic: same result).
    room = min(int(max_steps), int(STEPS_PER_SECOND * (t_end - t_record)) + 16)
    options = ffi.new("crw_options_t *", {
        "mode": mode, "t0": t0, "t_end": t_end, "t_record": t_record, "rtol": rtol,
        "atol": atol, "t_max_step": math.inf, "t_samples": ffi.from_buffer("double[]", ts),
        "n_samples": ts.size})
    while True:
        steps = ffi.new("crw_step_t[]", room)
        run = ffi.new("crw_run_t *")
        options.max_steps = room
        lib.crw_run(params.kernel_array(), ffi.new("double[]", list(x0)), options, steps,
                    ffi.from_buffer("double[]", samples), ffi.NULL, run)
        if run.status != lib.CRW_STEP_LIMIT or room == int(max_steps):
            break
        room = int(max_steps)
    n = run.n_recorded
    records = np.frombuffer(ffi.buffer(steps, n * STEP_DTYPE.itemsize), dtype=STEP_DTYPE).copy()
    return Run(params, STATUS[run.status], run.t_final, np.array(list(run.x_final)), records,
               run.n_steps, run.nfev, samples if t_samples is not None else None)


def simulate_many(params_list, t_end, *, workers=None, **options):
    """simulate() for each parameter point, on ``workers`` threads (default: every core).

    The kernel releases the GIL, so threads run in parallel; each run is
    independent, so the results are identical whatever the number of workers,
    and come back in the order of ``params_list``.
    """
    params_list = list(params_list)
    workers = os.cpu_count() if workers is None else int(workers)
    if workers < 1:
        raise ValueError(f"workers = {workers!r}: must be >= 1")
    with ThreadPoolExecutor(max_workers=workers) as pool:
        return list(pool.map(lambda p: simulate(p, t_end, **options), params_list))
