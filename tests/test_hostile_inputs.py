"""A hostile user's inputs: each is refused with one line that names the
parameter, its value and the allowed range, or runs correctly; none hangs, exhausts
memory, destroys a file or ends in a traceback."""

import itertools

import numpy as np
import pytest

from crw_sym import (
    Params,
    continue_gait,
    find_gait,
    gait_efficiency,
    gait_sensitivity,
    optimize,
    pareto,
    read_sweep,
    return_map,
    simulate,
    simulate_many,
)
from crw_sym.cli import main
from crw_sym.design import startup
from crw_sym.gait import basins, hysteresis, tongues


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


def test_a_run_to_the_largest_double_ends_by_its_steps():
    """t_end = 1e308 once overflowed the room made for its steps."""
    run = simulate(Params(f_c=3.0), 1e308, max_steps=3)
    assert run.status == "step_limit" and len(run.steps) == 3


def test_a_walk_without_recording_is_held_to_the_limit_of_seconds(monkeypatch):
    """Nothing but the limit ends a walking gait that records nothing: 1e307 s hung."""
    with pytest.raises(ValueError, match=r"t_record = 1e\+307: .*CRW_MAX_SECONDS"):
        simulate(Params(f_c=3.0), 1e308, t_record=1e307)
    monkeypatch.setenv("CRW_MAX_SECONDS", "10")
    with pytest.raises(ValueError, match="limit of 10 seconds"):
        simulate(Params(f_c=3.0), 30.0, t_record=20.0)
    assert simulate(Params(f_c=3.0), 30.0, t_record=10.0).success


def generator(n):
    return (0.5 + 1e-9 * k for k in range(n))


@pytest.mark.parametrize("call, words", [
    (lambda: simulate_many(itertools.repeat(Params(f_c=3.0), 10**9), 1.0),
     "params_list: more than"),
    (lambda: simulate_many([Params(f_c=3.0)], 1.0, workers="2"),
     "workers = .2.: must be an integer"),
    (lambda: find_gait(Params(f_c=3.0), 10**10), "n = 10000000000: impacts"),
    (lambda: find_gait(Params(f_c=3.0), 2.5), "n = 2.5: must be an integer"),
    (lambda: basins.basin_over(Params(f_c=3.0), grid=(-1, -1)), r"grid\[0\] = -1"),
    (lambda: basins.basin_over(Params(f_c=3.0), grid=(2.5, 2)), r"grid\[0\] = 2.5"),
    (lambda: basins.basin_over(Params(f_c=3.0), grid=(2, 2, 2)), "must be 2 sizes"),
    (lambda: basins.basin(Params(f_c=3.0), [1.0], [0.0], n_steps=0), "n_steps = 0"),
    (lambda: basins.basin(Params(f_c=3.0), [1.0], [0.0], rtol=0.0), "rtol = 0.0"),
    (lambda: basins.basin(Params(f_c=3.0), [1.0], [0.0], batch_size=0), "batch_size = 0"),
    (lambda: basins.basin(Params(f_c=3.0), generator(10**9), [0.0]), "theta1_d: more than"),
    (lambda: hysteresis.hysteresis(Params(), "f_c", -1e308, 1e308, 1.0), "inf points"),
    (lambda: hysteresis.hysteresis(Params(), "f_c", 2.0, 3.0, "0.1"), "step = '0.1'"),
    (lambda: hysteresis.quasistatic(Params(), "f_c", generator(10**9)), "values: more than"),
    (lambda: hysteresis.quasistatic(Params(), "f_c", [3.0, 3.1, -1.0]), "f_c = -1.0"),
    (lambda: hysteresis.quasistatic(Params(), "f_c", [3.0], n_steps=10**12), "n_steps"),
    (lambda: tongues.tongue(gait_3hz(), "zz", (0.06, 0.08)), "second = 'zz'"),
    (lambda: tongues.tongue(gait_3hz(), "phi", (0.06, 0.08), grid=(0, 5)), r"grid\[0\] = 0"),
    (lambda: tongues.tongue(gait_3hz(), "phi", (0.06, 0.08), f_c_range=(-5, 3.5)), "f_c = -5"),
    (lambda: optimize("speed", {"f_c": (2, 3), "A_m": (0.01, 0.05), "m_c": (0.5, 1.0),
                                "phi": (0.05, 0.08)}, grid=[2**16] * 4), r"1.845e\+19 points"),
    (lambda: optimize("speed", {"f_c": (2, 3)}, grid=2.5), "grid = 2.5: must be an integer"),
    (lambda: optimize("speed", iter([("f_c", (2, 3))])), "vary = .*: must be a mapping"),
])
def test_the_api_refuses_every_size_and_setting_before_the_first_run(call, words):
    """Third round of probes: each was a hang, an exhausted memory (a grid's size that
    numpy's product wrapped to 0), a traceback, a refusal after the work, or a grid of
    runs that each failed on the setting and were labelled as outcomes."""
    import time
    start = time.perf_counter()
    with pytest.raises((ValueError, TypeError), match=words):
        call()
    assert time.perf_counter() - start < 2.0


def gait_3hz():
    return find_gait(Params(f_c=3.0))


def test_a_newton_that_cannot_start_says_so():
    """Fourth round of probes: a return map failing at the seed printed "(|F| )"."""
    from crw_sym import GaitError
    with pytest.raises(GaitError, match=r"after 0 evaluations \(\|F\| none\): return map"):
        find_gait(Params(f_c=3.0, phi=0.3))


V = {"f_c": (2.8, 3.2)}


@pytest.mark.parametrize("call, words", [
    (lambda: find_gait(Params(f_c=3.0), tol=float("nan")), "tol = nan: must be finite"),
    (lambda: find_gait(Params(f_c=3.0), tol=-1.0), r"tol = -1.0: must lie in \(0, inf\)"),
    (lambda: find_gait(Params(f_c=3.0), tol="1"), "tol = '1': must be a real number"),
    (lambda: find_gait(Params(f_c=3.0), max_iter=2.5), "max_iter = 2.5: must be an integer"),
    (lambda: find_gait(Params(f_c=3.0), max_iter=-1), r"max_iter = -1: .*\[0, inf\)"),
    (lambda: find_gait(Params(f_c=3.0), seed=[1.0, 2.0]), r"seed = \[1.0, 2.0\]: must be 4"),
    (lambda: find_gait(Params(f_c=3.0), seed=np.zeros((2, 2))), r"seed = array\(\[\[0., 0.\], "),
    (lambda: find_gait(Params(f_c=3.0), seed="abcd"), "seed = 'abcd': must be 4 finite"),
    (lambda: find_gait({"f_c": 3.0}), "params must be a crw_sym.Params, got dict"),
    (lambda: find_gait(Params(f_c=3.0), m=np.bool_(True)), "m = np.True_: must be an integer"),
    (lambda: return_map(Params(f_c=3.0), gait_3hz().z, atol=float("nan")), "atol = nan"),
    (lambda: return_map(Params(f_c=3.0), gait_3hz().z, rtol=0.0), r"rtol = 0.0: .*\[1e-14, 1\)"),
    (lambda: return_map(Params(f_c=3.0), gait_3hz().z, jacobian="x"), "jacobian = 'x'"),
    (lambda: continue_gait(Params(f_c=3.0), "f_c", stop=3.1), "gait must be a crw_sym.Gait"),
    (lambda: continue_gait(gait_3hz(), "f_c", stop=3.1, h="0.01"), "h = '0.01': must be a real"),
    (lambda: continue_gait(gait_3hz(), "f_c", stop=3.1, h_max=float("inf")), "h_max = inf"),
    (lambda: continue_gait(gait_3hz(), "f_c", stop=3.1, tol=0.0), r"tol = 0.0: .*\(0, inf\)"),
    (lambda: continue_gait(gait_3hz(), "f_c", stop=3.1, rtol=1e-300), "rtol = 1e-300"),
    (lambda: continue_gait(gait_3hz(), "f_c", stop=3.1, progress=5), "progress must be a"),
    (lambda: gait_efficiency(Params(f_c=3.0)), r"gait must be a crw_sym.Gait .*, got Params"),
    (lambda: gait_sensitivity(None), r"gait must be a crw_sym.Gait .*, got NoneType"),
    (lambda: gait_sensitivity(gait_3hz(), "f_c"), r"parameters = 'f_c': must be a sequence"),
    (lambda: optimize("speed", V, starts=2.5), "starts = 2.5: must be an integer"),
    (lambda: optimize("speed", V, constraints=[1]), "constraints must be a Constraints or"),
    (lambda: optimize("speed", V, warm=5), "warm must be an Optimum or None, got int"),
    (lambda: optimize("speed", V, progress="x"), "progress must be True, False or a"),
    (lambda: optimize("speed", {"f_c": (2.0,)}), r"vary\['f_c'\] = \(2.0,\): must be 2 ends"),
    (lambda: optimize("speed", {"f_c": 3.0}), r"vary\['f_c'\] = 3.0: must be an iterable"),
    (lambda: pareto(V, speeds=(0.1 * k for k in range(10**9))), "speeds: more than"),
    (lambda: pareto(V, speeds=np.broadcast_to(0.3, (10**9,))),
     "speeds: 1000000000 speeds would need"),
    (lambda: pareto(V, speeds=[]), r"speeds = \[\]: must name at least one speed"),
    (lambda: pareto(V, constraints={"speed_min": 0.1}), "speed_min = 0.1: the front bounds"),
    (lambda: startup(gait_3hz()), "optimum must be an Optimum .*, got Gait"),
    (lambda: simulate(Params(f_c=3.0), 1.0, x0=(v for v in [0.0] * 4)), "x0 = <generator"),
    (lambda: simulate(Params(f_c=3.0), 1.0, x0=[1j, 0, 0, 0]), r"x0 = \[1j, 0, 0, 0\]: must"),
    (lambda: simulate(Params(f_c=3.0), 1.0, x0=np.broadcast_to(1, (10**9,))),
     r"x0 = array\(\[1, 1, 1, ..., 1, 1, 1\]"),          # not 8 GB of floats first
    (lambda: simulate_many(5, 1.0), "params_list = 5: must be an iterable"),
    (lambda: hysteresis.quasistatic(None, "f_c", [3.0]), "params must be a crw_sym.Params"),
    (lambda: tongues.tongue(Params(f_c=3.0), "phi", (0.06, 0.08)), "gait must be a crw_sym"),
    (lambda: read_sweep("/nonexistent.sqlite", as_frame="x"), "as_frame = 'x'"),
])
def test_every_top_level_function_refuses_odd_values_by_name(call, words):
    """Fourth round of probes: each was an AttributeError or IndexError from inside, a
    message that did not name the argument (``'<' not supported``), a NaN tolerance
    taken, a multi-line message, or (pareto with a speed limit) minutes of work."""
    import time
    start = time.perf_counter()
    with pytest.raises((ValueError, TypeError), match=words) as e:
        call()
    assert "\n" not in str(e.value)
    assert time.perf_counter() - start < 2.0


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


# --- the command line -----------------------------------------------------------------

@pytest.mark.filterwarnings("error")          # no numpy warning before the refusal either
@pytest.mark.parametrize("argv, words", [
    (["hysteresis", "--step", "1e-10", "--set", "m_c=0.1", "--range", "3", "5"],
     ["step = 1e-10", "4e+10 points", "limit of 1e+06", "CRW_MAX_POINTS"]),
    (["sweep", "--procedures", "A", "--step", "1e-9"],
     ["step = 1e-09", "5e+09 points", "CRW_MAX_POINTS"]),
    (["basin", "--grid", "10000", "10000"], ["--grid = 10000 10000", "1e+08 points"]),
    (["tongue", "--range", "0.06", "0.08", "--grid", "100000", "100"],
     ["--grid = 100000 100", "1e+07 points"]),
    (["continue", "--stop", "2", "--max-points", "100000000"],
     ["--max-points = 100000000", "limit of 1e+06"]),
    (["continue", "--stop", "nan"], ["--stop = nan: must be finite"]),
    (["continue", "--stop", "inf"], ["--stop = inf: must be finite"]),
    (["continue", "--stop", "2", "--switch", "-1"], ["--switch = -1", "[0, inf)"]),
    (["tongue", "--range", "0.06", "0.08", "--f-c-range", "3", "1"],
     ["--f-c-range = 3.0 1.0: HI must be > LO"]),
    (["tongue", "--range", "0.08", "0.06"], ["--range = 0.08 0.06: HI must be > LO"]),
    (["tongue", "--range", "0.06", "0.08", "--f-c-range", "-1", "2"],
     ["--f-c-range = -1.0", "[0, 100] Hz"]),
    (["basin", "--transient", "-1"], ["--transient = -1.0", "[0, inf) s"]),
    (["basin", "--transient", "nan"], ["--transient = nan: must be finite"]),
    (["basin", "--theta1-d", "3", "inf"], ["--theta1-d = inf: must be finite"]),
    (["basin", "--theta1-d", "0", "3"], ["--theta1-d = 0.0", "(0, inf) rad/s"]),
    (["hysteresis", "--range", "3", "nan"], ["--range = nan: must be finite"]),
    (["hysteresis", "--range", "3", "4", "--step", "0"], ["--step = 0.0", "(0, inf)"]),
    (["simulate", "--t-end", "inf"], ["--t-end = inf: must be finite"]),
    (["simulate", "--t-end", "0"], ["--t-end = 0.0", "(0, inf) s"]),
    (["simulate", "--rtol", "0"], ["--rtol = 0.0", "[1e-14, 1)"]),
    (["sweep", "--rtol", "1e-300"], ["--rtol = 1e-300", "[1e-14, 1)"]),
    (["basin", "--connect-timeout", "0"], ["--connect-timeout = 0.0", "(0, inf) s"]),
    # the third round of probes: each was a traceback, a hang, or a refusal after work
    (["sweep", "--procedures", "A", "--start", "2.9", "--stop", "1e308"],
     ["procedure A's grid", "inf points", "CRW_MAX_POINTS"]),
    (["sweep", "--procedures", "A", "--transient", "1e308"],
     ["--transient = 1e+308", "CRW_MAX_SECONDS"]),
    (["basin", "--transient", "1e308"], ["--transient = 1e+308", "CRW_MAX_SECONDS"]),
    (["hysteresis", "--range", "3", "4", "--transient", "1e6"],
     ["--transient = 1000000.0", "limit of 1e+05 seconds"]),
    (["hysteresis", "--range", "99", "101", "--step", "0.5"], ["f_c = 100.5", "[0, 100] Hz"]),
    (["orbit", "--set", "f_c=3", "--n", "10000000000"], ["n = 10000000000", "CRW_MAX_POINTS"]),
    (["continue", "--set", "f_c=3", "--stop", "4", "--m", "10000000000"],
     ["m = 10000000000", "CRW_MAX_POINTS"]),
    (["optimize", "--vary", "f_c=2:3", "--gait", "10000000000:1"],
     ["gait n = 10000000000", "CRW_MAX_POINTS"]),
    (["tongue", "--set", "f_c=3", "--range", "0.2", "0.3"],
     ["bounds = (0.2, 0.3): must contain phi = 0.07"]),
    (["animate", "--speed", "1e-9"], ["speed = 1e-09", "RGB frames", "CRW_MAX_BYTES"]),
    (["animate", "--t-end", "100", "--dpi", "1200"], ["dpi = 1200", "CRW_MAX_BYTES"]),
    # the fourth round: minutes of work, or a refusal that named the API's argument
    (["pareto", "--vary", "f_c=2:3", "--speed-min", "0.1"],
     ["speed_min = 0.1: the front bounds the speed itself"]),
    (["optimize", "--vary", "f_c=2:3", "--gait", "1:1000000000"],
     ["gait m = 1000000000: forcing periods", "CRW_MAX_POINTS"]),
    (["orbit", "--set", "f_c=3", "--m", "1000001"], ["--m = 1000001", "CRW_MAX_POINTS"]),
    (["plot"], ["--out = ", "no such folder"]),
    (["animate", "--t-end", "1e308", "--speed", "1e308"], ["inf RGB frames", "CRW_MAX_BYTES"]),
])
def test_a_bad_option_is_refused_by_name_before_any_work(argv, words, capsys, tmp_path):
    out = tmp_path / "out"
    argv = argv if argv[0] == "simulate" else [*argv, "--out", str(out)]
    refused(argv, capsys, f"crw {argv[0]}: ", *words)
    assert len(cli(argv, capsys)[1]) == 1                 # no progress line before it
    assert not out.exists()                               # nor any file


@pytest.mark.parametrize("variable, value, argv, words", [
    ("CRW_MAX_POINTS", "abc", ["basin", "--grid", "2", "2"],
     ["CRW_MAX_POINTS = 'abc': must be an integer in [1, inf)"]),
    ("CRW_MAX_BYTES", "-5", ["simulate", "--t-end", "1"], ["CRW_MAX_BYTES = '-5'"]),
    ("CRW_MAX_SECONDS", "inf", ["simulate", "--t-end", "1"], ["CRW_MAX_SECONDS = 'inf'"]),
    ("CRW_MAX_SECONDS", "10", ["basin", "--grid", "1", "1", "--transient", "20"],
     ["--transient = 20.0", "limit of 10 seconds"]),
    ("CRW_MAX_POINTS", "100", ["sweep", "--procedures", "A"],
     ["procedure A's grid", "101 points", "limit of 100 points"]),
])
def test_a_limit_s_variable_is_refused_by_name_and_read_when_it_is_used(variable, value, argv,
                                                                       words, capsys,
                                                                       monkeypatch, tmp_path):
    """Fourth round of probes: a value int() could not read was a traceback, and the
    procedures, made at import, were held to the limits then (a CRW_MAX_SECONDS below
    procedure A's 100 s, or a CRW_MAX_POINTS below its 101 points, broke `import`)."""
    monkeypatch.setenv(variable, value)
    refused([*argv, "--out", str(tmp_path / "out")], capsys, f"crw {argv[0]}: ", *words)
    assert not (tmp_path / "out").exists()


def test_the_package_imports_under_any_limit():
    import os
    import subprocess
    import sys
    env = dict(os.environ, CRW_MAX_SECONDS="10", CRW_MAX_POINTS="50")
    subprocess.run([sys.executable, "-c", "import crw_sym.cli"], env=env, check=True)


def test_a_bad_value_in_a_usage_error_is_status_2(capsys):
    refused(["basin", "--grid", "0", "3"], capsys, "--grid", "'0': must be an integer >= 1",
            status=2)


@pytest.mark.parametrize("address, words", [
    ("bogus", ["--scheduler = 'bogus'", "tcp://HOST:PORT"]),
    ("tcp://127.0.0.1:1", ["--scheduler = 'tcp://127.0.0.1:1'", "--connect-timeout = 1 s"]),
])
@pytest.mark.parametrize("command", [["basin", "--grid", "1", "1"], ["sweep", "--procedures",
                                                                        "A", "--step", "1"]])
def test_a_scheduler_that_cannot_be_reached_is_refused_after_the_timeout(address, words,
                                                                         command, capsys,
                                                                         tmp_path):
    pytest.importorskip("dask.distributed")
    refused([*command, "--scheduler", address, "--connect-timeout", "1", "--out",
             str(tmp_path)], capsys, *words)


def test_the_scheduler_is_named_as_one_to_trust(capsys):
    with pytest.raises(SystemExit):
        main(["basin", "--help"])
    assert "use only a scheduler you trust" in " ".join(capsys.readouterr().out.split())


def test_plot_of_a_folder_without_stores_says_so(capsys, tmp_path):
    refused(["plot", "--out", str(tmp_path)], capsys, f"--out = {str(tmp_path)!r}",
            "holds no store (A.sqlite, B.sqlite, P.sqlite)")
    assert list(tmp_path.iterdir()) == []


def test_verbose_shows_the_traceback_of_a_refusal(capsys):
    assert main(["simulate", "-v", "--set", "m_c=-1"]) == 1
    err = capsys.readouterr().err
    assert "Traceback" in err and err.strip().splitlines()[-1].startswith("crw simulate: m_c")
