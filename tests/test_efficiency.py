"""The efficiency of a gait and of a run (crw_sym.core.efficiency): its definitions, the energy
balance over a period (a gait returns to its kinetic energy), both paths alike, and the
sweep's records of it."""
import dataclasses
import sqlite3

import numpy as np
import pytest

from crw_sym import Params, find_gait, simulate, simulate_many
from crw_sym.core.efficiency import Efficiency, steps_efficiency
from crw_sym.core.schema import EFFICIENCY_FIELDS
from crw_sym.core.simulate import simulate_each
from crw_sym.gait.efficiency import gait_efficiency
from crw_sym.gait.recorded import recorded_run, run_point
from crw_sym.io.store import Store

SHARED = {"n_steps", "period", "distance", "speed", "work", "work_positive", "work_absolute",
          "gravity_work", "impact_loss", "mean_power", "cost_of_transport",
          "specific_resistance", "total_cost_of_transport", "u_peak", "lambda2_min", "L_c_min",
          "L_c_max"}


@pytest.fixture(scope="module")
def gait():
    return find_gait(Params(f_c=2.5), 1, 1)


def test_efficiency_has_exactly_the_shared_names():
    assert {f.name for f in dataclasses.fields(Efficiency)} == SHARED


def test_over_a_gait_gravity_and_the_actuator_pay_exactly_the_impact_losses(gait):
    e = gait_efficiency(gait)
    assert e.gravity_work + e.work - e.impact_loss == pytest.approx(0.0, abs=1e-10)
    assert e.impact_loss > 0 and e.work_positive <= e.work_absolute


def test_a_gaits_efficiency_follows_the_definitions(gait):
    e, p = gait_efficiency(gait), gait.params
    weight = (p.m_w + p.m_c) * p.g
    assert e.n_steps == 1 and e.period == pytest.approx(gait.period, rel=1e-10)
    assert e.speed == pytest.approx(gait.speed, rel=1e-10)
    assert e.mean_power == pytest.approx(e.work_absolute / e.period)
    assert e.specific_resistance == pytest.approx(e.mean_power / (weight * e.speed))
    assert e.cost_of_transport == pytest.approx(e.work_positive / (weight * e.distance))
    assert e.total_cost_of_transport == pytest.approx(
        (e.gravity_work + e.work_positive) / (weight * e.distance))
    assert e.L_c_min < 0 < e.L_c_max and e.lambda2_min > 0 and e.u_peak > 0


def test_a_gait_on_either_path_has_the_same_efficiency(gait):
    general = find_gait(gait.params, 1, 1, seed=gait.z, exact_tracking=False)
    a, b = gait_efficiency(gait), gait_efficiency(general)
    for name in SHARED - {"n_steps"}:
        assert getattr(a, name) == pytest.approx(getattr(b, name), rel=1e-7, abs=1e-9), name


def test_a_run_without_a_recorded_step_has_no_efficiency():
    run = simulate(Params(f_c=2.5), 0.1)
    assert len(run.steps) == 0
    with pytest.raises(ValueError, match="no step"):
        steps_efficiency(run)


#: The step record's fields that the kernel's tally fills (tally.h), NaN where not tallied.
TALLIED = ("work", "work_positive", "work_absolute", "gravity_work", "impact_loss", "u_peak",
           "t_u_peak", "L_c_min", "t_L_c_min", "L_c_max", "t_L_c_max")
#: A walker on each path and drive: (params, exact_tracking).
TALLY_WALKERS = {"fast path": (Params(f_c=2.5), True), "general path": (Params(f_c=2.5), False),
                 "spring-damper": (Params(drive="spring", k=300.0, c=3.0), False)}


@pytest.mark.parametrize("walker", TALLY_WALKERS)
def test_the_recorded_steps_tally_as_in_a_run_that_tallies_every_step(walker):
    """The tally is paid only for the recorded steps (t_start >= t_record): skipping it in
    the transient changes no number of theirs, and a run not asking for it differs only
    in the tallied fields, NaN."""
    params, exact = TALLY_WALKERS[walker]
    every = simulate(params, 8.0, exact_tracking=exact, efficiency=True).steps
    late = simulate(params, 8.0, exact_tracking=exact, efficiency=True, t_record=5.0).steps
    plain = simulate(params, 8.0, exact_tracking=exact)
    assert len(late) >= 5 and np.all(np.isfinite(every["work"]))
    same = every[every["t_start"] >= 5.0]
    for name in every.dtype.names:
        np.testing.assert_array_equal(late[name], same[name], err_msg=name)
        if name in TALLIED:
            assert np.all(np.isnan(plain.steps[name])), name
        else:
            np.testing.assert_array_equal(plain.steps[name], every[name], err_msg=name)
    with pytest.raises(ValueError, match="efficiency=True"):
        steps_efficiency(plain)


def test_a_sweep_run_records_the_efficiency_of_its_recorded_steps():
    params = Params(f_c=2.5)
    record = run_point(params, 10.0, 5, 1e-10)
    e = steps_efficiency(recorded_run(params, 10.0, 5, 1e-10))
    assert record["walking_speed"] == pytest.approx(e.speed, rel=1e-12)
    for name in EFFICIENCY_FIELDS:
        assert record[name] == getattr(e, name)


def test_a_store_made_before_the_efficiency_reads_it_as_missing(tmp_path):
    params = Params(f_c=2.5)
    path = tmp_path / "old.sqlite"
    identity = {"varied": "f_c", "procedure": "test"}
    with_efficiency = Store(path, identity, "test")
    record = run_point(params, 2.0, 2, 1e-10)
    record.update(sensitive=0, confirmed_outcome="walking", confirmed_rtol=1e-10)
    with_efficiency.add(1.0, 2.5, record)
    with_efficiency.close()
    db = sqlite3.connect(path)
    for name in EFFICIENCY_FIELDS:
        db.execute(f"ALTER TABLE runs DROP COLUMN {name}")
    db.commit()
    db.close()
    (run,) = Store(path).runs()
    assert run["status"] == "walking" and all(run[n] is None for n in EFFICIENCY_FIELDS)
    assert np.isfinite(run["walking_speed"])


def test_the_runs_that_read_only_their_outcome_do_not_tally(monkeypatch):
    """The tally is paid where its numbers are read (the sweep's record), not by the runs
    that read only their outcome or impacts: basins, tongues, hysteresis and the sweep's
    confirmation at a tighter tolerance. Such a record differs only in its efficiency."""
    from dataclasses import asdict

    from crw_sym.gait import basins, hysteresis, recorded, tongues
    from crw_sym.sweep import engine
    asked = []

    def spy(*args, **kwargs):
        asked.append(kwargs["efficiency"])
        return simulate(*args, **kwargs)

    def spy_many(points, *args, **kwargs):      # the sweep's and tongues': one entry a run
        asked.extend([kwargs["efficiency"]] * len(points))
        return simulate_many(points, *args, **kwargs)

    def spy_each(calls):                        # the basins': one entry a run
        asked.extend(options["efficiency"] for _, _, options in calls)
        return simulate_each(calls)

    monkeypatch.setattr(recorded, "simulate", spy)
    monkeypatch.setattr(recorded, "simulate_many", spy_many)
    monkeypatch.setattr(recorded, "simulate_each", spy_each)
    params = Params(f_c=2.5)
    basins.run_starts([(0, 1.0, 0.2)], asdict(params), 5.0, 3, 1e-8)
    tongues._grid_task([(0, 0, 2.5, 0.03)], asdict(params), "A_m", 5.0, 3, 1e-8)
    hysteresis.quasistatic(params, "f_c", [2.5], t_transient=5.0, n_steps=3, rtol=1e-8)
    assert asked == [False, False, False]
    engine.confirm(params, 5.0, 3, 1e-8)
    assert asked[3] is True and asked[4:] and not any(asked[4:])
    plain, tallied = (run_point(params, 5.0, 3, 1e-8, efficiency=e) for e in (False, True))
    for name, value in tallied.items():
        if name in EFFICIENCY_FIELDS:
            assert plain[name] is None or np.isnan(plain[name]), name
        else:
            np.testing.assert_equal(plain[name], value, err_msg=name)
