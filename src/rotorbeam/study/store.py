"""A study's results on disk, written as they arrive, and resumed after a crash.

The output folder holds:

* ``study.json``: the study's digest (:attr:`rotorbeam.study.spec.Study.digest`),
  its sample count and parameter names. A run into a folder holding another
  study's results is refused (nothing is mixed); the same study resumes.
* ``parts/part-*.json``: one file per finished batch, the records of its samples,
  each written to a temporary file and moved in place with ``os.replace``, so a
  part is either whole or absent whatever kills the run.
* ``results.csv`` and ``results.nc`` (with the extra ``rotorbeam[data]``): every
  sample, assembled from the parts every so often during the run and at its end.

A sample is done when a part holds its record (a failed sample too: it is not
retried; delete the folder to run again). Two parts with the same sample (a batch a
Dask worker finished twice) hold the same record: the first is kept.
"""

from __future__ import annotations

import json
import uuid
import warnings
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np

from rotorbeam.errors import RotorbeamError, RotorbeamWarning
from rotorbeam.files import atomic_write
from rotorbeam.study.results import StudyResults, collect_records
from rotorbeam.study.spec import Study

__all__ = ["Store", "xarray_available"]

MANIFEST = "study.json"
PARTS = "parts"


def xarray_available() -> bool:
    """Whether xarray (the extra ``rotorbeam[data]``) can be imported."""
    try:
        import xarray  # noqa: F401
    except ImportError:
        return False
    return True


def _write_json(path: Path, document: Any) -> None:
    def dump(temporary: Path) -> None:
        with temporary.open("w", encoding="utf-8") as stream:
            json.dump(document, stream)

    atomic_write(path, dump, sync=True)


class Store:
    """The output folder of one study.

    Parameters
    ----------
    folder : str or Path
        Created if missing.
    study : Study
    n_samples : int
        The study's sample count.

    Raises
    ------
    RotorbeamError
        If the folder holds the results of a different study (another digest).
    """

    def __init__(self, folder: str | Path, study: Study, n_samples: int) -> None:
        self.folder = Path(folder)
        self.study = study
        self.parts = self.folder / PARTS
        try:
            self.parts.mkdir(parents=True, exist_ok=True)
        except OSError as error:
            raise RotorbeamError(
                f"{self.folder}: cannot create the output folder ({error.strerror})"
            ) from None
        manifest = self.folder / MANIFEST
        mine = {
            "digest": study.digest,
            "samples": int(n_samples),
            "parameters": list(study.names),
            "study": str(study.source),
            "model": str(study.model_path),
        }
        if manifest.exists():
            try:
                theirs = json.loads(manifest.read_text(encoding="utf-8"))
            except (OSError, ValueError):
                theirs = {}
            if theirs.get("digest") != study.digest:
                raise RotorbeamError(
                    f"{self.folder}: holds the results of a different study (or the study "
                    "or model file changed since): nothing is mixed; give another -o folder "
                    f"or delete this one (its study: {theirs.get('study', 'unknown')})"
                )
        else:
            _write_json(manifest, mine)
        self._csv_warned = False

    def records(self) -> dict[int, dict[str, Any]]:
        """Every stored sample record, by sample index (unreadable part files skipped:
        a part is moved in whole, so only a stray file can be unreadable)."""
        found: dict[int, dict[str, Any]] = {}
        for path in sorted(self.parts.glob("part-*.json")):
            try:
                records = json.loads(path.read_text(encoding="utf-8"))
            except (OSError, ValueError):
                continue
            for record in records:
                found.setdefault(int(record["sample"]), record)
        return found

    def done(self) -> set[int]:
        """The indices of the samples already on disk."""
        return set(self.records())

    def write_part(self, records: Iterable[dict[str, Any]]) -> Path:
        """Store one finished batch atomically; returns its file."""
        records = list(records)
        first = min((r["sample"] for r in records), default=0)
        path = self.parts / f"part-{first:08d}-{uuid.uuid4().hex[:12]}.json"
        _write_json(path, records)
        return path

    def assemble(self, values: np.ndarray) -> StudyResults:
        """Write ``results.csv`` (and ``results.nc`` if xarray is importable) from the
        parts; returns the results (not yet run samples are ``pending``).

        Warns
        -----
        RotorbeamWarning
            Once per store, when xarray is missing and only the CSV is written.
        """
        results = collect_records(self.study, values, self.records())
        results.write_csv(self.folder / "results.csv")
        if xarray_available():
            results.write_netcdf(self.folder / "results.nc")
        elif not self._csv_warned:
            self._csv_warned = True
            warnings.warn(
                "results.nc not written: it needs xarray (pip install 'rotorbeam[data]'); "
                "results.csv holds the same numbers",
                RotorbeamWarning,
                stacklevel=2,
            )
        return results
