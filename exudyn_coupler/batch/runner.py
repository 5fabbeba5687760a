"""Running a study: expand, lock the folder, skip what is done, execute the rest, write the table.

:func:`run_study` is the code path of ``exudyn-coupler study`` and ``api.run_study``;
:func:`execute` is the part the paper reproduction shares (it brings its own cases and
folder names).  The study folder holds ``study.json`` (the expanded study and the record of
the last run), ``study_results.csv`` and ``cases/<hash>_<label>/``.
"""

from __future__ import annotations

import contextlib
import json
import logging
import os
import signal
import socket
import time
from pathlib import Path
from typing import Any, Mapping, Sequence

from .. import __version__
from ..documents.arguments import PATH, check_argument, check_overrides
from ..documents.provenance import parse_set_option
from ..results.folders import atomic_write_text
from .casedir import case_state, clear_running, now, read_json, read_running
from .executor import n_cpus, run_dask, run_local, stop_signals
from .lock import FolderLock
from .progress import BatchProgress, CountProgress
from .spec import Study, load_study_file, study_from_dict
from .entries import HASH_CHARS, StudyCase
from .table import SPEC_FILE, StudyResult, study_dims, varied_columns, write_table
from ..errors import Interrupted
from .worker import ensure_not_bootstrapping

__all__ = ["run_study", "execute", "check_study_arguments"]

log = logging.getLogger(__name__)

#: seconds between two rewrites of the table while a study runs
TABLE_EVERY_S = 5.0


def _as_mapping(overrides) -> dict:
    if isinstance(overrides, Mapping):
        return dict(overrides)
    return dict(parse_set_option(o) for o in overrides)


def _as_study(study: "Study | str | Path | Mapping", base_dir, overrides) -> Study:
    if isinstance(study, Study):
        if overrides:
            return study_from_dict(study.document, study.source,
                                   Path(study.source).parent if not study.source.startswith("<") else base_dir,
                                   {**study.overrides, **_as_mapping(overrides)})
        return study
    if isinstance(study, Mapping):
        return study_from_dict(study, "<dict>", base_dir, overrides)
    return load_study_file(study, overrides)


def _find_folder(out: Path, case: StudyCase) -> str:
    """An existing folder of the same config hash (labels may have changed), else the new one."""
    if (out / case.folder).is_dir():
        return case.folder
    cands = sorted((out / "cases").glob(f"{case.config_sha256[:HASH_CHARS]}_*")) if (out / "cases").is_dir() else []
    for c in cands:
        rec = read_json(c / "case.json")
        if rec and rec.get("config_sha256") == case.config_sha256:
            return f"cases/{c.name}"
    return case.folder


def _write_spec(out: Path, study: Study, cases: Sequence[StudyCase], last_run: Mapping) -> None:
    spec = {"name": study.name, "description": study.description, "source": study.source,
            "base": str(study.base), "kind": study.kind, "document": study.document, "overrides": study.overrides,
            "varied": study.varied_keys(), "dims": study_dims(study), "exudyn_coupler_version": __version__,
            "written": now(), "last_run": dict(last_run), "cases": [c.to_json() for c in cases]}
    atomic_write_text(out / SPEC_FILE, json.dumps(spec, indent=1, default=str))


def _prepare(out: Path, st: Study, c: StudyCase) -> dict:
    """Write a case's identity and resolved config into its folder; its task for a worker."""
    d = out / c.folder
    d.mkdir(parents=True, exist_ok=True)
    atomic_write_text(d / "case.json", json.dumps({
        "study": st.name, "label": c.label, "config_sha256": c.config_sha256, "params": c.params,
        "overrides": c.overrides, "base": c.base, "kind": c.kind, "exudyn_coupler_version": __version__},
        indent=1, default=str))
    atomic_write_text(d / "config.resolved.json", json.dumps(c.config.model_dump(mode="json"), indent=1,
                                                             default=str))
    return {"label": c.label, "config_sha256": c.config_sha256, "dir": str(d), "raw": c.config.raw,
            "source": c.config.source_file, "kind": c.kind}


class _Watch:
    """on_done / on_tick of the executors: progress display, periodic table."""

    def __init__(self, out: Path, cases: Sequence[StudyCase], tasks: list, bar: BatchProgress):
        self.out, self.cases, self.bar = out, cases, bar
        self.open = {t["dir"]: t for t in tasks}
        self.last_table = time.monotonic()

    def done(self, task: dict, outcome: dict) -> None:
        self.open.pop(task["dir"], None)
        status = outcome.get("status") or "failed"
        if status != "completed":
            log.info("case %r %s: %s", task["label"], status, outcome.get("error"))
        self.bar.finished(task["label"], status, outcome.get("wall_time_s"), outcome.get("error"))
        if time.monotonic() - self.last_table > TABLE_EVERY_S:
            write_table(self.out, self.cases)
            self.last_table = time.monotonic()

    def tick(self) -> None:
        running = {}
        for d, t in self.open.items():
            rec = read_running(Path(d))
            if rec and "t_s" in rec:
                running[t["label"]] = (rec["t_s"], rec["end_time_s"], time.time() - rec.get("started", time.time()))
        self.bar.running(running)


def _clear_stale_markers(out: Path, cases: Sequence[StudyCase]) -> None:
    """Remove the ``.running`` marker of a case whose worker is gone: a process of this host that no longer
    exists (a kill between the case's summary and the marker's removal leaves a completed case marked).  A
    marker of another host stays: a Dask worker there may still run a task of a killed client."""
    host = socket.gethostname()
    for c in cases:
        rec = read_running(out / c.folder)
        if isinstance(rec, dict) and rec.get("host") == host and not _alive(rec.get("pid")):
            clear_running(out / c.folder)


def _alive(pid) -> bool:
    if not isinstance(pid, int) or pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:                  # exists, owned by another user
        return True
    return True


def execute(st: Study, cases: Sequence[StudyCase], out_dir: str | Path, workers: int | None = None,
            scheduler: str | None = None, progress: bool | Any = True, skip_failed: bool = False,
            what: str = "study", lock: FolderLock | None = None) -> StudyResult:
    """Run the cases of ``st`` that have no result in ``out_dir`` yet; return the table of all of them.

    The folder is locked for the whole run (:class:`~.lock.FolderLock`; ``lock``: one the caller already holds on
    this folder, to keep it beyond the run, as a reproduction does to the end of its figures).  SIGINT and SIGTERM
    stop the run (:class:`~.worker.Interrupted` is raised after the table and ``study.json`` record the
    interruption).  ``progress``: see :class:`~.progress.BatchProgress`.
    """
    ensure_not_bootstrapping()
    out = Path(out_dir).resolve()
    if lock is not None and (not lock.held or os.path.realpath(lock.folder) != str(out)):
        raise ValueError(f"execute: the lock given is not held on {out}: it is "
                         + (f"held on {lock.folder}" if lock.held else f"on {lock.folder} and not held (released or never "
                                                                        "acquired)"))
    with (contextlib.nullcontext() if lock is not None else FolderLock(out, what)):
        for c in cases:
            c.folder = _find_folder(out, c)
        old = read_json(out / SPEC_FILE)
        if old and old.get("name") != st.name:
            log.warning("%s held study '%s'; it now holds '%s' (case folders of both are kept)", out,
                        old.get("name"), st.name)
        _clear_stale_markers(out, cases)
        states = {c.config_sha256: case_state(out / c.folder, c.config_sha256)[0] for c in cases}
        to_run = [c for c in cases if states[c.config_sha256] in ("pending", "interrupted")
                  or (states[c.config_sha256] == "failed" and not skip_failed)]
        started = now()
        _write_spec(out, st, cases, {"status": "running", "started": started, "cases_to_run": len(to_run)})
        tasks = [_prepare(out, st, c) for c in to_run]
        if len(cases) > len(to_run):
            log.info("%s: %d of %d cases already done, skipped", st.name, len(cases) - len(to_run), len(cases))
        bar = BatchProgress(st.name, len(cases), len(cases) - len(to_run), progress)
        watch = _Watch(out, cases, tasks, bar)
        record = {"started": started, "cases_run": [t["label"] for t in tasks]}
        try:
            with stop_signals():
                if tasks and scheduler:
                    run_dask(tasks, workers, scheduler, watch.done, on_tick=watch.tick)
                elif tasks:
                    run_local(tasks, max(1, min(workers or n_cpus(), len(tasks))), watch.done, on_tick=watch.tick)
        except Interrupted as exc:
            record.update(status="interrupted", signal=signal.Signals(exc.signum).name, ended=now())
            raise
        except BaseException as exc:
            record.update(status="stopped", error=f"{type(exc).__name__}: {exc}", ended=now())
            raise
        else:
            record.update(status="finished", ended=now())
        finally:
            bar.close()
            table = write_table(out, cases)
            _write_spec(out, st, cases, record)
    return StudyResult(st.name, out, list(cases), table, varied_columns(cases), study_dims(st))


def run_study(study: "Study | str | Path | Mapping", out_dir: str | Path, workers: int | None = None,
              scheduler: str | None = None, progress: bool = True, skip_failed: bool = False,
              overrides: Sequence[str] | Mapping[str, Any] | None = None,
              base_dir: str | Path | None = None) -> StudyResult:
    """Run every case of a study that has no result yet; return the table of all cases.

    Parameters
    ----------
    study : Study, path, shipped study name or mapping
        The study (a mapping is validated with :func:`~.spec.study_from_dict`).
    out_dir : path
        The study folder: ``study.json``, ``study_results.csv`` and ``cases/<hash>_<label>/``.
    workers : int, optional
        Parallel simulations (default: the CPUs available, at most the number of cases to run).
    scheduler : str, optional
        None: local process pool.  ``"local"``: a Dask ``LocalCluster`` of ``workers`` processes
        with one thread each.  Otherwise the address of a Dask scheduler (``tcp://host:8786``).
    progress : bool or callable(str)
        Progress on stderr: tqdm bars on a terminal or in a notebook (cases, and each running case
        by simulated time), plain lines otherwise; a callable receives the plain lines.
    skip_failed : bool
        Do not rerun cases that failed in an earlier run (default: rerun them).
    overrides : list of ``key.path=value`` or mapping, optional
        Added to the study's overrides.
    base_dir : path, optional
        For a mapping: folder against which a relative ``base`` is resolved (default: cwd).

    Returns
    -------
    StudyResult

    Raises
    ------
    StudyError
        An invalid study; the folder in use by another live process; workers that die before
        running any case (a script without ``if __name__ == "__main__":``).
    Interrupted
        SIGINT or SIGTERM; completed cases are kept, running ones are recorded ``interrupted``.

    Notes
    -----
    Resume: a case whose folder holds a completed ``summary.json`` with the same config hash is
    skipped.  Every result file is written to a temporary name and renamed, ``summary.json``
    last, so a killed run leaves no file that passes for a result.
    """
    check_argument("out_dir", out_dir, PATH, "a folder path (str or Path)")
    check_study_arguments(study, out_dir, workers, scheduler, overrides, base_dir)
    if not callable(progress):
        check_argument("progress", progress, (bool,), "True, False or a callable taking a line of text")
    check_argument("skip_failed", skip_failed, (bool,), "True or False")
    st = _as_study(study, base_dir, overrides)
    lines = progress if callable(progress) else None      # None: CountProgress writes to stderr
    cases = st.expand(CountProgress(st.name, "validated", lines) if progress else None)
    return execute(st, cases, out_dir, workers, scheduler, progress, skip_failed)


def check_study_arguments(study, out_dir, workers=None, scheduler=None, overrides=None, base_dir=None) -> None:
    """TypeError or ValueError naming the argument of :func:`run_study`, before anything is read or written."""
    check_argument("study", study, (Study, Mapping, *PATH), "a Study, a study mapping, a shipped study name or a "
                   "study file path")
    if out_dir is not None:
        check_argument("out_dir", out_dir, PATH, "a folder path (str or Path)")
    if workers is not None:
        check_argument("workers", workers, (int,), "None or a number of processes (int >= 1)")
        if workers < 1:
            raise ValueError(f"workers must be None or an int >= 1, got {workers!r}")
    check_argument("scheduler", scheduler, (str, type(None)), "None, 'local' or a Dask scheduler address (str)")
    check_overrides(overrides)
    if base_dir is not None:
        check_argument("base_dir", base_dir, PATH, "None or a folder path (str or Path)")
