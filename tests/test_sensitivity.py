"""The sensitivities of gaits to their parameters (derive/sensitivity.py, sensitivity.c,
crw_sym.gait.sensitivity) against central differences: the emitted partial derivatives against
the already-generated model functions, the kernel's dz_n/dp against the return map at
p +- h, and every gradient of a gait against the gait re-solved by Newton at p +- h."""
from dataclasses import replace

import numpy as np
import pytest

from crw_sym import Params, find_gait, gait_efficiency, simulate
from crw_sym.core import kernel
from crw_sym.gait.orbits import LONGEST_STEP, return_map
from crw_sym.gait.sensitivity import (
    DRIVE_PARAMETERS,
    PARAMETERS,
    QUANTITIES,
    gait_sensitivity,
    locate_extrema,
)

lib, ffi = kernel.lib, kernel.ffi
NS = lib.CRW_NS
#: The kernel's index in p[] of each sensitivity column.
INDEX = [kernel.PARAMETER_INDEX[name] for name in kernel.SENSITIVITY_PARAMETERS]


def central(f, h):
    """df/dv at 0 of f(v) (an array) by central differences, Richardson-extrapolated
    from steps h and h/2 (error O(h^4))."""
    def d(step):
        return (np.asarray(f(step)) - np.asarray(f(-step))) / (2 * step)
    return (4 * d(h / 2) - d(h)) / 3


def call(function, *args, size):
    out = ffi.new("double[]", size)
    function(*args, out)
    return np.array(list(out))


def doubles(values):
    return ffi.new("double[]", [float(v) for v in values])


# The already-generated model (generated/crw_model.h), as functions of (x, t, p[]) under
# each drive, t the drive's time (the time since the last impact for the phase reset).
def desired(t, p, drive):
    if drive == "fourier":
        return call(lib.crw_desired_fourier, t, doubles(p), size=4)[:3]
    function = lib.crw_desired_phase_reset if drive == "phase_reset" else lib.crw_desired
    return call(function, t, doubles(p), size=3)


def force(x, t, p, drive):
    if drive == "spring":
        return call(lib.crw_spring, doubles(x), doubles(p), size=3)[:1]
    return call(lib.crw_control, doubles(x), doubles(desired(t, p, drive)), doubles(p), size=1)


def flow(x, t, p, drive):
    if drive == "spring":
        return call(lib.crw_flow, doubles(x), float(force(x, t, p, drive)[0]), doubles(p),
                    size=4)
    return call(lib.crw_closed_loop, doubles(x), doubles(desired(t, p, drive)), doubles(p),
                size=4)


def power(x, t, p, drive):
    return force(x, t, p, drive) * x[3]


def lambda2(x, t, p, drive):
    return call(lib.crw_lambda2, doubles(x), float(force(x, t, p, drive)[0]), doubles(p),
                size=1)


def reset(x, t, p, drive):
    return call(lib.crw_impact, doubles(x), doubles(p), size=4)


def guard_and_posture(x, t, p, drive):
    guard = call(lib.crw_guards, doubles(x), doubles(p), size=4)[0]
    return np.array([guard, call(lib.crw_impact_posture, doubles(p), size=2)[1]])


def random_points(rng, count):
    """(x, t, p[]) about Table 1 (k = 300 N/m, c = 3 N s/m, L_0 = 1 cm, phase_0 = -1):
    every continuous parameter within +-20 %, f_c in [1, 5] Hz, theta1 within the step,
    the wobbling mass within 4 cm."""
    base = np.array(list(Params(f_c=2.5, k=300.0, c=3.0, L_0=0.01,
                                phase_0=-1.0).kernel_array()))
    for _ in range(count):
        p = base.copy()
        p[INDEX] *= rng.uniform(0.8, 1.2, NS)
        p[kernel.PARAMETER_INDEX["f_c"]] = rng.uniform(1.0, 5.0)
        phi, alpha = p[kernel.PARAMETER_INDEX["phi"]], p[kernel.PARAMETER_INDEX["alpha"]]
        x = np.array([rng.uniform(phi - alpha, phi + alpha), rng.uniform(-0.04, 0.04),
                      rng.uniform(1.0, 4.0), rng.uniform(-0.5, 0.5)])
        yield x, rng.uniform(0.0, 1.0), p


def by_differences(f, x, t, p, with_t, drive):
    """(value, d/dx, d/dt if with_t, d/dp) of f(x, t, p, drive) by central differences."""
    def along(vector, unit, k):
        return central(lambda s: f(*vector(unit * s), drive), 1e-4 * max(abs(k), 1e-2))
    parts = [f(x, t, p, drive)]
    parts += [along(lambda dx: (x + dx, t, p), np.eye(4)[i], x[i]) for i in range(4)]
    if with_t:
        parts.append(along(lambda dt: (x, t + dt, p), 1.0, t))
    parts += [along(lambda dp: (x, t, p + dp), np.eye(len(p))[i], p[i]) for i in INDEX]
    return parts


#: Each emitted group's oracle among the generated model's functions, and whether it has
#: a d/dt (explicit, through L_d of Eq 26).
ORACLES = {"flow": (flow, True), "power": (power, True), "force": (force, True),
           "lambda2": (lambda2, True), "reset": (reset, False),
           "guard": (guard_and_posture, False)}
#: Each drive's groups, and the impact's (under the tracking drive, which it ignores).
GROUPS = [(drive, name) for drive in kernel.SENSITIVITY_DRIVE
          for name in ("flow", "power", "force", "lambda2")] \
    + [("tracking", "reset"), ("tracking", "guard")]


def emitted(name, x, t, p, drive):
    """The emitted derivatives of one quantity, split as by_differences() gives them."""
    if name in ("flow", "power", "force", "lambda2"):
        out = kernel.drive_derivatives(doubles(p), drive, name, x, t)
    elif name == "reset":
        out = kernel.impact_derivatives(doubles(p), x)
    else:
        g = kernel.guard_derivatives(doubles(p))
        value = guard_and_posture(x, t, p, drive)
        return [value] + [np.array([g[i], 0.0]) for i in range(4)] \
            + [np.array([g[4 + j], g[4 + NS + j]]) for j in range(NS)]
    rows = 4 if name in ("flow", "reset") else 1
    with_t = ORACLES[name][1]
    n_x = 4 + with_t              # d/dx (and d/dt) row-major, then d/dp row-major
    D_x = out[rows:rows + rows * n_x].reshape(rows, n_x)
    D_p = out[rows + rows * n_x:].reshape(rows, NS)
    return [out[:rows]] + [D_x[:, j] for j in range(n_x)] + [D_p[:, j] for j in range(NS)]


@pytest.mark.parametrize("drive, name", GROUPS)
def test_every_emitted_derivative_is_the_central_difference_of_the_generated_model(drive, name):
    """Eqs (10), (16), (20), (21), (24)-(26) and Section 2.1 under each drive (tracking,
    spring-damper, phase reset): df/dx, df/dt, df/dp (with L_d's dependence on A_m, f_c
    and phase_0), the impact map's, the guard's and the posture's, u's, lambda2's and the
    power's, at random states, to 1e-7 of each output's largest."""
    f, with_t = ORACLES[name]
    for x, t, p in random_points(np.random.default_rng(14), 4):
        if name == "reset":
            x[0] = p[kernel.PARAMETER_INDEX["phi"]] + p[kernel.PARAMETER_INDEX["alpha"]]
        want = by_differences(f, x, t, p, with_t, drive)
        got = emitted(name, x, t, p, drive)
        np.testing.assert_allclose(got[0], want[0], rtol=1e-14, atol=0)
        scale = np.max(np.abs(np.array(want[1:])), axis=0)
        for k, (a, b) in enumerate(zip(got[1:], want[1:])):
            assert np.all(np.abs(a - b) <= 1e-7 * np.maximum(scale, 1e-300)), (name, k, a, b)


@pytest.fixture(scope="module")
def gait_1to1():
    return find_gait(Params(f_c=2.5), tol=1e-13)


@pytest.fixture(scope="module")
def gait_1to2():
    return find_gait(Params(f_c=3.5, m_c=0.1), n=1, m=2, tol=1e-13)


@pytest.fixture(scope="module")
def gait_spring():
    """Table 1's walker with a spring-damper in the rail: an autonomous gait."""
    return find_gait(Params(drive="spring", k=300.0, c=3.0), tol=1e-13)


@pytest.fixture(scope="module")
def gait_phase_reset():
    """Table 1's walker tracking L_d restarted at every impact: an autonomous gait."""
    return find_gait(Params(drive="phase_reset", f_c=2.5, phase_0=-1.0), tol=1e-13)


#: The gaits of the gradient tests, and their periods [s] to 5 digits.
GAITS = {"gait_1to1": 0.4, "gait_1to2": 0.57143, "gait_spring": 0.39947,
         "gait_phase_reset": 0.25874}


def test_the_sensitivity_run_is_the_return_map_with_its_jacobian(gait_1to1):
    """z_n and dz_n/dz0 over two steps as crw_return_map gives them on the general path."""
    p = gait_1to1.params
    s = kernel.sensitivity(p.kernel_array(), "tracking", gait_1to1.z, 2, 1e-12, 1e-12,
                           LONGEST_STEP, np.zeros(0))
    z, J = return_map(p, gait_1to1.z, 2, exact_tracking=False)
    np.testing.assert_allclose(s.z, z, rtol=0, atol=1e-11)
    np.testing.assert_allclose(s.dz[:, :4], J, rtol=0, atol=1e-8 * np.abs(J).max())


def ended_by(gait, ending):
    """Params and z0 from the 1:1 gait whose run ends mid-step by ``ending``: too slow to
    pass mid-stance (a fall), or a rail shorter than the gait's travel."""
    if ending == "fell_backward":
        return gait.params, gait.z * np.array([1.0, 0.3, 1.0, 1.0])
    x0, t0 = gait.params.state_after_impact(gait.z)
    steps = simulate(gait.params, t0 + 1.5 * gait.period, x0=x0, t0=t0, rtol=1e-12,
                     atol=1e-12, efficiency=True).steps
    travel = max(-steps["L_c_min"].min(), steps["L_c_max"].max())
    return replace(gait.params, L_rail=1.9 * travel), gait.z


@pytest.mark.parametrize("ending", ["fell_backward", "rail_limit"])
def test_the_sensitivity_run_ends_at_each_event_of_the_table_as_the_plain_run(gait_1to1,
                                                                                 ending):
    """The sensitivity run is crw_run's loop: an event of the table that ends the plain run
    from z0 within its first step ends it too, with the same status and at the same time
    (the same event located on a state integrated with its sensitivities)."""
    params, z = ended_by(gait_1to1, ending)
    p = params.kernel_array()
    x0, t0 = params.state_after_impact(z)
    plain = kernel.run(p, "tracking", x0, t0, np.inf, t0, 1e-12, 1e-12, 3, None)
    s = kernel.sensitivity(p, "tracking", z, 3, 1e-12, 1e-12, LONGEST_STEP, np.zeros(0))
    assert plain.status == s.status == ending
    assert plain.n_steps == s.n_done == 0
    assert plain.t_final > t0 + 0.05
    assert s.t_final == pytest.approx(plain.t_final, abs=1e-12)
    assert np.isnan(s.z).all() and np.isnan(s.t_impact).all()


def test_the_work_is_the_change_of_energy_and_the_positive_and_absolute_works_quadratures(
        gait_1to1):
    """dE/dt = u L_c_d along the flow (derive/, E_rate): over one step's flow the work is
    E(just before the impact) - E(just after the previous). W+ and W_abs against
    Simpson's rule on 40001 samples of u L_c_d from simulate()."""
    params = gait_1to1.params
    p = params.kernel_array()
    s = kernel.sensitivity(p, "tracking", gait_1to1.z, 1, 1e-12, 1e-12, LONGEST_STEP,
                           np.zeros(0))
    x0, t0 = params.state_after_impact(gait_1to1.z)
    W, W_plus, W_abs = s.works
    assert W == pytest.approx(kernel.energy(p, s.x_minus[0]) - kernel.energy(p, x0),
                              abs=1e-11)
    t = np.linspace(t0, s.t_impact[0], 40001)
    run = simulate(params, s.t_impact[0] + 1e-9, x0=x0, t0=t0, rtol=1e-12, atol=1e-12,
                   t_samples=t)
    P = run.sample("u") * run.sample("L_c_d")
    h = t[1] - t[0]

    def simpson(y):
        return h / 3 * (y[0] + y[-1] + 4 * y[1:-1:2].sum() + 2 * y[2:-1:2].sum())
    assert W_plus == pytest.approx(simpson(np.maximum(P, 0.0)), rel=1e-7)
    assert W_abs == pytest.approx(simpson(np.abs(P)), rel=1e-7)


@pytest.mark.parametrize("which", ["gait_1to1", "gait_spring", "gait_phase_reset"])
def test_the_kernel_s_derivatives_over_two_steps_are_central_differences(which, request):
    """dz_n/d(z0, p) and the works' d/d(z0, p) from a fixed z0, across an intermediate
    impact, against the same run at z0 +- h and p +- h: the saltation with the parameter
    columns, and for the phase reset the restart of L_d moving with the start and with
    every impact."""
    gait = request.getfixturevalue(which)
    base = np.array(list(gait.params.kernel_array()))
    s = kernel.sensitivity(doubles(base), gait.params.drive, gait.z, 2, 1e-13, 1e-13,
                           LONGEST_STEP, np.zeros(0))

    def run(c, step):
        p, z = base.copy(), np.array(gait.z, dtype=float)
        if c < 4:
            z[c] += step
        else:
            p[INDEX[c - 4]] += step
        r = kernel.sensitivity(doubles(p), gait.params.drive, z, 2, 1e-13, 1e-13,
                               LONGEST_STEP, np.zeros(0))
        return np.concatenate([r.z, r.works])
    for c in range(4 + NS):
        value = abs(gait.z[c]) if c < 4 else abs(base[INDEX[c - 4]])
        h = 1e-3 * max(value, 1e-2)
        want = central(lambda step, c=c: run(c, step), h)
        got = np.concatenate([s.dz[:, c], s.dworks[:, c]])
        scale = np.abs(np.concatenate([s.z, s.works])) / max(value, 1e-2)
        assert np.all(np.abs(got - want) <= 1e-6 * np.maximum(np.abs(want), scale)), \
            (c, got, want)


EXTREMA = ("u_peak", "lambda2_min", "L_c_min", "L_c_max")


def gradient_errors(gait):
    """Per parameter, the worst error of dz*/dp and of every gradient against central
    differences of the gait re-solved by Newton (fast path) at p +- h, relative to the
    larger of the difference and |quantity| / |parameter|; and the extrema that moved to
    another instant under some of the re-solves (a tie of two extrema: their maximum is
    not differentiable there), whose errors are left out."""
    sens = gait_sensitivity(gait)
    moved = {}

    def solved(name, step):
        j = sens.parameters.index(name)
        params = replace(gait.params, **{name: getattr(gait.params, name) + step})
        again = find_gait(params, gait.n, gait.m, gait.z + step * sens.dz_dp[:, j], tol=1e-13)
        other = gait_sensitivity(again)
        for q in EXTREMA:
            if abs(other.extrema[q].t - sens.extrema[q].t) > 1e-3:
                moved.setdefault(name, set()).add(q)
        return np.concatenate([again.z, [other.values[q] for q in QUANTITIES]])
    errors = {}
    for j, name in enumerate(sens.parameters):
        value = abs(getattr(gait.params, name))
        want = central(lambda step, name=name: solved(name, step), 1e-3 * max(value, 1e-2))
        got = np.concatenate([sens.dz_dp[:, j], [sens.gradients[q][j] for q in QUANTITIES]])
        size = np.abs(np.concatenate([gait.z, [sens.values[q] for q in QUANTITIES]]))
        # an autonomous gait's t is 0, and so is its derivative: 0 / 1e-300
        error = np.abs(got - want) / np.maximum(np.maximum(np.abs(want), size / max(value, 1e-2)),
                                                1e-300)
        errors[name] = {q: e for q, e in zip(["L_c", "theta1_d", "L_c_d", "t", *QUANTITIES],
                                              error) if q not in moved.get(name, ())}
    return sens, errors, moved


@pytest.mark.parametrize("which", list(GAITS))
def test_dz_dp_and_every_gradient_of_a_gait_are_central_differences(which, request):
    """Table 1's 1:1 gait at f_c = 2.5 Hz and the 1:2 gait at f_c = 3.5 Hz (m_c = 0.1 kg),
    and the autonomous gaits of the spring-damper (k = 300 N/m, c = 3 N s/m) and of the
    phase reset (f_c = 2.5 Hz, phase_0 = -1): dz*/dp by the implicit function theorem
    (dy*/dp on the 3 x 3 block for an autonomous gait, its t held at 0), and speed, period
    (dT/dp from the time row when it is free), the distance, the works, gravity's work,
    the impacts' loss, mean power, cost of transport,
    specific resistance, total cost of transport, u_peak, lambda2_min, L_c_min, L_c_max,
    for every parameter of the drive, to 1e-6. In the 1:2 gait the wobbling mass reaches
    L_c = A_m at both peaks of L_d within the step, equal to about 1e-12 m: L_c_max may
    jump from one to the other, and only there is a gradient left out."""
    gait = request.getfixturevalue(which)
    assert gait.period == pytest.approx(GAITS[which], abs=5e-6)
    sens, errors, moved = gradient_errors(gait)
    assert sens.parameters == DRIVE_PARAMETERS[gait.params.drive]
    assert set(sens.gradients) == set(QUANTITIES)
    assert set().union(*moved.values()) <= ({"L_c_max"} if which == "gait_1to2" else set())
    for name, error in errors.items():
        worst = max(error, key=error.get)
        assert error[worst] < 1e-6, (name, worst, error[worst])


def test_the_multiplier_s_gradient_is_the_same_on_the_general_path(gait_1to2):
    """d|mu_max|/dp by eigenvalue perturbation of the exact Jacobian's derivative along
    the branch: the fast path's against the general path's, to 1%: the general path's
    Jacobians carry the integrator's error (about 1e-10), and this gait's gradients are
    small (4e-4 per m of A_m)."""
    sens = gait_sensitivity(gait_1to2, ["f_c", "A_m", "K_D"])
    general = replace(sens, exact_tracking=False)
    np.testing.assert_allclose(sens.multiplier_gradient(), general.multiplier_gradient(),
                               rtol=1e-2)


def test_the_multipliers_and_the_fold_test_s_gradients_are_those_of_re_solved_gaits(
        gait_1to2):
    """dmu_i/dp and the fold's test function D = prod(1 - mu_i) with its gradient, against
    central differences of gaits re-solved by Newton at p +- h (h = 1e-5 of each), to
    1e-5 of the largest."""
    names = ("f_c", "A_m", "K_D")
    sens = gait_sensitivity(gait_1to2, names)
    mu, dmu = sens.multiplier_gradients()
    D, dD = sens.fold_test()
    assert D == pytest.approx(np.real(np.prod(1 - gait_1to2.multipliers)), rel=1e-9)
    for j, name in enumerate(names):
        value = getattr(gait_1to2.params, name)
        h = 1e-5 * abs(value)
        ends = [find_gait(replace(gait_1to2.params, **{name: value + sign * h}), 1, 2,
                          seed=gait_1to2.z + sign * h * sens.dz_dp[:, j])
                for sign in (1, -1)]
        fd = (np.sort_complex(ends[0].multipliers)
              - np.sort_complex(ends[1].multipliers)) / (2 * h)
        exact = dmu[np.lexsort((mu.imag, mu.real)), j]      # sort_complex's order
        assert np.max(np.abs(fd - exact)) <= 1e-5 * np.max(np.abs(fd)) + 1e-9, name
        fd_D = (np.real(np.prod(1 - ends[0].multipliers))
                - np.real(np.prod(1 - ends[1].multipliers))) / (2 * h)
        assert dD[j] == pytest.approx(fd_D, rel=1e-5, abs=1e-9), name


@pytest.mark.parametrize("which", list(GAITS))
def test_the_gait_s_quantities_are_the_kernel_s_and_gravity_s_share_is_sin_phi(which, request):
    """Every value of the sensitivities is crw_sym.core.efficiency's of the same gait (its
    extrema at the kernel's located times of the step records, to 1e-12 s), to 1e-9; the
    total cost of transport, (gravity_work + work_positive) / (M g d) with gravity's work integrated
    along the flow, is sin(phi) + cost_of_transport: over a period the walker comes back to
    its posture d further down the slope, so gravity does M g d sin(phi)."""
    gait = request.getfixturevalue(which)
    sens, efficiency = gait_sensitivity(gait), gait_efficiency(gait)
    for q in QUANTITIES:
        assert sens.values[q] == pytest.approx(getattr(efficiency, q), rel=1e-9, abs=1e-12), q
    assert efficiency.total_cost_of_transport == pytest.approx(
        np.sin(gait.params.phi) + efficiency.cost_of_transport, rel=1e-10)
    run = simulate(gait.params, gait.period * 1.5, x0=gait.params.state_after_impact(gait.z)[0],
                   t0=gait.z[3], rtol=1e-12, atol=1e-12, max_steps=gait.n, efficiency=True)
    steps = run.steps[:gait.n]
    for name, e in locate_extrema(gait).items():
        field = {"u_peak": "t_u_peak", "lambda2_min": "t_lambda2_min", "L_c_min": "t_L_c_min",
                 "L_c_max": "t_L_c_max"}[name]
        # to rounding: the two runs end at different times, so their last steps do too
        assert e.t == pytest.approx(steps[e.step][field], rel=0, abs=1e-12), name


def test_each_drive_differentiates_by_the_parameters_it_reads(gait_spring, gait_phase_reset):
    """The default parameters are the continuous Params fields each drive's dynamics read
    (derived: crw_sens_drive_t.reads); a parameter of another drive is accepted, with zero
    gradients and dz*/dp."""
    walker = ("m1", "m3", "m_c", "L", "L3", "phi", "g")
    tracking = ("A_m", "K_D", "K_P", "f_c")
    assert set(DRIVE_PARAMETERS["tracking"]) == {*walker, *tracking}
    assert set(DRIVE_PARAMETERS["spring"]) == {*walker, "k", "c", "L_0"}
    assert set(DRIVE_PARAMETERS["phase_reset"]) == {*walker, *tracking, "phase_0"}
    assert set(PARAMETERS) == set().union(*DRIVE_PARAMETERS.values())
    for gait, others in ((gait_spring, ["f_c", "A_m", "phase_0"]),
                         (gait_phase_reset, ["k", "c", "L_0"])):
        sens = gait_sensitivity(gait, others)
        assert not np.any(sens.dz_dp)
        assert not any(np.any(g) for g in sens.gradients.values())


def test_an_unknown_parameter_is_refused_by_name(gait_1to1):
    with pytest.raises(ValueError, match="legs"):
        gait_sensitivity(gait_1to1, ["legs"])
    with pytest.raises(KeyError, match="speed"):
        gait_sensitivity(gait_1to1, ["f_c"]).gradient("velocity")


def test_the_structure_the_sensitivities_rely_on_is_proved_exactly():
    """derive/sensitivity.py's facts (the report's section): the tracking loop's L_c_d row
    is v of Eq (25), and the guard and posture of Eq (21) move with phi alone."""
    from derive import record, sensitivity
    claims = sensitivity.facts(record.load())
    assert claims and all(holds for _, holds in claims), claims


def test_the_1to1_gait_seen_as_a_2to2_gait_has_the_same_gradients(gait_1to1):
    """The 1:1 gait is also the 2:2 gait through the same z*: over its two steps (an
    intermediate impact's saltation, extrema in the second step) dz*/dp, speed, cost of
    transport, specific resistance, mean power and the extrema are the same, the period,
    the distance and the works twice the 1:1 gait's, to 1e-7."""
    twice = find_gait(gait_1to1.params, n=2, m=2, seed=gait_1to1.z, tol=1e-13)
    one, two = gait_sensitivity(gait_1to1), gait_sensitivity(twice)
    assert any(e.step == 1 for e in two.extrema.values())
    values = np.maximum([abs(getattr(gait_1to1.params, name))
                         for name in DRIVE_PARAMETERS["tracking"]], 1e-2)
    scale = np.abs(gait_1to1.z)[:, None] / values
    assert np.all(np.abs(two.dz_dp - one.dz_dp) <= 1e-7 * np.maximum(np.abs(one.dz_dp), scale))
    for q in QUANTITIES:
        k = 2.0 if q in ("period", "distance", "work", "work_positive", "work_absolute",
                         "gravity_work", "impact_loss") else 1.0
        assert two.values[q] == pytest.approx(k * one.values[q], rel=1e-9, abs=1e-12), q
        size = abs(two.values[q]) / values
        error = np.abs(two.gradients[q] - k * one.gradients[q])
        assert np.all(error <= 1e-7 * np.maximum(np.abs(two.gradients[q]), size)), q


def test_a_gait_at_its_parameter_s_range_end_differentiates_one_sided_inside_the_range():
    """phase_0 = -2 pi, the low end of its range, is the phase reset of phase_0 = 0 (L_d
    is 2 pi periodic in it): the multipliers' gradient there, taken one-sided into the
    range, is the central one at phase_0 = 0 to the one-sided difference's accuracy."""
    names = ["phase_0", "f_c"]
    end, inside = (find_gait(Params(drive="phase_reset", f_c=1.5, phase_0=phase_0), tol=1e-13)
                   for phase_0 in (-2 * np.pi, 0.0))
    (mu_end, d_end), (mu_in, d_in) = (gait_sensitivity(g, names).multiplier_gradients()
                                      for g in (end, inside))
    assert mu_end == pytest.approx(mu_in, abs=1e-9)
    assert np.max(np.abs(d_end - d_in)) <= 1e-4 * np.max(np.abs(d_in))
