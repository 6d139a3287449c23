"""Design studies: parameter sweeps and Monte Carlo over a model file.

A study file names a model file, the fields to vary (``bearings[*].k``), their grid
values or distributions, the sampling and the outputs (``docs/studies.md``). The
pipeline: :func:`load_study` (validate, probe the loader per parameter) ->
:func:`samples` -> :func:`run_study` (batches on local processes or a Dask cluster,
each batch stored as it finishes, resumable) -> :class:`StudyResults` (CSV, netCDF,
JSON) -> :func:`write_study_report` (``index.html`` with figures).

>>> from rotorbeam.study import load_study, run_study  # doctest: +SKIP
>>> run = run_study(load_study("examples/study_bearing_stiffness.toml"), "out")  # doctest: +SKIP
"""

from rotorbeam.study.evaluate import evaluate_sample, variant
from rotorbeam.study.report import write_study_report
from rotorbeam.study.results import StudyResults
from rotorbeam.study.run import Engine, StudyRun, run_in_process, run_study
from rotorbeam.study.sampling import sample_count, samples
from rotorbeam.study.spec import Study, load_study, parse_study

__all__ = [
    "Engine",
    "Study",
    "StudyResults",
    "StudyRun",
    "evaluate_sample",
    "load_study",
    "parse_study",
    "run_in_process",
    "run_study",
    "sample_count",
    "samples",
    "variant",
    "write_study_report",
]
