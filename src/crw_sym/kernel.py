"""The one face of the compiled kernel (crw_sym._kernel, built by build_ext.py).

Every other module reaches the C through the thin wrappers here, in numpy arrays and
plain Python values; nothing else imports ``_kernel`` or speaks cffi. The layouts are
read from the kernel itself: the parameter indices from the CRW_P_* constants of
generated/crw_model.h, the step record from the fields of crw_step_t, the status and
control names from the enums of hybrid.h.
"""
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ._kernel import ffi, lib

#: Hash of generated/ and the kernel's C sources, fixed when the kernel was built.
CODE_VERSION: str = ffi.string(lib.crw_code_version()).decode()

#: Index in p[] of each parameter of crw_model.h, by the name of its CRW_P_<NAME>
#: constant in lower case (m_w, m_c, l, l3, g, phi, alpha, a_m, f_c, k_p, k_d).
PARAMETER_INDEX: dict[str, int] = dict(sorted(
    ((name.removeprefix("CRW_P_").lower(), getattr(lib, name)) for name in dir(lib)
     if name.startswith("CRW_P_")), key=lambda item: item[1]))

#: Status names that differ from the enum constant's (hybrid.h, enum crw_status).
_STATUS_RENAMED = {"t_end": "walking", "nonfinite": "non_finite", "underflow": "step_underflow",
                   "step_time": "step_too_long"}


def _status_name(constant: str) -> str:
    short = constant.removeprefix("CRW_").lower()
    return _STATUS_RENAMED.get(short, short)


#: The run statuses of hybrid.h by code: the enum constant's name without CRW_, in
#: lower case, unless renamed in _STATUS_RENAMED.
STATUS: dict[int, str] = {code: _status_name(name)
                          for code, name in ffi.typeof("enum crw_status").elements.items()}

#: The controls of hybrid.h (enum crw_control), by name: "none", "tracking",
#: "tracking_exact".
CONTROL: dict[str, int] = {name.removeprefix("CRW_CONTROL_").lower(): code
                           for code, name in ffi.typeof("enum crw_control").elements.items()}

#: Columns of the dense samples (hybrid.h, CRW_NSAMPLE).
SAMPLE_COLUMNS = ("t", "theta1", "L_c", "theta1_d", "L_c_d", "u", "lambda2", "e")


def _numpy_type(ctype: Any) -> Any:
    """The numpy type of a cffi primitive or array type, of the same size."""
    if ctype.kind == "array":
        return (_numpy_type(ctype.item), ctype.length)
    return np.dtype(f"{'f' if ctype.cname in ('double', 'float') else 'i'}{ffi.sizeof(ctype)}")


_STEP_FIELDS = ffi.typeof("crw_step_t").fields
#: numpy view of crw_step_t: its fields, types and offsets as the C struct has them.
STEP_DTYPE = np.dtype({"names": [name for name, _ in _STEP_FIELDS],
                       "formats": [_numpy_type(field.type) for _, field in _STEP_FIELDS],
                       "offsets": [field.offset for _, field in _STEP_FIELDS],
                       "itemsize": ffi.sizeof("crw_step_t")})


def parameter_array(value: Callable[[str], float]) -> Any:
    """The parameter array p[] of crw_model.h.

    Parameters
    ----------
    value : callable
        ``value(name)`` for each name of PARAMETER_INDEX, in SI units.

    Returns
    -------
    cffi ``double[]``
        p[], each parameter at its index.
    """
    p = ffi.new("double[]", lib.CRW_NP)
    for name, index in PARAMETER_INDEX.items():
        p[index] = value(name)
    return p


def _doubles(values: Any) -> Any:
    return ffi.new("double[]", [float(v) for v in values])


@dataclass(frozen=True)
class KernelRun:
    """What crw_run returns: the status name (STATUS), the time and state where the run
    ended, the recorded steps (STEP_DTYPE), the steps completed, recorded or not, the
    count of right-hand side evaluations (series expansions on the fast path), and the
    dense samples (None if none were asked for). simulate.Run adds the parameters."""

    status: str
    t_final: float
    x_final: np.ndarray
    steps: np.ndarray
    n_steps: int
    nfev: int
    samples: np.ndarray | None


def run(p: Any, control: str, x0: np.ndarray, t0: float, t_end: float, t_record: float,
        rtol: float, atol: float, max_steps: int, t_samples: np.ndarray | None) -> KernelRun:
    """crw_run (hybrid.h): one run from (t0, x0) to t_end or a failure.

    Parameters
    ----------
    p : cffi ``double[]``
        parameter_array().
    control : str
        A name of CONTROL.
    x0 : array of 4 floats
        (theta1 [rad], L_c [m], theta1_d [rad/s], L_c_d [m/s]) at ``t0``.
    t0, t_end, t_record : float
        Start, end, and the time from which steps are recorded [s].
    rtol, atol : float
        Tolerances of the integrator.
    max_steps : int
        Room for records: the run stops ("step_limit") once this many are recorded.
    t_samples : contiguous float64 array, or None
        Increasing times of dense output [s].

    Returns
    -------
    KernelRun
        With ``samples`` (len(t_samples), len(SAMPLE_COLUMNS)): the state at ``t_samples``,
        NaN past the end of the run.
    """
    ts = np.zeros(0) if t_samples is None else t_samples
    samples = np.full((ts.size, lib.CRW_NSAMPLE), np.nan)
    steps = ffi.new("crw_step_t[]", max_steps)
    out = ffi.new("crw_run_t *")
    lib.crw_run(p, CONTROL[control], _doubles(x0), t0, t_end, t_record, rtol, atol, max_steps,
                steps, ffi.from_buffer("double[]", ts), ts.size,
                ffi.from_buffer("double[]", samples), out)
    records = np.frombuffer(ffi.buffer(steps, out.n_recorded * STEP_DTYPE.itemsize),
                            dtype=STEP_DTYPE).copy()
    return KernelRun(STATUS[out.status], out.t_final, np.array(list(out.x_final)), records,
                     out.n_steps, out.nfev, None if t_samples is None else samples)


@dataclass(frozen=True)
class KernelMap:
    """What crw_return_map returns: the status name (STATUS; "walking" when all n steps
    were made), the impacts reached, z after the last of them and dz/dz0 (4 x 4, the
    identity when the Jacobian was not asked for)."""

    status: str
    n_done: int
    z: np.ndarray
    jacobian: np.ndarray


def return_map(p: Any, z: np.ndarray, n: int, rtol: float, atol: float, t_max_step: float,
               jacobian: bool) -> KernelMap:
    """crw_return_map (orbit.h): from z = (L_c [m], theta1_d [rad/s], L_c_d [m/s], t [s])
    just after an impact to z just after the n-th next, on the general path, each step at
    most ``t_max_step`` seconds, with dz/dz0 when ``jacobian``."""
    out = ffi.new("crw_map_t *")
    lib.crw_return_map(p, _doubles(z), n, rtol, atol, t_max_step, int(jacobian), out)
    return KernelMap(STATUS[out.status], out.n_done, np.array(list(out.z)),
                     np.array(list(out.jac)).reshape(4, 4))


def _pointwise(function: Any, p: Any, x: np.ndarray, size: int) -> np.ndarray:
    """function(x, p, out) of crw_model.h, with ``size`` outputs."""
    out = ffi.new("double[]", size)
    function(_doubles(x), p, out)
    return np.array(list(out))


def impact(p: Any, x: np.ndarray) -> np.ndarray:
    """crw_impact: Eqs (16), (20), (21), the state just after an impact from the state x
    just before it (x[0] the pre-impact angle phi + alpha [rad])."""
    return _pointwise(lib.crw_impact, p, x, 4)


def energy(p: Any, x: np.ndarray) -> float:
    """crw_energy: the mechanical energy of state x [J], the stance tip at height zero."""
    return float(_pointwise(lib.crw_energy, p, x, 1)[0])


def desired(p: Any, t: float) -> np.ndarray:
    """crw_desired: Eq (26), L_d(t) [m] and its first two derivatives [m/s, m/s^2]."""
    out = ffi.new("double[3]")
    lib.crw_desired(t, p, out)
    return np.array(list(out))


def lambda2(p: Any, x: np.ndarray, t: float, control: bool) -> float:
    """crw_lambda2: the rear tip's vertical ground reaction lambda2 [N] (Section 2.1) at
    state x and time t [s], with u of Eqs (24)-(26) (crw_control) or, without the
    controller, u = 0."""
    xs, u, out = _doubles(x), ffi.new("double *"), ffi.new("double *")
    if control:
        lib.crw_control(xs, ffi.new("double[3]", list(desired(p, t))), p, u)
    lib.crw_lambda2(xs, u[0], p, out)
    return float(out[0])
