"""Table sweeps on other executors write the same rows as a serial run: a thread pool, and a
dask.distributed cluster (``distributed.LocalCluster`` on loopback, 2 worker processes of
one thread each) both from Python (``client.get_executor()``) and through ``slump table
--scheduler tcp://HOST:PORT``.

Expected values: the rows of one in-process continuation run over the whole grid
(``compute_chunk``), digit for digit; the chunks of the parallel runs are cold-started
continuation runs over parts of the grid, whose roots agree to all printed digits.
"""

import concurrent.futures
import json

import mpmath
import pytest
from slump.series.app.cli import main
from slump.series.app.table import TableSpec, build_table, compute_chunk, read_rows

SPEC = TableSpec("1.45", "1.75", 6, 3, 30)
TRIALS = 6
KEYS = ("sf", "n", "lambda_re", "lambda_im", "lambda_error", "C_re", "C_im", "C_error",
        "Cprime_re", "Cprime_im", "Cprime_error")


def _values(rows):
    return sorted(tuple(r[k] for k in KEYS) for r in rows)


@pytest.fixture(scope="module")
def serial():
    rows, _ = compute_chunk(SPEC.grid(), SPEC.n, SPEC.dps)
    return _values(rows)


def compute_rows_by_point():
    """The serial rows of one-point chunks (cold starts, as the thread-pool sweep makes)."""
    return [row for sf in SPEC.grid() for row in compute_chunk([sf], SPEC.n, SPEC.dps)[0]]


def test_thread_pool_sweep_equals_serial(tmp_path, serial):
    """ThreadPoolExecutor(2), chunks of one point (six runs overlapping in pairs), six
    sweeps: each gives the same digits as the serial run and leaves the global mpmath
    precision untouched (several sweeps, because a race shows only in some of them)."""
    try:
        for trial in range(TRIALS):
            with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
                rows = build_table(SPEC, tmp_path / f"t{trial}.csv", executor=pool,
                                   chunk_size=1).rows
            assert (mpmath.mp.dps, mpmath.mp.prec) == (15, 53), trial
            assert _values(rows) == _values(compute_rows_by_point()), trial
    finally:
        mpmath.mp.dps = 15  # keep the leak (the failure above) out of the other tests


@pytest.fixture(scope="module")
def cluster():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None) as c:
        with distributed.Client(c) as client:
            yield c, client


def test_dask_executor_equals_serial(tmp_path, cluster, serial):
    """``build_table(executor=client.get_executor())`` on the LocalCluster."""
    _, client = cluster
    rows = build_table(SPEC, tmp_path / "t.csv", executor=client.get_executor(),
                       chunk_size=2).rows
    assert _values(rows) == serial


def test_cli_scheduler_writes_the_same_file(tmp_path, cluster, serial, capsys):
    """``slump table --scheduler tcp://127.0.0.1:PORT`` writes the serial rows, resumable:
    a second run finds every point done."""
    c, _ = cluster
    out = tmp_path / "t.csv"
    argv = ["table", "--sf-from", "1.45", "--sf-to", "1.75", "--points", "6", "--n", "3",
            "--dps", "30", "--chunk-size", "2", "--out", str(out), "--quiet", "--json",
            "--scheduler", c.scheduler_address]
    assert main(argv) == 0
    assert json.loads(capsys.readouterr().out)["result"]["points_computed"] == 6
    assert _values(read_rows(out)) == serial
    assert main(argv) == 0
    assert json.loads(capsys.readouterr().out)["result"]["points_resumed"] == 6


#: a table built by the default local pool from a parent that runs another thread
#: (Python >= 3.12 warns when a threaded process forks; os.fork reports the warning but
#: never raises it, so it is looked for in stderr).
THREADED_PARENT = """
import threading
stop = threading.Event()
threading.Thread(target=stop.wait, daemon=True).start()
import slump
rows = slump.table("1.45", "1.6", 4, n=2, dps=15)
stop.set()
print(len(rows))
"""


def test_local_pool_never_forks_the_parent():
    """The local workers start by forkserver or spawn (no fork of the parent: deprecated
    in threaded processes from Python 3.12, absent on Windows), and a table built from a
    threaded parent, every DeprecationWarning shown, has every row (4 points x 2) and no
    warning."""
    import os
    import subprocess
    import sys

    from slump.series.app.table import WorkerPool, start_method

    assert start_method() in ("forkserver", "spawn")
    pool = WorkerPool(1)
    try:
        assert pool._mp_context.get_start_method() == start_method()
    finally:
        pool.shutdown()
    env = {**os.environ, "PYTHONWARNINGS": "always::DeprecationWarning"}
    run = subprocess.run([sys.executable, "-c", THREADED_PARENT], capture_output=True,
                         text=True, timeout=240, env=env, cwd="/")
    assert run.returncode == 0 and run.stdout.strip() == "8", run.stderr
    assert "Warning" not in run.stderr, run.stderr
