"""One run of the hybrid walker: simulate() and its result, Run (through crw_sym.core.kernel)."""
import itertools
import os
from collections.abc import Iterable, Sized
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, fields
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..util import checks
from . import kernel
from .descriptors import Entrainment, classify, describe
from .params import Params

#: Steps per second of simulated time that simulate() makes room for at first.
STEPS_PER_SECOND = 20

#: Runs that simulate_many hands a thread at a time, which the kernel advances
#: kernel.lib.CRW_LANES at a time (kernel.run_batch): enough that a lane emptied by a
#: short run (a fall) is refilled, few enough that every thread gets work.
BATCH = 16

#: What each status of kernel.STATUS means, as Run.message says it (the kernel's
#: crw_status_texts, status.h).
MESSAGES = kernel.STATUS_MESSAGE


@dataclass(frozen=True, repr=False, eq=False)
class Run(kernel.KernelRun):
    """The result of simulate(): how the run ended and one record per recorded step.

    Attributes
    ----------
    status : str
        How it ended: "walking" (reached t_end), "step_limit" (max_steps recorded),
        or a failure, "fell_backward", "lift_off", "non_finite", "step_underflow".
    t_final : float
        t_end, or the time of the failure [s].
    x_final : ndarray (4,)
        The state (theta1 [rad], L_c [m], theta1_d [rad/s], L_c_d [m/s]) at t_final.
    steps : structured ndarray (kernel.STEP_DTYPE)
        One record per recorded step: it runs from ``t_start`` (the previous impact, or
        the start) to its impact ``t_impact`` [s]; ``theta1_d_minus``, ``theta1_d_plus``
        [rad/s], ``L_c_d_minus``, ``L_c_d_plus`` [m/s] and ``L_c_impact`` [m] at the
        impact; ``t_w`` mid-stance (theta1 = phi) [s]; ``t_c[:n_tc]`` the minima of L_c
        [s]; ``lambda2_min`` the smallest ground reaction in the step [N] at
        ``t_lambda2_min`` [s]; its efficiency (crw_sym.core.efficiency, derive/energy.py),
        NaN unless simulate() was asked for it (``efficiency=True``):
        ``work``, ``work_positive``, ``work_absolute`` the integrals of P = u L_c_d, of
        max(P, 0) and of |P| [J], ``gravity_work`` gravity's work over the flow and
        ``impact_loss`` the kinetic energy the impact takes [J]; ``u_peak`` the largest |u|
        [N] at ``t_u_peak``, ``L_c_min`` and ``L_c_max`` the rail travel [m] at
        ``t_L_c_min`` and ``t_L_c_max`` [s], all located, the step's first instant included.
    n_steps : int
        Steps completed, recorded or not.
    nfev : int
        Right-hand side evaluations (series expansions on the fast path).
    samples : ndarray (len(t_samples), len(kernel.SAMPLE_COLUMNS)) or None
        The dense output at ``t_samples``, NaN past the end of the run; see sample().
    sampled : tuple of str
        The columns of ``samples`` that hold values: kernel.SAMPLE_COLUMNS, or
        kernel.STATE_COLUMNS for a run asked for ``state_samples``.
    params : Params
        The parameters of the run.
    """

    params: Params

    def __repr__(self) -> str:
        return (f"Run(status={self.status!r}, steps={len(self.steps)}, "
                f"t_final={self.t_final!r}, entrainment={self.entrainment.kind!r})")

    @property
    def success(self) -> bool:
        """True if the run ended at t_end or with max_steps recorded, not by a failure."""
        return self.status in ("walking", "step_limit")

    @property
    def message(self) -> str:
        """How the run ended, in words."""
        return MESSAGES[self.status]

    @property
    def entrainment(self) -> Entrainment:
        """descriptors.classify of the recorded impacts (Section 4.2)."""
        return classify(self.steps["t_impact"], self.params.f_c)

    def describe(self) -> dict[str, np.ndarray]:
        """descriptors.describe: T, f_w, t_w_vertical, psi_vertical_1..4 (and the floor
        reading's), speed, ... of every recorded step (Section 4.1)."""
        return describe(self)

    @property
    def T(self) -> np.ndarray:
        """Step periods, impact to impact [s] (Section 4.1)."""
        return np.diff(self.steps["t_impact"])

    def sample(self, name: str) -> np.ndarray:
        """One column of the dense samples: t [s], theta1 [rad], L_c [m], theta1_d
        [rad/s], L_c_d [m/s], u [N], lambda2 [N], or e = L_d - L_c [m], the tracking
        error; NaN past the end of the run.

        Raises
        ------
        ValueError
            If the run was made without ``t_samples``, ``name`` is not a column, or the
            run sampled the state only (``state_samples``) and ``name`` is not of it.
        """
        if self.samples is None:
            raise ValueError("the run has no samples: pass t_samples to simulate()")
        if name not in self.sampled:
            raise ValueError(f"name = {name!r}: must be one of {self.sampled}"
                             + ("" if name not in kernel.SAMPLE_COLUMNS else
                                " (the run sampled the state only: state_samples=True)"))
        return self.samples[:, kernel.SAMPLE_COLUMNS.index(name)]

    def z_after_impact(self, k: int = -1) -> np.ndarray:
        """z = (L_c [m], theta1_d [rad/s], L_c_d [m/s], t [s]) just after the impact of
        recorded step ``k``, the return map's coordinates (orbits; Eq 21)."""
        s = self.steps[k]
        return np.array([s["L_c_impact"], s["theta1_d_plus"], s["L_c_d_plus"], s["t_impact"]])


def _start(params: Params, x0: ArrayLike, t0: float, mode: str) -> np.ndarray:
    """x0 as a state the walker can be in: four finite numbers, theta1 within the stance
    range [phi - alpha, phi + alpha) (the stance leg between two impacts, Eq 21), the
    wobbling mass inside its rail (|L_c| < L_rail / 2), and the rear tip on the ground,
    lambda2 >= 0 (Section 2.1)."""
    start = checks.state("x0", x0, "theta1, L_c, theta1_d, L_c_d")
    checks.real("x0[0] (theta1)", start[0], params.phi - params.alpha,
                params.phi + params.alpha, unit="rad", high_open=True)
    if params.L_rail < np.inf:
        checks.real("x0[1] (L_c)", start[1], -params.L_rail / 2, params.L_rail / 2, unit="m",
                    low_open=True, high_open=True)
    lambda2 = kernel.lambda2(params.kernel_array(), start, t0, mode)
    if not lambda2 >= 0:
        raise ValueError(f"x0 = {x0!r}: lambda2 = {lambda2:.6g} N at the start, must be >= 0 "
                         "(the rear tip would lift off the ground at once)")
    return start


def _samples(t_samples: ArrayLike, t0: float, t_end: float) -> np.ndarray:
    """t_samples as finite, non-decreasing times within [t0, t_end], sized before the
    samples' array is made, and before any array of them: an iterable without a length
    (a generator) is read only up to the limit."""
    most = checks.limit("bytes") // (8 * len(kernel.SAMPLE_COLUMNS))
    if isinstance(t_samples, np.ndarray):
        size = t_samples.size
    elif isinstance(t_samples, Sized):
        size = len(t_samples)
    elif isinstance(t_samples, Iterable):
        try:
            t_samples = np.fromiter(itertools.islice(t_samples, most + 1), dtype=float)
        except (TypeError, ValueError):
            raise ValueError("t_samples: must be a 1-D array of times [s]") from None
        size = len(t_samples)
    else:
        size = 1
    checks.within_limit("t_samples", size * 8 * len(kernel.SAMPLE_COLUMNS), "bytes",
                        f"{size} samples of {len(kernel.SAMPLE_COLUMNS)} columns")
    ts = np.asarray(t_samples)
    if ts.ndim != 1 or not np.issubdtype(ts.dtype, np.number) or np.iscomplexobj(ts):
        raise ValueError("t_samples: must be a 1-D array of times [s]")
    checks.within_limit("t_samples", ts.size * 8 * len(kernel.SAMPLE_COLUMNS), "bytes",
                        f"{ts.size} samples of {len(kernel.SAMPLE_COLUMNS)} columns")
    ts = np.ascontiguousarray(ts, dtype=float)
    if not np.all(np.isfinite(ts)):
        k = int(np.flatnonzero(~np.isfinite(ts))[0])
        raise ValueError(f"t_samples[{k}] = {ts[k]!r}: every sample time must be finite")
    if np.any(np.diff(ts) < 0):
        k = int(np.flatnonzero(np.diff(ts) < 0)[0]) + 1
        raise ValueError(f"t_samples[{k}] = {ts[k]!r} < t_samples[{k - 1}] = {ts[k - 1]!r}: "
                         "sample times must be non-decreasing")
    if ts.size and (ts[0] < t0 or ts[-1] > t_end):
        raise ValueError(f"t_samples: must lie within [t0, t_end] = [{t0}, {t_end}] s, "
                         f"got [{ts[0]}, {ts[-1]}]")
    return ts


def step_records(name: str, count: int) -> int:
    """``count`` step records to make room for: an integer >= 1, its room held to
    checks.limit("bytes")."""
    count = checks.integer(name, count, 1)
    checks.within_limit(name, count * kernel.STEP_DTYPE.itemsize, "bytes",
                        f"room for {count} step records")
    return count


def unrecorded_walk(name: str, seconds: float) -> None:
    """Refuse a walk of ``seconds`` before the first record above checks.limit("seconds"):
    only a failure ends it early, so a walking gait would walk it all (1e307 s, a hang)."""
    checks.within_limit(name, seconds, "seconds", "the walk before the first record")


def drive_mode(params: Params, control: bool = True, exact_tracking: bool = True) -> str:
    """The kernel's mode (kernel.MODE) for ``params.drive``: "passive" without control;
    for "tracking", "tracking_exact" (the fast path) or "tracking" (the general path) as
    ``exact_tracking`` says; "spring", "phase_reset" and "fourier" run on the general path."""
    if not control:
        return "passive"
    if params.drive == "tracking":
        return "tracking_exact" if exact_tracking else "tracking"
    return params.drive


def simulate(params: Params, t_end: float, *, x0: ArrayLike | None = None, t0: float = 0.0,
             rtol: float = 1e-10, atol: float = 1e-10, max_steps: int = 100_000,
             t_record: float | None = None, control: bool = True,
             exact_tracking: bool = True, t_samples: ArrayLike | None = None,
             state_samples: bool = False, efficiency: bool = False) -> Run:
    """Integrate the hybrid walker from Eq (27) (or ``x0``) at ``t0`` until ``t_end`` or
    a failure.

    Parameters
    ----------
    params : Params
        The walker and its control.
    t_end : float
        End of the run [s], > t0.
    x0 : array_like of 4 floats, optional
        Start (theta1 [rad], L_c [m], theta1_d [rad/s], L_c_d [m/s]); default Eq (27),
        Params.initial_state().
    t0 : float, optional
        Time of the start [s] (the forcing of Eq (26) is sin(2 pi f_c t)); default 0.
    rtol, atol : float, optional
        Relative and absolute tolerances of the integrator, in [1e-14, 1)
        (checks.MIN_TOL: below it double precision cannot honour them); default 1e-10.
        The fast path uses min(rtol, atol).
    max_steps : int, optional
        The run stops with status "step_limit" once this many steps are recorded
        (procedures A3, B3: 100 s of transient, then 20 steps); default 100000.
    t_record : float, optional
        Steps that start at or after ``t_record`` [s], in [t0, t_end], are recorded;
        default ``t0``.
    control : bool, optional
        False sets u = 0 [N]: the passive walker whose wobbling mass slides freely
        along its rail (for energy checks; the rail has no end stop). Default True,
        the drive of ``params.drive`` (Eqs (24)-(26) for "tracking").
    exact_tracking : bool, optional
        For ``params.drive`` "tracking" only: True (the fast path, default) takes L_c in
        closed form, since the tracking error obeys e'' + K_D e' + K_P e = 0 between
        impacts, and integrates only theta1 by Taylor series of the zero dynamics; False
        integrates Eq (10) whole with DOP853 (the general path). The "spring",
        "phase_reset" and "fourier" drives always run on the general path (drive_mode).
    t_samples : array_like of float, optional
        Increasing times within [t0, t_end] [s] at which to sample the state densely
        (Run.samples, Run.sample()).
    state_samples : bool, optional
        True samples t and the state only (kernel.STATE_COLUMNS; u, lambda2 and e are
        NaN, and Run.sample() refuses them), at about a third of the cost of a whole sample;
        default False.
    efficiency : bool, optional
        True tallies each recorded step's efficiency in the kernel (Run.steps' ``work``
        to ``t_L_c_max``, crw_sym.core.efficiency): the works split at the located zeros of
        the power, the impact loss, the located extrema of u and L_c. Default False:
        those fields are NaN, and the run does not pay for them (on the general path,
        where the tally reads the dense output of every step, it also makes fewer
        right-hand side evaluations, nfev).

    Returns
    -------
    Run
        Its ``status``, ``success`` and ``message``, the recorded ``steps``, and the
        ``entrainment`` and ``describe()`` descriptors of Section 4.

    Raises
    ------
    TypeError
        If ``params`` is not a Params, a number is not a real number, max_steps is not
        an integer, or control, exact_tracking, state_samples or efficiency is not a
        bool.
    ValueError
        Naming the argument, its value and its range: t_end not finite or <= t0, a
        tolerance outside [1e-14, 1), max_steps < 1 or more records than the memory
        limit (checks.LIMITS) allows, t_record outside [t0, t_end] or more than the limit
        of seconds (checks.LIMITS, CRW_MAX_SECONDS) after t0, x0 not 4 finite
        numbers, with theta1 outside [phi - alpha, phi + alpha), |L_c| >= L_rail / 2
        or lambda2 < 0, or
        t_samples not finite and non-decreasing within [t0, t_end] or above the limit.
    """
    settings = _settings(t_end, x0=x0, t0=t0, rtol=rtol, atol=atol, max_steps=max_steps,
                         t_record=t_record, control=control, exact_tracking=exact_tracking,
                         t_samples=t_samples, state_samples=state_samples,
                         efficiency=efficiency)
    return _runs([_request(params, settings)])[0]


@dataclass(frozen=True)
class _Request:
    """One simulate() call, its arguments checked: the parameters, kernel.run()'s
    arguments but the room for records, and the most records asked for (max_steps)."""

    params: Params
    arguments: dict[str, Any]
    max_steps: int

    def room(self) -> int:
        """The records made room for at first: a generous STEPS_PER_SECOND, at most
        max_steps; a run that needs more is run again with room for all max_steps (the
        kernel is deterministic: the same result)."""
        a = self.arguments
        span = a["t_end"] - a["t_record"]           # t_end may be 1e308
        return int(min(self.max_steps, STEPS_PER_SECOND * span + 16))


def _settings(t_end: float, *, x0: ArrayLike | None = None, t0: float = 0.0,
              rtol: float = 1e-10, atol: float = 1e-10, max_steps: int = 100_000,
              t_record: float | None = None, control: bool = True,
              exact_tracking: bool = True, t_samples: ArrayLike | None = None,
              state_samples: bool = False, efficiency: bool = False) -> dict[str, Any]:
    """simulate()'s arguments but ``params`` checked (as its docstring says), once for
    any number of runs: kernel.run()'s arguments that they fix, with ``x0``,
    ``control``, ``exact_tracking`` and max_steps (_request reads them)."""
    t0 = checks.real("t0", t0, unit="s")
    t_end = checks.real("t_end", t_end, t0, unit="s", low_open=True)
    rtol, atol = checks.tolerance("rtol", rtol), checks.tolerance("atol", atol)
    control = checks.flag("control", control)
    exact_tracking = checks.flag("exact_tracking", exact_tracking)
    efficiency = checks.flag("efficiency", efficiency)
    state_samples = checks.flag("state_samples", state_samples)
    max_steps = step_records("max_steps", max_steps)
    t_record = t0 if t_record is None else checks.real("t_record", t_record, t0, t_end,
                                                       unit="s")
    unrecorded_walk(f"t_record = {t_record!r}", t_record - t0)
    ts = None if t_samples is None else _samples(t_samples, t0, t_end)
    return {"x0": x0, "control": control, "exact_tracking": exact_tracking,
            "max_steps": int(max_steps),
            "run": {"t0": t0, "t_end": t_end, "t_record": t_record, "rtol": rtol,
                    "atol": atol, "t_samples": ts, "tally": efficiency,
                    "state_samples": state_samples}}


def _request(params: Params, settings: dict[str, Any]) -> _Request:
    """One run of ``params`` under _settings()'s ``settings``, ``params`` checked."""
    checks.instance("params", params, Params, "a crw_sym.Params")
    mode = drive_mode(params, settings["control"], settings["exact_tracking"])
    x0, t0 = settings["x0"], settings["run"]["t0"]
    start = params.initial_state() if x0 is None else _start(params, x0, t0, mode)
    return _Request(params, {"p": params.kernel_array(), "mode": mode, "x0": start,
                             **settings["run"]}, settings["max_steps"])


def _runs(requests: list[_Request]) -> list[Run]:
    """The runs of ``requests``: one alone by kernel.run, several together by
    kernel.run_batch (the same results to the bit); those that filled their first room
    run again with room for all their max_steps."""
    first = [{**r.arguments, "max_steps": r.room()} for r in requests]
    done = ([kernel.run(**first[0])] if len(requests) == 1 else kernel.run_batch(first))
    for i, (r, run) in enumerate(zip(requests, done)):
        if run.status == "step_limit" and r.room() < r.max_steps:
            done[i] = kernel.run(**{**r.arguments, "max_steps": r.max_steps})
    return [Run(params=r.params, **{f.name: getattr(run, f.name) for f in fields(run)})
            for r, run in zip(requests, done)]


def simulate_each(calls: Iterable[tuple[Params, float, dict[str, Any]]]
                  ) -> list[Run | ValueError]:
    """simulate(params, t_end, **options) for each (params, t_end, options) of ``calls``, on
    this thread, the fast path's runs advanced together (kernel.run_batch), as
    simulate_many does with one set of options for all.

    Parameters
    ----------
    calls : iterable of (Params, float, dict)
        Each run's simulate() arguments: its parameters, t_end and keyword arguments
        (other starts ``x0`` and times ``t0``, say).

    Returns
    -------
    list
        In the order of ``calls``: each call's Run, simulate()'s to the bit; or, for a
        call whose arguments simulate() refuses with a ValueError (a start where lambda2
        < 0, say), that ValueError, its message simulate()'s.

    Raises
    ------
    TypeError
        As simulate() does; or if ``calls`` is not an iterable of such triples.
    ValueError
        If ``calls`` holds more than checks.limit("points") calls.
    """
    listed = checks.collected("calls", calls, "calls")
    requests: list[_Request] = []
    refused: dict[int, ValueError] = {}
    for i, call in enumerate(listed):
        what = "a tuple (params, t_end, options dict)"
        if not (isinstance(call, tuple) and len(call) == 3):
            raise TypeError(f"calls[{i}] must be {what}, got {type(call).__name__}")
        params, t_end, options = call
        checks.instance(f"calls[{i}][2]", options, dict, "an options dict")
        try:
            requests.append(_request(params, _settings(t_end, **options)))
        except ValueError as refusal:
            refused[i] = refusal
    runs = iter(_runs(requests) if requests else [])
    return [refused[i] if i in refused else next(runs) for i in range(len(listed))]


def simulate_many(params_list: Iterable[Params], t_end: float, *, workers: int | None = None,
                  **options: Any) -> list[Run]:
    """simulate() for each parameter point, on threads, in batches of BATCH runs.

    The kernel releases the GIL, so the threads run in parallel, and advances the fast
    path's runs of a batch kernel.lib.CRW_LANES at a time, their series computed together
    (kernel.run_batch); each run is independent, so the results are simulate()'s to the
    bit whatever the number of workers.

    Parameters
    ----------
    params_list : iterable of Params
        The parameter points.
    t_end : float
        End of every run [s].
    workers : int, optional
        Threads, >= 1; default every core.
    **options
        Keyword arguments of simulate(), the same for every run.

    Returns
    -------
    list of Run
        In the order of ``params_list``.

    Raises
    ------
    TypeError
        If ``workers`` is not an integer, or as simulate() does.
    ValueError
        If ``workers`` < 1, ``params_list`` holds more than checks.limit("points") points,
        or as simulate() does.
    """
    points = checks.collected("params_list", params_list, "parameter points")
    n_workers = (os.cpu_count() or 1) if workers is None else checks.integer("workers",
                                                                             workers, 1)
    settings = _settings(t_end, **options)
    requests = [_request(p, settings) for p in points]
    if n_workers == 1 or len(requests) <= BATCH:   # in this thread: no pool's hand-offs
        return _runs(requests)
    batches = [requests[i:i + BATCH] for i in range(0, len(requests), BATCH)]
    with ThreadPoolExecutor(max_workers=n_workers) as pool:
        return list(itertools.chain.from_iterable(pool.map(_runs, batches)))
