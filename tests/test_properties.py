"""Property-based tests (hypothesis) of the entry points a user reaches first: Params,
simulate, the store and the command line's argument layer. Random valid inputs run and
give finite results; random invalid inputs give the documented error, naming the
argument, and never a crash, a hang or a traceback."""
import json
import math
import re
from dataclasses import fields, replace

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from crw_sym import Params, simulate
from crw_sym.cli import main
from crw_sym.core.params import FIELD_NAMES, LEGS, LIMITS, RANGES
from crw_sym.io.store import Store
from crw_sym.sweep.engine import confirm
from crw_sym.util.differences import derivative

REAL_FIELDS = [f.name for f in fields(Params) if f.name in RANGES]
SETTINGS = settings(max_examples=60, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])


def inside(name):
    low, high, _, low_open = RANGES[name]
    return st.floats(low, high, exclude_min=low_open, allow_nan=False)


@st.composite
def valid_params(draw):
    values = {name: draw(inside(name)) for name in REAL_FIELDS if name != "phi"}
    legs = draw(st.integers(*LEGS))
    alpha = math.pi / legs
    values["phi"] = draw(st.floats(-alpha, alpha, exclude_min=True, exclude_max=True))
    for name in LIMITS:
        values[name] = draw(st.one_of(st.just(math.inf), st.floats(1e-6, 1e6)))
    return Params(legs=legs, **values)


@SETTINGS
@given(valid_params())
def test_any_parameters_in_their_ranges_are_accepted_and_recorded_losslessly(p):
    assert Params(**json.loads(json.dumps(p.record(), allow_nan=False))) == p
    assert 0 < p.alpha < math.pi / 2 and p.m_w > 0


def outside(name):
    low, high, _, low_open = RANGES[name]
    below = st.floats(max_value=low, exclude_max=not low_open, allow_nan=False,
                      allow_infinity=False, min_value=-1e300)
    above = st.floats(min_value=high, exclude_min=True, allow_nan=False, max_value=1e300)
    return st.one_of(below, above, st.just(math.nan), st.just(math.inf), st.just(True),
                     st.text(max_size=3), st.none())


@SETTINGS
@given(st.sampled_from([n for n in REAL_FIELDS if n != "phi"]).flatmap(
    lambda name: st.tuples(st.just(name), outside(name))))
def test_any_value_outside_its_range_is_refused_by_name(case):
    name, value = case
    with pytest.raises((ValueError, TypeError)) as e:
        Params(**{name: value})
    assert str(e.value).startswith(f"{name} = ")
    with pytest.raises(type(e.value), match=re.escape(str(e.value))):
        Params().with_value(name, value)


@SETTINGS
@given(valid_params(), valid_params(), st.sampled_from(FIELD_NAMES))
def test_one_value_replaced_is_checked_as_the_constructor_checks_it(p, q, name):
    value = getattr(q, name)
    try:
        expected = replace(p, **{name: value})
    except ValueError as e:         # phi beyond the other walker's alpha, or the reverse
        with pytest.raises(ValueError, match=re.escape(str(e))):
            p.with_value(name, value)
        return
    assert p.with_value(name, value) == expected


@st.composite
def walkers(draw):
    """The neighbourhood of Table 1 over which the paper's sweeps and beyond run."""
    return Params(m_c=draw(st.floats(0.05, 5.0)), f_c=draw(st.floats(0.0, 6.0)),
                  phi=draw(st.floats(0.0, 0.2)), A_m=draw(st.floats(0.0, 0.05)),
                  K_P=draw(st.floats(100.0, 1e4)), K_D=draw(st.floats(5.0, 300.0)))


@settings(max_examples=40, deadline=None)
@given(walkers(), st.booleans(), st.floats(0.05, 3.0))
def test_any_walker_runs_to_a_status_with_finite_numbers(p, exact, t_end):
    run = simulate(p, t_end, exact_tracking=exact, rtol=1e-8, atol=1e-8)
    assert run.status in {"walking", "fell_backward", "lift_off", "step_limit"}
    assert np.all(np.isfinite(run.x_final)) and 0 < run.t_final <= t_end
    steps = run.steps
    assert np.all(np.diff(steps["t_impact"]) > 0) and np.all(steps["t_impact"] <= run.t_final)


@SETTINGS
@given(st.sampled_from(["t_end", "rtol", "atol", "max_steps", "t0", "control"]),
       st.one_of(st.floats(allow_nan=True), st.integers(-10**20, 10**20), st.booleans(),
                 st.text(max_size=4), st.none()))
def test_any_bad_run_argument_is_refused_by_name(name, value):
    args = {"t_end": 1.0}
    args[name] = value
    try:
        run = simulate(Params(f_c=3.0), **args)
    except (ValueError, TypeError) as e:
        head = str(e).split(":")[0]     # t0 past t_end is told as t_end's range
        assert name in head or (name == "t0" and head.startswith("t_end")), str(e)
    else:                       # then the value was a valid one: the run is sound
        assert np.all(np.isfinite(run.x_final))


@settings(max_examples=25, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(st.tuples(st.floats(0.05, 3.0), st.floats(0.0, 5.0)), min_size=1, max_size=4,
                unique_by=lambda point: (round(point[0], 12), round(point[1], 12))))
def test_a_store_gives_back_exactly_what_was_added(tmp_path_factory, points):
    path = tmp_path_factory.mktemp("store") / "S.sqlite"
    results = {}
    with Store(path, identity={"test": True, "varied": "f_c"}, code_version="v") as store:
        for m_c, f_c in points:
            key = (round(m_c, 12), round(f_c, 12))
            results[key] = confirm(Params(m_c=key[0], f_c=key[1]), 0.5, 2, 1e-8)
            store.add(*key, results[key])
    with Store(path) as store:
        runs = store.runs()
        assert {(r["m_c"], r["value"]) for r in runs} == set(results)
        for r in runs:
            added = results[(r["m_c"], r["value"])]
            assert {f: r[f] for f in added if f != "steps"} == {f: v for f, v in added.items()
                                                                if f != "steps"}
        assert len(store.steps()) == sum(len(r["steps"]) for r in results.values())


def set_values():
    names = st.sampled_from([f.name for f in fields(Params)] + ["bogus", "", "M_C"])
    values = st.one_of(st.floats(allow_nan=True).map(repr), st.integers().map(str),
                       st.text(alphabet="0123456789.e-+naif", max_size=6))
    return st.tuples(names, values, st.sampled_from(["=", ":", "=="]))


@settings(max_examples=60, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(set_values())
def test_any_set_option_is_one_line_and_a_documented_status(capsys, case):
    name, value, sep = case
    try:
        status = main(["simulate", "--set", f"{name}{sep}{value}", "--t-end", "0.2"])
    except SystemExit as e:          # argparse: usage errors exit 2
        status = e.code
    err = capsys.readouterr().err
    assert status in (0, 1, 2), err
    assert "Traceback" not in err
    if status:
        assert len([line for line in err.splitlines() if line.startswith("crw")]) == 1, err


class _Reached(Exception):
    """The design API reached its first grid point: every argument had passed."""


def _first_grid_point(*_, **__):
    raise _Reached


@pytest.fixture
def no_grid(monkeypatch):
    """The design API with its grid search replaced by a marker, so that a property sees
    only the argument checks (which must all come before it)."""
    from crw_sym.design import front, optimizer
    monkeypatch.setattr(optimizer, "grid_search", _first_grid_point)
    monkeypatch.setattr(front, "grid_search", _first_grid_point)


ANYTHING = st.one_of(st.none(), st.booleans(), st.integers(-10**9, 10**9),
                     st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=4),
                     st.lists(st.floats(-10, 10), max_size=3))


@settings(max_examples=80, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.dictionaries(st.sampled_from([*RANGES, "mass"]),
                       st.tuples(st.floats(allow_nan=True), st.floats(allow_nan=True)),
                       max_size=2),
       st.one_of(st.integers(-3, 10**9), st.lists(st.integers(-3, 10**4), max_size=3), ANYTHING),
       st.one_of(st.tuples(st.integers(-2, 4), st.integers(-2, 4)), st.integers(-2, 4),
                 ANYTHING),
       st.dictionaries(st.sampled_from(["u_max", "rho", "rail", "speed_min", "cost_max",
                                        "lambda2_margin", "force"]), ANYTHING, max_size=2))
def test_any_design_argument_is_checked_before_the_first_grid_point(no_grid, vary, grid,
                                                                   gait, constraints):
    """optimize: every argument refused by name (ValueError, TypeError) or all accepted
    (the grid search is reached); never another exception, never work first."""
    from crw_sym import design
    try:
        design.optimize("speed", vary, grid=grid, gait=gait, constraints=constraints)
    except (ValueError, TypeError) as e:
        assert len(str(e)) < 300
    except _Reached:
        pass


@settings(max_examples=60, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.one_of(st.integers(-3, 10**12), st.lists(st.floats(allow_nan=True), max_size=4),
                 ANYTHING))
def test_any_pareto_speeds_are_sized_before_the_first_grid_point(no_grid, speeds):
    from crw_sym import design
    try:
        design.pareto({"f_c": (1.0, 3.0)}, speeds=speeds, grid=3)
    except (ValueError, TypeError) as e:
        assert len(str(e)) < 300
    except _Reached:
        pass


@settings(max_examples=30, deadline=None)
@given(st.one_of(st.integers(10**6 + 1, 10**12), st.integers(-5, 1), st.floats(0, 10),
                 st.booleans()))
def test_continue_gait_holds_max_points_to_the_limit_before_any_step(max_points):
    from crw_sym import continue_gait
    from crw_sym.gait.orbits import Gait
    with pytest.raises((ValueError, TypeError), match="max_points"):
        continue_gait(Gait.__new__(Gait), "f_c", stop=4.0, max_points=max_points)


def test_the_marker_is_reached_by_valid_design_arguments(no_grid):
    from crw_sym import design
    with pytest.raises(_Reached):
        design.optimize("speed", {"f_c": (1.0, 3.0)}, grid=3)
    with pytest.raises(_Reached):
        design.pareto({"f_c": (1.0, 3.0)}, speeds=4, grid=3)


@SETTINGS
@given(st.sampled_from([n for n in REAL_FIELDS if n != "phi"]).flatmap(
    lambda name: st.tuples(st.just(name), st.one_of(outside(name), st.floats()))))
def test_params_admits_a_value_exactly_where_with_value_accepts_it(case):
    name, value = case
    try:
        Params().with_value(name, value)
    except (TypeError, ValueError):
        assert not Params().admits(name, value)
    else:
        assert Params().admits(name, value)


def test_a_derivative_is_central_inside_one_sided_at_a_range_end_and_refused_outside():
    def f(t):
        return t * t + t

    with pytest.raises(ValueError, match=r"^k = 0.0: no step of 1e-06 either side"):
        derivative(lambda t: t, 1e-6, lambda t: False, 0.0, "k", 0.0)
    assert derivative(f, 1e-3, lambda t: True, 0.0, "k", 0.0) == pytest.approx(1.0, rel=1e-12)
    assert derivative(f, 1e-3, lambda t: t > 0, 0.0, "k", 0.0) == pytest.approx(1.001)
    assert derivative(f, 1e-3, lambda t: t < 0, 0.0, "k", 0.0) == pytest.approx(0.999)
