"""The paper reproduction: a study of the eight cases, Figs 12-20, the comparison table.

Cases: passenger and freight, detailed and conventional, 0.5 Hz and 5 Hz, five
cycles of 400 kN each (paper section 3.1).  They run as a study
(:func:`exudyn_coupler.batch.runner.execute`) in ``OUT/<case key>/``: a rerun into the
same folder does not recompute a completed case of the same configuration, a
failing case is recorded and the others go on, the folder is locked while a
reproduction runs in it, and SIGINT / SIGTERM stop it cleanly.  The longest
cases start first.

Each detailed case also runs with the paper's own contact model (``contacts.paper_model``: the impact law
and static/dynamic friction) in ``OUT/<case key>_paper_model/``; the table shows those values beside ours
wherever they differ (the figures show the shipped law).  ``paper_contact_law=False`` runs the eight alone.

``table.md`` and the figures are built from the cases of this invocation; a
completed result of another reproduction case found in the folder (from an
earlier run with ``--case``) is included and named in the header with the time
it was made.  A case that did not complete is marked FAILED in the table and
the figures; its partial peaks are never compared with the paper's values.
"""

from __future__ import annotations

import datetime as _dt
import json
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Sequence

from ..errors import ConfigError, Interrupted
from ..batch.runner import execute
from ..batch.spec import study_from_dict
from ..batch.casedir import case_state
from ..batch.executor import n_cpus
from ..batch.lock import FolderLock
from .comparison import case_key
from ..figures.saving import check_formats
from .figures import draw_paper_figures, start_drawing
from ..config.schema import CaseConfig
from ..documents.provenance import parse_set_option
from ..results.result import Result
from ..results.folders import atomic_write_text

__all__ = ["REPRODUCTION_CASES", "PAPER_MODEL_CASES", "PAPER_MODEL_SUFFIX", "QUICK", "STEP_S",
           "reproduction_overrides", "reproduction_study", "reproduce", "ReproductionResult", "load_reproduction",
           "split_paper_model", "default_figure_formats"]

#: (coupling, model, frequency) of the paper's eight cases
REPRODUCTION_CASES = tuple((c, m, f) for c in ("passenger", "freight") for m in ("detailed", "conventional")
                           for f in (5.0, 0.5))
#: the cases that also run with the paper's contact model (the conventional ones have no contacts)
PAPER_MODEL_CASES = tuple(c for c in REPRODUCTION_CASES if c[1] == "detailed")
#: key suffix of a case run with the paper's contact model (``passenger_detailed_f5_paper_model``)
PAPER_MODEL_SUFFIX = "_paper_model"
#: what the paper's contact model changes in a case (docs/compiled_contact.md)
_PAPER_MODEL_OVERRIDE = "contacts.paper_model=true"

#: cycles simulated in quick mode per frequency, and the coarser sampling
QUICK = {"cycles": {5.0: 1.0, 0.5: 0.35}, "output_sample_s": 2.0e-4}

#: solver step of the 0.5 Hz cases that run coarser than their case's shipped (5 Hz) step: the freight
#: conventional model's dead zones close at 1.9 instead of 5.5 m/s, the freight detailed model's slack at
#: 1.6 instead of 4.4 m/s. The study configs/studies/convergence_05hz.yaml measures them against half the
#: step over all five cycles (docs/validation.md, "The 0.5 Hz cases"). The passenger detailed case runs as
#: shipped at both frequencies. All divide the 1e-4 s output period, so the samples stay uniform.
STEP_S = {("freight", "conventional", 0.5): 1.0e-4, ("freight", "detailed", 0.5): 5.0e-5}


def reproduction_overrides(coupling: str, model: str, frequency_hz: float, quick: bool,
                           extra: Sequence[str] = ()) -> list[str]:
    """Overrides turning a shipped case into one reproduction case (``extra`` last: it wins)."""
    over = [f"excitation.frequency_hz={frequency_hz}", f"case={case_key(coupling, model, frequency_hz)}"]
    if (coupling, model, frequency_hz) in STEP_S:
        over.append(f"solver.step_s={STEP_S[coupling, model, frequency_hz]}")
    if quick:
        over += [f"excitation.cycles={QUICK['cycles'][frequency_hz]}", f"solver.output_sample_s={QUICK['output_sample_s']}"]
    return over + list(extra)


#: CPU time per step [us] of the three model kinds on the 2-core machine (full reproduction of 2026-12-15,
#: docs/benchmarks.md): only used to start the longest cases first
_US_PER_STEP = {"detailed": 175.0, ("conventional", "freight"): 20.0, ("conventional", "passenger"): 8.0}


def _cost(case) -> float:
    """Estimated wall time [us] of a reproduction case (its steps times the cost of one), to start the longest first."""
    c, m, f = case[:3]
    cfg = CaseConfig.load(f"{c}_{m}", reproduction_overrides(c, m, f, quick=False))
    return _US_PER_STEP.get(m, _US_PER_STEP.get((m, c), 20.0)) * cfg.end_time_s() / cfg.solver.step_s


def _runs(cases: Sequence[tuple], paper_contact_law: bool) -> list[tuple]:
    """(coupling, model, frequency, key, extra overrides) of every run: each case, and its paper-model twin."""
    runs = []
    for c, m, f in cases:
        runs.append((c, m, f, case_key(c, m, f), ()))
        if paper_contact_law and (c, m, f) in PAPER_MODEL_CASES:
            runs.append((c, m, f, case_key(c, m, f) + PAPER_MODEL_SUFFIX, (_PAPER_MODEL_OVERRIDE,)))
    return runs


def reproduction_study(quick: bool = False, extra: Sequence[str] = (), cases: Sequence[tuple] | None = None,
                       paper_contact_law: bool = True):
    """The reproduction as a :class:`~exudyn_coupler.batch.spec.Study`: one named case per run, longest first.

    Returns
    -------
    (Study, list of StudyCase)
        The cases are labelled by their case key (``_paper_model`` appended for a detailed case run with the
        paper's contact model) and live in ``OUT/<label>/``.
    """
    todo = sorted(_runs(cases or REPRODUCTION_CASES, paper_contact_law), key=_cost, reverse=True)
    entries = []
    for c, m, f, key, own in todo:
        over = reproduction_overrides(c, m, f, quick, [*own, *extra])
        over[over.index(f"case={case_key(c, m, f)}")] = f"case={key}"
        entries.append({"name": key, "base": f"{c}_{m}", **dict(parse_set_option(o) for o in over)})
    doc = {"name": "reproduction", "description": "Yadav & Vyas (2023), Figs 12-20" + (" (quick)" if quick else ""),
           "base": f"{todo[0][0]}_{todo[0][1]}", "cases": entries}
    st = study_from_dict(doc, "<reproduction>")
    expanded = st.expand()
    for case, run in zip(expanded, todo):
        case.label = case.folder = run[3]
    return st, expanded


@dataclass
class ReproductionResult:
    """Results of the reproduction (keyed by :func:`comparison.case_key`), their status and the outputs.

    ``results`` holds every result used (failed ones too, marked by their ``meta['status']``);
    ``status`` the record of each case of this invocation; ``older`` the other results found in the
    folder and used, with the time each was made.
    """

    out_dir: Path
    results: dict
    status: dict
    figures: list = field(default_factory=list)
    wall_time_s: float = 0.0
    older: dict = field(default_factory=dict)

    @property
    def completed(self) -> bool:
        return all(s.get("status") == "completed" for s in self.status.values())


def load_reproduction(out_dir: str | Path, paper_model: bool = False) -> dict:
    """Results of a reproduction directory, keyed by case (completed or not: see ``Result.completed``).

    ``paper_model``: also the detailed cases run with the paper's contact model (keys ending in
    :data:`PAPER_MODEL_SUFFIX`), where the folder has them.
    """
    out = Path(out_dir)
    return {k: Result.load(out / k) for k in _saved_keys(out, paper_model)}


def _saved_keys(out: Path, paper_model: bool) -> list[str]:
    """The reproduction's case keys that have a saved result in ``out``."""
    keys = [case_key(*c) for c in REPRODUCTION_CASES]
    if paper_model:
        keys += [case_key(*c) + PAPER_MODEL_SUFFIX for c in PAPER_MODEL_CASES]
    return [k for k in keys if (out / k / "summary.json").is_file()]


def split_paper_model(results: dict) -> tuple[dict, dict]:
    """(results of the shipped contact law, the same keys with the paper-model runs in place of theirs).

    The second mapping is empty when no paper-model run is in ``results``; otherwise it holds the
    conventional cases as they are (they have no contacts) and the paper-model runs under the plain keys.
    """
    shipped = {k: r for k, r in results.items() if not k.endswith(PAPER_MODEL_SUFFIX)}
    paper = {k[:-len(PAPER_MODEL_SUFFIX)]: r for k, r in results.items() if k.endswith(PAPER_MODEL_SUFFIX)}
    return shipped, ({**shipped, **paper} if paper else {})


def _made(folder: Path) -> str:
    t = (folder / "summary.json").stat().st_mtime
    return _dt.datetime.fromtimestamp(t).isoformat(timespec="seconds")


def _collect(out: Path, cases) -> tuple[dict, dict, dict, dict]:
    """(results, status of this invocation's cases, older completed results: key -> made, the results' folders)."""
    status, results, older, folders = {}, {}, {}, {}
    for c in cases:
        state, rec = case_state(out / c.folder, c.config_sha256)
        status[c.label] = {"case": c.label, "status": state, "error": rec.get("error"),
                           "time_reached_s": rec.get("time_reached_s"), "wall_time_s": rec.get("wall_time_s")}
        if (out / c.folder / "summary.json").is_file() and state in ("completed", "failed", "interrupted"):
            # case_state has just checked a completed case's files against its manifest: not hashed twice
            results[c.label] = Result.load(out / c.folder, verify=state != "completed")
            folders[c.label] = out / c.folder
    for key in _saved_keys(out, paper_model=True):
        if key in status:                 # this invocation's case, loaded above
            continue
        r = Result.load(out / key)
        if r.completed:
            results[key], folders[key] = r, out / key
            older[key] = _made(out / key)
    return results, status, older, folders


def _header(quick: bool, status: dict, older: dict) -> str:
    from importlib.metadata import version

    from .. import __version__

    mode = f"Quick run ({QUICK['cycles']} cycles per frequency)" if quick else "Full run (5 cycles)"
    lines = [f"# Paper values vs exudyn_coupler {__version__} (Exudyn {version('exudyn')})", "",
             f"{mode}, made by `exudyn-coupler reproduce{' --quick' if quick else ''}` on "
             f"{_dt.datetime.now().isoformat(timespec='seconds')}, cases {', '.join(sorted(status))}."]
    bad = {k: s for k, s in status.items() if s["status"] != "completed"}
    for k, s in sorted(bad.items()):
        t = s.get("time_reached_s")
        lines.append(f"\n**{k} {s['status'].upper()}**" + (f" at t = {t:.4g} s" if isinstance(t, (int, float)) else "")
                     + f": {s.get('error') or 'not run'}. Its values are not compared (marked FAILED).")
    if older:
        lines.append("\nAlso included, from earlier runs in this folder: "
                     + ", ".join(f"{k} (made {when})" for k, when in sorted(older.items())) + ".")
    return "\n".join(lines)


def _write_outputs(out: Path, results: dict, status: dict, older: dict, quick: bool, figures: bool,
                   folders: dict | None = None, workers: int | None = None,
                   formats: tuple = ("png", "pdf"), drawing=None) -> tuple:
    from . import comparison
    from .findings import qualitative
    from .table import table_csv, table_markdown

    shipped, with_paper_model = split_paper_model(results)
    # the table first: a figure that fails leaves it behind (the drawing processes, started by the caller, get
    # their interpreters ready meanwhile; making the table while they draw saved nothing: they hold both cores)
    rows = comparison.compare(shipped)
    findings = qualitative(shipped)
    alt_rows = comparison.compare(with_paper_model) if with_paper_model else None
    alt_findings = qualitative(with_paper_model) if with_paper_model else None
    header = _header(quick, status, older)
    atomic_write_text(out / "table.md", table_markdown(rows, findings, header, alt_rows, alt_findings))
    atomic_write_text(out / "table.csv", table_csv(rows, alt_rows))
    figs: list = []
    if figures:
        figs = draw_paper_figures(shipped, out / "figures", quick=quick, workers=workers or n_cpus(),
                                  folders={k: folders[k] for k in shipped} if folders else None, formats=formats,
                                  verified=True, processes=drawing)
    return figs, findings


def default_figure_formats(quick: bool) -> tuple[str, ...]:
    """The figures' formats when none are given: PNG for a quick run, PNG and PDF for a full one."""
    return ("png",) if quick else ("png", "pdf")


def _cases(cases: Sequence | None) -> list | None:
    """Reproduction cases from keys (``passenger_detailed_f5``) or (coupling, model, frequency) tuples.

    A detailed case brings its paper-model twin along (unless the reproduction leaves the paper's law out).
    """
    if cases is None:
        return None
    known = {case_key(*c): c for c in REPRODUCTION_CASES}
    bad = [c for c in cases if isinstance(c, str) and c not in known]
    if bad:
        raise ConfigError(f"unknown reproduction case(s) {bad}; known: {sorted(known)}")
    return [known[c] if isinstance(c, str) else tuple(c) for c in cases]


def reproduce(out_dir: str | Path, quick: bool = False, workers: int | None = None, extra: Sequence[str] = (),
              cases: Sequence[tuple] | None = None, progress: bool | Callable[[str], None] | None = None,
              figures: bool = True, paper_contact_law: bool = True,
              figure_formats: Sequence[str] | str | None = None) -> ReproductionResult:
    """Run the paper's cases as a study and write figures and the comparison table.

    Parameters
    ----------
    out_dir : path
        One sub-directory per case (time series and ``summary.json``), ``figures/``, ``table.md``,
        ``table.csv``, ``reproduction.json`` and the study's ``study.json`` / ``study_results.csv``.
    quick : bool
        Fewer cycles (see :data:`QUICK`) and coarser sampling, for demos and CI.
    workers : int, optional
        Processes (default: the number of CPUs).
    extra : list of str
        ``key.path=value`` overrides applied to every case.
    cases : list of case keys (``passenger_detailed_f5``) or of (coupling, model, frequency), optional
        A subset of :data:`REPRODUCTION_CASES`; an unknown key is a :class:`ConfigError` naming the known ones.
    progress : bool or callable(str), optional
        True: tqdm bars on a terminal (cases, and each running case by simulated time), plain lines
        on stderr otherwise; a callable receives the plain lines; None / False: nothing.
    figures : bool
        Draw Figs 12-20.
    figure_formats : list of str or str, optional
        Their formats, some of ``png``, ``pdf``, ``svg`` (a str: comma-separated).  Default: PNG for a quick
        run (a preview; each more format is one more rendering of every figure), PNG and PDF for a full one.
        A figure's file in a format not drawn, left by an earlier run in the folder, is removed.
    paper_contact_law : bool
        Also run each detailed case with the paper's contact model (impact law, static/dynamic friction) and
        show its values beside ours in the table wherever they differ.

    Raises
    ------
    Interrupted
        SIGINT or SIGTERM: ``reproduction.json`` records ``interrupted``; completed cases are kept.
    """
    out = Path(out_dir)
    t0 = time.perf_counter()
    formats = default_figure_formats(quick) if figure_formats is None else check_formats(figure_formats)
    st, expanded = reproduction_study(quick, extra, _cases(cases), paper_contact_law)
    record = {"quick": quick, "workers": workers, "extra_overrides": list(extra),
              "paper_contact_law": paper_contact_law, "figure_formats": list(formats) if figures else []}
    # the folder is held to the end, not only while the cases run: a second reproduction into it is refused until
    # the table and the figures are written, rather than drawing the same files at the same time
    with FolderLock(out, "reproduction") as lock:
        try:
            execute(st, expanded, out, workers=workers, progress=progress or False, what="reproduction", lock=lock)
        except Interrupted as exc:
            _record_interrupted(out, expanded, record, t0, exc, "the cases")
            raise
        try:
            return _outputs(out, record, t0, expanded, quick, figures, workers, formats)
        except Interrupted as exc:            # SIGTERM or Ctrl-C while the table or the figures were written
            _record_interrupted(out, expanded, record, t0, exc, "the table and the figures")
            raise


def _record_interrupted(out: Path, expanded, record: dict, t0: float, exc: Interrupted, phase: str) -> None:
    """``reproduction.json`` of a reproduction stopped by a signal: ``interrupted``, in which phase, the cases."""
    _, status, _, _ = _collect(out.resolve(), expanded)
    record.update(status="interrupted", signal=exc.signum, phase=phase, cases=status,
                  wall_time_s=time.perf_counter() - t0)
    atomic_write_text(out / "reproduction.json", json.dumps(record, indent=2, default=str))


def _outputs(out: Path, record: dict, t0: float, expanded, quick: bool, figures: bool, workers: int | None,
             formats: tuple) -> ReproductionResult:
    """Collect the results, write the table and the figures, record the reproduction."""
    # the drawing processes start now: their interpreters and imports are ready when the table is written
    drawing = start_drawing(workers or n_cpus()) if figures else None
    try:
        results, status, older, folders = _collect(out.resolve(), expanded)
        figs, findings = _write_outputs(out, results, status, older, quick, figures, folders, workers, formats,
                                        drawing)
    finally:
        if drawing is not None:
            drawing.close()
    return _finish(out, record, t0, results, status, older, figs, findings, figures)


def _finish(out: Path, record: dict, t0: float, results: dict, status: dict, older: dict, figs: list, findings: list,
            figures: bool) -> ReproductionResult:
    """Record the finished reproduction in ``reproduction.json``."""
    wall = time.perf_counter() - t0
    record.update(status="finished", wall_time_s=wall, cases=status, older_results=older,
                  findings=[f.__dict__ for f in findings])
    if figures:
        from .figures import LAST_DRAW

        record["figure_processes"] = LAST_DRAW["processes"]
    atomic_write_text(out / "reproduction.json", json.dumps(record, indent=2, default=str))
    return ReproductionResult(out, results, status, figs, wall, older)
