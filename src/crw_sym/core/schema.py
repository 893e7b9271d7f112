"""The layouts every layer shares: the record of one procedure run (RUN_FIELDS, the
store's schema) and the names of a gait's state z (Z_NAMES). Written once, here, so that
the stores, the saved results and the JSON read them without reaching up to the code that
fills them (gait.recorded, gait.continuation)."""

#: The record of one run, in the store's column order, with each field's type. The first
#: two are its point (m_c [kg] and the varied parameter's value); ``params`` is the run's
#: Params as JSON; ``t_final`` [s] the end (the failure time of a failed run); ``n``, ``m``
#: the entrainment ratio; ``steps_total`` the impacts of the whole run; ``nfev`` the
#: kernel's right-hand-side evaluations; ``rotation`` the mean steps per forcing period,
#: n/m when entrained, else over the recorded steps (descriptors.rotation_number);
#: ``walking_speed`` the run's speed, distance over time (descriptors.walking_speed) [m/s];
#: ``lyapunov``, ``lyapunov_error`` the largest Lyapunov exponent of the return map and
#: its error [per step], and ``gait`` its verdict (lyapunov.Exponent.kind), for unlocked
#: runs only; ``sensitive``, ``confirmed_outcome``, ``confirmed_rtol``: the confirmation
#: of the outcome at tighter tolerances (sweep.confirm); over the recorded steps
#: (efficiency.steps_efficiency; walking_speed is their mean speed): ``cost_of_transport``
#: and ``specific_resistance`` [-], ``u_peak`` the largest |u| [N], ``L_c_min``, ``L_c_max``
#: the rail travel [m].
RUN_FIELDS = {"m_c": float, "value": float, "params": str, "status": str, "t_final": float,
              "entrainment": str, "n": int, "m": int, "steps_total": int, "nfev": int,
              "rotation": float, "walking_speed": float, "lyapunov": float,
              "lyapunov_error": float, "gait": str, "sensitive": int, "confirmed_outcome": str,
              "confirmed_rtol": float, "cost_of_transport": float,
              "specific_resistance": float, "u_peak": float, "L_c_min": float, "L_c_max": float}

#: The efficiency's fields (efficiency.Efficiency's names), over the recorded steps.
EFFICIENCY_FIELDS = ("cost_of_transport", "specific_resistance", "u_peak", "L_c_min", "L_c_max")

#: The fields that may be missing (None; NaN in the computation): no forcing, no
#: recorded step, no exponent; and in a store made before the efficiency was recorded.
OPTIONAL_FIELDS = ("rotation", "walking_speed", "lyapunov", "lyapunov_error",
                   *EFFICIENCY_FIELDS)

#: The fields that sweep.confirm fills in.
CONFIRMATION_FIELDS = ("sensitive", "confirmed_outcome", "confirmed_rtol")

#: The fields that key a run in a store: its point.
POINT_FIELDS = ("m_c", "value")

#: The coordinates of z, the state just after an impact.
Z_NAMES = ("L_c", "theta1_d", "L_c_d", "t")
