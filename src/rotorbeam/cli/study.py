"""``rotorbeam study``: a design study (a parameter sweep or Monte Carlo) of a model file."""

from __future__ import annotations

import argparse

import numpy as np

from rotorbeam.cli.common import emit
from rotorbeam.cli.options import Subcommands, add_debug, add_outputs


def _cmd_study(args: argparse.Namespace) -> None:
    # Imported here, not at the top: rotorbeam.study brings scipy.stats and Dask (about
    # 1 s), which no other command needs.
    from rotorbeam.study import load_study, run_study, write_study_report
    from rotorbeam.study.sensitivity import sensitivity

    study = load_study(args.study)
    run = run_study(study, args.output, workers=args.workers, scheduler=args.scheduler)
    report = write_study_report(study, run, args.output)
    results = run.results
    document = results.document()
    document["engine"] = {
        "kind": run.engine.kind,
        "workers": run.engine.workers,
        "scheduler": run.engine.scheduler,
    }
    document["sensitivity"] = sensitivity(results, study.sampling.method)
    document["files"] = {
        "folder": str(args.output),
        "csv": "results.csv",
        "netcdf": "results.nc" if (run.folder / "results.nc").exists() else None,
        "report": report.name,
        "sensitivity": "sensitivity.json",
    }

    def table() -> str:
        status = results.text["status"]
        lines = [
            f"study {study.source.name}: {results.n_samples} samples ({study.sampling.method}), "
            f"{status.count('ok')} ok, {status.count('failed')} failed, "
            f"{status.count('pending')} pending; {run.resumed} resumed from disk",
            f"engine: {run.engine.kind}, {run.engine.workers} worker(s); {run.seconds:.1f} s",
            f"results: {run.folder / 'results.csv'}; report: {report}",
        ]
        forward = results.arrays["forward_critical_speeds"]
        for m in range(results.modes):
            column = forward[results.ok, m]
            column = column[np.isfinite(column)]
            if column.size:
                lines.append(
                    f"forward critical speed {m + 1}: {column.min():.6g} to "
                    f"{column.max():.6g} rad/s"
                )
        return "\n".join(lines)

    emit(args, document, table)


def register(sub: Subcommands) -> None:
    """``study`` (its file is a study file, not a model)."""
    help_ = "design study: a parameter sweep or Monte Carlo over a model file"
    p = sub.add_parser("study", help=help_, description=help_)
    p.add_argument("study", help="study file (TOML: model, [[parameters]], [sampling], [outputs])")
    add_debug(p, argparse.SUPPRESS)
    p.set_defaults(run=_cmd_study)
    p.add_argument("-o", "--output", required=True, help="output folder (resumed if it exists)")
    p.add_argument("--workers", type=int, default=None, help="local processes (default: cores)")
    p.add_argument("--scheduler", default=None, help="run on this Dask scheduler (address)")
    add_outputs(p)
