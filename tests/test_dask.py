"""A real dask LocalCluster runs sweeps and basins with results identical to the local run."""
import numpy as np
import pytest

from crw_sym import Params
from crw_sym.gait.basins import basin
from crw_sym.io.store import Store
from crw_sym.sweep.engine import run_sweep
from crw_sym.sweep.procedures import procedure
from crw_sym.util.executors import SchedulerError

distributed = pytest.importorskip("dask.distributed")

SMALL = procedure("A", start=2.8, stop=3.2, step=0.1, t_transient=20.0, n_steps=5)


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        yield cluster


@pytest.fixture(scope="module")
def executor(cluster):
    with distributed.Client(cluster) as client:
        yield client.get_executor()


def test_crw_sweep_runs_on_a_scheduler_address(tmp_path, cluster):
    from crw_sym.cli import main
    grid = ["--procedures", "A", "--start", "2.9", "--stop", "3.1", "--step", "0.1",
            "--transient", "20", "--steps", "5", "--masses", "1.0", "--quiet", "--no-figures"]
    main(["sweep", *grid, "--out", str(tmp_path / "local")])
    main(["sweep", *grid, "--out", str(tmp_path / "dask"), "--scheduler",
          cluster.scheduler_address])
    assert (tmp_path / "local" / "A.csv").read_bytes() == (tmp_path / "dask" / "A.csv").read_bytes()


def test_a_sweep_on_a_dask_cluster_equals_the_local_sweep(tmp_path, executor):
    run_sweep(SMALL, tmp_path / "local.sqlite", masses=(0.5, 1.0), progress=False)
    run_sweep(SMALL, tmp_path / "dask.sqlite", masses=(0.5, 1.0), executor=executor,
              batch_size=2, progress=False)
    with Store(tmp_path / "local.sqlite") as a, Store(tmp_path / "dask.sqlite") as b:
        assert a.runs() == b.runs() and a.steps() == b.steps()


def test_a_basin_on_a_dask_cluster_equals_the_local_basin(executor):
    grid = (np.linspace(3.0, 5.0, 4), np.linspace(0, 2 * np.pi, 5, endpoint=False))
    p = Params(f_c=1.9)
    local = basin(p, *grid, t_transient=20.0, n_steps=5, progress=False)
    remote = basin(p, *grid, t_transient=20.0, n_steps=5, executor=executor, batch_size=3,
                   progress=False)
    np.testing.assert_array_equal(local.labels, remote.labels)
    np.testing.assert_array_equal(local.impact_phase, remote.impact_phase)
    kinds = set(local.labels.ravel())
    assert "fell_backward" in kinds and any(":" in k for k in kinds)     # both outcomes


SWEEP = ["sweep", "-q", "--no-figures", "--procedures", "A", "--start", "2.0", "--stop", "3.4",
         "--step", "0.05", "--transient", "20", "--steps", "5", "--masses", "1.0"]

#: A sweep long enough (700 runs of 55 s) that the cluster is lost while it is under way,
#: however fast the kernel: the test stops the cluster at its first stored run.
LONG_SWEEP = [*SWEEP[:SWEEP.index("--step")], "--step", "0.002", "--transient", "50",
              *SWEEP[SWEEP.index("--steps"):]]


def test_a_scheduler_without_workers_times_out_with_a_message(tmp_path, capsys):
    from crw_sym.cli import main
    with distributed.LocalCluster(n_workers=0, processes=False,
                                  dashboard_address=None) as empty:
        status = main([*SWEEP, "--out", str(tmp_path), "--scheduler", empty.scheduler_address,
                       "--connect-timeout", "1"])
    line = capsys.readouterr().err.strip().splitlines()[-1]
    assert status == 1 and "has no worker after --connect-timeout = 1 s" in line
    assert len(line) <= 200 and not (tmp_path / "A.sqlite").exists()


def test_a_scheduler_lost_mid_sweep_ends_in_one_line_and_the_sweep_resumes(tmp_path):
    """The cluster closed under a running `crw sweep --scheduler`: exit 1, one line, and
    the store, whole, resumes locally to what a local sweep gives."""
    import subprocess
    import sys
    import time

    from crw_sym.cli import main
    store = tmp_path / "A.sqlite"
    cluster = distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                       dashboard_address=None)
    try:
        sweep = subprocess.Popen([sys.executable, "-m", "crw_sym.cli", *LONG_SWEEP,
                                  "--workers", "1",
                                  "--out", str(tmp_path), "--scheduler",
                                  cluster.scheduler_address, "--connect-timeout", "3"],
                                 stderr=subprocess.PIPE, text=True)
        deadline = time.monotonic() + 15
        while time.monotonic() < deadline and sweep.poll() is None:
            if store.exists():
                with Store(store) as s:
                    if s.runs():
                        break
            time.sleep(0.2)
    finally:
        cluster.close()
    err = sweep.communicate(timeout=30)[1].strip().splitlines()
    assert sweep.returncode == 1, err
    assert "scheduler" in err[-1] and len(err[-1]) <= 200 and "Traceback" not in "".join(err)
    assert main([*LONG_SWEEP, "--out", str(tmp_path)]) == 0
    main([*LONG_SWEEP, "--out", str(tmp_path / "local")])
    with Store(store, verify="full") as a, Store(tmp_path / "local" / "A.sqlite") as b:
        assert a.runs() == b.runs()


@pytest.mark.parametrize("status, raised", [("running", ValueError),
                                            ("connecting", SchedulerError),
                                            ("closed", SchedulerError)])
def test_a_batch_failing_once_its_client_lost_the_scheduler_is_the_scheduler_lost(status,
                                                                                   raised):
    """As the client loses the scheduler it cancels its futures; one finished just then can
    come back as any error (distributed's executor unpacks the batch's result as an
    exception triple: "too many values to unpack (expected 3)", seen once under load).
    Such an error while the client no longer runs is the scheduler lost; with the client
    running, the batch's own error stands."""
    from concurrent.futures import Future
    from types import SimpleNamespace

    from crw_sym.util import executors
    future = Future()
    future.set_exception(ValueError("too many values to unpack (expected 3)"))
    executor = SimpleNamespace(_client=SimpleNamespace(status=status))
    with pytest.raises(raised):
        executors._result(future, executor)
    with pytest.raises(ValueError):
        executors._result(future, None)


def test_a_batch_failing_in_distributed_s_own_code_is_the_scheduler_lost_while_running():
    """The future of a lost scheduler ends neither finished nor cancelled; distributed's
    executor (cfexecutor._cascade_future) then unpacks its result as an exception triple
    and raises there, at times while the client's status still says "running" (seen once
    in a fresh-clone CI run). An error whose innermost frame is distributed's is the
    scheduler lost; the batch's own error, raised in its code, stands."""
    from concurrent.futures import Future
    from types import SimpleNamespace

    import distributed.cfexecutor

    from crw_sym.util import executors
    executor = SimpleNamespace(_client=SimpleNamespace(status="running"))
    unpack = {}
    exec(compile("def cascade(result):\n    typ, exc, tb = result\n",  # noqa: S102
                 distributed.cfexecutor.__file__, "exec"), unpack)
    for raise_it, raised in ((lambda: unpack["cascade"]((1, 2, 3, 4)), SchedulerError),
                             (lambda: int("x"), ValueError)):
        future = Future()
        try:
            raise_it()
        except ValueError as error:
            future.set_exception(error)
        with pytest.raises(raised):
            executors._result(future, executor)
