"""Workload W with the heyoka.py Taylor integrator, for benchmarks/bench_kernel.py only.

heyoka (https://bluescarni.github.io/heyoka.py) is an optional, benchmark-only
dependency (``pip install heyoka``): without it importing this module raises
ImportError.  Nothing under src/ imports it.

Same hybrid system as tests/reference.py, from the same record: the closed-loop
field d/dt [theta1, L_c, theta1_d, L_c_d] with Eq (26) in absolute time, the
``PARAM_NAMES`` as ``heyoka.par[i]`` (one compiled integrator for every f_c),
Table 1 and Eq (27).  Terminal events: impact (theta1 up through phi + alpha;
its callback logs t, applies ``impact_map`` in place and goes on unless lambda2
< 0 after the jump), fell backward (theta1 down through phi - alpha) and
lift-off (lambda2 down through 0), both stopping the run.

Integrators are compiled once per (tol, precision, mode) and cached; ``prepare``
compiles and says how long it took.  heyoka also caches compiled code on disk
(``heyoka.llvm_state.get_diskcache_path()``), so later processes compile fast.
"""
import sys
import time
from functools import lru_cache
from pathlib import Path

import numpy as np

try:
    import heyoka as hy
except ImportError as exc:
    raise ImportError("benchmarks/heyoka_w.py needs heyoka.py, an optional benchmark-only "
                      "dependency: pip install heyoka") from exc

ROOT = Path(__file__).resolve().parent.parent
sys.path[:0] = [p for p in (str(ROOT), str(ROOT / "tests")) if p not in sys.path]
from derive import symbols as S  # noqa: E402
from derive.record import load  # noqa: E402
from reference import PARAM_NAMES, STATE, TABLE1, initial_state  # noqa: E402

_PAR = {name: hy.par[i] for i, name in enumerate(PARAM_NAMES)}


def available(long_double=False):
    """True (this module imports only with heyoka); with ``long_double``, whether
    long double is really wider than double on this machine."""
    return not long_double or np.finfo(np.longdouble).nmant > np.finfo(float).nmant


@lru_cache(maxsize=1)
def _expressions():
    """The record as heyoka expressions: (ODE system, lambda2, post-impact outputs).

    The post-impact outputs are the impact map, lambda2 just after it and
    lambda2 before it, all functions of the state, t and the parameters.
    """
    rec = {name: expr for name, (_, expr) in load().items()}
    desired = {S.L_d: rec["L_d"], S.L_d_d: rec["L_d_d"], S.L_d_dd: rec["L_d_dd"]}
    xs = hy.make_vars(*(s.name for s in STATE))
    names = {**dict(zip(STATE, xs)), S.t: hy.time,
             **{S.BY_NAME[n]: p for n, p in _PAR.items()}}

    def conv(expr):
        return hy.from_sympy(expr, names)

    field = [conv(e) for e in rec["closed_loop"].subs(desired)]              # Eqs (10), (23)-(26)
    lam2 = conv(rec["lambda2"].subs(S.u, rec["u_control"].subs(desired)))    # Sec 2.1
    jump = [conv(e) for e in rec["impact_map"]]                              # Eqs (16), (20), (21)
    post = [*jump, hy.subs(lam2, dict(zip(xs, jump))), lam2]
    return list(zip(xs, field)), lam2, post


class _Impact:
    """The impact event's callback, per lane: log t, apply the impact map in place,
    stop the run if lambda2 < 0 right after the jump."""

    def __init__(self, post, lanes, batch):
        self.post, self.batch = post, batch
        self.times, self.lifted = [[] for _ in range(lanes)], [False] * lanes

    def _post(self, ta, lane):
        """(state index, t, post-impact outputs) of ``lane`` at its current state."""
        idx = (slice(None), lane) if self.batch else slice(None)
        t = ta.time[lane] if self.batch else ta.time
        col = np.ascontiguousarray
        return idx, t, self.post(col(ta.state[idx]), pars=col(ta.pars[idx]), time=t)

    def __call__(self, ta, d_sgn, lane=0):
        idx, t, out = self._post(ta, lane)
        ta.state[idx] = out[:4]
        self.times[lane].append(t)
        self.lifted[lane] = bool(out[4] < 0)
        return not self.lifted[lane]

    def start(self, ta, lane=0):
        """Clear the lane's log; True if lambda2 < 0 already at its current state."""
        self.times[lane], self.lifted[lane] = [], False
        return bool(self._post(ta, lane)[2][5] < 0)


@lru_cache(maxsize=None)
def _integrator(tol, long_double=False, batch=False):
    """Compile the integrator once: returns (integrator, impact callback, seconds)."""
    fp = np.longdouble if long_double else float
    ode, lam2, post = _expressions()
    theta1, phi, alpha = ode[0][0], _PAR["phi"], _PAR["alpha"]
    t0 = time.perf_counter()
    lanes = hy.recommended_simd_size() if batch else 1
    ev, kw = (hy.t_event_batch, {}) if batch else (hy.t_event, {"fp_type": fp})
    up, down = hy.event_direction.positive, hy.event_direction.negative
    impact = _Impact(hy.cfunc(post, vars=[x for x, _ in ode], fp_type=fp), lanes, batch)
    events = [ev(theta1 - (phi + alpha), direction=up, callback=impact, **kw),   # impact
              ev(theta1 - (phi - alpha), direction=down, **kw),                # fell backward
              ev(lam2, direction=down, **kw)]                                  # lift-off
    p = dict(TABLE1, f_c=3.0)                # placeholders (finite in idle batch lanes)
    x0, pars = initial_state(p), [p[n] for n in PARAM_NAMES]
    if batch:
        ta = hy.taylor_adaptive_batch(ode, np.tile(x0[:, None], lanes), tol=tol, t_events=events,
                                      pars=np.tile(np.array(pars)[:, None], lanes))
    else:
        ta = hy.taylor_adaptive(ode, [fp(v) for v in x0], tol=fp(tol), t_events=events,
                                fp_type=fp, pars=[fp(v) for v in pars])
    # Events deep-copy their callbacks: use the integrator's own copy.
    return ta, ta.t_events[0].callback, time.perf_counter() - t0


def prepare(tol=1e-10, long_double=False, batch=False):
    """Compile (if not done yet) the integrator used by ``run``/``batch``; returns the
    compile time [s] of the first call (a heyoka disk-cache hit makes it small)."""
    return _integrator(float(tol), long_double, batch)[2]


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


def run(f_c=3.0, t_end=120.0, tol=1e-10, long_double=False):
    """One W run (Table 1, Eq (27)) from t = 0 to ``t_end`` or a failure.

    ``long_double`` integrates in long double (80-bit on x86-64), a tight
    reference when given a tol near its epsilon (e.g. 1e-18).  Returns a dict:
    ``impact_times``, ``status`` ('walking', 'fell_backward', 'lift_off'),
    ``n_steps`` (Taylor steps, all stance phases), ``order`` (Taylor order),
    ``t_final``; times are long doubles in the long double variant.
    """
    ta, impact, _ = _integrator(float(tol), long_double)
    fp = type(ta.time)
    p = dict(TABLE1, f_c=f_c)
    ta.pars[:] = [p[n] for n in PARAM_NAMES]
    ta.state[:] = initial_state(p)
    ta.time = fp(0)
    ta.reset_cooldowns()
    if impact.start(ta):                  # lambda2 < 0 at t = 0
        return _result([], "lift_off", 0, ta, ta.time)
    outcome, _, _, n_steps, _, _ = ta.propagate_until(fp(t_end))
    return _result(impact.times[0], _status(outcome, impact.lifted[0]), n_steps, ta, ta.time)


def batch(f_cs, t_end=120.0, tol=1e-10):
    """W over ``f_cs`` with ``taylor_adaptive_batch`` (SIMD lanes, double); list of
    ``run``-like dicts in input order.

    A stopping event in any lane interrupts the whole batch propagation, so the
    runs are fed through the lanes: after each ``propagate_until`` a finished
    lane takes the next f_c (restarted at t = 0) or is parked at ``t_end``.
    """
    ta, impact, _ = _integrator(float(tol), batch=True)
    queue, results = list(enumerate(f_cs)), [None] * len(f_cs)
    job, steps = [None] * ta.batch_size, [0] * ta.batch_size

    def set_time(lane, t):                   # the other lanes keep their double-length time
        hi, lo = (a.copy() for a in ta.dtime)
        hi[lane], lo[lane] = t, 0.0
        ta.set_dtime(hi, lo)

    def load(lane):
        while queue:
            k, f_c = queue.pop(0)
            p = dict(TABLE1, f_c=f_c)
            ta.pars[:, lane] = [p[n] for n in PARAM_NAMES]
            ta.state[:, lane] = initial_state(p)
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
