"""A hostile user's inputs (issue 10): each is refused with one line that names the
parameter, its value and the allowed range, or runs correctly; none hangs, exhausts
memory, destroys a file or ends in a traceback."""

import numpy as np
import pytest

from crw_sym import Params, simulate
from crw_sym.cli import main


def cli(argv, capsys):
    """Run `crw argv` in-process; its exit status and its stderr lines."""
    try:
        status = main(argv) or 0
    except SystemExit as e:
        status = e.code if isinstance(e.code, int) else 1
    err = capsys.readouterr().err
    return status, [line for line in err.splitlines() if line.strip()]


def refused(argv, capsys, *words, status=1):
    code, lines = cli(argv, capsys)
    assert code == status, (argv, code, lines)
    assert not any("Traceback" in line for line in lines), lines
    assert lines and all(w in lines[-1] for w in words), (argv, lines)
    return lines[-1]


# --- the API --------------------------------------------------------------------------

@pytest.mark.parametrize("kwargs, name", [
    ({"rtol": 1e-300}, "rtol"), ({"atol": 1e-300}, "atol"),
    ({"rtol": 1e-20, "atol": 1e-20, "exact_tracking": False}, "rtol"),
    ({"max_steps": 10**12}, "max_steps"),
    ({"t_samples": np.broadcast_to(0.5, (10**9,))}, "t_samples"),   # no memory of its own
    ({"t_samples": [0.1, float("nan"), 0.3]}, "t_samples"),
    ({"t_samples": [0.3, 0.1]}, "t_samples"),
    ({"x0": [3.0, 0.0, 4.0, 0.0]}, "theta1"),
    ({"x0": [Params().phi, 0.0, -40.0, 0.0]}, "lambda2"),
    ({"control": "yes"}, "control"),
])
def test_simulate_refuses_what_cannot_be_honoured(kwargs, name):
    with pytest.raises((ValueError, TypeError), match=name):
        simulate(Params(f_c=3.0), 1.0, **kwargs)


@pytest.mark.parametrize("t_end", [float("inf"), float("nan"), True, "1"])
def test_t_end_must_be_a_finite_number(t_end):
    with pytest.raises((ValueError, TypeError), match="t_end"):
        simulate(Params(f_c=3.0), t_end)


@pytest.mark.parametrize("name, value", [
    ("A_m", 1e6), ("f_c", 1e6), ("legs", 10**30), ("m_c", True), ("K_P", 1e12), ("L", 50.0),
])
def test_every_parameter_has_a_physical_range(name, value):
    with pytest.raises((ValueError, TypeError), match=f"^{name} = .*: must ") as e:
        Params(**{name: value})
    assert any(w in str(e.value) for w in ("real number", "must lie in", "integer in"))


def test_numpy_scalars_are_numbers():
    assert Params(m_c=np.float64(0.5), legs=np.int64(8)).m_c == 0.5
