"""Bridge to ROSS (``ross-rotordynamics`` 3.1) for cross-checking rotorbeam.

ROSS needs Python >= 3.13 and pulls in about 1.2 GB of dependencies, so it never
goes into the project's environment. It lives in its own virtual environment in a
cache directory outside the repository, created on demand by :func:`ensure_ross`,
and is driven through ``ross_runner.py`` (beside this file) in a subprocess with a
JSON request in and a JSON result out (:func:`run_ross`). The request and result
formats and ROSS's conventions are documented in ``ross_runner.py``.

Environment variables
---------------------
``ROTORBEAM_ROSS_VENV``
    Where the ROSS environment lives; default
    ``${XDG_CACHE_HOME:-~/.cache}/rotorbeam/ross-3.1``.
``ROTORBEAM_ROSS_BASE_PYTHON``
    The Python >= 3.13 to build it with; default: ``python3.13``/``python3.14`` on
    the PATH, then pyenv's versions.
``ROTORBEAM_ROSS_INSTALL``
    ``0`` never installs (only an existing environment is used).

A failed installation is remembered for an hour (``ross-3.1-install-failed.txt``
beside the environment's directory) so that every test session does not pay for it
again; delete that file to retry at once. ``ross-3.1.lock`` there serialises installs.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from rotorbeam.model import Rotor

__all__ = [
    "ROSS_SPEC",
    "RossError",
    "RossUnavailable",
    "base_python",
    "bearing_request",
    "ensure_ross",
    "ross_batch_request",
    "ross_python",
    "ross_request",
    "ross_venv",
    "rotor_request",
    "run_ross",
]

#: What pip installs.
ROSS_SPEC = "ross-rotordynamics==3.1.*"
#: The version prefix the installed ROSS must report.
ROSS_VERSION_PREFIX = "3.1."
#: ROSS 3.1's minimum Python.
MIN_PYTHON = (3, 13)
#: The script run inside the ROSS environment.
RUNNER = Path(__file__).resolve().with_name("ross_runner.py")

_OK_MARKER = "rotorbeam-ross-ok.json"
_FAILED_MARKER = "install-failed.txt"
_RETRY_AFTER_S = 3600.0
_INSTALL_TIMEOUT_S = 1800.0


class RossUnavailable(RuntimeError):
    """ROSS cannot be run here; the message says why."""


class RossError(RuntimeError):
    """The ROSS runner failed; the message carries its error and output."""


# ------------------------------------------------------------------ the request


def rotor_request(rotor: Rotor, *, elements_per_segment: int) -> dict[str, Any]:
    """The JSON rotor description and mesh of a :class:`rotorbeam.model.Rotor`.

    Each segment's shear coefficient is passed as given: ``None`` (rotorbeam's
    Cowper default) leaves ROSS to compute Cowper's coefficient itself, which is the
    same formula; the coefficient ROSS used comes back in the result's
    ``mesh["kappa"]``. A rigid bearing (``k = inf``) is sent as ``"k": null``.
    """
    if isinstance(elements_per_segment, bool) or not isinstance(elements_per_segment, int):
        raise TypeError("elements_per_segment must be an int")
    if elements_per_segment < 1:
        raise ValueError("elements_per_segment must be >= 1")
    return {
        "rotor": {
            "segments": [
                {
                    "length": s.length,
                    "diameter": s.diameter,
                    "inner_diameter": s.inner_diameter,
                    "E": s.material.E,
                    "G": s.material.G,
                    "rho": s.material.rho,
                    "shear_coefficient": s.shear_coefficient,
                }
                for s in rotor.segments
            ],
            "disks": [
                {
                    "x": d.x,
                    "mass": d.mass,
                    "Jd": d.Jd,
                    "Jp": d.Jp,
                    "eccentricity": d.eccentricity,
                    "phase": d.phase,
                }
                for d in rotor.disks
            ],
            "bearings": [bearing_request(b) for b in rotor.bearings],
            "beam": rotor.beam,
            "shaft_gyroscopic": rotor.shaft_gyroscopic,
        },
        "elements_per_segment": elements_per_segment,
    }


#: The matrix entries of a :class:`rotorbeam.model.Bearing` that a request carries.
BEARING_KEYS = (
    "kyy", "kyz", "kzy", "kzz", "cyy", "cyz", "czy", "czz", "myy", "myz", "mzy", "mzz",
)  # fmt: skip


def bearing_request(bearing: Any) -> dict[str, Any]:
    """One bearing of the request: ``{"x", "k", "c"}`` for the isotropic shorthand
    (``"k": null`` when rigid), else the matrix entries (lists over ``"speeds"`` for
    a speed table; see ``ross_runner.py``)."""
    if bearing.k is not None:
        return {
            "x": bearing.x,
            "k": None if math.isinf(bearing.k) else bearing.k,
            "c": bearing.c,
        }
    out: dict[str, Any] = {"x": bearing.x}
    for key in BEARING_KEYS:
        value = getattr(bearing, key)
        out[key] = [float(v) for v in value] if isinstance(value, tuple) else float(value)
    out["speeds"] = None if bearing.speeds is None else [float(v) for v in bearing.speeds]
    return out


def ross_request(
    rotor: Rotor,
    tasks: Sequence[dict[str, Any]],
    *,
    elements_per_segment: int,
    disable_jit: bool = False,
    rigid_stiffness: float | None = None,
) -> dict[str, Any]:
    """A whole runner request: :func:`rotor_request` plus ``tasks`` and options."""
    request = rotor_request(rotor, elements_per_segment=elements_per_segment)
    request["tasks"] = [dict(task) for task in tasks]
    request["options"] = {"disable_jit": disable_jit, "rigid_stiffness": rigid_stiffness}
    return request


def ross_batch_request(
    runs: Sequence[tuple[str, Rotor, int, Sequence[dict[str, Any]]]],
    *,
    disable_jit: bool = False,
    rigid_stiffness: float | None = None,
) -> dict[str, Any]:
    """One runner request for several models or meshes: ROSS is imported only once.

    ``runs`` holds ``(label, rotor, elements_per_segment, tasks)``; the result has
    one entry per run under ``"runs"``, in order (see ``ross_runner.py``).
    """
    specs = []
    for label, rotor, elements, tasks in runs:
        spec = rotor_request(rotor, elements_per_segment=elements)
        spec["label"] = str(label)
        spec["tasks"] = [dict(task) for task in tasks]
        specs.append(spec)
    return {
        "runs": specs,
        "options": {"disable_jit": disable_jit, "rigid_stiffness": rigid_stiffness},
    }


# -------------------------------------------------------------- the environment


def ross_venv() -> Path:
    """Directory of the ROSS virtual environment (it may not exist yet)."""
    given = os.environ.get("ROTORBEAM_ROSS_VENV")
    if given:
        return Path(given).expanduser()
    cache = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(cache).expanduser() / "rotorbeam" / "ross-3.1"


def _venv_python(venv: Path) -> Path:
    if os.name == "nt":
        return venv / "Scripts" / "python.exe"
    return venv / "bin" / "python"


def ross_python() -> Path | None:
    """The ROSS environment's interpreter if it is installed and verified, else None."""
    venv = ross_venv()
    python = _venv_python(venv)
    marker = venv / _OK_MARKER
    if not (python.exists() and marker.exists()):
        return None
    try:
        info = json.loads(marker.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not str(info.get("ross_version", "")).startswith(ROSS_VERSION_PREFIX):
        return None
    return python


def _python_version(python: str | Path) -> tuple[int, int] | None:
    try:
        out = subprocess.run(
            [str(python), "-c", "import sys; print(*sys.version_info[:2])"],
            capture_output=True,
            text=True,
            timeout=30,
            check=True,
        ).stdout.split()
        return int(out[0]), int(out[1])
    except (OSError, subprocess.SubprocessError, ValueError, IndexError):
        return None


def base_python() -> Path | None:
    """A Python >= 3.13 interpreter to build the ROSS environment with, or None."""
    candidates: list[str] = []
    given = os.environ.get("ROTORBEAM_ROSS_BASE_PYTHON")
    if given:
        candidates.append(given)
    for name in ("python3.13", "python3.14", "python3.15"):
        found = shutil.which(name)
        if found:
            candidates.append(found)
    pyenv = Path(os.environ.get("PYENV_ROOT") or Path.home() / ".pyenv") / "versions"
    if pyenv.is_dir():
        for version in sorted(pyenv.iterdir(), reverse=True):
            candidates.append(str(version / "bin" / "python3"))
    for python in (*candidates, sys.executable):
        if Path(python).exists():
            version = _python_version(python)
            if version is not None and version >= MIN_PYTHON:
                return Path(python)
    return None


@contextlib.contextmanager
def _install_lock(path: Path, timeout: float) -> Iterator[None]:
    """An exclusive inter-process lock on ``path`` (flock; a mkdir lock elsewhere)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    try:
        import fcntl
    except ImportError:  # not POSIX
        fcntl = None
    if fcntl is not None:
        with open(path, "a+") as handle:
            deadline = time.monotonic() + timeout
            while True:
                try:
                    fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
                    break
                except BlockingIOError:
                    if time.monotonic() > deadline:
                        raise TimeoutError(f"timed out waiting for {path}") from None
                    time.sleep(1.0)
            try:
                yield
            finally:
                fcntl.flock(handle, fcntl.LOCK_UN)
        return
    directory = path.with_suffix(".lockdir")
    deadline = time.monotonic() + timeout
    while True:
        try:
            directory.mkdir()
            break
        except FileExistsError:
            if time.monotonic() > deadline:
                raise TimeoutError(f"timed out waiting for {directory}") from None
            time.sleep(1.0)
    try:
        yield
    finally:
        directory.rmdir()


def _tail(text: str, lines: int = 15) -> str:
    return "\n".join(text.strip().splitlines()[-lines:])


def _install(venv: Path, base: Path) -> str | None:
    """Create the environment and install ROSS; None on success, else the reason."""
    if venv.exists():
        shutil.rmtree(venv)
    steps = [
        [str(base), "-m", "venv", str(venv)],
        [
            str(_venv_python(venv)),
            "-m",
            "pip",
            "install",
            "--disable-pip-version-check",
            "--no-input",
            "--retries",
            "2",
            "--timeout",
            "30",
            ROSS_SPEC,
        ],
    ]
    started = time.monotonic()
    for step in steps:
        left = _INSTALL_TIMEOUT_S - (time.monotonic() - started)
        try:
            done = subprocess.run(
                step, capture_output=True, text=True, timeout=max(left, 1.0), env=_clean_env()
            )
        except subprocess.TimeoutExpired:
            return f"`{' '.join(step)}` took longer than {_INSTALL_TIMEOUT_S:.0f} s"
        except OSError as error:
            return f"`{' '.join(step)}` could not run: {error}"
        if done.returncode != 0:
            return (
                f"`{' '.join(step)}` failed (exit {done.returncode}; no network or no "
                f"matching wheel?):\n{_tail(done.stdout + done.stderr)}"
            )
    check = subprocess.run(
        [str(_venv_python(venv)), "-c", "import ross, sys; sys.stderr.write(ross.__version__)"],
        capture_output=True,
        text=True,
        timeout=300,
        env=_clean_env(),
    )
    version = check.stderr.strip().splitlines()[-1] if check.stderr.strip() else ""
    if check.returncode != 0 or not version.startswith(ROSS_VERSION_PREFIX):
        return f"ROSS installed but `import ross` failed or is not 3.1:\n{_tail(check.stderr)}"
    info = {
        "ross_version": version,
        "spec": ROSS_SPEC,
        "base_python": str(base),
        "install_seconds": round(time.monotonic() - started, 1),
    }
    (venv / _OK_MARKER).write_text(json.dumps(info), encoding="utf-8")
    return None


def ensure_ross(*, install: bool = True) -> tuple[Path | None, str]:
    """Find, or create, the cached ROSS environment.

    Returns ``(interpreter, message)``; the interpreter is None when ROSS cannot be
    had, and the message then says why (no Python >= 3.13, installing disabled, the
    install failed - e.g. no network). Two processes never install at once: the
    second waits on a lock file and then finds the first one's environment.
    """
    python = ross_python()
    venv = ross_venv()
    if python is not None:
        return python, f"ROSS found in {venv}"
    if not install or os.environ.get("ROTORBEAM_ROSS_INSTALL", "").strip() == "0":
        return None, (
            f"ROSS is not installed in {venv} and installing is disabled "
            "(ensure_ross(install=False) or ROTORBEAM_ROSS_INSTALL=0)"
        )
    failed = venv.parent / f"{venv.name}-{_FAILED_MARKER}"
    try:
        with _install_lock(venv.parent / f"{venv.name}.lock", timeout=_INSTALL_TIMEOUT_S):
            python = ross_python()
            if python is not None:
                return python, f"ROSS found in {venv} (installed by another process)"
            if failed.exists() and time.time() - failed.stat().st_mtime < _RETRY_AFTER_S:
                reason = failed.read_text(encoding="utf-8")
                return None, f"{reason}\n(remembered from an earlier try; delete {failed} to retry)"
            base = base_python()
            if base is None:
                return None, (
                    "no Python >= 3.13 found for ROSS 3.1 (looked for python3.13/3.14 on the "
                    "PATH and in pyenv; set ROTORBEAM_ROSS_BASE_PYTHON)"
                )
            reason = _install(venv, base)
            if reason is None:
                failed.unlink(missing_ok=True)
                python = ross_python()
                return python, f"ROSS installed in {venv}"
            shutil.rmtree(venv, ignore_errors=True)
            failed.write_text(f"installing {ROSS_SPEC} failed: {reason}", encoding="utf-8")
            return None, f"installing {ROSS_SPEC} into {venv} failed: {reason}"
    except (OSError, TimeoutError) as error:
        return None, f"could not set up ROSS in {venv}: {error}"


# ------------------------------------------------------------------- running it


def _clean_env() -> dict[str, str]:
    """This process's environment without what would leak the project's Python in."""
    env = {
        key: value
        for key, value in os.environ.items()
        if key not in ("PYTHONPATH", "PYTHONHOME", "VIRTUAL_ENV", "PYTHONSTARTUP")
    }
    env["PYTHONNOUSERSITE"] = "1"
    env.setdefault("MPLBACKEND", "Agg")
    # ROSS's eigen-solves are small and dense: threaded BLAS only fights over the
    # cores (ten times slower on a loaded two-core machine).
    for name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        env.setdefault(name, "1")
    return env


def run_ross(
    request: dict[str, Any], *, timeout: float = 600.0, python: Path | None = None
) -> dict[str, Any]:
    """Run ``ross_runner.py`` on ``request`` in the ROSS environment; return its result.

    Raises :class:`RossUnavailable` when there is no ROSS environment (and
    ``python`` is not given) and :class:`RossError` when the runner fails or runs
    longer than ``timeout`` seconds.
    """
    if python is None:
        python, reason = ensure_ross()
        if python is None:
            raise RossUnavailable(reason)
    with tempfile.TemporaryDirectory(prefix="rotorbeam-ross-") as work:
        request_path = Path(work) / "request.json"
        result_path = Path(work) / "result.json"
        request_path.write_text(json.dumps(request, allow_nan=False), encoding="utf-8")
        command = [str(python), str(RUNNER), str(request_path), str(result_path)]
        try:
            done = subprocess.run(
                command, capture_output=True, text=True, timeout=timeout, cwd=work, env=_clean_env()
            )
        except subprocess.TimeoutExpired as error:
            raise RossError(f"the ROSS runner took longer than {timeout:g} s") from error
        result: dict[str, Any] | None = None
        if result_path.exists():
            try:
                result = json.loads(result_path.read_text(encoding="utf-8"))
            except ValueError:
                result = None
        if done.returncode != 0 or result is None or "error" in result:
            detail = ""
            if result and "error" in result:
                detail = f"{result['error']}\n{result.get('traceback', '')}"
            raise RossError(
                f"the ROSS runner failed (exit {done.returncode}): {detail}\n"
                f"stderr:\n{_tail(done.stderr, 30)}"
            )
        tasks = list(result.get("tasks", []))
        for run in result.get("runs", []):
            tasks += [dict(t, label=run.get("label", "")) for t in run.get("tasks", [])]
        failed = [t for t in tasks if "error" in t]
        if failed:
            first = failed[0]
            where = f" (run {first['label']!r})" if first.get("label") else ""
            raise RossError(
                f"ROSS task {first.get('kind')!r}{where} failed: {first['error']}\n"
                f"{first.get('traceback', '')}"
            )
        return result
