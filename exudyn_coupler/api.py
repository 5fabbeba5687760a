"""Python API for notebooks and scripts: a thin facade over the configs, the model layer and batch (studies).

The functions here are the code paths of the CLI commands (``validate``, ``run``, ``train``, ``study``,
``plot-study``, ``schema``); nothing is computed here that the CLI computes differently.

Examples
--------
>>> from exudyn_coupler import api
>>> cfg = api.load("freight_conventional", excitation__cycles=0.2, solver__user_functions="symbolic")
>>> cfg.end_time_s()
0.04
>>> r = api.run(cfg)
>>> r.completed
True
>>> sorted(k for k in r.metrics if k.startswith("max_draft_gear_reaction"))
['max_draft_gear_reaction_N', 'max_draft_gear_reaction_buff_N', 'max_draft_gear_reaction_draft_N']
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any, Mapping, Sequence

from .batch.validate import Validation, validate_document
from .batch.progress import CountProgress
from .batch.single import run_document
from .config.editor_schema import json_schema
from .config.schema import CaseConfig
from .documents.editor_schema import extensible_schema
from .documents.arguments import PATH, check_argument, check_names, check_overrides, merge_overrides
from .documents.paths import shipped_names
from .results.result import Result
from .train.schema import TrainConfig
from .batch.spec import Study, read_study, study_from_dict
from .batch.table import StudyResult, load_study
from .batch.plots import plot_study, save_study_plot
from .batch.runner import check_study_arguments, run_study as _run_study
from .batch.lock import FolderLock
from .errors import OutputError
from .results.folders import prepare_output_dir

__all__ = ["load", "run", "load_result", "plot_result", "shipped_cases", "read_study", "study_from_dict",
           "run_study", "load_study", "plot_study", "save_study_plot", "StudyResult", "CaseConfig", "Result",
           "load_train", "run_train", "TrainConfig", "schema", "validate", "Validation", "draft_gear_figures",
           "geometry_figure", "fit_draft_gears", "study_plan", "reproduce", "animate", "ltd_benchmark"]


def shipped_cases() -> list[str]:
    """Names of the shipped cases (``passenger_detailed``, ...)."""
    return shipped_names("case")


def load(name_or_path: str | Path, overrides: Sequence[str] | Mapping[str, Any] | None = None,
         **key_paths: Any) -> CaseConfig:
    """Load and validate a case: a shipped name or a YAML file, with overrides.

    Parameters
    ----------
    name_or_path : str or Path
        Shipped case (see :func:`shipped_cases`) or a case file.
    overrides : list of ``"key.path=value"`` or mapping ``{"key.path": value}``, optional
    **key_paths
        More overrides as keyword arguments, ``__`` standing for the dot:
        ``excitation__frequency_hz=0.5`` is ``excitation.frequency_hz=0.5``.

    Returns
    -------
    CaseConfig

    Raises
    ------
    ConfigError
        Names the file, the key path and the closest valid names.

    Examples
    --------
    >>> cfg = load("passenger_conventional", ["excitation.frequency_hz=0.5"], excitation__cycles=1)
    >>> cfg.excitation.frequency_hz, cfg.end_time_s()
    (0.5, 2.0)
    """
    check_argument("name_or_path", name_or_path, PATH, "a shipped case name or a case file path (str or Path)")
    check_overrides(overrides)
    return CaseConfig.load(name_or_path, merge_overrides(overrides, key_paths))


def run(config: CaseConfig | str | Path, out_dir: str | Path | None = None,
        overrides: Sequence[str] | Mapping[str, Any] | None = None, progress: bool = False,
        raise_on_failure: bool = True, overwrite: bool = False) -> Result:
    """Build and simulate one case (as ``exudyn-coupler run``).

    Parameters
    ----------
    config : CaseConfig, shipped case name or case file
    out_dir : path, optional
        Where ``timeseries.npz``, ``config.resolved.json`` and ``summary.json`` are written. The folder
        is locked for the run (a second run into it is refused while this one lives) and probed for
        writing before the model is built.
    overrides : list or mapping, optional
        Applied to ``config`` (a name, a file, or a loaded CaseConfig: then validated again with them,
        as ``--set`` on top of what it was loaded with).
    progress : bool
        Progress over the simulated time (a widget in a notebook, a bar on a terminal, lines in a log).
    raise_on_failure : bool
        If False, a failed run returns its partial :class:`Result` (``meta["status"] == "failed"``)
        instead of raising :class:`~exudyn_coupler.errors.SolverError`.
    overwrite : bool
        Replace what ``out_dir`` holds even if it is another case's result or files the package did not
        write (``--overwrite``); refused by default, the message naming what is there.

    Returns
    -------
    Result

    Examples
    --------
    >>> r = run("passenger_conventional", overrides={"excitation.cycles": 0.2, "solver.user_functions": "symbolic"})
    >>> r.meta["status"], r.units["reaction_fixed_housing_N"]
    ('completed', 'N')
    """
    from .model.rig import run_case  # imports Exudyn

    return run_document(CaseConfig, run_case, "config", config, out_dir, overrides, progress, raise_on_failure,
                         overwrite)


def load_result(out_dir: str | Path) -> Result:
    """Read a result folder written by :func:`run` or a study, checked against its manifest.

    Raises
    ------
    TypeError
        ``out_dir`` is not a path.
    ResultFileError
        A file of the folder is missing, truncated or not the one saved with the summary.
    """
    check_argument("out_dir", out_dir, PATH, "a result folder path (str or Path)")
    return Result.load(out_dir)


def plot_result(result: Result | str | Path, channels: Sequence[str] = ("excitation_force_N",
                                                                          "reaction_fixed_housing_N"),
                ax=None, label: str | None = None):
    """Draw channels of a result against time (forces in kN, lengths in mm).

    Parameters
    ----------
    result : Result or result folder
    channels : sequence of str
        Channel names (``Result.channels``; descriptions in ``Result.descriptions``).
    ax : matplotlib Axes, optional
        Draw here; otherwise a new figure (Agg canvas, no display needed) is made, reachable as
        ``ax.figure`` (in a notebook, ``display(ax.figure)``).
    label : str, optional
        Prefix of the legend entries (default: the case name if ``ax`` already holds lines).

    Returns
    -------
    matplotlib.axes.Axes

    Examples
    --------
    >>> r = run("freight_conventional", overrides={"excitation.cycles": 0.2, "solver.user_functions": "symbolic"})
    >>> ax = plot_result(r, ["draft_gear_force_left_N", "reaction_fixed_housing_N"])
    >>> [line.get_label() for line in ax.get_lines()]
    ['draft_gear_force_left_N', 'reaction_fixed_housing_N']
    """
    from .figures.results import plot_channels

    check_argument("result", result, (Result, *PATH), "a Result or a result folder path")
    check_names("channels", channels, "a channel name")
    check_argument("label", label, (str, type(None)), "None or a legend prefix (str)")
    return plot_channels(result if isinstance(result, Result) else Result.load(result), channels, ax, label)


def run_study(study: Study | str | Path | Mapping, out_dir: str | Path, workers: int | None = None,
              scheduler: str | None = None, progress: bool = True, skip_failed: bool = False,
              overrides: Sequence[str] | Mapping[str, Any] | None = None,
              base_dir: str | Path | None = None) -> StudyResult:
    """Run a parameter study (as ``exudyn-coupler study``); resumes in ``out_dir``.

    The parameters, what is raised and the notes (a script must guard its top level with
    ``if __name__ == "__main__":``) are those of :func:`exudyn_coupler.batch.runner.run_study`: ``study``
    a study file, shipped study name, mapping or Study; ``out_dir`` the study folder; ``workers``
    parallel simulations; ``scheduler`` None (process pool), ``"local"`` (Dask LocalCluster) or a Dask
    address; ``progress`` bars or lines; ``skip_failed``; ``overrides`` added to the study's;
    ``base_dir`` for a mapping's relative ``base``. Every argument is checked before anything is
    read or written (a ``TypeError`` or ``ValueError`` naming it). Returns a :class:`StudyResult`
    (``.table`` is the tidy DataFrame, one row per case).

    Examples
    --------
    >>> import tempfile
    >>> spec = {"base": "freight_conventional",
    ...         "overrides": {"excitation.cycles": 0.2, "solver.user_functions": "symbolic"},
    ...         "grid": {"bodies.coupler.mass_kg": {"scale": [0.5, 1.0]}}}
    >>> res = run_study(spec, tempfile.mkdtemp(), workers=1, progress=False)
    >>> res.table[["bodies.coupler.mass_kg", "status"]].values.tolist()
    [[97.5, 'completed'], [195.0, 'completed']]
    """
    return _run_study(study, out_dir, workers=workers, scheduler=scheduler, progress=progress,
                      skip_failed=skip_failed, overrides=overrides, base_dir=base_dir)


def load_train(name_or_path: str | Path, overrides: Sequence[str] | Mapping[str, Any] | None = None,
               **key_paths: Any) -> TrainConfig:
    """Load and validate a train file (a shipped train name or a YAML file), with overrides (as :func:`load`)."""
    check_argument("name_or_path", name_or_path, PATH, "a shipped train name or a train file path (str or Path)")
    check_overrides(overrides)
    return TrainConfig.load(name_or_path, merge_overrides(overrides, key_paths))


def run_train(train: TrainConfig | str | Path, out_dir: str | Path | None = None,
              overrides: Sequence[str] | Mapping[str, Any] | None = None, progress: bool = False,
              raise_on_failure: bool = True, overwrite: bool = False, figures: bool = False) -> Result:
    """Build and simulate a train (as ``exudyn-coupler train``), with the safeguards of :func:`run`.

    Parameters
    ----------
    train : TrainConfig, shipped train name (configs/trains) or train file
    out_dir : path, optional
        Where the time series and ``summary.json`` (with ``couplings`` and ``vehicles``) go; locked for
        the run, created and probed for writing before the model is built.
    overrides : list or mapping, optional
        ``key.path=value`` applied to ``train`` (a loaded TrainConfig is validated again with them).
    progress : bool
        Progress over the simulated time, and a line when the build of a large consist starts and ends.
    raise_on_failure : bool
        If False, a failed run returns its partial :class:`Result`.
    overwrite : bool
        Replace another result or files the package did not write in ``out_dir`` (see :func:`run`).
    figures : bool
        Also draw the train's figures into ``out_dir`` (:func:`~exudyn_coupler.figures.train.save_train_figures`).
    """
    from .ltd_benchmark.run import run_and_draw  # imports Exudyn

    check_argument("figures", figures, (bool,), "True or False")
    return run_document(TrainConfig, run_and_draw, "train", train, out_dir, overrides, progress, raise_on_failure,
                         overwrite, notes=None, figures=figures and out_dir is not None)


def schema(kind: str = "case") -> dict:
    """JSON Schema of a case file (``kind="case"``) or a train file (``"train"``), for editors."""
    if kind == "case":
        return json_schema()
    if kind == "train":
        return extensible_schema(TrainConfig, "exudyn_coupler train file")
    raise ValueError(f"kind must be 'case' or 'train', got {kind!r}")


def validate(name_or_path: str | Path, overrides: Sequence[str] | Mapping[str, Any] | None = None,
             build: bool = True, progress: bool = False) -> Validation:
    """Check a case, study or train file (or a shipped name) and, with ``build``, build every model it makes.

    The checks are the schema, the physical checks, the laws and their parameters; building the
    models (no solving) also checks what only the engine layer sees (contact laws against the
    realization, contact faces that do not meet).

    Returns
    -------
    Validation
        What was checked (``kind``, ``name``, ``cases``, ``sha256``, ``objects``), its :meth:`~Validation.line`.

    Raises
    ------
    ConfigError
        Naming the file, the key path and the value; for a study, every case that does not build.
    """
    check_argument("name_or_path", name_or_path, PATH, "a case, study or train file, or a shipped name (str or Path)")
    check_overrides(overrides)
    check_argument("build", build, (bool,), "True or False")
    check_argument("progress", progress, (bool,), "True or False (lines on stderr while a large study is checked)")
    return validate_document(name_or_path, overrides, build, _stderr_lines if progress else None)


def _stderr_lines(line: str) -> None:
    print(line, file=sys.stderr, flush=True)


def draft_gear_figures(configs: Sequence[str | Path] = ("passenger_detailed", "freight_detailed"),
                       out_dir: str | Path = ".", overrides: Sequence[str] | Mapping[str, Any] | None = None,
                       train_gears: Sequence[str] = ()) -> tuple[list[Path], list[str]]:
    """Fig. 11 (as ``exudyn-coupler draftgear``): the left draft gear of each case, its fit to the reference
    curves and its 3-D force surface; with ``train_gears`` (``TRAIN:GEAR``) also the hysteresis loops of
    train files' tabulated friction gears. Returns the files written and notes (gears drawn without curves,
    the energy per loop)."""
    from .figures.draftgear import draw_case_gears, draw_train_gear_loops

    check_names("configs", list(configs) if isinstance(configs, tuple) else configs, "a case name or file")
    check_argument("out_dir", out_dir, PATH, "a folder path (str or Path)")
    check_overrides(overrides)
    if train_gears:
        check_names("train_gears", train_gears, "TRAIN:GEAR")
    cases = [CaseConfig.load(c, overrides) for c in ([configs] if isinstance(configs, str) else configs)]
    paths, notes = draw_case_gears(cases, prepare_output_dir(out_dir))
    for path, energies in draw_train_gear_loops([train_gears] if isinstance(train_gears, str) else train_gears,
                                                out_dir):
        paths.append(path)
        notes.append(f"{path.name}: energy per loop {', '.join(f'{e / 1e3:.1f} kJ' for e in energies)}")
    return paths, notes


def geometry_figure(config: CaseConfig | str | Path, out_dir: str | Path, slack_position: float = 0.0,
                    overrides: Sequence[str] | Mapping[str, Any] | None = None) -> Path:
    """The mated pair of a case in top view with every clearance labelled (as ``exudyn-coupler geometry``).

    ``slack_position`` 0 is full-draft contact (the clearances then equal the slacks), 1 full buff.
    """
    from .figures.geometry import draw_mated_pair

    check_argument("config", config, (CaseConfig, *PATH), "a CaseConfig, a shipped case name or a case file path")
    check_argument("out_dir", out_dir, PATH, "a folder path (str or Path)")
    check_argument("slack_position", slack_position, (int, float), "a number from 0 (full draft) to 1 (full buff)")
    check_overrides(overrides)
    cfg = config.with_overrides(overrides) if isinstance(config, CaseConfig) else CaseConfig.load(config, overrides)
    out = prepare_output_dir(out_dir)
    mated = cfg.mated_pair(slack_position)
    return draw_mated_pair(mated, out / f"geometry_{cfg.case}.png",
                           title=f"{cfg.case}: {mated.contours.description} (slack position {slack_position:g})")


def fit_draft_gears(out_dir: str | Path = ".", dry_run: bool = False) -> list[str]:
    """Refit the draft gear laws to the reference curves (as ``exudyn-coupler fit-draftgear``); one line per law."""
    from .fitting.writers import SHIPPED_CONFIGS, fit_all

    check_argument("out_dir", out_dir, PATH, "a folder path (str or Path)")
    check_argument("dry_run", dry_run, (bool,), "True or False")
    out = Path(out_dir) if dry_run else prepare_output_dir(out_dir)      # probed before the fits run
    results = fit_all(write_configs=not dry_run, config_dir=out)
    lines = []
    for name, (law, rep) in results.items():
        where = "not written (dry run)" if dry_run else f"wrote {out / SHIPPED_CONFIGS[name].filename}"
        lines.append(f"{name}: {law.name}, relative rms residual {100 * rep.relative_rms:.2f} %; {where}")
    return lines


def study_plan(study: Study | str | Path | Mapping, out_dir: str | Path | None = None,
               overrides: Sequence[str] | Mapping[str, Any] | None = None,
               progress: bool = False) -> tuple[Study, list[tuple[str, str, str]]]:
    """The cases of a study without running them (as ``exudyn-coupler study --dry-run``).

    Returns the study and, per case, (config sha256, state in ``out_dir``: pending, completed, failed, ..., label).
    """
    from .batch.casedir import case_state
    from .batch.spec import load_study_file

    check_study_arguments(study, out_dir, overrides=overrides)
    st = study if isinstance(study, Study) else (study_from_dict(study, overrides=overrides)
                                                  if isinstance(study, Mapping) else load_study_file(study, overrides))
    out = Path(out_dir) if out_dir is not None else None
    rows = [(c.config_sha256, case_state(out / c.folder, c.config_sha256)[0] if out is not None and out.is_dir()
             else "pending", c.label)
            for c in st.expand(CountProgress(st.name, "validated", _stderr_lines) if progress else None)]
    return st, rows


def reproduce(out_dir: str | Path, quick: bool = False, workers: int | None = None,
              overrides: Sequence[str] = (), cases: Sequence[str] | None = None, progress: bool = True,
              paper_contact_law: bool = True, figure_formats: Sequence[str] | str | None = None):
    """The paper's eight cases in parallel, Figs 12-20 and the comparison table (as ``exudyn-coupler reproduce``).

    ``cases`` are keys such as ``passenger_detailed_f5`` (a subset of the eight); ``paper_contact_law``:
    also run the detailed cases with the paper's contact model and show its values in the table where
    they differ; ``figure_formats``: some of ``png``, ``pdf``, ``svg`` (default PNG for a quick run, PNG and PDF
    for a full one).  See :func:`exudyn_coupler.paper.reproduce.reproduce` for the outputs.
    """
    from .paper.reproduce import reproduce as _reproduce

    check_argument("out_dir", out_dir, PATH, "a folder path (str or Path)")
    check_argument("paper_contact_law", paper_contact_law, (bool,), "True or False")
    return _reproduce(out_dir, quick=quick, workers=workers, extra=list(overrides), cases=cases, progress=progress,
                      paper_contact_law=paper_contact_law, figure_formats=figure_formats)


def animate(result_dir: str | Path, out: str | Path | None = None, **options: Any) -> Path:
    """GIF or MP4 of the heads and knuckles of a detailed run, contact forces as arrows (as ``exudyn-coupler
    animate``); options: ``fps``, ``t_start``, ``t_end``, ``frames``, ``magnify``."""
    from .figures.animate import animate_result

    check_argument("result_dir", result_dir, PATH, "a result folder path (str or Path)")
    if not Path(result_dir).is_dir():
        raise ValueError(f"{result_dir} is not a result folder (no such folder); give the --out folder of "
                         "'exudyn-coupler run' or one case folder of 'reproduce'")
    return animate_result(result_dir, out, **options)


def ltd_benchmark(out_dir: str | Path, trains: Sequence[int] = (1, 2, 3, 4), workers: int = 2,
                  overrides: Sequence[str] | None = None, figures: bool = True, csv: bool = False,
                  overwrite: bool = False, on_done=None) -> dict[int, dict]:
    """The LTD benchmark's four trains beside the nine simulators (as ``exudyn-coupler ltd-benchmark``): per
    train ``out_dir/trainK`` as :func:`run_train` writes it (``csv``: the series as CSV), and the comparison
    (:mod:`exudyn_coupler.ltd_benchmark.run`). ``out_dir`` is probed and locked first; returns the results
    by train (``status``, ``ltd`` rows, ``wall_time_s``, ``machine`` load); ``on_done(result)`` per train."""
    from .ltd_benchmark.run import check_benchmark_arguments, run_ltd_benchmark  # imports Exudyn

    over = check_benchmark_arguments(out_dir, trains, workers, overrides, figures, csv, overwrite)
    with FolderLock(prepare_output_dir(out_dir), "LTD benchmark", OutputError):
        return run_ltd_benchmark(out_dir, list(trains), workers, over, figures, overwrite, on_done)
