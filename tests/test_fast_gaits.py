"""The return map and its Jacobian on the fast path (the variational equations of the zero
dynamics by Taylor series, the tracking error in closed form) against the general path,
the oracle (Eq 10 whole with its 4x4 variational system), and against finite differences."""
import random

import numpy as np
import pytest
import sympy as sp

from crw_sym import Params
from crw_sym.core.kernel import ffi, lib
from crw_sym.gait.continuation import continue_gait
from crw_sym.gait.orbits import find_gait, return_map
from derive import symbols as S
from derive import variational
from derive.record import load

ROW = lib.CRW_TAYLOR_MAX + 1
#: The gaits of the comparison: Table 1's 1:1 at f_c = 3 Hz, the 1:2 of m_c = 0.1 kg at
#: 3.5 Hz, and the 1:1 of m_c = 0.1 kg at 1.6 Hz, inside its isola.
GAITS = [(Params(f_c=3.0), 1, 1), (Params(f_c=3.5, m_c=0.1), 1, 2),
         (Params(f_c=1.6, m_c=0.1), 1, 1)]
OFF = [np.zeros(4), np.array([1e-3, 0.05, -0.02, 0.01]), np.array([-2e-3, -0.02, 0.03, -0.02])]


@pytest.fixture(scope="module", params=range(len(GAITS)), ids=["1:1 f_c=3", "1:2 f_c=3.5",
                                                               "1:1 m_c=0.1 f_c=1.6"])
def gait(request):
    p, n, m = GAITS[request.param]
    return find_gait(p, n, m, exact_tracking=False)


@pytest.fixture(scope="module")
def fold():
    """The upper fold of the 1:1 isola of m_c = 0.1 kg (near f_c = 1.7987 Hz)."""
    branch = continue_gait(find_gait(Params(f_c=1.6, m_c=0.1)), "f_c", stop=2.2,
                           max_points=150)
    q = max((q for q in branch.bifurcations() if q.kind == "fold"), key=lambda q: q.value)
    return Params(f_c=q.value, m_c=0.1), q.z


def agree(fast, general):
    """To 1e-9 relative to the size of the entries (and absolute below one)."""
    np.testing.assert_allclose(fast, general, rtol=0, atol=1e-9 * max(1.0, np.abs(general).max()))


def series(V, DV, y0, yd0, p, order):
    """(Y, W) from the generated variational recurrence, and Y from the plain one."""
    Y, W, Y_plain = ffi.new("double[]", ROW), ffi.new("double[]", 4 * ROW), ffi.new("double[]", ROW)
    Y[0], Y[1], Y_plain[0], Y_plain[1] = y0, yd0, y0, yd0
    W[0], W[2 * ROW + 1] = 1.0, 1.0            # Phi = I: dtheta1/dtheta1, dtheta1_d/dtheta1_d
    dv = ffi.new("double[]", [x for row in DV for x in row])
    C = ffi.new("double[]", lib.CRW_ZERO_DYNAMICS_VARIATIONAL_TAYLOR_NC)
    C_plain = ffi.new("double[]", lib.CRW_ZERO_DYNAMICS_TAYLOR_NC)
    lib.crw_zero_dynamics_variational_taylor_constants(p, C)
    lib.crw_zero_dynamics_taylor_constants(p, C_plain)
    lib.crw_zero_dynamics_variational_taylor(ffi.new("double[]", V), dv, order, C, Y, W)
    lib.crw_zero_dynamics_taylor(ffi.new("double[]", V), order, C_plain, Y_plain)
    return list(Y)[:order + 1], np.array(list(W)).reshape(4, ROW)[:, :order + 1], \
        list(Y_plain)[:order + 1]


def test_the_sensitivity_equations_are_the_derivative_of_the_zero_dynamics():
    """w_j'' = dF/deps at theta1 + eps w_j, v + eps dv_j (a directional derivative, the
    second route), with dv_j = 0 for theta1(t0) and theta1_d(t0)."""
    record = load()
    F = record["theta1_dd_zero_dynamics"][1]
    eps = sp.Symbol("eps")
    assert variational.free_of_v() == ("theta1", "theta1_d")
    for j, name in enumerate(variational.COLUMNS):
        dv = 0 if name in ("theta1", "theta1_d") else variational.DV[j]
        moved = F.subs({S.theta1: S.theta1 + eps * variational.W[j], S.v: S.v + eps * dv})
        rate = sp.diff(moved, eps).subs(eps, 0)
        assert sp.simplify(rate - record["theta1_dd_variational"][1][j]) == 0, name


def test_the_variational_series_is_the_derivative_of_the_zero_dynamics_series():
    """The coefficients of w_j are d/dx0[j] of theta1's own coefficients (central
    differences of crw_zero_dynamics_taylor in theta1, theta1_d and along dv/dx0[j]);
    theta1's coefficients are those of the plain recurrence, bit for bit."""
    rng = random.Random(5)
    order = 24
    p = Params(m_c=0.7, f_c=2.0, phi=0.09).kernel_array()
    y0, yd0 = 0.21, 2.7
    V = [rng.uniform(-20, 20) / (k + 1) for k in range(ROW)]
    DV = [[rng.uniform(-5, 5) / (k + 1) if j in (1, 3) else 0.0 for k in range(ROW)]
          for j in range(4)]
    Y, W, Y_plain = series(V, DV, y0, yd0, p, order)
    assert Y == Y_plain
    h = 1e-6
    def at(j, s):
        Vs = [a + s * b for a, b in zip(V, DV[j])]
        return np.array(series(Vs, DV, y0 + s * (j == 0), yd0 + s * (j == 2), p, order)[0])

    for j in range(4):
        numeric = (at(j, h) - at(j, -h)) / (2 * h)
        np.testing.assert_allclose(W[j], numeric, rtol=1e-6, atol=1e-8 * np.abs(numeric).max())


@pytest.mark.parametrize("k", range(len(OFF)))
def test_the_fast_return_map_and_its_jacobian_agree_with_the_general_path(gait, k):
    z = gait.z + OFF[k]
    zf, Jf = return_map(gait.params, z, gait.n)
    zg, Jg = return_map(gait.params, z, gait.n, exact_tracking=False)
    agree(zf, zg)
    agree(Jf, Jg)
    agree(return_map(gait.params, z, gait.n, jacobian=False), zg)


def test_near_a_fold_the_paths_agree_and_a_multiplier_is_one(fold):
    params, z = fold
    zf, Jf = return_map(params, z)
    zg, Jg = return_map(params, z, exact_tracking=False)
    agree(zf, zg)
    agree(Jf, Jg)
    assert np.min(np.abs(np.linalg.eigvals(Jf) - 1.0)) < 1e-4


def test_the_fast_jacobian_is_the_central_difference_of_the_fast_map(gait):
    z = gait.z + OFF[1]
    steps = np.array([1e-7, 1e-6, 1e-6, 1e-7])
    cols = []
    for j, h in enumerate(steps):
        dz = np.zeros(4)
        dz[j] = h
        cols.append((return_map(gait.params, z + dz, gait.n, jacobian=False)
                     - return_map(gait.params, z - dz, gait.n, jacobian=False)) / (2 * h))
    _, J = return_map(gait.params, z, gait.n)
    np.testing.assert_allclose(J, np.array(cols).T, rtol=0, atol=1e-6 * np.abs(J).max())


def test_newton_on_the_fast_path_finds_the_same_gait_and_multipliers(gait):
    fast = find_gait(gait.params, gait.n, gait.m, seed=gait.z + OFF[1])
    assert fast.iterations >= 2 and fast.residual < 1e-11
    agree(fast.z, gait.z)
    agree(np.sort_complex(fast.multipliers), np.sort_complex(gait.multipliers))
    assert fast.stable == gait.stable


def test_the_path_is_chosen_by_a_bool_only():
    with pytest.raises(TypeError, match=r"exact_tracking = 1: must be True or False"):
        return_map(Params(f_c=3.0), [0.0, 3.4, 0.0, 0.0], exact_tracking=1)
