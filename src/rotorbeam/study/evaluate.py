"""One sample of a study: build the variant with the loader, run the analyses, keep numbers.

Every sample goes through the same public calls as a single model does, so its
numbers are those of the single-model analysis of the same variant, to the bit:

* **critical speeds**: :func:`rotorbeam.critical_speeds` with ``count =
  outputs.critical_speeds`` and the default method (damped for damped bearings:
  with their log decrements; undamped otherwise: log decrements are then missing);
* **peak response**: :func:`rotorbeam.resonance_peaks` (the library's one peak
  reader: the sampled sweep, then the exact maximum near each damped critical speed)
  at ``outputs.at`` (default: the variant's first disk), on a sweep of
  ``outputs.peak_points`` speeds over the model's ``[analysis] speed_range``, else
  from 0 to 1.25 times the machine's trip speed, else to 1.25 times the highest
  forward critical speed; the peak response is the largest of those peaks' amplitudes (semi-major
  axis of the orbit, 0-peak, m) and the peak speed its speed;
* **max stress**: the largest reduced (von Mises) stress amplitude along the shaft,
  :attr:`rotorbeam.results.StressDistribution.max_reduced`, over the speeds of the
  resonance peaks above and ``outputs.stress_speeds``;
* **API 684**: :func:`rotorbeam.api684.api684_checks` where the model file
  has a ``[machine]`` table: pass or fail, the failing checks, and the smallest
  surplus of a separation margin over its requirement (percentage points).

An undamped variant has no finite response peak: its peak response and stress are
missing (``NaN``) and its ``notes`` say why. A variant the loader refuses, or an
analysis that fails, is a failed sample with the message; the study goes on.
"""

from __future__ import annotations

import math
import warnings
from typing import Any

import numpy as np

from rotorbeam.analysis.critical import critical_speeds
from rotorbeam.analysis.peaks import resonance_peaks
from rotorbeam.analysis.stress import largest_reduced_stress
from rotorbeam.api684 import api684_checks
from rotorbeam.errors import RotorbeamError
from rotorbeam.io import parse_model_file
from rotorbeam.model_file import ModelFile
from rotorbeam.report_options import ReportOptions
from rotorbeam.study.spec import Study, apply_values

__all__ = ["REACH", "evaluate_sample", "peak_reach", "variant"]

#: The peak sweep runs from 0 to this multiple of the highest forward critical speed.
REACH = 1.25


def variant(study: Study, values: np.ndarray | list[float]) -> ModelFile:
    """The model file of one sample: its rotor (with its ``[machine]``, if any) and its
    report options (``[analysis]``: the peak search's speed range).

    Raises
    ------
    RotorbeamError
        As the loader does for the variant's model data.
    """

    settings: dict[str, float] = {}
    for parameter, value in zip(study.parameters, values, strict=True):
        for path in parameter.paths:
            settings[path] = float(value)
    data = apply_values(study.model_data, settings)
    return parse_model_file(data, base=study.model_path.parent)


def _floats(values: Any, count: int) -> list[float | None]:
    """``count`` numbers, ``None`` for missing ones (JSON has no NaN)."""
    out: list[float | None] = [None] * count
    if values is None:
        return out
    for i, v in enumerate(np.asarray(values, dtype=float)[:count]):
        out[i] = float(v) if math.isfinite(v) else None
    return out


def _number(value: float) -> float | None:
    return float(value) if math.isfinite(value) else None


def _api684(rotor, machine, count: int, notes: list[str]) -> dict[str, Any]:
    if machine is None:
        return {"api684_status": "not available", "api684_failures": "no [machine] table"}
    try:
        assessment = api684_checks(rotor, machine, count=count)
    except RotorbeamError as error:
        return {"api684_status": "not available", "api684_failures": str(error)}
    modes = assessment.modes
    notes += [n for n in assessment.notes if n not in notes]
    failures = [f"mode {m.mode}: {c.name}" for m in modes for c in m.checks if c.status == "fail"]
    surplus = [
        c.value - c.limit
        for m in modes
        for c in m.checks
        if c.name.startswith("separation margin") and c.value is not None and c.limit is not None
    ]
    return {
        "api684_status": "fail" if failures else "pass",
        "api684_failures": "; ".join(failures),
        "margin_surplus": _number(min(surplus)) if surplus else None,
    }


def _analyse(study: Study, values, notes: list[str]) -> dict[str, Any]:
    out = study.outputs
    n = out.critical_speeds
    model = variant(study, values)
    rotor, machine = model.rotor, model.rotor.machine
    critical = critical_speeds(rotor, count=n)
    record: dict[str, Any] = {
        "method": critical.method,
        "forward": _floats(critical.forward, n),
        "backward": _floats(critical.backward, n),
        "forward_log_dec": _floats(critical.forward_log_dec, n),
        "backward_log_dec": _floats(critical.backward_log_dec, n),
    }
    notes += list(critical.warnings)
    peak_speeds = np.zeros(0)
    if out.peak_response or out.max_stress:
        record.update(peak_response=None, peak_speed=None)
        found = np.asarray(critical.forward, dtype=float)
        found = found[np.isfinite(found)]
        if not rotor.damped:
            notes.append("undamped: the response peaks are infinite (no peak response)")
        elif found.size == 0:
            notes.append("no forward critical speed found to set the peak search's sweep")
        else:
            at = out.at if out.at is not None else (rotor.disks[0].x if rotor.disks else 0.0)
            top = peak_reach(model.options, machine, found)
            peaks = resonance_peaks(
                rotor,
                at=at,
                speeds=np.linspace(0.0, top, out.peak_points),
                count=n,
                # The damped critical speeds seed the peaks: reuse them, not search twice.
                critical=critical if critical.method == "damped" else None,
            )
            if len(peaks):
                k = int(np.argmax(peaks.amplitude))
                record.update(
                    peak_response=float(peaks.amplitude[k]), peak_speed=float(peaks.speed[k])
                )
                peak_speeds = peaks.speed
            else:
                notes.append(f"no resonance peak at x = {at:g} m up to {top:.6g} rad/s")
    if out.max_stress:
        speeds = np.concatenate([peak_speeds, np.asarray(out.stress_speeds, dtype=float)])
        record.update(max_stress=None, max_stress_speed=None)
        if speeds.size:
            stresses = largest_reduced_stress(rotor, speeds)
            k = int(np.argmax(stresses))
            record.update(max_stress=_number(stresses[k]), max_stress_speed=float(speeds[k]))
    if out.api684:
        record.update(_api684(rotor, machine, n, notes))
    return record


def peak_reach(options: ReportOptions, machine, found: np.ndarray) -> float:
    """Top of the peak search's sweep, rad/s: the model file's ``[analysis]`` speed range,
    else 1.25 x the machine's trip (MCS), else 1.25 x the highest forward critical speed
    found (never far beyond the speeds the machine runs at)."""
    if options.speed_range is not None:
        return float(options.speed_range[1])
    if machine is not None:
        return REACH * float(machine.trip if machine.trip is not None else machine.mcs)
    return REACH * float(found.max())


def evaluate_sample(study: Study, index: int, values: np.ndarray | list[float]) -> dict[str, Any]:
    """The outputs of one sample, as a plain record (JSON-ready, ``None`` for missing).

    Parameters
    ----------
    study : Study
    index : int
        The sample's number (from 0).
    values : array_like
        Its parameter values, SI.

    Returns
    -------
    dict
        ``sample``, ``values``, ``status`` (``"ok"`` or ``"failed"``), ``message``
        (why it failed), ``notes`` (the analyses' warnings, in plain words), and the
        outputs (see the module docstring).
    """
    notes: list[str] = []
    record: dict[str, Any] = {
        "sample": int(index),
        "values": [float(v) for v in values],
        "status": "ok",
        "message": "",
    }
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            record.update(_analyse(study, values, notes))
        except RotorbeamError as error:
            record.update(status="failed", message=str(error))
        except Exception as error:  # one sample's failure must not end the study
            record.update(
                status="failed", message=f"internal error ({type(error).__name__}: {error})"
            )
    for warning in caught:
        text = str(warning.message)
        if text not in notes:
            notes.append(text)
    record["notes"] = "; ".join(" ".join(n.split()) for n in notes)
    return record
