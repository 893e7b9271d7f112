"""The walker's parameters: one immutable, validated object, Table 1 as defaults."""
import math
from dataclasses import dataclass, fields

import numpy as np

from ._kernel import ffi, lib

#: The machine's limits: positive, infinite (no limit) by default.
LIMITS = ("L_rail", "u_max")


@dataclass(frozen=True)
class Params:
    """Physical and control parameters (Table 1; Sections 2.1 and 2.3).

    m1 = m2 is the mass of each wheel, m3 the body frame, m_c the wobbling mass
    [kg]; L the leg length and L3 half the frame length [m]; phi the slope
    [rad]; A_m [m] and f_c [Hz] the amplitude and frequency of L_d (Eq 26);
    K_P, K_D the PD gains (Eq 25); legs the number of legs of each wheel,
    which gives 2 alpha = 2 pi / legs.

    Beyond the paper, two limits of the machine, off (infinite) by default:
    L_rail [m] the length of the wobbling mass's rail, centred on the frame, so
    that a run ends with status "rail_limit" when |L_c| reaches L_rail / 2;
    u_max [N] the largest force the actuator delivers, so that a run ends with
    status "force_limit" when the control of Eqs (24)-(25) asks for |u| = u_max.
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

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name == "legs":
                if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 3:
                    raise ValueError(f"legs = {value!r}: must be an integer >= 3, so that "
                                     "alpha = pi / legs lies in (0, pi/2)")
                continue
            if isinstance(value, bool) or not isinstance(value, (int, float, np.floating,
                                                                  np.integer)):
                raise ValueError(f"{f.name} = {value!r}: must be a real number")
            if f.name in LIMITS:
                if not value > 0:
                    raise ValueError(f"{f.name} = {value!r}: must be > 0 (inf: no limit)")
                continue
            if not math.isfinite(value):
                raise ValueError(f"{f.name} = {value!r}: must be finite")
        for name in ("m1", "m3", "m_c", "L", "L3", "g"):
            if getattr(self, name) <= 0:
                raise ValueError(f"{name} = {getattr(self, name)!r}: must be > 0")
        for name in ("A_m", "K_D", "K_P", "f_c"):
            if getattr(self, name) < 0:
                raise ValueError(f"{name} = {getattr(self, name)!r}: must be >= 0")
        if not abs(self.phi) < self.alpha:
            raise ValueError(f"phi = {self.phi!r}: must satisfy |phi| < alpha = {self.alpha!r} "
                             "(otherwise the landing leg cannot reach the slope first)")

    @property
    def m_w(self):
        """Mass of the CRW without the wobbling mass, 2 m1 + m3 (Section 2.1)."""
        return 2 * self.m1 + self.m3

    @property
    def alpha(self):
        """Half the angle between adjacent legs, pi / legs."""
        return math.pi / self.legs

    @property
    def beta(self):
        """m_c / m_w (Eq 22)."""
        return self.m_c / self.m_w

    def kernel_array(self):
        """The parameter array p[] in the layout of generated/crw_model.h, by the
        kernel's own names of its entries (crw_param_names)."""
        return ffi.new("double[]", [getattr(self, ffi.string(lib.crw_param_names[i]).decode())
                                    for i in range(lib.CRW_NP)])

    def initial_state(self):
        """Eq (27): the impact posture, theta1_d = 4.0, L_c_d = L_d-dot(0)."""
        return np.array([self.phi - self.alpha, 0.0, 4.0, 2 * math.pi * self.f_c * self.A_m])


#: The experimental machine of Section 5 (Table 2), mapped onto the model: each
#: wheel m1 = 0.8 kg; the wobbling mass is the whole moving weight, m_c = 1.508
#: kg; the frame carries the rest of the drive unit rigidly, m3 = 1.3 + (3.070 -
#: 1.508) = 2.862 kg; L = 150 mm; A_m = 35 mm; the treadmill slope 3.9 deg.
#: Table 2 gives no frame length, so L3 (which only enters lambda2) and the
#: gains stay at Table 1's values; eight legs as in the model.
PROTOTYPE = Params(m1=0.8, m3=1.3 + (3.070 - 1.508), m_c=1.508, L=0.15, A_m=0.035,
                   phi=math.radians(3.9))
