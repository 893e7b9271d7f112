"""The walker's parameters: one immutable, validated object, Table 1 as defaults."""
import functools
import math
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from ..util import checks
from . import kernel


@dataclass(frozen=True)
class Params:
    """Physical and control parameters (Table 1; Sections 2.1 and 2.3), Table 1 as defaults.

    Parameters
    ----------
    m1 : float
        Mass of each wheel, m1 = m2 [kg].
    m3 : float
        Mass of the body frame [kg].
    m_c : float
        The wobbling mass [kg].
    L : float
        Leg length [m].
    L3 : float
        Half the frame length [m] (it enters only lambda2).
    phi : float
        Slope [rad], with |phi| < alpha.
    A_m : float
        Amplitude of L_d, Eq (26) [m].
    K_D : float
        Derivative gain of Eq (25) [1/s].
    K_P : float
        Proportional gain of Eq (25) [1/s^2].
    g : float
        Gravitational acceleration [m/s^2].
    legs : int
        Legs of each wheel, >= 3; 2 alpha = 2 pi / legs.
    f_c : float
        Frequency of L_d, Eq (26) [Hz]; 0 leaves the mass at rest.
    L_rail : float
        Beyond the paper: the length of the wobbling mass's rail, centred on the frame
        [m]; a run ends with status "rail_limit" when |L_c| reaches L_rail / 2. Default
        inf: no end stops.
    u_max : float
        Beyond the paper: the largest force the actuator delivers [N]; a run ends with
        status "force_limit" when the control of Eqs (24)-(25) asks for |u| = u_max.
        Default inf: no limit.
    drive : str
        Beyond the paper: what drives the wobbling mass, one of DRIVES: "tracking" (Eqs
        24-26, the default), "spring" (a spring and damper in the rail, u = -k (L_c - L_0)
        - c L_c_d: the passive wobbling mass) or "phase_reset" (Eqs 24-25 tracking L_d =
        A_m sin(2 pi f_c (t - t_impact) + phase_0), restarted at every impact and at the
        start) or "fourier" (Eqs 24-25 tracking a general periodic L_d in the time since
        the last impact tau, L_0 + sum_k a_k cos(2 pi k f_c tau) + b_k sin(2 pi k f_c tau),
        k = 1..3, restarted as the phase reset is). The spring, the phase reset and the
        Fourier drive run on the general path; their gaits are autonomous (free period).
    k : float
        The spring's stiffness [N/m] (drive "spring"); default 0.
    c : float
        The damper's coefficient [N s/m] (drive "spring"); default 0.
    L_0 : float
        The spring's rest position along the rail [m] (drive "spring"), or the mean of
        L_d [m] (drive "fourier"); default 0.
    phase_0 : float
        The phase of L_d just after every impact [rad] (drive "phase_reset"); default 0.
    a1, a2, a3 : float
        The cosine coefficients of L_d's harmonics k = 1, 2, 3 [m] (drive "fourier"), at
        the frequencies k f_c; default 0.
    b1, b2, b3 : float
        The sine coefficients of the same harmonics [m] (drive "fourier"); default 0.

    Raises
    ------
    TypeError
        Naming the parameter that is not a real number (an integer for ``legs``, a str
        for ``drive``; a bool is neither).
    ValueError
        Naming the parameter, its value and its range (RANGES, LEGS) when it lies
        outside, a ``drive`` not in DRIVES, or a slope |phi| >= alpha.
    """

    m1: float = 1.0
    m3: float = 1.0
    m_c: float = 1.0
    L: float = 0.15
    L3: float = 0.20
    phi: float = 0.07
    A_m: float = 0.03
    K_D: float = 100.0
    K_P: float = 2500.0
    g: float = 9.81
    legs: int = 8
    f_c: float = 0.0
    L_rail: float = math.inf
    u_max: float = math.inf
    drive: str = "tracking"
    k: float = 0.0
    c: float = 0.0
    L_0: float = 0.0
    phase_0: float = 0.0
    a1: float = 0.0
    a2: float = 0.0
    a3: float = 0.0
    b1: float = 0.0
    b2: float = 0.0
    b3: float = 0.0

    def __post_init__(self) -> None:
        for f in fields(self):
            object.__setattr__(self, f.name, _checked(f.name, getattr(self, f.name)))
        self._check_slope()

    def _check_slope(self) -> None:
        if not abs(self.phi) < self.alpha:
            raise ValueError(f"phi = {self.phi!r}: must satisfy |phi| < alpha = {self.alpha!r} "
                             "(otherwise the landing leg cannot reach the slope first)")

    def with_value(self, name: str, value: Any) -> "Params":
        """These parameters with the one named ``name`` set to ``value``, checked as the
        constructor checks it (``dataclasses.replace`` with one field, without checking
        again the fields already checked: what a continuation asks at every point).

        Raises
        ------
        TypeError, ValueError
            As the constructor, for ``value``; ValueError also for a ``name`` that is no
            field."""
        if name not in FIELD_NAMES:
            raise ValueError(f"name = {name!r}: must be one of {FIELD_NAMES}")
        new = object.__new__(Params)
        new.__dict__.update(self.__dict__)
        object.__setattr__(new, name, _checked(name, value))
        new._check_slope()
        return new

    def admits(self, name: str, value: Any) -> bool:
        """Whether ``with_value(name, value)`` would succeed: ``value`` in the field's
        range (RANGES, LEGS, the limits) and, for the slope, |phi| < alpha. What a
        difference quotient asks before it steps past a range's end."""
        try:
            self.with_value(name, value)
        except (TypeError, ValueError):
            return False
        return True

    def record(self) -> dict[str, Any]:
        """The parameters as a JSON-safe dict for stores and files: every field, except
        a machine limit while it is off (inf), so that no non-standard JSON 'Infinity' is
        written, and the drive and its parameters while at their defaults (DRIVE_DEFAULTS),
        so that a record made before they existed reads the same; ``Params(**record)``
        gives the parameters back."""
        return {f.name: getattr(self, f.name) for f in fields(self)
                if not (f.name in LIMITS and getattr(self, f.name) == math.inf)
                and not (f.name in DRIVE_DEFAULTS
                         and getattr(self, f.name) == DRIVE_DEFAULTS[f.name])}

    @property
    def m_w(self) -> float:
        """Mass of the CRW without the wobbling mass, 2 m1 + m3 [kg] (Section 2.1)."""
        return 2 * self.m1 + self.m3

    @property
    def alpha(self) -> float:
        """Half the angle between adjacent legs, pi / legs [rad]."""
        return math.pi / self.legs

    @property
    def beta(self) -> float:
        """m_c / m_w (Eq 22)."""
        return self.m_c / self.m_w

    @property
    def theta1_plus(self) -> float:
        """Eq (21): theta1 just after every impact, theta1- - 2 alpha = phi - alpha [rad]."""
        return self.phi - self.alpha

    def kernel_array(self, **override: float) -> Any:
        """The kernel's parameter array p[] (kernel.parameter_array): each of its
        parameters is the attribute of that name (kernel.PARAMETER_INDEX), or
        ``override[name]`` (e.g. ``alpha=0.3``, a value no number of legs gives). Without
        ``override`` the array is built once per set of values (_kernel_array) and shared:
        the kernel only reads it (``const double *p``), and a Newton solve asks for it at every
        return map."""
        if not override:
            return _kernel_array(self)
        return kernel.parameter_array(lambda name: override.get(name, getattr(self, name)))

    def desired(self, t: float) -> np.ndarray:
        """Eq (26) at time ``t`` [s]: L_d [m], L_d-dot [m/s], L_d-ddot [m/s^2]."""
        return kernel.desired(self.kernel_array(), t)

    def on_desired(self, theta1_d: float, t: float) -> np.ndarray:
        """z = (L_c, theta1_d, L_c_d, t) of an impact at time ``t`` [s] with the wobbling
        mass on its desired trajectory, (L_c, L_c_d) = (L_d, L_d-dot) of Eq (26), and the
        angular velocity ``theta1_d`` [rad/s] after it."""
        L_d, L_d_d, _ = self.desired(t)
        return np.array([L_d, theta1_d, L_d_d, t])

    def state_after_impact(self, z: np.ndarray) -> tuple[np.ndarray, float]:
        """Eq (21): the state x = (theta1, L_c, theta1_d, L_c_d) just after an impact and
        its time t [s], from z = (L_c, theta1_d, L_c_d, t), the return map's coordinates
        (theta1 = theta1_plus always)."""
        return np.array([self.theta1_plus, z[0], z[1], z[2]], dtype=float), float(z[3])

    def initial_state(self) -> np.ndarray:
        """Eq (27): the impact posture at t = 0 with theta1_d = 4.0 rad/s and the
        wobbling mass on L_d (L_c = 0, L_c_d = L_d-dot(0))."""
        return self.state_after_impact(self.on_desired(4.0, 0.0))[0]


#: The Fourier drive's coefficients (Params.a1 ... b3): cosine, then sine, k = 1..3.
FOURIER = ("a1", "a2", "a3", "b1", "b2", "b3")
#: The physical range of every real parameter: (low, high, unit, low end excluded).
#: Wide enough for any walker of this kind (a toy or a human-sized machine), narrow
#: enough that the integrators' time and length scales stay meaningful; the
#: upper ends of f_c, K_P and K_D keep 1/f_c and the tracking transient 2/K_D
#: above a millisecond.
RANGES = {
    "m1": (0.0, 1000.0, "kg", True), "m3": (0.0, 1000.0, "kg", True),
    "m_c": (0.0, 1000.0, "kg", True),
    "L": (0.0, 10.0, "m", True), "L3": (0.0, 10.0, "m", True),
    "phi": (-math.pi / 2, math.pi / 2, "rad", True),
    "A_m": (0.0, 1.0, "m", False),
    "K_D": (0.0, 2000.0, "1/s", False), "K_P": (0.0, 1e6, "1/s^2", False),
    "g": (0.0, 100.0, "m/s^2", True),
    "f_c": (0.0, 100.0, "Hz", False),
    "k": (0.0, 1e6, "N/m", False), "c": (0.0, 1e4, "N s/m", False),
    "L_0": (-1.0, 1.0, "m", False), "phase_0": (-2 * math.pi, 2 * math.pi, "rad", False),
    **{name: (-1.0, 1.0, "m", False) for name in FOURIER},
}
#: What can drive the wobbling mass (Params.drive): the kernel's modes with sensitivities
#: (mode.h; "tracking", "spring", "phase_reset", "fourier").
DRIVES: tuple[str, ...] = tuple(kernel.SENSITIVITY_DRIVE)
#: The drive and its parameters at their defaults, which Params.record() leaves out.
DRIVE_DEFAULTS = {"drive": "tracking", "k": 0.0, "c": 0.0, "L_0": 0.0, "phase_0": 0.0,
                  **{name: 0.0 for name in FOURIER}}
#: The machine's limits (beyond the paper): (0, inf], inf meaning no limit, in [m], [N].
LIMITS = {"L_rail": "m", "u_max": "N"}


#: The number of legs of each wheel: 2 alpha = 2 pi / legs in [1 deg, 120 deg].
LEGS = (3, 360)

#: The names of Params' fields, in their order.
FIELD_NAMES = tuple(f.name for f in fields(Params))


def _checked(name: str, value: Any) -> Any:
    """``value`` of the field ``name`` as Params holds it (a float, the number of legs an
    int, the drive a str), or the error naming it, its value and its range."""
    if name == "drive":
        if not isinstance(value, str):
            raise TypeError(f"drive must be a str, got {type(value).__name__}")
        if value not in DRIVES:
            raise ValueError(f"drive = {value!r}: must be one of {DRIVES}")
        return value
    if name == "legs":
        return checks.integer("legs", value, *LEGS)
    if name in LIMITS:
        return checks.real(name, value, 0.0, math.inf, unit=LIMITS[name], low_open=True,
                           finite=False)
    low, high, unit, low_open = RANGES[name]
    return checks.real(name, value, low, high, unit=unit, low_open=low_open)


#: The experimental machine of Section 5 (Table 2), mapped onto the model: each
#: wheel m1 = 0.8 kg; the wobbling mass is the whole moving weight, m_c = 1.508
#: kg; the frame carries the rest of the drive unit rigidly, m3 = 1.3 + (3.070 -
#: 1.508) = 2.862 kg; L = 150 mm; A_m = 35 mm; the treadmill slope 3.9 deg.
#: Table 2 gives no frame length, so L3 (which only enters lambda2) and the
#: gains stay at Table 1's values; eight legs as in the model.
PROTOTYPE = Params(m1=0.8, m3=1.3 + (3.070 - 1.508), m_c=1.508, L=0.15, A_m=0.035,
                   phi=math.radians(3.9))


@functools.lru_cache(maxsize=256)
def _kernel_array(params: Params) -> Any:
    """The kernel's parameter array of ``params`` (Params.kernel_array), one per set of
    values (a frozen Params hashes and compares by its fields)."""
    return kernel.parameter_array(lambda name: getattr(params, name))
