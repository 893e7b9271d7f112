"""Validate the C DOP853 integrator (src/crw_sym/_c/dop853.c) against scipy.

The C code follows scipy.integrate's DOP853 (Hairer, Norsett & Wanner,
Solving ODEs I, Sec. II.10), so given the same first step it takes the same
accepted and rejected steps; the other tests check accuracy against exact
solutions.
"""
import importlib.util
import math
import pathlib
import re
import shutil
import subprocess

import numpy as np
import pytest
from scipy.integrate import DOP853, solve_ivp

cffi = pytest.importorskip("cffi")

C_DIR = pathlib.Path(__file__).resolve().parents[1] / "src" / "crw_sym" / "_c"

#: The integrator's largest state (dop853.h), which sizes its struct's arrays.
NMAX = int(re.search(r"#define DOP853_NMAX (\d+)", (C_DIR / "dop853.h").read_text()).group(1))
CDEF = """
#define DOP853_NMAX @NMAX@
typedef void (*dop853_rhs)(double t, const double *y, double *dydt, void *ctx);
typedef double (*dop853_event)(double t, const double *y, void *ctx);
typedef struct {
    int n; double rtol, atol;
    double t, h;
    double y[@NMAX@], f[@NMAX@];
    double t_old, h_done;
    double rcont[8][@NMAX@];
    long nfev, naccept, nreject;
    ...;
} dop853_t;
void crw_dop853_init(dop853_t *s, int n, dop853_rhs f, void *ctx, double t0,
                 const double *y0, double rtol, double atol, double h0);
int crw_dop853_step(dop853_t *s, dop853_rhs f, void *ctx, double t_max);
void crw_dop853_dense(dop853_t *s, double tt, double *y_out);
void crw_dop853_reset(dop853_t *s, dop853_rhs f, void *ctx, double t, const double *y);
double crw_dop853_root(dop853_t *s, dop853_event g, void *ctx,
                   double ta, double tb, double tol_t);

void rhs_harmonic(double t, const double *y, double *dydt, void *ctx);
void rhs_vdp(double t, const double *y, double *dydt, void *ctx);
void rhs_kepler(double t, const double *y, double *dydt, void *ctx);
void rhs_nan_after_half(double t, const double *y, double *dydt, void *ctx);
void rhs_blowup(double t, const double *y, double *dydt, void *ctx);
double event_y0(double t, const double *y, void *ctx);
""".replace("@NMAX@", str(NMAX))

TEST_RHS = r"""
#include <math.h>
#include "dop853.h"

void rhs_harmonic(double t, const double *y, double *dydt, void *ctx)
{
    (void)t; (void)ctx;
    dydt[0] = y[1];
    dydt[1] = -y[0];
}

void rhs_vdp(double t, const double *y, double *dydt, void *ctx)
{
    (void)t; (void)ctx;
    dydt[0] = y[1];
    dydt[1] = (1.0 - y[0] * y[0]) * y[1] - y[0];   /* mu = 1 */
}

void rhs_kepler(double t, const double *y, double *dydt, void *ctx)
{
    (void)t; (void)ctx;
    double r2 = y[0] * y[0] + y[1] * y[1], r3 = r2 * sqrt(r2);
    dydt[0] = y[2];
    dydt[1] = y[3];
    dydt[2] = -y[0] / r3;
    dydt[3] = -y[1] / r3;
}

/* y' = y, but the RHS breaks down beyond t = 0.5 */
void rhs_nan_after_half(double t, const double *y, double *dydt, void *ctx)
{
    (void)ctx;
    dydt[0] = t > 0.5 ? NAN : y[0];
}

/* y' = y^2, y(0) = 1: y = 1/(1 - t) blows up at t = 1 */
void rhs_blowup(double t, const double *y, double *dydt, void *ctx)
{
    (void)t; (void)ctx;
    dydt[0] = y[0] * y[0];
}

double event_y0(double t, const double *y, void *ctx)
{
    (void)t; (void)ctx;
    return y[0];
}
"""


@pytest.fixture(scope="module")
def dop(tmp_path_factory):
    """Build dop853.c plus the test RHS functions with cffi (API mode)."""
    tmp = tmp_path_factory.mktemp("dop853_build")
    ffi = cffi.FFI()
    ffi.cdef(CDEF)
    ffi.set_source("_dop853_test", TEST_RHS,
                   sources=[str(C_DIR / "dop853.c"), str(C_DIR / "root.c")],
                   include_dirs=[str(C_DIR)],
                   extra_compile_args=["-std=c99", "-O2"], libraries=["m"])
    so_path = ffi.compile(tmpdir=str(tmp))
    spec = importlib.util.spec_from_file_location("_dop853_test", so_path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


class Solver:
    """Thin Python wrapper around one dop853_t."""

    def __init__(self, dop, rhs, t0, y0, rtol, atol, h0=0.0):
        self.ffi, self.lib = dop.ffi, dop.lib
        self.rhs = self.ffi.addressof(self.lib, rhs)
        self.s = self.ffi.new("dop853_t *")
        self.n = len(y0)
        self.lib.crw_dop853_init(self.s, self.n, self.rhs, self.ffi.NULL, t0,
                             list(map(float, y0)), rtol, atol, h0)

    @property
    def y(self):
        return np.array(self.ffi.unpack(self.s.y, self.n))

    def step(self, t_max):
        return self.lib.crw_dop853_step(self.s, self.rhs, self.ffi.NULL, t_max)

    def dense(self, t):
        out = self.ffi.new("double[]", self.n)
        self.lib.crw_dop853_dense(self.s, t, out)
        return np.array(self.ffi.unpack(out, self.n))

    def reset(self, t, y):
        self.lib.crw_dop853_reset(self.s, self.rhs, self.ffi.NULL, t, list(map(float, y)))

    def root(self, event, ta, tb, tol_t):
        g = self.ffi.addressof(self.lib, event)
        return self.lib.crw_dop853_root(self.s, g, self.ffi.NULL, ta, tb, tol_t)

    def integrate(self, t_end):
        """Step to t_end; return accepted times and states, including the start."""
        ts, ys = [self.s.t], [self.y]
        while self.s.t < t_end:
            assert self.step(t_end) == 0
            ts.append(self.s.t)
            ys.append(self.y)
        return np.array(ts), np.array(ys)


def vdp(t, y):
    return [y[1], (1 - y[0] ** 2) * y[1] - y[0]]


def harmonic_exact(t):
    return np.array([np.cos(t), -np.sin(t)]).T


E_KEPLER = 0.5
Y0_KEPLER = [1 - E_KEPLER, 0.0, 0.0, math.sqrt((1 + E_KEPLER) / (1 - E_KEPLER))]


def kepler_exact(t):
    """Orbit with semi-major axis 1, period 2 pi, starting at pericentre."""
    e = E_KEPLER
    ecc = t  # Newton on Kepler's equation E - e sin E = t
    for _ in range(50):
        ecc = ecc - (ecc - e * math.sin(ecc) - t) / (1 - e * math.cos(ecc))
    c, s, b = math.cos(ecc), math.sin(ecc), math.sqrt(1 - e * e)
    rdot = 1 / (1 - e * c)
    return np.array([c - e, b * s, -s * rdot, b * c * rdot])


def test_compiles_cleanly(tmp_path):
    gcc = shutil.which("gcc")
    if gcc is None:
        pytest.skip("gcc not available")
    subprocess.run([gcc, "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-c",
                    str(C_DIR / "dop853.c"), "-o", str(tmp_path / "dop853.o")], check=True)


# The error estimate is a difference of nearly equal stage sums, so its last
# digits depend on summation order (numpy hands the sums to BLAS) and the next
# step size inherits a relative noise of roughly eps/tol. Steps are therefore
# compared one at a time, each starting from scipy's own (t, y, f, h).
@pytest.mark.parametrize("tol, first_step", [(1e-6, 0.01), (1e-6, None),
                                             (1e-8, 0.01), (1e-10, None)])
def test_same_steps_as_scipy(dop, tol, first_step):
    y0 = [2.0, 0.0]
    ref = DOP853(vdp, 0.0, y0, 20.0, rtol=tol, atol=tol, first_step=first_step)
    sol = Solver(dop, "rhs_vdp", 0.0, y0, tol, tol, first_step or 0.0)
    assert sol.s.h == pytest.approx(ref.h_abs, rel=1e-14)

    while ref.status == "running":
        sol.s.t, sol.s.h = ref.t, ref.h_abs
        for i in range(2):
            sol.s.y[i], sol.s.f[i] = ref.y[i], ref.f[i]
        nfev, nreject = ref.nfev, sol.s.nreject
        ref.step()
        assert sol.step(20.0) == 0
        rejected = sol.s.nreject - nreject
        assert ref.nfev - nfev == 12 * (rejected + 1)  # same rejected attempts
        assert sol.s.h == pytest.approx(ref.h_abs, rel=1e-6)
        if rejected:  # the retried step size carries the error-estimate noise
            assert sol.s.t == pytest.approx(ref.t, rel=1e-9)
            continue
        assert sol.s.t == ref.t
        np.testing.assert_allclose(sol.y, ref.y, rtol=0, atol=1e-13)
        interp = ref.dense_output()
        for t in np.linspace(ref.t_old, ref.t, 7):
            np.testing.assert_allclose(sol.dense(t), interp(t), rtol=0, atol=1e-13)


@pytest.mark.parametrize("first_step", [0.01, None])
def test_trajectory_matches_scipy(dop, first_step):
    t_end, y0, tol = 20.0, [2.0, 0.0], 1e-8
    ref = solve_ivp(vdp, (0.0, t_end), y0, method="DOP853", rtol=tol, atol=tol,
                    first_step=first_step)
    sol = Solver(dop, "rhs_vdp", 0.0, y0, tol, tol, first_step or 0.0)
    ts, ys = sol.integrate(t_end)

    assert len(ts) == len(ref.t)
    assert sol.s.naccept == len(ts) - 1
    # 1 (+1 to select the first step) + 12 per attempt (the 3 stages of the dense
    # output are lazy in both, and unused here): equal counts mean the same
    # rejected attempts as well.
    assert sol.s.nfev == ref.nfev
    np.testing.assert_allclose(ts, ref.t, rtol=1e-6, atol=0)
    np.testing.assert_allclose(ys, ref.y.T, rtol=0, atol=1e-6)


def test_accuracy_harmonic(dop):
    t_end = 10 * 2 * math.pi
    sol = Solver(dop, "rhs_harmonic", 0.0, [1.0, 0.0], 1e-12, 1e-12)
    ts, ys = sol.integrate(t_end)
    assert np.max(np.abs(ys - harmonic_exact(ts))) < 1e-9


def test_accuracy_kepler(dop):
    t_end = 3 * 2 * math.pi
    sol = Solver(dop, "rhs_kepler", 0.0, Y0_KEPLER, 1e-12, 1e-12)
    ts, ys = sol.integrate(t_end)
    exact = np.array([kepler_exact(t) for t in ts])
    assert np.max(np.abs(ys - exact)) < 1e-9


def test_global_error_scales_with_tol(dop):
    t_end = 3 * 2 * math.pi
    errors = []
    for tol in (1e-6, 1e-8, 1e-10):
        sol = Solver(dop, "rhs_kepler", 0.0, Y0_KEPLER, tol, tol)
        sol.integrate(t_end)
        errors.append(np.max(np.abs(sol.y - kepler_exact(t_end))))
    # Error-per-step control with local extrapolation: global error ~ tol,
    # i.e. about 100x smaller per 100x tighter tol.
    ratios = np.array(errors[:-1]) / np.array(errors[1:])
    assert np.all((ratios > 10) & (ratios < 1000)), errors
    slope = math.log10(errors[0] / errors[-1]) / 4
    assert 0.75 < slope < 1.25, errors


def test_dense_output(dop):
    sol = Solver(dop, "rhs_harmonic", 0.0, [1.0, 0.0], 1e-8, 1e-8)
    end_err, inner_err = 0.0, 0.0
    while sol.s.t < 4 * math.pi:
        y_prev = sol.y
        assert sol.step(4 * math.pi) == 0
        t_old, t = sol.s.t_old, sol.s.t
        assert t_old + sol.s.h_done == t
        # The interpolant passes through both step endpoints; its 3 extra stages
        # are evaluated once, at the first use.
        nfev = sol.s.nfev
        np.testing.assert_array_equal(sol.dense(t_old), y_prev)
        assert sol.s.nfev == nfev + 3
        np.testing.assert_allclose(sol.dense(t), sol.y, rtol=0, atol=1e-15)
        end_err = max(end_err, np.max(np.abs(sol.y - harmonic_exact(t))))
        for tt in np.linspace(t_old, t, 12)[1:-1]:
            inner_err = max(inner_err, np.max(np.abs(sol.dense(tt) - harmonic_exact(tt))))
        assert sol.s.nfev == nfev + 3
    # 7th-order interpolant: no worse than the step-end error (plus slack).
    assert inner_err < 3 * end_err + 1e-12


def test_root_of_dense_output(dop):
    sol = Solver(dop, "rhs_harmonic", 0.0, [1.0, 0.0], 1e-13, 1e-13)
    roots = []
    while sol.s.t < 3 * math.pi:
        assert sol.step(3 * math.pi) == 0
        g_old, g_new = sol.s.rcont[0][0], sol.s.y[0]
        if g_old * g_new <= 0 and g_new != 0:
            roots.append(sol.root("event_y0", sol.s.t_old, sol.s.t, 1e-13))
    expected = (np.arange(len(roots)) + 0.5) * math.pi
    assert len(roots) == 3
    np.testing.assert_allclose(roots, expected, rtol=0, atol=1e-12)


def test_t_max_clipping(dop):
    sol = Solver(dop, "rhs_vdp", 0.0, [2.0, 0.0], 1e-8, 1e-8, 0.1)
    assert sol.step(1e-3) == 0  # trial step 0.1 is cut short
    assert sol.s.t == 1e-3
    t_end = 1.0 / 3.0
    ts, _ = sol.integrate(t_end)
    assert ts[-1] == t_end
    assert sol.step(t_end) == 1  # nothing left to integrate


def test_non_finite_rhs(dop):
    sol = Solver(dop, "rhs_nan_after_half", 0.0, [1.0], 1e-8, 1e-8)
    status = 0
    while status == 0:
        t_prev, y_prev = sol.s.t, sol.y
        status = sol.step(2.0)
    assert status == 2
    # The state stays at the last accepted point, still accurate for y' = y.
    assert sol.s.t == t_prev <= 0.5
    np.testing.assert_array_equal(sol.y, y_prev)
    assert abs(sol.y[0] - math.exp(t_prev)) < 1e-7


def test_step_size_underflow(dop):
    sol = Solver(dop, "rhs_blowup", 0.0, [1.0], 1e-8, 1e-8)
    status = 0
    while status == 0:
        status = sol.step(2.0)
    assert status == 1
    # Stuck at the singularity of the numerical solution, as scipy is.
    ref = solve_ivp(lambda t, y: y * y, (0.0, 2.0), [1.0], method="DOP853",
                    rtol=1e-8, atol=1e-8)
    assert ref.status == -1
    assert sol.s.t == pytest.approx(ref.t[-1], abs=1e-9)


def test_reset_restarts(dop):
    # Reflect the oscillator's velocity when y0 crosses zero at pi/2: the
    # continued solution is then minus the unreflected one.
    sol = Solver(dop, "rhs_harmonic", 0.0, [1.0, 0.0], 1e-12, 1e-12)
    while sol.s.y[0] > 0:
        assert sol.step(10.0) == 0
    t_hit = sol.root("event_y0", sol.s.t_old, sol.s.t, 1e-14)
    y_hit = sol.dense(t_hit)
    h_before, nfev_before = sol.s.h, sol.s.nfev
    sol.reset(t_hit, [y_hit[0], -y_hit[1]])
    assert sol.s.t == t_hit and sol.s.h == h_before
    assert sol.s.nfev == nfev_before + 1
    f_new = dop.ffi.unpack(sol.s.f, 2)
    np.testing.assert_allclose(f_new, [-y_hit[1], -y_hit[0]], rtol=0, atol=1e-15)

    t_end = t_hit + 3.0
    sol.integrate(t_end)
    np.testing.assert_allclose(sol.y, -harmonic_exact(t_end), rtol=0, atol=1e-10)


def test_reset_reselects_nonpositive_step(dop):
    fresh = Solver(dop, "rhs_vdp", 1.0, [0.5, -0.3], 1e-8, 1e-8)
    sol = Solver(dop, "rhs_vdp", 0.0, [2.0, 0.0], 1e-8, 1e-8)
    sol.s.h = 0.0
    sol.reset(1.0, [0.5, -0.3])
    assert sol.s.h == fresh.s.h > 0
