"""Workload W on heyoka.py (https://bluescarni.github.io/heyoka.py), for any formulation
of the walker: the runner shared by benchmarks/heyoka_lean.py and heyoka_record.py.

heyoka is an optional, benchmark-only dependency (``pip install heyoka``); nothing
under src/ imports it. A formulation (``Formulation``) gives the ODE on the state
(theta1, L_c, theta1_d, L_c_d), the lambda2 of lift-off, a parameter vector
(``heyoka.par``) for each f_c and the impact callback; this module builds the three
terminal events of W as heyoka's docs recommend (``t_event``, its callback applying
the reset in place): impact (theta1 up through phi + alpha, Eq 21; the run goes on
unless the callback reports a lift-off), fell backward (theta1 down through phi - alpha)
and lift-off (lambda2 down through 0), and runs them scalar, in batch mode (SIMD lanes)
or as an ensemble on threads. Integrators are compiled once per (formulation, tol,
precision, mode), outside any timing.
"""
import copy
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

try:
    import heyoka as hy
except ImportError as exc:
    raise ImportError("the heyoka benchmarks need heyoka.py, an optional benchmark-only "
                      "dependency: pip install heyoka") from exc


@dataclass(frozen=True)
class Formulation:
    """One way of writing W for heyoka.

    ``ode``: [(variable, rhs)] over (theta1, L_c, theta1_d, L_c_d); ``lambda2``: the
    lift-off expression; ``impact_up``, ``fall_down``: the guards on theta1 (the event
    goes up through, resp. down through, zero); ``pars(f_c, fp)``: the ``heyoka.par``
    values in precision fp; ``x0(f_c)``: Eq (27); ``reset(fp)``: for the precision fp, the pair
    (jump, lifted_at_start) of functions of (state, pars, t) of one lane: jump applies
    the impact map in place and says whether lambda2 < 0 right after it, which stops
    the run; lifted_at_start says whether lambda2 < 0 at the start (or is None);
    ``name``: the label of its rows.
    """

    name: str
    ode: list
    lambda2: object
    impact_up: object
    fall_down: object
    pars: Callable
    x0: Callable
    reset: Callable
    markers: dict = None


class ImpactLog:
    """The impact event's callback, per lane: log t, apply the reset in place and go on
    unless it reports a lift-off."""

    def __init__(self, reset, lanes, batch):
        self.jump, self.lifted_at_start = reset
        self.batch = batch
        self.times, self.lifted = [[] for _ in range(lanes)], [False] * lanes

    def _lane(self, ta, lane):
        """The lane's state and parameters (views) and its time."""
        if self.batch:
            return ta.state[:, lane], ta.pars[:, lane], ta.time[lane]
        return ta.state, ta.pars, ta.time

    def __call__(self, ta, d_sgn, lane=0):
        x, pars, t = self._lane(ta, lane)
        self.times[lane].append(t)
        self.lifted[lane] = self.jump(x, pars, t)
        return not self.lifted[lane]

    def start(self, ta, lane=0):
        """Clear the lane's log; True if the run is a lift-off at its start."""
        self.times[lane], self.lifted[lane] = [], False
        return self.lifted_at_start is not None and self.lifted_at_start(*self._lane(ta, lane))


class MarkerLog:
    """A non-terminal event's callback (scalar): log the times."""

    def __init__(self):
        self.times = []

    def __call__(self, ta, t, d_sgn):
        self.times.append(t)


@dataclass
class Compiled:
    ta: object
    impact: ImpactLog
    seconds: float


_CACHE = {}


def long_double_is_wider():
    """Whether long double really is wider than double on this machine."""
    return np.finfo(np.longdouble).nmant > np.finfo(float).nmant


def compile_w(form, tol, long_double=False, batch=False, compact_mode=False, markers=False):
    """The integrator of ``form`` at ``tol`` (compiled on the first call, then cached):
    ``Compiled`` with the integrator, its own impact callback and the compile time [s]
    (a hit of heyoka's disk cache makes it small)."""
    key = (form.name, float(tol), long_double, batch, compact_mode, markers)
    if key in _CACHE:
        return _CACHE[key]
    fp = np.longdouble if long_double else float
    t0 = time.perf_counter()
    lanes = hy.recommended_simd_size() if batch else 1
    ev, kw = (hy.t_event_batch, {}) if batch else (hy.t_event, {"fp_type": fp})
    up, down = hy.event_direction.positive, hy.event_direction.negative
    impact = ImpactLog(form.reset(fp), lanes, batch)
    events = [ev(form.impact_up, direction=up, callback=impact, **kw),
              ev(form.fall_down, direction=down, **kw),
              ev(form.lambda2, direction=down, **kw)]
    nt = [hy.nt_event(g, callback=MarkerLog(), direction=up, fp_type=fp)
          for g in form.markers.values()] if markers else []
    x0, pars = np.asarray(form.x0(3.0)), np.asarray(form.pars(3.0, fp))   # finite placeholders
    if batch:
        ta = hy.taylor_adaptive_batch(form.ode, np.tile(x0[:, None], lanes), tol=tol,
                                      t_events=events, pars=np.tile(pars[:, None], lanes),
                                      compact_mode=compact_mode)
    else:
        ta = hy.taylor_adaptive(form.ode, [fp(v) for v in x0], tol=fp(tol), t_events=events,
                                nt_events=nt, fp_type=fp, pars=[fp(v) for v in pars],
                                compact_mode=compact_mode)
    # Events deep-copy their callbacks: use the integrator's own copy.
    _CACHE[key] = Compiled(ta, ta.t_events[0].callback, time.perf_counter() - t0)
    return _CACHE[key]


def _status(outcome, lifted):
    if outcome == hy.taylor_outcome.time_limit:
        return "walking"
    code = int(outcome)                      # -1 - k: terminal event k stopped the run
    if code == -2:
        return "fell_backward"
    if code == -3 or (code == -1 and lifted):
        return "lift_off"
    raise RuntimeError(f"heyoka stopped with {outcome}")


def _result(times, status, n_steps, ta, t_final):
    return {"impact_times": np.array(times, dtype=type(t_final)), "status": status,
            "n_steps": int(n_steps), "order": ta.order, "t_final": t_final}


def _start(ta, impact, form, f_c):
    """Load one run (Table 1 at f_c, Eq 27) into a scalar integrator; True if lifted."""
    fp = type(ta.time)
    ta.pars[:] = form.pars(f_c, fp)
    ta.state[:] = [fp(v) for v in form.x0(f_c)]
    ta.time = fp(0)
    ta.reset_cooldowns()
    return impact.start(ta)


def run(form, f_c=3.0, t_end=120.0, tol=1e-10, **options):
    """One W run from t = 0 to ``t_end`` or a failure; a dict with ``impact_times``,
    ``status`` ('walking', 'fell_backward', 'lift_off'), ``n_steps`` (Taylor steps),
    ``order`` and ``t_final`` (long doubles with ``long_double``), and with ``markers``
    the times of each marker. ``options``: those of compile_w but batch."""
    c = compile_w(form, tol, **options)
    ta, impact = c.ta, c.impact
    logs = [e.callback for e in ta.nt_events]
    for log in logs:
        log.times = []
    if _start(ta, impact, form, f_c):
        return _result([], "lift_off", 0, ta, ta.time)
    outcome, _, _, n_steps, *_ = ta.propagate_until(type(ta.time)(t_end))
    out = _result(impact.times[0], _status(outcome, impact.lifted[0]), n_steps, ta, ta.time)
    if logs:
        out["markers"] = {name: log.times for name, log in zip(form.markers, logs)}
    return out


def ensemble(form, f_cs, t_end=120.0, tol=1e-10, workers=None):
    """W over ``f_cs`` with ``ensemble_propagate_until`` (one scalar integrator copy per
    run, on ``workers`` threads); list of ``run``-like dicts in input order."""
    c = compile_w(form, tol)
    f_cs, lifted = list(f_cs), {}

    def gen(ta, i):
        lifted[i] = _start(ta, ta.t_events[0].callback, form, f_cs[i])
        if lifted[i]:
            ta.time = float(t_end)           # nothing to integrate
        return ta

    out = hy.ensemble_propagate_until(copy.deepcopy(c.ta), float(t_end), len(f_cs), gen,
                                      algorithm="thread", max_workers=workers)
    results = []
    for i, (ta, outcome, _, _, n_steps, *_) in enumerate(out):
        impact = ta.t_events[0].callback
        status = "lift_off" if lifted[i] else _status(outcome, impact.lifted[0])
        results.append(_result(impact.times[0], status, n_steps, ta, ta.time))
    return results


def batch(form, f_cs, t_end=120.0, tol=1e-10):
    """W over ``f_cs`` with ``taylor_adaptive_batch`` (SIMD lanes, double); list of
    ``run``-like dicts in input order.

    A stopping event in any lane interrupts the whole batch propagation, so the
    runs are fed through the lanes: after each ``propagate_until`` a finished
    lane takes the next f_c (restarted at t = 0) or is parked at ``t_end``.
    """
    c = compile_w(form, tol, batch=True)
    ta, impact = c.ta, c.impact
    queue, results = list(enumerate(f_cs)), [None] * len(f_cs)
    job, steps = [None] * ta.batch_size, [0] * ta.batch_size

    def set_time(lane, t):                   # the other lanes keep their double-length time
        hi, lo = (a.copy() for a in ta.dtime)
        hi[lane], lo[lane] = t, 0.0
        ta.set_dtime(hi, lo)

    def load(lane):
        while queue:
            k, f_c = queue.pop(0)
            ta.pars[:, lane] = form.pars(f_c, float)
            ta.state[:, lane] = form.x0(f_c)
            set_time(lane, 0.0)
            ta.reset_cooldowns(lane)
            if not impact.start(ta, lane):
                job[lane], steps[lane] = k, 0
                return
            results[k] = _result([], "lift_off", 0, ta, 0.0)
        job[lane] = None
        set_time(lane, float(t_end))         # idle: nothing left to integrate

    for lane in range(ta.batch_size):
        load(lane)
    while any(k is not None for k in job):
        ta.propagate_until(float(t_end))
        for lane, (outcome, _, _, n, *_) in enumerate(ta.propagate_res):
            if job[lane] is None:
                continue
            steps[lane] += n
            # Interrupted by another lane's stop (its own last step ended normally or
            # at an impact, outcome k >= 0 for event k with the run going on).
            if outcome == hy.taylor_outcome.success or int(outcome) >= 0:
                continue
            results[job[lane]] = _result(impact.times[lane], _status(outcome, impact.lifted[lane]),
                                         steps[lane], ta, float(ta.time[lane]))
            load(lane)
    return results
