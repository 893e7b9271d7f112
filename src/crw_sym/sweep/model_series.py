"""What Figs 2, 3, 4, 5 and 8 show, computed once: Eq (22)'s R over its grid and the
runs of Section 3 sampled densely, saved in one results file (crw_sym.io.results, kind
"model_series") beside the sweep's stores. The runs are of procedure A's parameters (Table
1 at phi = 0.07 rad, with the sweep's --set: ``base``) at the paper's f_c and m_c. The
figures only read it; it is computed again only when the code version, this module or
``base`` changes."""
import json
from dataclasses import replace
from pathlib import Path

import numpy as np

from ..core import kernel
from ..core.descriptors import MID_STANCE, PSI_READING
from ..core.params import Params
from ..core.simulate import simulate
from ..io import results
from ..io.store import STORE_VERSION, StoreError
from ..util.fingerprint import code_digest

FILE = "model_series.sqlite"
SAMPLE_DT = 1e-3
#: Fig 2's grid: 0 <= alpha <= pi/4, 1e-3 <= beta <= 1e3 (log beta), N_R points each.
N_R = 181
#: The forcing frequencies of Figs 3 and 4, and of Fig 5's three panels [Hz].
F_C_SERIES = {"fig3": 1.0, "fig4": 3.0}
F_C_FIG5 = (1.85, 1.90, 1.95)
#: Fig 8: one steady step after this transient, at m_c = 0.1 kg and f_c = 3.5 Hz.
FIG8 = {"m_c": 0.1, "f_c": 3.5, "t_transient": 100.0}
SERIES = ("theta1", "L_c", "e", "L_c_d", "u", "lambda2")
#: Table 1, the parameters of the model series unless a sweep sets others.
TABLE_1 = Params()


def R(alpha, beta):
    """Eq (22), theta1_d+ / theta1_d-, as the compiled impact map (Eq 16) applies it:
    a unit pre-impact theta1_d with L_c = L_c_d = 0, m_w = 1 and m_c = beta."""
    p = Params(m1=0.25, m3=0.5, m_c=float(beta)).kernel_array(alpha=alpha)    # m_w = 1
    return kernel.impact(p, np.array([0.07 + alpha, 0.0, 1.0, 0.0]))[2]


def r_grid(n=N_R):
    """Fig 2's table: alpha [rad], log10 beta and R on an n x n grid (flattened)."""
    alpha, log_beta = np.meshgrid(np.linspace(0.0, np.pi / 4, n), np.linspace(-3, 3, n))
    r = np.array([R(a, 10.0 ** b) for a, b in zip(alpha.ravel(), log_beta.ravel())])
    return {"alpha": alpha.ravel(), "log_beta": log_beta.ravel(), "R": r}


def sampled(params, t_end, t0=0.0):
    """A run from the start of Eq (27), sampled every SAMPLE_DT from t0 to t_end."""
    return simulate(params, t_end, t_samples=np.arange(t0, t_end + SAMPLE_DT / 2, SAMPLE_DT))


def series(f_c, t_end=10.0, base=TABLE_1):
    """Figs 3 and 4: t, theta1, L_c, the tracking error e, L_c-dot, u and lambda2 at f_c
    (``base`` otherwise: Table 1 by default), and the run."""
    run = sampled(replace(base, f_c=f_c), t_end)
    return {"t": run.sample("t"), **{n: run.sample(n) for n in SERIES}}, run


def fig5_runs(t_end=20.0, base=TABLE_1):
    """Fig 5: theta1 at each f_c of F_C_FIG5 (one long table; ``base`` otherwise), and
    each run's outcome."""
    rows, outcomes = [], []
    for f_c in F_C_FIG5:
        run = sampled(replace(base, f_c=f_c), t_end)
        rows.append((np.full(run.samples.shape[0], f_c), run.sample("t"), run.sample("theta1")))
        outcomes.append((f_c, run.status, run.t_final))
    f, t, th = (np.concatenate(c) for c in zip(*rows))
    return ({"f_c": f, "t": t, "theta1": th},
            {k: np.array(v) for k, v in zip(("f_c", "status", "t_final"), zip(*outcomes))})


def fig8_step(n=400, base=TABLE_1):
    """Fig 8: one steady step of the 1:2 gait (FIG8; ``base`` otherwise): theta1 and L_c
    at n times inside
    it (from its start), and the step's t_w (the reading of Fig 7,
    descriptors.PSI_READING), t_c1, t_c2 and T.

    Raises
    ------
    RuntimeError
        The run does not walk to the end of the transient.
    """
    p = replace(base, m_c=FIG8["m_c"], f_c=FIG8["f_c"])
    run = simulate(p, FIG8["t_transient"] + 2.0)
    if run.status != "walking" or len(run.steps) < 2:
        raise RuntimeError(f"Fig 8: the run did not walk ({run.status} at {run.t_final:.2f} s)")
    step = run.steps[-1]
    t0, t1 = step["t_start"], step["t_impact"]
    t = np.linspace(t0, t1, n + 2)[1:-1]                     # inside the stance
    dense = simulate(p, t1, t_samples=t)
    marks = {"t_w": step[MID_STANCE[PSI_READING]] - t0, "T": t1 - t0}
    marks.update({f"t_c{i + 1}": tc - t0 for i, tc in enumerate(step["t_c"][:step["n_tc"]])})
    return ({"t": t - t0, "theta1": dense.sample("theta1"), "L_c": dense.sample("L_c")},
            {"name": np.array(list(marks)), "time": np.array(list(marks.values()))})


def compute(base=TABLE_1):
    """Every table of the file: fig2, fig3, fig4, fig5, fig5_runs, fig8, fig8_marks, the
    runs at ``base`` but for their f_c and m_c; where Fig 8's run does not walk at
    ``base``, fig8_failed (its message) instead of fig8 and fig8_marks."""
    tables = {"fig2": r_grid()}
    for name, f_c in F_C_SERIES.items():
        tables[name] = series(f_c, base=base)[0]
    tables["fig5"], tables["fig5_runs"] = fig5_runs(base=base)
    try:
        tables["fig8"], tables["fig8_marks"] = fig8_step(base=base)
    except RuntimeError as e:
        tables["fig8_failed"] = {"message": np.array([str(e)])}
    return tables


def _source():
    """A hash of this module's code: what is computed and how (grids, runs, sampling)."""
    return code_digest((__name__,))[:16]


def _current(code_version, kind, settings, params, base):
    """True when a saved result of these is what load_or_compute would compute at ``base``
    (this code version and this module's)."""
    return (code_version, kind, settings.get("source"), params) == (
        STORE_VERSION, "model_series", _source(), base)


def saved_digest(out, base=TABLE_1):
    """The digest written with ``out``/FILE (results.meta) when load_or_compute would give
    its tables back, else None: what the model figures are drawn from, read without
    reading the tables. None also for a file too damaged to say."""
    m = results.meta(Path(out) / FILE)
    try:
        current = m is not None and _current(m["code_version"], m["kind"],
                                             json.loads(m["settings"]),
                                             Params(**json.loads(m["params"])), base)
    except (KeyError, TypeError, ValueError):
        return None
    return m["digest"] if current and "digest" in m else None


def load_or_compute(out, base=TABLE_1):
    """The saved tables of ``out``/FILE when this code version and this module made them
    at ``base``, else computed and saved there; returns (tables, whether they were
    computed now)."""
    path = Path(out) / FILE
    try:
        saved = results.load(path)
        if _current(saved.code_version, saved.kind, saved.settings, saved.params, base):
            return saved.tables, False
    except StoreError:
        pass
    tables = compute(base)
    results.save(path, "model_series", base, tables, source=_source())
    return tables, True
