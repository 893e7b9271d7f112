"""generated/ is what derive/ produces, and its C computes what sympy computes."""
import os
import random
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from derive import codegen
from derive.record import EMITTED, PROVENANCE_PATH, load

ROOT = Path(__file__).resolve().parent.parent
GENERATED = ROOT / "generated"


@pytest.mark.slow
def test_make_derive_regenerates_generated_byte_for_byte(tmp_path):
    """And provenance.json with them: the hashes the fast tier holds generated/ and derive/
    to (tests/test_provenance.py) are those of this regeneration. sympy's cache unbounded,
    as `make derive` runs it (Makefile, DERIVE_ENV)."""
    subprocess.run([sys.executable, "-m", "derive", str(tmp_path)], cwd=ROOT, check=True,
                   capture_output=True, env={**os.environ, "SYMPY_CACHE_SIZE": "none"})
    for name in [*EMITTED, PROVENANCE_PATH.name]:
        assert (tmp_path / name).read_bytes() == (GENERATED / name).read_bytes(), name


def test_generated_c_compiles_without_warnings(tmp_path):
    subprocess.run(["gcc", "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-c",
                    str(GENERATED / "crw_model.c"), "-o", str(tmp_path / "m.o")],
                   check=True, capture_output=True, text=True)


# The harness reads t, x[4], u, Ld[3], p[CRW_NP] from stdin and prints every output.
HARNESS = r"""
#include <stdio.h>
#include "crw_model.h"
int main(void) {
    double t, x[CRW_NX], u, Ld[3], p[CRW_NP], out[32];
    if (scanf("%lf", &t) != 1) return 1;
    for (int i = 0; i < CRW_NX; i++) if (scanf("%lf", &x[i]) != 1) return 1;
    if (scanf("%lf", &u) != 1) return 1;
    for (int i = 0; i < 3; i++) if (scanf("%lf", &Ld[i]) != 1) return 1;
    for (int i = 0; i < CRW_NP; i++) if (scanf("%lf", &p[i]) != 1) return 1;
#define SHOW(name, n, call) call; printf(name); \
    for (int i = 0; i < n; i++) printf(" %.17g", out[i]); printf("\n");
    SHOW("crw_flow", 4, crw_flow(x, u, p, out))
    SHOW("crw_flow_jacobian", 20, crw_flow_jacobian(x, u, p, out))
    SHOW("crw_desired", 3, crw_desired(t, p, out))
    SHOW("crw_control", 1, crw_control(x, Ld, p, out))
    SHOW("crw_closed_loop", 4, crw_closed_loop(x, Ld, p, out))
    SHOW("crw_closed_loop_jacobian", 16, crw_closed_loop_jacobian(x, Ld, p, out))
    SHOW("crw_outer_loop", 1, crw_outer_loop(x, Ld, p, out))
    SHOW("crw_outer_loop_rate", 1, crw_outer_loop_rate(x, Ld, p, out))
    SHOW("crw_zero_dynamics", 1, crw_zero_dynamics(x, u, p, out))
    SHOW("crw_lambda2", 1, crw_lambda2(x, u, p, out))
    SHOW("crw_lambda2_zero_dynamics", 2, crw_lambda2_zero_dynamics(x, Ld, p, out))
    SHOW("crw_affine", 2, crw_affine(x, p, out))
    SHOW("crw_impact", 4, crw_impact(x, p, out))
    SHOW("crw_impact_jacobian", 16, crw_impact_jacobian(x, p, out))
    SHOW("crw_energy", 1, crw_energy(x, p, out))
    SHOW("crw_floor_distance", 1, crw_floor_distance(x, p, out))
    SHOW("crw_lambda2_rate", 1, crw_lambda2_rate(x, u, p, out))
    SHOW("crw_guards", 4, crw_guards(x, p, out))
    SHOW("crw_impact_posture", 2, crw_impact_posture(p, out))
    SHOW("crw_limits", 2, crw_limits(x, u, p, out))
    SHOW("crw_control_rate", 2, crw_control_rate(x, Ld, p, out))
    SHOW("crw_energy_parts", 2, crw_energy_parts(x, p, out))
    SHOW("crw_power", 1, crw_power(x, u, p, out))
    SHOW("crw_spring", 3, crw_spring(x, p, out))
    SHOW("crw_lambda2_du", 1, crw_lambda2_du(x, u, p, out))
    SHOW("crw_desired_phase_reset", 3, crw_desired_phase_reset(t, p, out))
    return 0;
}
"""


@pytest.fixture(scope="module")
def harness(tmp_path_factory):
    d = tmp_path_factory.mktemp("harness")
    (d / "main.c").write_text(HARNESS)
    exe = d / "harness"
    subprocess.run(["gcc", "-std=c99", "-O2", f"-I{GENERATED}", str(d / "main.c"),
                    str(GENERATED / "crw_model.c"), "-lm", "-o", str(exe)], check=True)
    return exe


def _flat(e):
    return list(e) if isinstance(e, sp.MatrixBase) else [e]


def _expected(rec):
    """The same outputs, from the record, in the harness's order."""
    from derive.symbols import t, tau, theta1, u, v
    r = {k: v for k, (_, v) in rec.items()}
    return {
        "crw_flow": _flat(r["flow"]),
        "crw_flow_jacobian": _flat(r["flow_jacobian_x"]) + _flat(r["flow_jacobian_u"]),
        "crw_desired": [r["L_d"], r["L_d_d"], r["L_d_dd"]],
        "crw_control": [r["u_control"]],
        "crw_closed_loop": _flat(r["closed_loop"]),
        "crw_closed_loop_jacobian": _flat(r["closed_loop_jacobian_x"]),
        "crw_outer_loop": [r["v"]],
        "crw_outer_loop_rate": [r["v_d"]],
        "crw_zero_dynamics": [r["theta1_dd_zero_dynamics"].subs(v, u)],   # u's slot carries v
        "crw_lambda2": [r["lambda2"]],
        "crw_lambda2_zero_dynamics": [r["lambda2_zero_dynamics"].subs(v, r["v"]),
                                      r["lambda2_zero_dynamics_rate"]],
        "crw_affine": [r["A"], r["B"]],
        "crw_impact": _flat(r["impact_map"]),
        "crw_impact_jacobian": _flat(r["impact_jacobian_x"]),
        "crw_energy": [r["E"]],
        "crw_floor_distance": [r["floor_distance"]],
        "crw_lambda2_rate": [r["lambda2_rate"]],
        "crw_guards": [theta1 - r[level] for level in ("theta1_impact", "theta1_fall", "theta1_w",
                                                       "theta1_w_vertical")],
        "crw_impact_posture": [r["theta1_impact"], r["theta1_fall"]],
        "crw_limits": [r["rail_margin"], r["force_margin"]],
        "crw_control_rate": [r["u_control"], r["u_control_rate"]],
        "crw_energy_parts": [r["kinetic"], r["potential"]],
        "crw_power": [r["power"]],
        "crw_spring": _flat(r["u_spring"]),
        "crw_lambda2_du": [r["lambda2_du"]],
        "crw_desired_phase_reset": [e.subs(tau, t) for e in r["L_d_phase_reset"]],  # t is tau
        "crw_desired_fourier": [e.subs(tau, t) for e in
                                [*r["L_d_fourier"], r["L_d_fourier_jerk"]]],
        "crw_jerk_gains": _flat(r["jerk_gains"]),
    }


def test_generated_c_agrees_with_sympy_at_random_states(harness):
    from derive.symbols import L_d, L_d_d, L_d_dd, t, u
    rec = load()
    expected = _expected(rec)
    args = [t, *codegen.STATE, u, L_d, L_d_d, L_d_dd, *codegen.PARAMS]
    lambdas = {k: sp.lambdify(args, v, modules="mpmath") for k, v in expected.items()}
    rng = random.Random(7)
    for _ in range(40):
        alpha = rng.uniform(0.1, 0.7)
        phi = rng.uniform(-0.8, 0.8) * alpha
        values = [rng.uniform(0, 10), rng.uniform(phi - alpha, phi + alpha),
                  rng.uniform(-0.05, 0.05), rng.uniform(0.5, 6), rng.uniform(-1, 1),
                  rng.uniform(-50, 50), rng.uniform(-0.03, 0.03), rng.uniform(-0.5, 0.5),
                  rng.uniform(-20, 20),
                  rng.uniform(1, 5), rng.uniform(0.05, 3), rng.uniform(0.05, 0.5),
                  rng.uniform(0.05, 0.5), 9.81, phi, alpha, rng.uniform(0.01, 0.05),
                  rng.uniform(0, 5), rng.uniform(100, 5000), rng.uniform(10, 200),
                  rng.uniform(0.02, 0.2), rng.uniform(10, 500), rng.uniform(0, 1000),
                  rng.uniform(0, 10), rng.uniform(-0.02, 0.02), rng.uniform(-3, 3),
                  *(rng.uniform(-0.02, 0.02) for _ in range(6))]
        out = subprocess.run([str(harness)], input=" ".join(repr(v) for v in values),
                             capture_output=True, text=True, check=True).stdout
        for line in out.splitlines():
            name, *nums = line.split()
            got = np.array([float(v) for v in nums])
            want = np.array([float(v) for v in lambdas[name](*values)])
            np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12 * (1 + abs(want).max()),
                                       err_msg=name)
