"""W on heyoka fed the record's expressions (the second heyoka row of `make bench`):
the closed-loop field of Eq (10) whole, as tests/support/reference.py integrates it.

The record (generated/expressions.json) through ``heyoka.from_sympy``: the field
d/dt [theta1, L_c, theta1_d, L_c_d] with Eq (26) in absolute time, the
``PARAM_NAMES`` as ``heyoka.par[i]``, Table 1 and Eq (27). The impact callback
applies ``impact_map`` (Eqs 16, 20, 21) with a compiled function (``heyoka.cfunc``)
and stops the run if lambda2 < 0 right after the jump. This is the formulation a user
who takes the record as it stands would write; heyoka_lean.py is the strongest one.
"""
import sys
from functools import lru_cache
from pathlib import Path

import numpy as np
from heyoka_hybrid import Formulation, hy

ROOT = Path(__file__).resolve().parent.parent
sys.path[:0] = [p for p in (str(ROOT), str(ROOT / "tests" / "support")) if p not in sys.path]
from reference import PARAM_NAMES, STATE, TABLE1, initial_state  # noqa: E402

from derive import symbols as S  # noqa: E402
from derive.record import load  # noqa: E402

_PAR = {name: hy.par[i] for i, name in enumerate(PARAM_NAMES)}


@lru_cache(maxsize=1)
def formulation():
    """The record as a heyoka ``Formulation``."""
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
    # The impact map, lambda2 just after it and lambda2 before it.
    post = [*jump, hy.subs(lam2, dict(zip(xs, jump))), lam2]

    def reset(fp):
        post_c = hy.cfunc(post, vars=list(xs), fp_type=fp)

        def outputs(x, pars, t):
            col = np.ascontiguousarray
            return post_c(col(x), pars=col(pars), time=t)

        def jump_in_place(x, pars, t):
            out = outputs(x, pars, t)
            x[:] = out[:4]
            return bool(out[4] < 0)

        return jump_in_place, lambda x, pars, t: bool(outputs(x, pars, t)[5] < 0)

    def pars(f_c, fp=float):
        p = dict(TABLE1, f_c=f_c)
        return [fp(p[n]) for n in PARAM_NAMES]

    return Formulation(name="heyoka, the record's Eq (10) whole", ode=list(zip(xs, field)),
                       lambda2=lam2, impact_up=xs[0] - (_PAR["phi"] + _PAR["alpha"]),
                       fall_down=xs[0] - (_PAR["phi"] - _PAR["alpha"]), pars=pars,
                       x0=lambda f_c: initial_state(dict(TABLE1, f_c=f_c)), reset=reset)
