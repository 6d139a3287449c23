"""The same study on a real Dask cluster (a scheduler and two worker processes on
localhost): identical results to the local run, and nothing lost when a worker dies."""

from __future__ import annotations

import os
import signal

import numpy as np
import pytest
from studies import stiffness_grid, write_study

from rotorbeam.study import load_study, run_in_process, run_study

distributed = pytest.importorskip(
    "distributed", reason="the Dask engine needs the extra rotorbeam[distributed]"
)


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        host="127.0.0.1",
        silence_logs=50,
    ) as cluster:
        yield cluster


def test_dask_results_equal_the_local_ones_and_a_killed_worker_loses_nothing(tmp_path, cluster):
    study = load_study(write_study(tmp_path, stiffness_grid("[5e7, 1e8, 2e8]", batch=1)))
    address = cluster.scheduler_address
    with distributed.Client(address, set_as_default=False) as client:
        pids = client.run(os.getpid)
    killed = []

    def kill_a_worker(done, total):
        # After the first batch is stored, kill one worker process outright: its task
        # is rescheduled by Dask (the nanny starts a new worker).
        if not killed:
            pid = next(iter(pids.values()))
            os.kill(pid, signal.SIGKILL)
            killed.append(pid)

    run = run_study(study, tmp_path / "dask", scheduler=address, on_batch=kill_a_worker)
    assert killed
    assert run.engine.kind == "dask" and run.engine.scheduler == address
    assert run.engine.workers == 2
    local = run_in_process(study)
    assert run.results.text["status"] == ("ok",) * 3
    for key, array in local.arrays.items():
        # Identical to the bit: the same calls on the same data, on another machine's
        # processes; the engine, the batch and the worker never change a number.
        assert np.array_equal(run.results.arrays[key], array, equal_nan=True), key
    assert run.results.text == local.text
