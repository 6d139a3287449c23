"""Write the report folder: ``index.html``, ``figures/`` and ``data/``.

Drawing the figures (PNG and SVG) takes several times as long as the analyses. On a
machine with more than one core :func:`build_report` starts a pool of drawing
processes, one a core, before the analyses run: they import and warm up matplotlib
meanwhile (:mod:`rotorbeam.report._worker`, through a fork server where the platform
has one), then draw the figures, the costliest first, while this process writes the
data files and the page. Every figure is drawn whole by one process, so the files
are the same, byte for byte, however many processes drew them.
"""

from __future__ import annotations

import os
import pickle
import threading
import warnings
from collections.abc import Sequence
from concurrent.futures import Executor, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path

from rotorbeam.errors import RotorbeamError
from rotorbeam.files import atomic_write
from rotorbeam.model import Rotor
from rotorbeam.plotting import FORMATS
from rotorbeam.report.analyses import DEFAULT_OPTIONS, collect
from rotorbeam.report.data import text_writer, write_data
from rotorbeam.report.figures import figure_specs, render
from rotorbeam.report.html import render_html
from rotorbeam.report.records import Progress, ReportData
from rotorbeam.report_options import ReportOptions

__all__ = ["build_report", "write_report"]
#: Every figure key the report can have (stale files of these are removed).
_ALL_FIGURES = (
    "rotor",
    "bearing_coefficients",
    "campbell",
    "stability",
    "bode_disks",
    "bode_bearings",
    "response_db",
    "polar",
    "orbits",
    "shaft_response",
    "mode_shapes",
    "stresses",
    "api684_map",
    "api684_level1",
    "pedestal_response",
    "sensitivity",
    "interference",
)
_OPTIONAL_DATA = (
    "operating_response.csv",
    "disks.csv",
    "orbits.csv",
    "interference.csv",
    "torsion.csv",
    "magnetic_bearings.csv",
    "torsional.csv",
    "torsional_interference.csv",
    "pedestals.csv",
)


#: Most drawing processes started (each is sent the data: megabytes).
MAX_WORKERS = 4


def _draw(payload: bytes, key: str, folder: Path, formats: Sequence[str]):
    """Draw one figure (in a drawing process) of the pickled :class:`ReportData`;
    returns the files and the warnings."""
    data = pickle.loads(payload)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        paths = render(data, key, folder, formats)
    return paths, [(w.category, str(w.message)) for w in caught]


def _warm() -> None:
    """Import (and warm up) what drawing needs, while the parent runs the analyses."""
    # Inside on purpose: importing the module draws a warm-up figure and freezes the
    # garbage collector (rotorbeam.report._worker), which only drawing processes may do.
    import rotorbeam.report._worker  # noqa: F401


def write_report(
    data: ReportData,
    folder: str | Path,
    *,
    formats: Sequence[str] = FORMATS,
    progress: Progress | None = None,
    executor: Executor | None = None,
    progress_start: float = 0.0,
) -> Path:
    """Write the report of ``data`` into ``folder``.

    Parameters
    ----------
    data : ReportData
        From :func:`rotorbeam.report.collect`.
    folder : str or Path
        Created if needed; the report's own files in it are replaced.
    formats : sequence of str
        Figure formats; the page shows the PNG.
    progress : callable, optional
        ``progress(label, fraction)``, from ``progress_start`` to 1.
    executor : Executor, optional
        A process pool that draws the figures (this process then draws none).

    Returns
    -------
    Path
        ``folder/index.html``.
    """
    if "png" not in formats or not set(formats) <= {"png", "svg", "pdf"}:
        raise RotorbeamError(
            f"formats = {list(formats)!r}: the page shows PNG figures, so give 'png', "
            "optionally with 'svg' and 'pdf'"
        )
    folder = Path(folder)
    figures = folder / "figures"
    figures.mkdir(parents=True, exist_ok=True)
    specs = figure_specs(data)
    # The pool draws the costliest first (the last to start is then a short one).
    futures = {}
    if executor is not None:
        # Pickled once (the paper rotor's results are 7 MB, 20 ms to pickle), not once
        # a figure.
        payload = pickle.dumps(data, protocol=pickle.HIGHEST_PROTOCOL)
        try:
            futures = {
                spec.key: executor.submit(_draw, payload, spec.key, figures, formats)
                for spec in sorted(specs, key=lambda spec: -spec.cost)
            }
        except (RuntimeError, BrokenProcessPool):  # pragma: no cover - no workers started
            futures = {}  # drawn here
    steps, done = len(specs) + 2, 0

    def advance(label: str) -> None:
        nonlocal done
        done += 1
        if progress is not None:
            progress(label, progress_start + (1 - progress_start) * done / steps)

    written = set(write_data(data, folder / "data"))
    advance("data files")
    page = render_html(data, specs, formats)  # written once the figures are there
    for spec in specs:
        future = futures.get(spec.key)
        if future is None:
            render(data, spec.key, figures, formats)
        else:
            _, caught = future.result()
            for category, message in caught:  # the drawing process's warnings, here
                warnings.warn(message, category, stacklevel=2)
        advance(f"figure {spec.key}")
    index = atomic_write(folder / "index.html", text_writer(page))
    drawn = {s.key for s in specs}
    for key in _ALL_FIGURES:  # what an earlier report left that this one did not draw
        for fmt in ("png", "svg", "pdf"):
            if key not in drawn or fmt not in formats:
                (figures / f"{key}.{fmt}").unlink(missing_ok=True)
    for name in _OPTIONAL_DATA:
        if name not in written:
            (folder / "data" / name).unlink(missing_ok=True)
    advance("page")
    return index


def _cores() -> int:
    """The cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def _pool() -> Executor | None:
    """The drawing processes, one a core (at most :data:`MAX_WORKERS`), started now;
    None on a single core."""
    workers = min(_cores(), MAX_WORKERS)
    if workers < 2:
        return None
    try:
        import multiprocessing

        if "forkserver" in multiprocessing.get_all_start_methods():
            # The fork server imports and warms up the drawing code once; every worker
            # is forked from it ready to draw. (It does not fork this process, whose
            # analyses run threads.)
            server = multiprocessing.get_context("forkserver")
            server.set_forkserver_preload(["rotorbeam.report._worker"])
            context: multiprocessing.context.BaseContext = server
        else:  # pragma: no cover - Windows
            context = multiprocessing.get_context("spawn")
        executor = ProcessPoolExecutor(workers, mp_context=context)
    except (OSError, NotImplementedError, ImportError):  # pragma: no cover - platform
        return None
    # Starting a worker waits until the fork server has imported and warmed up the
    # drawing code (about a second): in a thread, while this one runs the analyses.
    threading.Thread(target=_start, args=(executor, workers), daemon=True).start()
    return executor


def _start(executor: Executor, workers: int) -> None:
    """Start the pool's workers (in a thread of :func:`_pool`)."""
    try:
        for _ in range(workers):
            executor.submit(_warm)
    except (OSError, RuntimeError, BrokenProcessPool):  # pragma: no cover - platform
        pass  # the pool is broken: write_report draws the figures itself


def build_report(
    rotor: Rotor,
    folder: str | Path,
    *,
    options: ReportOptions = DEFAULT_OPTIONS,
    source: str = "",
    formats: Sequence[str] = FORMATS,
    progress: Progress | None = None,
    parallel: bool = False,
) -> tuple[ReportData, Path]:
    """Analyse ``rotor`` and write its report: the one call behind ``rotorbeam report``.

    Parameters
    ----------
    rotor : Rotor
        The rotor.
    folder : str or Path
        Where to write ``index.html``, ``figures/`` and ``data/``.
    options : ReportOptions
        What to analyse and the units to show (a model file's ``[analysis]`` table and
        ``[[frf]]`` entries: ``rotorbeam.read_model(path).options``); the defaults if
        not given.
    source : str
        The model file, for the title.
    formats : sequence of str
        Figure formats.
    progress : callable, optional
        ``progress(label, fraction)``.
    parallel : bool
        Draw the figures in a pool of processes, one a core (when the machine has
        more than one), started before the analyses so that their start overlaps
        them. They are started with :mod:`multiprocessing`'s "forkserver" method
        (preloading :mod:`rotorbeam.report._worker`), or "spawn" where there is no
        fork server: a script that asks for it must guard its main code with
        ``if __name__ == "__main__":``. ``rotorbeam report`` does. The fork server
        (multiprocessing's one per interpreter, its preload set to that module) stays,
        idle, until the interpreter exits.

    Returns
    -------
    (ReportData, Path)
        The results and the page.
    """
    executor = _pool() if parallel else None
    try:
        data = collect(rotor, options, source=source, progress=progress, progress_end=0.55)
        index = write_report(
            data,
            folder,
            formats=formats,
            progress=progress,
            executor=executor,
            progress_start=0.55,
        )
    finally:
        if executor is not None:
            executor.shutdown(wait=True, cancel_futures=True)
    return data, index
