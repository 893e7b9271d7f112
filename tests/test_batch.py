"""A batch of runs (kernel.run_batch, simulate_many) gives each run's results to the bit: the
fast path's runs advance CRW_LANES at a time, their series computed together."""
import random
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from crw_sym import Params, simulate, simulate_many
from crw_sym._kernel import ffi, lib
from crw_sym.core import kernel

GENERATED = Path(__file__).resolve().parent.parent / "generated"


def same_run(a, b):
    """Every field of two KernelRuns, the records field by field (their padding is not
    data) and the samples, bit for bit."""
    assert (a.status, a.t_final, a.n_steps, a.nfev) == (b.status, b.t_final, b.n_steps, b.nfev)
    assert a.x_final.tobytes() == b.x_final.tobytes() and len(a.steps) == len(b.steps)
    for name in a.steps.dtype.names:
        assert a.steps[name].tobytes() == b.steps[name].tobytes(), name
    assert (a.samples is None) == (b.samples is None) and a.sampled == b.sampled
    if a.samples is not None:
        assert a.samples.tobytes() == b.samples.tobytes()


def test_a_batch_gives_each_run_what_it_gives_alone():
    """Runs that walk, fall backward, lift off and end at their start; other masses (other
    constants of the series), tolerances (other orders), record times, samples and tallies
    in one batch, the general path's among them: each run's records, samples and end are
    kernel.run()'s to the bit, whether it fills a lane, shares it with another order or
    runs last and alone."""
    rng = random.Random(7)
    runs = []
    for i in range(23):
        p = Params(f_c=rng.uniform(0.3, 5.5), m_c=rng.choice([0.1, 1.0, 2.87]),
                   L_rail=0.2 if i == 5 else float("inf"))
        x0 = p.initial_state()
        if i == 5:                  # at the rail's end at the start: ends there
            x0[1] = p.L_rail / 2
        ts = np.linspace(0.0, 8.0, 41) if i % 4 == 0 else None
        runs.append({"p": p.kernel_array(), "mode": "tracking" if i % 7 == 3 else
                     "tracking_exact", "x0": x0, "t0": 0.0, "t_end": rng.choice([6.0, 9.0]),
                     "t_record": rng.choice([0.0, 4.0]), "rtol": rng.choice([1e-9, 1e-12]),
                     "atol": 1e-10, "max_steps": 200, "t_samples": ts, "tally": i % 3 == 0,
                     "state_samples": i % 8 == 4})
    together = kernel.run_batch(runs)
    statuses = set()
    for r, batched in zip(runs, together):
        same_run(batched, kernel.run(**r))
        statuses.add(batched.status)
    assert {"walking", "fell_backward", "lift_off", "rail_limit"} <= statuses


def test_simulate_many_gives_simulate_s_runs_to_the_bit(monkeypatch):
    """Over more runs than a batch holds, on one thread and two, and with a first room for
    records too small (the runs that fill it run again with room for all)."""
    module = sys.modules["crw_sym.core.simulate"]        # the name is shadowed by the function
    points = [Params(f_c=f, m_c=m) for f in np.linspace(0.5, 5.0, 19) for m in (0.3, 1.0)]
    alone = [simulate(p, 12.0, t_record=6.0) for p in points]
    for workers in (1, 2):
        for a, b in zip(alone, simulate_many(points, 12.0, t_record=6.0, workers=workers)):
            same_run(a, b)
            assert a.params is b.params
    monkeypatch.setattr(module, "STEPS_PER_SECOND", 0)          # room for 16 steps at first
    for a, b in zip(alone, simulate_many(points, 12.0, t_record=6.0, workers=1)):
        same_run(a, b)


def test_simulate_each_gives_each_call_simulate_s_run_or_its_refusal():
    """Other starts and times per call, as a basin's: each Run simulate()'s to the bit, and
    in place of a start simulate() refuses (lambda2 < 0 there), the ValueError it raises,
    with its message; a malformed call is a TypeError naming it."""
    from crw_sym.core.simulate import simulate_each
    p = Params(f_c=2.2)
    calls = []
    for theta1_d, t0 in [(4.0, 0.0), (2.5, 0.13), (60.0, 0.2), (5.5, 0.31), (3.0, 0.05)]:
        x0, t0 = p.state_after_impact(p.on_desired(theta1_d, t0))
        calls.append((p, t0 + 9.0, {"x0": x0, "t0": t0, "t_record": t0 + 4.0,
                                    "rtol": 1e-9, "atol": 1e-9}))
    results = simulate_each(calls)
    refused = 0
    for (params, t_end, options), result in zip(calls, results):
        try:
            alone = simulate(params, t_end, **options)
        except ValueError as refusal:
            assert isinstance(result, ValueError) and str(result) == str(refusal)
            refused += 1
            continue
        same_run(result, alone)
    assert refused == 1
    with pytest.raises(TypeError, match=r"calls\[1\] must be a tuple"):
        simulate_each([calls[0], [p, 1.0, {}]])
    with pytest.raises(TypeError, match=r"calls\[0\]\[2\] must be an options dict"):
        simulate_each([(p, 1.0, None)])


def test_the_lanes_series_is_each_run_s_series_to_the_bit():
    """crw_zero_dynamics_taylor_lanes against crw_zero_dynamics_taylor lane by lane, at
    random points, constants and orders."""
    rng = random.Random(11)
    L, n = lib.CRW_LANES, lib.CRW_TAYLOR_MAX + 1
    for order in (3, 12, 19, 28):
        V = ffi.new("double[]", L * n)
        C = ffi.new("double[]", L * lib.CRW_ZERO_DYNAMICS_TAYLOR_NC)
        Y = ffi.new("double[]", L * n)
        alone = []
        for lane in range(L):
            p = Params(m_c=rng.uniform(0.05, 3.0), phi=rng.uniform(0.0, 0.2))
            c = ffi.new("double[]", lib.CRW_ZERO_DYNAMICS_TAYLOR_NC)
            lib.crw_zero_dynamics_taylor_constants(p.kernel_array(), c)
            v = [rng.uniform(-50, 50) / (k + 1) for k in range(order - 1)]
            y = ffi.new("double[]", n)
            y[0], y[1] = rng.uniform(-0.5, 0.5), rng.uniform(-3, 3)
            lib.crw_zero_dynamics_taylor(ffi.new("double[]", v), order, c, y)
            alone.append(y)
            for k, vk in enumerate(v):
                V[L * k + lane] = vk
            for i in range(lib.CRW_ZERO_DYNAMICS_TAYLOR_NC):
                C[L * i + lane] = c[i]
            Y[lane], Y[L + lane] = y[0], y[1]
        lib.crw_zero_dynamics_taylor_lanes(V, order, C, Y)
        for lane, y in enumerate(alone):
            got = np.array([Y[L * k + lane] for k in range(order + 1)])
            assert got.tobytes() == np.array(list(y[0:order + 1])).tobytes(), (order, lane)


HARNESS = r"""
#include <stdio.h>
#include <string.h>
#include "crw_model.h"
int main(void) {
    const int order = 21, L = CRW_LANES, NC = CRW_ZERO_DYNAMICS_TAYLOR_NC;
    double p[CRW_NP] = {0}, c[NC], V[CRW_LANES * 41], C[CRW_LANES * NC], Y[CRW_LANES * 41];
    unsigned long s = 12345;
    for (int l = 0; l < L; l++) {
        p[0] = 2.0; p[1] = 0.2 + l; p[2] = 0.3; p[4] = 9.81; p[5] = 0.02 * l;
        crw_zero_dynamics_taylor_constants(p, c);
        for (int i = 0; i < NC; i++) C[L * i + l] = c[i];
        for (int k = 0; k + 2 <= order; k++) {
            s = s * 6364136223846793005UL + 1442695040888963407UL;
            V[L * k + l] = (double)(s >> 11) * 0x1p-53 * 40.0 - 20.0;
        }
        Y[l] = 0.1 * l - 0.15;
        Y[L + l] = 1.0 - 0.3 * l;
    }
    crw_zero_dynamics_taylor_lanes(V, order, C, Y);
    for (int k = 0; k <= order; k++)
        for (int l = 0; l < L; l++) printf("%a\n", Y[L * k + l]);
    return 0;
}
"""


def _harness_inputs():
    """The harness's inputs, computed as it computes them (its generator, 64-bit)."""
    L, NC, order = lib.CRW_LANES, lib.CRW_ZERO_DYNAMICS_TAYLOR_NC, 21
    V = ffi.new("double[]", L * 41)
    C = ffi.new("double[]", L * NC)
    Y = ffi.new("double[]", L * 41)
    s = 12345
    for lane in range(L):
        p = ffi.new("double[]", lib.CRW_NP)
        p[0], p[1], p[2], p[4], p[5] = 2.0, 0.2 + lane, 0.3, 9.81, 0.02 * lane
        c = ffi.new("double[]", NC)
        lib.crw_zero_dynamics_taylor_constants(p, c)
        for i in range(NC):
            C[L * i + lane] = c[i]
        for k in range(order - 1):
            s = (s * 6364136223846793005 + 1442695040888963407) % 2**64
            V[L * k + lane] = (s >> 11) * 2.0**-53 * 40.0 - 20.0
        Y[lane], Y[L + lane] = 0.1 * lane - 0.15, 1.0 - 0.3 * lane
    return V, order, C, Y


@pytest.mark.parametrize("flags", [[], ["-DCRW_LANES_SCALAR"]],
                         ids=["vector extension", "loop of the scalar series"])
def test_each_build_of_the_lanes_series_gives_the_kernel_s_bits(tmp_path, flags):
    """generated/crw_model.c built with GCC's vector extension, and as other compilers build
    it (CRW_LANES_SCALAR: a loop of the scalar series), prints the coefficients of the
    kernel's own lanes series to the bit."""
    src, exe = tmp_path / "h.c", tmp_path / "h"
    src.write_text(HARNESS)
    subprocess.run(["gcc", "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", *flags,
                    f"-I{GENERATED}", str(src), str(GENERATED / "crw_model.c"), "-lm", "-o",
                    str(exe)], check=True, capture_output=True, text=True)
    printed = subprocess.run([str(exe)], check=True, capture_output=True, text=True).stdout
    V, order, C, Y = _harness_inputs()
    lib.crw_zero_dynamics_taylor_lanes(V, order, C, Y)
    got = np.array([float.fromhex(v) for v in printed.split()])
    assert got.tobytes() == np.array(list(Y[0:lib.CRW_LANES * (order + 1)])).tobytes()
