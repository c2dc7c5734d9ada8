"""Exceptions shared by every module, their exit statuses, and the one-line report.

Every failure a user can meet is one line naming what failed, the cause and what to
change, and a distinct exit status (README, "Exit statuses"):

    0  done
    1  an unexpected error (a bug: the line names the exception, where it was raised
       and the log file its traceback was written to, :func:`traceback_log`), or a
       failed audit
    2  bad input (InputError): the field and the allowed range; a path that cannot be
       read or written (:func:`output_path`, :func:`writing`)
    3  the solver refused (SolverError): its own check cannot vouch for the result
    4  the resource guard refused (ResourceError), or the memory ran out
    130 interrupted (Ctrl-C)

Only the exceptions of this module carry a status of their own: any other exception,
a ValueError or a LinAlgError inside a method included, is a bug (status 1), never a
refusal. The command line (:mod:`gwpaper.cli`) and the Snakemake scripts
(:func:`report_to_log`) report through :func:`report`, so both read the same.
"""
from __future__ import annotations

import math
import os
import sys
import traceback


class InputError(ValueError):
    """Bad user input (case file, config, CLI argument).

    The message names the field and the allowed range; the CLI prints it on one
    line and exits with status 2.
    """


class SolverError(RuntimeError):
    """A numerical method cannot vouch for its result (it diverged, or its error
    control did not converge). The message says what happened and what to change; the
    CLI prints it on one line and exits with status 3, and nothing is written."""


class ResourceError(RuntimeError):
    """A solve would take more memory or time than allowed (the estimate is in the
    message) or ran out of memory; the CLI exits with status 4, nothing is written."""


#: exception class -> (exit status, what the line calls it)
EXIT_STATUS = {InputError: (2, "error"), SolverError: (3, "solver refused"), ResourceError: (4, "refused")}


#: where :func:`traceback_log` writes a bug's traceback: this variable's folder, else
#: ``$XDG_STATE_HOME/gwpaper`` (``~/.local/state/gwpaper``), else the temporary folder
LOG_DIR_VARIABLE = "GWPAPER_LOG_DIR"


def classify(exc: BaseException, log: str | None = None) -> tuple[int, str, str]:
    """(exit status, kind, message on one line) of an exception; ``log`` names the file
    that holds the traceback of an unexpected one (status 1)."""
    if isinstance(exc, KeyboardInterrupt):
        return 130, "interrupted", "stopped by the user; no output was written"
    if isinstance(exc, MemoryError):
        size = f" ({exc})" if str(exc) else ""
        return 4, "refused", (f"out of memory{size}; reduce the request (output_points, beam.modes, "
                              "vehicles.count, samples) or set a lower --max-memory")
    for cls, (status, kind) in EXIT_STATUS.items():
        if isinstance(exc, cls):
            return status, kind, " ".join(str(exc).split())
    frame = traceback.extract_tb(exc.__traceback__)[-1] if exc.__traceback__ else None
    where = f" at {os.path.basename(frame.filename)}:{frame.lineno}" if frame else ""
    text = " ".join(str(exc).split())
    told = f"the traceback is in {log}" if log else "GWPAPER_TRACEBACK=1 shows the traceback"
    return 1, "internal error", f"{type(exc).__name__}: {text}{where} (a bug; {told})"


def _log_folders() -> list[str]:
    """Where a traceback may go, in order (:data:`LOG_DIR_VARIABLE`)."""
    import tempfile

    state = os.environ.get("XDG_STATE_HOME") or os.path.join(os.path.expanduser("~"), ".local", "state")
    folders = [os.environ.get(LOG_DIR_VARIABLE), os.path.join(state, "gwpaper"), tempfile.gettempdir()]
    return [f for f in folders if f]


def traceback_log(exc: BaseException) -> str | None:
    """Write the traceback of an unexpected exception to a new file
    ``gwpaper-internal-error-YYYYMMDDTHHMMSSZ-PID.log`` (in the first folder of
    :func:`_log_folders` that can be written) and return its path; None if none can."""
    import time

    name = f"gwpaper-internal-error-{time.strftime('%Y%m%dT%H%M%SZ', time.gmtime())}-{os.getpid()}.log"
    text = "".join(traceback.format_exception(exc))
    command = " ".join(sys.argv)
    for folder in _log_folders():
        path = os.path.join(folder, name)
        try:
            os.makedirs(folder, exist_ok=True)
            with open(path, "a", encoding="utf-8") as fh:
                fh.write(f"gwpaper: {command}\n{text}")
        except OSError:
            continue
        return path
    return None


def report(exc: BaseException, what: str, stream=None, log: str | None = None) -> int:
    """Print ``what: kind: message`` on one line to ``stream`` (stderr); return the exit status.

    An unexpected exception (status 1) has its traceback written first: to the file
    ``log`` when given (a Snakemake job's log, the caller wrote it there), else to a new
    file (:func:`traceback_log`); the line names the file."""
    stream = stream or sys.stderr
    status = classify(exc)[0]
    if status == 1 and log is None:
        log = traceback_log(exc)
    status, kind, text = classify(exc, log)
    if status == 1 and os.environ.get("GWPAPER_TRACEBACK"):
        traceback.print_exception(exc, file=stream)
    print(f"{what}: {kind}: {text}", file=stream, flush=True)
    return status


class JobReport:
    """What a Snakemake script's failure line names (``what``): the rule and its wildcards,
    or, in a job of several cases, the one being solved."""

    def __init__(self, what: str) -> None:
        self.what = what


def report_to_log(snakemake) -> JobReport:
    """For a Snakemake script: write stdout and stderr to the rule's log, and turn an
    uncaught exception into one line (in the log and on the console) and the exit status;
    an unexpected exception's traceback goes into the rule's log, which the line names.

    Call it first in the script, in place of redirecting to the log by hand. The returned
    :class:`JobReport`'s ``what`` may be narrowed as the job goes (the case being solved).
    """
    console = sys.stderr
    log = open(snakemake.log[0], "w", buffering=1)
    sys.stdout = sys.stderr = log
    wildcards = ", ".join(f"{k}={v}" for k, v in dict(snakemake.wildcards.items()).items())
    job = JobReport(f"rule {snakemake.rule}" + (f" ({wildcards})" if wildcards else ""))

    def hook(cls, exc, tb):
        if classify(exc)[0] == 1:
            traceback.print_exception(exc, file=log)
        status = report(exc, job.what, log, log=snakemake.log[0])
        if console is not log:
            report(exc, job.what, console, log=snakemake.log[0])
        log.flush()
        console.flush()
        os._exit(status)  # the status is the report's; nothing of the script runs after it

    sys.excepthook = hook
    return job


# --------------------------------------------------------------------------- paths
def output_path(path, field: str = "-o/--output") -> "os.PathLike":
    """An output file's path, checked before any work is done: not a folder, and its
    folder (or the nearest one of its parents that exists, where the writer will make
    the rest) a folder in which a file can be made; else an InputError naming the path
    (exit 2). Makes nothing: the probe file is removed at once."""
    import tempfile
    from pathlib import Path

    p = Path(path)
    if p.is_dir():
        raise InputError(f"{field}: {p} is a folder; allowed a file path")
    folder = p.parent
    while not folder.exists() and folder != folder.parent:
        folder = folder.parent
    if not folder.is_dir():
        raise InputError(f"{field}: cannot write {p}: {folder} is not a folder")
    try:
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as exc:
        raise InputError(f"{field}: cannot write {p}: no file can be made in {folder} "
                         f"({exc.strerror or exc})") from None
    return p


class writing:
    """``with writing(path, field):`` turns an OSError while writing ``path`` (a folder
    that cannot be made, a full or read-only file system) into an InputError naming the
    path (exit 2): the user's path, not a bug."""

    def __init__(self, path, field: str = "-o/--output") -> None:
        self.path, self.field = path, field

    def __enter__(self):
        return self.path

    def __exit__(self, cls, exc, tb):
        if isinstance(exc, OSError):
            where = f": {exc.filename}" if getattr(exc, "filename", None) not in (None, str(self.path)) else ""
            raise InputError(f"{self.field}: cannot write {self.path}: {exc.strerror or exc}{where}") from None
        return False


def checked_number(value, field: str, *, what: str = "number", units: str = "", minimum: float = 0.0,
                   inclusive: bool = False) -> float:
    """``value`` as a float, finite and above ``minimum`` (or equal, ``inclusive``); else an
    InputError naming the field: ``FIELD: must be a finite WHAT > MINIMUM UNITS, got VALUE``."""
    bound = f"{'>=' if inclusive else '>'} {minimum:g}" + (f" {units}" if units else "")
    message = f"{field}: must be a finite {what} {bound}, got {value!r}"
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(message) from None
    if not (math.isfinite(v) and (v >= minimum if inclusive else v > minimum)):
        raise InputError(message)
    return v
