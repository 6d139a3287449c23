"""Running a study: batches of samples on local processes or on a Dask cluster.

The samples (:func:`rotorbeam.study.sampling.samples`) not yet on disk are cut into
batches of consecutive samples (one task is a batch: the cost of a task is spread
over many samples), and each batch runs :func:`run_batch` somewhere:

* **local** (the default): ``concurrent.futures.ProcessPoolExecutor`` with
  ``workers`` processes (default: the cores this process may use), started with
  ``spawn``; nothing beyond the core package is needed.
* **dask**: ``scheduler`` is the address of an existing Dask cluster (``dask
  scheduler`` / ``dask worker``, or any ``distributed.Client`` address); the same
  batches are submitted as tasks (``retries = 2``; a task whose worker dies is
  rescheduled by Dask itself). Needs the extra ``rotorbeam[distributed]``, imported
  only then.

Each worker runs with one BLAS thread (threadpoolctl) and ``ROTORBEAM_THREADS=1``:
the parallelism is over samples, and threads inside a sample would only fight over
the same cores. The results do not depend on the engine, the number of workers or
the batch size (each sample's analyses are the same calls on the same data, and
rotorbeam's own threading splits work the same way for any thread count), which
tests/study/test_dask.py checks to the bit.

Every finished batch is stored at once (:class:`rotorbeam.study.store.Store`),
``results.csv`` / ``results.nc`` are assembled from the stored parts every
:data:`ASSEMBLE_EVERY` seconds and at the end (also when the run is interrupted),
and a run restarted with the same study and folder skips the samples on disk.
"""

from __future__ import annotations

import math
import os
import sys
import time
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from rotorbeam._parallel import thread_count
from rotorbeam.errors import RotorbeamError
from rotorbeam.progress import Progress
from rotorbeam.study.evaluate import evaluate_sample
from rotorbeam.study.results import StudyResults, collect_records
from rotorbeam.study.sampling import samples
from rotorbeam.study.spec import Study
from rotorbeam.study.store import Store

__all__ = ["ASSEMBLE_EVERY", "Engine", "StudyRun", "batches", "run_batch", "run_study"]

#: Seconds between two assemblies of results.csv / results.nc during a run.
ASSEMBLE_EVERY = 30.0
#: Seconds to wait for a Dask scheduler to answer.
CONNECT_TIMEOUT = 30.0
#: Most samples in one automatic batch.
MAX_BATCH = 32
#: Automatic batches per worker (several, so that the workers finish together).
BATCHES_PER_WORKER = 4


@dataclass(frozen=True)
class Engine:
    """Where a study ran: ``kind`` (``"local"`` or ``"dask"``), ``workers`` (processes
    or Dask workers) and ``scheduler`` (the Dask address, None locally)."""

    kind: str
    workers: int
    scheduler: str | None = None


@dataclass(frozen=True)
class StudyRun:
    """The outcome of :func:`run_study`.

    Attributes
    ----------
    results : StudyResults
        Every sample.
    engine : Engine
    folder : Path
        The output folder.
    resumed : int
        Samples found on disk and not run again.
    seconds : float
        Wall time of this run, s.
    """

    results: StudyResults
    engine: Engine
    folder: Path
    resumed: int
    seconds: float


def _configure_worker() -> None:
    """One BLAS thread and ``ROTORBEAM_THREADS=1`` in this (worker) process."""
    os.environ["ROTORBEAM_THREADS"] = "1"
    for name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[name] = "1"
    from threadpoolctl import threadpool_limits

    threadpool_limits(limits=1)


def run_batch(
    study: Study, indices: list[int], values: list[list[float]], *, configure: bool = False
) -> list[dict[str, Any]]:
    """The records of a batch of samples (the unit of work of every engine).

    Parameters
    ----------
    study : Study
    indices : list of int
        The samples' numbers, from 0.
    values : list of list of float
        Their parameter values, SI.
    configure : bool
        Set this process up as a worker first (one BLAS thread): for Dask workers,
        which are not started by rotorbeam.

    Returns
    -------
    list of dict
        :func:`rotorbeam.study.evaluate.evaluate_sample`'s records, in order.
    """
    if configure:
        _configure_worker()
    return [evaluate_sample(study, i, v) for i, v in zip(indices, values, strict=True)]


def batches(indices: list[int], *, workers: int, size: int | None = None) -> list[list[int]]:
    """``indices`` cut into consecutive batches (``size`` each, else about
    :data:`BATCHES_PER_WORKER` per worker, at most :data:`MAX_BATCH` samples)."""
    if not indices:
        return []
    if size is None:
        size = max(1, min(MAX_BATCH, math.ceil(len(indices) / (BATCHES_PER_WORKER * workers))))
    return [indices[i : i + size] for i in range(0, len(indices), size)]


def _workers(workers: int | None) -> int:
    if workers is None:
        try:
            return max(1, len(os.sched_getaffinity(0)))
        except AttributeError:
            return thread_count()
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise RotorbeamError(f"--workers {workers!r}: must be a whole number >= 1")
    return workers


class _Sink:
    """Stores finished batches, shows progress, assembles now and then."""

    def __init__(
        self,
        store: Store,
        values: np.ndarray,
        progress: Progress,
        on_batch: Callable[[int, int], None] | None,
        total: int,
    ) -> None:
        self.store, self.values, self.progress = store, values, progress
        self.on_batch, self.total = on_batch, total
        self.last = time.monotonic()

    def take(self, records: list[dict[str, Any]], done: int) -> None:
        self.store.write_part(records)
        self.progress.advance(len(records))
        if time.monotonic() - self.last > ASSEMBLE_EVERY:
            self.store.assemble(self.values)
            self.last = time.monotonic()
        if self.on_batch is not None:
            self.on_batch(done, self.total)


def _run_local(study, todo, values, workers, sink) -> None:
    import multiprocessing

    context = multiprocessing.get_context("spawn")
    done = sink.total - sum(len(b) for b in todo)
    with ProcessPoolExecutor(
        max_workers=workers, mp_context=context, initializer=_configure_worker
    ) as pool:
        pending = {pool.submit(run_batch, study, batch, values[batch].tolist()) for batch in todo}
        try:
            while pending:
                finished, pending = wait(pending, return_when=FIRST_COMPLETED)
                # The good batches first: one that failed must not lose the others.
                for future in sorted(finished, key=lambda f: f.exception() is not None):
                    try:
                        records = future.result()
                    except BrokenProcessPool:
                        raise RotorbeamError(
                            "a worker process died (killed, or out of memory); the finished "
                            "batches are stored: rerun the same command to resume (a script "
                            "that runs a study must guard it with if __name__ == '__main__':, "
                            "the workers are spawned)"
                        ) from None
                    done += len(records)
                    sink.take(records, done)
        except BaseException:
            for future in pending:
                future.cancel()
            raise


def _distributed(scheduler: str):
    """Dask's ``Client`` and ``as_completed`` (the extra rotorbeam[distributed])."""
    try:
        from distributed import Client, as_completed
    except ImportError:
        raise RotorbeamError(
            f"--scheduler {scheduler}: running on a Dask cluster needs the extra "
            "rotorbeam[distributed] (pip install 'rotorbeam[distributed]')"
        ) from None
    return Client, as_completed


def _run_dask(study, remaining, values, scheduler, sink) -> int:
    Client, as_completed = _distributed(scheduler)
    try:
        client = Client(scheduler, timeout=CONNECT_TIMEOUT, set_as_default=False)
    except (OSError, TimeoutError) as error:
        raise RotorbeamError(
            f"--scheduler {scheduler}: cannot reach the Dask scheduler ({error})"
        ) from None
    with client:
        workers = len(client.scheduler_info().get("workers", {}))
        todo = batches(remaining, workers=max(1, workers), size=study.sampling.batch)
        done = sink.total - len(remaining)
        futures = [
            client.submit(
                run_batch,
                study,
                batch,
                values[batch].tolist(),
                configure=True,
                pure=False,
                retries=2,
                key=f"rotorbeam-study-{study.digest[:12]}-{batch[0]}-{time.time_ns()}",
            )
            for batch in todo
        ]
        try:
            for future in as_completed(futures, loop=client.loop):
                records = future.result()
                done += len(records)
                sink.take(records, done)
        except BaseException:
            client.cancel(futures)
            raise
    return workers


def run_study(
    study: Study,
    folder: str | Path,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: bool | None = None,
    on_batch: Callable[[int, int], None] | None = None,
) -> StudyRun:
    """Run (or resume) a study into ``folder``.

    Parameters
    ----------
    study : Study
        From :func:`rotorbeam.study.load_study`.
    folder : str or Path
        Output folder: ``study.json``, ``parts/``, ``results.csv``, ``results.nc``.
    workers : int, optional
        Local processes (default: the cores available); ignored with ``scheduler``.
    scheduler : str, optional
        Address of a Dask scheduler (``tcp://host:8786``): run there instead.
    progress : bool, optional
        Show the progress line on stderr (default: when stderr is a terminal).
    on_batch : callable, optional
        Called as ``on_batch(done, total)`` after each batch is stored; an exception
        it raises stops the run (what is stored stays, and a rerun resumes).

    Returns
    -------
    StudyRun

    Raises
    ------
    RotorbeamError
        For a folder holding another study, bad ``workers``, or no Dask.
    """
    start = time.perf_counter()
    values = samples(study)
    total = values.shape[0]
    # Bad options are refused before the folder is made.
    engine = Engine("local", _workers(workers)) if scheduler is None else None
    if scheduler is not None:
        _distributed(str(scheduler))
    store = Store(folder, study, total)
    done = store.done()
    remaining = [i for i in range(total) if i not in done]
    with Progress(total, "study samples", stream=sys.stderr, enabled=progress) as bar:
        bar.advance(len(done))
        sink = _Sink(store, values, bar, on_batch, total)
        try:
            if engine is not None:
                todo = batches(remaining, workers=engine.workers, size=study.sampling.batch)
                if todo:
                    _run_local(study, todo, values, engine.workers, sink)
            elif remaining:
                count = _run_dask(study, remaining, values, str(scheduler), sink)
                engine = Engine("dask", count, str(scheduler))
            else:
                engine = Engine("dask", 0, str(scheduler))
        finally:
            results = store.assemble(values)
    return StudyRun(
        results=results,
        engine=engine,
        folder=Path(folder),
        resumed=len(done),
        seconds=time.perf_counter() - start,
    )


def run_in_process(study: Study) -> StudyResults:
    """Every sample evaluated here, one after the other, nothing stored (for tests and
    small studies in a notebook)."""

    values = samples(study)
    records = {i: evaluate_sample(study, i, v) for i, v in enumerate(values)}
    return collect_records(study, values, records)
